/* test_sky — the sky models: uniform, and Preetham et al. (1999) checked against its own
 * stated zenith luminance, its symmetry about the sun's vertical plane, its circumsolar
 * brightening, its blue zenith, and scaling; and a path-traced cloud under it. */
#include <cglm/struct.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "pathtrace.h"
#include "sky.h"

#define PI 3.14159265358979323846

static double luminance(const double rgb[3])
{
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

static vec3s dir_of(double elevation_deg, double azimuth_deg)
{
    double e = elevation_deg * PI / 180.0, a = azimuth_deg * PI / 180.0;
    vec3s v = {{(float)(cos(e) * sin(a)), (float)sin(e), (float)(cos(e) * cos(a))}};
    return v;
}

int main(void)
{
    RenderParams p;
    render_params_init(&p);
    p.sky = SKY_PREETHAM;
    p.sky_turbidity = 3.0;
    p.ground_radiance[0] = p.ground_radiance[1] = p.ground_radiance[2] = 0.05;
    vec3s to_sun = dir_of(45.0, 30.0);
    SkyModel sky;
    sky_model_init(&sky, &p, to_sun);

    /* the zenith carries the paper's zenith luminance Y_z(T, θs), eq. A.2 */
    double ts = PI / 4.0, chi = (4.0 / 9.0 - 3.0 / 120.0) * (PI - 2.0 * ts);
    double yz = (4.0453 * 3.0 - 4.9710) * tan(chi) - 0.2155 * 3.0 + 2.4192;
    double rgb[3];
    sky_radiance(&sky, dir_of(90.0, 0.0), rgb);
    CHECK_NEAR(luminance(rgb) / (yz * p.sky_scale), 1.0, 2e-3);
    CHECK(rgb[2] > rgb[1] && rgb[1] > rgb[0]); /* a blue zenith */

    /* mirror symmetric about the sun's vertical plane (azimuth 30°) */
    double worst = 0.0;
    for (int e = 5; e < 90; e += 10)
        for (int a = 0; a < 180; a += 15) {
            double left[3], right[3];
            sky_radiance(&sky, dir_of(e, 30.0 + a), left);
            sky_radiance(&sky, dir_of(e, 30.0 - a), right);
            worst = fmax(worst, fabs(luminance(left) - luminance(right)) / luminance(left));
        }
    CHECK(worst < 1e-5);

    /* brighter around the sun than 90° away from it, at the sun's elevation */
    double near_sun[3], away[3];
    sky_radiance(&sky, dir_of(45.0, 35.0), near_sun);
    sky_radiance(&sky, dir_of(45.0, 120.0), away);
    CHECK(luminance(near_sun) > 2.0 * luminance(away));

    /* below the horizon: the ground */
    sky_radiance(&sky, dir_of(-10.0, 0.0), rgb);
    CHECK(rgb[0] == 0.05 && rgb[2] == 0.05);

    /* the scale scales */
    double once[3], twice[3];
    sky_radiance(&sky, dir_of(30.0, 200.0), once);
    p.sky_scale *= 2.0;
    SkyModel bright;
    sky_model_init(&bright, &p, to_sun);
    sky_radiance(&bright, dir_of(30.0, 200.0), twice);
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(twice[c], 2.0 * once[c], 1e-12);

    p.sky_scale = 0.01;

    /* a small cloud under that sky, no sun: lit, coloured, finite */
    VoxelGrid g;
    grid_init(&g, 12, 8, 12, NULL);
    for (size_t i = 0; i < grid_voxel_count(&g); i++)
        g.density[i] = 0.6f;
    RenderParams r;
    render_params_init(&r);
    r.method = RENDER_METHOD_PATHTRACE;
    r.picture_plane_distance = 1.0;
    r.pixel_distance = 0.03;
    r.width = r.height = 8;
    r.observer[2] = -40.0;
    r.view_direction[2] = 1.0;
    r.light_vector[0] = 1.0;
    r.light_vector[1] = -1.0;
    r.sun_colour[0] = r.sun_colour[1] = r.sun_colour[2] = 0.0;
    r.sky = SKY_PREETHAM;
    r.samples_per_pixel = 64;
    r.order = 0;
    PathTraceResult out;
    CHECK(render_pathtrace(&g, &r, NULL, &out, NULL, NULL) == CLOUD_OK);
    int good = 1;
    double blue = 0.0, red = 0.0;
    for (int i = 0; i < 64; i++) {
        for (int c = 0; c < 3; c++)
            good &= isfinite(out.image.rgba[4 * i + c]) && out.image.rgba[4 * i + c] >= 0.0f;
        red += out.image.rgba[4 * i];
        blue += out.image.rgba[4 * i + 2];
    }
    CHECK(good);
    CHECK(blue > red && red > 0.0);
    pathtrace_result_free(&out);
    grid_free(&g);
    CHECK_DONE();
}
