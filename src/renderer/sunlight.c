/* sunlight.c — exact optical depth to the sun (see sunlight.h). */
#include "sunlight.h"

#include <float.h>
#include <stdlib.h>

float sun_optical_depth(const RenderVolume *volume, vec3s point, vec3s to_sun)
{
    VoxelWalk walk;
    if (!voxel_walk_begin(&walk, volume, point, to_sun, 0.0f, FLT_MAX))
        return 0.0f;
    const float *density = volume->grid->density;
    const float limit = SUN_TAU_MAX / volume->sigma_per_density;
    float depth = 0.0f; /* ∫ρ ds */
    size_t index;
    float t0, t1;
    while (voxel_walk_next(&walk, &index, &t0, &t1)) {
        depth += density[index] * (t1 - t0);
        if (depth > limit)
            break;
    }
    return depth * volume->sigma_per_density;
}

CloudStatus sun_field_compute(SunField *field, const RenderVolume *volume, vec3s light_dir,
                              Diagnostic *d)
{
    const VoxelGrid *grid = volume->grid;
    field->tau = calloc(grid_voxel_count(grid), sizeof *field->tau);
    if (!field->tau)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the sunlight pass");
    vec3s to_sun = glms_vec3_negate(light_dir);
    const int nx = grid->nx, ny = grid->ny, nz = grid->nz;
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                size_t v = grid_index(grid, i, j, k);
                if (grid->density[v] <= 0.0f)
                    continue;
                vec3s centre = {{volume->origin.raw[0] + (float)i + 0.5f,
                                 volume->origin.raw[1] + (float)j + 0.5f,
                                 volume->origin.raw[2] + (float)k + 0.5f}};
                field->tau[v] = sun_optical_depth(volume, centre, to_sun);
            }
    return CLOUD_OK;
}

void sun_field_free(SunField *field)
{
    if (!field)
        return;
    free(field->tau);
    field->tau = NULL;
}
