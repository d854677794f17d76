/* sky_model.c — uniform and Preetham skies (see sky_model.h). */
#include "sky_model.h"

#include <math.h>
#include <string.h>

#include "cloud_math.h"

static double perez(const double c[5], double cos_theta, double gamma)
{
    return (1.0 + c[0] * exp(c[1] / cos_theta)) * (1.0 + c[2] * exp(c[3] * gamma) + c[4] * cos(gamma) * cos(gamma));
}

void sky_dome_init(SkyDome *s, SkyDomeKind kind, const double sky[3], const double ground[3], double turbidity,
                   double scale, const double to_sun[3])
{
    memset(s, 0, sizeof *s);
    s->kind = kind;
    for (int c = 0; c < 3; c++) {
        s->sky[c] = sky[c];
        s->ground[c] = ground[c];
        s->to_sun[c] = to_sun[c];
    }
    if (s->kind != SKY_DOME_PREETHAM)
        return;
    const double t = turbidity;
    double ts = acos(fmax(-1.0, fmin(1.0, to_sun[1])));
    ts = ts > 0.5 * CLOUD_PI ? 0.5 * CLOUD_PI : ts; /* the model knows no sun below the horizon */
    s->sun_zenith = ts;
    s->scale = scale;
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

void sky_dome_radiance(const SkyDome *s, const double dir[3], double rgb[3])
{
    if (dir[1] < 0.0 || s->kind == SKY_DOME_NONE) {
        for (int c = 0; c < 3; c++)
            rgb[c] = s->kind == SKY_DOME_NONE ? 0.0 : s->ground[c];
        return;
    }
    if (s->kind == SKY_DOME_UNIFORM) {
        for (int c = 0; c < 3; c++)
            rgb[c] = s->sky[c];
        return;
    }
    double cos_theta = fmax(dir[1], 1e-3); /* at the horizon itself */
    double cos_gamma = dir[0] * s->to_sun[0] + dir[1] * s->to_sun[1] + dir[2] * s->to_sun[2];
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

void sky_dome_irradiance(const SkyDome *s, const double n[3], int rings, double rgb[3])
{
    rings = rings < 1 ? 1 : rings;
    int sectors = 4 * rings;
    double sum[3] = {0.0, 0.0, 0.0};
    /* cells of equal solid angle: dω = d(cos θ) dφ = (1/rings)(2π/sectors) */
    double cell = (1.0 / rings) * (2.0 * CLOUD_PI / sectors);
    for (int i = 0; i < rings; i++) {
        double c = (i + 0.5) / rings, sn = sqrt(fmax(0.0, 1.0 - c * c));
        for (int k = 0; k < sectors; k++) {
            double phi = 2.0 * CLOUD_PI * (k + 0.5) / sectors;
            double d[3] = {sn * cos(phi), c, sn * sin(phi)};
            double cosine = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
            if (cosine <= 0.0)
                continue;
            double l[3];
            sky_dome_radiance(s, d, l);
            for (int a = 0; a < 3; a++)
                sum[a] += l[a] * cosine;
        }
    }
    for (int a = 0; a < 3; a++)
        rgb[a] = sum[a] * cell;
}
