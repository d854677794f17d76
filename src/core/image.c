/* image.c — RGBA float images: buffers, the tone map, and reading and writing by format
 * (see image.h). The formats are image_exr.c (OpenEXR) and image_png.c (PNG); the
 * metrics are image_compare.c; what they share is image_private.h.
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

#include "atomic_file.h"
#include "cloud_limits.h"
#include "cloud_math.h"
#include "image_private.h"
#include "input_file.h"

/* ---------------------------------------------------------------------------------- */
/* Images */

CloudStatus image_create(Image *image, int width, int height, Diagnostic *d)
{
    image->width = 0;
    image->height = 0;
    image->rgba = NULL;
    if (width < 1 || height < 1)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "image size %d x %d: both must be at least 1",
                        width, height);
    if (width > IMAGE_MAX_SIZE || height > IMAGE_MAX_SIZE ||
        (long long)width * height > CLOUD_IMAGE_MAX_PIXELS)
        return diag_set(d, CLOUD_ERR_LIMIT, NULL, 0, 0,
                        "image size %d x %d is beyond the limit of %d per side and %ld pixels",
                        width, height, IMAGE_MAX_SIZE, CLOUD_IMAGE_MAX_PIXELS);
    size_t pixels = (size_t)width * (size_t)height;
    if (pixels > SIZE_MAX / (4 * sizeof(float)))
        return diag_set(d, CLOUD_ERR_LIMIT, NULL, 0, 0, "image size %d x %d is too large for memory",
                        width, height);
    image->rgba = calloc(pixels * 4, sizeof(float));
    if (!image->rgba)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for a %d x %d image", width,
                        height);
    image->width = width;
    image->height = height;
    return CLOUD_OK;
}

void image_free(Image *image)
{
    if (!image)
        return;
    free(image->rgba);
    image->rgba = NULL;
    image->width = 0;
    image->height = 0;
}

size_t image_pixel_count(const Image *image)
{
    return (size_t)image->width * (size_t)image->height;
}

CloudStatus image_check_for_writing(const Image *image, const char *path, Diagnostic *d)
{
    if (!image || !image->rgba || image->width < 1 || image->height < 1 ||
        image->width > IMAGE_MAX_SIZE || image->height > IMAGE_MAX_SIZE)
        return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "cannot write an empty or invalid image");
    return CLOUD_OK;
}

/* ---------------------------------------------------------------------------------- */
/* Tone mapping */

/* sRGB OETF (IEC 61966-2-1), linear [0,1] -> encoded [0,1]. */
double image_srgb_encode(double v)
{
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

/* Its inverse, encoded -> linear. */
double image_srgb_decode(double s)
{
    return s <= 0.04045 ? s / 12.92 : pow((s + 0.055) / 1.055, 2.4);
}

double image_tonemap(double radiance, double exposure_ev)
{
    double x = CLOUD_PI * radiance * exp2(exposure_ev);
    if (!(x > 0.0)) /* zero, negative, NaN */
        return 0.0;
    double v = -expm1(-x); /* 1 − e^−x, exact for small x */
    if (v >= 1.0)
        return 1.0; /* 1.055 − 0.055 is not exactly 1 in binary */
    double s = image_srgb_encode(v);
    return s > 1.0 ? 1.0 : s;
}

unsigned char image_quantize(double v)
{
    if (!(v > 0.0))
        return 0;
    if (v >= 1.0)
        return 255;
    return (unsigned char)floor(v * 255.0 + 0.5);
}

unsigned char image_tonemap_byte(double radiance, double exposure_ev)
{
    return image_quantize(image_tonemap(radiance, exposure_ev));
}

/* The radiance that image_tonemap at exposure 0 maps to the 8-bit code c. Code 255
 * stands for everything from 254.5/255 up to infinity; it decodes to the middle of the
 * part of that bin below 1 (254.75/255), which is finite and tone maps back to 255. */
double image_radiance_from_code(int c)
{
    double s = c >= 255 ? 254.75 / 255.0 : (double)c / 255.0;
    double v = image_srgb_decode(s);
    return -log1p(-v) / CLOUD_PI;
}

/* ---------------------------------------------------------------------------------- */
/* Writing */

int image_has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    if (n <= e)
        return 0;
    for (size_t i = 0; i < e; i++) {
        char c = path[n - e + i];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != ext[i])
            return 0;
    }
    return 1;
}

CloudStatus image_refuse_stdout(const char *path, Diagnostic *d)
{
    return diag_set(d, CLOUD_ERR_IO, path, 0, 0,
                    "images cannot be written to standard output; name a file");
}

/* atomic_file_open, without its "-" for standard output. */
CloudStatus image_open_output(AtomicFile *f, const char *path, Diagnostic *d)
{
    if (strcmp(path, "-") == 0)
        return image_refuse_stdout(path, d);
    return atomic_file_open(f, path, d);
}

CloudStatus image_write(const Image *image, const char *path, double exposure_ev, Diagnostic *d)
{
    if (strcmp(path, "-") == 0)
        return image_refuse_stdout(path, d);
    if (image_has_extension(path, ".exr"))
        return image_write_exr(image, path, d);
    if (image_has_extension(path, ".png"))
        return image_write_png(image, path, exposure_ev, d);
    return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                    "unknown image format: the name must end in .exr or .png");
}

/* A picture is read from a regular file (EXR needs to seek; a FIFO or a device is not
 * a picture): input_file.h's checks, then that one. */
CloudStatus image_open_picture(const char *path, FILE **out, long long *size, Diagnostic *d)
{
    InputFile in;
    *out = NULL;
    if (strcmp(path, "-") == 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "pictures are read from files, not standard input");
    CloudStatus status = input_file_open(&in, path, "picture", d);
    if (status != CLOUD_OK)
        return status;
    if (in.size < 0) {
        input_file_close(&in);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: it is not a regular file, not a picture");
    }
    *out = in.stream;
    *size = in.size;
    return CLOUD_OK;
}

CloudStatus image_read(const char *path, Image *image, Diagnostic *d)
{
    image->width = 0;
    image->height = 0;
    image->rgba = NULL;
    FILE *f = NULL;
    long long size = 0;
    CloudStatus opened = image_open_picture(path, &f, &size, d);
    if (opened != CLOUD_OK)
        return opened;
    unsigned char magic[8] = {0};
    size_t got = fread(magic, 1, sizeof magic, f);
    static const unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};
    static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    CloudStatus status;
    if (got >= 4 && memcmp(magic, exr_magic, 4) == 0) {
        status = image_read_exr(path, fileno(f), size, image, d);
    } else if (got == 8 && memcmp(magic, png_magic, 8) == 0) {
        rewind(f);
        status = image_read_png(path, f, image, d);
    } else if (ferror(f)) {
        status = diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", strerror(errno));
    } else {
        status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "not an OpenEXR or PNG image");
    }
    fclose(f);
    return status;
}

