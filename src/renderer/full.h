/* full.h — method `full`: every scattering order, sunlight and sky light, in about a second.
 *
 * Single scattering of sunlight is exact, in the ray caster shared with method nishita
 * (raycast.h): τ_sun traced at each voxel's piece of every pixel's ray. Everything else —
 * sunlight from its 2nd order on, sky light from its 1st — comes from light traced from
 * the sun and the sky through the grid (lighttrace.h): the track-length estimate of the
 * phase-weighted radiance ∫p(ω→eye)L(ω)dω per voxel, made with the eye's own direction in
 * every voxel and smoothed as far as cross-validation says it helps, which the ray caster
 * integrates along each pixel's ray with its exact attenuation. Alpha is the exact
 * view-ray transmittance, as in the other methods.
 *
 * It converges to the path tracer's answer as `photons` grows (with one voxel per cell,
 * to the voxels' means; with larger cells to theirs). The cell is the smallest edge
 * (≥ 1 voxel) at which two lanes of sums fit FULL_SUMS_BYTES. `order` limits it like the other
 * methods (0: all orders; 1: nishita's order 1 plus the sky's first order).
 * A scene traces its light once for all the views given to it (a view set).
 */
#ifndef CLOUD_FULL_H
#define CLOUD_FULL_H

#include "diag.h"
#include "grid.h"
#include "image.h"
#include "camera.h"
#include "physics.h"
#include "render.h"
#include "render_params.h"

#define FULL_SUMS_BYTES (96u << 20) /* for two lanes of sums (the two halves of the estimate) */

/* Up to FULL_EXACT_EYES eyes (a ring of 8–12 with below and above) every piece of flight
 * scores each eye's phase weight exactly, so tracing costs grow with the eyes; beyond it
 * (an octahedral set: 64–1024) the light's direction is scored as spherical harmonics to
 * band FULL_SH_BAND (lighttrace.h), whose cost does not depend on the eyes. */
#define FULL_EXACT_EYES 24
#define FULL_SH_BAND 8

typedef struct FullScene FullScene;

/* Traces the light of physics (which must outlive the scene) for the observers of
 * `views` (copied). */
CloudStatus full_scene_create(const CloudPhysics *physics, const CameraSpec *views, int view_count,
                              const RenderOptions *options, FullScene **out, Diagnostic *d);

/* The same with the band chosen (0: exact per eye; −1: by the eye count, as above), for
 * measuring one against the other. */
CloudStatus full_scene_create_band(const CloudPhysics *physics, const CameraSpec *views, int view_count,
                                   const RenderOptions *options, int band, FullScene **out, Diagnostic *d);

/* Renders view number `view` of those the scene was made for. stats (may be NULL) hold
 * the scene's light tracing in STAGE_SCATTERING. */
CloudStatus full_scene_render(FullScene *scene, int view, const RenderOptions *options, Image *out,
                              RenderStats *stats, Diagnostic *d);

void full_scene_destroy(FullScene *scene);

/* The method table's mean_light (method.h): per voxel, RGB, the direction mean of the
 * traced light (lighttrace.h, scattered_light_mean_voxels), the sun's colour applied to
 * its channel and the sky's added; zero when the scene traced nothing (order 1, no sky). */
CloudStatus full_scene_mean_light(const FullScene *scene, const RenderOptions *options, VoxelField *out,
                                  Diagnostic *d);

/* One image of params' own view. */
CloudStatus render_full(const VoxelGrid *grid, const RenderParams *params, const RenderOptions *options,
                        Image *out, RenderStats *stats, Diagnostic *d);

#endif
