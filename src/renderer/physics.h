/* physics.h — the physics of a render, set up once from the parameters (SPEC §2, §6).
 *
 * What every method needs and no camera changes: the medium (the grid placed in the
 * world, its extinction per density), the phase table, the lights (the sun first, then
 * the sky when there is one), the albedo and the orders wanted, and the Monte-Carlo
 * settings of the methods that read them. The parameters are the file's; a
 * CloudPhysics is what the renderer runs on, so no method reads RenderParams.
 * cloud_method_setup (method.h) makes one and checks every cross-field rule there once.
 */
#ifndef CLOUD_PHYSICS_H
#define CLOUD_PHYSICS_H

#include <stdint.h>

#include "diag.h"
#include "grid.h"
#include "light.h"
#include "phase.h"
#include "render_params.h"
#include "medium.h"

enum { PHYSICS_MAX_LIGHTS = 2 };

typedef struct CloudPhysics {
    Medium medium;           /* the grid (not owned) in the world */
    PhaseTable phase;
    Light lights[PHYSICS_MAX_LIGHTS];
    int light_count;               /* ≥ 1: lights[0] is the sun */
    float albedo;
    int order;                     /* highest scattering order; 0: all */
    int pattern_size;              /* method nishita */
    int samples_per_pixel;         /* method pathtrace */
    uint32_t seed;                 /* the Monte-Carlo methods */
    long long photons;             /* method full */
    double setup_seconds;          /* what making the phase table took (the thesis' first stage) */
} CloudPhysics;

/* The physics params describe for `grid` (which must outlive it). Refuses what no method
 * could render: a zero light vector. */
CloudStatus physics_init(CloudPhysics *physics, const VoxelGrid *grid, const RenderParams *params,
                         Diagnostic *d);

/* The sun: a delta light, always lights[0]. */
static inline const Light *physics_sun(const CloudPhysics *physics)
{
    return &physics->lights[0];
}

/* The sky, or NULL when there is none. */
const Light *physics_sky(const CloudPhysics *physics);

#endif
