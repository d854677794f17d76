/* phase.c — phase function table (see phase.h). */
#include "phase.h"

#include <math.h>

#include "cloud_math.h"

double phase_exact(double cos_theta, double g, double mie_weight)
{
    double c2 = cos_theta * cos_theta;
    double mie = 3.0 * (1.0 - g * g) / (2.0 * (2.0 + g * g)) * (1.0 + c2) /
                 pow(1.0 + g * g - 2.0 * g * cos_theta, 1.5);
    double rayleigh = 0.75 * (1.0 + c2);
    return (mie_weight * mie + (1.0 - mie_weight) * rayleigh) / (4.0 * CLOUD_PI);
}

void phase_table_init(PhaseTable *table, double g, double mie_weight)
{
    table->g = g;
    table->mie_weight = mie_weight;
    const int n = PHASE_TABLE_SIZE;
    const double step = CLOUD_PI / (n - 1);
    double values[PHASE_TABLE_SIZE];
    for (int i = 0; i < n; i++)
        values[i] = phase_exact(cos(i * step), g, mie_weight);
    /* ∫ p dΩ = 2π ∫₀^π p(θ) sinθ dθ of the piecewise-linear p, integrated exactly per
     * interval: ∫ (a + (b−a)s/h) sin(θ₀+s) ds. */
    double integral = 0.0;
    for (int i = 0; i + 1 < n; i++) {
        double t0 = i * step, t1 = t0 + step, a = values[i], b = values[i + 1];
        double slope = (b - a) / step;
        /* ∫ (a + slope(θ − t0)) sinθ dθ = [−(a + slope(θ−t0))cosθ + slope·sinθ] */
        double at1 = -(a + slope * (t1 - t0)) * cos(t1) + slope * sin(t1);
        double at0 = -a * cos(t0) + slope * sin(t0);
        integral += at1 - at0;
    }
    integral *= 2.0 * CLOUD_PI;
    for (int i = 0; i < n; i++)
        table->value[i] = (float)(values[i] / integral);
    /* The table in cos θ: ∫ p dΩ = 2π ∫ p dμ, exact for the piecewise-linear function. */
    const int m = PHASE_COS_TABLE_SIZE;
    double by_cos[PHASE_COS_TABLE_SIZE], cos_integral = 0.0;
    for (int i = 0; i < m; i++)
        by_cos[i] = phase_exact(-1.0 + 2.0 * i / (m - 1), g, mie_weight);
    for (int i = 0; i + 1 < m; i++)
        cos_integral += 0.5 * (by_cos[i] + by_cos[i + 1]) * (2.0 / (m - 1));
    cos_integral *= 2.0 * CLOUD_PI;
    for (int i = 0; i < m; i++)
        table->by_cos[i] = (float)(by_cos[i] / cos_integral);
    /* The sampler's intervals carry the same mass as the table's, integrated exactly. */
    double mass = 0.0;
    table->cdf[0] = 0.0;
    for (int i = 0; i + 1 < n; i++) {
        double t0 = i * step, t1 = t0 + step, a = table->value[i], b = table->value[i + 1];
        double slope = (b - a) / step;
        double at1 = -(a + slope * (t1 - t0)) * cos(t1) + slope * sin(t1);
        double at0 = -a * cos(t0) + slope * sin(t0);
        mass += 2.0 * CLOUD_PI * (at1 - at0);
        table->cdf[i + 1] = mass;
    }
    for (int i = 1; i < n; i++)
        table->cdf[i] /= mass;
    table->cdf[n - 1] = 1.0;
    /* the buckets' bounds rise with b, so each search goes on from the last one's */
    for (int b = 0, i = 0, j = 0; b < PHASE_GUIDE_SIZE; b++) {
        double lo = (double)b / PHASE_GUIDE_SIZE, hi = (double)(b + 1) / PHASE_GUIDE_SIZE;
        while (i + 1 < n && table->cdf[i + 1] <= lo)
            i++;
        table->guide_lo[b] = i;
        j = j > i ? j : i;
        while (j < n - 1 && table->cdf[j] <= hi)
            j++;
        table->guide_hi[b] = j;
    }
    /* What the sampler needs per node and interval, so that a sample costs neither a
     * sine, a cosine nor a division (phase_sample). */
    for (int i = 0; i < n; i++) {
        table->node_cos[i] = cos(i * step);
        table->node_sin[i] = sin(i * step);
    }
    for (int i = 0; i + 1 < n; i++) {
        double interval_mass = table->cdf[i + 1] - table->cdf[i];
        table->inverse_mass[i] = interval_mass > 0.0 ? 1.0 / interval_mass : 0.0;
        table->weight_scale[i] = interval_mass > 0.0 ? 2.0 * CLOUD_PI * step / interval_mass : 0.0;
    }
}

float phase_sample(const PhaseTable *table, double u, float *weight)
{
    int bucket = (int)(u * PHASE_GUIDE_SIZE);
    bucket = bucket < 0 ? 0 : (bucket >= PHASE_GUIDE_SIZE ? PHASE_GUIDE_SIZE - 1 : bucket);
    int lo = table->guide_lo[bucket], hi = table->guide_hi[bucket]; /* cdf[lo] <= u < cdf[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (table->cdf[mid] <= u)
            lo = mid;
        else
            hi = mid;
    }
    const double step = CLOUD_PI / (PHASE_TABLE_SIZE - 1);
    double f = table->inverse_mass[lo] > 0.0 ? (u - table->cdf[lo]) * table->inverse_mass[lo] : 0.5;
    /* θ = θ_lo + δ, δ < step = 0.05°: cos and sin of δ by their series (the next terms,
     * δ⁴/24 and δ⁵/120, are below 1e-13), then the angle sum with the node's */
    double delta = f * step, d2 = delta * delta;
    double cos_delta = 1.0 - 0.5 * d2, sin_delta = delta * (1.0 - d2 / 6.0);
    double c = table->node_cos[lo] * cos_delta - table->node_sin[lo] * sin_delta;
    double s = table->node_sin[lo] * cos_delta + table->node_cos[lo] * sin_delta;
    /* p(θ)/pdf(θ): the pdf over the sphere is mass/step per radian of θ spread over
     * 2π sinθ; p(θ) the table's linear interpolation (phase_lookup_angle) at f */
    double p = table->value[lo] + f * (table->value[lo + 1] - table->value[lo]);
    *weight = (float)(p * table->weight_scale[lo] * (s > 1e-12 ? s : 1e-12));
    return (float)c;
}

float phase_lookup_angle(const PhaseTable *table, float theta)
{
    const float scale = (float)(PHASE_TABLE_SIZE - 1) / (float)CLOUD_PI;
    float x = theta * scale;
    if (!(x > 0.0f))
        return table->value[0];
    if (x >= (float)(PHASE_TABLE_SIZE - 1))
        return table->value[PHASE_TABLE_SIZE - 1];
    int i = (int)x;
    float f = x - (float)i;
    return table->value[i] + f * (table->value[i + 1] - table->value[i]);
}

float phase_sample_pdf(const PhaseTable *table, float cos_theta)
{
    if (cos_theta > 1.0f)
        cos_theta = 1.0f;
    if (cos_theta < -1.0f)
        cos_theta = -1.0f;
    const double step = CLOUD_PI / (PHASE_TABLE_SIZE - 1);
    double theta = acos((double)cos_theta);
    int i = (int)(theta / step);
    if (i > PHASE_TABLE_SIZE - 2)
        i = PHASE_TABLE_SIZE - 2;
    double mass = table->cdf[i + 1] - table->cdf[i];
    double s = sin(theta);
    return (float)(mass / step / (2.0 * CLOUD_PI * (s > 1e-12 ? s : 1e-12)));
}

vec3s phase_turn(vec3s dir, float cos_theta, float phi)
{
    /* An orthonormal basis (t, b) across dir without a square root or a branch (Duff et
     * al., "Building an orthonormal basis, revisited", JCGT 2017); azimuth 0 is t. */
    float x = dir.raw[0], y = dir.raw[1], z = dir.raw[2];
    float sign = copysignf(1.0f, z), a = -1.0f / (sign + z), xy = x * y * a;
    vec3s t = {{1.0f + sign * x * x * a, sign * xy, -sign * x}};
    vec3s b = {{xy, sign + y * y * a, -y}};
    float sin_theta = sqrtf(fmaxf(0.0f, 1.0f - cos_theta * cos_theta));
    vec3s out = glms_vec3_add(glms_vec3_scale(dir, cos_theta),
                              glms_vec3_add(glms_vec3_scale(t, sin_theta * cosf(phi)),
                                            glms_vec3_scale(b, sin_theta * sinf(phi))));
    return glms_vec3_normalize(out);
}
