/* volume.h — the density grid placed in the world, and exact voxel traversal.
 *
 * SPEC §2 and §5: one world unit is one voxel edge; voxel (i,j,k) fills the box
 * [i,i+1)×[j,j+1)×[k,k+1) shifted by position − (nx,ny,nz)/2; density is constant
 * inside a voxel; extinction σ = β·ρ with β per world unit = extinction_per_km ·
 * voxel_size_m / 1000.
 *
 * The walker is Amanatides & Woo's traversal ("A fast voxel traversal algorithm", 1987),
 * the exact equivalent of the thesis' travVoxel: it yields every voxel a ray crosses with
 * the ray parameters where it enters and leaves.
 */
#ifndef CLOUD_VOLUME_H
#define CLOUD_VOLUME_H

#include <cglm/struct.h>
#include <stdbool.h>
#include <stddef.h>

#include "grid.h"

typedef struct RenderVolume {
    const VoxelGrid *grid;     /* not owned */
    int n[3];
    vec3s origin;              /* world position of the grid's minimum corner */
    float sigma_per_density;   /* extinction per world unit at ρ = 1 */
    int lo[3], hi[3];          /* the box of voxels with density > 0, [lo, hi) (empty:
                                  lo = hi = 0); walks skip what lies outside it */
} RenderVolume;

void volume_init(RenderVolume *volume, const VoxelGrid *grid, const double position[3],
                 double extinction_per_km, double voxel_size_m);

/* The parameter interval [*t_enter, *t_exit] where origin + t·dir is inside the occupied box;
 * false when the ray misses it. dir need not be normalised; components may be 0. */
bool volume_intersect(const RenderVolume *volume, vec3s origin, vec3s dir, float *t_enter,
                      float *t_exit);

typedef struct VoxelWalk {
    int cell[3];
    int step[3];
    float t_next[3];   /* ray parameter of the next boundary on each axis */
    float t_delta[3];  /* parameter length of one voxel on each axis */
    float t, t_end;
    int lo[3], hi[3];  /* the cells walked: [lo, hi) */
    size_t stride[2];  /* index steps of y and z */
    size_t index;      /* of cell, kept up to date step by step */
    ptrdiff_t index_step[3];
    int left[3];       /* voxel boundaries still to cross on each axis before leaving the box */
} VoxelWalk;

/* Starts a walk over the part of the ray inside the occupied box with t in [t_min, t_max];
 * false when there is none. Voxels outside the box have density 0, so optical depths
 * and emission are those of the whole grid. */
bool voxel_walk_begin(VoxelWalk *walk, const RenderVolume *volume, vec3s origin, vec3s dir,
                      float t_min, float t_max);

/* The same for an origin inside the occupied box (a point of the cloud), from t = 0 until
 * the ray leaves the box: no box intersection needed. */
void voxel_walk_begin_inside(VoxelWalk *walk, const RenderVolume *volume, vec3s origin, vec3s dir);

/* The next voxel crossed: its index into the grid and the interval [*t0, *t1]. False
 * when the walk is over. */
static inline bool voxel_walk_next(VoxelWalk *w, size_t *index, float *t0, float *t1)
{
    if (w->t >= w->t_end)
        return false;
    int axis = w->t_next[0] < w->t_next[1] ? (w->t_next[0] < w->t_next[2] ? 0 : 2)
                                           : (w->t_next[1] < w->t_next[2] ? 1 : 2);
    float t_leave = w->t_next[axis] < w->t_end ? w->t_next[axis] : w->t_end;
    *index = w->index;
    *t0 = w->t;
    *t1 = t_leave;
    w->t = t_leave;
    if (--w->left[axis] < 0) {
        w->t_end = w->t; /* left the box */
        return true;
    }
    w->cell[axis] += w->step[axis];
    w->index = (size_t)((ptrdiff_t)w->index + w->index_step[axis]);
    w->t_next[axis] += w->t_delta[axis];
    return true;
}

/* Optical depth ∫σ ds along origin + t·dir, t ∈ [t_min, t_max], dir normalised. */
double volume_optical_depth(const RenderVolume *volume, vec3s origin, vec3s dir, float t_min,
                            float t_max);

/* Walks from origin along dir (normalised) until the optical depth `target` is used up:
 * true, with the distance in *t_hit (and the voxel's index in *index when not NULL), when
 * that happens inside the grid; false when the ray leaves it first. Exact for the
 * piecewise-constant voxels (regular tracking): no majorant, no rejected events. */
bool volume_free_path(const RenderVolume *volume, vec3s origin, vec3s dir, double target,
                      float *t_hit, size_t *index);

#endif
