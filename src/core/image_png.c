/* image_png.c — PNG files of RGBA images, tone mapped or as bytes (see image.h).
 * PNG goes through libpng's simplified API (png_image), which never prints.
 */
#include "image.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <png.h>

#include "atomic_file.h"
#include "cloud_limits.h"
#include "image_private.h"

/* The 8-bit RGBA bytes of the PNG: tone mapped straight colour (linear = 0), or the
 * stored values clamped to [0,1] as they are (linear = 1). */
static CloudStatus write_png(const Image *image, const char *path, double exposure_ev, int linear,
                             Diagnostic *d);

CloudStatus image_write_png(const Image *image, const char *path, double exposure_ev, Diagnostic *d)
{
    return write_png(image, path, exposure_ev, 0, d);
}

CloudStatus image_write_png_linear(const Image *image, const char *path, Diagnostic *d)
{
    return write_png(image, path, 0.0, 1, d);
}

static CloudStatus write_png(const Image *image, const char *path, double exposure_ev, int linear,
                             Diagnostic *d)
{
    CloudStatus status = image_check_for_writing(image, path, d);
    if (status != CLOUD_OK)
        return status;
    size_t pixels = image_pixel_count(image);
    if (pixels > SIZE_MAX / 4)
        return diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0, "image too large for memory");
    unsigned char *bytes = malloc(pixels * 4);
    if (!bytes)
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    for (size_t i = 0; i < pixels; i++) {
        const float *p = image->rgba + 4 * i;
        if (linear) {
            for (int c = 0; c < 4; c++)
                bytes[4 * i + (size_t)c] = image_quantize(p[c] > 0.0f ? (p[c] < 1.0f ? (double)p[c] : 1.0) : 0.0);
            continue;
        }
        double alpha = p[3];
        if (!(alpha > 0.0)) { /* zero, negative, NaN: transparent black */
            memset(bytes + 4 * i, 0, 4);
            continue;
        }
        if (alpha > 1.0)
            alpha = 1.0;
        for (int c = 0; c < 3; c++)
            bytes[4 * i + (size_t)c] = image_tonemap_byte((double)p[c] / alpha, exposure_ev);
        bytes[4 * i + 3] = image_quantize(alpha);
    }

    AtomicFile file;
    status = image_open_output(&file, path, d);
    if (status != CLOUD_OK) {
        free(bytes);
        return status;
    }
    png_image png;
    memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = (png_uint_32)image->width;
    png.height = (png_uint_32)image->height;
    png.format = PNG_FORMAT_RGBA;
    int ok = png_image_write_to_stdio(&png, file.stream, 0, bytes, 0, NULL);
    free(bytes);
    if (!ok) {
        status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write PNG: %s", png.message);
        png_image_free(&png);
        atomic_file_abort(&file);
        return status;
    }
    png_image_free(&png);
    return atomic_file_commit(&file, d);
}

CloudStatus image_read_png(const char *path, FILE *f, Image *image, Diagnostic *d)
{
    png_image png;
    memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_stdio(&png, f))
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "not a readable PNG file: %s", png.message);
    if (png.width < 1 || png.height < 1 || png.width > IMAGE_MAX_SIZE || png.height > IMAGE_MAX_SIZE ||
        (long long)png.width * (long long)png.height > CLOUD_IMAGE_MAX_PIXELS) {
        /* Checked on the header, before a byte is decoded or allocated. */
        CloudStatus status = diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                                      "PNG of %lu x %lu pixels (the limit is %d per side and %ld pixels)",
                                      (unsigned long)png.width, (unsigned long)png.height,
                                      IMAGE_MAX_SIZE, CLOUD_IMAGE_MAX_PIXELS);
        png_image_free(&png);
        return status;
    }
    /* 8-bit sRGB-encoded RGBA with straight alpha, whatever the file holds (grey,
     * palette, 16 bit); a 16-bit file without gAMA or sRGB chunk counts as sRGB. */
    png.format = PNG_FORMAT_RGBA;
    png.flags |= PNG_IMAGE_FLAG_16BIT_sRGB;
    CloudStatus status = image_create(image, (int)png.width, (int)png.height, d);
    if (status != CLOUD_OK) {
        png_image_free(&png);
        return status;
    }
    size_t pixels = image_pixel_count(image);
    unsigned char *bytes = pixels <= SIZE_MAX / 4 ? malloc(pixels * 4) : NULL;
    if (!bytes) {
        png_image_free(&png);
        image_free(image);
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    if (!png_image_finish_read(&png, NULL, bytes, 0, NULL)) {
        status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read PNG: %s", png.message);
        png_image_free(&png);
        free(bytes);
        image_free(image);
        return status;
    }
    png_image_free(&png);

    float radiance[256];
    for (int c = 0; c < 256; c++)
        radiance[c] = (float)image_radiance_from_code(c);
    for (size_t i = 0; i < pixels; i++) {
        const unsigned char *b = bytes + 4 * i;
        float *p = image->rgba + 4 * i;
        float alpha = (float)b[3] / 255.0f;
        for (int c = 0; c < 3; c++)
            p[c] = radiance[b[c]] * alpha;
        p[3] = alpha;
    }
    free(bytes);
    return CLOUD_OK;
}

CloudStatus image_read_png_bytes(const char *path, int *width, int *height, unsigned char **rgba,
                                 Diagnostic *d)
{
    return image_read_png_bytes_sized(path, 0, 0, width, height, rgba, d);
}

CloudStatus image_read_png_bytes_sized(const char *path, int want_width, int want_height, int *width,
                                       int *height, unsigned char **rgba, Diagnostic *d)
{
    *rgba = NULL;
    *width = *height = 0;
    FILE *f = NULL;
    long long size = 0;
    CloudStatus opened = image_open_picture(path, &f, &size, d);
    if (opened != CLOUD_OK)
        return opened;
    png_image png;
    memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    CloudStatus status = CLOUD_OK;
    if (!png_image_begin_read_from_stdio(&png, f)) {
        status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "not a readable PNG file: %s", png.message);
    } else if (png.width < 1 || png.height < 1 || png.width > IMAGE_MAX_SIZE || png.height > IMAGE_MAX_SIZE ||
               (long long)png.width * (long long)png.height > CLOUD_IMAGE_MAX_PIXELS) {
        /* Checked on the header, before a byte is decoded or allocated. */
        status = diag_set(d, CLOUD_ERR_LIMIT, path, 0, 0,
                          "PNG of %lu x %lu pixels (the limit is %d per side and %ld pixels)",
                          (unsigned long)png.width, (unsigned long)png.height, IMAGE_MAX_SIZE,
                          CLOUD_IMAGE_MAX_PIXELS);
        png_image_free(&png);
    } else if (want_width > 0 && ((int)png.width != want_width || (int)png.height != want_height)) {
        status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                          "PNG of %lu x %lu pixels where %d x %d were expected",
                          (unsigned long)png.width, (unsigned long)png.height, want_width, want_height);
        png_image_free(&png);
    } else {
        png.format = PNG_FORMAT_RGBA;
        size_t bytes = (size_t)png.width * (size_t)png.height * 4;
        unsigned char *data = malloc(bytes);
        if (!data) {
            status = diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
            png_image_free(&png);
        } else if (!png_image_finish_read(&png, NULL, data, 0, NULL)) {
            status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read PNG: %s", png.message);
            png_image_free(&png);
            free(data);
        } else {
            png_image_free(&png);
            *rgba = data;
            *width = (int)png.width;
            *height = (int)png.height;
        }
    }
    fclose(f);
    return status;
}

CloudStatus image_write_png_bytes(const unsigned char *rgba, int width, int height, const char *path,
                                  Diagnostic *d)
{
    if (width < 1 || height < 1 || width > IMAGE_MAX_SIZE || height > IMAGE_MAX_SIZE)
        return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "image size %d x %d", width, height);
    AtomicFile file;
    CloudStatus status = image_open_output(&file, path, d);
    if (status != CLOUD_OK)
        return status;
    png_image png;
    memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = (png_uint_32)width;
    png.height = (png_uint_32)height;
    png.format = PNG_FORMAT_RGBA;
    if (!png_image_write_to_stdio(&png, file.stream, 0, rgba, 0, NULL)) {
        status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot write PNG: %s", png.message);
        png_image_free(&png);
        atomic_file_abort(&file);
        return status;
    }
    png_image_free(&png);
    return atomic_file_commit(&file, d);
}
