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
#include "volume.h"

#define SUN_TAU_MAX 16.0f

typedef struct SunField {
    float *tau;   /* owned; one optical depth per voxel (0 where the density is 0) */
} SunField;

/* light_dir: the direction sunlight travels (normalised). */
CloudStatus sun_field_compute(SunField *field, const RenderVolume *volume, vec3s light_dir,
                              Diagnostic *d);
void sun_field_free(SunField *field);

/* τ_sun at a world point (exact; stops at SUN_TAU_MAX). to_sun = −L, normalised. */
float sun_optical_depth(const RenderVolume *volume, vec3s point, vec3s to_sun);

#endif
