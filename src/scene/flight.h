/* flight.h — where the viewer may stand and how the command line moves it: cameras
 * (--camera), camera paths (--path files) and key sequences (--keys), parsed and checked
 * here so that no NaN, infinity or out-of-range value reaches the terrain lookup or the
 * GL matrices (docs/internals.md, "Values after parsing").
 *
 * A viewer is valid when x and z lie within ±CLOUD_WORLD_MAX (the terrain clamps them to
 * its extent when moving), the eye height within [0, CLOUD_WORLD_MAX], the heading within
 * ±CLOUD_WORLD_MAX degrees and the pitch within [−89, 89]; all finite.
 */
#ifndef CLOUD_FLIGHT_H
#define CLOUD_FLIGHT_H

#include <stddef.h>

#include "diag.h"
#include "scene.h"

#define FLIGHT_PITCH_MAX 89.0
enum {
    FLIGHT_PATH_MAX_BYTES = 1 << 24,  /* a --path file */
    FLIGHT_PATH_MAX_FRAMES = 1000000,
    FLIGHT_KEYS_MAX_STEPS = 100000,   /* per key of a --keys sequence */
    FLIGHT_KEYS_MAX_TOTAL = 1000000   /* all keys of a sequence together */
};

/* NULL when v is valid, else what is wrong with it ("the pitch must be ..."). */
const char *viewer_problem(const Viewer *v);

/* "X,Z,EYE,HEADING,PITCH" → *out. On failure, *why says what is wrong; *out unchanged. */
int viewer_parse_camera(const char *text, Viewer *out, const char **why);

/* A camera path: one frame per line "X Z EYE HEADING PITCH", '#' starts a comment, blank
 * lines are skipped. Errors name path:line:col. *frames is owned by the caller. */
CloudStatus flight_path_parse(const char *path, const char *text, size_t length, Viewer **frames,
                              size_t *count, Diagnostic *d);

/* Reads a --path file (text_file.h rules: no devices, bounded size) and parses it. */
CloudStatus flight_path_load(const char *path, Viewer **frames, size_t *count, Diagnostic *d);

typedef struct KeyStep {
    int key;   /* SceneKey, or −1 for wait */
    int steps; /* 1..FLIGHT_KEYS_MAX_STEPS */
} KeyStep;

/* "up:30,left:10,f1:5,wait:3": keys up down left right pageup pagedown home end f1-f4
 * wait, each with an optional step count. Returns 1 and an owned array on success, 0 on
 * a malformed sequence (or no memory). */
int flight_keys_parse(const char *text, KeyStep **out, size_t *count);

#endif
