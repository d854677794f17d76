/* test_phase — the tabulated phase function of SPEC §6: normalisation over the sphere,
 * Rayleigh at g = 0, and the Legendre moments of an independent solver's table
 * (shared/reference/thesis_phase_legendre_moments.txt, mean cosine 0.7612).
 * Usage: test_phase MOMENTS_FILE */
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
