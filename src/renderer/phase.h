/* phase.h — the tabulated phase function of SPEC §6 (thesis eqs. 2.13, 4.5, 4.6).
 *
 *   p(θ) = F(θ)/(4π),  F = w·F_CS(θ, g) + (1 − w)·F_Rayleigh(θ)
 *   F_CS(θ, g) = 3(1 − g²)/(2(2 + g²)) · (1 + cos²θ)/(1 + g² − 2g·cosθ)^{3/2}  (Cornette–Shanks)
 *   F_Rayleigh(θ) = ¾(1 + cos²θ)
 * θ is the angle between the direction light travelled and the direction it leaves in.
 * The table holds p at PHASE_TABLE_SIZE angles evenly spaced in θ from 0 to π (finer than
 * the thesis' 1°, because the forward peak of g = 0.75 is narrow), interpolated linearly
 * in θ and renormalised so that the interpolated function integrates to exactly 1 over the
 * sphere. Units: per steradian.
 */
#ifndef CLOUD_PHASE_H
#define CLOUD_PHASE_H

#include <cglm/struct.h>

#define PHASE_TABLE_SIZE 3601 /* 0.05° steps */
#define PHASE_COS_TABLE_SIZE 16385 /* steps of 1/8192 in cos θ */
#define PHASE_GUIDE_SIZE 4096      /* buckets of u that narrow the sampler's search */

typedef struct PhaseTable {
    double g, mie_weight;
    float value[PHASE_TABLE_SIZE]; /* p(θ_i), θ_i = i·π/(PHASE_TABLE_SIZE − 1) */
    double cdf[PHASE_TABLE_SIZE];  /* for sampling: ∫₀^θ_i 2π p sinθ dθ, cdf[last] = 1 */
    int guide_lo[PHASE_GUIDE_SIZE];     /* for u in bucket b: the last i with cdf[i] ≤ b/size … */
    int guide_hi[PHASE_GUIDE_SIZE];     /* … and the first with cdf[i] > (b+1)/size (or the last) */
    double node_cos[PHASE_TABLE_SIZE], node_sin[PHASE_TABLE_SIZE]; /* cos θ_i, sin θ_i */
    double inverse_mass[PHASE_TABLE_SIZE - 1]; /* 1/(cdf[i+1] − cdf[i]), 0 for an empty interval */
    double weight_scale[PHASE_TABLE_SIZE - 1]; /* 2π·step/(cdf[i+1] − cdf[i]), 0 for an empty one */
    float by_cos[PHASE_COS_TABLE_SIZE]; /* p at cos θ = −1 + 2i/(size − 1), for lookups without
                                           acos; also renormalised to integrate to 1 */
} PhaseTable;

/* The phase function in closed form (before tabulation), per steradian. */
double phase_exact(double cos_theta, double g, double mie_weight);

void phase_table_init(PhaseTable *table, double g, double mie_weight);

/* p for a scattering angle given by its cosine (clamped to [−1,1]), from the table that
 * is uniform in cos θ (1/8192 steps resolve the forward peak of g = 0.75, which is about
 * 0.005 wide in cos θ). */
static inline float phase_lookup(const PhaseTable *table, float cos_theta)
{
    float x = (cos_theta + 1.0f) * (0.5f * (float)(PHASE_COS_TABLE_SIZE - 1));
    if (!(x > 0.0f))
        return table->by_cos[0];
    if (x >= (float)(PHASE_COS_TABLE_SIZE - 1))
        return table->by_cos[PHASE_COS_TABLE_SIZE - 1];
    int i = (int)x;
    float f = x - (float)i;
    return table->by_cos[i] + f * (table->by_cos[i + 1] - table->by_cos[i]);
}

/* p for an angle given in radians in [0,π]. */
float phase_lookup_angle(const PhaseTable *table, float theta);

/* Samples a scattering angle θ from the table: returns cos θ and sets *weight to
 * p(θ)/pdf(θ) (close to 1; the sampler is piecewise uniform in θ within each table step,
 * the weight corrects for the difference, so estimates stay unbiased). u in [0,1). */
float phase_sample(const PhaseTable *table, double u, float *weight);

/* The density over the sphere (per steradian) with which phase_sample draws the angle
 * whose cosine is cos_theta. */
float phase_sample_pdf(const PhaseTable *table, float cos_theta);

/* dir turned by the scattering angle whose cosine is cos_theta, at azimuth phi about
 * itself; unit in, unit out. */
vec3s phase_turn(vec3s dir, float cos_theta, float phi);

#endif
