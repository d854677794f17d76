/* noise.h — seeded fractal 3-D noise for the cloud generator (SPEC §3, thesis 3.2.2).
 *
 * Value noise as the thesis describes it: random values on an integer lattice
 * (a hash of seed, octave and lattice point, so no state and no order dependence),
 * optionally smoothed with the tensor-product kernel [¼ ½ ¼]³, interpolated with the
 * thesis' cosine or cubic blend, summed over octaves with the amplitude halved and the
 * frequency doubled each octave, and divided by the sum of the amplitudes. Perlin's
 * improved gradient noise (2002) is offered as an alternative basis. Samples lie in [−1,1].
 *
 * Octaves whose lattice spacing would fall below one voxel are left out: the grid
 * samples space once per voxel, so they could only alias into white noise.
 */
#ifndef CLOUD_NOISE_H
#define CLOUD_NOISE_H

#include <stdint.h>

#include "cloud_desc.h"
#include "diag.h"

/* A 32-bit integer hash with full avalanche (Wellons' "lowbias32"): the lattice values of
 * the noise (noise.c) and of the cumulus shape's billows (cumulus.c) chain it over their
 * inputs, so a value depends only on (seed, stream, octave, point). */
static inline uint32_t noise_mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

typedef struct NoiseField NoiseField;

/* A field for queries inside the object-space box [box_min, box_max] (inclusive): value
 * noise stores its lattice for that box (queries outside repeat the edge of the lattice).
 * `stream` selects an independent field for the same settings (the generator uses 0
 * cloud-wide and 1 for the ellipsoids). Returns NULL, with d filled, when out of memory. */
NoiseField *noise_field_create(const NoiseSettings *settings, uint32_t stream,
                               const int box_min[3], const int box_max[3], Diagnostic *d);

/* N(x) ∈ [−1,1] at an object-space point inside the box. Thread-safe. */
double noise_field_sample(const NoiseField *field, double x, double y, double z);

/* The number of octaves actually summed (see above). */
int noise_field_octaves(const NoiseField *field);

void noise_field_destroy(NoiseField *field);

/* The thesis' interpolations (figures 3.6 and 3.7), exposed for the tests. */
double noise_cosine_interpolate(double a, double b, double x);
double noise_cubic_interpolate(double v0, double v1, double v2, double v3, double x);

#endif
