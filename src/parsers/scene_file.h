/* scene_file.h — the scene file of the fly-through `cloudscene` (`.scene`, SPEC §8) and
 * its parser.
 *
 * Grammar: grammars/scene.ebnf (the project's own format; there is no thesis grammar).
 * A scene is a terrain (the thesis' regular height grid), the sun, a few optional
 * settings (window, observer, sky colours) and any number of clouds, each a view-set
 * manifest (grammars/viewset.ebnf) placed at a world position. World units are those of
 * the terrain's spacing; the terrain spans x and z from 0 to (size - 1) * spacing, y up.
 */
#ifndef CLOUD_SCENE_FILE_H
#define CLOUD_SCENE_FILE_H

#include <stddef.h>

#include "diag.h"

typedef struct SceneCloud {
    char *manifest;        /* view-set manifest as written; owned */
    char *manifest_path;   /* relative to the scene file's folder; owned */
    double position[3];    /* world position of the cloud's centre */
    int line;              /* where `cloud` stands, for messages */
} SceneCloud;

/* The sky of a scene: the thesis' painted gradient, or a physical sky (SPEC §10: one world,
 * every pixel the tone-mapped radiance of it). */
typedef enum SceneSkyKind {
    SCENE_SKY_GRADIENT = 0,  /* sky horizon … zenith … (default; today's look) */
    SCENE_SKY_UNIFORM,       /* sky uniform <r,g,b> [below <r,g,b>] */
    SCENE_SKY_PREETHAM       /* sky preetham turbidity T [scale S] [below <r,g,b>] */
} SceneSkyKind;

typedef struct SceneDesc {
    int terrain_size;          /* grid points per side, 2..1025 */
    double terrain_spacing;    /* world units between grid points, > 0 */
    double height_scale;       /* world units per unit of the thesis' height formula, >= 0, default 40 */
    unsigned terrain_seed;     /* default 1 */
    double light_vector[3];    /* direction sunlight travels; y < 0 */
    int window_width, window_height;   /* default 1280 x 720; 16..16384 */
    double observer[3];        /* x and z on the terrain; y = eye height above the terrain, >= 0;
                                  default <0, 0, 0> (not checked against the terrain's extent) */
    double heading_deg;        /* default 0: looking along +z; positive turns towards +x */
    double pitch_deg;          /* default 0; -89..89, positive looks up */
    double sky_horizon[3], sky_zenith[3]; /* colours in [0,1]; defaults (0.75,0.85,0.95) and (0.25,0.45,0.8) */
    /* One world (SPEC §10); sun colour, ground albedo and exposure need a physical sky. */
    SceneSkyKind sky_kind;     /* SCENE_SKY_GRADIENT */
    double sky_radiance[3];    /* uniform: radiance per steradian in units of the sun's irradiance */
    double sky_below[3];       /* radiance from below the horizon, both physical skies; 0 */
    double sky_turbidity;      /* preetham: 1.7..10, 3 */
    double sky_scale;          /* preetham: radiance per kcd/m², 0.01 (as cloudrender) */
    double sun_colour[3];      /* RGB factors of the sun's irradiance, (1, 1, 1) */
    double ground_albedo[3];   /* Lambertian terrain, in [0,1], (0.2, 0.3, 0.12) */
    double exposure_ev;        /* the tone map's stops, -64..64, 0 */
    SceneCloud *clouds;        /* owned; NULL when there are none */
    size_t cloud_count;
} SceneDesc;

enum { SCENE_MAX_CLOUDS = 1000, SCENE_MAX_FILE_BYTES = 1 << 20 };

/* Defaults; terrain_size 0 (required item), spacing and light vector 0, no clouds. */
void scene_desc_init(SceneDesc *s);

/* Parses `text` shown as `path` in messages; the manifests are taken relative to path's
 * folder ("." for "-" and "<stdin>"). On failure *out is empty (as scene_desc_init leaves
 * it, clouds NULL) and d holds the first error. */
CloudStatus scene_desc_parse(const char *path, const char *text, size_t length, SceneDesc *out, Diagnostic *d);

/* Reads `path` ("-" = standard input) and parses it. */
CloudStatus scene_desc_load(const char *path, SceneDesc *out, Diagnostic *d);

/* Frees the clouds and their names and leaves *s empty; s may be NULL. */
void scene_desc_free(SceneDesc *s);

#endif
