/* make_test_image — writes a small image of a known pattern, for the shell tests of
 * cloudcompare (tests/cli/cloudcompare.sh).
 *
 *   make_test_image OUT WIDTH HEIGHT PATTERN [OFFSET]
 *
 * PATTERN: "gradient" (a disc of colour ramps over a transparent background), "constant"
 * (RGB 0.5, alpha 1) or "empty" (transparent black). OFFSET (default 0) is added to R, G
 * and B of every covered pixel. The format follows OUT's extension (.exr or .png).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "image.h"

int main(int argc, char **argv)
{
    if (argc < 5 || argc > 6) {
        fputs("usage: make_test_image OUT WIDTH HEIGHT gradient|constant|empty [OFFSET]\n", stderr);
        return 2;
    }
    int width = atoi(argv[2]), height = atoi(argv[3]);
    const char *pattern = argv[4];
    float offset = argc == 6 ? (float)atof(argv[5]) : 0.0f;
    Diagnostic d;
    diag_clear(&d);
    Image image;
    if (image_create(&image, width, height, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 1;
    }
    for (int y = 0; y < height; y++) {
        for (int x = 0; x < width; x++) {
            float *p = image_pixel(&image, x, y);
            float u = ((float)x + 0.5f) / (float)width, v = ((float)y + 0.5f) / (float)height;
            float a = 0.0f, r = 0.0f, g = 0.0f, b = 0.0f;
            if (strcmp(pattern, "gradient") == 0) {
                float du = u - 0.5f, dv = v - 0.5f;
                if (du * du + dv * dv < 0.16f) {
                    a = 1.0f;
                    r = 2.0f * u;
                    g = v;
                    b = 0.25f;
                }
            } else if (strcmp(pattern, "constant") == 0) {
                a = 1.0f;
                r = g = b = 0.5f;
            } else if (strcmp(pattern, "empty") != 0) {
                fprintf(stderr, "make_test_image: unknown pattern '%s'\n", pattern);
                image_free(&image);
                return 2;
            }
            if (a > 0.0f) {
                r += offset;
                g += offset;
                b += offset;
            }
            p[0] = r;
            p[1] = g;
            p[2] = b;
            p[3] = a;
        }
    }
    int rc = 0;
    if (image_write(&image, argv[1], 0.0, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        rc = 1;
    }
    image_free(&image);
    return rc;
}
