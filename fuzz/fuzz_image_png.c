/* Fuzz target: reading PNG pictures, through both readers that take one (image_read,
 * which recognises the format by its first bytes, and image_read_png_bytes, the
 * textures' reader). The input goes to a per-process temporary file (fuzz_files.h).
 *
 * The contract checked: on CLOUD_OK a picture of 1..FUZZ_IMAGE_MAX_SIDE pixels per side
 * with its pixels allocated (and, from image_read, finite premultiplied values with alpha
 * in [0,1]); on failure an empty result and a message. Both readers must agree on a
 * file with the PNG signature. Everything is freed, so a leak is a finding.
 * An input whose chunk checksums are wrong is read a second time with them made right
 * (fuzz_png_fix_crcs), so mutations reach what libpng checks after the CRC. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_files.h"
#include "image.h"

/* The per-side cap a reader may return (CLOUD_IMAGE_MAX_SIDE of the resource policy). */
#ifndef FUZZ_IMAGE_MAX_SIDE
#define FUZZ_IMAGE_MAX_SIDE 16384
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int side_ok(int n)
{
    return n >= 1 && n <= FUZZ_IMAGE_MAX_SIDE;
}

static void read_both(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file_with("fuzz_image_png", data, size);
    static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    int is_png = size >= 8 && memcmp(data, png_magic, 8) == 0;

    Image image;
    Diagnostic diag;
    memset(&image, 0xA5, sizeof image); /* the reader must set every field */
    CloudStatus read_status = image_read(path, &image, &diag);
    if (read_status == CLOUD_OK) {
        if (!side_ok(image.width) || !side_ok(image.height) || !image.rgba)
            abort();
        if (is_png) {
            size_t n = (size_t)image.width * (size_t)image.height;
            for (size_t i = 0; i < n; i++) {
                const float *p = image.rgba + 4 * i;
                if (!(p[3] >= 0.0f && p[3] <= 1.0f))
                    abort();
                for (int c = 0; c < 3; c++)
                    if (!(p[c] >= 0.0f && isfinite(p[c])))
                        abort();
            }
        }
    } else if (image.rgba != NULL || image.width != 0 || image.height != 0 ||
               diag.message[0] == '\0') {
        abort();
    }

    int width = -1, height = -1;
    unsigned char *rgba = (unsigned char *)&width; /* must be overwritten */
    CloudStatus bytes_status = image_read_png_bytes(path, &width, &height, &rgba, &diag);
    if (bytes_status == CLOUD_OK) {
        if (!side_ok(width) || !side_ok(height) || !rgba)
            abort();
        /* every byte is there (ASan sees a short buffer) */
        volatile unsigned sum = 0;
        size_t n = (size_t)width * (size_t)height * 4;
        sum += rgba[0];
        sum += rgba[n - 1];
        (void)sum;
    } else if (rgba != NULL || width != 0 || height != 0 || diag.message[0] == '\0') {
        abort();
    }

    /* One file, one verdict: both readers read it as a PNG through libpng. */
    if (is_png) {
        if ((read_status == CLOUD_OK) != (bytes_status == CLOUD_OK))
            abort();
        if (read_status == CLOUD_OK && (image.width != width || image.height != height))
            abort();
    }
    free(rgba);
    image_free(&image);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_both(data, size);
    if (size < 8)
        return 0;
    uint8_t *fixed = malloc(size);
    if (!fixed)
        abort();
    memcpy(fixed, data, size);
    if (fuzz_png_fix_crcs(fixed, size) > 0)
        read_both(fixed, size);
    free(fixed);
    return 0;
}
