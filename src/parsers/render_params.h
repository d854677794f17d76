/* render_params.h — the render parameters (`.render`, SPEC §5) and their parser.
 *
 * Grammar: grammars/render.ebnf (thesis appendix B.2 plus this project's optional
 * extensions, which follow the thesis items in any order). World units are voxel edges;
 * `voxel_size_m` says how many metres one is.
 */
#ifndef CLOUD_RENDER_PARAMS_H
#define CLOUD_RENDER_PARAMS_H

#include <stddef.h>
#include <stdint.h>

#include "diag.h"

typedef enum RenderMethod {
    RENDER_METHOD_NISHITA = 0, /* the thesis method (default) */
    RENDER_METHOD_PATHTRACE,   /* Monte-Carlo ground truth */
    RENDER_METHOD_FULL         /* fast full multiple scattering */
} RenderMethod;

/* Bits of RenderParams.set: which optional items the file gave, so a command line
 * option can tell "the file said so" from "the default". */
enum {
    RENDER_SET_VOXEL_SIZE = 1u << 0,
    RENDER_SET_EXTINCTION = 1u << 1,
    RENDER_SET_ASYMMETRY = 1u << 2,
    RENDER_SET_MIE_WEIGHT = 1u << 3,
    RENDER_SET_ALBEDO = 1u << 4,
    RENDER_SET_UP_VECTOR = 1u << 5,
    RENDER_SET_METHOD = 1u << 6,
    RENDER_SET_ORDER = 1u << 7,
    RENDER_SET_PATTERN_SIZE = 1u << 8,
    RENDER_SET_SAMPLES = 1u << 9,
    RENDER_SET_SEED = 1u << 10,
    RENDER_SET_EXPOSURE = 1u << 11,
    RENDER_SET_OUTPUT = 1u << 12,
    RENDER_SET_SKY = 1u << 13,
    RENDER_SET_SUN_COLOUR = 1u << 14,
    RENDER_SET_PHOTONS = 1u << 15,
    RENDER_SET_LIQUID_WATER = 1u << 16,   /* with RENDER_SET_DROPLET_RADIUS, sets the extinction */
    RENDER_SET_DROPLET_RADIUS = 1u << 17,
    RENDER_SET_PIXEL_SAMPLES = 1u << 18,
    RENDER_SET_BACKGROUND = 1u << 19
};

typedef enum SkyKind {
    SKY_NONE = 0,   /* sunlight only (the thesis) */
    SKY_UNIFORM,    /* a sky of one radiance over the upper hemisphere, another below */
    SKY_PREETHAM    /* Preetham, Shirley & Smits (1999): clear daylight of a turbidity */
} SkyKind;

typedef struct RenderParams {
    char *data_file;               /* as written in the file; owned */
    char *data_path;               /* data_file relative to the parameter file's folder; owned */
    double cloud_position[3];      /* world position of the grid's centre */
    double observer[3];
    double view_direction[3];      /* not normalised; never zero */
    double light_vector[3];        /* direction sunlight travels; not normalised; never zero */
    double picture_plane_distance; /* > 0, world units */
    double pixel_distance;         /* > 0, world units */
    int width, height;             /* pixels, 1..RENDER_MAX_RESOLUTION */

    /* Extensions, with their defaults. */
    double voxel_size_m;           /* 10 */
    double extinction_per_km;      /* β, 16.33; or 1500·W/R from the two below */
    double liquid_water_g_m3;      /* W, liquid water content at density 1; 0: not given */
    double droplet_radius_um;      /* R, effective droplet radius; 0: not given */
    double asymmetry;              /* g of the Mie (Cornette–Shanks) part, 0.75; |g| < 1 */
    double mie_weight;             /* 0.95; the rest is Rayleigh */
    double albedo;                 /* single-scattering albedo, 1 */
    double up_vector[3];           /* (0,1,0); never zero */
    RenderMethod method;           /* nishita */
    int order;                     /* highest scattering order, 3; 0 = unlimited */
    int pattern_size;              /* odd, 11 */
    int samples_per_pixel;         /* path tracing, 64 */
    int pixel_samples;             /* rays per pixel, stratified over it (box filter); 1: its centre */
    int background_sky;            /* 1: one picture is put over its sky (cloudrender --background
                                      sky); 0: the cloud alone, premultiplied over black */
    uint32_t seed;                 /* path tracing, 1 */
    double exposure_ev;            /* PNG tone mapping, 0 */
    char *output;                  /* output name relative to the parameter file's folder, or NULL; owned */
    double sun_colour[3];          /* RGB factors of the sun's irradiance, (1, 1, 1) */
    SkyKind sky;                   /* SKY_NONE */
    double sky_radiance[3];        /* RGB radiance of the sky (directions with y > 0), in units
                                      of the sun's irradiance per steradian; 0 */
    double ground_radiance[3];     /* RGB radiance from below the horizon (y < 0), 0 */
    double sky_turbidity;          /* Preetham: 2 (very clear) .. 10 (hazy), 3 */
    double sky_scale;              /* Preetham: radiance per kcd/m² of sky luminance, in units of
                                      the sun's irradiance per steradian: 1/100, as if the sun
                                      gave 100 000 lux */
    long long photons;             /* method full: photons traced from sun and sky,
                                      RENDER_DEFAULT_PHOTONS */
    unsigned set;                  /* RENDER_SET_* bits */
} RenderParams;

enum {
    RENDER_PARAMS_MAX_FILE_BYTES = 1 << 20,
    RENDER_MAX_RESOLUTION = 16384,   /* per side */
    RENDER_MAX_PATTERN_SIZE = 63,
    RENDER_MAX_PIXEL_SAMPLES = 1024
};
#define RENDER_DEFAULT_PHOTONS 1600000LL
#define RENDER_MAX_PHOTONS 1000000000000LL

/* Defaults for everything (the thesis items zero, no file names). */
void render_params_init(RenderParams *params);

/* Parses `text` shown as `path` in messages; the data file (and output) are taken
 * relative to path's folder. On failure *out is empty and d holds the first error. */
CloudStatus render_params_parse(const char *path, const char *text, size_t length,
                                RenderParams *out, Diagnostic *d);

/* Reads `path` ("-" for standard input, names then relative to ".") and parses it. */
CloudStatus render_params_load(const char *path, RenderParams *out, Diagnostic *d);

/* Frees the owned strings; params may be NULL. */
void render_params_free(RenderParams *params);

/* "nishita", "pathtrace", "full". */
const char *render_method_name(RenderMethod method);

#endif
