/* test_pathtrace — the Monte-Carlo ground truth against closed forms and conservation:
 * Beer–Lambert alpha, thin-slab single scattering within the estimated noise, energy
 * (albedo 1: the light leaving in all directions equals the sunlight intercepted), the
 * per-order images, thread independence, and agreement with method nishita where both
 * are exact (single scattering) plus the stated cost of the pattern at orders 2 and 3.
 * Usage: test_pathtrace [CUMULUS_DENSITY_FILE] */
#include <cglm/struct.h>
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "render_fixture.h"
#include "nishita.h"
#include "pathtrace.h"
#include "pattern.h"
#include "phase.h"
#include "medium.h"

#define PI 3.14159265358979323846



static PathTraceResult trace(const VoxelGrid *g, const RenderParams *p, int threads)
{
    PathTraceResult r;
    Diagnostic d;
    RenderOptions o = {threads, NULL, NULL};
    CloudStatus s = render_pathtrace(g, p, &o, &r, NULL, &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "pathtrace failed: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    return r;
}

static RenderParams base_params(void)
{
    RenderParams p;
    render_params_init(&p);
    p.picture_plane_distance = 1.0;
    p.method = RENDER_METHOD_PATHTRACE;
    return p;
}

static void test_slab(void)
{
    const int thickness = 4;
    const double tau = 0.05, theta0 = 30.0 * PI / 180.0, mu0 = cos(theta0);
    VoxelGrid g = filled_grid(96, thickness, 96, 1.0f);
    RenderParams p = base_params();
    p.voxel_size_m = tau / thickness / 16.33 * 1000.0;
    p.order = 1;
    p.samples_per_pixel = 4000;
    p.pixel_distance = 0.0005;
    p.width = p.height = 8;
    set3(p.light_vector, sin(theta0), -cos(theta0), 0);
    set3(p.observer, 0, 200, 0);
    set3(p.view_direction, 0, -1, 0);
    PathTraceResult r = trace(&g, &p, 0);
    double p_back = phase_exact(-cos(theta0), p.asymmetry, p.mie_weight);
    double want = p_back * mu0 / (mu0 + 1.0) * (1.0 - exp(-tau * (1.0 / mu0 + 1.0)));
    double mean = 0.0, se2 = 0.0, alpha_error = 0.0;
    for (int i = 0; i < 64; i++) {
        mean += r.image.rgba[4 * i] / 64.0;
        se2 += pow(r.standard_error.rgba[4 * i], 2) / (64.0 * 64.0);
        alpha_error = fmax(alpha_error, fabs(r.image.rgba[4 * i + 3] - (1.0 - exp(-tau)))); /* rays ~vertical */
    }
    double se = sqrt(se2);
    fprintf(stderr, "slab: pathtrace %.6g ± %.2g, closed form %.6g\n", mean, se, want);
    CHECK(se < 0.01 * want); /* the test is sharp enough to mean something */
    CHECK(fabs(mean - want) <= 4.0 * se);
    CHECK(alpha_error < 1e-4);
    pathtrace_result_free(&r);
    grid_free(&g);
}

/* Light out = light in, for albedo 1: cameras all round a small cloud sum its radiant
 * intensity over the sphere; a fine lattice of sun rays gives the intercepted power. */
static void test_energy(void)
{
    const int n = 16;
    VoxelGrid g;
    grid_init(&g, n, n, n, NULL);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double x = i + 0.5 - n / 2.0, y = j + 0.5 - n / 2.0, z = k + 0.5 - n / 2.0;
                double r = sqrt(x * x + y * y + z * z) / 6.5;
                g.density[grid_index(&g, i, j, k)] = r < 1.0 ? (float)(1.0 - 0.5 * r) : 0.0f;
            }
    RenderParams p = base_params();
    p.voxel_size_m = 25.0; /* σ ≈ 0.4 per voxel at the centre: τ ≈ 4 through it */
    p.order = 0;
    p.samples_per_pixel = 6;
    set3(p.light_vector, 0.3, -1.0, 0.2);
    const double distance = 4000.0, half = 0.5 * n * sqrt(3.0);
    p.width = p.height = 20;
    double footprint = 2.0 * half / p.width; /* world units per pixel at the cloud */
    p.pixel_distance = footprint / distance;
    const int directions = 192;
    double power_out = 0.0;
    for (int i = 0; i < directions; i++) {
        vec3s w = pattern_sphere_direction(i, directions);
        set3(p.observer, distance * w.raw[0], distance * w.raw[1], distance * w.raw[2]);
        set3(p.view_direction, -w.raw[0], -w.raw[1], -w.raw[2]);
        p.seed = (uint32_t)(i + 1);
        PathTraceResult r = trace(&g, &p, 0);
        double intensity = 0.0;
        for (int px = 0; px < p.width * p.height; px++)
            intensity += r.image.rgba[4 * px] * footprint * footprint;
        power_out += intensity * 4.0 * PI / directions;
        pathtrace_result_free(&r);
    }
    Medium vol;
    medium_init(&vol, &g, p.cloud_position, p.extinction_per_km, p.voxel_size_m);
    vec3s l = glms_vec3_normalize((vec3s){{0.3f, -1.0f, 0.2f}});
    vec3s a = glms_vec3_normalize(glms_vec3_cross(l, (vec3s){{1, 0, 0}})), b = glms_vec3_cross(l, a);
    const int lattice = 400;
    const double spacing = 2.0 * half / lattice;
    double power_in = 0.0;
    for (int s = 0; s < lattice; s++)
        for (int t = 0; t < lattice; t++) {
            float u = (float)(-half + (s + 0.5) * spacing), v = (float)(-half + (t + 0.5) * spacing);
            vec3s start = glms_vec3_add(glms_vec3_scale(l, -100.0f),
                                        glms_vec3_add(glms_vec3_scale(a, u), glms_vec3_scale(b, v)));
            power_in += (1.0 - exp(-medium_optical_depth(&vol, start, l, 0.0f, FLT_MAX))) * spacing * spacing;
        }
    fprintf(stderr, "energy: scattered out %.4f, intercepted %.4f (ratio %.4f)\n", power_out, power_in,
            power_out / power_in);
    CHECK_NEAR(power_out / power_in, 1.0, 0.03);
    grid_free(&g);
}

static void test_orders_and_threads(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    set3(p.observer, 10, 15, -70);
    set3(p.view_direction, -0.1, -0.2, 1);
    set3(p.light_vector, 1, -1.5, 0.5);
    p.pixel_distance = 0.012;
    p.width = p.height = 24;
    p.samples_per_pixel = 8;
    p.order = 0;
    PathTraceResult a = trace(&g, &p, 1), b = trace(&g, &p, 3);
    size_t bytes = sizeof(float) * 4 * 24 * 24;
    CHECK(memcmp(a.image.rgba, b.image.rgba, bytes) == 0);
    CHECK(memcmp(a.standard_error.rgba, b.standard_error.rgba, bytes) == 0);
    double worst = 0.0, higher = 0.0;
    for (int i = 0; i < 24 * 24; i++) {
        double sum = 0.0;
        for (int o = 0; o < PATHTRACE_ORDER_IMAGES; o++)
            sum += a.orders[o].rgba[4 * i];
        worst = fmax(worst, fabs(sum - a.image.rgba[4 * i]));
        higher += a.orders[3].rgba[4 * i];
    }
    CHECK(worst <= 1e-6);
    CHECK(higher > 0.0); /* all orders: something beyond the third */
    /* --order 2 stops after the second event: nothing in orders 3 and above */
    p.order = 2;
    PathTraceResult c = trace(&g, &p, 0);
    double beyond = 0.0;
    for (int i = 0; i < 24 * 24; i++)
        beyond += c.orders[2].rgba[4 * i] + c.orders[3].rgba[4 * i];
    CHECK(beyond == 0.0);
    pathtrace_result_free(&a);
    pathtrace_result_free(&b);
    pathtrace_result_free(&c);
    grid_free(&g);
}

/* nishita and pathtrace at order 1 compute the same exact single scattering. */
static void test_agrees_with_nishita(const char *cumulus)
{
    VoxelGrid g;
    Diagnostic d;
    if (cumulus) {
        CHECK(grid_load_text(cumulus, &g, &d) == CLOUD_OK);
    } else {
        g = small_round_cloud();
    }
    RenderParams p = base_params();
    double cx = 0.0, cy = cumulus ? 30.0 : 0.0;
    p.cloud_position[1] = cy;
    set3(p.observer, cx, cy + 10, cumulus ? -300 : -80);
    set3(p.view_direction, 0, -0.03, 1);
    set3(p.light_vector, 1, -2, 1);
    p.pixel_distance = cumulus ? 0.0112 : 0.014;
    p.width = p.height = 40;
    p.samples_per_pixel = 192;
    int orders[3] = {1, 2, 3};
    for (int oi = 0; oi < 3; oi++) {
        p.order = orders[oi];
        PathTraceResult truth = trace(&g, &p, 0);
        Image fast;
        RenderOptions o = {0, NULL, NULL};
        CHECK(render_nishita(&g, &p, &o, &fast, NULL, &d) == CLOUD_OK);
        double sum_t = 0.0, sum_f = 0.0, se2 = 0.0, diff2 = 0.0;
        int covered = 0, outliers = 0;
        for (int i = 0; i < p.width * p.height; i++) {
            if (truth.image.rgba[4 * i + 3] <= 0.0f)
                continue;
            double t = truth.image.rgba[4 * i], f = fast.rgba[4 * i], se = truth.standard_error.rgba[4 * i];
            covered++;
            sum_t += t;
            sum_f += f;
            se2 += se * se;
            diff2 += (t - f) * (t - f);
            /* at the silhouette the path tracer's noise is ~0 (one voxel, full sun): there the
             * two differ by float rounding only, so the bound gets a 0.2 % floor */
            outliers += fabs(t - f) > 4.0 * se + 0.002 * fmax(t, f);
        }
        double mean_t = sum_t / covered;
        double rel_rmse = sqrt(diff2 / covered) / mean_t;
        double rel_noise = sqrt(se2 / covered) / mean_t;
        fprintf(stderr, "order %d: nishita vs pathtrace: mean %.4g vs %.4g, relative RMSE %.4f "
                        "(pathtrace noise %.4f), >4σ %d of %d pixels\n",
                p.order, sum_f / covered, mean_t, rel_rmse, rel_noise, outliers, covered);
        double ratio = sum_f / sum_t, ratio_noise = sqrt(se2) / sum_t;
        if (p.order == 1) {
            /* Both exact: the totals agree within the noise, and pixels rarely stray. */
            CHECK(fabs(ratio - 1.0) <= 4.0 * ratio_noise + 0.005);
            CHECK(outliers <= covered / 50 + 1);
        } else {
            /* The stated cost of the thesis' pattern (a homogeneous 11³ neighbourhood, the
             * central view direction): it misses light that scatters farther than the
             * neighbourhood. On this cumulus it keeps about 80 % of the 2nd order and 60 %
             * of the 3rd (README, "How close the thesis method is to the truth"). */
            CHECK(fabs(ratio - 1.0) <= (p.order == 2 ? 0.30 : 0.50));
        }
        image_free(&fast);
        pathtrace_result_free(&truth);
    }
    grid_free(&g);
}

/* A uniform sky of radiance S all round (below the horizon too), no sun, albedo 1: the
 * radiance field is S everywhere, so every pixel shows S·alpha whatever the cloud — for
 * each colour channel on its own. */
static void test_uniform_sky_all_round(void)
{
    VoxelGrid g = small_round_cloud();
    RenderParams p = base_params();
    set3(p.observer, 10, 15, -70);
    set3(p.view_direction, -0.1, -0.2, 1);
    set3(p.light_vector, 1, -1.5, 0.5);
    set3(p.sun_colour, 0, 0, 0);
    p.sky = SKY_UNIFORM;
    set3(p.sky_radiance, 0.2, 0.3, 0.5);
    set3(p.ground_radiance, 0.2, 0.3, 0.5);
    p.voxel_size_m = 30.0; /* thick enough for many orders */
    p.pixel_distance = 0.012;
    p.width = p.height = 24;
    p.samples_per_pixel = 96;
    p.order = 0;
    PathTraceResult r = trace(&g, &p, 0);
    double worst = 0.0;
    int covered = 0;
    for (int i = 0; i < 24 * 24; i++) {
        float a = r.image.rgba[4 * i + 3];
        if (a <= 0.0f)
            continue;
        covered++;
        for (int c = 0; c < 3; c++)
            worst = fmax(worst, fabs(r.image.rgba[4 * i + c] - p.sky_radiance[c] * a) / p.sky_radiance[c]);
    }
    fprintf(stderr, "uniform sky all round: worst |L - S alpha| / S = %.4f over %d pixels\n", worst, covered);
    CHECK(covered > 100);
    CHECK(worst < 0.03);
    pathtrace_result_free(&r);
    grid_free(&g);
}

/* Thin slab under a uniform sky over the upper hemisphere, single scattering, seen from
 * above: each sky direction of cosine μ' is a sun of irradiance S dω, so
 * L₁ = 2π S ∫₀¹ p(−μ') μ'/(μ' + 1) (1 − e^{−τ(1/μ' + 1)}) dμ'. */
static void test_hemisphere_sky_thin_slab(void)
{
    const double tau = 0.02;
    VoxelGrid g = filled_grid(256, 2, 256, 1.0f);
    RenderParams p = base_params();
    p.voxel_size_m = tau / 2 / 16.33 * 1000.0;
    p.order = 1;
    p.samples_per_pixel = 4000;
    p.pixel_distance = 0.0005;
    p.width = p.height = 8;
    set3(p.light_vector, 0, -1, 0);
    set3(p.sun_colour, 0, 0, 0);
    p.sky = SKY_UNIFORM;
    set3(p.sky_radiance, 1, 1, 1);
    set3(p.observer, 0, 300, 0);
    set3(p.view_direction, 0, -1, 0);
    PathTraceResult r = trace(&g, &p, 0);
    double want = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; i++) {
        double mu = (i + 0.5) / n;
        want += phase_exact(-mu, p.asymmetry, p.mie_weight) * mu / (mu + 1.0) * (1.0 - exp(-tau * (1.0 / mu + 1.0)));
    }
    want *= 2.0 * PI / n;
    double mean = 0.0, se2 = 0.0;
    for (int i = 0; i < 64; i++) {
        mean += r.image.rgba[4 * i] / 64.0;
        se2 += pow(r.standard_error.rgba[4 * i], 2) / (64.0 * 64.0);
    }
    fprintf(stderr, "hemisphere sky, thin slab: pathtrace %.6g ± %.2g, quadrature %.6g\n", mean, sqrt(se2), want);
    CHECK(fabs(mean - want) <= 4.0 * sqrt(se2) + 0.01 * want);
    pathtrace_result_free(&r);
    grid_free(&g);
}

int main(int argc, char **argv)
{
    test_uniform_sky_all_round();
    test_hemisphere_sky_thin_slab();
    test_slab();
    test_energy();
    test_orders_and_threads();
    test_agrees_with_nishita(argc > 1 ? argv[1] : NULL);
    CHECK_DONE();
}
