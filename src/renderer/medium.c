/* medium.c — world placement, voxel traversal and fields (see medium.h). */
#include "medium.h"

#include <float.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>

#include "big_alloc.h"

void medium_init(Medium *volume, const VoxelGrid *grid, const double position[3],
                 double extinction_per_km, double voxel_size_m)
{
    volume->grid = grid;
    volume->density = grid->density;
    volume->n[0] = grid->nx;
    volume->n[1] = grid->ny;
    volume->n[2] = grid->nz;
    for (int a = 0; a < 3; a++)
        volume->origin.raw[a] = (float)(position[a] - 0.5 * volume->n[a]);
    volume->sigma_per_density = (float)(extinction_per_km * voxel_size_m / 1000.0);
    for (int a = 0; a < 3; a++) {
        volume->lo[a] = volume->n[a];
        volume->hi[a] = 0;
    }
    for (int k = 0; k < grid->nz; k++)
        for (int j = 0; j < grid->ny; j++) {
            const float *row = grid->density + grid_index(grid, 0, j, k);
            int first = 0, last = grid->nx - 1;
            while (first <= last && row[first] <= 0.0f)
                first++;
            if (first > last)
                continue;
            while (row[last] <= 0.0f)
                last--;
            int lo[3] = {first, j, k}, hi[3] = {last + 1, j + 1, k + 1};
            for (int a = 0; a < 3; a++) {
                volume->lo[a] = lo[a] < volume->lo[a] ? lo[a] : volume->lo[a];
                volume->hi[a] = hi[a] > volume->hi[a] ? hi[a] : volume->hi[a];
            }
        }
    if (volume->hi[0] <= volume->lo[0])
        for (int a = 0; a < 3; a++)
            volume->lo[a] = volume->hi[a] = 0;
}

bool medium_intersect(const Medium *volume, vec3s origin, vec3s dir, float *t_enter,
                      float *t_exit)
{
    if (volume->hi[0] <= volume->lo[0])
        return false; /* nothing in the grid */
    float lo = -FLT_MAX, hi = FLT_MAX;
    for (int a = 0; a < 3; a++) {
        float box_min = volume->origin.raw[a] + (float)volume->lo[a];
        float box_max = volume->origin.raw[a] + (float)volume->hi[a];
        if (dir.raw[a] == 0.0f) {
            if (origin.raw[a] < box_min || origin.raw[a] > box_max)
                return false;
            continue;
        }
        float inv = 1.0f / dir.raw[a];
        float t0 = (box_min - origin.raw[a]) * inv, t1 = (box_max - origin.raw[a]) * inv;
        if (t0 > t1) {
            float swap = t0;
            t0 = t1;
            t1 = swap;
        }
        lo = t0 > lo ? t0 : lo;
        hi = t1 < hi ? t1 : hi;
    }
    if (lo > hi)
        return false;
    *t_enter = lo;
    *t_exit = hi;
    return true;
}

/* The walk over [t0, t1] of the ray, which lies in the occupied box. */
static void walk_setup(VoxelWalk *w, const Medium *volume, vec3s origin, vec3s dir, float t0, float t1);

bool voxel_walk_begin(VoxelWalk *w, const Medium *volume, vec3s origin, vec3s dir,
                      float t_min, float t_max)
{
    float t_enter, t_exit;
    if (!medium_intersect(volume, origin, dir, &t_enter, &t_exit))
        return false;
    float t0 = t_enter > t_min ? t_enter : t_min;
    float t1 = t_exit < t_max ? t_exit : t_max;
    if (!(t0 < t1))
        return false;
    walk_setup(w, volume, origin, dir, t0, t1);
    return true;
}

void voxel_walk_begin_inside(VoxelWalk *w, const Medium *volume, vec3s origin, vec3s dir)
{
    walk_setup(w, volume, origin, dir, 0.0f, FLT_MAX);
}

static void walk_setup(VoxelWalk *w, const Medium *volume, vec3s origin, vec3s dir, float t0, float t1)
{
    /* The cell is chosen a hair further along the ray, so a start exactly on a voxel
     * boundary picks the voxel the ray goes into. */
    float t_pick = t0 + 1e-4f * (t1 - t0 < 1.0f ? t1 - t0 : 1.0f);
    w->stride[0] = (size_t)volume->n[0];
    w->stride[1] = (size_t)volume->n[0] * (size_t)volume->n[1];
    for (int a = 0; a < 3; a++) {
        w->lo[a] = volume->lo[a];
        w->hi[a] = volume->hi[a];
        float local = origin.raw[a] + dir.raw[a] * t_pick - volume->origin.raw[a];
        int cell = (int)floorf(local);
        cell = cell < w->lo[a] ? w->lo[a] : (cell >= w->hi[a] ? w->hi[a] - 1 : cell);
        w->cell[a] = cell;
        float local0 = origin.raw[a] + dir.raw[a] * t0 - volume->origin.raw[a];
        /* one division an axis: a walk begins at every event of a photon */
        if (dir.raw[a] > 0.0f) {
            w->step[a] = 1;
            w->t_delta[a] = 1.0f / dir.raw[a];
            w->t_next[a] = t0 + ((float)(cell + 1) - local0) * w->t_delta[a];
        } else if (dir.raw[a] < 0.0f) {
            w->step[a] = -1;
            w->t_delta[a] = -1.0f / dir.raw[a];
            w->t_next[a] = t0 + (local0 - (float)cell) * w->t_delta[a];
        } else {
            w->step[a] = 0;
            w->t_delta[a] = FLT_MAX;
            w->t_next[a] = FLT_MAX;
        }
        if (w->t_next[a] < t0)
            w->t_next[a] = t0; /* rounding at a boundary: leave this voxel at once */
        w->left[a] = w->step[a] > 0 ? w->hi[a] - 1 - cell : (w->step[a] < 0 ? cell - w->lo[a] : 1 << 30);
    }
    w->index = (size_t)w->cell[0] + w->stride[0] * (size_t)w->cell[1] + w->stride[1] * (size_t)w->cell[2];
    w->index_step[0] = w->step[0];
    w->index_step[1] = (ptrdiff_t)w->stride[0] * w->step[1];
    w->index_step[2] = (ptrdiff_t)w->stride[1] * w->step[2];
    w->t = t0;
    w->t_end = t1;
}

double medium_optical_depth(const Medium *volume, vec3s origin, vec3s dir, float t_min,
                            float t_max)
{
    VoxelWalk walk;
    if (!voxel_walk_begin(&walk, volume, origin, dir, t_min, t_max))
        return 0.0;
    double tau = 0.0;
    MediumPiece piece;
    while (medium_walk_next(&walk, volume, &piece))
        tau += (double)piece.density * (double)(piece.t1 - piece.t0);
    return tau * volume->sigma_per_density;
}

bool medium_free_path(const Medium *volume, vec3s origin, vec3s dir, double target,
                      float *t_hit, size_t *index_hit)
{
    VoxelWalk walk;
    if (!voxel_walk_begin(&walk, volume, origin, dir, 0.0f, FLT_MAX))
        return false;
    double used = 0.0;
    MediumPiece piece;
    while (medium_walk_next(&walk, volume, &piece)) {
        /* in double: a path's free flight may cross thousands of voxels */
        double sigma = (double)piece.density * volume->sigma_per_density;
        double step = sigma * (double)(piece.t1 - piece.t0);
        if (used + step >= target && sigma > 0.0) {
            *t_hit = (float)((double)piece.t0 + (target - used) / sigma);
            if (*t_hit > piece.t1)
                *t_hit = piece.t1;
            if (index_hit)
                *index_hit = piece.cell;
            return true;
        }
        used += step;
    }
    return false;
}

bool voxel_field_create(VoxelField *field, const Medium *medium, int channels)
{
    field->channels = channels;
    field->value = big_calloc(grid_voxel_count(medium->grid) * (size_t)channels, sizeof *field->value);
    return field->value != NULL;
}

void voxel_field_free(VoxelField *field)
{
    if (!field)
        return;
    free(field->value);
    field->value = NULL;
}
