/* Fuzz target: the density loader chosen by content (grid_load) on arbitrary bytes in a
 * file — an OpenVDB file when they begin with its magic (vdb.h: read in a child process
 * that caps memory and time, so OpenVDB's own trust in its lengths costs a clean error),
 * else the text form. Asserts the contract: a grid within the limits and of densities in
 * [0,1], or an empty grid and a message. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_files.h"
#include "grid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int fd = -1;
static char path[512];

static void remove_file(void)
{
    if (path[0])
        unlink(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fd < 0) {
        snprintf(path, sizeof path, "%s/fuzz_vdb-XXXXXX", fuzz_tmp_root());
        fd = mkstemp(path);
        if (fd < 0)
            abort();
        atexit(remove_file);
    }
    fuzz_rewrite_fd(fd, data, size);
    VoxelGrid grid;
    Diagnostic d;
    diag_clear(&d);
    if (grid_load(path, &grid, &d) == CLOUD_OK) {
        size_t n = grid_voxel_count(&grid);
        if (grid.nx < 1 || grid.ny < 1 || grid.nz < 1 || n > GRID_MAX_VOXELS)
            abort();
        for (size_t i = 0; i < n; i++)
            if (!(grid.density[i] >= 0.0f && grid.density[i] <= 1.0f))
                abort();
        grid_free(&grid);
    } else if (grid.density != NULL || d.message[0] == '\0') {
        abort();
    }
    return 0;
}
