/* scatter.h — the scattering pass (SPEC §6 step 4; thesis 5.1.3 "Streuungsberechnung").
 *
 * J_ms(c) = Σ_Δ W(Δ)·S(c+Δ) for every voxel c with density > 0, the reference pattern
 * applied as a 3-D convolution to the scattered sunlight S = ω·σ·E·I_sun at voxel centres
 * (see pattern.h for W). Each voxel's sum runs in a fixed order, so the result does not
 * depend on the thread count. Cost: occupied voxels × N³ multiply-adds at most; rows of
 * the grid without density are skipped on both sides of the convolution.
 */
#ifndef CLOUD_SCATTER_H
#define CLOUD_SCATTER_H

#include "diag.h"
#include "pattern.h"
#include "sunlight.h"
#include "medium.h"

/* *out_jms: a new field of one value per voxel (0 where the density is 0), freed with
 * voxel_field_free; sun: τ_sun per voxel (sun_field_compute). Order 2 uses W₂ only,
 * order 3 W₂ + W₃. */
CloudStatus scatter_compute(const Medium *volume, const VoxelField *sun,
                            const ReferencePattern *pattern, double albedo, int order,
                            VoxelField *out_jms, Diagnostic *d);

#endif
