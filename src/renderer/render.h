/* render.h — rendering one image of a cloud (SPEC §6, method `nishita`).
 *
 * The steps of the thesis (5.1.3): phase table, reference pattern, sunlight pass,
 * scattering pass (the pattern applied as a 3-D convolution), ray casting. The image
 * holds radiance towards the eye in units of the sun's irradiance (E = 1), premultiplied
 * by alpha = 1 − transmittance of the view ray; R = G = B.
 *
 * Ray casting integrates, per voxel crossed (density constant inside),
 *     L += T·ω·(E·p(θ_pixel)·∫σe^{−σs}e^{−τ_sun(s)}ds + J_ms·(1 − e^{−σℓ})),  T *= e^{−σℓ},
 * with τ_sun traced exactly (sunlight.h) at the ends and the middle of the voxel's piece of
 * ray — and at its quarter points where it bends there (a shadow edge upstream) — and
 * taken as linear in between, which makes each part of the integral closed-form.
 * θ_pixel is the scattering angle of this pixel's own ray. Once T < 1e−5 the rest of the
 * ray adds nothing visible and is walked for its transmittance (alpha) only.
 */
#ifndef CLOUD_RENDER_H
#define CLOUD_RENDER_H

#include <stddef.h>

#include "diag.h"
#include "grid.h"
#include "image.h"
#include "camera.h"
#include "light.h"
#include "phase.h"
#include "physics.h"
#include "render_params.h"
#include "sunlight.h"
#include "volume.h"

typedef enum RenderStage {
    STAGE_PHASE = 0,
    STAGE_PATTERN,
    STAGE_SUNLIGHT,
    STAGE_SCATTERING,
    STAGE_RAYCAST,
    STAGE_COUNT
} RenderStage;

typedef struct RenderStats {
    double seconds[STAGE_COUNT];
    size_t bytes[STAGE_COUNT];  /* memory each stage's results hold */
    double pattern_density;     /* ρ_p the pattern assumed */
    double total_seconds;
    /* method full: what its light tracing did */
    long long events, photons_sun, photons_sky;
    int cell, smoothing_passes;
} RenderStats;

/* Called now and then from the ray casting, with the fraction of rows done. */
typedef void (*RenderProgress)(void *user, double fraction);

typedef struct RenderOptions {
    int threads;                /* 0: all */
    RenderProgress progress;    /* may be NULL */
    void *progress_user;
} RenderOptions;

/* Sets the OpenMP thread count that options ask for (0: leave it) and returns the one
 * before, for render_threads_end to put back. */
int render_threads_begin(const RenderOptions *options);
void render_threads_end(int saved);

/* The stage names of the thesis' table (SPEC §9). */
const char *render_stage_name(RenderStage stage);

/* The view-independent part of method nishita for one physics (physics.h, which must
 * outlive it; order 1..3, pattern size odd — cloud_method_setup's rules): the sunlight
 * pass and the pattern's basis. A view set renders many views of one scene. */
typedef struct NishitaScene NishitaScene;

CloudStatus nishita_scene_create(const CloudPhysics *physics, NishitaScene **out, Diagnostic *d);
void nishita_scene_destroy(NishitaScene *scene);

/* One view of the scene. stats include the scene's view-independent stages. */
CloudStatus nishita_scene_render(NishitaScene *scene, const CameraSpec *view,
                                 const RenderOptions *options, Image *out, RenderStats *stats,
                                 Diagnostic *d);

/* The ray casting step on its own, for the methods that feed it their own light of
 * orders ≥ 2 (nishita: the pattern convolution; full: the light traced from sun and sky).
 * Per voxel, `multiple` is the phase-weighted radiance ∫p(ω→eye)L(ω)dω of the light that
 * has scattered at least once, in units of the sun's irradiance per steradian (scaled by
 * the sun's colour); `multiple_rgb` is the same for light of any order from the sky, RGB,
 * added as it is. Either may be NULL. Single scattering of sunlight is exact as above. */
typedef struct RaycastInput {
    const RenderVolume *volume;
    const Light *sun;           /* the delta light whose single scattering is exact */
    const SunTracer *shadow;    /* τ towards it, for the same volume */
    const PhaseTable *phase;
    float albedo;
    const float *multiple;      /* one per voxel, or NULL */
    const float *multiple_rgb;  /* three per voxel, or NULL */
} RaycastInput;

/* The image of `view`'s camera into *out (free with image_free). */
CloudStatus raycast_image(const RaycastInput *in, const CameraSpec *view, const RenderOptions *options,
                          Image *out, Diagnostic *d);

/* Renders params (order 1..3, pattern size odd) into *out (free with image_free). */
CloudStatus render_nishita(const VoxelGrid *grid, const RenderParams *params,
                           const RenderOptions *options, Image *out, RenderStats *stats,
                           Diagnostic *d);

#endif
