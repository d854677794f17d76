/* pathtrace.c — Monte-Carlo volume path tracing (see pathtrace.h). */
#include "pathtrace.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "clock.h"
#include "camera.h"
#include "method.h"
#include "phase.h"
#include "random.h"
#include "sky.h"
#include "sunlight.h"
#include "medium.h"


#include "cloud_math.h"
enum { MAX_EVENTS = 1000000 }; /* a guard; albedo-1 paths end by leaving the grid */

typedef struct TraceContext {
    const Medium *volume;
    const Light *sun;        /* the delta light: next-event estimation and its lobe */
    const SunTracer *shadow; /* τ towards it */
    const PhaseTable *phase;
    vec3s light, to_sun;     /* the sun's travel and its opposite */
    float albedo;
    int max_order; /* 0: all */
    double sun_colour[3];
    const Light *lights;     /* every light: the environment ones are seen by escaping paths */
    int light_count;
    int sky;                 /* an environment light is on */
} TraceContext;

/* Density with which direction `next` is drawn at a vertex reached along `dir`: by the
 * phase function about the path (strategy "path") or about the direction to the sun
 * (strategy "sun"). */
static float pdf_path(const TraceContext *cx, vec3s dir, vec3s next)
{
    return phase_sample_pdf(cx->phase, glms_vec3_dot(dir, next));
}

static float pdf_sun(const TraceContext *cx, vec3s next)
{
    return phase_sample_pdf(cx->phase, glms_vec3_dot(cx->to_sun, next));
}

static float phase_between(const TraceContext *cx, vec3s a, vec3s b)
{
    return phase_lookup_angle(cx->phase, acosf(fmaxf(-1.0f, fminf(1.0f, glms_vec3_dot(a, b)))));
}

/* One camera path: its radiance split by order into orders[0..3] (added to).
 * tau_view: the optical depth of the whole camera ray. The first event is forced inside
 * the cloud (its distance drawn from the exponential truncated to the ray, the path
 * weighted by the probability 1 − e^{−τ} of interacting at all): unbiased, and it spares
 * the paths that would have gone through thin cloud without a single event.
 *
 * The sun's light reaches each event k through the next event estimate (its phase
 * value for the angle between L and the path). That value is sharply peaked where the
 * path came from the sun's direction, which the phase-sampled path rarely does; so each
 * event also sends one extra direction drawn from the phase lobe towards the sun, and the
 * two ways of reaching the order-(k+1) event are combined with the balance heuristic
 * (Veach 1997). The path itself goes on by phase sampling alone. */
static void add_colour(double bucket[3], const double colour[3], double weight)
{
    for (int c = 0; c < 3; c++)
        bucket[c] += weight * colour[c];
}

static void trace_path(const TraceContext *cx, Random *rng, vec3s o, vec3s dir, double tau_view,
                       double orders[PATHTRACE_ORDER_IMAGES][3])
{
    if (!(tau_view > 0.0))
        return;
    double interact = -expm1(-tau_view);
    float throughput = (float)interact;
    float mis_path = 1.0f;   /* MIS weight of how `dir` was drawn (1 for the camera ray) */
    for (int k = 1; k <= MAX_EVENTS; k++) {
        int beyond = cx->max_order != 0 && k > cx->max_order;
        if (beyond && !cx->sky)
            break;
        float t;
        double u = random_uniform(rng);
        double target = k == 1 ? -log1p(-u * interact) : -log(1.0 - u);
        if (!medium_free_path(cx->volume, o, dir, target, &t, NULL)) {
            /* Out of the cloud after k − 1 events: the sky's light, seen along dir, came in
             * the other way and is of order k − 1. */
            if (cx->sky && k >= 2)
                for (int l = 0; l < cx->light_count; l++) {
                    if (light_is_delta(&cx->lights[l]))
                        continue;
                    double rgb[3];
                    light_radiance(&cx->lights[l], dir, rgb);
                    add_colour(orders[k - 1 <= 3 ? k - 2 : 3], rgb, (double)throughput);
                }
            break;
        }
        if (beyond)
            break; /* an event past the highest order asked for */
        vec3s x = glms_vec3_add(o, glms_vec3_scale(dir, t));
        throughput *= cx->albedo;
        /* Next event: the sun, travelling L, scattered towards where the path came from. */
        float p = phase_lookup(cx->phase, -glms_vec3_dot(cx->light, dir));
        float sun = expf(-sun_tracer_depth(cx->shadow, x));
        add_colour(orders[k <= 3 ? k - 1 : 3], cx->sun_colour, (double)(mis_path * throughput * p * sun));
        if (throughput == 0.0f)
            break;
        int next_order = k + 1;
        if (cx->max_order == 0 || next_order <= cx->max_order) {
            /* The extra direction, towards the sun's lobe, for event k+1. */
            float unused;
            float c = phase_sample(cx->phase, random_uniform(rng), &unused);
            vec3s w = phase_turn(cx->to_sun, c, (float)(2.0 * CLOUD_PI * random_uniform(rng)));
            float t2;
            double target2 = -log(1.0 - random_uniform(rng));
            if (medium_free_path(cx->volume, x, w, target2, &t2, NULL)) {
                vec3s x2 = glms_vec3_add(x, glms_vec3_scale(w, t2));
                float q_sun = pdf_sun(cx, w), q_path = pdf_path(cx, dir, w);
                float contribution = throughput * cx->albedo * phase_between(cx, dir, w) / (q_sun + q_path) *
                                     phase_lookup(cx->phase, -glms_vec3_dot(cx->light, w)) *
                                     expf(-sun_tracer_depth(cx->shadow, x2));
                add_colour(orders[next_order <= 3 ? next_order - 1 : 3], cx->sun_colour, (double)contribution);
            }
        }
        /* The path goes on, its direction drawn from the phase function about it. */
        float weight;
        float cos_theta = phase_sample(cx->phase, random_uniform(rng), &weight);
        vec3s next = phase_turn(dir, cos_theta, (float)(2.0 * CLOUD_PI * random_uniform(rng)));
        throughput *= weight;
        float q_path = pdf_path(cx, dir, next), q_sun = pdf_sun(cx, next);
        mis_path = q_path / (q_path + q_sun);
        dir = next;
        o = x;
    }
}

void pathtrace_result_free(PathTraceResult *r)
{
    if (!r)
        return;
    image_free(&r->image);
    for (int i = 0; i < PATHTRACE_ORDER_IMAGES; i++)
        image_free(&r->orders[i]);
    image_free(&r->standard_error);
}

/* One picture of `view` with the physics and a shadow tracer of its sun. */
static CloudStatus pathtrace_camera(const CloudPhysics *physics, const SunTracer *shadow, const CameraSpec *view,
                                    const RenderOptions *options, PathTraceResult *out, RenderStats *stats,
                                    Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    double start = clock_seconds();
    Camera camera;
    CloudStatus status = camera_begin_picture(&camera, view, &out->image, d);
    if (status != CLOUD_OK)
        return status;
    const int width = view->width, height = view->height;
    for (int i = 0; i < PATHTRACE_ORDER_IMAGES && status == CLOUD_OK; i++)
        status = image_create(&out->orders[i], width, height, d);
    if (status == CLOUD_OK)
        status = image_create(&out->standard_error, width, height, d);
    if (status != CLOUD_OK) {
        pathtrace_result_free(out);
        return status;
    }
    const Medium *volume = &physics->medium;
    const Light *sun = physics_sun(physics);
    int saved_threads = render_threads_begin(options);
    TraceContext cx = {volume, sun, shadow, &physics->phase, sun->travel, sun->towards, physics->albedo,
                       physics->order, {sun->colour[0], sun->colour[1], sun->colour[2]},
                       physics->lights, physics->light_count, physics_sky(physics) != NULL};
    const uint32_t seed = physics->seed;
    const int spp = physics->samples_per_pixel;
    int rows_done = 0;

#pragma omp parallel for schedule(dynamic, 1)
    for (int v = 0; v < height; v++) {
        for (int u = 0; u < width; u++) {
            vec3s dir = camera_ray(&camera, u, v);
            Random rng;
            random_seed(&rng, seed, (uint64_t)v * (uint64_t)width + (uint64_t)u);
            double tau_view = medium_optical_depth(volume, camera.origin, dir, 0.0f, FLT_MAX);
            double order_sum[PATHTRACE_ORDER_IMAGES][3] = {{0.0}};
            double sum = 0.0, sum2 = 0.0; /* of the mean of R, G and B, for the noise */
            double alpha_sum = 0.0;       /* with strata: their alphas' mean */
            for (int s = 0; s < spp; s++) {
                double orders[PATHTRACE_ORDER_IMAGES][3] = {{0.0}};
                if (camera.samples > 1) { /* path s through stratum s mod samples */
                    dir = camera_ray_stratum(&camera, u, v, s % camera.samples);
                    tau_view = medium_optical_depth(volume, camera.origin, dir, 0.0f, FLT_MAX);
                    alpha_sum += -expm1(-tau_view);
                }
                trace_path(&cx, &rng, camera.origin, dir, tau_view, orders);
                double total = 0.0;
                for (int i = 0; i < PATHTRACE_ORDER_IMAGES; i++)
                    for (int c = 0; c < 3; c++) {
                        order_sum[i][c] += orders[i][c];
                        total += orders[i][c] / 3.0;
                    }
                sum += total;
                sum2 += total * total;
            }
            double mean = sum / spp;
            double variance = spp > 1 ? fmax(0.0, (sum2 - spp * mean * mean) / (spp - 1)) : 0.0;
            float alpha = camera.samples > 1 ? (float)(alpha_sum / spp) : (float)-expm1(-tau_view);
            float *px = image_pixel(&out->image, u, v);
            for (int c = 0; c < 3; c++) {
                double all = 0.0;
                for (int i = 0; i < PATHTRACE_ORDER_IMAGES; i++)
                    all += order_sum[i][c];
                px[c] = (float)(all / spp);
            }
            px[3] = alpha;
            for (int i = 0; i < PATHTRACE_ORDER_IMAGES; i++) {
                float *o = image_pixel(&out->orders[i], u, v);
                for (int c = 0; c < 3; c++)
                    o[c] = (float)(order_sum[i][c] / spp);
                o[3] = alpha;
            }
            float *e = image_pixel(&out->standard_error, u, v);
            e[0] = e[1] = e[2] = (float)sqrt(variance / spp);
            e[3] = 1.0f;
        }
        if (options && options->progress) {
            /* one report at a time, from whichever thread finished a row */
#pragma omp critical(render_progress)
            options->progress(options->progress_user, (double)++rows_done / height);
        }
    }
    render_threads_end(saved_threads);
    double elapsed = clock_seconds() - start;
    out->paths = (long long)spp * width * height;
    out->samples_per_second = elapsed > 0.0 ? (double)out->paths / elapsed : 0.0;
    double se2 = 0.0, mean = 0.0;
    long covered = 0;
    for (int v = 0; v < height; v++)
        for (int u = 0; u < width; u++) {
            const float *px = image_pixel(&out->image, u, v);
            if (px[3] <= 0.0f)
                continue;
            float se = image_pixel(&out->standard_error, u, v)[0];
            se2 += (double)se * se;
            mean += (px[0] + px[1] + px[2]) / 3.0;
            covered++;
        }
    out->relative_standard_error = covered && mean > 0.0 ? sqrt(se2 / (double)covered) / (mean / (double)covered) : 0.0;
    if (stats) {
        memset(stats, 0, sizeof *stats);
        stats->seconds[STAGE_RAYCAST] = elapsed;
        stats->bytes[STAGE_RAYCAST] = (size_t)(2 + PATHTRACE_ORDER_IMAGES) * sizeof(float) * 4 * (size_t)width * (size_t)height;
        stats->total_seconds = elapsed;
    }
    return CLOUD_OK;
}

CloudStatus render_pathtrace(const VoxelGrid *grid, const RenderParams *params,
                             const RenderOptions *options, PathTraceResult *out,
                             RenderStats *stats, Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    CloudPhysics physics;
    CloudStatus status = cloud_method_setup(&method_pathtrace, grid, params, &physics, d);
    if (status != CLOUD_OK)
        return status;
    CameraSpec view = camera_spec_of(params);
    Camera camera;
    status = camera_init(&camera, &view, d); /* refuse a bad camera before any work */
    if (status != CLOUD_OK)
        return status;
    SunTracer shadow;
    status = sun_tracer_init(&shadow, &physics.medium, physics_sun(&physics)->travel, d);
    if (status != CLOUD_OK)
        return status;
    status = pathtrace_camera(&physics, &shadow, &view, options, out, stats, d);
    sun_tracer_free(&shadow);
    return status;
}

/* ---- the method table's entry (method.h) ------------------------------------------ */

typedef struct PathTraceMethod {
    const CloudPhysics *physics;
    const CameraSpec *cameras;
    SunTracer shadow;             /* made once for every camera */
} PathTraceMethod;

static CloudStatus pathtrace_prepare(const CloudPhysics *physics, const CameraSpec *cameras, int count,
                                     const RenderOptions *options, void **out, Diagnostic *d)
{
    *out = NULL;
    CloudStatus checked = camera_check_all(cameras, count, d); /* before any work */
    if (checked != CLOUD_OK)
        return checked;
    PathTraceMethod *m = calloc(1, sizeof *m);
    if (!m)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    m->physics = physics;
    m->cameras = cameras;
    int saved_threads = render_threads_begin(options);
    CloudStatus status = sun_tracer_init(&m->shadow, &physics->medium, physics_sun(physics)->travel, d);
    render_threads_end(saved_threads);
    if (status != CLOUD_OK) {
        free(m);
        return status;
    }
    *out = m;
    return CLOUD_OK;
}

static CloudStatus pathtrace_render(void *scene, int camera, const RenderOptions *options, MethodOutput *out,
                                    RenderStats *stats, Diagnostic *d)
{
    static const char *const order_names[PATHTRACE_ORDER_IMAGES] = {"order1", "order2", "order3", "order4plus"};
    PathTraceMethod *m = scene;
    memset(out, 0, sizeof *out);
    PathTraceResult traced;
    CloudStatus status = pathtrace_camera(m->physics, &m->shadow, &m->cameras[camera], options, &traced, stats, d);
    if (status != CLOUD_OK)
        return status;
    out->image = traced.image;
    for (int i = 0; i < PATHTRACE_ORDER_IMAGES; i++)
        out->layers[out->layer_count++] = (MethodLayer){order_names[i], traced.orders[i]};
    out->layers[out->layer_count++] = (MethodLayer){"standard_error", traced.standard_error};
    out->figures[out->figure_count++] = (MethodFigure){"relative_standard_error", traced.relative_standard_error};
    out->figures[out->figure_count++] = (MethodFigure){"paths_per_second", traced.samples_per_second};
    snprintf(out->summary, sizeof out->summary,
             "pathtrace: %d paths per pixel, %.3g paths/s, relative standard error %.2f %% over the cloud's "
             "pixels",
             m->physics->samples_per_pixel, traced.samples_per_second, 100.0 * traced.relative_standard_error);
    return CLOUD_OK;
}

static void pathtrace_destroy(void *scene)
{
    PathTraceMethod *m = scene;
    if (!m)
        return;
    sun_tracer_free(&m->shadow);
    free(m);
}

const CloudMethod method_pathtrace = {
    .name = "pathtrace",
    .id = RENDER_METHOD_PATHTRACE,
    .order_min = 0,
    .order_max = 0,
    .default_order = 3,
    .reads = METHOD_READS_SAMPLES | METHOD_READS_SEED | METHOD_READS_SKY,
    .prepare = pathtrace_prepare,
    .render = pathtrace_render,
    .destroy = pathtrace_destroy,
};
