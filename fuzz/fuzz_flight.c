/* Fuzz target: moving the viewer — the command line's key sequences, cameras and camera
 * paths (flight.h), then scene_update with those keys and scene_cloud_weights at every
 * step, on a small scene made once per process (no GL: nothing is drawn).
 *
 * Input: line 1 a --keys sequence, line 2 a --camera value, the rest a --path file; the
 * first byte of line 1, when it is a digit, picks the time step (0 → 1/30 s … 9 → 10 s,
 * --step's range). Asserts the contract: whatever is accepted keeps the viewer valid
 * (viewer_problem), and every weight is finite, within [0, 1], summing to 1 or less. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flight.h"
#include "image.h"
#include "scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static Scene scene;
static int scene_ready;
static char folder[256];

static void remove_fixture(void)
{
    if (scene_ready)
        scene_free(&scene);
    char command[400];
    snprintf(command, sizeof command, "rm -rf '%s'", folder);
    if (folder[0] && system(command) != 0)
        fprintf(stderr, "fuzz_flight: could not remove %s\n", folder);
}

static void write_text(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", folder, name);
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0)
        abort();
}

static void write_picture(const char *name)
{
    unsigned char rgba[2 * 2 * 4] = {200, 200, 200, 255, 100, 100, 100, 128, 0, 0, 0, 0, 50, 60, 70, 255};
    char path[512];
    Diagnostic d;
    snprintf(path, sizeof path, "%s/%s", folder, name);
    if (image_write_png_bytes(rgba, 2, 2, path, &d) != CLOUD_OK)
        abort();
}

/* A terrain of 17² points 16 apart and two clouds of 8 views, from below and above. */
static void make_scene(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(folder, sizeof folder, "%s/fuzz_flight-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(folder))
        abort();
    atexit(remove_fixture);
    char manifest[4096] = "view set\ncloud \"c.txt\" position <0, 0, 0> size <40, 20, 40>\n"
                          "light vector <1, -2, 1>\n";
    for (int k = 0; k < 8; k++) {
        char name[32], line[160];
        snprintf(name, sizeof name, "v%d.png", k);
        write_picture(name);
        snprintf(line, sizeof line, "view \"%s\" azimuth %d elevation 5 distance 100 width 60 height 60\n", name,
                 45 * k);
        strcat(manifest, line);
    }
    write_picture("below.png");
    write_picture("above.png");
    write_picture("shadow.png");
    strcat(manifest, "below \"below.png\" azimuth 0 elevation -90 distance 100 width 60 height 60\n"
                     "above \"above.png\" azimuth 0 elevation 90 distance 100 width 60 height 60\n"
                     "shadow \"shadow.png\" ground 0 x -30 to 30 z -30 to 30\n");
    write_text("c.views", manifest);
    write_text("w.scene", "scene\nterrain size 17 spacing 16 height 20 seed 1\nsun <1, -2, 1>\n"
                          "observer <100, 20, 10> heading 10 pitch 5\n"
                          "cloud c.views position <128, 150, 128>\ncloud c.views position <40, 90, 200>\n");
    char path[512];
    Diagnostic d;
    snprintf(path, sizeof path, "%s/w.scene", folder);
    if (scene_load(&scene, path, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        abort();
    }
    scene_ready = 1;
}

static void check_state(void)
{
    if (viewer_problem(&scene.viewer) != NULL || !isfinite(scene.cloud_offset[0]) ||
        !isfinite(scene.cloud_offset[1]))
        abort();
    float eye[3];
    scene_eye(&scene, eye);
    if (!isfinite(eye[0]) || !isfinite(eye[1]) || !isfinite(eye[2]))
        abort();
    for (size_t c = 0; c < scene.cloud_count; c++) {
        int k0, k1, below;
        double w0, w1, vertical;
        scene_cloud_weights(&scene, c, &k0, &k1, &w0, &w1, &vertical, &below);
        if (!(w0 >= 0.0 && w0 <= 1.0 && w1 >= 0.0 && w1 <= 1.0 && vertical >= 0.0 && vertical <= 1.0) ||
            !(w0 + w1 + vertical <= 1.0 + 1e-9) || k0 < 0 || k1 < 0 || k0 >= 8 || k1 >= 8)
            abort();
    }
}

/* Copies [start, end) of the input into a NUL-terminated string. */
static char *slice(const uint8_t *data, size_t start, size_t end)
{
    char *s = malloc(end - start + 1);
    if (!s)
        abort();
    memcpy(s, data + start, end - start);
    s[end - start] = '\0';
    return s;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!scene_ready)
        make_scene();
    size_t first = 0, second;
    while (first < size && data[first] != '\n')
        first++;
    second = first < size ? first + 1 : size;
    while (second < size && data[second] != '\n')
        second++;
    char *keys = slice(data, 0, first);
    char *camera = slice(data, first < size ? first + 1 : size, second);
    size_t rest = second < size ? second + 1 : size;

    static const double steps[10] = {1.0 / 30, 0.001, 0.1, 0.25, 0.5, 1, 2, 4, 7.5, 10};
    double dt = keys[0] >= '0' && keys[0] <= '9' ? steps[keys[0] - '0'] : steps[0];
    const Viewer start = scene.viewer;
    const double offset[2] = {scene.cloud_offset[0], scene.cloud_offset[1]};

    const char *why = NULL;
    if (viewer_parse_camera(camera, &scene.viewer, &why)) {
        check_state();
    } else if (why == NULL) {
        abort(); /* a refusal says why */
    }
    KeyStep *key_steps = NULL;
    size_t count = 0;
    if (flight_keys_parse(keys[0] >= '0' && keys[0] <= '9' ? keys + 1 : keys, &key_steps, &count)) {
        long budget = 2000; /* the steps replayed per input: enough to cross the terrain */
        for (size_t i = 0; i < count && budget > 0; i++)
            for (int r = 0; r < key_steps[i].steps && budget > 0; r++, budget--) {
                int held[KEY_COUNT] = {0};
                if (key_steps[i].key >= 0)
                    held[key_steps[i].key] = 1;
                scene_update(&scene, held, dt);
                check_state();
            }
        free(key_steps);
    }
    Viewer *frames = NULL;
    size_t frame_count = 0;
    Diagnostic d;
    diag_clear(&d);
    if (flight_path_parse("fuzz.path", (const char *)data + rest, size - rest, &frames, &frame_count, &d) ==
        CLOUD_OK) {
        for (size_t f = 0; f < frame_count; f++) {
            scene.viewer = frames[f];
            check_state();
        }
        free(frames);
    } else if (frames != NULL || d.message[0] == '\0') {
        abort();
    }
    scene.viewer = start;
    scene.cloud_offset[0] = offset[0];
    scene.cloud_offset[1] = offset[1];
    free(keys);
    free(camera);
    return 0;
}
