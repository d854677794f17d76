/* image_compare.c — the differences of two images (see image.h). */
#include "image.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "image_private.h"

/* ---------------------------------------------------------------------------------- */
/* Comparing */

static CloudStatus check_same_size(const Image *test, const Image *reference, Diagnostic *d)
{
    if (!test->rgba || !reference->rgba)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "cannot compare an empty image");
    if (test->width != reference->width || test->height != reference->height)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "image sizes differ: test %d x %d, reference %d x %d", test->width,
                        test->height, reference->width, reference->height);
    return CLOUD_OK;
}

/* max that lets a NaN through and keeps it. */
static double max_keep_nan(double m, double v)
{
    return (v > m || isnan(v)) && !isnan(m) ? v : m;
}

CloudStatus image_compare(const Image *test, const Image *reference, ImageDifference *out,
                          Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    CloudStatus status = check_same_size(test, reference, d);
    if (status != CLOUD_OK)
        return status;
    size_t n = image_pixel_count(test);
    double sum_rgb = 0.0, sum_alpha = 0.0, sum_covered = 0.0, sum_reference = 0.0;
    double max_rgb = 0.0, max_alpha = 0.0, peak = 0.0;
    size_t covered = 0;
    int test_has_value = 0;
    for (size_t i = 0; i < n; i++) {
        const float *t = test->rgba + 4 * i;
        const float *r = reference->rgba + 4 * i;
        double pixel_sum = 0.0;
        for (int c = 0; c < 3; c++) {
            double diff = (double)t[c] - (double)r[c];
            pixel_sum += diff * diff;
            max_rgb = max_keep_nan(max_rgb, fabs(diff));
            if (r[c] > peak)
                peak = r[c];
        }
        sum_rgb += pixel_sum;
        double diff_alpha = (double)t[3] - (double)r[3];
        sum_alpha += diff_alpha * diff_alpha;
        max_alpha = max_keep_nan(max_alpha, fabs(diff_alpha));
        if (r[3] > 0.0f) {
            covered++;
            sum_covered += pixel_sum;
            sum_reference += (double)r[0] + (double)r[1] + (double)r[2];
        }
        if (t[0] != 0.0f || t[1] != 0.0f || t[2] != 0.0f || t[3] != 0.0f)
            test_has_value = 1;
    }
    out->rmse_rgb = sqrt(sum_rgb / (3.0 * (double)n));
    out->rmse_alpha = sqrt(sum_alpha / (double)n);
    out->max_abs_rgb = max_rgb;
    out->max_abs_alpha = max_alpha;
    out->covered_pixels = covered;
    if (covered == 0) {
        out->mean_rgb_reference = 0.0;
        out->relative_rmse_rgb = test_has_value ? out->rmse_rgb : 0.0;
    } else {
        out->mean_rgb_reference = sum_reference / (3.0 * (double)covered);
        double rmse_covered = sqrt(sum_covered / (3.0 * (double)covered));
        out->relative_rmse_rgb = out->mean_rgb_reference > 0.0
                                     ? rmse_covered / out->mean_rgb_reference
                                     : rmse_covered;
    }
    if (!(peak > 0.0))
        peak = 1.0;
    out->psnr_rgb = out->rmse_rgb == 0.0 ? INFINITY : 20.0 * log10(peak / out->rmse_rgb);
    return CLOUD_OK;
}

CloudStatus image_difference(const Image *test, const Image *reference, Image *diff, Diagnostic *d)
{
    diff->width = 0;
    diff->height = 0;
    diff->rgba = NULL;
    CloudStatus status = check_same_size(test, reference, d);
    if (status == CLOUD_OK)
        status = image_create(diff, test->width, test->height, d);
    if (status != CLOUD_OK)
        return status;
    size_t n = image_pixel_count(test);
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++)
            diff->rgba[4 * i + (size_t)c] =
                fabsf(test->rgba[4 * i + (size_t)c] - reference->rgba[4 * i + (size_t)c]);
        diff->rgba[4 * i + 3] = 1.0f;
    }
    return CLOUD_OK;
}

