/* test_full — method full against the path tracer (its ground truth) and closed forms:
 * order 1 is nishita's order 1 bit for bit; a uniform sky all round with no sun gives
 * S·alpha in every pixel (radiance is conserved); on a small dense cloud side lit, back
 * lit, seen from below, under a uniform and under Preetham's sky, the relative RMSE over
 * the covered pixels against pathtrace (all orders) stays within 5 % (at 4 000 000
 * photons: the grid is small and dense, about two voxels per mean free path, the hardest
 * of the validation cases), alpha within 1e−3, brightness within 3 %; the error falls as photons grow (it converges); the image is
 * the same for a seed, and for any thread count to float rounding. These are the figures
 * of bench/validate_full.sh on small grids, so that they cannot regress unseen. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "full.h"
#include "lighttrace.h"
#include "pathtrace.h"
#include "nishita.h"
#include "raycast.h"
#include "render.h"
#include "render_fixture.h"
#include "sh.h"
#include "method.h"

enum { SIZE = 24 };

static RenderParams base_params(void)
{
    RenderParams p;
    render_params_init(&p);
    p.method = RENDER_METHOD_FULL;
    p.order = 0;
    p.picture_plane_distance = 1.0;
    p.pixel_distance = 0.012;
    p.width = p.height = SIZE;
    p.voxel_size_m = 30.0; /* σ ≈ 0.5 per voxel in the middle: many orders */
    set3(p.observer, 10, 15, -70);
    set3(p.view_direction, -0.1, -0.2, 1);
    set3(p.light_vector, 1, -1.5, 0.5);
    return p;
}

static Image full(const VoxelGrid *g, const RenderParams *p, int threads)
{
    Image image = {0, 0, NULL};
    Diagnostic d;
    RenderOptions o = {threads, NULL, NULL};
    CloudStatus s = render_full(g, p, &o, &image, NULL, &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "full failed: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    return image;
}

/* image_compare's relative RMSE (over R, G, B of the reference's covered pixels, divided
 * by their mean) and largest alpha difference, the figures of cloudcompare and
 * bench/validate_full.sh; and mean(test) / mean(reference) over the covered pixels (both
 * cover the same ones: alpha is the same exact transmittance). */
typedef struct Agreement {
    double relative_rmse, alpha, brightness;
} Agreement;

static Agreement compare(const Image *test, const Image *ref)
{
    ImageDifference forward, backward;
    Diagnostic d;
    CHECK(image_compare(test, ref, &forward, &d) == CLOUD_OK);
    CHECK(image_compare(ref, test, &backward, &d) == CLOUD_OK);
    Agreement a = {forward.relative_rmse_rgb, forward.max_abs_alpha,
                   forward.mean_rgb_reference > 0.0 ? backward.mean_rgb_reference / forward.mean_rgb_reference : 0.0};
    return a;
}

static void test_order_one_is_nishita(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    p.order = 1;
    Image fast = full(&g, &p, 0);
    Image thesis = {0, 0, NULL};
    Diagnostic d;
    p.method = RENDER_METHOD_NISHITA;
    CHECK(render_nishita(&g, &p, NULL, &thesis, NULL, &d) == CLOUD_OK);
    CHECK(fast.rgba && thesis.rgba && memcmp(fast.rgba, thesis.rgba, sizeof(float) * 4 * SIZE * SIZE) == 0);
    image_free(&fast);
    image_free(&thesis);
    grid_free(&g);
}

/* A uniform sky of radiance S all round, no sun, albedo 1: the radiance is S everywhere,
 * so every pixel is S·alpha whatever the cloud, in each channel. */
static void test_uniform_sky_all_round(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    set3(p.sun_colour, 0, 0, 0);
    p.sky = SKY_UNIFORM;
    set3(p.sky_radiance, 0.2, 0.3, 0.5);
    set3(p.ground_radiance, 0.2, 0.3, 0.5);
    Image image = full(&g, &p, 0);
    double worst = 0.0, sum = 0.0, want = 0.0;
    int covered = 0;
    for (int i = 0; i < SIZE * SIZE; i++) {
        float a = image.rgba[4 * i + 3];
        if (a <= 0.0f)
            continue;
        covered++;
        for (int c = 0; c < 3; c++) {
            worst = fmax(worst, fabs(image.rgba[4 * i + c] - p.sky_radiance[c] * a) / p.sky_radiance[c]);
            sum += image.rgba[4 * i + c];
            want += p.sky_radiance[c] * a;
        }
    }
    fprintf(stderr, "full, uniform sky all round: mean L / (S alpha) = %.4f, worst |L - S alpha| / S = %.4f over %d pixels\n",
            sum / want, worst, covered);
    CHECK(covered > 100);
    CHECK_NEAR(sum / want, 1.0, 0.01);
    CHECK(worst < 0.06);
    image_free(&image);
    grid_free(&g);
}

static PathTraceResult reference(const VoxelGrid *g, RenderParams p, int spp)
{
    p.method = RENDER_METHOD_PATHTRACE;
    p.samples_per_pixel = spp;
    PathTraceResult r;
    Diagnostic d;
    CloudStatus s = render_pathtrace(g, &p, NULL, &r, NULL, &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "pathtrace failed: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    return r;
}

typedef struct Case {
    const char *name;
    double observer[3], view[3], light[3];
    SkyKind sky;
} Case;

static void test_agrees_with_pathtrace(void)
{
    static const Case cases[] = {
        {"side lit", {10, 15, -70}, {-0.1, -0.2, 1}, {1, -1.5, 0.5}, SKY_NONE},
        {"back lit (the sun behind the cloud)", {10, 15, -70}, {-0.1, -0.2, 1}, {-0.2, -0.4, -1}, SKY_NONE},
        {"seen from below", {5, -70, 3}, {0, 1, 0}, {0.4, -1, 0.3}, SKY_NONE},
        {"uniform sky", {10, 15, -70}, {-0.1, -0.2, 1}, {1, -1.5, 0.5}, SKY_UNIFORM},
        {"Preetham sky", {10, 15, -70}, {-0.1, -0.2, 1}, {0.5, -0.6, 0.8}, SKY_PREETHAM},
    };
    VoxelGrid g = small_round_cloud();
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const Case *c = &cases[i];
        RenderParams p = base_params();
        memcpy(p.observer, c->observer, sizeof p.observer);
        memcpy(p.view_direction, c->view, sizeof p.view_direction);
        memcpy(p.light_vector, c->light, sizeof p.light_vector);
        p.sky = c->sky;
        if (c->sky == SKY_UNIFORM) {
            set3(p.sky_radiance, 0.03, 0.05, 0.09);
            set3(p.ground_radiance, 0.02, 0.02, 0.02);
        }
        PathTraceResult truth = reference(&g, p, 8192);
        p.photons = 4000000;
        Image fast = full(&g, &p, 0);
        Agreement a = compare(&fast, &truth.image);
        fprintf(stderr, "full vs pathtrace, %s: relative RMSE %.2f %% (reference noise %.2f %%), alpha %.2g, "
                        "brightness %.3f\n",
                c->name, 100 * a.relative_rmse, 100 * truth.relative_standard_error, a.alpha, a.brightness);
        CHECK(truth.relative_standard_error < 0.025); /* sharp enough to mean something */
        CHECK(a.relative_rmse <= 0.05);
        CHECK(a.alpha <= 1e-3);
        CHECK_NEAR(a.brightness, 1.0, 0.03);
        image_free(&fast);
        pathtrace_result_free(&truth);
    }
    grid_free(&g);
}

/* More photons, less error: from 25 000 to 1 600 000 (64×) the noise falls 8× (less where
 * the smoothing the estimate chooses shrinks with it). The error beyond the reference's
 * own noise, √(RMSE² − noise²), must fall at least 2.5×, and end within 5 %. */
static void test_converges(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    PathTraceResult truth = reference(&g, p, 8192);
    double error[2];
    const long long photons[2] = {25000, 1600000};
    for (int k = 0; k < 2; k++) {
        p.photons = photons[k];
        Image fast = full(&g, &p, 0);
        double e = compare(&fast, &truth.image).relative_rmse, noise = truth.relative_standard_error;
        error[k] = sqrt(fmax(0.0, e * e - noise * noise));
        image_free(&fast);
    }
    fprintf(stderr, "full, relative RMSE beyond the reference's noise (%.2f %%) at %lld photons %.2f %%, at %lld %.2f %%\n",
            100 * truth.relative_standard_error, photons[0], 100 * error[0], photons[1], 100 * error[1]);
    CHECK(error[1] * 2.5 < error[0]);
    CHECK(error[1] <= 0.05);
    pathtrace_result_free(&truth);
    grid_free(&g);
}

static void test_seed_and_threads(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    p.photons = 200000;
    Image a = full(&g, &p, 1), b = full(&g, &p, 2), c = full(&g, &p, 1);
    p.seed = 2;
    Image other = full(&g, &p, 1);
    const size_t bytes = sizeof(float) * 4 * SIZE * SIZE;
    CHECK(memcmp(a.rgba, c.rgba, bytes) == 0);     /* the same run, the same image */
    CHECK(memcmp(a.rgba, other.rgba, bytes) != 0); /* the seed matters */
    double worst = 0.0, peak = 0.0;
    for (int i = 0; i < 4 * SIZE * SIZE; i++) {
        worst = fmax(worst, fabs((double)a.rgba[i] - b.rgba[i]));
        peak = fmax(peak, fabs((double)a.rgba[i]));
    }
    fprintf(stderr, "full, 1 thread vs 2: largest difference %.3g of a peak %.3g\n", worst, peak);
    CHECK(worst <= 1e-5 * peak);
    image_free(&a);
    image_free(&b);
    image_free(&c);
    image_free(&other);
    grid_free(&g);
}

static void test_bad_input(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    Image image = {0, 0, NULL};
    Diagnostic d;
    p.photons = 0;
    CHECK(render_full(&g, &p, NULL, &image, NULL, &d) == CLOUD_ERR_VALUE);
    CHECK(image.rgba == NULL);
    p = base_params();
    p.order = -1;
    CHECK(render_full(&g, &p, NULL, &image, NULL, &d) == CLOUD_ERR_VALUE);
    p = base_params();
    set3(p.view_direction, 0, 0, 0); /* a camera that cannot be: refused before any tracing */
    CHECK(render_full(&g, &p, NULL, &image, NULL, &d) != CLOUD_OK);
    /* an empty grid: nothing scatters, nothing is covered */
    VoxelGrid empty = filled_grid(8, 8, 8, 0.0f);
    p = base_params();
    image = full(&empty, &p, 0);
    double sum = 0.0;
    for (int i = 0; image.rgba && i < 4 * SIZE * SIZE; i++)
        sum += fabs(image.rgba[i]);
    CHECK(sum == 0.0);
    image_free(&image);
    grid_free(&empty);
    grid_free(&g);
}

/* The real spherical harmonics keep the addition theorem, Σ_m Y_lm(a)·Y_lm(b) =
 * (2l + 1)/(4π)·P_l(a·b), and the phase function's moments start at p_0 = 1 and fall
 * about as g^l. */
static void test_spherical_harmonics(void)
{
    const int band = 12;
    float ya[(12 + 1) * (12 + 1)], yb[(12 + 1) * (12 + 1)];
    vec3s a = glms_vec3_normalize((vec3s){{0.3f, -0.8f, 0.52f}}), b = glms_vec3_normalize((vec3s){{-0.6f, 0.1f, 0.79f}});
    sh_eval(band, a, ya);
    sh_eval(band, b, yb);
    double mu = glms_vec3_dot(a, b), p0 = 1.0, p1 = mu;
    for (int l = 0; l <= band; l++) {
        double pl = l == 0 ? 1.0 : l == 1 ? mu : ((2.0 * l - 1.0) * mu * p1 - (l - 1.0) * p0) / l;
        if (l >= 2) {
            p0 = p1;
            p1 = pl;
        }
        double sum = 0.0;
        for (int k = l * l; k < (l + 1) * (l + 1); k++)
            sum += (double)ya[k] * yb[k];
        CHECK_NEAR(sum, (2.0 * l + 1.0) / (4.0 * 3.14159265358979323846) * pl, 2e-5);
    }
    PhaseTable phase;
    phase_table_init(&phase, 0.75, 0.95);
    double moments[13];
    sh_phase_moments(&phase, band, moments);
    CHECK_NEAR(moments[0], 1.0, 1e-4);
    CHECK_NEAR(moments[1], 0.7612, 2e-3); /* the table's mean cosine */
    for (int l = 2; l <= band; l++)
        CHECK(moments[l] < moments[l - 1] && moments[l] > 0.0);
}

/* Many eyes: the light scored as spherical harmonics to band FULL_SH_BAND gives the
 * pictures of the exact per-eye sums from the same photons to within 3 % relative RMSE
 * and 1.5 % of brightness, side lit, back lit, from below and under a sky. */
static void test_band_agrees_with_exact(void)
{
    static const Case cases[] = {
        {"side lit", {10, 15, -70}, {-0.1, -0.2, 1}, {1, -1.5, 0.5}, SKY_NONE},
        {"back lit", {10, 15, -70}, {-0.1, -0.2, 1}, {-0.2, -0.4, -1}, SKY_NONE},
        {"seen from below", {5, -70, 3}, {0, 1, 0}, {0.4, -1, 0.3}, SKY_NONE},
        {"Preetham sky", {10, 15, -70}, {-0.1, -0.2, 1}, {0.5, -0.6, 0.8}, SKY_PREETHAM},
    };
    VoxelGrid g = small_round_cloud();
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const Case *c = &cases[i];
        RenderParams p = base_params();
        memcpy(p.observer, c->observer, sizeof p.observer);
        memcpy(p.view_direction, c->view, sizeof p.view_direction);
        memcpy(p.light_vector, c->light, sizeof p.light_vector);
        p.sky = c->sky;
        p.photons = 1600000;
        CloudPhysics physics;
        Diagnostic d;
        CHECK(cloud_method_setup(&method_full, &g, &p, &physics, &d) == CLOUD_OK);
        CameraSpec view = camera_spec_of(&p);
        Image images[2];
        for (int k = 0; k < 2; k++) {
            FullScene *scene = NULL;
            CHECK(full_scene_create_band(&physics, &view, 1, NULL, k ? FULL_SH_BAND : 0, &scene, &d) == CLOUD_OK);
            CHECK(full_scene_render(scene, 0, NULL, &images[k], NULL, &d) == CLOUD_OK);
            full_scene_destroy(scene);
        }
        Agreement a = compare(&images[1], &images[0]);
        fprintf(stderr, "full, band %d vs exact per eye, %s: relative RMSE %.2f %%, brightness %.4f\n", FULL_SH_BAND,
                c->name, 100 * a.relative_rmse, a.brightness);
        CHECK(a.relative_rmse <= 0.03);
        CHECK_NEAR(a.brightness, 1.0, 0.015);
        image_free(&images[0]);
        image_free(&images[1]);
    }
    grid_free(&g);
}

/* --pixel-samples 4: the 2 x 2 strata's centres are the pixel centres of the picture at
 * twice the resolution and half the pixel distance, so the picture is that one averaged
 * over 2 x 2 blocks (a box filter), to float rounding; 1 is the centre ray, unchanged. */
static void test_pixel_samples(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    p.order = 1;
    Image one = full(&g, &p, 0);
    p.pixel_samples = 1;
    Image again = full(&g, &p, 0);
    CHECK(memcmp(one.rgba, again.rgba, sizeof(float) * 4 * SIZE * SIZE) == 0);
    p.pixel_samples = 4;
    Image four = full(&g, &p, 0);
    p.pixel_samples = 1;
    p.width = p.height = 2 * SIZE;
    p.pixel_distance *= 0.5;
    Image fine = full(&g, &p, 0);
    double worst = 0.0, peak = 0.0, changed = 0.0;
    for (int v = 0; v < SIZE; v++)
        for (int u = 0; u < SIZE; u++)
            for (int c = 0; c < 4; c++) {
                double box = 0.0;
                for (int k = 0; k < 4; k++)
                    box += 0.25 * image_pixel(&fine, 2 * u + (k & 1), 2 * v + (k >> 1))[c];
                double got = image_pixel(&four, u, v)[c];
                worst = fmax(worst, fabs(got - box));
                peak = fmax(peak, fabs(box));
                changed = fmax(changed, fabs(got - image_pixel(&one, u, v)[c]));
            }
    fprintf(stderr, "full, 4 pixel samples vs the 2x picture boxed: largest difference %.3g of a peak %.3g "
                    "(%.3g from the centre rays)\n", worst, peak, changed);
    CHECK(worst <= 1e-4 * peak);
    CHECK(changed > 1e-3 * peak); /* the edges did change */
    image_free(&one);
    image_free(&again);
    image_free(&four);
    image_free(&fine);
    grid_free(&g);
}

/* `test_full harmonics` runs the tests of the many-eye scoring and of pixel samples, plain
 * `test_full` the rest: two CTest entries, so that neither runs past its timeout under the
 * sanitizers (each traces millions of photons). */
/* The boundary's correction (lighttrace.c, correct_boundary): a field that changes
 * linearly across a ball's skin, smoothed 10 passes. The plain normalised convolution
 * gives the skin the value of the kernel's centroid, inwards; corrected, the skin keeps
 * most of its own value (a linear field is what the first-order correction is exact for,
 * but the gradient it moves along is itself taken from the smoothed field, flattened at
 * the skin), and inside, where the kernel is whole, both are the field itself. */
static void test_boundary_correction(void)
{
    const int cells[3] = {40, 40, 40};
    const size_t n = 40 * 40 * 40;
    unsigned *occupied = calloc(n, sizeof *occupied);
    float *plain = calloc(n, sizeof *plain), *corrected = calloc(n, sizeof *corrected);
    CHECK(occupied && plain && corrected);
    if (!occupied || !plain || !corrected)
        return;
    for (int z = 0; z < 40; z++)
        for (int y = 0; y < 40; y++)
            for (int x = 0; x < 40; x++) {
                size_t c = (size_t)x + 40 * ((size_t)y + 40 * (size_t)z);
                double dx = x - 19.5, dy = y - 19.5, dz = z - 19.5;
                occupied[c] = dx * dx + dy * dy + dz * dz <= 18.0 * 18.0;
                plain[c] = corrected[c] = occupied[c] ? (float)(1.0 + 0.05 * x) : 0.0f;
            }
    CHECK(light_smooth_means(plain, occupied, cells, 10, 0) == 0);
    CHECK(light_smooth_means(corrected, occupied, cells, 10, 1) == 0);
    double worst_plain = 0.0, worst_corrected = 0.0, worst_inside = 0.0, sum_plain = 0.0, sum_corrected = 0.0;
    for (int z = 0; z < 40; z++)
        for (int y = 0; y < 40; y++)
            for (int x = 0; x < 40; x++) {
                size_t c = (size_t)x + 40 * ((size_t)y + 40 * (size_t)z);
                if (!occupied[c])
                    continue;
                double truth = 1.0 + 0.05 * x, dx = x - 19.5, dy = y - 19.5, dz = z - 19.5;
                double a = fabs(plain[c] - truth), b = fabs(corrected[c] - truth);
                worst_plain = fmax(worst_plain, a);
                sum_plain += a;
                sum_corrected += b;
                worst_corrected = fmax(worst_corrected, b);
                if (dx * dx + dy * dy + dz * dz <= 4.0 * 4.0)
                    worst_inside = fmax(worst_inside, b);
            }
    printf("boundary correction: error summed over the ball %.2f plain, %.2f corrected; worst %.4f plain, "
           "%.4f corrected, %.2g inside\n", sum_plain, sum_corrected, worst_plain, worst_corrected, worst_inside);
    CHECK(worst_plain > 0.05);                    /* the bias the correction is for */
    CHECK(sum_corrected < 0.4 * sum_plain);       /* two thirds of it gone (measured: 0.33) */
    CHECK(worst_corrected < 0.5 * worst_plain);   /* and of the worst, more than half (0.42) */
    CHECK(worst_inside < 1e-4);                   /* and nothing changed where the kernel is whole */
    free(occupied);
    free(plain);
    free(corrected);
}

/* The sky photons' entry masks (lighttrace.c, sky_masks_build) hold every line that
 * meets the cloud: none of 20 000 lines through random points of the cloud, in random
 * directions, crosses its bin's plane outside the mask (a miss would be light no photon
 * brings, a darker cloud); and they are tighter than the bounding sphere's cross-section
 * the sky photons entered through before, most of all for a cloud that fills little of
 * its box. On the dense cloud of the other tests, on two small balls at opposite corners
 * of a 64³ box, and on a sheet one voxel thick. */
static void test_sky_masks(void)
{
    VoxelGrid round = small_round_cloud(), balls, sheet;
    CHECK(grid_init(&balls, 64, 64, 64, NULL) == CLOUD_OK);
    CHECK(grid_init(&sheet, 80, 1, 48, NULL) == CLOUD_OK);
    for (int k = 0; k < 64; k++)
        for (int j = 0; j < 64; j++)
            for (int i = 0; i < 64; i++) {
                double a = (i - 8.0) * (i - 8.0) + (j - 8.0) * (j - 8.0) + (k - 8.0) * (k - 8.0);
                double b = (i - 55.0) * (i - 55.0) + (j - 55.0) * (j - 55.0) + (k - 55.0) * (k - 55.0);
                balls.density[grid_index(&balls, i, j, k)] = a < 36.0 || b < 36.0 ? 1.0f : 0.0f;
            }
    for (size_t q = 0; q < (size_t)80 * 48; q++)
        sheet.density[q] = 0.5f;
    const VoxelGrid *grids[3] = {&round, &balls, &sheet};
    const char *names[3] = {"dense cloud", "two balls", "sheet"};
    const double most[3] = {0.9, 0.25, 0.6}; /* the area ratio each must stay under */
    for (int c = 0; c < 3; c++) {
        Medium m;
        const double position[3] = {3.25, -1.5, 0.75};
        medium_init(&m, grids[c], position, 100.0, 10.0);
        double ratio = 0.0;
        long long misses = light_sky_mask_misses(&m, 20000, 7, &ratio);
        printf("sky masks, %s: %lld of 20000 lines outside, mean area %.3f of the bounding sphere's disc\n", names[c],
               misses, ratio);
        CHECK(misses == 0);
        CHECK(ratio > 0.0 && ratio < most[c]);
    }
    grid_free(&round);
    grid_free(&balls);
    grid_free(&sheet);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "harmonics") == 0) {
        test_pixel_samples();
        test_spherical_harmonics();
        test_band_agrees_with_exact();
        CHECK_DONE();
    }
    test_order_one_is_nishita();
    test_uniform_sky_all_round();
    test_seed_and_threads();
    test_bad_input();
    test_boundary_correction();
    test_sky_masks();
    test_agrees_with_pathtrace();
    test_converges();
    CHECK_DONE();
}
