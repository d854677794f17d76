/* generator.h — the ellipsoid voxel generator (SPEC §3, thesis 5.1.2).
 *
 * Densities of a voxel at object point p = min + (i,j,k):
 *   each ellipsoid with normalised radius r ≤ 1 adds
 *       ρ_e = (ρ_center + (ρ_border − ρ_center)·r) · (1 + n_e/100 · N_e(p)), at least 0;
 *   the sum, in ellipsoid order, is clamped to [0,1];
 *   cloud-wide noise then gives ρ' = ρ·(1 + n/100 · N(p)), clamped to [0,1].
 * N and N_e are two independent fields of the same settings (noise.h): all ellipsoids
 * share N_e, so overlapping ellipsoids see the same turbulence. The result does not
 * depend on the thread count.
 */
#ifndef CLOUD_GENERATOR_H
#define CLOUD_GENERATOR_H

#include "cloud_desc.h"
#include "diag.h"
#include "grid.h"

typedef struct GeneratorOptions {
    int threads; /* 0: as many as OpenMP offers */
} GeneratorOptions;

/* Fills *out (free with grid_free) with the cloud's densities. */
CloudStatus generator_build_grid(const CloudDesc *desc, const GeneratorOptions *options,
                                 VoxelGrid *out, Diagnostic *d);

/* The density one ellipsoid gives at object point p before noise: 0 outside (r > 1). */
double generator_ellipsoid_density(const Ellipsoid *e, double px, double py, double pz);

#endif
