/* render.c — method `nishita` end to end (see render.h). */
#include "render.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "clock.h"
#include "camera.h"
#include "method.h"
#include "pattern.h"
#include "scatter.h"
#include "phase.h"
#include "sunlight.h"
#include "volume.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* How far τ_sun at the middle of a voxel's piece of ray may stray from the straight line
 * through its ends before the piece is traced at its quarter points too. */
#define BEND 0.005f
#define TRANSMITTANCE_CUTOFF 1e-5f

int render_threads_begin(const RenderOptions *options)
{
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    if (options && options->threads > 0)
        omp_set_num_threads(options->threads);
    return saved;
#else
    (void)options;
    return 1;
#endif
}

void render_threads_end(int saved)
{
#ifdef _OPENMP
    omp_set_num_threads(saved);
#else
    (void)saved;
#endif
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

typedef struct CastContext {
    const RaycastInput *in;
    const Camera *camera;
    int sun_continuous; /* no zero component in to_sun: τ_sun is continuous across faces */
} CastContext;

static float sun_at(const CastContext *cx, vec3s o, vec3s dir, float t)
{
    return sun_tracer_depth(cx->in->shadow, glms_vec3_add(o, glms_vec3_scale(dir, t)));
}

/* ∫₀^len σ e^{−σs} e^{−(τa + (τb−τa)s/len)} ds: single scattering of sunlight over a piece
 * of ray inside one voxel, τ_sun taken as linear between the piece's ends. */
static float single_piece(float sigma, float len, float tau_a, float tau_b)
{
    float rate = sigma + (tau_b - tau_a) / len;
    float x = rate * len;
    float part = fabsf(x) < 1e-4f ? len * (1.0f - 0.5f * x) : (1.0f - expf(-x)) / rate;
    return sigma * expf(-tau_a) * part;
}

static void cast_pixel(const CastContext *cx, int u, int v, float *pixel)
{
    const RaycastInput *in = cx->in;
    const RenderVolume *vol = in->volume;
    vec3s dir = camera_ray(cx->camera, u, v);
    vec3s o = cx->camera->origin;
    /* Scattering angle at every point of this ray: light travels L, leaves towards the eye. */
    float p_sun = phase_lookup(in->phase, -glms_vec3_dot(in->sun->travel, dir));
    VoxelWalk walk;
    float radiance = 0.0f, transmittance = 1.0f;
    float sky[3] = {0.0f, 0.0f, 0.0f};
    if (voxel_walk_begin(&walk, vol, o, dir, 0.0f, FLT_MAX)) {
        const float *density = vol->grid->density;
        size_t index;
        float t0, t1;
        float reuse_t = -1.0f, reuse_tau = 0.0f;
        while (voxel_walk_next(&walk, &index, &t0, &t1)) {
            float rho = density[index];
            float length = t1 - t0;
            if (rho <= 0.0f || !(length > 0.0f))
                continue;
            float sigma = rho * vol->sigma_per_density;
            float keep = expf(-sigma * length);
            float multiple = in->multiple ? in->multiple[index] : 0.0f;
            /* τ_sun is traced a hair inside the voxel at both ends of its piece of ray: a sun
             * ray from a point on a face it runs along would see two columns of voxels. */
            float inset = 1e-3f * length;
            float tau_a = reuse_t == t0 ? reuse_tau : sun_at(cx, o, dir, t0 + inset);
            float tau_b = sun_at(cx, o, dir, t1 - inset);
            /* τ_sun is piecewise linear along the ray, with a kink wherever the sun ray
             * from it slides past a voxel edge upstream. Traced at the middle too; where
             * the middle is off the straight line by more than BEND (a shadow edge), at
             * the quarter points as well. Each piece between traced points is closed-form. */
            float tau_m = sun_at(cx, o, dir, 0.5f * (t0 + t1));
            float ts[5] = {tau_a, 0.0f, tau_m, 0.0f, tau_b};
            int pieces = 2;
            if (fabsf(tau_m - 0.5f * (tau_a + tau_b)) > BEND) {
                ts[1] = sun_at(cx, o, dir, t0 + 0.25f * length);
                ts[3] = sun_at(cx, o, dir, t0 + 0.75f * length);
                pieces = 4;
            }
            float piece = length / (float)pieces, through = 1.0f, piece_keep = expf(-sigma * piece);
            float single = 0.0f;
            for (int k = 0; k < pieces; k++) {
                int a = pieces == 4 ? k : 2 * k;
                int b = pieces == 4 ? k + 1 : 2 * k + 2;
                single += through * single_piece(sigma, piece, ts[a], ts[b]);
                through *= piece_keep;
            }
            radiance += transmittance * in->albedo * (p_sun * single + multiple * (1.0f - keep));
            if (in->multiple_rgb) {
                const float *rgb = in->multiple_rgb + 3 * index;
                for (int c = 0; c < 3; c++)
                    sky[c] += transmittance * in->albedo * rgb[c] * (1.0f - keep);
            }
            transmittance *= keep;
            reuse_t = cx->sun_continuous ? t1 : -1.0f;
            reuse_tau = tau_b;
            if (transmittance < TRANSMITTANCE_CUTOFF) {
                /* Less than 1e−5 of the light from behind gets through: treated as none, and
                 * only alpha is left to find, which needs no sunlight. */
                double tau = 0.0;
                while (voxel_walk_next(&walk, &index, &t0, &t1))
                    tau += (double)density[index] * (double)(t1 - t0);
                transmittance *= (float)exp(-tau * vol->sigma_per_density);
                break;
            }
        }
    }
    /* extinction and scattering do not depend on colour: the sun's colour scales its light */
    for (int c = 0; c < 3; c++)
        pixel[c] = radiance * (float)in->sun->colour[c] + sky[c];
    pixel[3] = 1.0f - transmittance;
}

static void raycast_with_camera(const RaycastInput *in, const Camera *camera, const RenderOptions *options,
                                Image *out)
{
    vec3s to_sun = in->sun->towards;
    int sun_continuous = fabsf(to_sun.raw[0]) > 1e-6f && fabsf(to_sun.raw[1]) > 1e-6f &&
                         fabsf(to_sun.raw[2]) > 1e-6f;
    CastContext cx = {in, camera, sun_continuous};
    const int width = camera->width, height = camera->height;
    int rows_done = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (int v = 0; v < height; v++) {
        for (int u = 0; u < width; u++)
            cast_pixel(&cx, u, v, image_pixel(out, u, v));
        if (options && options->progress) {
            /* one report at a time, from whichever thread finished a row */
#pragma omp critical(render_progress)
            options->progress(options->progress_user, (double)++rows_done / height);
        }
    }
}

CloudStatus raycast_image(const RaycastInput *in, const CameraSpec *view, const RenderOptions *options,
                          Image *out, Diagnostic *d)
{
    out->rgba = NULL;
    Camera camera;
    CloudStatus status = camera_init(&camera, view, d);
    if (status == CLOUD_OK)
        status = image_create(out, view->width, view->height, d);
    if (status != CLOUD_OK)
        return status;
    int saved_threads = render_threads_begin(options);
    raycast_with_camera(in, &camera, options, out);
    render_threads_end(saved_threads);
    return CLOUD_OK;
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

struct NishitaScene {
    const CloudPhysics *physics; /* not owned */
    SunTracer sun_tracer;
    SunField sun;              /* order ≥ 2 only */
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
    const RenderVolume *volume = &physics->medium;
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
    sun_field_free(&scene->sun);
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
    CloudStatus status = camera_init(&camera, view, d);
    if (status != CLOUD_OK)
        return status;
    status = image_create(out, view->width, view->height, d);
    if (status != CLOUD_OK)
        return status;
    int saved_threads = render_threads_begin(options);
    ReferencePattern pattern;
    memset(&pattern, 0, sizeof pattern);
    float *jms = NULL;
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
                          .phase = &physics->phase, .albedo = physics->albedo, .multiple = jms};
    raycast_with_camera(&input, &camera, options, out);
    stats->bytes[STAGE_RAYCAST] = sizeof(float) * 4 * (size_t)view->width * (size_t)view->height;
    stats->seconds[STAGE_RAYCAST] = clock_seconds() - t;

done:
    stats->total_seconds = clock_seconds() - start + scene->prepared.seconds[STAGE_PHASE] +
                           scene->prepared.seconds[STAGE_SUNLIGHT] + scene->prepared.seconds[STAGE_PATTERN];
    free(jms);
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

/* ---- the method table's entry (method.h) ------------------------------------------ */

typedef struct NishitaMethod {
    NishitaScene *scene;
    const CameraSpec *cameras;
} NishitaMethod;

static CloudStatus nishita_prepare(const CloudPhysics *physics, const CameraSpec *cameras, int count,
                                   const RenderOptions *options, void **out, Diagnostic *d)
{
    *out = NULL;
    for (int i = 0; i < count; i++) { /* refuse a bad camera before any work */
        Camera camera;
        CloudStatus status = camera_init(&camera, &cameras[i], d);
        if (status != CLOUD_OK)
            return status;
    }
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
};
