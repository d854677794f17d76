/* physics.c — the set-up of a render's physics (see physics.h). */
#include "physics.h"

#include <string.h>

#include "camera.h"
#include "clock.h"

CloudStatus physics_init(CloudPhysics *physics, const VoxelGrid *grid, const RenderParams *params,
                         Diagnostic *d)
{
    memset(physics, 0, sizeof *physics);
    /* Normalised by its largest component first: <1e-300, 0, 0> is a fine direction. */
    vec3s travel = direction_to_unit(params->light_vector);
    if (glms_vec3_norm(travel) == 0.0f)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "the light vector is zero");
    double t = clock_seconds();
    medium_init(&physics->medium, grid, params->cloud_position, params->extinction_per_km, params->voxel_size_m);
    phase_table_init(&physics->phase, params->asymmetry, params->mie_weight);
    physics->setup_seconds = clock_seconds() - t;
    light_init_sun(&physics->lights[0], travel, params->sun_colour);
    physics->light_count = 1;
    if (params->sky != SKY_NONE)
        light_init_sky(&physics->lights[physics->light_count++], params, glms_vec3_negate(travel));
    physics->albedo = (float)params->albedo;
    physics->order = params->order;
    physics->pattern_size = params->pattern_size;
    physics->samples_per_pixel = params->samples_per_pixel;
    physics->seed = params->seed;
    physics->photons = params->photons;
    return CLOUD_OK;
}

const Light *physics_sky(const CloudPhysics *physics)
{
    for (int i = 0; i < physics->light_count; i++)
        if (physics->lights[i].kind == LIGHT_SKY)
            return &physics->lights[i];
    return NULL;
}
