/* camera.h — the pinhole camera of SPEC §5 (thesis 3.5.2).
 *
 * D = normalised view direction; up = (0,1,0), or, when D is vertical, (0,0,1) if D
 * points up and (0,0,−1) if it points down (an `up vector` in the file replaces (0,1,0));
 * R = normalise(D × up), U = R × D. Pixel (u,v), v = 0 the top row, has its centre at
 * O + f·D + (u + ½ − W/2)·p·R + (H/2 − v − ½)·p·U, and its ray runs from O through it.
 */
#ifndef CLOUD_CAMERA_H
#define CLOUD_CAMERA_H

#include <cglm/struct.h>

#include "diag.h"
#include "render_params.h"

/* A camera as a value: what SPEC §5's camera items say, without the rest of the
 * parameters. View sets make many of them; methods render one each. */
typedef struct CameraSpec {
    double observer[3];
    double view_direction[3];      /* not normalised */
    double up_vector[3];           /* not normalised; zero: the default */
    double picture_plane_distance; /* > 0 */
    double pixel_distance;         /* > 0 */
    int width, height;
    int pixel_samples;             /* rays per pixel, at the centres of a grid of strata over
                                      it, averaged (a box filter); 0 or 1: its centre */
} CameraSpec;

/* The camera items of a parameter file. */
CameraSpec camera_spec_of(const RenderParams *params);

typedef struct Camera {
    vec3s origin, forward, right, up;
    float focal;   /* picture plane distance */
    float pixel;   /* pixel distance */
    int width, height;
    int samples;          /* rays per pixel, ≥ 1 */
    int strata_x;         /* their grid: strata_x × (samples / strata_x) */
} Camera;

CloudStatus camera_init(Camera *camera, const CameraSpec *spec, Diagnostic *d);

/* camera_init, then *image made at the spec's size: what every picture of a method
 * begins with. On failure nothing is left to free (image->rgba NULL). */
struct Image;
CloudStatus camera_begin_picture(Camera *camera, const CameraSpec *spec, struct Image *image, Diagnostic *d);

/* Whether every one of `count` cameras makes a camera (camera_init's error for the first
 * that does not): methods check a set before any work. */
CloudStatus camera_check_all(const CameraSpec *specs, int count, Diagnostic *d);

/* A direction given in double as a unit float vector: normalised in double first, so
 * components of any finite size (1e20, 1e-30) give the right direction; (0,0,0) for zero. */
vec3s direction_to_unit(const double v[3]);

/* The normalised direction of the ray through the centre of pixel (u, v). */
static inline vec3s camera_ray(const Camera *c, int u, int v)
{
    float x = ((float)u + 0.5f - 0.5f * (float)c->width) * c->pixel;
    float y = (0.5f * (float)c->height - (float)v - 0.5f) * c->pixel;
    vec3s p = glms_vec3_add(glms_vec3_scale(c->forward, c->focal),
                            glms_vec3_add(glms_vec3_scale(c->right, x), glms_vec3_scale(c->up, y)));
    return glms_vec3_normalize(p);
}

/* The ray through stratum k (0 ≤ k < samples) of pixel (u, v): strata_x columns and
 * samples / strata_x rows of equal cells, the ray through each cell's centre; with one
 * sample exactly camera_ray. */
static inline vec3s camera_ray_stratum(const Camera *c, int u, int v, int k)
{
    if (c->samples <= 1)
        return camera_ray(c, u, v);
    int rows = c->samples / c->strata_x;
    float fx = ((float)(k % c->strata_x) + 0.5f) / (float)c->strata_x;
    float fy = ((float)(k / c->strata_x) + 0.5f) / (float)rows;
    float x = ((float)u + fx - 0.5f * (float)c->width) * c->pixel;
    float y = (0.5f * (float)c->height - (float)v - fy) * c->pixel;
    vec3s p = glms_vec3_add(glms_vec3_scale(c->forward, c->focal),
                            glms_vec3_add(glms_vec3_scale(c->right, x), glms_vec3_scale(c->up, y)));
    return glms_vec3_normalize(p);
}

#endif
