/* Fuzz target: the density file reader, fed through a memory stream both with and
 * without a size hint (the two paths of grid_read_text). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "grid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void read_once(const uint8_t *data, size_t size, long long size_hint)
{
    if (size == 0)
        return; /* fmemopen refuses empty buffers on some libcs */
    FILE *stream = fmemopen((void *)(uintptr_t)data, size, "rb");
    if (!stream)
        return;
    VoxelGrid grid;
    Diagnostic diag;
    if (grid_read_text(stream, "fuzz.txt", size_hint, &grid, &diag) == CLOUD_OK) {
        size_t n = grid_voxel_count(&grid);
        for (size_t i = 0; i < n; i++)
            if (!(grid.density[i] >= 0.0f && grid.density[i] <= 1.0f))
                abort(); /* the reader promised values in [0,1] */
        grid_free(&grid);
    } else if (grid.density != NULL || diag.message[0] == '\0') {
        abort();
    }
    fclose(stream);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_once(data, size, (long long)size);
    read_once(data, size, -1);
    return 0;
}
