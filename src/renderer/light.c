/* light.c — the sun and the sky behind one interface (see light.h). */
#include "light.h"

#include <math.h>
#include <string.h>

#include "cloud_math.h"

void light_init_sun(Light *light, vec3s travel, const double colour[3])
{
    memset(light, 0, sizeof *light);
    light->kind = LIGHT_SUN;
    light->travel = travel;
    light->towards = glms_vec3_negate(travel);
    for (int c = 0; c < 3; c++)
        light->colour[c] = colour[c];
}

/* Mean radiance (mean of R, G, B) of the upper hemisphere, by a midpoint rule in cos θ
 * and azimuth: fine enough to share photons out, which is all it is used for. */
static double mean_upper_radiance(const SkyModel *sky)
{
    double sum = 0.0;
    const int nc = 32, nphi = 64;
    for (int i = 0; i < nc; i++) {
        double c = (i + 0.5) / nc, s = sqrt(1.0 - c * c);
        for (int j = 0; j < nphi; j++) {
            double phi = 2.0 * CLOUD_PI * (j + 0.5) / nphi;
            double rgb[3];
            sky_radiance(sky, (vec3s){{(float)(s * cos(phi)), (float)c, (float)(s * sin(phi))}}, rgb);
            sum += (rgb[0] + rgb[1] + rgb[2]) / 3.0;
        }
    }
    return sum / (nc * nphi);
}

void light_init_sky(Light *light, const RenderParams *params, vec3s to_sun)
{
    memset(light, 0, sizeof *light);
    light->kind = LIGHT_SKY;
    sky_model_init(&light->sky, params, to_sun);
    light->hemisphere_mean[0] = mean_upper_radiance(&light->sky);
    light->hemisphere_mean[1] = (light->sky.ground[0] + light->sky.ground[1] + light->sky.ground[2]) / 3.0;
}

void light_radiance(const Light *light, vec3s towards, double rgb[3])
{
    if (light->kind == LIGHT_SKY) {
        sky_radiance(&light->sky, towards, rgb);
        return;
    }
    rgb[0] = rgb[1] = rgb[2] = 0.0;
}

double light_sample(const Light *light, const double u[3], vec3s *towards, double rgb[3])
{
    if (light->kind == LIGHT_SUN) {
        *towards = light->towards;
        for (int c = 0; c < 3; c++)
            rgb[c] = light->colour[c];
        return 1.0;
    }
    /* a hemisphere in proportion to its power, 2π·L̄ per unit of cross-section */
    const double *mean = light->hemisphere_mean;
    double up_share = mean[0] / (mean[0] + mean[1]);
    int up = u[0] < up_share;
    double c = u[1], s = sqrt(fmax(0.0, 1.0 - c * c));
    double phi = 2.0 * CLOUD_PI * u[2];
    *towards = (vec3s){{(float)(s * cos(phi)), (float)(up ? c : -c), (float)(s * sin(phi))}};
    sky_radiance(&light->sky, *towards, rgb);
    return (up ? up_share : 1.0 - up_share) / (2.0 * CLOUD_PI);
}
