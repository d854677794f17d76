/* image.h — RGBA float images and their files: OpenEXR (linear HDR) and 8-bit PNG.
 *
 * Pixels are linear radiance, premultiplied by alpha (a cloud over a black background
 * is what the renderer computes), rows top to bottom, RGBA interleaved.
 * EXR files hold exactly these values (32-bit float, channels R, G, B, A).
 * PNG files hold straight (un-premultiplied) colour, tone mapped as documented at
 * image_tonemap, with alpha = the pixel's alpha. All writers are atomic.
 */
#ifndef CLOUD_IMAGE_H
#define CLOUD_IMAGE_H

#include <stddef.h>

#include "diag.h"

typedef struct Image {
    int width, height;
    float *rgba; /* owned; width·height·4 floats */
} Image;

/* A black, transparent image. Sizes from 1 to CLOUD_IMAGE_MAX_SIDE per side and at most
 * CLOUD_IMAGE_MAX_PIXELS in all (cloud_limits.h) (CLOUD_ERR_VALUE below,
 * CLOUD_ERR_LIMIT above); on failure *image is left empty. */
CloudStatus image_create(Image *image, int width, int height, Diagnostic *d);
/* Frees the pixels and leaves the image empty; image may be NULL or already freed. */
void image_free(Image *image);

static inline float *image_pixel(const Image *image, int x, int y)
{
    return image->rgba + 4 * ((size_t)y * (size_t)image->width + (size_t)x);
}

/* The PNG tone mapping of one linear radiance value L (straight, not premultiplied):
 * x = π·L·2^exposure_ev (so a white Lambertian surface under the sun at normal incidence
 * gives x = 1), v = 1 − exp(−x) (soft, never clips), then the sRGB transfer curve.
 * Returns v in [0,1] before the 8-bit quantisation. */
double image_tonemap(double radiance, double exposure_ev);

/* The 8-bit code of a PNG pixel of radiance L: image_tonemap quantised (round to nearest).
 * The one tone map of the project: cloudrender's PNGs and cloudscene's frames both use it. */
unsigned char image_tonemap_byte(double radiance, double exposure_ev);

/* Writes by extension: ".exr" or ".png" (case-insensitive); "-" is not allowed.
 * EXR: one scanline part, ZIP compression, data window = display window = the image.
 * PNG: 8-bit RGBA; a pixel with alpha <= 0 (or NaN) is written transparent black, alpha
 * above 1 is clipped to 1. exposure_ev is ignored for EXR.
 * The file appears only when complete; on failure nothing is left under path and a file
 * that was there before is unchanged. */
CloudStatus image_write(const Image *image, const char *path, double exposure_ev, Diagnostic *d);
CloudStatus image_write_exr(const Image *image, const char *path, Diagnostic *d);
CloudStatus image_write_png(const Image *image, const char *path, double exposure_ev, Diagnostic *d);

/* An 8-bit PNG of the stored values themselves, each channel clamped to [0,1], neither
 * tone mapped nor un-premultiplied: for data pictures such as a shadow's transmittance. */
CloudStatus image_write_png_linear(const Image *image, const char *path, Diagnostic *d);

/* Reads an EXR (channels R,G,B,A by name, any pixel type; missing A reads as 1, missing G
 * and B copy R) or a PNG (8 or 16 bit; its values are decoded back to linear radiance
 * through the inverse of image_tonemap at exposure 0 and premultiplied). */
/* The format is recognised by the file's first bytes, not by its name.
 * EXR: the first part, flat scanline or tiled (full-resolution level); the image is the
 * display window, pixels of it outside the data window are transparent black; half,
 * float and uint channels all read as float; subsampled or deep parts are refused.
 * PNG: read as 8-bit sRGB-encoded RGBA by libpng (16-bit files are reduced to 8 bits; one
 * without gAMA/sRGB chunk counts as sRGB); code 255 decodes to the finite radiance that
 * tone maps to 254.75/255, so a read PNG written again at exposure 0 gives the same bytes.
 * On failure *image is left empty. */
CloudStatus image_read(const char *path, Image *image, Diagnostic *d);

/* The 8-bit RGBA bytes of a PNG as stored (straight alpha, no curves): *rgba is newly
 * allocated, width·height·4 bytes, rows top to bottom. For textures. */
CloudStatus image_read_png_bytes(const char *path, int *width, int *height, unsigned char **rgba,
                                 Diagnostic *d);

/* The same, refusing on its header (before decoding) a picture that is not want_width ×
 * want_height; 0 for either: any size within the limits. */
CloudStatus image_read_png_bytes_sized(const char *path, int want_width, int want_height, int *width,
                                       int *height, unsigned char **rgba, Diagnostic *d);

/* Writes 8-bit RGBA bytes as they are (atomic, like every writer here). For frames. */
CloudStatus image_write_png_bytes(const unsigned char *rgba, int width, int height, const char *path,
                                  Diagnostic *d);

/* Differences between two images of the same size, over the pixels' R, G, B and over A.
 * rmse_rgb: over all pixels and the three colour channels; rmse_alpha: over all pixels.
 * A reference pixel is covered when its alpha is > 0. relative_rmse_rgb is the RMSE over
 * the covered pixels (3 channels) divided by mean_rgb_reference. Where there is nothing to
 * be relative to, it falls back to an absolute value: with no covered pixel it is
 * rmse_rgb when the test image has any nonzero value (else 0), and with covered pixels
 * that are all black it is the covered pixels' RMSE itself.
 * psnr_rgb uses peak 1 when the reference is black (no RGB value > 0).
 * A NaN in either image makes the RMSEs and maxima NaN, so no bound accepts it.
 * Images of different sizes are refused with CLOUD_ERR_VALUE, the message naming both. */
typedef struct ImageDifference {
    double rmse_rgb, rmse_alpha;
    double max_abs_rgb, max_abs_alpha;
    double mean_rgb_reference;   /* mean of the reference's R,G,B over pixels with alpha > 0 */
    double relative_rmse_rgb;    /* rmse_rgb over the reference's covered pixels / their mean */
    double psnr_rgb;             /* 20·log10(peak / rmse), peak = the reference's max RGB; inf when equal */
    size_t covered_pixels;       /* reference pixels with alpha > 0 */
} ImageDifference;

CloudStatus image_compare(const Image *test, const Image *reference, ImageDifference *out,
                          Diagnostic *d);

/* A picture of where two images of the same size differ: |test − reference| in R, G, B,
 * alpha 1, newly allocated into *diff (the caller frees it with image_free). */
CloudStatus image_difference(const Image *test, const Image *reference, Image *diff,
                             Diagnostic *d);

#endif
