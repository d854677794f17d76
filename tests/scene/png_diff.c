/* png_diff — the scene tests' picture comparisons on 8-bit bytes (not through the inverse
 * tone curve, which cloudcompare applies to PNGs and which amplifies bright differences).
 *
 *   png_diff [--max N] [--mean X] [--region X0,Y0,X1,Y1] A.png B.png
 *       prints "max M mean X" — the largest and the mean absolute difference of R, G, B
 *       in 8-bit steps (over the region, x0 <= x < x1, y0 <= y < y1, when given) — and
 *       exits 1 when M > N or X > mean bound (each only when given).
 *   png_diff --centroids REF.png FRAME.png
 *       prints "cloud CX CY COUNT shadow SX SY COUNT changed X Y COUNT": the centroids
 *       (pixel centres) of the pixels of FRAME that are brighter than REF (R+G+B up by
 *       more than 30), darker (R+G+B down by more than 15, not brighter in blue: the ground
 *       in a shadow) and either (|R+G+B| changed by more than 15: a cloud drawn over the
 *       ground, bright or grey). REF is the same view without clouds; --region limits it.
 * Exit status: 0 within the bounds, 1 outside them, 2 usage, unreadable files or sizes
 * that differ.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

static int load(const char *path, int *w, int *h, unsigned char **rgba)
{
    Diagnostic d;
    diag_clear(&d);
    if (image_read_png_bytes(path, w, h, rgba, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    double max_bound = -1.0, mean_bound = -1.0;
    int region[4] = {0, 0, 0, 0}, have_region = 0, centroids = 0, i = 1;
    for (; i < argc && strncmp(argv[i], "--", 2) == 0; i++) {
        if (strcmp(argv[i], "--centroids") == 0)
            centroids = 1;
        else if (strcmp(argv[i], "--max") == 0 && i + 1 < argc)
            max_bound = atof(argv[++i]);
        else if (strcmp(argv[i], "--mean") == 0 && i + 1 < argc)
            mean_bound = atof(argv[++i]);
        else if (strcmp(argv[i], "--region") == 0 && i + 1 < argc &&
                 sscanf(argv[++i], "%d,%d,%d,%d", &region[0], &region[1], &region[2], &region[3]) == 4)
            have_region = 1;
        else {
            fprintf(stderr, "png_diff: bad option '%s'\n", argv[i]);
            return 2;
        }
    }
    if (argc - i != 2) {
        fputs("Usage: png_diff [--max N] [--mean X] [--region X0,Y0,X1,Y1] A.png B.png\n"
              "       png_diff --centroids REF.png FRAME.png\n", stderr);
        return 2;
    }
    int wa, ha, wb, hb;
    unsigned char *a, *b;
    if (!load(argv[i], &wa, &ha, &a))
        return 2;
    if (!load(argv[i + 1], &wb, &hb, &b)) {
        free(a);
        return 2;
    }
    if (wa != wb || ha != hb) {
        fprintf(stderr, "png_diff: %s is %d x %d, %s is %d x %d\n", argv[i], wa, ha, argv[i + 1], wb, hb);
        free(a);
        free(b);
        return 2;
    }
    if (!have_region) {
        region[2] = wa;
        region[3] = ha;
    }
    int x0 = region[0] < 0 ? 0 : region[0], y0 = region[1] < 0 ? 0 : region[1];
    int x1 = region[2] > wa ? wa : region[2], y1 = region[3] > ha ? ha : region[3];
    int status = 0;
    if (centroids) {
        double cx = 0, cy = 0, sx = 0, sy = 0, ax = 0, ay = 0;
        long nc = 0, ns = 0, na = 0;
        for (int y = y0; y < y1; y++)
            for (int x = x0; x < x1; x++) {
                const unsigned char *p = a + 4 * ((size_t)y * (size_t)wa + (size_t)x);
                const unsigned char *q = b + 4 * ((size_t)y * (size_t)wa + (size_t)x);
                int dsum = (q[0] + q[1] + q[2]) - (p[0] + p[1] + p[2]);
                if (abs(dsum) > 15) {
                    ax += x + 0.5;
                    ay += y + 0.5;
                    na++;
                }
                if (dsum > 30) {
                    cx += x + 0.5;
                    cy += y + 0.5;
                    nc++;
                } else if (dsum < -15 && q[2] <= p[2]) {
                    sx += x + 0.5;
                    sy += y + 0.5;
                    ns++;
                }
            }
        printf("cloud %.3f %.3f %ld shadow %.3f %.3f %ld changed %.3f %.3f %ld\n", nc ? cx / (double)nc : -1.0,
               nc ? cy / (double)nc : -1.0, nc, ns ? sx / (double)ns : -1.0, ns ? sy / (double)ns : -1.0, ns,
               na ? ax / (double)na : -1.0, na ? ay / (double)na : -1.0, na);
    } else {
        int max = 0;
        double sum = 0.0;
        long n = 0;
        for (int y = y0; y < y1; y++)
            for (int x = x0; x < x1; x++)
                for (int c = 0; c < 3; c++) {
                    size_t k = 4 * ((size_t)y * (size_t)wa + (size_t)x) + (size_t)c;
                    int diff = abs((int)a[k] - (int)b[k]);
                    max = diff > max ? diff : max;
                    sum += diff;
                    n++;
                }
        double mean = n ? sum / (double)n : 0.0;
        printf("max %d mean %.4f\n", max, mean);
        if ((max_bound >= 0.0 && max > max_bound) || (mean_bound >= 0.0 && mean > mean_bound))
            status = 1;
    }
    free(a);
    free(b);
    return status;
}
