/* test_pattern — the reference pattern equals its definition (pattern.h): the self voxel
 * and a far voxel against independent quadratures, W₃ growing with the scattering of the
 * intermediate voxel, the mirror symmetry of the quadrature, thread independence, and the
 * scattering pass applying W the right way round (a lit voxel's light at its neighbour),
 * and the pattern of the eyes' mean against its definition. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "pattern.h"
#include "scatter.h"
#include "sunlight.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define PI 3.14159265358979323846

static vec3s unit(float x, float y, float z)
{
    return glms_vec3_normalize((vec3s){{x, y, z}});
}

/* W₂(0) = ∫ dω p(L·ω) p(ω·e) (1 − e^{−σR(ω)})/σ, R(ω) = distance from the centre of the
 * unit cube to its surface against ω, on a θ–φ grid. */
static double self_voxel(const PhaseTable *ph, vec3s l, vec3s e, double sigma)
{
    const int nt = 600, np = 1200;
    double sum = 0.0;
    for (int i = 0; i < nt; i++) {
        double th = (i + 0.5) * PI / nt;
        for (int j = 0; j < np; j++) {
            double phi = (j + 0.5) * 2.0 * PI / np;
            vec3s w = {{(float)(sin(th) * cos(phi)), (float)(sin(th) * sin(phi)), (float)cos(th)}};
            double r = 1e30;
            for (int a = 0; a < 3; a++)
                if (fabs(w.raw[a]) > 1e-12)
                    r = fmin(r, 0.5 / fabs(w.raw[a]));
            sum += phase_exact(glms_vec3_dot(l, w), ph->g, ph->mie_weight) *
                   phase_exact(glms_vec3_dot(w, e), ph->g, ph->mie_weight) * (1.0 - exp(-sigma * r)) /
                   sigma * sin(th);
        }
    }
    return sum * (PI / nt) * (2.0 * PI / np);
}

/* W₂(Δ) for a voxel away from the centre: ∫_{voxel} p(L·ω) p(ω·e) e^{−σr}/r² dV with
 * ω = the direction from the point to the centre, on 12³ sub-points. */
static double far_voxel(const PhaseTable *ph, vec3s l, vec3s e, double sigma, int dx, int dy, int dz)
{
    const int m = 12;
    double sum = 0.0;
    for (int c = 0; c < m; c++)
        for (int b = 0; b < m; b++)
            for (int a = 0; a < m; a++) {
                double x = dx - 0.5 + (a + 0.5) / m, y = dy - 0.5 + (b + 0.5) / m, z = dz - 0.5 + (c + 0.5) / m;
                double r = sqrt(x * x + y * y + z * z);
                vec3s w = {{(float)(-x / r), (float)(-y / r), (float)(-z / r)}};
                sum += phase_exact(glms_vec3_dot(l, w), ph->g, ph->mie_weight) *
                       phase_exact(glms_vec3_dot(w, e), ph->g, ph->mie_weight) * exp(-sigma * r) / (r * r);
            }
    return sum / (m * m * m);
}

static void test_definition(void)
{
    PhaseTable ph;
    phase_table_init(&ph, 0.75, 0.95);
    vec3s l = unit(0.3f, -1.0f, 0.2f), e = unit(0.1f, 0.2f, -1.0f);
    ReferencePattern p;
    const double sigma = 0.12;
    CHECK(pattern_compute(&p, &ph, l, e, sigma, 1.0, 11, 3, NULL) == CLOUD_OK);
    double want = self_voxel(&ph, l, e, sigma);
    CHECK_NEAR(p.w2[pattern_index(&p, 0, 0, 0)] / want, 1.0, 0.01);
    int far[][3] = {{4, 1, -2}, {-5, 0, 0}, {2, 3, 3}, {1, 1, 0}};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; i++) {
        double w = far_voxel(&ph, l, e, sigma, far[i][0], far[i][1], far[i][2]);
        double got = p.w2[pattern_index(&p, far[i][0], far[i][1], far[i][2])];
        if (fabs(got / w - 1.0) > 0.03)
            fprintf(stderr, "W2(%d,%d,%d) = %g, quadrature %g\n", far[i][0], far[i][1], far[i][2], got, w);
        CHECK_NEAR(got / w, 1.0, 0.03);
    }
    /* All weights are non-negative; the third order is there and smaller than the second. */
    double sum2 = 0.0, sum3 = 0.0;
    int negative = 0;
    for (size_t c = 0; c < pattern_cell_count(&p); c++) {
        negative += p.w2[c] < 0.0f || p.w3[c] < 0.0f;
        sum2 += p.w2[c];
        sum3 += p.w3[c];
    }
    CHECK(negative == 0);
    CHECK(sum3 > 0.0 && sum3 < sum2);
    pattern_free(&p);

    /* W₃ ∝ ω·σ_p where attenuation is negligible; W₂ does not care about ω. */
    ReferencePattern a, b;
    CHECK(pattern_compute(&a, &ph, l, e, 1e-4, 1.0, 7, 3, NULL) == CLOUD_OK);
    CHECK(pattern_compute(&b, &ph, l, e, 2e-4, 0.5, 7, 3, NULL) == CLOUD_OK);
    double s3a = 0.0, s3b = 0.0;
    for (size_t c = 0; c < pattern_cell_count(&a); c++) {
        s3a += a.w3[c];
        s3b += b.w3[c];
    }
    CHECK_NEAR(s3b / s3a, 1.0, 1e-3);
    pattern_free(&a);
    pattern_free(&b);
}

static void test_symmetry_and_threads(void)
{
    PhaseTable ph;
    phase_table_init(&ph, 0.75, 0.95);
    vec3s l = unit(0.0f, -1.0f, 0.5f), e = unit(0.0f, 0.3f, -1.0f); /* both in the plane x = 0 */
    ReferencePattern p, q;
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    omp_set_num_threads(1);
#endif
    CHECK(pattern_compute(&p, &ph, l, e, 0.1, 1.0, 9, 3, NULL) == CLOUD_OK);
#ifdef _OPENMP
    omp_set_num_threads(3);
#endif
    CHECK(pattern_compute(&q, &ph, l, e, 0.1, 1.0, 9, 3, NULL) == CLOUD_OK);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    size_t n = pattern_cell_count(&p);
    CHECK(memcmp(p.w2, q.w2, n * sizeof(float)) == 0);
    CHECK(memcmp(p.w3, q.w3, n * sizeof(float)) == 0);
    double worst = 0.0;
    for (int z = -4; z <= 4; z++)
        for (int y = -4; y <= 4; y++)
            for (int x = 1; x <= 4; x++) {
                float a = p.w2[pattern_index(&p, x, y, z)], b = p.w2[pattern_index(&p, -x, y, z)];
                float c = p.w3[pattern_index(&p, x, y, z)], d = p.w3[pattern_index(&p, -x, y, z)];
                worst = fmax(worst, fabs(a - b) / fmax(a, 1e-30));
                worst = fmax(worst, fabs(c - d) / fmax(c, 1e-30));
            }
    CHECK(worst < 1e-5);
    pattern_free(&p);
    pattern_free(&q);
}

/* Two lit voxels c and c + Δ: the scattering pass gives J(c) = W(0)·S(c) + W(Δ)·S(c+Δ). */
static void test_scattering_pass_orientation(void)
{
    PhaseTable ph;
    phase_table_init(&ph, 0.75, 0.95);
    vec3s l = unit(0.4f, -1.0f, 0.1f), e = unit(0.2f, 0.1f, -1.0f);
    ReferencePattern p;
    CHECK(pattern_compute(&p, &ph, l, e, 0.08, 1.0, 7, 3, NULL) == CLOUD_OK);
    VoxelGrid g;
    grid_init(&g, 12, 12, 12, NULL);
    int c[3] = {5, 6, 5}, delta[3] = {2, -1, 3};
    g.density[grid_index(&g, c[0], c[1], c[2])] = 0.5f;
    g.density[grid_index(&g, c[0] + delta[0], c[1] + delta[1], c[2] + delta[2])] = 1.0f;
    Medium vol;
    double position[3] = {0, 0, 0};
    medium_init(&vol, &g, position, 16.33, 10.0);
    SunTracer tracer;
    CHECK(sun_tracer_init(&tracer, &vol, l, NULL) == CLOUD_OK);
    VoxelField sun;
    CHECK(sun_field_compute(&sun, &tracer, NULL) == CLOUD_OK);
    VoxelField field;
    CHECK(scatter_compute(&vol, &sun, &p, 1.0, 3, &field, NULL) == CLOUD_OK);
    const float *jms = field.value;
    size_t ic = grid_index(&g, c[0], c[1], c[2]);
    size_t iy = grid_index(&g, c[0] + delta[0], c[1] + delta[1], c[2] + delta[2]);
    double s_c = vol.sigma_per_density * 0.5 * exp(-sun.value[ic]);
    double s_y = vol.sigma_per_density * 1.0 * exp(-sun.value[iy]);
    size_t self = pattern_index(&p, 0, 0, 0), there = pattern_index(&p, delta[0], delta[1], delta[2]),
           back = pattern_index(&p, -delta[0], -delta[1], -delta[2]);
    double want_c = (p.w2[self] + p.w3[self]) * s_c + (p.w2[there] + p.w3[there]) * s_y;
    double want_y = (p.w2[self] + p.w3[self]) * s_y + (p.w2[back] + p.w3[back]) * s_c;
    CHECK_NEAR(jms[ic] / want_c, 1.0, 1e-5);
    CHECK_NEAR(jms[iy] / want_y, 1.0, 1e-5);
    /* and nowhere else: empty voxels carry nothing */
    int elsewhere = 0;
    for (size_t i = 0; i < grid_voxel_count(&g); i++)
        elsewhere += i != ic && i != iy && jms[i] != 0.0f;
    CHECK(elsewhere == 0);
    voxel_field_free(&field);
    voxel_field_free(&sun);
    sun_tracer_free(&tracer);
    pattern_free(&p);
    grid_free(&g);
}

/* One basis serves every eye: the patterns made from it are those pattern_compute makes
 * for each eye on its own, bit for bit, and they differ between eyes. */
static void test_basis_shared_by_eyes(void)
{
    PhaseTable ph;
    phase_table_init(&ph, 0.75, 0.95);
    vec3s l = unit(0.4f, -1.0f, 0.3f);
    vec3s eyes[3] = {unit(0.1f, 0.2f, -1.0f), unit(-1.0f, 0.0f, 0.2f), unit(0.0f, -1.0f, 0.0f)};
    PatternBasis basis;
    CHECK(pattern_basis_init(&basis, &ph, l, 0.09, 7, 3, NULL) == CLOUD_OK);
    float first_w3 = 0.0f;
    for (int e = 0; e < 3; e++) {
        ReferencePattern shared, alone;
        CHECK(pattern_compute_for_eye(&shared, &basis, eyes[e], 0.9, NULL) == CLOUD_OK);
        CHECK(pattern_compute(&alone, &ph, l, eyes[e], 0.09, 0.9, 7, 3, NULL) == CLOUD_OK);
        size_t n = pattern_cell_count(&alone);
        CHECK(memcmp(shared.w2, alone.w2, n * sizeof(float)) == 0);
        CHECK(memcmp(shared.w3, alone.w3, n * sizeof(float)) == 0);
        float w3 = shared.w3[pattern_index(&shared, 1, 2, -1)];
        if (e == 0)
            first_w3 = w3;
        else
            CHECK(fabsf(w3 - first_w3) > 1e-3f * first_w3);
        pattern_free(&shared);
        pattern_free(&alone);
    }
    pattern_basis_free(&basis);
}

/* The pattern of the eyes' mean (pattern_compute_mean) holds 1/4π for p(ω·e): W₂ of a far
 * voxel is then ∫ p(L·ω)/4π e^{−σr}/r² dV; and with an isotropic phase function every
 * eye's pattern is that mean, W₃ too. */
static void test_mean_over_eyes(void)
{
    PhaseTable ph;
    phase_table_init(&ph, 0.75, 0.95);
    vec3s l = unit(0.3f, -1.0f, 0.2f);
    const double sigma = 0.12;
    PatternBasis basis;
    CHECK(pattern_basis_init(&basis, &ph, l, sigma, 11, 3, NULL) == CLOUD_OK);
    ReferencePattern mean;
    CHECK(pattern_compute_mean(&mean, &basis, 1.0, NULL) == CLOUD_OK);
    int far[][3] = {{4, 1, -2}, {-5, 0, 0}, {2, 3, 3}};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; i++) {
        /* far_voxel with an isotropic eye phase: the anisotropic one's p(L·ω) against 1/4π */
        const int m = 12;
        double want = 0.0;
        for (int c = 0; c < m; c++)
            for (int b = 0; b < m; b++)
                for (int a = 0; a < m; a++) {
                    double x = far[i][0] - 0.5 + (a + 0.5) / m, y = far[i][1] - 0.5 + (b + 0.5) / m,
                           z = far[i][2] - 0.5 + (c + 0.5) / m, r = sqrt(x * x + y * y + z * z);
                    vec3s w = {{(float)(-x / r), (float)(-y / r), (float)(-z / r)}};
                    want += phase_exact(glms_vec3_dot(l, w), ph.g, ph.mie_weight) / (4.0 * PI) * exp(-sigma * r) / (r * r);
                }
        want /= m * m * m;
        CHECK_NEAR(mean.w2[pattern_index(&mean, far[i][0], far[i][1], far[i][2])] / want, 1.0, 0.03);
    }
    pattern_free(&mean);
    pattern_basis_free(&basis);

    /* No parameters make the phase function isotropic (Rayleigh's part keeps 1 + cos²θ):
     * a table of 1/4π made by hand, which the pattern only looks up. */
    PhaseTable flat;
    phase_table_init(&flat, 0.0, 0.0);
    for (int i = 0; i < PHASE_TABLE_SIZE; i++)
        flat.value[i] = (float)(1.0 / (4.0 * PI));
    for (int i = 0; i < PHASE_COS_TABLE_SIZE; i++)
        flat.by_cos[i] = (float)(1.0 / (4.0 * PI));
    CHECK(pattern_basis_init(&basis, &flat, l, sigma, 7, 3, NULL) == CLOUD_OK);
    CHECK(pattern_compute_mean(&mean, &basis, 0.9, NULL) == CLOUD_OK);
    ReferencePattern eye;
    CHECK(pattern_compute_for_eye(&eye, &basis, unit(0.1f, 0.2f, -1.0f), 0.9, NULL) == CLOUD_OK);
    double worst = 0.0;
    for (size_t c = 0; c < pattern_cell_count(&eye); c++) {
        worst = fmax(worst, fabs((double)mean.w2[c] - eye.w2[c]) / fmax(1e-30, fabs((double)eye.w2[c])));
        worst = fmax(worst, fabs((double)mean.w3[c] - eye.w3[c]) / fmax(1e-30, fabs((double)eye.w3[c])));
    }
    CHECK(worst < 1e-3);
    pattern_free(&mean);
    pattern_free(&eye);
    pattern_basis_free(&basis);
}

int main(void)
{
    test_definition();
    test_mean_over_eyes();
    test_basis_shared_by_eyes();
    test_symmetry_and_threads();
    test_scattering_pass_orientation();
    CHECK_DONE();
}
