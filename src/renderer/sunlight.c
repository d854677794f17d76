/* sunlight.c — exact optical depth to the sun (see sunlight.h). */
#include "sunlight.h"

#include <float.h>
#include <math.h>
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

CloudStatus sun_tracer_init(SunTracer *tracer, const RenderVolume *volume, vec3s light_dir,
                            Diagnostic *d)
{
    const VoxelGrid *grid = volume->grid;
    tracer->volume = volume;
    tracer->to_sun = glms_vec3_negate(light_dir);
    tracer->full_sun = malloc(grid_voxel_count(grid));
    if (!tracer->full_sun)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the sunlight pass");
    const ptrdiff_t stride[3] = {1, grid->nx, (ptrdiff_t)grid->nx * grid->ny};
    for (int a = 0; a < 3; a++) {
        float c = tracer->to_sun.raw[a];
        tracer->step[a] = c > 0.0f ? 1 : (c < 0.0f ? -1 : 0);
        tracer->inverse[a] = c != 0.0f ? 1.0f / c : 0.0f;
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
    const RenderVolume *volume = tracer->volume;
    /* the part of the sun ray inside the occupied box: t in [t0, t1] */
    float t0 = 0.0f, t1 = FLT_MAX;
    float local[3];
    for (int a = 0; a < 3; a++) {
        local[a] = point.raw[a] - volume->origin.raw[a];
        float lo = (float)volume->lo[a], hi = (float)volume->hi[a];
        if (tracer->step[a] == 0) {
            if (local[a] < lo || local[a] > hi)
                return 0.0f;
            continue;
        }
        float near = ((tracer->step[a] > 0 ? lo : hi) - local[a]) * tracer->inverse[a];
        float far = ((tracer->step[a] > 0 ? hi : lo) - local[a]) * tracer->inverse[a];
        t0 = near > t0 ? near : t0;
        t1 = far < t1 ? far : t1;
    }
    if (!(t0 < t1))
        return 0.0f;
    /* As voxel_walk_begin: the first cell is picked a hair along the ray, so a start on a
     * voxel boundary takes the voxel the ray goes into. */
    float t_pick = t0 + 1e-4f * (t1 - t0 < 1.0f ? t1 - t0 : 1.0f);
    float t_next[3];
    int left[3];
    size_t index = 0;
    const size_t stride[3] = {1, (size_t)volume->n[0], (size_t)volume->n[0] * (size_t)volume->n[1]};
    for (int a = 0; a < 3; a++) {
        const int lo = volume->lo[a], hi = volume->hi[a];
        int cell = (int)floorf(local[a] + tracer->to_sun.raw[a] * t_pick);
        cell = cell < lo ? lo : (cell >= hi ? hi - 1 : cell);
        index += stride[a] * (size_t)cell;
        float local0 = local[a] + tracer->to_sun.raw[a] * t0;
        if (tracer->step[a] > 0) {
            t_next[a] = t0 + ((float)(cell + 1) - local0) * tracer->inverse[a];
            left[a] = hi - 1 - cell;
        } else if (tracer->step[a] < 0) {
            t_next[a] = t0 + ((float)cell - local0) * tracer->inverse[a];
            left[a] = cell - lo;
        } else {
            t_next[a] = FLT_MAX;
            left[a] = 1 << 30;
        }
        if (t_next[a] < t0)
            t_next[a] = t0; /* rounding at a boundary: leave this voxel at once */
    }
    /* The walk with its state in scalars, so it stays in registers: this loop is most of
     * the ray caster's time. */
    const float dx = fabsf(tracer->inverse[0]), dy = fabsf(tracer->inverse[1]), dz = fabsf(tracer->inverse[2]);
    const ptrdiff_t sx = tracer->index_step[0], sy = tracer->index_step[1], sz = tracer->index_step[2];
    float tx = t_next[0], ty = t_next[1], tz = t_next[2];
    int lx = left[0], ly = left[1], lz = left[2];
    const float *density = volume->grid->density;
    const unsigned char *full_sun = tracer->full_sun;
    const float limit = SUN_TAU_MAX / volume->sigma_per_density;
    float depth = 0.0f, t = t0;
    for (;;) {
        float t_leave;
        ptrdiff_t move;
        int out;
        if (tx < ty && tx < tz) {
            t_leave = tx;
            tx += dx;
            move = sx;
            out = --lx < 0;
        } else if (ty < tz) {
            t_leave = ty;
            ty += dy;
            move = sy;
            out = --ly < 0;
        } else {
            t_leave = tz;
            tz += dz;
            move = sz;
            out = --lz < 0;
        }
        t_leave = t_leave < t1 ? t_leave : t1;
        float rho = density[index];
        if (rho > 0.0f) {
            depth += rho * (t_leave - t);
            if (depth > limit)
                break;
        } else if (full_sun[index]) {
            break;
        }
        if (out)
            break;
        t = t_leave;
        index = (size_t)((ptrdiff_t)index + move);
    }
    return depth * volume->sigma_per_density;
}

CloudStatus sun_field_compute(SunField *field, const SunTracer *tracer, Diagnostic *d)
{
    const RenderVolume *volume = tracer->volume;
    const VoxelGrid *grid = volume->grid;
    field->tau = calloc(grid_voxel_count(grid), sizeof *field->tau);
    if (!field->tau)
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
                field->tau[v] = sun_tracer_depth(tracer, centre);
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
