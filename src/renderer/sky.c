/* sky.c — the render parameters' sky over the shared model (see sky.h, sky_model.h). */
#include "sky.h"

#include "camera.h"
#include "image.h"

_Static_assert((int)SKY_NONE == (int)SKY_DOME_NONE && (int)SKY_UNIFORM == (int)SKY_DOME_UNIFORM &&
                   (int)SKY_PREETHAM == (int)SKY_DOME_PREETHAM,
               "SkyKind and SkyDomeKind name the same skies");

void sky_model_init(SkyModel *s, const RenderParams *p, vec3s to_sun)
{
    double sun[3] = {to_sun.raw[0], to_sun.raw[1], to_sun.raw[2]};
    sky_dome_init(s, (SkyDomeKind)p->sky, p->sky_radiance, p->ground_radiance, p->sky_turbidity, p->sky_scale, sun);
}

void sky_radiance(const SkyModel *s, vec3s dir, double rgb[3])
{
    double d[3] = {dir.raw[0], dir.raw[1], dir.raw[2]};
    sky_dome_radiance(s, d, rgb);
}

CloudStatus sky_composite_picture(const RenderParams *params, Image *image, Diagnostic *d)
{
    if (params->sky == SKY_NONE)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "no sky to put the picture over: the parameter file gives no 'sky' item");
    CameraSpec spec = camera_spec_of(params);
    Camera camera;
    CloudStatus status = camera_init(&camera, &spec, d);
    if (status != CLOUD_OK)
        return status;
    if (image->width != camera.width || image->height != camera.height)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "the picture is %dx%d, its camera's %dx%d", image->width,
                        image->height, camera.width, camera.height);
    SkyModel sky;
    sky_model_init(&sky, params, glms_vec3_negate(direction_to_unit(params->light_vector)));
    for (int v = 0; v < camera.height; v++)
        for (int u = 0; u < camera.width; u++) {
            float *pixel = image_pixel(image, u, v);
            double behind[3];
            sky_radiance(&sky, camera_ray(&camera, u, v), behind);
            double through = 1.0 - (double)pixel[3];
            for (int c = 0; c < 3; c++)
                pixel[c] = (float)((double)pixel[c] + through * behind[c]);
            pixel[3] = 1.0f;
        }
    return CLOUD_OK;
}
