/* test_sky_model — the sky model both programs share (src/core/sky_model.h): the
 * irradiance E_sky(n) against closed forms (a uniform sky S gives π·S on a level surface,
 * π·S·(1 + n_y)/2 on a tilted one, nothing from the ground below) and, for the Preetham
 * sky, its convergence in the number of rings and its mirror symmetry about the sun's
 * vertical plane. */
#include <math.h>

#include "check.h"
#include "sky_model.h"

#define PI 3.14159265358979323846

int main(void)
{
    const double sky[3] = {0.1, 0.2, 0.4}, ground[3] = {5.0, 5.0, 5.0}, up[3] = {0.0, 1.0, 0.0};
    double e = 0.7, to_sun[3] = {cos(e) * 0.6, sin(e), cos(e) * 0.8};
    SkyDome dome;
    sky_dome_init(&dome, SKY_DOME_UNIFORM, sky, ground, 3.0, 0.01, to_sun);
    double rgb[3];
    sky_dome_irradiance(&dome, up, 16, rgb);
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(rgb[c], PI * sky[c], 1e-12 * PI * sky[c] + 1e-3 * PI * sky[c]);
    for (double tilt = 0.2; tilt < 1.6; tilt += 0.4) {
        double n[3] = {sin(tilt), cos(tilt), 0.0};
        sky_dome_irradiance(&dome, n, 64, rgb);
        for (int c = 0; c < 3; c++)
            CHECK_NEAR(rgb[c] / (PI * sky[c] * (1.0 + n[1]) / 2.0), 1.0, 3e-3);
    }
    double below[3] = {0.0, -1.0, 0.0};
    sky_dome_radiance(&dome, below, rgb);
    CHECK(rgb[0] == 5.0);

    sky_dome_init(&dome, SKY_DOME_PREETHAM, sky, ground, 3.0, 0.01, to_sun);
    double coarse[3], fine[3];
    sky_dome_irradiance(&dome, up, 64, coarse);
    sky_dome_irradiance(&dome, up, 512, fine);
    for (int c = 0; c < 3; c++) {
        CHECK(fine[c] > 0.0);
        CHECK_NEAR(coarse[c] / fine[c], 1.0, 1e-3);
    }
    /* mirror images of a normal about the sun's vertical plane get the same light */
    double n1[3] = {0.3, 0.9, 0.1}, n2[3];
    double a = atan2(to_sun[0], to_sun[2]), ca = cos(2 * a), sa = sin(2 * a);
    n2[0] = ca * -n1[0] + sa * n1[2]; /* reflect x about the plane through y and the sun's azimuth */
    n2[1] = n1[1];
    n2[2] = sa * n1[0] + ca * n1[2];
    double l1 = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
    for (int k = 0; k < 3; k++) {
        n1[k] /= l1;
        n2[k] /= l1;
    }
    double e1[3], e2[3];
    sky_dome_irradiance(&dome, n1, 256, e1);
    sky_dome_irradiance(&dome, n2, 256, e2);
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(e1[c] / e2[c], 1.0, 5e-3);
    CHECK_DONE();
}
