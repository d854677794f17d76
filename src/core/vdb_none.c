/* vdb_none.c — vdb.h in a build without OpenVDB (cmake -DCLOUD_VDB=OFF): the magic is
 * still recognised, so a .vdb file is refused by name rather than misread as text. */
#include "vdb.h"

#include <string.h>

int vdb_has_magic(const unsigned char *bytes, size_t length)
{
    return length >= 4 && memcmp(bytes, " BDV", 4) == 0;
}

CloudStatus vdb_load_density(const char *path, VoxelGrid *out, VdbPlacement *placement, Diagnostic *d)
{
    out->nx = out->ny = out->nz = 0;
    out->density = NULL;
    memset(placement, 0, sizeof *placement);
    return diag_set(d, CLOUD_ERR_IO, path, 0, 0,
                    "an OpenVDB file, and this build reads none (rebuild with libopenvdb-dev)");
}

CloudStatus vdb_save_density(const VoxelGrid *grid, const char *path, const VdbPlacement *placement,
                             Diagnostic *d)
{
    (void)grid;
    (void)placement;
    return diag_set(d, CLOUD_ERR_IO, path, 0, 0,
                    "this build writes no OpenVDB files (rebuild with libopenvdb-dev)");
}
