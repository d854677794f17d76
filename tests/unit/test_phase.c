/* test_phase — the tabulated phase function of SPEC §6: normalisation over the sphere,
 * Rayleigh at g = 0, and the Legendre moments of an independent solver's table
 * (shared/reference/thesis_phase_legendre_moments.txt, mean cosine 0.7612); the sampler
 * (its weights make it exact for the table: E[w·P_l(cos θ)] over u is the table's moment)
 * and the turn (unit out, at the angle asked, the azimuths' basis orthonormal, also where
 * the direction is ±z, which the branchless basis treats apart).
 * Usage: test_phase MOMENTS_FILE */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "phase.h"

#define PI 3.14159265358979323846

/* 2π ∫ p(θ) f(cosθ) sinθ dθ by the midpoint rule on a fine θ grid (the forward peak is narrow). */
static double sphere_moment(const PhaseTable *t, int legendre_l)
{
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        double theta = (i + 0.5) * PI / n, mu = cos(theta);
        double p0 = 1.0, p1 = mu, pl = legendre_l == 0 ? 1.0 : mu;
        for (int l = 2; l <= legendre_l; l++) {
            pl = ((2.0 * l - 1.0) * mu * p1 - (l - 1.0) * p0) / l;
            p0 = p1;
            p1 = pl;
        }
        sum += phase_lookup_angle(t, (float)theta) * pl * sin(theta);
    }
    return 2.0 * PI * sum * PI / n;
}

/* The sampler over N stratified u: the mean of w·P_l(cos θ) for l = 0, 1, 2, and the
 * weights' range. */
static void sampler_moments(const PhaseTable *t, double moment[3], double *w_lo, double *w_hi)
{
    const int n = 1000000;
    moment[0] = moment[1] = moment[2] = 0.0;
    *w_lo = HUGE_VAL;
    *w_hi = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        float w;
        double mu = phase_sample(t, (i + 0.5) / n, &w);
        moment[0] += w;
        moment[1] += w * mu;
        moment[2] += w * 0.5 * (3.0 * mu * mu - 1.0);
        *w_lo = w < *w_lo ? w : *w_lo;
        *w_hi = w > *w_hi ? w : *w_hi;
    }
    for (int l = 0; l < 3; l++)
        moment[l] /= n;
}

static void check_turn(vec3s d)
{
    d = glms_vec3_normalize(d);
    for (int k = 0; k < 7; k++) {
        float cos_theta = -0.9f + 0.3f * (float)k, sin_theta = sqrtf(1.0f - cos_theta * cos_theta);
        vec3s a = phase_turn(d, cos_theta, 0.0f), b = phase_turn(d, cos_theta, (float)(PI / 2.0));
        vec3s c = phase_turn(d, cos_theta, (float)PI);
        CHECK_NEAR(glms_vec3_norm(a), 1.0, 1e-6);
        CHECK_NEAR(glms_vec3_dot(a, d), cos_theta, 1e-5);
        CHECK_NEAR(glms_vec3_dot(b, d), cos_theta, 1e-5);
        /* the parts across d at azimuths 0 and π/2 are perpendicular, each sinθ long, and
         * azimuth π is the opposite of 0 */
        vec3s pa = glms_vec3_sub(a, glms_vec3_scale(d, cos_theta)), pb = glms_vec3_sub(b, glms_vec3_scale(d, cos_theta));
        vec3s pc = glms_vec3_sub(c, glms_vec3_scale(d, cos_theta));
        CHECK_NEAR(glms_vec3_dot(pa, pb), 0.0, 1e-5);
        CHECK_NEAR(glms_vec3_norm(pa), sin_theta, 1e-5);
        CHECK_NEAR(glms_vec3_norm(pb), sin_theta, 1e-5);
        CHECK_NEAR(glms_vec3_norm(glms_vec3_add(pa, pc)), 0.0, 1e-5);
    }
}

int main(int argc, char **argv)
{
    PhaseTable t;
    phase_table_init(&t, 0.75, 0.95);
    CHECK_NEAR(sphere_moment(&t, 0), 1.0, 1e-5);          /* ∫ p dΩ = 1 */
    CHECK_NEAR(sphere_moment(&t, 1), 0.7612, 5e-4);       /* mean cosine (DISORT's table) */
    /* the table is close to the closed form it came from */
    for (int deg = 0; deg <= 180; deg += 15) {
        double mu = cos(deg * PI / 180.0);
        CHECK_NEAR(phase_lookup(&t, (float)mu) / phase_exact(mu, 0.75, 0.95), 1.0, 2e-3);
    }
    /* g = 0: Cornette–Shanks is Rayleigh, whatever the Mie weight. */
    PhaseTable r;
    phase_table_init(&r, 0.0, 0.4);
    for (int deg = 0; deg <= 180; deg += 10) {
        double mu = cos(deg * PI / 180.0);
        CHECK_NEAR(phase_exact(mu, 0.0, 0.4), 3.0 / (16.0 * PI) * (1.0 + mu * mu), 1e-12);
        CHECK_NEAR(phase_lookup(&r, (float)mu), 3.0 / (16.0 * PI) * (1.0 + mu * mu), 1e-6);
    }
    /* The sampler: exact for the table it samples (a quadrature over stratified u), its
     * weights p/pdf bounded (it is piecewise uniform in θ within 0.05° steps). */
    double moment[3], w_lo, w_hi;
    sampler_moments(&t, moment, &w_lo, &w_hi);
    CHECK_NEAR(moment[0], 1.0, 1e-4);
    CHECK_NEAR(moment[1], sphere_moment(&t, 1), 1e-4);
    CHECK_NEAR(moment[2], sphere_moment(&t, 2), 1e-4);
    CHECK(w_lo > 0.0 && w_hi < 2.0); /* below 2 in the first step, where sin θ rises from 0 */
    sampler_moments(&r, moment, &w_lo, &w_hi);
    CHECK_NEAR(moment[0], 1.0, 1e-4);
    CHECK_NEAR(moment[1], 0.0, 1e-4);
    CHECK_NEAR(moment[2], 0.1, 1e-4); /* Rayleigh: χ_2 = 1/10 */
    /* The turn, over directions that include the axes and the branchless basis' seam. */
    const vec3s dirs[] = {{{0, 0, 1}},  {{0, 0, -1}}, {{1, 0, 0}},        {{0, -1, 0}},      {{0.3f, -0.2f, 0.9f}},
                          {{0.3f, -0.2f, -0.9f}},     {{1e-4f, 0, -1}},   {{-1, 2, 1}},      {{0.5f, 0.5f, -1e-6f}}};
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++)
        check_turn(dirs[i]);
    /* Legendre moments χ_l = ½∫ p̃ P_l dμ, p̃ = 4πp, against the independent table. */
    if (argc > 1) {
        FILE *f = fopen(argv[1], "r");
        CHECK(f != NULL);
        char line[256];
        int l = 0;
        while (f && fgets(line, sizeof line, f) && l <= 12) {
            if (line[0] == '#')
                continue;
            double want = strtod(line, NULL);
            CHECK_NEAR(sphere_moment(&t, l), want, 2e-3);
            l++;
        }
        if (f)
            fclose(f);
        CHECK(l == 13);
    }
    CHECK_DONE();
}
