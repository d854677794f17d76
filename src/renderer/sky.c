/* sky.c — uniform and Preetham skies (see sky.h). */
#include "sky.h"

#include <math.h>
#include <string.h>

#include "cloud_math.h"

static double perez(const double c[5], double cos_theta, double gamma)
{
    return (1.0 + c[0] * exp(c[1] / cos_theta)) * (1.0 + c[2] * exp(c[3] * gamma) + c[4] * cos(gamma) * cos(gamma));
}

void sky_model_init(SkyModel *s, const RenderParams *p, vec3s to_sun)
{
    memset(s, 0, sizeof *s);
    s->kind = p->sky;
    for (int c = 0; c < 3; c++) {
        s->sky[c] = p->sky_radiance[c];
        s->ground[c] = p->ground_radiance[c];
        s->to_sun[c] = to_sun.raw[c];
    }
    if (s->kind != SKY_PREETHAM)
        return;
    const double t = p->sky_turbidity;
    double ts = acos(fmax(-1.0, fmin(1.0, (double)to_sun.raw[1])));
    ts = ts > 0.5 * CLOUD_PI ? 0.5 * CLOUD_PI : ts; /* the model knows no sun below the horizon */
    s->sun_zenith = ts;
    s->scale = p->sky_scale;
    /* zenith luminance (kcd/m²) and chromaticity, Preetham et al. 1999, appendix A.2 */
    double chi = (4.0 / 9.0 - t / 120.0) * (CLOUD_PI - 2.0 * ts);
    s->zenith[0] = (4.0453 * t - 4.9710) * tan(chi) - 0.2155 * t + 2.4192;
    double t3 = ts * ts * ts, t2 = ts * ts;
    s->zenith[1] = t * t * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * ts) +
                   t * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * ts + 0.00394) +
                   (0.11693 * t3 - 0.21196 * t2 + 0.06052 * ts + 0.25886);
    s->zenith[2] = t * t * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * ts) +
                   t * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * ts + 0.00516) +
                   (0.15346 * t3 - 0.26756 * t2 + 0.06670 * ts + 0.26688);
    /* Perez coefficients, appendix A.2 */
    const double coeff[3][5][2] = {
        {{0.1787, -1.4630}, {-0.3554, 0.4275}, {-0.0227, 5.3251}, {0.1206, -2.5771}, {-0.0670, 0.3703}},
        {{-0.0193, -0.2592}, {-0.0665, 0.0008}, {-0.0004, 0.2125}, {-0.0641, -0.8989}, {-0.0033, 0.0452}},
        {{-0.0167, -0.2608}, {-0.0950, 0.0092}, {-0.0079, 0.2102}, {-0.0441, -1.6537}, {-0.0109, 0.0529}}};
    for (int q = 0; q < 3; q++)
        for (int k = 0; k < 5; k++)
            s->perez[q][k] = coeff[q][k][0] * t + coeff[q][k][1];
}

void sky_radiance(const SkyModel *s, vec3s dir, double rgb[3])
{
    if (dir.raw[1] < 0.0f || s->kind == SKY_NONE) {
        for (int c = 0; c < 3; c++)
            rgb[c] = s->kind == SKY_NONE ? 0.0 : s->ground[c];
        return;
    }
    if (s->kind == SKY_UNIFORM) {
        for (int c = 0; c < 3; c++)
            rgb[c] = s->sky[c];
        return;
    }
    double cos_theta = fmax((double)dir.raw[1], 1e-3); /* at the horizon itself */
    double cos_gamma = (double)dir.raw[0] * s->to_sun[0] + (double)dir.raw[1] * s->to_sun[1] +
                       (double)dir.raw[2] * s->to_sun[2];
    double gamma = acos(fmax(-1.0, fmin(1.0, cos_gamma)));
    double value[3];
    for (int q = 0; q < 3; q++)
        value[q] = s->zenith[q] * perez(s->perez[q], cos_theta, gamma) / perez(s->perez[q], 1.0, s->sun_zenith);
    double Y = value[0], x = value[1], y = value[2];
    double X = x / y * Y, Z = (1.0 - x - y) / y * Y;
    double r = 3.2406 * X - 1.5372 * Y - 0.4986 * Z;
    double g = -0.9689 * X + 1.8758 * Y + 0.0415 * Z;
    double b = 0.0557 * X - 0.2040 * Y + 1.0570 * Z;
    rgb[0] = fmax(0.0, r) * s->scale;
    rgb[1] = fmax(0.0, g) * s->scale;
    rgb[2] = fmax(0.0, b) * s->scale;
}
