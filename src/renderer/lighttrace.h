/* lighttrace.h — the light of orders ≥ 2 for method full, traced from the sun and the sky.
 *
 * Light is traced the way it travels. Sun photons start in the unit squares of a plane
 * across L that some occupied voxel's shadow touches (stratified over them, none wasted
 * on rays that miss the cloud), each at the depth where its square's cloud begins; sky
 * photons, when there is a sky, come from a hemisphere chosen by its power, a uniform
 * direction in it, on a line through the squares of its direction bin's entry mask (256
 * bins of the octahedral map; a mask holds every line of the bin's directions that meets
 * an occupied voxel, so again none is wasted on lines that miss: through the bounding
 * sphere's cross-section, as before, three in four missed the turreted mediocris). Each
 * walks exactly as the path tracer's paths do (regular tracking through the voxels, the
 * tabulated phase function, albedo as a weight, no Russian roulette) until it leaves the
 * grid. The light on a flight after the photon's n-th event is what an (n+1)-th
 * scattering anywhere along it sends towards the eye, so the track-length estimator
 *
 *     F_voxel(eye) = Σ_flights through the voxel  w · ℓ · p(d · ω_eye),
 *     ω_eye = (eye − x)/|eye − x| at the middle x of the flight's piece ℓ in the voxel,
 *
 * estimates per voxel (per cell, its mean over occupied voxels) the phase-weighted
 * radiance ∫p L dω that the ray caster integrates (raycast.h, RaycastInput). Each eye gets
 * its own sums from the same photons (a view set traces its light once), and ω_eye is
 * taken in the voxel itself, so a perspective view's spread of directions is exact. Sun
 * photons score from their first event on (their way in is the ray caster's exact single
 * scattering), sky photons from their way in (the sky's single scattering). The estimate
 * is unbiased per cell and converges as the photon count grows.
 *
 * Photons are traced in batches, each from the PCG32 stream (seed, batch), into an even
 * number of lanes (batch b into lane b mod lanes): the even and the odd lanes are two
 * independent halves of the estimate, and for each eye the smoothing that makes one half
 * closest to the other is applied to the whole (lighttrace.c, choose_passes). Lanes follow
 * the thread count, so a run repeats exactly and two thread counts agree to float
 * rounding.
 */
#ifndef CLOUD_LIGHTTRACE_H
#define CLOUD_LIGHTTRACE_H

#include <cglm/struct.h>
#include <stdint.h>

#include "diag.h"
#include "phase.h"
#include "light.h"
#include "medium.h"

/* The sums are smoothed (lighttrace.c, smooth_cells: binomial passes, each adding half a
 * cell² of variance) as much as cross-validation between the two halves says lowers the
 * error (choose_passes): much where photons are few and the light varies slowly, little
 * where they are many or it varies fast. At the cloud's skin, where the kernel is
 * one-sided, the smoothed value is moved back along the field's gradient to where it
 * belongs (correct_boundary). At most this many passes. */
#define LIGHT_SMOOTH_MAX_PASSES 16

/* One channel of per-cell means smoothed `passes` as the traced light is (a normalised
 * convolution over the occupied cells), then, when `corrected`, corrected at the boundary;
 * in place, unoccupied cells set to 0. The smoothing's own path, for its tests. 0, or −1
 * when out of memory. */
int light_smooth_means(float *means, const unsigned *occupied, const int cells[3], int passes, int corrected);

/* The sky photons' entry masks for `volume` (lighttrace.c, sky_masks_build), checked: of
 * `trials` lines through random points of occupied voxels along directions uniform over
 * the sphere, how many cross their direction's bin's plane outside its mask, or are not
 * within its widest angle, or have the point before the photons' start (none should: no
 * photon could bring their light). Into *area_ratio, the masks' mean area over the
 * bounding sphere's cross-section, through which sky photons entered before the masks.
 * −1 when out of memory or the volume is empty. For its tests. */
long long light_sky_mask_misses(const Medium *volume, int trials, uint64_t seed, double *area_ratio);

typedef struct LightTraceInput {
    const Medium *volume;
    const PhaseTable *phase;
    const Light *sun;           /* the delta light, traced colour-free (channel 0) */
    const Light *sky;           /* an environment light, or NULL: sunlight only */
    float albedo;
    int max_order;              /* 0: all orders */
    const vec3s *eyes;          /* the observers the sums are made for */
    int eye_count;              /* ≥ 1 */
    long long photons;          /* sun and sky photons together, ≥ 1 */
    uint64_t seed;
    int cell;                   /* cell edge in voxels, ≥ 1 */
    int band;                   /* 0: sums per eye; 1..SH_MAX_BAND: per cell, the light's
                                   direction as spherical harmonics to this band, whatever
                                   the number of eyes (see below) */
} LightTraceInput;

typedef struct ScatteredLight {
    int eye_count;
    int channels;               /* 1 (sun) or 4 (sun, then the sky's R, G, B) */
    int cell;                   /* edge in voxels */
    int lo[3];                  /* the first voxel of cell (0,0,0): the occupied box's corner */
    int cells[3];
    int band;                   /* 0: value per eye; else spherical harmonics (sh.h) */
    int coefficients;           /* band > 0: (band + 1)² */
    vec3s *eyes;                /* band > 0: the eyes, for evaluating each one's field; owned */
    float *value;               /* [cell][eye][channel], or with a band [cell][coefficient][channel];
                                   owned */
    unsigned *occupied;         /* per cell, its voxels with density > 0; owned */
    long long photons_sun, photons_sky, events;
    int *smoothing_passes;      /* per eye, the binomial passes its cross-validation chose; owned */
} ScatteredLight;

/* With a band, every piece of flight scores p_l·Y_lm(d)·w·ℓ into (band + 1)² sums per
 * channel (the light's direction d expanded by the addition theorem, sh.h), so tracing
 * costs the same for any number of eyes; each eye's field is then Σ S_lm·Y_lm(ω_eye),
 * evaluated per cell with the direction to the eye at the cell's centre (clamped at 0:
 * the truncated series rings where the light is peaked). The expansion drops the phase
 * function's moments above the band (p_l ≈ g^l: 0.1 at l = 8 for g = 0.75, squared by
 * the second scattering that most of this light has had). One smoothing for all eyes,
 * the median of what cross-validation chose for a few eyes spread over the set. */
CloudStatus light_trace(const LightTraceInput *in, ScatteredLight *out, Diagnostic *d);

/* The per-voxel fields the ray caster takes for eye `eye`: *sun (one channel; the sun's
 * colour not applied) and, with a sky, *sky (three channels), else sky->value is NULL.
 * Cells larger than a voxel are interpolated trilinearly between the centres of occupied
 * cells. Free both with voxel_field_free. */
CloudStatus scattered_light_voxels(const ScatteredLight *light, const Medium *volume, int eye,
                                   VoxelField *sun, VoxelField *sky, Diagnostic *d);

/* Eye `eye`'s light as scattered_light_voxels gives it, voxel by voxel when asked: a
 * view's rays see the cloud's skin, a small part of its voxels, and filling every voxel's
 * field for every view of a large set cost a sixth of the views' time. With a band the
 * eye's field per cell is made here (owned; free with eye_light_free). */
typedef struct EyeLight {
    const ScatteredLight *light; /* not owned */
    const float *values;         /* the eye's values of cell 0 … */
    size_t stride;               /* … and floats from one cell to the next */
    float *evaluated;            /* with a band: the eye's field per cell; owned */
} EyeLight;

CloudStatus scattered_light_eye(const ScatteredLight *light, const Medium *volume, int eye, EyeLight *out,
                                Diagnostic *d);

/* The voxel's values, the same bits as scattered_light_voxels' fields: out[0] the sun's
 * (channel 0), out[1..3] the sky's (0 without one). Takes a const EyeLight * (the ray
 * caster's RaycastInput.multiple_at). */
void eye_light_at(const void *eye_light, const int voxel[3], float out[4]);

void eye_light_free(EyeLight *eye_light);

/* The same for no eye: per voxel the direction mean of the light, (1/4π)∫L dω, which
 * is the mean of the phase-weighted radiance ∫p(ω→eye)L dω over every eye direction (the
 * phase function integrates to 1). With a band, exact (the coefficient of Y_00); per eye,
 * the mean over the eyes, an approximation as good as they cover the sphere. */
CloudStatus scattered_light_mean_voxels(const ScatteredLight *light, const Medium *volume, VoxelField *sun,
                                        VoxelField *sky, Diagnostic *d);

void scattered_light_free(ScatteredLight *light);

#endif
