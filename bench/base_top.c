/* base_top — how much darker a cloud's base is than its top in a picture (issue 15).
 *
 * Usage: base_top PICTURE.exr [--alpha A]
 *
 * The covered rows are those with a pixel of alpha ≥ A (default 0.5). Of them, the lowest
 * 15 % and the highest 15 % (at least one row each) are taken; in each band the mean
 * radiance (mean of R, G, B, premultiplied, divided by alpha: the cloud's own brightness,
 * not its coverage) over the covered pixels is computed, and their ratio base/top printed:
 * photographs of cumulus mediocris in sunlight give 0.35–0.55.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "image.h"

static double band_mean(const Image *im, int first, int last, double min_alpha, long *count)
{
    double sum = 0.0;
    *count = 0;
    for (int y = first; y <= last; y++)
        for (int x = 0; x < im->width; x++) {
            const float *p = im->rgba + 4 * ((size_t)y * (size_t)im->width + (size_t)x);
            if (p[3] < min_alpha)
                continue;
            sum += (p[0] + p[1] + p[2]) / 3.0 / p[3];
            (*count)++;
        }
    return *count ? sum / (double)*count : 0.0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: base_top PICTURE.exr [--alpha A]\n");
        return 2;
    }
    double min_alpha = 0.5;
    if (argc == 4 && strcmp(argv[2], "--alpha") == 0)
        min_alpha = atof(argv[3]);
    Image im;
    Diagnostic d;
    if (image_read(argv[1], &im, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 1;
    }
    int top = -1, bottom = -1; /* rows from the top of the picture */
    for (int y = 0; y < im.height; y++)
        for (int x = 0; x < im.width; x++)
            if (im.rgba[4 * ((size_t)y * (size_t)im.width + (size_t)x) + 3] >= min_alpha) {
                if (top < 0)
                    top = y;
                bottom = y;
                break;
            }
    if (top < 0) {
        fprintf(stderr, "base_top: %s: no pixel reaches alpha %g\n", argv[1], min_alpha);
        image_free(&im);
        return 1;
    }
    int rows = bottom - top + 1, band = (int)(0.15 * rows + 0.5);
    band = band < 1 ? 1 : band;
    long n_top, n_base;
    double l_top = band_mean(&im, top, top + band - 1, min_alpha, &n_top);
    double l_base = band_mean(&im, bottom - band + 1, bottom, min_alpha, &n_base);
    printf("covered rows %d..%d (%d), bands of %d rows: top %.5g (%ld px), base %.5g (%ld px), base/top %.3f\n",
           top, bottom, rows, band, l_top, n_top, l_base, n_base, l_top > 0.0 ? l_base / l_top : 0.0);
    image_free(&im);
    return 0;
}
