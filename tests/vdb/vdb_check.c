/* vdb_check — reads vdb_tool's fog sphere (`vdb_tool -sphere d=40 r=1.0 -ls2fog`) through
 * vdb.h and checks it is the sphere vdb_tool promises, then writes it as a density text
 * file for the render comparison of tests/vdb/vdb.sh.
 *   vdb_check SPHERE.vdb OUT.txt
 * The sphere: grid 'ls2fog_sphere', voxel size 1/29 (radius 1 over 29 voxels... d=40 is
 * the voxels across its narrow band), active box [-16,16]³ → 33³ voxels, density 1 deep
 * inside, falling to 0 at the edge, symmetric under the octahedral group. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../unit/check.h"
#include "vdb.h"

static float at(const VoxelGrid *g, int i, int j, int k)
{
    return g->density[grid_index(g, i, j, k)];
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fputs("usage: vdb_check SPHERE.vdb OUT.txt\n", stderr);
        return 2;
    }
    VoxelGrid g;
    VdbPlacement where;
    Diagnostic d;
    if (vdb_load_density(argv[1], &g, &where, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 1;
    }
    CHECK_STR(where.grid_name, "ls2fog_sphere");
    CHECK(g.nx == 33 && g.ny == 33 && g.nz == 33);
    CHECK(where.voxel_size > 0.0);
    /* voxel (0,0,0) of the dense grid is index (-16,-16,-16) */
    for (int a = 0; a < 3; a++)
        CHECK_NEAR(where.origin[a], -16.0 * where.voxel_size, 1e-9);
    if (g.nx == 33 && g.ny == 33 && g.nz == 33) {
        CHECK_NEAR(at(&g, 16, 16, 16), 1.0, 0.0);
        CHECK(at(&g, 0, 0, 0) == 0.0f && at(&g, 32, 32, 32) == 0.0f);
        /* symmetric: a voxel and its mirror images and axis permutations agree */
        for (int k = 0; k < 33; k++)
            for (int j = 0; j < 33; j++)
                for (int i = 0; i < 33; i++) {
                    float v = at(&g, i, j, k);
                    CHECK_NEAR(at(&g, 32 - i, j, k), v, 1e-6);
                    CHECK_NEAR(at(&g, j, i, k), v, 1e-6);
                    CHECK_NEAR(at(&g, k, j, i), v, 1e-6);
                }
        /* non-increasing from the centre outwards along an axis */
        for (int i = 17; i < 33; i++)
            CHECK(at(&g, i, 16, 16) <= at(&g, i - 1, 16, 16));
    }
    if (grid_save_text(&g, argv[2], &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        grid_free(&g);
        return 1;
    }
    grid_free(&g);
    CHECK_DONE();
}
