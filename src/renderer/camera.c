/* camera.c — camera basis from the render parameters (see camera.h). */
#include "camera.h"

#include "image.h"

#include <math.h>
#include <string.h>

vec3s direction_to_unit(const double v[3])
{
    double scale = fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2])));
    if (!(scale > 0.0) || !isfinite(scale)) {
        vec3s zero = {{0.0f, 0.0f, 0.0f}};
        return zero;
    }
    double x = v[0] / scale, y = v[1] / scale, z = v[2] / scale, n = sqrt(x * x + y * y + z * z);
    vec3s r = {{(float)(x / n), (float)(y / n), (float)(z / n)}};
    return r;
}

static vec3s to_vec3(const double v[3])
{
    vec3s r = {{(float)v[0], (float)v[1], (float)v[2]}};
    return r;
}

CameraSpec camera_spec_of(const RenderParams *params)
{
    CameraSpec spec;
    memcpy(spec.observer, params->observer, sizeof spec.observer);
    memcpy(spec.view_direction, params->view_direction, sizeof spec.view_direction);
    memcpy(spec.up_vector, params->up_vector, sizeof spec.up_vector);
    spec.picture_plane_distance = params->picture_plane_distance;
    spec.pixel_distance = params->pixel_distance;
    spec.width = params->width;
    spec.height = params->height;
    spec.pixel_samples = params->pixel_samples;
    return spec;
}

CloudStatus camera_init(Camera *c, const CameraSpec *params, Diagnostic *d)
{
    vec3s dir = direction_to_unit(params->view_direction);
    if (glms_vec3_norm(dir) == 0.0f)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "the view direction is zero");
    c->forward = dir;
    vec3s up = direction_to_unit(params->up_vector);
    if (glms_vec3_norm(up) == 0.0f)
        up = (vec3s){{0.0f, 1.0f, 0.0f}};
    vec3s right = glms_vec3_cross(c->forward, up);
    if (glms_vec3_norm(right) < 1e-6f) {
        /* Looking along the up vector: the default up, and for a vertical view SPEC §5's
         * rule. (The parser refuses a given up vector along the view; cameras made in
         * code fall back the same way rather than give a picture of one colour.) */
        up = (vec3s){{0.0f, 1.0f, 0.0f}};
        right = glms_vec3_cross(c->forward, up);
        if (glms_vec3_norm(right) < 1e-6f) {
            up = c->forward.raw[1] > 0.0f ? (vec3s){{0.0f, 0.0f, 1.0f}} : (vec3s){{0.0f, 0.0f, -1.0f}};
            right = glms_vec3_cross(c->forward, up);
        }
    }
    c->right = glms_vec3_normalize(right);
    c->up = glms_vec3_cross(c->right, c->forward);
    c->origin = to_vec3(params->observer);
    c->focal = (float)params->picture_plane_distance;
    c->pixel = (float)params->pixel_distance;
    c->width = params->width;
    c->height = params->height;
    c->samples = params->pixel_samples > 1 ? params->pixel_samples : 1;
    /* the most nearly square grid of strata: columns the largest divisor ≤ √samples */
    c->strata_x = 1;
    for (int a = 1; a * a <= c->samples; a++)
        if (c->samples % a == 0)
            c->strata_x = c->samples / a;
    if (!(c->focal > 0.0f) || !(c->pixel > 0.0f))
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "picture plane distance and pixel distance must be positive");
    return CLOUD_OK;
}

CloudStatus camera_check_all(const CameraSpec *specs, int count, Diagnostic *d)
{
    for (int i = 0; i < count; i++) {
        Camera camera;
        CloudStatus status = camera_init(&camera, &specs[i], d);
        if (status != CLOUD_OK)
            return status;
    }
    return CLOUD_OK;
}

CloudStatus camera_begin_picture(Camera *camera, const CameraSpec *spec, Image *image, Diagnostic *d)
{
    image->rgba = NULL;
    CloudStatus status = camera_init(camera, spec, d);
    if (status == CLOUD_OK)
        status = image_create(image, spec->width, spec->height, d);
    return status;
}
