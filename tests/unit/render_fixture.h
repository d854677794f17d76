/* render_fixture.h — small helpers the renderer tests share: triples and uniform grids. */
#ifndef CLOUD_TEST_RENDER_FIXTURE_H
#define CLOUD_TEST_RENDER_FIXTURE_H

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

#endif
