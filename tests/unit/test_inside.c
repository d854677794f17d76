/* test_inside — the arithmetic of a cloud's inside field (src/scene/inside.h) against
 * closed forms: a uniform field's optical depth is σ times the chord inside the box, its
 * fog colour is its source, a field linear in x samples exactly (trilinear), the
 * billboard's weight is 1 beyond the fade's outer radius and 0 within its inner; and a field whose picture
 * does not match its cells, or holds a negative value, is refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "image.h"
#include "inside.h"

static InsideField make(int nx, int ny, int nz, double sx, double sy, double sz)
{
    InsideField f;
    memset(&f, 0, sizeof f);
    f.cells[0] = nx;
    f.cells[1] = ny;
    f.cells[2] = nz;
    f.size[0] = sx;
    f.size[1] = sy;
    f.size[2] = sz;
    f.rgba = calloc((size_t)nx * (size_t)ny * (size_t)nz * 4, sizeof *f.rgba);
    return f;
}

static void test_uniform(void)
{
    InsideField f = make(4, 3, 5, 40.0, 30.0, 50.0);
    for (int i = 0; i < 4 * 3 * 5; i++) {
        f.rgba[4 * i + 0] = 0.25f;
        f.rgba[4 * i + 1] = 0.5f;
        f.rgba[4 * i + 2] = 0.75f;
        f.rgba[4 * i + 3] = 0.02f;
    }
    /* from outside, straight through along x: the chord is the box's 40 */
    double a[3] = {-100.0, 1.0, 2.0}, b[3] = {100.0, 1.0, 2.0};
    double tau = inside_optical_depth(&f, a, b);
    CHECK(fabs(tau - 0.02 * 40.0) < 1e-6);
    /* ending inside: the part from the face at x = −20 to x = 5 */
    double c[3] = {5.0, 1.0, 2.0};
    CHECK(fabs(inside_optical_depth(&f, a, c) - 0.02 * 25.0) < 1e-6);
    /* a diagonal from the centre to beyond a corner: half the box's diagonal */
    double o[3] = {0.0, 0.0, 0.0}, far[3] = {200.0, 150.0, 250.0};
    CHECK(fabs(inside_optical_depth(&f, o, far) - 0.02 * 0.5 * sqrt(40.0 * 40 + 30.0 * 30 + 50.0 * 50)) < 1e-6);
    /* missing the box */
    double m0[3] = {-100.0, 16.0, 0.0}, m1[3] = {100.0, 16.0, 0.0};
    CHECK(inside_optical_depth(&f, m0, m1) == 0.0);
    /* the fog colour is the source, and the optical depth to the exit comes with it */
    double rgb[3], exit_tau, dir[3] = {0.0, 0.0, 1.0};
    inside_fog_colour(&f, o, dir, rgb, &exit_tau);
    CHECK(fabs(rgb[0] - 0.25) < 1e-6 && fabs(rgb[1] - 0.5) < 1e-6 && fabs(rgb[2] - 0.75) < 1e-6);
    CHECK(fabs(exit_tau - 0.02 * 25.0) < 1e-6);
    /* the billboard: 1 from 1.25 half diagonals (R = 35.36) out, 0 within 0.4 R, ½ midway */
    double radius = 0.5 * sqrt(40.0 * 40 + 30.0 * 30 + 50.0 * 50);
    double out[3] = {0.0, 1.25 * radius + 0.01, 0.0}, deep[3] = {0.0, 0.0, 0.4 * radius - 0.01};
    double mid[3] = {0.825 * radius * 0.6, 0.0, 0.825 * radius * 0.8};
    CHECK(inside_billboard_weight(&f, out) == 1.0);
    CHECK(inside_billboard_weight(&f, deep) == 0.0);
    CHECK(fabs(inside_billboard_weight(&f, mid) - 0.5) < 1e-12); /* smoothstep's middle */
    inside_free(&f);
}

static void test_linear(void)
{
    /* σ = x-index of the cell / 100: trilinear sampling is exact between the outer cell centres */
    InsideField f = make(8, 2, 2, 80.0, 20.0, 20.0);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 2; j++)
            for (int i = 0; i < 8; i++)
                f.rgba[4 * (i + 8 * (j + 2 * k)) + 3] = 0.01f * (float)i;
    double worst = 0.0;
    for (double x = -35.0; x <= 35.0; x += 0.37) {
        double p[3] = {x, 3.0, -4.0}, rgb[3], sigma;
        inside_sample(&f, p, rgb, &sigma);
        double want = 0.01 * ((x + 40.0) / 10.0 - 0.5); /* cell centres at −35 + 10 i */
        worst = fmax(worst, fabs(sigma - want));
    }
    CHECK(worst < 1e-7);
    /* beyond the outer centres it holds the edge value; outside the box it is 0 */
    double edge[3] = {39.0, 0.0, 0.0}, outside[3] = {41.0, 0.0, 0.0}, rgb[3], sigma;
    inside_sample(&f, edge, rgb, &sigma);
    CHECK(fabs(sigma - 0.07) < 1e-8);
    inside_sample(&f, outside, rgb, &sigma);
    CHECK(sigma == 0.0);
    /* the optical depth along x through the whole box: ∫ σ dx, σ clamped at the ends */
    double a[3] = {-50.0, 0.0, 0.0}, b[3] = {50.0, 0.0, 0.0};
    double want = 0.01 * (5.0 * 0.0 + 5.0 * 7.0 + 70.0 * 3.5); /* 5 units at each clamped end, 70 linear */
    double tau = inside_optical_depth(&f, a, b);
    CHECK(fabs(tau - want) < 1e-3 * want);
    if (fabs(tau - want) >= 1e-3 * want)
        fprintf(stderr, "  linear field: optical depth %.6g, want %.6g\n", tau, want);
    inside_free(&f);
}

static void test_load(void)
{
    char dir[] = "/tmp/test_inside_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256];
    snprintf(path, sizeof path, "%s/inside.exr", dir);
    Image image;
    Diagnostic d;
    CHECK(image_create(&image, 3, 4 * 2, &d) == CLOUD_OK);
    for (int i = 0; i < 3 * 8 * 4; i++)
        image.rgba[i] = 0.125f * (float)(i % 5);
    CHECK(image_write_exr(&image, path, &d) == CLOUD_OK);
    int cells[3] = {3, 4, 2}, wrong[3] = {3, 2, 4 * 2 + 1};
    double size[3] = {30.0, 40.0, 20.0};
    InsideField f;
    CHECK(inside_load(path, cells, size, &f, &d) == CLOUD_OK);
    /* cell (i, j, k) is pixel (i, k·ny + j) */
    CHECK(f.rgba && f.rgba[4 * (2 + 3 * (1 + 4 * 1)) + 3] == image.rgba[4 * (2 + 3 * (1 * 4 + 1)) + 3]);
    inside_free(&f);
    CHECK(inside_load(path, wrong, size, &f, &d) == CLOUD_ERR_VALUE);
    CHECK(strstr(d.message, "is 3 x 8 pixels") != NULL);
    if (!strstr(d.message, "is 3 x 8 pixels"))
        fprintf(stderr, "  %s\n", d.message);
    CHECK(f.rgba == NULL);
    image.rgba[5] = -1.0f;
    CHECK(image_write_exr(&image, path, &d) == CLOUD_OK);
    CHECK(inside_load(path, cells, size, &f, &d) == CLOUD_ERR_VALUE);
    CHECK(strstr(d.message, "pixel (1, 0)") != NULL);
    image_free(&image);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    test_uniform();
    test_linear();
    test_load();
    CHECK_DONE();
}
