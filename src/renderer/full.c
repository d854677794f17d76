/* full.c — method full (see full.h). */
#include "full.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camera.h"
#include "method.h"
#include "clock.h"
#include "lighttrace.h"
#include "sh.h"
#include "raycast.h"
#include "phase.h"
#include "sky.h"
#include "medium.h"


struct FullScene {
    const CloudPhysics *physics; /* not owned */
    CameraSpec *views;
    int view_count;
    SunTracer sun_tracer;
    VoxelField sun_depth;     /* τ_sun at voxel centres, for the ray caster's shadow test */
    ScatteredLight scattered;
    int traced;               /* 0 when nothing beyond order 1 of sunlight is wanted */
    RenderStats prepared;
};

CloudStatus full_scene_create(const CloudPhysics *physics, const CameraSpec *views, int view_count,
                              const RenderOptions *options, FullScene **out, Diagnostic *d)
{
    return full_scene_create_band(physics, views, view_count, options, -1, out, d);
}

CloudStatus full_scene_create_band(const CloudPhysics *physics, const CameraSpec *views, int view_count,
                                   const RenderOptions *options, int band, FullScene **out, Diagnostic *d)
{
    if (band < 0)
        band = view_count > FULL_EXACT_EYES ? FULL_SH_BAND : 0;
    *out = NULL;
    if (view_count < 1)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "method full needs a view to trace its light for");
    CloudStatus checked = camera_check_all(views, view_count, d); /* before any work */
    if (checked != CLOUD_OK)
        return checked;
    FullScene *scene = calloc(1, sizeof *scene);
    CameraSpec *copy = calloc((size_t)view_count, sizeof *copy);
    vec3s *eyes = calloc((size_t)view_count, sizeof *eyes);
    if (!scene || !copy || !eyes) {
        free(scene);
        free(copy);
        free(eyes);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    scene->physics = physics;
    for (int i = 0; i < view_count; i++) {
        copy[i] = views[i];
        for (int a = 0; a < 3; a++)
            eyes[i].raw[a] = (float)views[i].observer[a];
    }
    scene->views = copy;
    scene->view_count = view_count;
    int saved_threads = render_threads_begin(options);
    const Medium *volume = &physics->medium;
    const Light *sky = physics_sky(physics);
    scene->prepared.bytes[STAGE_PHASE] = sizeof physics->phase;
    scene->prepared.seconds[STAGE_PHASE] = physics->setup_seconds;

    CloudStatus status = sun_tracer_init(&scene->sun_tracer, volume, physics_sun(physics)->travel, d);
    /* A large set's views see the cloud from every side, many from its shadowed side,
     * where each voxel's walk towards the sun goes on to RAYCAST_SUN_TAU: τ_sun at every
     * voxel's centre (one walk each) tells the ray caster which need none. It costs about what a
     * few views save, so single pictures and small sets go without (0.8 s of CPU for
     * cumulus_mediocris, against 0.3-0.5 s saved on its 512^2 side view). */
    if (status == CLOUD_OK && view_count > FULL_EXACT_EYES)
        status = sun_field_compute_to(&scene->sun_depth, &scene->sun_tracer, RAYCAST_SUN_TAU + RAYCAST_DARK_MARGIN, d);
    int has_sky = sky != NULL;
    scene->traced = has_sky || physics->order != 1;
    if (status == CLOUD_OK && scene->traced) {
        double t = clock_seconds();
        /* the smallest cell whose sums fit each thread's share of memory */
        size_t per_cell = (size_t)(band > 0 ? sh_count(band) : view_count) * (has_sky ? 4u : 1u) * sizeof(float);
        int cell = 1;
        for (;; cell++) {
            size_t cells = 1;
            for (int a = 0; a < 3; a++) {
                int extent = volume->hi[a] - volume->lo[a];
                cells *= (size_t)((extent + cell - 1) / cell > 0 ? (extent + cell - 1) / cell : 1);
            }
            if (2 * cells * per_cell <= FULL_SUMS_BYTES || cells == 1) /* two lanes */
                break;
        }
        LightTraceInput in = {volume, &physics->phase, physics_sun(physics), sky, physics->albedo, physics->order,
                              eyes, view_count, physics->photons, physics->seed, cell, band};
        status = light_trace(&in, &scene->scattered, d);
        size_t cells = (size_t)scene->scattered.cells[0] * (size_t)scene->scattered.cells[1] * (size_t)scene->scattered.cells[2];
        scene->prepared.bytes[STAGE_SCATTERING] = cells * per_cell + cells * sizeof(unsigned);
        scene->prepared.seconds[STAGE_SCATTERING] = clock_seconds() - t;
        scene->prepared.events = scene->scattered.events;
        scene->prepared.photons_sun = scene->scattered.photons_sun;
        scene->prepared.photons_sky = scene->scattered.photons_sky;
        scene->prepared.cell = scene->scattered.cell;
        scene->prepared.smoothing_passes = scene->scattered.smoothing_passes ? scene->scattered.smoothing_passes[0] : 0;
    }
    render_threads_end(saved_threads);
    free(eyes);
    if (status != CLOUD_OK) {
        full_scene_destroy(scene);
        return status;
    }
    *out = scene;
    return CLOUD_OK;
}

void full_scene_destroy(FullScene *scene)
{
    if (!scene)
        return;
    scattered_light_free(&scene->scattered);
    sun_tracer_free(&scene->sun_tracer);
    voxel_field_free(&scene->sun_depth);
    free(scene->views);
    free(scene);
}

CloudStatus full_scene_render(FullScene *scene, int view, const RenderOptions *options, Image *out,
                              RenderStats *stats, Diagnostic *d)
{
    RenderStats local;
    if (!stats)
        stats = &local;
    *stats = scene->prepared;
    out->rgba = NULL;
    if (view < 0 || view >= scene->view_count)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "no view %d in this scene", view);
    if (scene->traced && scene->scattered.smoothing_passes)
        stats->smoothing_passes = scene->scattered.smoothing_passes[view];
    double start = clock_seconds();
    EyeLight eye = {NULL, NULL, 0, NULL};
    CloudStatus status = CLOUD_OK;
    int saved_threads = render_threads_begin(options);
    if (scene->traced)
        status = scattered_light_eye(&scene->scattered, &scene->physics->medium, view, &eye, d);
    render_threads_end(saved_threads);
    stats->seconds[STAGE_SCATTERING] += clock_seconds() - start;
    if (status != CLOUD_OK)
        return status;
    double t = clock_seconds();
    const CloudPhysics *physics = scene->physics;
    RaycastInput input = {.volume = &physics->medium, .sun = physics_sun(physics), .shadow = &scene->sun_tracer,
                          .phase = &physics->phase, .albedo = physics->albedo,
                          .multiple_at = scene->traced ? eye_light_at : NULL, .multiple_source = &eye,
                          .multiple_rgb_at = scene->scattered.channels == 4,
                          .sun_depth = scene->sun_depth.value ? &scene->sun_depth : NULL};
    status = raycast_image(&input, &scene->views[view], options, out, d);
    eye_light_free(&eye);
    stats->bytes[STAGE_RAYCAST] = sizeof(float) * 4 * (size_t)scene->views[view].width * (size_t)scene->views[view].height;
    stats->seconds[STAGE_RAYCAST] = clock_seconds() - t;
    stats->total_seconds = clock_seconds() - start + scene->prepared.seconds[STAGE_PHASE] +
                           scene->prepared.seconds[STAGE_SCATTERING];
    return status;
}

CloudStatus render_full(const VoxelGrid *grid, const RenderParams *params, const RenderOptions *options,
                        Image *out, RenderStats *stats, Diagnostic *d)
{
    out->rgba = NULL;
    if (stats)
        memset(stats, 0, sizeof *stats);
    CloudPhysics physics;
    CloudStatus status = cloud_method_setup(&method_full, grid, params, &physics, d);
    if (status != CLOUD_OK)
        return status;
    CameraSpec view = camera_spec_of(params);
    FullScene *scene;
    status = full_scene_create(&physics, &view, 1, options, &scene, d);
    if (status != CLOUD_OK)
        return status;
    status = full_scene_render(scene, 0, options, out, stats, d);
    full_scene_destroy(scene);
    return status;
}

/* ---- the method table's entry (method.h) ------------------------------------------ */

static CloudStatus full_prepare(const CloudPhysics *physics, const CameraSpec *cameras, int count,
                                const RenderOptions *options, void **out, Diagnostic *d)
{
    FullScene *scene = NULL;
    CloudStatus status = full_scene_create(physics, cameras, count, options, &scene, d);
    *out = scene;
    return status;
}

static CloudStatus full_render(void *scene, int camera, const RenderOptions *options, MethodOutput *out,
                               RenderStats *stats, Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    if (stats)
        memset(stats, 0, sizeof *stats);
    return full_scene_render(scene, camera, options, &out->image, stats, d);
}

static void full_destroy(void *scene)
{
    full_scene_destroy(scene);
}

CloudStatus full_scene_mean_light(const FullScene *scene, const RenderOptions *options, VoxelField *out,
                                  Diagnostic *d)
{
    const CloudPhysics *physics = scene->physics;
    const Medium *volume = &physics->medium;
    *out = (VoxelField){NULL, 3};
    if (!voxel_field_create(out, volume, 3))
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the light inside the cloud");
    if (!scene->traced)
        return CLOUD_OK; /* order 1 of sunlight only, no sky: nothing beyond it */
    VoxelField sun = {NULL, 1}, sky = {NULL, 3};
    int saved_threads = render_threads_begin(options);
    CloudStatus status = scattered_light_mean_voxels(&scene->scattered, volume, &sun, &sky, d);
    if (status == CLOUD_OK) {
        /* channel 0 is traced colour-free (lighttrace.h); the sky's channels are RGB */
        const double *colour = physics_sun(physics)->colour;
        const float tint[3] = {(float)colour[0], (float)colour[1], (float)colour[2]};
        const long long voxels = (long long)grid_voxel_count(volume->grid);
#pragma omp parallel for schedule(static)
        for (long long v = 0; v < voxels; v++)
            for (int c = 0; c < 3; c++)
                out->value[3 * v + c] = sun.value[v] * tint[c] + (sky.value ? sky.value[3 * v + c] : 0.0f);
    }
    render_threads_end(saved_threads);
    voxel_field_free(&sun);
    voxel_field_free(&sky);
    if (status != CLOUD_OK)
        voxel_field_free(out);
    return status;
}

static CloudStatus full_mean_light(void *scene, const RenderOptions *options, VoxelField *out, Diagnostic *d)
{
    return full_scene_mean_light(scene, options, out, d);
}

const CloudMethod method_full = {
    .name = "full",
    .id = RENDER_METHOD_FULL,
    .order_min = 0,
    .order_max = 0,
    .default_order = 0,
    .reads = METHOD_READS_SEED | METHOD_READS_PHOTONS | METHOD_READS_SKY,
    .prepare = full_prepare,
    .render = full_render,
    .destroy = full_destroy,
    .mean_light = full_mean_light,
    .render_concurrent = 1, /* full_scene_render reads the scene only */
};
