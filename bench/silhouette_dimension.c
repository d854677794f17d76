/* silhouette_dimension — the box-counting dimension of a cloud picture's silhouette edge
 * (issue 15), and how much of it could be voxel-sized speckle.
 *
 * Usage: silhouette_dimension PICTURE.exr [--grid DENSITY-FILE]
 *
 * The picture's alpha (1 − transmittance) is thresholded at 0.5; the edge is every covered
 * pixel with an uncovered 4-neighbour (or on the picture's border). N(s) is the number of
 * s×s boxes that hold an edge pixel, the fewest over four placements of the box grid
 * (shifted by 0 and s/2 on each axis), for s = 2, 4, 8, 16, 32 px; the dimension is the
 * least-squares slope of log N against log(1/s) over all five, and the slopes over 2–8 and
 * 8–32 px are printed beside it: a dimension made by voxel-sized speckle would come from
 * the smallest boxes only (a steep 2–8 slope over a flat 8–32 one).
 * Speckle is also counted directly: the covered 4-connected islands of fewer than 4 px in
 * the picture, and, with --grid, the fraction of occupied voxels (density > 0.05) none of
 * whose 6 neighbours is occupied, and the mean density step between occupied x-neighbours.
 * One line of figures on standard output; exit 1 if a file cannot be read.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "grid.h"
#include "image.h"

enum { SIZES = 5 };

static long count_boxes(const unsigned char *edge, int w, int h, int s, int ox, int oy)
{
    int bw = (w + ox + s - 1) / s + 1, bh = (h + oy + s - 1) / s + 1;
    unsigned char *box = calloc((size_t)bw * (size_t)bh, 1);
    if (!box)
        return -1;
    long n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!edge[(size_t)y * (size_t)w + (size_t)x])
                continue;
            size_t b = (size_t)((y + oy) / s) * (size_t)bw + (size_t)((x + ox) / s);
            if (!box[b]) {
                box[b] = 1;
                n++;
            }
        }
    free(box);
    return n;
}

/* Least-squares slope of y against x over [from, to). */
static double slope(const double *x, const double *y, int from, int to)
{
    double mx = 0, my = 0;
    int n = to - from;
    for (int i = from; i < to; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= n;
    my /= n;
    double sxy = 0, sxx = 0;
    for (int i = from; i < to; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxy / sxx;
}

/* Covered islands (4-connected) of fewer than 4 pixels. */
static long small_islands(const unsigned char *cover, int w, int h)
{
    size_t n = (size_t)w * (size_t)h;
    unsigned char *seen = calloc(n, 1);
    size_t *stack = malloc(n * sizeof *stack);
    long islands = 0;
    if (!seen || !stack) {
        free(seen);
        free(stack);
        return -1;
    }
    for (size_t start = 0; start < n; start++) {
        if (!cover[start] || seen[start])
            continue;
        size_t top = 0, size = 0;
        stack[top++] = start;
        seen[start] = 1;
        while (top > 0) {
            size_t p = stack[--top];
            size++;
            int x = (int)(p % (size_t)w), y = (int)(p / (size_t)w);
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; k++) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h)
                    continue;
                size_t q = (size_t)ny[k] * (size_t)w + (size_t)nx[k];
                if (cover[q] && !seen[q]) {
                    seen[q] = 1;
                    stack[top++] = q;
                }
            }
        }
        if (size < 4)
            islands++;
    }
    free(seen);
    free(stack);
    return islands;
}

static void grid_speckle(const VoxelGrid *g)
{
    const float threshold = 0.05f;
    size_t occupied = 0, isolated = 0, pairs = 0;
    double step = 0.0;
    for (int k = 0; k < g->nz; k++)
        for (int j = 0; j < g->ny; j++)
            for (int i = 0; i < g->nx; i++) {
                float v = g->density[grid_index(g, i, j, k)];
                if (i + 1 < g->nx) {
                    float u = g->density[grid_index(g, i + 1, j, k)];
                    if (v > threshold && u > threshold) {
                        step += fabs((double)u - (double)v);
                        pairs++;
                    }
                }
                if (v <= threshold)
                    continue;
                occupied++;
                const int di[6] = {-1, 1, 0, 0, 0, 0}, dj[6] = {0, 0, -1, 1, 0, 0},
                          dk[6] = {0, 0, 0, 0, -1, 1};
                int alone = 1;
                for (int n = 0; n < 6 && alone; n++) {
                    int a = i + di[n], b = j + dj[n], c = k + dk[n];
                    if (a < 0 || b < 0 || c < 0 || a >= g->nx || b >= g->ny || c >= g->nz)
                        continue;
                    if (g->density[grid_index(g, a, b, c)] > threshold)
                        alone = 0;
                }
                isolated += (size_t)alone;
            }
    printf("  isolated voxels %.4f %% of %zu occupied, mean |step| %.4f", 
           occupied ? 100.0 * (double)isolated / (double)occupied : 0.0, occupied,
           pairs ? step / (double)pairs : 0.0);
}

int main(int argc, char **argv)
{
    const char *picture = NULL, *grid_path = NULL;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--grid") == 0 && a + 1 < argc)
            grid_path = argv[++a];
        else
            picture = argv[a];
    }
    if (!picture) {
        fputs("usage: silhouette_dimension PICTURE.exr [--grid DENSITY-FILE]\n", stderr);
        return 2;
    }
    Diagnostic d;
    Image image;
    if (image_read(picture, &image, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 1;
    }
    int w = image.width, h = image.height;
    size_t n = (size_t)w * (size_t)h;
    unsigned char *cover = calloc(n, 1), *edge = calloc(n, 1);
    if (!cover || !edge) {
        fputs("silhouette_dimension: out of memory\n", stderr);
        return 1;
    }
    int left = w, right = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (image_pixel(&image, x, y)[3] >= 0.5f) {
                cover[(size_t)y * (size_t)w + (size_t)x] = 1;
                if (x < left)
                    left = x;
                if (x > right)
                    right = x;
            }
    long edge_pixels = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * (size_t)w + (size_t)x;
            if (!cover[p])
                continue;
            int border = x == 0 || y == 0 || x == w - 1 || y == h - 1 || !cover[p - 1] ||
                         !cover[p + 1] || !cover[p - (size_t)w] || !cover[p + (size_t)w];
            if (border) {
                edge[p] = 1;
                edge_pixels++;
            }
        }
    double lx[SIZES], ly[SIZES];
    for (int i = 0; i < SIZES; i++) {
        int s = 2 << i;
        long best = -1;
        for (int o = 0; o < 4; o++) {
            long c = count_boxes(edge, w, h, s, (o & 1) * s / 2, (o >> 1) * s / 2);
            if (c >= 0 && (best < 0 || c < best))
                best = c;
        }
        lx[i] = log(1.0 / s);
        ly[i] = log(best > 0 ? (double)best : 1.0);
    }
    printf("%s: dimension %.3f (box sizes 2-32 px; slopes 2-8 %.3f, 8-32 %.3f), span %.0f %% of "
           "the width, %ld edge px, %ld islands < 4 px",
           picture, slope(lx, ly, 0, SIZES), slope(lx, ly, 0, 3), slope(lx, ly, 2, SIZES),
           right >= left ? 100.0 * (right - left + 1) / w : 0.0, edge_pixels,
           small_islands(cover, w, h));
    if (grid_path) {
        VoxelGrid g;
        if (grid_load(grid_path, &g, &d) != CLOUD_OK) {
            putchar('\n');
            diag_write(stderr, &d);
            return 1;
        }
        putchar('\n');
        grid_speckle(&g);
        grid_free(&g);
    }
    putchar('\n');
    free(cover);
    free(edge);
    image_free(&image);
    return 0;
}
