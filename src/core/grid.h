/* grid.h — the voxel density grid and its text file (SPEC §4).
 *
 * Values are densities ρ ∈ [0,1], one float per voxel, x fastest, then y, then z:
 * voxel (i,j,k) is density[i + nx·(j + ny·k)]. The text form is the thesis' exchange
 * format: nx, ny, nz on the first three lines, then nx·ny·nz values, one per line.
 * Values are written with 9 significant digits ("%.9g"), which reads back to exactly
 * the same float; 0 and 1 are written as "0" and "1".
 */
#ifndef CLOUD_GRID_H
#define CLOUD_GRID_H

#include <stddef.h>
#include <stdio.h>

#include "diag.h"

typedef struct VoxelGrid {
    int nx, ny, nz;
    float *density; /* owned; nx·ny·nz values */
} VoxelGrid;

/* Limits a grid file is checked against before anything is allocated. */
#define GRID_MAX_DIMENSION 65536
#define GRID_MAX_VOXELS ((size_t)1 << 31)

/* A zeroed grid of nx·ny·nz voxels (each ≥ 1, within the limits). */
CloudStatus grid_init(VoxelGrid *grid, int nx, int ny, int nz, Diagnostic *d);

/* Frees the values; grid may be NULL or already freed. */
void grid_free(VoxelGrid *grid);

static inline size_t grid_voxel_count(const VoxelGrid *grid)
{
    return (size_t)grid->nx * (size_t)grid->ny * (size_t)grid->nz;
}

static inline size_t grid_index(const VoxelGrid *grid, int i, int j, int k)
{
    return (size_t)i + (size_t)grid->nx * ((size_t)j + (size_t)grid->ny * (size_t)k);
}

/* Writes the text form to an open stream. Fails only when the stream does. */
CloudStatus grid_write_text(const VoxelGrid *grid, FILE *stream, const char *shown_path,
                            Diagnostic *d);

/* Writes the text form to `path` ("-": standard output) through a temporary file, so
 * a failure leaves nothing under `path`. */
CloudStatus grid_save_text(const VoxelGrid *grid, const char *path, Diagnostic *d);

/* Reads and validates the text form: three positive dimensions within the limits,
 * exactly nx·ny·nz numbers in [0,1] (no NaN, no infinities, nothing after them).
 * `size_hint` is the stream's size in bytes when known (a regular file), else -1: with
 * it, a header that promises more values than the file can hold is refused before
 * any allocation. Errors carry line and column. On failure *out is empty. */
CloudStatus grid_read_text(FILE *stream, const char *shown_path, long long size_hint,
                           VoxelGrid *out, Diagnostic *d);

/* Opens `path` ("-": standard input) and reads it with grid_read_text. */
CloudStatus grid_load_text(const char *path, VoxelGrid *out, Diagnostic *d);

/* Reads a grid in whichever format the file's content is: an OpenVDB file (its magic
 * number; vdb.h) or the text form. Standard input and FIFOs are read as text. This is
 * what the programs call: a new volume format is one reader and one line here. */
CloudStatus grid_load(const char *path, VoxelGrid *out, Diagnostic *d);

typedef struct GridSummary {
    size_t voxel_count;
    size_t occupied_count;   /* voxels with ρ > 0 */
    float min_density, max_density;
    double mean_density;     /* over all voxels */
    double mean_occupied;    /* over occupied voxels; 0 when none */
    double total_density;    /* Σρ, the cloud's "mass" in voxel units */
    int occupied_min[3];     /* bounding box of the occupied voxels, inclusive */
    int occupied_max[3];     /* (all −1 when the grid is empty) */
} GridSummary;

GridSummary grid_summarize(const VoxelGrid *grid);

#endif
