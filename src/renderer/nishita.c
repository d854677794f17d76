/* nishita.c — method `nishita` end to end (see nishita.h). */
#include "nishita.h"

#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "method.h"
#include "pattern.h"
#include "raycast.h"
#include "scatter.h"
#include "sunlight.h"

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

struct NishitaScene {
    const CloudPhysics *physics; /* not owned */
    SunTracer sun_tracer;
    VoxelField sun;            /* τ_sun; order ≥ 2 only */
    PatternBasis pattern;      /* order ≥ 2 only */
    double pattern_density;
    RenderStats prepared;      /* the view-independent stages' figures */
};

CloudStatus nishita_scene_create(const CloudPhysics *physics, NishitaScene **out, Diagnostic *d)
{
    *out = NULL;
    NishitaScene *scene = calloc(1, sizeof *scene);
    if (!scene)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    scene->physics = physics;
    const Medium *volume = &physics->medium;
    const VoxelGrid *grid = volume->grid;
    const Light *sun = physics_sun(physics);
    scene->prepared.bytes[STAGE_PHASE] = sizeof physics->phase;
    scene->prepared.seconds[STAGE_PHASE] = physics->setup_seconds;
    scene->pattern_density = mean_occupied_density(grid);
    scene->prepared.pattern_density = scene->pattern_density;
    double t = clock_seconds();
    CloudStatus status = sun_tracer_init(&scene->sun_tracer, volume, sun->travel, d);
    /* the field at voxel centres is for the scattering pass; single scattering traces the
     * sun from its own samples */
    if (status == CLOUD_OK && physics->order >= 2)
        status = sun_field_compute(&scene->sun, &scene->sun_tracer, d);
    if (status != CLOUD_OK) {
        nishita_scene_destroy(scene);
        return status;
    }
    scene->prepared.bytes[STAGE_SUNLIGHT] = (physics->order >= 2 ? sizeof(float) + 1 : 1) * grid_voxel_count(grid);
    scene->prepared.seconds[STAGE_SUNLIGHT] = clock_seconds() - t;
    t = clock_seconds();
    if (physics->order >= 2) {
        status = pattern_basis_init(&scene->pattern, &physics->phase, sun->travel,
                                    scene->pattern_density * volume->sigma_per_density,
                                    physics->pattern_size, physics->order, d);
        if (status != CLOUD_OK) {
            nishita_scene_destroy(scene);
            return status;
        }
    }
    scene->prepared.seconds[STAGE_PATTERN] = clock_seconds() - t;
    *out = scene;
    return CLOUD_OK;
}

void nishita_scene_destroy(NishitaScene *scene)
{
    if (!scene)
        return;
    voxel_field_free(&scene->sun);
    sun_tracer_free(&scene->sun_tracer);
    pattern_basis_free(&scene->pattern);
    free(scene);
}

CloudStatus nishita_scene_render(NishitaScene *scene, const CameraSpec *view,
                                 const RenderOptions *options, Image *out, RenderStats *stats,
                                 Diagnostic *d)
{
    RenderStats local_stats;
    if (!stats)
        stats = &local_stats;
    *stats = scene->prepared;
    out->rgba = NULL;
    double start = clock_seconds(), t = start;
    const CloudPhysics *physics = scene->physics;
    Camera camera;
    CloudStatus status = camera_begin_picture(&camera, view, out, d);
    if (status != CLOUD_OK)
        return status;
    int saved_threads = render_threads_begin(options);
    ReferencePattern pattern;
    memset(&pattern, 0, sizeof pattern);
    VoxelField jms = {NULL, 1};
    vec3s eye = glms_vec3_negate(camera.forward);
    if (physics->order >= 2) {
        status = pattern_compute_for_eye(&pattern, &scene->pattern, eye, physics->albedo, d);
        if (status != CLOUD_OK)
            goto done;
        stats->bytes[STAGE_PATTERN] = 2 * sizeof(float) * pattern_cell_count(&pattern) +
                                      pattern_basis_bytes(&scene->pattern);
    }
    stats->seconds[STAGE_PATTERN] = scene->prepared.seconds[STAGE_PATTERN] + clock_seconds() - t;
    t = clock_seconds();
    if (physics->order >= 2) {
        status = scatter_compute(&physics->medium, &scene->sun, &pattern, physics->albedo, physics->order, &jms, d);
        if (status != CLOUD_OK)
            goto done;
        stats->bytes[STAGE_SCATTERING] = sizeof(float) * grid_voxel_count(physics->medium.grid);
    }
    stats->seconds[STAGE_SCATTERING] = clock_seconds() - t;
    t = clock_seconds();

    RaycastInput input = {.volume = &physics->medium, .sun = physics_sun(physics), .shadow = &scene->sun_tracer,
                          .phase = &physics->phase, .albedo = physics->albedo,
                          .multiple = jms.value ? &jms : NULL};
    raycast_with_camera(&input, &camera, options, out);
    stats->bytes[STAGE_RAYCAST] = sizeof(float) * 4 * (size_t)view->width * (size_t)view->height;
    stats->seconds[STAGE_RAYCAST] = clock_seconds() - t;

done:
    stats->total_seconds = clock_seconds() - start + scene->prepared.seconds[STAGE_PHASE] +
                           scene->prepared.seconds[STAGE_SUNLIGHT] + scene->prepared.seconds[STAGE_PATTERN];
    voxel_field_free(&jms);
    pattern_free(&pattern);
    if (status != CLOUD_OK)
        image_free(out);
    render_threads_end(saved_threads);
    return status;
}

CloudStatus render_nishita(const VoxelGrid *grid, const RenderParams *params,
                           const RenderOptions *options, Image *out, RenderStats *stats,
                           Diagnostic *d)
{
    out->rgba = NULL;
    if (stats)
        memset(stats, 0, sizeof *stats);
    CameraSpec view = camera_spec_of(params);
    Camera camera;
    CloudStatus status = camera_init(&camera, &view, d); /* refuse a bad camera before any work */
    if (status != CLOUD_OK)
        return status;
    CloudPhysics physics;
    status = cloud_method_setup(&method_nishita, grid, params, &physics, d);
    if (status != CLOUD_OK)
        return status;
    NishitaScene *scene;
    int saved_threads = render_threads_begin(options);
    status = nishita_scene_create(&physics, &scene, d);
    render_threads_end(saved_threads);
    if (status != CLOUD_OK)
        return status;
    status = nishita_scene_render(scene, &view, options, out, stats, d);
    nishita_scene_destroy(scene);
    return status;
}

CloudStatus nishita_scene_mean_light(const NishitaScene *scene, const RenderOptions *options, VoxelField *out,
                                     Diagnostic *d)
{
    const CloudPhysics *physics = scene->physics;
    const Medium *volume = &physics->medium;
    *out = (VoxelField){NULL, 3};
    if (!voxel_field_create(out, volume, 3))
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the light inside the cloud");
    if (physics->order < 2)
        return CLOUD_OK; /* single scattering only: no light of further orders */
    /* J_ms as the ray caster gets it is the phase-weighted radiance towards one eye (the
     * pattern holds p(ω·e)); with the pattern of the eyes' mean the same convolution gives
     * the direction mean (pattern.h, pattern_compute_mean). The scene keeps τ_sun and the
     * pattern's basis, so this needs no camera. */
    int saved_threads = render_threads_begin(options);
    ReferencePattern pattern;
    VoxelField jms = {NULL, 1};
    CloudStatus status = pattern_compute_mean(&pattern, &scene->pattern, physics->albedo, d);
    if (status == CLOUD_OK)
        status = scatter_compute(volume, &scene->sun, &pattern, physics->albedo, physics->order, &jms, d);
    if (status == CLOUD_OK) {
        /* the ray caster scales J_ms by the sun's colour (raycast.c) */
        const double *colour = physics_sun(physics)->colour;
        const float tint[3] = {(float)colour[0], (float)colour[1], (float)colour[2]};
        const long long voxels = (long long)grid_voxel_count(volume->grid);
#pragma omp parallel for schedule(static)
        for (long long v = 0; v < voxels; v++)
            for (int c = 0; c < 3; c++)
                out->value[3 * v + c] = jms.value[v] * tint[c];
    }
    pattern_free(&pattern);
    voxel_field_free(&jms);
    render_threads_end(saved_threads);
    if (status != CLOUD_OK)
        voxel_field_free(out);
    return status;
}

/* ---- the method table's entry (method.h) ------------------------------------------ */

typedef struct NishitaMethod {
    NishitaScene *scene;
    const CameraSpec *cameras;
} NishitaMethod;

static CloudStatus nishita_prepare(const CloudPhysics *physics, const CameraSpec *cameras, int count,
                                   const RenderOptions *options, void **out, Diagnostic *d)
{
    *out = NULL;
    CloudStatus checked = camera_check_all(cameras, count, d); /* before any work */
    if (checked != CLOUD_OK)
        return checked;
    NishitaMethod *m = calloc(1, sizeof *m);
    if (!m)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    m->cameras = cameras;
    int saved_threads = render_threads_begin(options);
    CloudStatus status = nishita_scene_create(physics, &m->scene, d);
    render_threads_end(saved_threads);
    if (status != CLOUD_OK) {
        free(m);
        return status;
    }
    *out = m;
    return CLOUD_OK;
}

static CloudStatus nishita_render(void *scene, int camera, const RenderOptions *options, MethodOutput *out,
                                  RenderStats *stats, Diagnostic *d)
{
    NishitaMethod *m = scene;
    memset(out, 0, sizeof *out);
    return nishita_scene_render(m->scene, &m->cameras[camera], options, &out->image, stats, d);
}

static CloudStatus nishita_mean_light(void *scene, const RenderOptions *options, VoxelField *out, Diagnostic *d)
{
    NishitaMethod *m = scene;
    return nishita_scene_mean_light(m->scene, options, out, d);
}

static void nishita_destroy(void *scene)
{
    NishitaMethod *m = scene;
    if (!m)
        return;
    nishita_scene_destroy(m->scene);
    free(m);
}

const CloudMethod method_nishita = {
    .name = "nishita",
    .id = RENDER_METHOD_NISHITA,
    .order_min = 1,
    .order_max = 3,
    .default_order = 3,
    .reads = METHOD_READS_PATTERN,
    .prepare = nishita_prepare,
    .render = nishita_render,
    .destroy = nishita_destroy,
    .mean_light = nishita_mean_light,
};
