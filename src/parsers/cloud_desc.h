/* cloud_desc.h — the cloud description (`.cloud`, SPEC §3) and its parser.
 *
 * Grammar: grammars/cloud.ebnf (the thesis grammar of appendix B.1 and this project's
 * extensions). All coordinates are object coordinates: one unit is one voxel edge.
 */
#ifndef CLOUD_CLOUD_DESC_H
#define CLOUD_CLOUD_DESC_H

#include <stddef.h>
#include <stdint.h>

#include "diag.h"

typedef enum NoiseInterpolation {
    NOISE_INTERP_COSINE = 0, /* thesis fig. 3.6: lattice values, cosine-eased blend (default) */
    NOISE_INTERP_CUBIC,      /* thesis fig. 3.7: the four-point cubic through lattice values */
    NOISE_INTERP_GRADIENT    /* Perlin's improved gradient noise (2002), an extension */
} NoiseInterpolation;

/* Cloud-wide noise settings; the defaults are what a file without them means. */
typedef struct NoiseSettings {
    double factor_percent;             /* n in ρ' = ρ·(1 + n/100·N); 0 = no cloud-wide noise */
    uint32_t seed;                     /* default 1 */
    int octaves;                       /* default 5; 1..12 */
    double scale_voxels;               /* lattice spacing of the first octave; default 32 */
    NoiseInterpolation interpolation;  /* default cosine */
    int smoothing;                     /* 1: lattice values smoothed (thesis 3.2.2); default 0 */
} NoiseSettings;

/* The shape model (grammars/cloud.ebnf, "shape"). CLOUD_SHAPE_ELLIPSOIDS is the thesis:
 * every ellipsoid's density falls off linearly to its surface. CLOUD_SHAPE_CUMULUS moves
 * each ellipsoid's surface in and out by a multi-scale billow field (src/generator/
 * cumulus.h), cuts a flat base and makes the lowest part of the cloud wispy. */
typedef enum CloudShape {
    CLOUD_SHAPE_ELLIPSOIDS = 0, /* the default: exactly the thesis' densities */
    CLOUD_SHAPE_CUMULUS
} CloudShape;

typedef struct ShapeSettings {
    CloudShape kind;           /* default CLOUD_SHAPE_ELLIPSOIDS; the rest is read only for
                                  CLOUD_SHAPE_CUMULUS */
    double billows;            /* the surface moves by up to this fraction of each
                                  ellipsoid's radius, out and in; 0..0.5, default 0.2 */
    double lobe_size_voxels;   /* the largest lobes' size; 0 (default): 0.6 times each
                                  ellipsoid's mean semi-axis */
    double roughness;          /* amplitude ratio of successive octaves of lobes (each half
                                  the size of the last); 0.3..0.8, default 0.6 */
    int has_base;              /* 1: base_y given; 0: the lowest point of the ellipsoids */
    double base_y;             /* object y of the flat base */
    double wisps;              /* the lowest fraction of the cloud's height that is wispy
                                  (eroded, not billowed); 0..1, default 0.1 */
    double relief;             /* 0 (default): the surface moves by `billows` of the radius;
                                  > 0 (`relief`, 0.1..2): by relief x the largest lobes'
                                  size, in voxels along the normal, alike on every axis */
    double cover;              /* the fraction of lattice cells that raise a lobe; 0.1..1,
                                  default 1 (every cell: the model without `turrets`) */
    double taper;              /* the width at the base as a fraction of the ellipsoids';
                                  0.1..1, default 1 (no taper) */
    double taper_height;       /* the fraction of the height (base to top) over which the
                                  width grows back to full; 0.05..1, default 0.4 */
} ShapeSettings;

typedef struct Ellipsoid {
    double center[3];             /* object coordinates */
    double semiaxis[3];           /* > 0 */
    double center_density;        /* [0,1], default 1 */
    double border_density;        /* [0,1], default 0 */
    double noise_factor_percent;  /* this ellipsoid's own noise, default 0 */
    int line;                     /* where `ellipsoid` stands in the file, for messages */
} Ellipsoid;

typedef struct CloudDesc {
    int min[3], max[3];           /* grid spans min..max inclusive: n = max − min + 1 */
    NoiseSettings noise;
    ShapeSettings shape;
    Ellipsoid *ellipsoids;        /* owned */
    size_t ellipsoid_count;
} CloudDesc;

enum {
    CLOUD_DESC_MAX_FILE_BYTES = 16 << 20,
    CLOUD_DESC_MAX_ELLIPSOIDS = 100000,
    CLOUD_DESC_MAX_EXTENT = 4096 /* voxels per axis */
};

/* The defaults of everything optional (no ellipsoids). */
void cloud_desc_init(CloudDesc *desc);

/* Parses `text` (length bytes; need not be NUL-terminated) shown as `path` in messages.
 * On success fills *out (free with cloud_desc_free); on failure *out is empty and d
 * holds the first error with its line and column. */
CloudStatus cloud_desc_parse(const char *path, const char *text, size_t length, CloudDesc *out,
                             Diagnostic *d);

/* Reads `path` ("-" for standard input) and parses it. */
CloudStatus cloud_desc_load(const char *path, CloudDesc *out, Diagnostic *d);

/* Frees the ellipsoids; desc may be NULL. */
void cloud_desc_free(CloudDesc *desc);

#endif
