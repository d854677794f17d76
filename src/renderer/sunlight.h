/* sunlight.h — the sunlight pass (SPEC §6 step 3, thesis 5.1.3 "Absorption").
 *
 * I_sun(x) = exp(−τ_sun(x)), τ_sun(x) = ∫ σ ds from x along −L out of the grid, computed
 * exactly by voxel traversal — the exact equivalent of the thesis' recursive walk over
 * predecessor voxels. The pass stores it at the centre of every voxel with density > 0,
 * for the scattering pass; the ray casting traces it anew at each of its sample points,
 * because interpolating τ_sun between voxels errs by up to σ·(a voxel) where a cloud's
 * surface cuts across voxels, and that is tens of percent of the sunlight in a dense cloud.
 * Traversal stops once τ exceeds SUN_TAU_MAX (the sunlight left, below e^−16 ≈ 1e−7 of the
 * sun's, is then taken as that).
 */
#ifndef CLOUD_SUNLIGHT_H
#define CLOUD_SUNLIGHT_H

#include "diag.h"
#include <stddef.h>

#include "medium.h"

#define SUN_TAU_MAX 16.0f

/* Traces τ_sun for one light direction, exactly, faster than sun_optical_depth: the walk
 * toward the sun stops at the first voxel in full sun, one that is empty with every voxel
 * a sun ray from it could cross empty too (so nothing further can add to τ). Which voxels
 * those are is worked out once per light direction. */
typedef struct SunTracer {
    const Medium *volume;   /* not owned */
    vec3s to_sun;                 /* −L, normalised */
    unsigned char *full_sun;      /* owned; one per voxel: 1 = in full sun, as above */
    int step[3];                  /* sign of to_sun per axis */
    ptrdiff_t index_step[3];      /* grid index change of one step toward the sun per axis */
} SunTracer;

/* light_dir: the direction sunlight travels (normalised). */
CloudStatus sun_tracer_init(SunTracer *tracer, const Medium *volume, vec3s light_dir,
                            Diagnostic *d);
void sun_tracer_free(SunTracer *tracer);

/* τ_sun at a world point, inside the grid or not: the same as sun_optical_depth up to float
 * rounding. */
float sun_tracer_depth(const SunTracer *tracer, vec3s point);

/* The same, but the walk stops once τ exceeds `limit` (≤ SUN_TAU_MAX): the result is then
 * some value above it. For callers to whom e^−limit of the sun is nothing: the ray caster
 * deep in a cloud, where the light from there reaches the eye through T, asks only to
 * RAYCAST_SUN_TAU + ln T (raycast.h). */
float sun_tracer_depth_to(const SunTracer *tracer, vec3s point, float limit);

/* τ_sun at the centre of every voxel with density > 0 (0 elsewhere): a field of one
 * channel (medium.h), freed with voxel_field_free. */
CloudStatus sun_field_compute(VoxelField *field, const SunTracer *tracer, Diagnostic *d);

/* The same with each walk stopping once τ exceeds tau_limit (which may exceed
 * SUN_TAU_MAX): the ray caster's test of which voxels are too deep in shadow to trace. */
CloudStatus sun_field_compute_to(VoxelField *field, const SunTracer *tracer, float tau_limit, Diagnostic *d);

/* τ_sun at a world point (exact; stops at SUN_TAU_MAX). to_sun = −L, normalised. The plain
 * walk, the definition SunTracer is tested against. */
float sun_optical_depth(const Medium *volume, vec3s point, vec3s to_sun);

#endif
