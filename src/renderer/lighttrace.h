/* lighttrace.h — the light of orders ≥ 2 for method full, traced from the sun and the sky.
 *
 * Light is traced the way it travels: photons enter the cloud from the sun (along L,
 * through the occupied box's shadow on a plane across L) and, when there is a sky, from
 * the sky dome (from every direction, through a disc across it as wide as the box's
 * bounding sphere), each with its first event forced inside the cloud. From there each
 * photon walks exactly as the path tracer's paths do (regular tracking through the
 * voxels, the tabulated phase function, albedo as a weight, no Russian roulette) until it
 * leaves the grid. At every event n the light arriving along d is what an n-th
 * scattering there sends towards the eye, so the collision estimator
 *
 *     F_cell(eye) = 1/V_cell · Σ_events  w · p(d · ω_eye(x)) / σ(x),
 *     ω_eye(x) = (eye − x)/|eye − x|,
 *
 * estimates, per cell of the grid, the mean over its occupied voxels of the phase-weighted
 * radiance ∫p L dω that the ray caster integrates (render.h, RaycastInput). Each eye gets
 * its own sum from the same photons (a view set traces its light once), and ω_eye is
 * taken at the event itself, so a perspective view's spread of directions is exact. Sun
 * photons count from their 2nd event (single scattering of sunlight is exact in the ray
 * caster), sky photons from their 1st. The estimate is unbiased per cell and converges as
 * the photon count grows; what stays is the cell's averaging (one voxel per cell: none
 * beyond the grid's own).
 *
 * Photons are traced in fixed batches, each seeded from (seed, batch), so which photons
 * exist does not depend on the thread count; their sums are added per thread in floats,
 * so two thread counts agree to float rounding (about 1e−7), not bit for bit.
 */
#ifndef CLOUD_LIGHTTRACE_H
#define CLOUD_LIGHTTRACE_H

#include <cglm/struct.h>
#include <stdint.h>

#include "diag.h"
#include "phase.h"
#include "sky.h"
#include "volume.h"

/* The sums are smoothed (lighttrace.c, smooth_cells: binomial passes, each adding half a
 * cell² of variance) as much as cross-validation between two independent halves of the
 * photons says lowers the error (choose_passes): much where photons are few and the light
 * varies slowly, none where they are many or it varies fast. At most this many passes. */
#define LIGHT_SMOOTH_MAX_PASSES 16

typedef struct LightTraceInput {
    const RenderVolume *volume;
    const PhaseTable *phase;
    vec3s light;                /* unit: the direction sunlight travels */
    const SkyModel *sky;        /* NULL or kind SKY_NONE: sunlight only */
    float albedo;
    int max_order;              /* 0: all orders */
    const vec3s *eyes;          /* the observers the sums are made for */
    int eye_count;              /* ≥ 1 */
    long long photons;          /* sun and sky photons together, ≥ 1 */
    uint64_t seed;
    int cell;                   /* cell edge in voxels, ≥ 1 */
} LightTraceInput;

typedef struct ScatteredLight {
    int eye_count;
    int channels;               /* 1 (sun) or 4 (sun, then the sky's R, G, B) */
    int cell;                   /* edge in voxels */
    int lo[3];                  /* the first voxel of cell (0,0,0): the occupied box's corner */
    int cells[3];
    float *value;               /* [cell][eye][channel], owned */
    unsigned *occupied;         /* per cell, its voxels with density > 0; owned */
    long long photons_sun, photons_sky, events;
    int *smoothing_passes;      /* per eye, the binomial passes its cross-validation chose; owned */
} ScatteredLight;

CloudStatus light_trace(const LightTraceInput *in, ScatteredLight *out, Diagnostic *d);

/* The per-voxel fields the ray caster takes for eye `eye`: *sun (one per voxel of the whole
 * grid; the sun's colour not applied) and, with a sky, *sky (three per voxel), else NULL.
 * Cells larger than a voxel are interpolated trilinearly between the centres of occupied
 * cells. Free both with free(). */
CloudStatus scattered_light_voxels(const ScatteredLight *light, const RenderVolume *volume, int eye,
                                   float **sun, float **sky, Diagnostic *d);

void scattered_light_free(ScatteredLight *light);

#endif
