/* light.h — the lights of the world a cloud is rendered in (SPEC §2, §6).
 *
 * Two kinds, one interface in the spirit of pbrt-v4's Light:
 *   the sun: a delta light from one direction, RGB irradiance `colour` on a surface facing
 *     it (SPEC §2: 1 per channel by default). It has no radiance in any one direction you
 *     could look; it is reached only by sampling it (light_sample) — next-event estimation,
 *     the ray caster's single scattering, the shadow on the ground.
 *   the sky: an environment light, radiance over every direction (sky.h: uniform or
 *     Preetham above the horizon, the ground's radiance below).
 * Directions are unit vectors; `towards` points from the scene to the light (−the
 * direction light travels).
 */
#ifndef CLOUD_LIGHT_H
#define CLOUD_LIGHT_H

#include <cglm/struct.h>
#include <stdbool.h>

#include "render_params.h"
#include "sky.h"

typedef enum LightKind { LIGHT_SUN, LIGHT_SKY } LightKind;

typedef struct Light {
    LightKind kind;
    vec3s travel;               /* sun: the direction its light travels */
    vec3s towards;              /* sun: −travel */
    double colour[3];           /* sun: RGB irradiance across `travel` */
    SkyModel sky;               /* sky */
    double hemisphere_mean[2];  /* sky: mean radiance (of R, G, B) over the upper and the
                                   lower hemisphere */
} Light;

/* travel: unit. */
void light_init_sun(Light *light, vec3s travel, const double colour[3]);

/* The sky that params describe (kind not SKY_NONE), with the sun towards `to_sun`. */
void light_init_sky(Light *light, const RenderParams *params, vec3s to_sun);

/* True for a light from a single direction (the sun): radiance is then 0 everywhere and
 * light_sample always gives that direction. */
static inline bool light_is_delta(const Light *light)
{
    return light->kind == LIGHT_SUN;
}

/* RGB radiance arriving from direction `towards` (unit); 0 for a delta light. */
void light_radiance(const Light *light, vec3s towards, double rgb[3]);

/* A direction light arrives from, drawn with three uniform numbers u in [0,1): *towards,
 * the light's RGB radiance from there into rgb (a delta light: its irradiance), and the
 * probability density per steradian (a delta light: 1, meaning "the only direction").
 * The sky: a hemisphere in proportion to its power, then a direction uniform in it — the
 * way method full's photons leave the sky. */
double light_sample(const Light *light, const double u[3], vec3s *towards, double rgb[3]);

#endif
