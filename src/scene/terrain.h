/* terrain.h — the fly-through's ground (SPEC §8, thesis 5.1.5, eq. 5.2).
 *
 * A regular grid of size × size points, spacing world units apart, point (i, j) at
 * x = i·spacing, z = j·spacing and height
 *     h(i, j) = height_scale · ½ · sin(i/2) · cos(j/2) · (z/4 + 1),
 * z an integer 0..4 drawn per point, in raster order, from a PCG32 stream seeded with the
 * scene's terrain seed (the thesis: a generator seeded with a constant). Each cell is two
 * triangles, (i,j)(i+1,j)(i,j+1) and (i+1,j+1)(i,j+1)(i+1,j); a point's normal averages the
 * normals (y > 0) of the triangles that meet there, those with their right angle at the
 * point weighted twice.
 */
#ifndef CLOUD_TERRAIN_H
#define CLOUD_TERRAIN_H

#include <stdint.h>

#include "diag.h"

typedef struct Terrain {
    int size;
    float spacing;
    float *position; /* owned; 3 per point, i fastest */
    float *normal;   /* owned; 3 per point, unit length */
} Terrain;

CloudStatus terrain_build(Terrain *t, int size, double spacing, double height_scale, uint32_t seed,
                          Diagnostic *d);
void terrain_free(Terrain *t);

/* The triangles' own normals (y > 0), per cell (i, j) at normals[6·(j·(size − 1) + i)]: its
 * first triangle (i,j)(i+1,j)(i,j+1), then its second (i+1,j+1)(i,j+1)(i+1,j). */
void terrain_face_normals(const Terrain *t, float *normals);

/* The ground's height under (x, z), interpolated on the triangles; clamped to the grid. */
float terrain_height_at(const Terrain *t, float x, float z);

/* The extent of the grid: 0 .. (size − 1)·spacing on x and z. */
static inline float terrain_extent(const Terrain *t)
{
    return (float)(t->size - 1) * t->spacing;
}

#endif
