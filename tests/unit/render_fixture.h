/* render_fixture.h — small helpers the renderer tests share: triples and uniform grids. */
#ifndef CLOUD_TEST_RENDER_FIXTURE_H
#define CLOUD_TEST_RENDER_FIXTURE_H

#include <math.h>

#include "grid.h"

static inline void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

/* nx × ny × nz voxels of one density (the tests' grids are small: no allocation check). */
static inline VoxelGrid filled_grid(int nx, int ny, int nz, float density)
{
    VoxelGrid g;
    grid_init(&g, nx, ny, nz, NULL);
    for (size_t i = 0; i < grid_voxel_count(&g); i++)
        g.density[i] = density;
    return g;
}

/* A small round cloud, 24 × 12 × 24 voxels, densest (0.9) in the middle, falling off
 * linearly to 0.3 at its ellipsoidal edge. */
static inline VoxelGrid small_round_cloud(void)
{
    VoxelGrid g;
    const int n = 24;
    grid_init(&g, n, n / 2, n, NULL);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n / 2; j++)
            for (int i = 0; i < n; i++) {
                double x = (i + 0.5 - n / 2.0) / 11.0, y = (j + 0.5 - n / 4.0) / 5.5, z = (k + 0.5 - n / 2.0) / 9.0;
                double r = sqrt(x * x + y * y + z * z);
                g.density[grid_index(&g, i, j, k)] = r < 1.0 ? (float)(0.9 - 0.6 * r) : 0.0f;
            }
    return g;
}

#endif
