/* vdb.h — density grids in OpenVDB files (.vdb), behind a C interface (vdb.cpp, the
 * project's only C++, on Debian's libopenvdb).
 *
 * Reading: the float grid named "density", else the first float grid of the file (what
 * Blender, Houdini and EmberGen write for fog volumes). Its active voxels' bounding box
 * becomes the dense grid, x fastest as in a density file; inactive voxels read as the
 * background. Values must lie in [0, 1] and be finite (SPEC §4), and the box must fit
 * the grid limits — checked before anything is allocated. The index-to-world transform
 * must be linear, uniform and unrotated (a clear refusal otherwise): its voxel size and
 * the world position of the box's first voxel come back in VdbPlacement, for the record;
 * the parameter file's position and voxel size place the grid in the renderer, as for a
 * text file, so one grid renders the same from either format, bit for bit.
 *
 * Writing: one float grid named "density", voxels whose density is 0 left inactive, the
 * transform a uniform scale by voxel_size and a translation to the origin, written
 * through atomic_file.h.
 */
#ifndef CLOUD_VDB_H
#define CLOUD_VDB_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "diag.h"
#include "grid.h"

typedef struct VdbPlacement {
    char grid_name[64];   /* the grid read, or written */
    double voxel_size;    /* world units per voxel */
    double origin[3];     /* world position of voxel (0,0,0)'s centre */
} VdbPlacement;

/* Whether the first bytes are an OpenVDB file's magic number (" BDV"). */
int vdb_has_magic(const unsigned char *bytes, size_t length);

CloudStatus vdb_load_density(const char *path, VoxelGrid *out, VdbPlacement *placement, Diagnostic *d);

CloudStatus vdb_save_density(const VoxelGrid *grid, const char *path, const VdbPlacement *placement,
                             Diagnostic *d);

#ifdef __cplusplus
}
#endif

#endif
