/* scatter.c — the pattern convolution (see scatter.h). */
#include "scatter.h"

#include <math.h>
#include <stdlib.h>

/* Per voxel row, the x-range of voxels with density > 0 (lo > hi: none). */
typedef struct RowSpan {
    int lo, hi;
} RowSpan;

static RowSpan *occupied_rows(const VoxelGrid *grid)
{
    size_t rows = (size_t)grid->ny * (size_t)grid->nz;
    RowSpan *span = malloc(rows * sizeof *span);
    if (!span)
        return NULL;
    for (size_t r = 0; r < rows; r++) {
        const float *row = grid->density + r * (size_t)grid->nx;
        int lo = 0, hi = grid->nx - 1;
        while (lo <= hi && row[lo] <= 0.0f)
            lo++;
        while (hi >= lo && row[hi] <= 0.0f)
            hi--;
        span[r].lo = lo;
        span[r].hi = hi;
    }
    return span;
}

CloudStatus scatter_compute(const Medium *volume, const VoxelField *sun,
                            const ReferencePattern *pattern, double albedo, int order,
                            VoxelField *out_jms, Diagnostic *d)
{
    const VoxelGrid *grid = volume->grid;
    const int nx = grid->nx, ny = grid->ny, nz = grid->nz;
    size_t count = grid_voxel_count(grid);
    out_jms->value = NULL;
    float *source = malloc(count * sizeof *source);
    VoxelField field;
    float *jms = voxel_field_create(&field, volume, 1) ? field.value : NULL;
    float *weights = malloc(pattern_cell_count(pattern) * sizeof *weights);
    RowSpan *span = occupied_rows(grid);
    if (!source || !jms || !weights || !span) {
        free(source);
        free(jms);
        free(weights);
        free(span);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the scattering pass");
    }
    size_t cells = pattern_cell_count(pattern);
    for (size_t c = 0; c < cells; c++)
        weights[c] = pattern->w2[c] + (order >= 3 ? pattern->w3[c] : 0.0f);

    const float scatter = (float)albedo * volume->sigma_per_density;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                size_t v = grid_index(grid, i, j, k);
                float rho = grid->density[v];
                source[v] = rho > 0.0f ? scatter * rho * expf(-sun->value[v]) : 0.0f;
            }

    const int h = pattern->half, size = pattern->size;
    const int rows = ny * nz;
#pragma omp parallel for schedule(dynamic, 4)
    for (int row = 0; row < rows; row++) {
        RowSpan target = span[row];
        if (target.lo > target.hi)
            continue;
        int j = row % ny, k = row / ny;
        float *dst = jms + (size_t)row * (size_t)nx;
        for (int dz = -h; dz <= h; dz++) {
            int sk = k + dz;
            if (sk < 0 || sk >= nz)
                continue;
            for (int dy = -h; dy <= h; dy++) {
                int sj = j + dy;
                if (sj < 0 || sj >= ny)
                    continue;
                RowSpan src_span = span[sj + ny * sk];
                if (src_span.lo > src_span.hi)
                    continue;
                const float *src = source + ((size_t)sj + (size_t)ny * (size_t)sk) * (size_t)nx;
                const float *w = weights + (size_t)(h) + (size_t)size * ((size_t)(dy + h) + (size_t)size * (size_t)(dz + h));
                for (int dx = -h; dx <= h; dx++) {
                    float wd = w[dx];
                    int lo = target.lo > src_span.lo - dx ? target.lo : src_span.lo - dx;
                    int hi = target.hi < src_span.hi - dx ? target.hi : src_span.hi - dx;
                    for (int i = lo; i <= hi; i++)
                        dst[i] += wd * src[i + dx];
                }
            }
        }
        /* Empty voxels in the row's range carry no emission; keep them zero. */
        for (int i = target.lo; i <= target.hi; i++)
            if (grid->density[(size_t)row * (size_t)nx + (size_t)i] <= 0.0f)
                dst[i] = 0.0f;
    }
    free(source);
    free(weights);
    free(span);
    *out_jms = field;
    return CLOUD_OK;
}

