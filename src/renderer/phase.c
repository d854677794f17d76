/* phase.c — phase function table (see phase.h). */
#include "phase.h"

#include <math.h>

#define PI 3.14159265358979323846

double phase_exact(double cos_theta, double g, double mie_weight)
{
    double c2 = cos_theta * cos_theta;
    double mie = 3.0 * (1.0 - g * g) / (2.0 * (2.0 + g * g)) * (1.0 + c2) /
                 pow(1.0 + g * g - 2.0 * g * cos_theta, 1.5);
    double rayleigh = 0.75 * (1.0 + c2);
    return (mie_weight * mie + (1.0 - mie_weight) * rayleigh) / (4.0 * PI);
}

void phase_table_init(PhaseTable *table, double g, double mie_weight)
{
    table->g = g;
    table->mie_weight = mie_weight;
    const int n = PHASE_TABLE_SIZE;
    const double step = PI / (n - 1);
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
    integral *= 2.0 * PI;
    for (int i = 0; i < n; i++)
        table->value[i] = (float)(values[i] / integral);
}

float phase_lookup_angle(const PhaseTable *table, float theta)
{
    const float scale = (float)(PHASE_TABLE_SIZE - 1) / (float)PI;
    float x = theta * scale;
    if (!(x > 0.0f))
        return table->value[0];
    if (x >= (float)(PHASE_TABLE_SIZE - 1))
        return table->value[PHASE_TABLE_SIZE - 1];
    int i = (int)x;
    float f = x - (float)i;
    return table->value[i] + f * (table->value[i + 1] - table->value[i]);
}

float phase_lookup(const PhaseTable *table, float cos_theta)
{
    if (cos_theta > 1.0f)
        cos_theta = 1.0f;
    if (cos_theta < -1.0f)
        cos_theta = -1.0f;
    return phase_lookup_angle(table, acosf(cos_theta));
}
