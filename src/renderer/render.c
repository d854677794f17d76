/* render.c — method `nishita` end to end (see render.h). */
#include "render.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "camera.h"
#include "pattern.h"
#include "scatter.h"
#include "phase.h"
#include "sunlight.h"
#include "volume.h"

#ifdef _OPENMP
#include <omp.h>
#endif

enum { SUBSTEPS_PER_VOXEL = 4 };
#define TRANSMITTANCE_CUTOFF 1e-7f

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

const char *render_stage_name(RenderStage stage)
{
    switch (stage) {
    case STAGE_PHASE: return "phase function table";
    case STAGE_PATTERN: return "reference pattern";
    case STAGE_SUNLIGHT: return "sunlight (absorption)";
    case STAGE_SCATTERING: return "scattered intensities";
    case STAGE_RAYCAST: return "image (ray casting)";
    case STAGE_COUNT: break;
    }
    return "?";
}

static vec3s to_unit(const double v[3])
{
    vec3s r = {{(float)v[0], (float)v[1], (float)v[2]}};
    return glms_vec3_normalize(r);
}

typedef struct CastContext {
    const RenderVolume *volume;
    const float *jms;      /* NULL for order 1 */
    const PhaseTable *phase;
    const Camera *camera;
    vec3s light, to_sun;
    float albedo;
} CastContext;

static void cast_pixel(const CastContext *cx, int u, int v, float *pixel)
{
    const RenderVolume *vol = cx->volume;
    vec3s dir = camera_ray(cx->camera, u, v);
    vec3s o = cx->camera->origin;
    /* Scattering angle at every point of this ray: light travels L, leaves towards the eye. */
    float p_sun = phase_lookup(cx->phase, -glms_vec3_dot(cx->light, dir));
    VoxelWalk walk;
    float radiance = 0.0f, transmittance = 1.0f;
    if (voxel_walk_begin(&walk, vol, o, dir, 0.0f, FLT_MAX)) {
        const float *density = vol->grid->density;
        size_t index;
        float t0, t1;
        while (voxel_walk_next(&walk, &index, &t0, &t1)) {
            float rho = density[index];
            float length = t1 - t0;
            if (rho <= 0.0f || !(length > 0.0f))
                continue;
            float sigma = rho * vol->sigma_per_density;
            int steps = (int)ceilf(length * SUBSTEPS_PER_VOXEL);
            if (steps < 1)
                steps = 1;
            float dt = length / (float)steps;
            float keep = expf(-sigma * dt);
            float multiple = cx->jms ? cx->jms[index] : 0.0f;
            /* τ_sun is sampled a hair inside the voxel: a sun ray from a point on a face it
             * runs along would see two columns of voxels, this voxel's is the right one. */
            float inset = 1e-3f * dt;
            float tau_prev = sun_optical_depth(vol, glms_vec3_add(o, glms_vec3_scale(dir, t0 + inset)), cx->to_sun);
            for (int s = 0; s < steps; s++) {
                float tb = s + 1 == steps ? t1 - inset : t0 + (float)(s + 1) * dt;
                float tau_next = sun_optical_depth(vol, glms_vec3_add(o, glms_vec3_scale(dir, tb)), cx->to_sun);
                /* ∫₀^dt σ e^{−σs} e^{−τ(s)} ds with τ linear between the sub-step's ends */
                float rate = sigma + (tau_next - tau_prev) / dt;
                float x = rate * dt;
                float part = fabsf(x) < 1e-4f ? dt * (1.0f - 0.5f * x) : (1.0f - expf(-x)) / rate;
                float single = sigma * expf(-tau_prev) * part;
                radiance += transmittance * cx->albedo * (p_sun * single + multiple * (1.0f - keep));
                transmittance *= keep;
                tau_prev = tau_next;
            }
            if (transmittance < TRANSMITTANCE_CUTOFF) {
                transmittance = 0.0f;
                break;
            }
        }
    }
    pixel[0] = pixel[1] = pixel[2] = radiance;
    pixel[3] = 1.0f - transmittance;
}

static double mean_occupied_density(const VoxelGrid *grid)
{
    double sum = 0.0;
    size_t n = grid_voxel_count(grid), occupied = 0;
    for (size_t i = 0; i < n; i++)
        if (grid->density[i] > 0.0f) {
            sum += grid->density[i];
            occupied++;
        }
    return occupied ? sum / (double)occupied : 0.0;
}

CloudStatus render_nishita(const VoxelGrid *grid, const RenderParams *params,
                           const RenderOptions *options, Image *out, RenderStats *stats,
                           Diagnostic *d)
{
    RenderStats local_stats;
    if (!stats)
        stats = &local_stats;
    memset(stats, 0, sizeof *stats);
    out->rgba = NULL;
    if (params->order < 1 || params->order > 3)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "method nishita computes scattering orders 1 to 3, not %d", params->order);
    if (params->pattern_size < 1 || params->pattern_size % 2 == 0 ||
        params->pattern_size > RENDER_MAX_PATTERN_SIZE)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0,
                        "the pattern size must be odd, from 1 to %d, not %d",
                        RENDER_MAX_PATTERN_SIZE, params->pattern_size);
#ifdef _OPENMP
    int saved_threads = omp_get_max_threads();
    if (options && options->threads > 0)
        omp_set_num_threads(options->threads);
#endif
    double start = now_seconds(), t = start;
    CloudStatus status = CLOUD_OK;
    Camera camera;
    RenderVolume volume;
    PhaseTable phase;
    ReferencePattern pattern;
    SunField sun = {NULL};
    float *jms = NULL;
    memset(&pattern, 0, sizeof pattern);

    status = camera_init(&camera, params, d);
    if (status != CLOUD_OK)
        goto done;
    status = image_create(out, params->width, params->height, d);
    if (status != CLOUD_OK)
        goto done;
    volume_init(&volume, grid, params->cloud_position, params->extinction_per_km, params->voxel_size_m);
    vec3s light = to_unit(params->light_vector);
    vec3s eye = glms_vec3_negate(camera.forward);

    phase_table_init(&phase, params->asymmetry, params->mie_weight);
    stats->bytes[STAGE_PHASE] = sizeof phase.value;
    stats->seconds[STAGE_PHASE] = now_seconds() - t;
    t = now_seconds();

    stats->pattern_density = mean_occupied_density(grid);
    if (params->order >= 2) {
        status = pattern_compute(&pattern, &phase, light, eye,
                                 stats->pattern_density * volume.sigma_per_density, params->albedo,
                                 params->pattern_size, params->order, d);
        if (status != CLOUD_OK)
            goto done;
        stats->bytes[STAGE_PATTERN] = 2 * sizeof(float) * pattern_cell_count(&pattern);
    }
    stats->seconds[STAGE_PATTERN] = now_seconds() - t;
    t = now_seconds();

    if (params->order >= 2) { /* single scattering traces the sun from its own samples */
        status = sun_field_compute(&sun, &volume, light, d);
        if (status != CLOUD_OK)
            goto done;
        stats->bytes[STAGE_SUNLIGHT] = sizeof(float) * grid_voxel_count(grid);
    }
    stats->seconds[STAGE_SUNLIGHT] = now_seconds() - t;
    t = now_seconds();

    if (params->order >= 2) {
        status = scatter_compute(&volume, &sun, &pattern, params->albedo, params->order, &jms, d);
        if (status != CLOUD_OK)
            goto done;
        stats->bytes[STAGE_SCATTERING] = sizeof(float) * grid_voxel_count(grid);
    }
    stats->seconds[STAGE_SCATTERING] = now_seconds() - t;
    t = now_seconds();

    CastContext cx = {&volume, jms, &phase, &camera, light, glms_vec3_negate(light), (float)params->albedo};
    const int width = params->width, height = params->height;
    int rows_done = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (int v = 0; v < height; v++) {
        for (int u = 0; u < width; u++)
            cast_pixel(&cx, u, v, image_pixel(out, u, v));
        if (options && options->progress) {
            int done_now;
#pragma omp atomic capture
            done_now = ++rows_done;
#ifdef _OPENMP
            if (omp_get_thread_num() == 0)
#endif
                options->progress(options->progress_user, (double)done_now / height);
        }
    }
    stats->bytes[STAGE_RAYCAST] = sizeof(float) * 4 * (size_t)width * (size_t)height;
    stats->seconds[STAGE_RAYCAST] = now_seconds() - t;

done:
    stats->total_seconds = now_seconds() - start;
    free(jms);
    sun_field_free(&sun);
    pattern_free(&pattern);
    if (status != CLOUD_OK)
        image_free(out);
#ifdef _OPENMP
    omp_set_num_threads(saved_threads);
#endif
    return status;
}
