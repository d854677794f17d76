/* medium.h — the medium: the density grid placed in the world, its extinction, and the one
 * walk through its voxels that every method takes.
 *
 * Methods reach voxels only through a Medium: its density pointer and its walk, which
 * yields pieces {ρ, σ, t0, t1, cell} of a ray. The data itself is the loader's VoxelGrid
 * (grid.h: text or OpenVDB, chosen by content), which the medium reads and must outlive
 * it. Per-voxel quantities that methods compute (the sun's optical depth, nishita's
 * scattered light, full's estimate) are VoxelFields of the medium's voxels.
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
#ifndef CLOUD_MEDIUM_H
#define CLOUD_MEDIUM_H

#include <cglm/struct.h>
#include <stdbool.h>
#include <stddef.h>

#include "grid.h"

typedef struct Medium {
    const VoxelGrid *grid;     /* not owned */
    const float *density;      /* grid->density: ρ per voxel, x fastest */
    int n[3];
    vec3s origin;              /* world position of the grid's minimum corner */
    float sigma_per_density;   /* extinction per world unit at ρ = 1 */
    int lo[3], hi[3];          /* the box of voxels with density > 0, [lo, hi) (empty:
                                  lo = hi = 0); walks skip what lies outside it */
} Medium;

void medium_init(Medium *volume, const VoxelGrid *grid, const double position[3],
                 double extinction_per_km, double voxel_size_m);

/* The parameter interval [*t_enter, *t_exit] where origin + t·dir is inside the occupied box;
 * false when the ray misses it. dir need not be normalised; components may be 0. */
bool medium_intersect(const Medium *volume, vec3s origin, vec3s dir, float *t_enter,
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
bool voxel_walk_begin(VoxelWalk *walk, const Medium *volume, vec3s origin, vec3s dir,
                      float t_min, float t_max);

/* The same for an origin inside the occupied box (a point of the cloud), from t = 0 until
 * the ray leaves the box: no box intersection needed. */
void voxel_walk_begin_inside(VoxelWalk *walk, const Medium *volume, vec3s origin, vec3s dir);

/* The next voxel crossed: its index into the grid and the interval [*t0, *t1]. False
 * when the walk is over. */
static inline bool voxel_walk_next(VoxelWalk *w, size_t *index, float *t0, float *t1)
{
    if (w->t >= w->t_end)
        return false;
    /* One branch per axis, each with constant indices, so that a walk kept in a local
     * variable lives in registers once this is inlined (an index chosen at run time would
     * keep it in memory: 40 % slower on the sun tracer). */
    float t_next;
    int out;
    ptrdiff_t move;
    if (w->t_next[0] < w->t_next[1] && w->t_next[0] < w->t_next[2]) {
        t_next = w->t_next[0];
        w->t_next[0] += w->t_delta[0];
        out = --w->left[0] < 0;
        w->cell[0] += w->step[0];
        move = w->index_step[0];
    } else if (w->t_next[1] < w->t_next[2]) {
        t_next = w->t_next[1];
        w->t_next[1] += w->t_delta[1];
        out = --w->left[1] < 0;
        w->cell[1] += w->step[1];
        move = w->index_step[1];
    } else {
        t_next = w->t_next[2];
        w->t_next[2] += w->t_delta[2];
        out = --w->left[2] < 0;
        w->cell[2] += w->step[2];
        move = w->index_step[2];
    }
    float t_leave = t_next < w->t_end ? t_next : w->t_end;
    *index = w->index;
    *t0 = w->t;
    *t1 = t_leave;
    w->t = t_leave;
    if (out)
        w->t_end = t_leave; /* left the box: the cell and index past it are not used */
    else
        w->index = (size_t)((ptrdiff_t)w->index + move);
    return true;
}

/* A ray's piece inside one voxel: the voxel's density and extinction, the ray parameters
 * where the ray enters and leaves it, the voxel's index. */
typedef struct MediumPiece {
    float density, sigma;
    float t0, t1;
    size_t cell;
} MediumPiece;

/* The next piece of the walk, which began on `medium`; false when the walk is over. Pieces
 * of empty voxels are yielded too (density 0), so a caller may stop on them. */
static inline bool medium_walk_next(VoxelWalk *walk, const Medium *medium, MediumPiece *piece)
{
    if (!voxel_walk_next(walk, &piece->cell, &piece->t0, &piece->t1))
        return false;
    piece->density = medium->density[piece->cell];
    piece->sigma = piece->density * medium->sigma_per_density;
    return true;
}

/* One value (channels values) per voxel of a medium: the sun's optical depth, nishita's
 * scattered light J_ms, full's phase-weighted radiance. */
typedef struct VoxelField {
    float *value;              /* owned; [voxel][channel], the grid's order */
    int channels;
} VoxelField;

/* A field of zeros for every voxel of `medium`; false when out of memory. */
bool voxel_field_create(VoxelField *field, const Medium *medium, int channels);
void voxel_field_free(VoxelField *field);

/* Optical depth ∫σ ds along origin + t·dir, t ∈ [t_min, t_max], dir normalised. */
double medium_optical_depth(const Medium *volume, vec3s origin, vec3s dir, float t_min,
                            float t_max);

/* Walks from origin along dir (normalised) until the optical depth `target` is used up:
 * true, with the distance in *t_hit (and the voxel's index in *index when not NULL), when
 * that happens inside the grid; false when the ray leaves it first. Exact for the
 * piecewise-constant voxels (regular tracking): no majorant, no rejected events. */
bool medium_free_path(const Medium *volume, vec3s origin, vec3s dir, double target,
                      float *t_hit, size_t *index);

#endif
