/* sunlight.c — exact optical depth to the sun (see sunlight.h). */
#include "sunlight.h"

#include <float.h>
#include <stdlib.h>

#include "big_alloc.h"

float sun_optical_depth(const Medium *volume, vec3s point, vec3s to_sun)
{
    VoxelWalk walk;
    if (!voxel_walk_begin(&walk, volume, point, to_sun, 0.0f, FLT_MAX))
        return 0.0f;
    const float limit = SUN_TAU_MAX / volume->sigma_per_density;
    float depth = 0.0f; /* ∫ρ ds */
    MediumPiece piece;
    while (medium_walk_next(&walk, volume, &piece)) {
        depth += piece.density * (piece.t1 - piece.t0);
        if (depth > limit)
            break;
    }
    return depth * volume->sigma_per_density;
}

CloudStatus sun_tracer_init(SunTracer *tracer, const Medium *volume, vec3s light_dir,
                            Diagnostic *d)
{
    const VoxelGrid *grid = volume->grid;
    tracer->volume = volume;
    tracer->to_sun = glms_vec3_negate(light_dir);
    tracer->full_sun = big_calloc(grid_voxel_count(grid), 1);
    if (!tracer->full_sun)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the sunlight pass");
    const ptrdiff_t stride[3] = {1, grid->nx, (ptrdiff_t)grid->nx * grid->ny};
    for (int a = 0; a < 3; a++) {
        float c = tracer->to_sun.raw[a];
        tracer->step[a] = c > 0.0f ? 1 : (c < 0.0f ? -1 : 0);
        tracer->index_step[a] = stride[a] * tracer->step[a];
    }
    /* A voxel is in full sun when it is empty and so are the neighbours a sun ray leaving
     * it enters (one per axis the sun ray moves along), all in full sun themselves: every
     * voxel a sun ray from it can cross is then reached by such steps, and empty. The
     * voxels nearer the sun are settled first. */
    const int n[3] = {grid->nx, grid->ny, grid->nz};
    for (int kk = 0; kk < n[2]; kk++) {
        int k = tracer->step[2] > 0 ? n[2] - 1 - kk : kk;
        for (int jj = 0; jj < n[1]; jj++) {
            int j = tracer->step[1] > 0 ? n[1] - 1 - jj : jj;
            for (int ii = 0; ii < n[0]; ii++) {
                int i = tracer->step[0] > 0 ? n[0] - 1 - ii : ii;
                int cell[3] = {i, j, k};
                size_t v = grid_index(grid, i, j, k);
                unsigned char lit = grid->density[v] <= 0.0f;
                for (int a = 0; a < 3 && lit; a++) {
                    int next = cell[a] + tracer->step[a];
                    if (tracer->step[a] != 0 && next >= 0 && next < n[a])
                        lit = tracer->full_sun[(ptrdiff_t)v + tracer->index_step[a]];
                }
                tracer->full_sun[v] = lit;
            }
        }
    }
    return CLOUD_OK;
}

void sun_tracer_free(SunTracer *tracer)
{
    if (!tracer)
        return;
    free(tracer->full_sun);
    tracer->full_sun = NULL;
}

float sun_tracer_depth(const SunTracer *tracer, vec3s point)
{
    return sun_tracer_depth_to(tracer, point, SUN_TAU_MAX);
}

float sun_tracer_depth_to(const SunTracer *tracer, vec3s point, float tau_limit)
{
    const Medium *volume = tracer->volume;
    VoxelWalk begun;
    if (!voxel_walk_begin(&begun, volume, point, tracer->to_sun, 0.0f, FLT_MAX))
        return 0.0f;
    /* The medium's walk, with one shortcut: an empty voxel in full sun ends it. This loop
     * is most of the ray caster's time: the walk is copied to a local whose address no
     * call sees, so the compiler keeps it in registers (`begun` escaped into
     * voxel_walk_begin, and its floats could alias the densities). */
    VoxelWalk walk = begun;
    const unsigned char *full_sun = tracer->full_sun;
    const float limit = tau_limit / volume->sigma_per_density;
    float depth = 0.0f; /* ∫ρ ds */
    MediumPiece piece;
    while (medium_walk_next(&walk, volume, &piece)) {
        if (piece.density > 0.0f) {
            depth += piece.density * (piece.t1 - piece.t0);
            if (depth > limit)
                break;
        } else if (full_sun[piece.cell]) {
            break;
        }
    }
    return depth * volume->sigma_per_density;
}

CloudStatus sun_field_compute(VoxelField *field, const SunTracer *tracer, Diagnostic *d)
{
    return sun_field_compute_to(field, tracer, SUN_TAU_MAX, d);
}

CloudStatus sun_field_compute_to(VoxelField *field, const SunTracer *tracer, float tau_limit, Diagnostic *d)
{
    const Medium *volume = tracer->volume;
    const VoxelGrid *grid = volume->grid;
    if (!voxel_field_create(field, volume, 1))
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the sunlight pass");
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
                field->value[v] = sun_tracer_depth_to(tracer, centre, tau_limit);
            }
    return CLOUD_OK;
}
