/* cloudcompare — compares a test image with a reference (OpenEXR or PNG) and checks the
 * differences against bounds; the golden-image tests use it as their judge.
 *
 * A thin front: arguments in, image_read / image_compare / image_difference, exit code
 * out (0 within bounds, 1 a bound exceeded or an unreadable input, 2 usage error).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cleanup.h"
#include "cloud_limits.h"
#include "diag.h"
#include "image.h"
#include "version.h"

static void print_usage(FILE *stream)
{
    fputs("Usage: cloudcompare [OPTION]... TEST REFERENCE\n"
          "Compare a test image with a reference image (OpenEXR or PNG, recognised by\n"
          "content) of the same size and print their differences: RMSE over R, G, B;\n"
          "relative RMSE over the reference's covered pixels (alpha > 0), divided by their\n"
          "mean; maximum absolute difference; PSNR (peak = the reference's largest RGB\n"
          "value); and the same for alpha. PNG values are decoded to linear radiance.\n"
          "\n"
          "Options:\n"
          "      --max-rmse=X           fail when the RMSE over R, G, B exceeds X\n"
          "      --max-relative-rmse=X  fail when the relative RMSE exceeds X\n"
          "      --max-abs=X            fail when some |difference| in R, G or B exceeds X\n"
          "      --max-alpha-abs=X      fail when some |difference| in alpha exceeds X\n"
          "      --diff=FILE            write |TEST - REFERENCE| (RGB, alpha 1) to FILE,\n"
          "                             OpenEXR or PNG by its extension (.exr, .png)\n"
          "  -q, --quiet                print nothing unless a bound is exceeded\n"
          "  -h, --help                 show this help and exit\n"
          "  -V, --version              show the version and exit\n"
          "\n",
          stream);
    fprintf(stream,
            "Limits: images of at most %d pixels per side and %ld in all, checked on\n"
            "the file's header before anything is decoded. An image is read from a\n"
            "regular file; a FIFO or a device is refused.\n\n",
            CLOUD_IMAGE_MAX_SIDE, CLOUD_IMAGE_MAX_PIXELS);
    fputs("Exceeded bounds are named on standard error.\n"
          "Exit status: 0 when within all bounds given, 1 when a bound is exceeded or an\n"
          "image cannot be read or written, 2 on a usage error.\n"
          "Example:\n"
          "  cloudcompare --max-relative-rmse 0.01 --diff diff.png render.exr golden.exr\n",
          stream);
}

/* A bound: a finite number >= 0. */
static int parse_bound(const char *text, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno || !isfinite(v) || v < 0.0)
        return 0;
    *out = v;
    return 1;
}

typedef struct Bound {
    const char *option; /* without "--" */
    const char *what;
    int given;
    double limit;
} Bound;

enum { BOUND_RMSE, BOUND_RELATIVE, BOUND_ABS, BOUND_ALPHA_ABS, BOUND_COUNT };

static void print_table(const Image *image, const ImageDifference *diff)
{
    size_t pixels = (size_t)image->width * (size_t)image->height;
    printf("size                 %d x %d\n", image->width, image->height);
    printf("covered pixels       %zu (%.1f %%)\n", diff->covered_pixels,
           100.0 * (double)diff->covered_pixels / (double)pixels);
    printf("RMSE RGB             %.6g\n", diff->rmse_rgb);
    printf("relative RMSE RGB    %.6g (covered pixels, mean %.6g)\n", diff->relative_rmse_rgb,
           diff->mean_rgb_reference);
    printf("max |diff| RGB       %.6g\n", diff->max_abs_rgb);
    if (isinf(diff->psnr_rgb))
        printf("PSNR RGB             inf dB\n");
    else
        printf("PSNR RGB             %.2f dB\n", diff->psnr_rgb);
    printf("RMSE alpha           %.6g\n", diff->rmse_alpha);
    printf("max |diff| alpha     %.6g\n", diff->max_abs_alpha);
}

int main(int argc, char **argv)
{
    static const struct option options[] = {
        {"max-rmse", required_argument, NULL, 'r'},
        {"max-relative-rmse", required_argument, NULL, 'R'},
        {"max-abs", required_argument, NULL, 'm'},
        {"max-alpha-abs", required_argument, NULL, 'a'},
        {"diff", required_argument, NULL, 'd'},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    cleanup_install_signal_handlers(); /* no temporary outlives Ctrl-C */
    Bound bounds[BOUND_COUNT] = {
        [BOUND_RMSE] = {"max-rmse", "RMSE RGB", 0, 0.0},
        [BOUND_RELATIVE] = {"max-relative-rmse", "relative RMSE RGB", 0, 0.0},
        [BOUND_ABS] = {"max-abs", "max |diff| RGB", 0, 0.0},
        [BOUND_ALPHA_ABS] = {"max-alpha-abs", "max |diff| alpha", 0, 0.0},
    };
    const char *diff_path = NULL;
    int quiet = 0, c;
    while ((c = getopt_long(argc, argv, "qhV", options, NULL)) != -1) {
        int which = -1;
        switch (c) {
        case 'r': which = BOUND_RMSE; break;
        case 'R': which = BOUND_RELATIVE; break;
        case 'm': which = BOUND_ABS; break;
        case 'a': which = BOUND_ALPHA_ABS; break;
        case 'd': diff_path = optarg; break;
        case 'q': quiet = 1; break;
        case 'h': print_usage(stdout); return 0;
        case 'V': printf("cloudcompare (cloudtools) %s\n", CLOUD_VERSION); return 0;
        default:
            fputs("Try 'cloudcompare --help' for more information.\n", stderr);
            return 2;
        }
        if (which >= 0) {
            if (!parse_bound(optarg, &bounds[which].limit)) {
                fprintf(stderr, "cloudcompare: --%s wants a number >= 0, not '%s'\n",
                        bounds[which].option, optarg);
                return 2;
            }
            bounds[which].given = 1;
        }
    }
    if (argc - optind != 2) {
        fprintf(stderr, "cloudcompare: %s\nTry 'cloudcompare --help' for more information.\n",
                argc - optind < 2 ? "wants two images: TEST REFERENCE" : "too many arguments (wants TEST REFERENCE)");
        return 2;
    }

    Diagnostic diag;
    diag_clear(&diag);
    Image test = {0}, reference = {0}, diff_image = {0};
    ImageDifference diff;
    int exit_code = 0;
    if (image_read(argv[optind], &test, &diag) != CLOUD_OK ||
        image_read(argv[optind + 1], &reference, &diag) != CLOUD_OK ||
        image_compare(&test, &reference, &diff, &diag) != CLOUD_OK ||
        (diff_path && (image_difference(&test, &reference, &diff_image, &diag) != CLOUD_OK ||
                       image_write(&diff_image, diff_path, 0.0, &diag) != CLOUD_OK))) {
        diag_write(stderr, &diag);
        exit_code = 1;
    } else {
        if (!quiet)
            print_table(&reference, &diff);
        const double values[BOUND_COUNT] = {
            [BOUND_RMSE] = diff.rmse_rgb,
            [BOUND_RELATIVE] = diff.relative_rmse_rgb,
            [BOUND_ABS] = diff.max_abs_rgb,
            [BOUND_ALPHA_ABS] = diff.max_abs_alpha,
        };
        for (int i = 0; i < BOUND_COUNT; i++) {
            /* Written so that a NaN difference fails every bound. */
            if (bounds[i].given && !(values[i] <= bounds[i].limit)) {
                fprintf(stderr, "cloudcompare: %s %.6g exceeds --%s %g\n", bounds[i].what,
                        values[i], bounds[i].option, bounds[i].limit);
                exit_code = 1;
            }
        }
    }
    image_free(&test);
    image_free(&reference);
    image_free(&diff_image);
    return exit_code;
}
