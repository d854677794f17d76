/* test_generator — densities against SPEC §3's closed form at chosen voxels, clamping,
 * and the noise rules: deterministic, bounded, zero outside, thread-count independent. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "cumulus.h"
#include "generator.h"

static CloudDesc make_cloud(int n)
{
    CloudDesc desc;
    cloud_desc_init(&desc);
    for (int a = 0; a < 3; a++) {
        desc.min[a] = -n;
        desc.max[a] = n;
    }
    return desc;
}

static Ellipsoid ellipsoid(double cx, double cy, double cz, double a, double b, double c,
                           double center_density, double border_density)
{
    Ellipsoid e;
    memset(&e, 0, sizeof e);
    e.center[0] = cx;
    e.center[1] = cy;
    e.center[2] = cz;
    e.semiaxis[0] = a;
    e.semiaxis[1] = b;
    e.semiaxis[2] = c;
    e.center_density = center_density;
    e.border_density = border_density;
    return e;
}

/* Density at object point (x,y,z) of a grid generated from desc. */
static float at(const CloudDesc *desc, const VoxelGrid *g, int x, int y, int z)
{
    return g->density[grid_index(g, x - desc->min[0], y - desc->min[1], z - desc->min[2])];
}

static void test_single_ellipsoid(void)
{
    CloudDesc desc = make_cloud(12);
    Ellipsoid e[1] = {ellipsoid(0, 0, 0, 10, 5, 8, 0.8, 0.2)};
    desc.ellipsoids = e;
    desc.ellipsoid_count = 1;
    VoxelGrid g;
    Diagnostic d;
    CHECK(generator_build_grid(&desc, NULL, &g, &d) == CLOUD_OK);
    CHECK(g.nx == 25 && g.ny == 25 && g.nz == 25);
    CHECK_NEAR(at(&desc, &g, 0, 0, 0), 0.8, 1e-7);                    /* centre */
    CHECK_NEAR(at(&desc, &g, 5, 0, 0), 0.8 + (0.2 - 0.8) * 0.5, 1e-7); /* r = ½ on x */
    CHECK_NEAR(at(&desc, &g, 0, 0, 4), 0.5, 1e-7);                    /* r = ½ on z */
    CHECK_NEAR(at(&desc, &g, 10, 0, 0), 0.2, 1e-7);                   /* border, r = 1 */
    CHECK_NEAR(at(&desc, &g, 0, -5, 0), 0.2, 1e-7);
    CHECK(at(&desc, &g, 11, 0, 0) == 0.0f);                           /* outside */
    CHECK(at(&desc, &g, 0, 6, 0) == 0.0f);
    CHECK(at(&desc, &g, 8, 4, 0) == 0.0f); /* r² = 0.64 + 0.64 > 1 */
    /* r = √(0.36 + 0.16 + 0.25) at (6, 2, 4): the linear blend of SPEC §3. */
    double r = sqrt(0.36 + 0.16 + 0.25);
    CHECK_NEAR(at(&desc, &g, 6, 2, 4), 0.8 - 0.6 * r, 1e-7);
    /* Every voxel agrees with the closed form. */
    int bad = 0;
    for (int z = -12; z <= 12; z++)
        for (int y = -12; y <= 12; y++)
            for (int x = -12; x <= 12; x++) {
                double u = x / 10.0, v = y / 5.0, w = z / 8.0;
                double rr = sqrt(u * u + v * v + w * w);
                double want = rr <= 1.0 ? 0.8 - 0.6 * rr : 0.0;
                if (fabs(at(&desc, &g, x, y, z) - want) > 1e-7)
                    bad++;
            }
    CHECK(bad == 0);
    grid_free(&g);
}

static void test_offset_grid_and_decimal_ellipsoid(void)
{
    CloudDesc desc;
    cloud_desc_init(&desc);
    desc.min[0] = 100; desc.max[0] = 120;
    desc.min[1] = -5;  desc.max[1] = 5;
    desc.min[2] = 7;   desc.max[2] = 9;
    Ellipsoid e[1] = {ellipsoid(110.5, 0, 8, 4.5, 2.5, 3, 1.0, 0.0)};
    desc.ellipsoids = e;
    desc.ellipsoid_count = 1;
    VoxelGrid g;
    CHECK(generator_build_grid(&desc, NULL, &g, NULL) == CLOUD_OK);
    CHECK(g.nx == 21 && g.ny == 11 && g.nz == 3);
    CHECK_NEAR(at(&desc, &g, 110, 0, 8), 1.0 - 0.5 / 4.5, 1e-7);
    CHECK_NEAR(at(&desc, &g, 113, 1, 9), generator_ellipsoid_density(&e[0], 113, 1, 9), 1e-7);
    CHECK(at(&desc, &g, 115, 0, 8) == 0.0f); /* 4.5 away: r = 1, border density 0 */
    CHECK(at(&desc, &g, 100, 0, 8) == 0.0f);
    grid_free(&g);
}

static void test_overlap_clamps(void)
{
    CloudDesc desc = make_cloud(10);
    Ellipsoid e[2] = {ellipsoid(-2, 0, 0, 6, 6, 6, 0.7, 0.7), ellipsoid(2, 0, 0, 6, 6, 6, 0.7, 0.7)};
    desc.ellipsoids = e;
    desc.ellipsoid_count = 2;
    VoxelGrid g;
    CHECK(generator_build_grid(&desc, NULL, &g, NULL) == CLOUD_OK);
    CHECK(at(&desc, &g, 0, 0, 0) == 1.0f);    /* 0.7 + 0.7 clamps to 1 */
    CHECK_NEAR(at(&desc, &g, -7, 0, 0), 0.7, 1e-7); /* only the first */
    CHECK_NEAR(at(&desc, &g, 7, 0, 0), 0.7, 1e-7);  /* only the second */
    grid_free(&g);
    /* Overlap below 1 adds exactly. */
    e[0].center_density = e[0].border_density = 0.25;
    e[1].center_density = e[1].border_density = 0.5;
    CHECK(generator_build_grid(&desc, NULL, &g, NULL) == CLOUD_OK);
    CHECK_NEAR(at(&desc, &g, 0, 0, 0), 0.75, 1e-7);
    grid_free(&g);
}

static void test_empty_cloud(void)
{
    CloudDesc desc = make_cloud(3);
    VoxelGrid g;
    CHECK(generator_build_grid(&desc, NULL, &g, NULL) == CLOUD_OK);
    GridSummary s = grid_summarize(&g);
    CHECK(s.occupied_count == 0 && s.voxel_count == 343);
    grid_free(&g);
}

static void test_noise_rules(void)
{
    CloudDesc desc = make_cloud(20);
    Ellipsoid e[2] = {ellipsoid(-4, 0, 0, 14, 9, 12, 0.6, 0.1), ellipsoid(6, 3, 0, 9, 9, 9, 0.5, 0.2)};
    desc.ellipsoids = e;
    desc.ellipsoid_count = 2;
    VoxelGrid plain, noisy, again, one_thread, three_threads, other_seed;
    CHECK(generator_build_grid(&desc, NULL, &plain, NULL) == CLOUD_OK);
    desc.noise.factor_percent = 40.0;
    desc.noise.scale_voxels = 8.0;
    CHECK(generator_build_grid(&desc, NULL, &noisy, NULL) == CLOUD_OK);
    CHECK(generator_build_grid(&desc, NULL, &again, NULL) == CLOUD_OK);
    GeneratorOptions one = {1}, three = {3};
    CHECK(generator_build_grid(&desc, &one, &one_thread, NULL) == CLOUD_OK);
    CHECK(generator_build_grid(&desc, &three, &three_threads, NULL) == CLOUD_OK);
    desc.noise.seed = 777;
    CHECK(generator_build_grid(&desc, NULL, &other_seed, NULL) == CLOUD_OK);

    size_t n = grid_voxel_count(&plain), changed = 0, seed_differs = 0, out_of_bounds = 0,
           grown = 0;
    for (size_t i = 0; i < n; i++) {
        double p = plain.density[i], q = noisy.density[i];
        if (p == 0.0 && q != 0.0)
            grown++;
        /* ρ' = ρ(1 + 0.4 N), N ∈ [−1,1], clamped to [0,1] */
        double lo = p * 0.6 - 1e-6, hi = fmin(1.0, p * 1.4) + 1e-6;
        if (q < lo || q > hi)
            out_of_bounds++;
        if (fabs(p - q) > 1e-6)
            changed++;
        if (noisy.density[i] != other_seed.density[i])
            seed_differs++;
    }
    CHECK(grown == 0);
    CHECK(out_of_bounds == 0);
    CHECK(changed > n / 20);
    CHECK(seed_differs > n / 20);
    CHECK(memcmp(noisy.density, again.density, n * sizeof(float)) == 0);
    CHECK(memcmp(noisy.density, one_thread.density, n * sizeof(float)) == 0);
    CHECK(memcmp(noisy.density, three_threads.density, n * sizeof(float)) == 0);
    grid_free(&plain);
    grid_free(&noisy);
    grid_free(&again);
    grid_free(&one_thread);
    grid_free(&three_threads);
    grid_free(&other_seed);
}

static void test_per_ellipsoid_noise(void)
{
    CloudDesc desc = make_cloud(15);
    Ellipsoid e[2] = {ellipsoid(-6, 0, 0, 8, 8, 8, 0.5, 0.5), ellipsoid(6, 0, 0, 8, 8, 8, 0.5, 0.5)};
    e[1].noise_factor_percent = 50.0;
    desc.ellipsoids = e;
    desc.ellipsoid_count = 2;
    desc.noise.scale_voxels = 4.0;
    VoxelGrid g;
    CHECK(generator_build_grid(&desc, NULL, &g, NULL) == CLOUD_OK);
    /* The first ellipsoid alone (x < −2 is outside the second) keeps its exact 0.5. */
    CHECK_NEAR(at(&desc, &g, -12, 0, 0), 0.5, 1e-7);
    CHECK_NEAR(at(&desc, &g, -6, 3, 2), 0.5, 1e-7);
    /* The second varies within 0.5·(1 ± 0.5), and does vary. */
    int varied = 0, bounded = 1;
    for (int x = 3; x <= 13; x++)
        for (int y = -3; y <= 3; y++) {
            float v = at(&desc, &g, x, y, 0);
            if (v < 0.25f - 1e-6f || v > 0.75f + 1e-6f)
                bounded = 0;
            if (fabsf(v - 0.5f) > 0.01f)
                varied = 1;
        }
    CHECK(bounded);
    CHECK(varied);
    CHECK(at(&desc, &g, 15, 0, 0) == 0.0f);
    grid_free(&g);
}

/* Issue 15: `shape cumulus` — bounded by its grown ellipsoid, a flat base, seeded and
 * thread-count independent, hardly an isolated voxel, and `shape
 * ellipsoids` is exactly the thesis. */
static void test_cumulus(void)
{
    CloudDesc desc = make_cloud(40);
    Ellipsoid e[2] = {ellipsoid(0, 0, 0, 30, 16, 26, 1.0, 0.7), ellipsoid(8, 14, 4, 16, 14, 15, 1.0, 0.7)};
    desc.ellipsoids = e;
    desc.ellipsoid_count = 2;
    VoxelGrid plain, explicit_plain;
    CHECK(generator_build_grid(&desc, NULL, &plain, NULL) == CLOUD_OK);
    desc.shape.kind = CLOUD_SHAPE_ELLIPSOIDS;
    desc.shape.billows = 0.4; /* read only for cumulus */
    CHECK(generator_build_grid(&desc, NULL, &explicit_plain, NULL) == CLOUD_OK);
    CHECK(memcmp(plain.density, explicit_plain.density, grid_voxel_count(&plain) * sizeof(float)) == 0);

    desc.shape.kind = CLOUD_SHAPE_CUMULUS;
    desc.shape.billows = 0.3;
    desc.shape.has_base = 1;
    desc.shape.base_y = -8;
    desc.noise.seed = 7;
    VoxelGrid one, two, again, other;
    GeneratorOptions t1 = {.threads = 1}, t2 = {.threads = 2};
    CHECK(generator_build_grid(&desc, &t1, &one, NULL) == CLOUD_OK);
    CHECK(generator_build_grid(&desc, &t2, &two, NULL) == CLOUD_OK);
    CHECK(generator_build_grid(&desc, &t2, &again, NULL) == CLOUD_OK);
    size_t bytes = grid_voxel_count(&one) * sizeof(float);
    CHECK(memcmp(one.density, two.density, bytes) == 0);
    CHECK(memcmp(two.density, again.density, bytes) == 0);
    desc.noise.seed = 8;
    CHECK(generator_build_grid(&desc, &t2, &other, NULL) == CLOUD_OK);
    CHECK(memcmp(one.density, other.density, bytes) != 0);

    /* Zero below the base (its half-voxel ramp aside) and outside the grown ellipsoids;
     * the billows do differ from the plain ellipsoids; no isolated occupied voxel. */
    int below = 0, outside = 0, differs = 0, isolated = 0, occupied = 0, bounded = 1;
    double A = desc.shape.billows;
    for (int z = -40; z <= 40; z++)
        for (int y = -40; y <= 40; y++)
            for (int x = -40; x <= 40; x++) {
                float v = at(&desc, &one, x, y, z);
                if (v < 0.0f || v > 1.0f)
                    bounded = 0;
                if (v != at(&desc, &plain, x, y, z))
                    differs = 1;
                if (v <= 0.0f)
                    continue;
                occupied++;
                if (y < -8)
                    below = 1;
                int in_any = 0;
                for (int k = 0; k < 2; k++) {
                    double r2 = 0;
                    double p[3] = {x, y, z};
                    for (int a = 0; a < 3; a++) {
                        double q = (p[a] - e[k].center[a]) / (e[k].semiaxis[a] * (1 + A) + 3.0);
                        r2 += q * q;
                    }
                    in_any |= r2 <= 1.0;
                }
                if (!in_any)
                    outside = 1;
                int neighbours = 0;
                const int dx[6] = {-1, 1, 0, 0, 0, 0}, dy[6] = {0, 0, -1, 1, 0, 0}, dz[6] = {0, 0, 0, 0, -1, 1};
                for (int n = 0; n < 6; n++) {
                    int a = x + dx[n], b = y + dy[n], c = z + dz[n];
                    if (a >= -40 && a <= 40 && b >= -40 && b <= 40 && c >= -40 && c <= 40 &&
                        at(&desc, &one, a, b, c) > 0.0f)
                        neighbours++;
                }
                if (neighbours == 0)
                    isolated++;
            }
    CHECK(bounded);
    CHECK(!below);
    CHECK(!outside);
    CHECK(differs);
    CHECK(occupied > 10000);
    CHECK(isolated * 1000 <= occupied); /* speckle: at most 0.1 % (the bench measures ~0.005 %) */
    /* The billow basis stays in [0,1] and is a pure function of its arguments. */
    int basis_ok = 1;
    for (int i = 0; i < 2000; i++) {
        double x = i * 0.37, y = i * 0.11 - 50, z = -i * 0.23;
        double b = cumulus_billow(3, i % 5, x, y, z);
        if (!(b >= 0.0 && b <= 1.0) || b != cumulus_billow(3, i % 5, x, y, z))
            basis_ok = 0;
    }
    CHECK(basis_ok);
    grid_free(&plain);
    grid_free(&explicit_plain);
    grid_free(&one);
    grid_free(&two);
    grid_free(&again);
    grid_free(&other);
}

/* Occupied voxels of g with density > 0, and how many of them have no occupied
 * 6-neighbour. */
static int occupied_voxels(const VoxelGrid *g, int *isolated)
{
    int n = 0;
    *isolated = 0;
    for (int z = 0; z < g->nz; z++)
        for (int y = 0; y < g->ny; y++)
            for (int x = 0; x < g->nx; x++) {
                if (!(g->density[grid_index(g, x, y, z)] > 0.0f))
                    continue;
                n++;
                int neighbours = 0;
                const int dx[6] = {-1, 1, 0, 0, 0, 0}, dy[6] = {0, 0, -1, 1, 0, 0}, dz[6] = {0, 0, 0, 0, -1, 1};
                for (int k = 0; k < 6; k++) {
                    int a = x + dx[k], b = y + dy[k], c = z + dz[k];
                    if (a >= 0 && a < g->nx && b >= 0 && b < g->ny && c >= 0 && c < g->nz &&
                        g->density[grid_index(g, a, b, c)] > 0.0f)
                        neighbours++;
                }
                if (neighbours == 0)
                    (*isolated)++;
            }
    return n;
}

/* The highest object y with an occupied voxel, and the widest |x| of one in row y. */
static int highest_y(const CloudDesc *desc, const VoxelGrid *g)
{
    for (int y = g->ny - 1; y >= 0; y--)
        for (int z = 0; z < g->nz; z++)
            for (int x = 0; x < g->nx; x++)
                if (g->density[grid_index(g, x, y, z)] > 0.0f)
                    return y + desc->min[1];
    return desc->min[1] - 1;
}

static int widest_x(const CloudDesc *desc, const VoxelGrid *g, int y)
{
    int widest = -1;
    for (int z = 0; z < g->nz; z++)
        for (int x = 0; x < g->nx; x++)
            if (g->density[grid_index(g, x, y - desc->min[1], z)] > 0.0f) {
                int ax = abs(x + desc->min[0]);
                widest = ax > widest ? ax : widest;
            }
    return widest;
}

/* Issue 15's second round: relief, turrets and taper — each changes the cloud as it says,
 * the rest of the model stays as it was, seeded and thread-count independent, no speckle. */
static void test_cumulus_relief_turrets_taper(void)
{
    CloudDesc desc = make_cloud(48);
    Ellipsoid e = ellipsoid(0, -10, 0, 34, 10, 30, 1.0, 0.7); /* flat: a_y << a_x */
    desc.ellipsoids = &e;
    desc.ellipsoid_count = 1;
    desc.shape.kind = CLOUD_SHAPE_CUMULUS;
    desc.shape.billows = 0.5;
    desc.shape.lobe_size_voxels = 16;
    desc.shape.has_base = 1;
    desc.shape.base_y = -14;
    desc.noise.seed = 5;
    GeneratorOptions t1 = {.threads = 1}, t2 = {.threads = 2};
    VoxelGrid billows, relief, relief2, turrets, tapered;
    CHECK(generator_build_grid(&desc, &t2, &billows, NULL) == CLOUD_OK);
    size_t bytes = grid_voxel_count(&billows) * sizeof(float);

    /* relief: the top's lobes as tall as the lobe size says, not A of the short axis:
     * billows 0.5 reach at most a_y·1.5 + 2 above the centre, relief 1 well beyond. */
    int top_billows = highest_y(&desc, &billows);
    CHECK(top_billows <= -10 + 15 + 2);
    desc.shape.relief = 1.0;
    CHECK(generator_build_grid(&desc, &t1, &relief, NULL) == CLOUD_OK);
    CHECK(generator_build_grid(&desc, &t2, &relief2, NULL) == CLOUD_OK);
    CHECK(memcmp(relief.density, relief2.density, bytes) == 0);
    int top_relief = highest_y(&desc, &relief);
    CHECK(top_relief > -10 + 15 + 2);
    CHECK(top_relief <= -10 + 10 + 16 + 2); /* never beyond a_y + V·L_0 + the ramp */
    int isolated, occupied = occupied_voxels(&relief, &isolated);
    CHECK(occupied > 20000);
    CHECK(isolated * 1000 <= occupied);

    /* turrets: fewer cells hold a lobe, so the basis is never larger and often smaller;
     * all cells is the plain basis bit for bit. */
    int never_larger = 1, smaller = 0, same_all = 1;
    for (int i = 0; i < 4000; i++) {
        double x = i * 0.37, y = i * 0.11 - 50, z = -i * 0.23;
        double full = cumulus_billow(3, i % 5, x, y, z);
        double half = cumulus_billow_cover(3, i % 5, CUMULUS_COVER_ALL / 2, x, y, z);
        if (half > full)
            never_larger = 0;
        if (half < full)
            smaller++;
        if (cumulus_billow_cover(3, i % 5, CUMULUS_COVER_ALL, x, y, z) != full)
            same_all = 0;
    }
    CHECK(never_larger);
    CHECK(smaller > 400);
    CHECK(same_all);
    desc.shape.cover = 0.5;
    CHECK(generator_build_grid(&desc, &t2, &turrets, NULL) == CLOUD_OK);
    CHECK(memcmp(turrets.density, relief.density, bytes) != 0);
    int turret_isolated, turret_occupied = occupied_voxels(&turrets, &turret_isolated);
    CHECK(turret_occupied < occupied);
    CHECK(turret_isolated * 1000 <= turret_occupied);

    /* taper: narrower at the base, the same bits above the taper's height. */
    desc.shape.taper = 0.3;
    desc.shape.taper_height = 0.25;
    CHECK(generator_build_grid(&desc, &t2, &tapered, NULL) == CLOUD_OK);
    int top = highest_y(&desc, &turrets);
    CHECK(highest_y(&desc, &tapered) == top);
    CHECK(widest_x(&desc, &tapered, -13) < widest_x(&desc, &turrets, -13) * 2 / 3);
    double top_y = -10 + 10 + 16.0; /* the model's top: a_y + V·L_0 above the centre */
    int above = (int)ceil(-14 + 0.25 * (top_y + 14)) + 1, same_above = 1;
    for (int y = above; y <= 48; y++)
        for (int z = -48; z <= 48; z++)
            for (int x = -48; x <= 48; x++)
                if (at(&desc, &tapered, x, y, z) != at(&desc, &turrets, x, y, z))
                    same_above = 0;
    CHECK(same_above);
    grid_free(&billows);
    grid_free(&relief);
    grid_free(&relief2);
    grid_free(&turrets);
    grid_free(&tapered);
}

int main(void)
{
    test_cumulus();
    test_cumulus_relief_turrets_taper();
    test_single_ellipsoid();
    test_offset_grid_and_decimal_ellipsoid();
    test_overlap_clamps();
    test_empty_cloud();
    test_noise_rules();
    test_per_ellipsoid_noise();
    CHECK_DONE();
}
