/* nishita.h — method `nishita`, the thesis' method (SPEC §6, thesis 5.1.3).
 *
 * The steps of the thesis: phase table, reference pattern, sunlight pass, scattering pass
 * (the pattern applied as a 3-D convolution), ray casting (raycast.h). The image holds
 * radiance towards the eye in units of the sun's irradiance (E = 1), premultiplied by
 * alpha = 1 − transmittance of the view ray; R = G = B.
 */
#ifndef CLOUD_NISHITA_H
#define CLOUD_NISHITA_H

#include "camera.h"
#include "diag.h"
#include "grid.h"
#include "image.h"
#include "physics.h"
#include "render.h"
#include "render_params.h"

/* The view-independent part of method nishita for one physics (physics.h, which must
 * outlive it; order 1..3, pattern size odd — cloud_method_setup's rules): the sunlight
 * pass and the pattern's basis. A view set renders many views of one scene. */
typedef struct NishitaScene NishitaScene;

CloudStatus nishita_scene_create(const CloudPhysics *physics, NishitaScene **out, Diagnostic *d);
void nishita_scene_destroy(NishitaScene *scene);

/* The method table's mean_light (method.h): per voxel, RGB, the direction mean of the
 * light of orders 2 to the scene's order, J_ms with the pattern of the eyes' mean
 * (pattern_compute_mean) times the sun's colour; zero at order 1. */
CloudStatus nishita_scene_mean_light(const NishitaScene *scene, const RenderOptions *options, VoxelField *out,
                                     Diagnostic *d);

/* One view of the scene. stats include the scene's view-independent stages. */
CloudStatus nishita_scene_render(NishitaScene *scene, const CameraSpec *view,
                                 const RenderOptions *options, Image *out, RenderStats *stats,
                                 Diagnostic *d);

/* Renders params (order 1..3, pattern size odd) into *out (free with image_free). */
CloudStatus render_nishita(const VoxelGrid *grid, const RenderParams *params,
                           const RenderOptions *options, Image *out, RenderStats *stats,
                           Diagnostic *d);

#endif
