/* Fuzz target: loading a whole fly-through scene (scene_load): the scene file, the terrain,
 * each cloud's view-set manifest and its pictures. No GL: scene_load makes no textures.
 *
 * The input is cut into parts at each separator line "\n--8<--\n":
 *   part 0        the scene file          s.scene
 *   part 1        a view-set manifest     a.views
 *   part 2 + k    picture k (k < 8)       p0.png ... p7.png
 * written into a per-process temporary folder under these fixed names (the seeds' scene
 * names a.views, their manifest p0.png ...); a name without its part is absent, so a
 * missing file is tested too. Parts beyond the last picture are ignored. A picture's
 * chunk checksums are made right before it is written (fuzz_png_fix_crcs), so mutated
 * PNG headers reach the view set's checks; fuzz_image_png tests the checksum errors.
 *
 * The contract checked: on failure a message; on success as many clouds as the scene
 * file names, each with view weights in range. scene_free frees everything, so a leak
 * is a finding. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fuzz_files.h"
#include "scene.h"

enum { PICTURES = 8, PARTS = 2 + PICTURES };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char folder[4096];
static char names[PARTS][4096];
static int present[PARTS];

static void remove_folder(void)
{
    for (int i = 0; i < PARTS; i++)
        if (names[i][0])
            unlink(names[i]);
    if (folder[0])
        rmdir(folder);
    folder[0] = '\0';
}

static void make_folder(void)
{
    if (snprintf(folder, sizeof folder, "%s/fuzz_scene_load.XXXXXX", fuzz_tmp_root()) >=
            (int)sizeof folder ||
        !mkdtemp(folder)) {
        perror("fuzz: mkdtemp");
        abort();
    }
    atexit(remove_folder);
    int too_long = 0;
    too_long |= snprintf(names[0], sizeof names[0], "%s/s.scene", folder) >= (int)sizeof names[0];
    too_long |= snprintf(names[1], sizeof names[1], "%s/a.views", folder) >= (int)sizeof names[1];
    for (int k = 0; k < PICTURES; k++)
        too_long |= snprintf(names[2 + k], sizeof names[2 + k], "%s/p%d.png", folder, k) >=
                    (int)sizeof names[2 + k];
    if (too_long) {
        fprintf(stderr, "fuzz: temporary folder name too long: %s\n", folder);
        abort();
    }
}

/* Part i is data[0..size), or absent when data is NULL. */
static void put_part(int i, const uint8_t *data, size_t size)
{
    if (!data) {
        if (present[i] && unlink(names[i]) != 0 && errno != ENOENT) {
            perror("fuzz: unlink");
            abort();
        }
        present[i] = 0;
        return;
    }
    int fd = open(names[i], O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
    if (fd < 0) {
        perror("fuzz: open");
        abort();
    }
    if (i >= 2 && size > 0) {
        uint8_t *fixed = malloc(size);
        if (!fixed)
            abort();
        memcpy(fixed, data, size);
        fuzz_png_fix_crcs(fixed, size);
        fuzz_rewrite_fd(fd, fixed, size);
        free(fixed);
    } else {
        fuzz_rewrite_fd(fd, data, size);
    }
    close(fd);
    present[i] = 1;
}

static const uint8_t *find(const uint8_t *from, const uint8_t *end, const char *what, size_t n)
{
    while ((size_t)(end - from) >= n) {
        const uint8_t *p = memchr(from, what[0], (size_t)(end - from) - n + 1);
        if (!p)
            return NULL;
        if (memcmp(p, what, n) == 0)
            return p;
        from = p + 1;
    }
    return NULL;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char separator[] = "\n--8<--\n";
    const size_t separator_length = sizeof separator - 1;
    if (!folder[0])
        make_folder();

    const uint8_t *at = data, *end = data + size;
    for (int i = 0; i < PARTS; i++) {
        if (!at) {
            put_part(i, NULL, 0);
            continue;
        }
        const uint8_t *cut = find(at, end, separator, separator_length);
        put_part(i, at, (size_t)((cut ? cut : end) - at));
        at = cut ? cut + separator_length : NULL;
    }

    /* how many clouds the scene file names, to hold scene_load to */
    SceneDesc desc;
    Diagnostic diag;
    size_t clouds = 0;
    int parses = scene_desc_load(names[0], &desc, &diag) == CLOUD_OK;
    if (parses) {
        clouds = desc.cloud_count;
        scene_desc_free(&desc);
    }

    Scene scene;
    memset(&scene, 0xA5, sizeof scene); /* scene_load must set every field it uses */
    if (scene_load(&scene, names[0], &diag) != CLOUD_OK) {
        if (diag.message[0] == '\0')
            abort();
        return 0;
    }
    if (!parses || scene.cloud_count != clouds || (clouds && !scene.clouds))
        abort();
    for (size_t c = 0; c < scene.cloud_count; c++) {
        int k0 = -1, k1 = -1, below = -1;
        double w0 = NAN, w1 = NAN, vertical = NAN;
        scene_cloud_weights(&scene, c, &k0, &k1, &w0, &w1, &vertical, &below);
        if (k0 < 0 || k1 < 0 || (below != 0 && below != 1))
            abort();
        /* w0 + w1 = 1 - vertical, each in [0, 1], wherever the viewer stands */
        if (isfinite(w0) && isfinite(w1) && isfinite(vertical) &&
            (vertical < 0.0 || vertical > 1.0 || w0 < -1e-9 || w1 < -1e-9 ||
             fabs(w0 + w1 + vertical - 1.0) > 1e-6))
            abort();
    }
    scene_free(&scene);
    return 0;
}
