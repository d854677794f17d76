/* scene.c — loading, moving and drawing the fly-through (see scene.h). */
#include "scene.h"

#include <cglm/cglm.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cloud_limits.h"
#include "image.h"
#include "inside.h"
#include "world.h"

#ifndef GL_CLAMP_TO_EDGE
#define GL_CLAMP_TO_EDGE 0x812F
#endif

#include "cloud_math.h"
enum { SHADOW_TEXTURE_MAX = 1024, SKY_TEXTURE_ROWS = 64 };
/* The part of the ground's light that comes from the sky, which a cloud's shadow leaves. */
#define SKY_SHARE 0.4f

/* A picture of a view set, in tiles no larger than the texture limit. */
typedef struct Picture {
    int width, height;
    unsigned char *pixels;  /* premultiplied RGBA until uploaded; then freed */
    float *linear;          /* one world: the EXR's premultiplied radiance and alpha, likewise */
    int tiles_x, tiles_y, tile_size;
    unsigned *textures;     /* tiles_x · tiles_y, x fastest */
} Picture;

/* An octahedral set's depth pictures, coarse: per view DEPTH_CELLS² alpha-weighted means
 * of the depth behind the plane through the cloud's centre, an empty cell taking its
 * covered neighbours' (scene_depth_fill_empty). The billboard's quad is OCT_QUAD_CELLS²
 * cells, each vertex moved by the depth under it: measured with bench/impostor_fidelity.sh
 * on the mediocris (mean / worst FLIP over the cloud), 8 × 8 quad cells 0.0626 / 0.0971,
 * 16 × 16 0.0603 / 0.0918, 24 × 24 0.0597 / 0.0894, 32 × 32 0.0593 / 0.0866; the frame
 * rate with 20 clouds (bench_scene.sh's, headless llvmpipe) pays for the small triangles,
 * about 3, 11 and 22 % against 8 × 8 (the same with vertex arrays: it is the rasteriser's
 * per-triangle cost, not the calls). 64² depth cells follow each view's noise (0.0627 /
 * 0.116 under a 32² quad before the filling). */
enum { DEPTH_CELLS = 32, OCT_QUAD_CELLS = 24 };

/* A view's camera, from the manifest: it stands at `distance` from the cloud's centre in
 * the direction of its azimuth and elevation, looks at the centre with SPEC §5's up. */
typedef struct OctView {
    double origin[3], forward[3], right[3], up[3];
    double scale_u, scale_v; /* texture units per unit of tangent */
} OctView;

static void oct_view_of(const ViewPicture *v, const double centre[3], OctView *o);

struct SceneCloudState {
    ViewSetManifest m;
    Picture *views;
    float *depth;           /* octahedral: view_count · DEPTH_CELLS², or NULL */
    unsigned *covered;      /* octahedral: per view, the summed-area table ((DEPTH_CELLS + 1)²)
                               of its depth cells where the picture is not empty; or NULL */
    float *cell_light;      /* octahedral, one world: per view, the mean premultiplied RGB of
                               each of its DEPTH_CELLS² cells (light_correction); or NULL */
    OctView *oct_views;     /* octahedral: each view's camera about a centre at 0 (cloud_camera) */
    Picture below, above;
    float *shadow;          /* transmittance, shadow_width × shadow_height, row 0 at z1 */
    int shadow_width, shadow_height;
    InsideField inside;     /* the light inside (rgba NULL: the set has none) */
    struct OctBatch *batch; /* octahedral: this frame's billboard, prepared (scene_draw); or NULL */
    int borrowed;           /* all of the above is cloud `owner`'s, whose set this is too */
    size_t owner;
};

static CloudStatus world_alloc(Scene *s, Diagnostic *d);
static void world_free(const GLApi *gl, SceneWorld *w);

/* ---- loading ------------------------------------------------------------------------ */

/* want_width × want_height: the size the set's first picture had (0: any), checked on the
 * PNG's header before anything is decoded. */
static CloudStatus load_picture(const char *path, int want_width, int want_height, Picture *p,
                                Diagnostic *d)
{
    memset(p, 0, sizeof *p);
    CloudStatus status =
        image_read_png_bytes_sized(path, want_width, want_height, &p->width, &p->height, &p->pixels, d);
    if (status != CLOUD_OK)
        return status;
    size_t n = (size_t)p->width * (size_t)p->height;
    for (size_t i = 0; i < n; i++) {
        unsigned char *px = p->pixels + 4 * i;
        unsigned a = px[3];
        for (int c = 0; c < 3; c++)
            px[c] = (unsigned char)((px[c] * a + 127u) / 255u);
    }
    return CLOUD_OK;
}

/* The EXR twin of a picture the manifest names (NAME.png → NAME.exr, beside it: the view
 * set's linear radiance, which one world composes before its single tone map). */
static char *exr_twin(const char *png_path)
{
    size_t n = strlen(png_path);
    if (n < 4 || strcmp(png_path + n - 4, ".png") != 0)
        return NULL;
    char *exr = malloc(n + 1);
    if (exr) {
        memcpy(exr, png_path, n - 4);
        memcpy(exr + n - 4, ".exr", 5);
    }
    return exr;
}

static CloudStatus load_linear(const char *png_path, int want_width, int want_height, Picture *p, Diagnostic *d)
{
    memset(p, 0, sizeof *p);
    char *path = exr_twin(png_path);
    if (!path)
        return diag_set(d, CLOUD_ERR_VALUE, png_path, 0, 0,
                        "one world composes the view set's linear pictures: this picture's name must end "
                        "in .png with its .exr twin beside it");
    Image image;
    CloudStatus status = image_read(path, &image, d);
    if (status == CLOUD_OK && want_width > 0 &&
        (image.width != want_width || image.height != want_height)) {
        status = diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                          "this picture is %d x %d, the set's first %d x %d: a set's pictures share one size",
                          image.width, image.height, want_width, want_height);
        image_free(&image);
    }
    free(path);
    if (status != CLOUD_OK)
        return status;
    p->width = image.width;
    p->height = image.height;
    p->linear = image.rgba;
    return CLOUD_OK;
}

static CloudStatus load_shadow(const char *path, SceneCloudState *c, int linear, Diagnostic *d)
{
    if (linear) {
        Picture p;
        CloudStatus status = load_linear(path, 0, 0, &p, d);
        if (status != CLOUD_OK)
            return status;
        size_t n = (size_t)p.width * (size_t)p.height;
        c->shadow_width = p.width;
        c->shadow_height = p.height;
        c->shadow = malloc(n * sizeof *c->shadow);
        if (!c->shadow) {
            free(p.linear);
            return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
        }
        for (size_t i = 0; i < n; i++) {
            float t = p.linear[4 * i];
            c->shadow[i] = t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f;
        }
        free(p.linear);
        return CLOUD_OK;
    }
    unsigned char *bytes;
    CloudStatus status = image_read_png_bytes(path, &c->shadow_width, &c->shadow_height, &bytes, d);
    if (status != CLOUD_OK)
        return status;
    size_t n = (size_t)c->shadow_width * (size_t)c->shadow_height;
    c->shadow = malloc(n * sizeof *c->shadow);
    if (!c->shadow) {
        free(bytes);
        return diag_set(d, CLOUD_ERR_NOMEM, path, 0, 0, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        c->shadow[i] = (float)bytes[4 * i] / 255.0f; /* R = T, linear */
    free(bytes);
    return CLOUD_OK;
}

static void free_picture(Scene *s, Picture *p)
{
    if (p->textures && s->gl)
        s->gl->DeleteTextures(p->tiles_x * p->tiles_y, p->textures);
    free(p->textures);
    free(p->pixels);
    free(p->linear);
    memset(p, 0, sizeof *p);
}

/* (scene.h) In place: a cell's `known` is 2 while it is filled in this pass, so that a
 * pass reads only the cells known before it and its result does not depend on the order
 * the cells are visited in. */
void scene_depth_fill_empty(float *depth, unsigned char *known, int side)
{
    for (int changed = 1; changed;) {
        changed = 0;
        for (int y = 0; y < side; y++)
            for (int x = 0; x < side; x++) {
                if (known[y * side + x])
                    continue;
                double sum = 0.0;
                int n = 0;
                for (int yy = y - 1; yy <= y + 1; yy++)
                    for (int xx = x - 1; xx <= x + 1; xx++)
                        if (xx >= 0 && yy >= 0 && xx < side && yy < side && known[yy * side + xx] == 1) {
                            sum += depth[yy * side + xx];
                            n++;
                        }
                if (n > 0) {
                    depth[y * side + x] = (float)(sum / n);
                    known[y * side + x] = 2;
                    changed = 1;
                }
            }
        for (int cell = 0; cell < side * side; cell++)
            known[cell] = known[cell] != 0;
    }
}

/* The depth pictures of an octahedral set, each averaged into DEPTH_CELLS² cells weighted
 * by alpha (so empty pixels do not pull the cloud's depth towards its centre). */
static CloudStatus load_depths(SceneCloudState *c, Diagnostic *d)
{
    const size_t cells = DEPTH_CELLS * DEPTH_CELLS;
    c->depth = calloc(c->m.view_count * cells, sizeof *c->depth);
    double *sum = malloc(cells * 2 * sizeof *sum);
    if (!c->depth || !sum) {
        free(sum);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    for (size_t k = 0; k < c->m.view_count; k++) {
        const ViewPicture *v = &c->m.views[k];
        if (!v->depth_path)
            continue; /* no depth: the picture stays at the plane through the centre */
        Image image;
        CloudStatus status = image_read(v->depth_path, &image, d);
        if (status != CLOUD_OK) {
            free(sum);
            return status;
        }
        memset(sum, 0, cells * 2 * sizeof *sum);
        for (int y = 0; y < image.height; y++)
            for (int x = 0; x < image.width; x++) {
                const float *px = image.rgba + 4 * ((size_t)y * (size_t)image.width + (size_t)x);
                size_t cell = (size_t)(y * DEPTH_CELLS / image.height) * DEPTH_CELLS + (size_t)(x * DEPTH_CELLS / image.width);
                double a = isfinite(px[3]) && isfinite(px[0]) ? px[3] : 0.0;
                sum[2 * cell] += a * px[0];
                sum[2 * cell + 1] += a;
            }
        unsigned char known[DEPTH_CELLS * DEPTH_CELLS];
        for (size_t cell = 0; cell < cells; cell++) {
            known[cell] = sum[2 * cell + 1] > 1e-6;
            c->depth[k * cells + cell] = known[cell] ? (float)(sum[2 * cell] / sum[2 * cell + 1]) : 0.0f;
        }
        scene_depth_fill_empty(c->depth + k * cells, known, DEPTH_CELLS);

        image_free(&image);
    }
    free(sum);
    return CLOUD_OK;
}

static CloudStatus load_cloud(const SceneCloud *sc, SceneCloudState *c, int linear, double *texel_bytes,
                              Diagnostic *d)
{
    CloudStatus status = viewset_manifest_load(sc->manifest_path, &c->m, d);
    if (status != CLOUD_OK)
        return status;
    c->views = calloc(c->m.view_count, sizeof *c->views);
    if (!c->views)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    /* The combiners blend pictures texel for texel: they must share their size, which the
     * first picture sets and each next one's header must repeat before it is decoded. */
    CloudStatus (*load)(const char *, int, int, Picture *, Diagnostic *) = linear ? load_linear : load_picture;
    int octahedral = c->m.layout == VIEWSET_LAYOUT_OCTAHEDRAL;
    status = load(octahedral ? c->m.views[0].path : c->m.below.path, 0, 0, octahedral ? &c->views[0] : &c->below, d);
    int w = octahedral ? c->views[0].width : c->below.width, h = octahedral ? c->views[0].height : c->below.height;
    for (size_t i = octahedral ? 1 : 0; i < c->m.view_count && status == CLOUD_OK; i++)
        status = load(c->m.views[i].path, w, h, &c->views[i], d);
    if (status == CLOUD_OK && octahedral)
        status = load_depths(c, d);
    if (status == CLOUD_OK && c->m.has_above)
        status = load(c->m.above.path, w, h, &c->above, d);
    if (status == CLOUD_OK)
        status = load_shadow(c->m.shadow_path, c, linear, d);
    if (status == CLOUD_OK && c->m.inside_path) {
        double size[3] = {c->m.grid_size[0], c->m.grid_size[1], c->m.grid_size[2]};
        status = inside_load(c->m.inside_path, c->m.inside_cells, size, &c->inside, d);
    }
    if (status != CLOUD_OK)
        return status;
    /* texels of 4 bytes, or of 4 half floats for one world */
    double pictures = octahedral ? (double)c->m.view_count * 4.0 / 3.0 /* mipmapped */
                                 : (double)(c->m.view_count + 1 + (c->m.has_above ? 1 : 0));
    double bytes = (linear ? 8.0 : 4.0) * w * h * pictures + 4.0 * c->shadow_width * c->shadow_height;
    *texel_bytes += bytes;
    if (*texel_bytes > CLOUD_SCENE_MAX_TEXEL_BYTES)
        return diag_set(d, CLOUD_ERR_LIMIT, sc->manifest_path, 0, 0,
                        "the scene's pictures would take more than the limit of %.0f MiB of texels",
                        CLOUD_SCENE_MAX_TEXEL_BYTES / 1048576.0);
    return CLOUD_OK;
}

static void free_cloud(Scene *s, SceneCloudState *c)
{
    free(c->batch); /* each cloud's own, borrowed or not */
    c->batch = NULL;
    if (c->borrowed) { /* its owner frees what they share */
        memset(c, 0, sizeof *c);
        return;
    }
    for (size_t i = 0; c->views && i < c->m.view_count; i++)
        free_picture(s, &c->views[i]);
    free(c->views);
    free(c->depth);
    free(c->covered);
    free(c->cell_light);
    free(c->oct_views);
    free_picture(s, &c->below);
    free_picture(s, &c->above);
    free(c->shadow);
    inside_free(&c->inside);
    viewset_manifest_free(&c->m);
}

/* Adds one line to the scene's warnings (dropped when out of memory: a warning is advice). */
static void warn(Scene *s, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warn(Scene *s, const char *format, ...)
{
    char line[768];
    va_list args;
    va_start(args, format);
    vsnprintf(line, sizeof line, format, args);
    va_end(args);
    size_t old = s->warnings ? strlen(s->warnings) : 0, n = strlen(line);
    char *grown = realloc(s->warnings, old + n + 2);
    if (!grown)
        return;
    memcpy(grown + old, line, n);
    grown[old + n] = '\n';
    grown[old + n + 1] = '\0';
    s->warnings = grown;
}

static void describe_sky(char *out, size_t size, int kind, const double radiance[3], double turbidity,
                         double scale, const double below[3])
{
    if (kind == VIEWSET_SKY_PREETHAM)
        snprintf(out, size, "sky preetham turbidity %g scale %g below <%g, %g, %g>", turbidity, scale, below[0],
                 below[1], below[2]);
    else if (kind == VIEWSET_SKY_UNIFORM)
        snprintf(out, size, "sky uniform <%g, %g, %g> below <%g, %g, %g>", radiance[0], radiance[1], radiance[2],
                 below[0], below[1], below[2]);
    else
        snprintf(out, size, "no sky");
}

static int differ(const double a[3], const double b[3])
{
    for (int c = 0; c < 3; c++)
        if (fabs(a[c] - b[c]) > 1e-9 * (fabs(a[c]) + fabs(b[c])) + 1e-12)
            return 1;
    return 0;
}

/* One world: a cloud's pictures are right only under the light they were baked in. */
static void compare_light(Scene *s, size_t ci)
{
    const SceneDesc *desc = &s->desc;
    const ViewSetManifest *m = &s->clouds[ci].m;
    const char *name = desc->clouds[ci].manifest_path;
    double a[3], b[3], la = 0.0, lb = 0.0, dot = 0.0;
    for (int c = 0; c < 3; c++) {
        a[c] = desc->light_vector[c];
        b[c] = m->light_vector[c];
        la += a[c] * a[c];
        lb += b[c] * b[c];
        dot += a[c] * b[c];
    }
    double angle = acos(fmax(-1.0, fmin(1.0, dot / sqrt(la * lb)))) * 180.0 / CLOUD_PI;
    if (angle > 0.5)
        warn(s, "%s: the view set was baked under the light vector <%g, %g, %g>, %.1f degrees from the scene's sun",
             name, b[0], b[1], b[2], angle);
    if (!m->has_light) {
        warn(s, "%s: the view set does not record the sky and sun colour it was baked under (bake it again with "
                "this cloudrender)", name);
        return;
    }
    if (differ(m->sun_colour, desc->sun_colour))
        warn(s, "%s: the view set was baked under the sun colour <%g, %g, %g>, the scene's is <%g, %g, %g>", name,
             m->sun_colour[0], m->sun_colour[1], m->sun_colour[2], desc->sun_colour[0], desc->sun_colour[1],
             desc->sun_colour[2]);
    int kind = desc->sky_kind == SCENE_SKY_PREETHAM ? VIEWSET_SKY_PREETHAM : VIEWSET_SKY_UNIFORM;
    int same = (int)m->sky == kind && !differ(m->sky_below, desc->sky_below) &&
               (kind == VIEWSET_SKY_PREETHAM
                    ? fabs(m->sky_turbidity - desc->sky_turbidity) <= 1e-9 && fabs(m->sky_scale - desc->sky_scale) <= 1e-12
                    : !differ(m->sky_radiance, desc->sky_radiance));
    if (!same) {
        char baked[160], scene[160];
        describe_sky(baked, sizeof baked, (int)m->sky, m->sky_radiance, m->sky_turbidity, m->sky_scale, m->sky_below);
        describe_sky(scene, sizeof scene, kind, desc->sky_radiance, desc->sky_turbidity, desc->sky_scale,
                     desc->sky_below);
        warn(s, "%s: the view set was baked under %s, the scene has %s", name, baked, scene);
    }
}

CloudStatus scene_load(Scene *s, const char *path, Diagnostic *d)
{
    memset(s, 0, sizeof *s);
    CloudStatus status = scene_desc_load(path, &s->desc, d);
    if (status != CLOUD_OK)
        return status;
    status = terrain_build(&s->terrain, s->desc.terrain_size, s->desc.terrain_spacing,
                           s->desc.height_scale, s->desc.terrain_seed, d);
    if (status != CLOUD_OK) {
        scene_free(s);
        return status;
    }
    s->clouds = calloc(s->desc.cloud_count ? s->desc.cloud_count : 1, sizeof *s->clouds);
    if (!s->clouds) {
        scene_free(s);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    double texel_bytes = 0.0;
    for (size_t i = 0; i < s->desc.cloud_count; i++) {
        s->cloud_count = i + 1;
        /* A set placed again is loaded once: its clouds share pictures and textures. */
        size_t owner = i;
        for (size_t j = 0; j < i && owner == i; j++)
            if (!s->clouds[j].borrowed && strcmp(s->desc.clouds[j].manifest_path, s->desc.clouds[i].manifest_path) == 0)
                owner = j;
        if (owner != i) {
            s->clouds[i] = s->clouds[owner];
            s->clouds[i].borrowed = 1;
            s->clouds[i].owner = owner;
            continue;
        }
        status = load_cloud(&s->desc.clouds[i], &s->clouds[i], s->desc.sky_kind != SCENE_SKY_GRADIENT,
                            &texel_bytes, d);
        if (status != CLOUD_OK) {
            scene_free(s);
            return status;
        }
    }
    if (s->desc.sky_kind != SCENE_SKY_GRADIENT) {
        for (size_t i = 0; i < s->cloud_count; i++)
            if (!s->clouds[i].borrowed) /* once a set */
                compare_light(s, i);
        status = world_alloc(s, d);
        if (status != CLOUD_OK) {
            scene_free(s);
            return status;
        }
    }
    s->viewer.x = s->desc.observer[0];
    s->viewer.z = s->desc.observer[2];
    s->viewer.eye_height = s->desc.observer[1];
    s->viewer.heading_deg = s->desc.heading_deg;
    s->viewer.pitch_deg = s->desc.pitch_deg;
    s->shadow_dirty = 1;
    return CLOUD_OK;
}

void scene_free(Scene *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->cloud_count; i++)
        free_cloud(s, &s->clouds[i]);
    free(s->clouds);
    if (s->gl) {
        s->gl->DeleteTextures(1, &s->sky_texture);
        s->gl->DeleteTextures(1, &s->shadow_texture);
    }
    world_free(s->gl, s->world);
    free(s->warnings);
    free(s->shadow);
    free(s->terrain_index);
    free(s->terrain_blocks);
    free(s->terrain_block_order);
    free(s->terrain_fog);
    terrain_free(&s->terrain);
    scene_desc_free(&s->desc);
    memset(s, 0, sizeof *s);
}

/* ---- geometry ----------------------------------------------------------------------- */

void scene_eye(const Scene *s, float eye[3])
{
    eye[0] = (float)s->viewer.x;
    eye[2] = (float)s->viewer.z;
    eye[1] = terrain_height_at(&s->terrain, eye[0], eye[2]) + (float)s->viewer.eye_height;
}

void scene_cloud_position(const Scene *s, size_t cloud, double out[3])
{
    const double *p = s->desc.clouds[cloud].position;
    out[0] = p[0] + s->cloud_offset[0];
    out[1] = p[1];
    out[2] = p[2] + s->cloud_offset[1];
}

static double wrap360(double a)
{
    a = fmod(a, 360.0);
    return a < 0.0 ? a + 360.0 : a;
}

void scene_cloud_weights(const Scene *s, size_t cloud, int *k0, int *k1, double *w0, double *w1,
                         double *vertical, int *vertical_is_below)
{
    const SceneCloudState *c = &s->clouds[cloud];
    double p[3];
    scene_cloud_position(s, cloud, p);
    float eye[3];
    scene_eye(s, eye);
    double dx = eye[0] - p[0], dy = eye[1] - p[1], dz = eye[2] - p[2];
    double horizontal = sqrt(dx * dx + dz * dz);
    double azimuth = wrap360(atan2(dx, dz) * 180.0 / CLOUD_PI);
    double elevation = atan2(dy, horizontal) * 180.0 / CLOUD_PI;
    /* the two views whose azimuths bracket the viewer's (views go round in azimuth order) */
    size_t n = c->m.view_count;
    *k0 = *k1 = 0;
    double f = 0.0;
    for (size_t k = 0; k < n && n > 1; k++) {
        double a = c->m.views[k].azimuth_deg, b = c->m.views[(k + 1) % n].azimuth_deg;
        double arc = wrap360(b - a), into = wrap360(azimuth - a);
        if (arc > 0.0 && into < arc) {
            *k0 = (int)k;
            *k1 = (int)((k + 1) % n);
            f = into / arc;
            break;
        }
    }
    double e = c->m.views[0].elevation_deg, v = 0.0;
    *vertical_is_below = 1;
    if (elevation < e) {
        v = e > -90.0 ? (e - elevation) / (e + 90.0) : 1.0;
    } else if (c->m.has_above) {
        v = e < 90.0 ? (elevation - e) / (90.0 - e) : 1.0;
        *vertical_is_below = 0;
    }
    v = v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
    *vertical = v;
    *w0 = (1.0 - f) * (1.0 - v);
    *w1 = f * (1.0 - v);
}

static void combine_shadows(Scene *s)
{
    int size = s->shadow_size;
    float extent = terrain_extent(&s->terrain);
    for (size_t i = 0; i < (size_t)size * (size_t)size; i++)
        s->shadow[i] = 1.0f;
    for (size_t ci = 0; ci < s->cloud_count; ci++) {
        const SceneCloudState *c = &s->clouds[ci];
        const ViewSetManifest *m = &c->m;
        double p[3];
        scene_cloud_position(s, ci, p);
        double shift[3] = {p[0] - m->position[0], p[1] - m->position[1], p[2] - m->position[2]};
        double l[3] = {m->light_vector[0], m->light_vector[1], m->light_vector[2]};
        double plane = m->ground + shift[1];
        double sx = (m->shadow_x[1] - m->shadow_x[0]) / c->shadow_width;
        double sz = (m->shadow_z[1] - m->shadow_z[0]) / c->shadow_height;
#pragma omp parallel for schedule(static)
        for (int r = 0; r < size; r++)
            for (int col = 0; col < size; col++) {
                double qx = (col + 0.5) / size * extent, qz = (r + 0.5) / size * extent;
                double qy = terrain_height_at(&s->terrain, (float)qx, (float)qz);
                /* along the light from the ground point to the cloud's shadow plane */
                double t = (plane - qy) / l[1];
                double gx = qx + t * l[0] - shift[0], gz = qz + t * l[2] - shift[2];
                double u = (gx - m->shadow_x[0]) / sx - 0.5, v = (m->shadow_z[1] - gz) / sz - 0.5;
                if (u < -0.5 || v < -0.5 || u > c->shadow_width - 0.5 || v > c->shadow_height - 0.5)
                    continue;
                int iu = (int)floor(u), iv = (int)floor(v);
                double fu = u - iu, fv = v - iv, sample = 0.0;
                for (int b = 0; b < 2; b++)
                    for (int a = 0; a < 2; a++) {
                        int x = iu + a, y = iv + b;
                        x = x < 0 ? 0 : (x >= c->shadow_width ? c->shadow_width - 1 : x);
                        y = y < 0 ? 0 : (y >= c->shadow_height ? c->shadow_height - 1 : y);
                        sample += (a ? fu : 1.0 - fu) * (b ? fv : 1.0 - fv) *
                                  c->shadow[(size_t)y * (size_t)c->shadow_width + (size_t)x];
                    }
                float *dst = &s->shadow[(size_t)r * (size_t)size + (size_t)col];
                if (s->world)
                    *dst *= (float)sample; /* one world: the sunlight through each cloud in turn */
                else
                    *dst -= (float)(1.0 - sample);
            }
    }
    if (s->world)
        return; /* the sun's transmittance itself; the sky's light is added apart */
    /* The shadow takes the sun away, not the sky: the ground keeps SKY_SHARE of its light. */
    for (size_t i = 0; i < (size_t)size * (size_t)size; i++) {
        float t = s->shadow[i] < 0.0f ? 0.0f : s->shadow[i];
        s->shadow[i] = SKY_SHARE + (1.0f - SKY_SHARE) * t;
    }
}

/* ---- GL objects --------------------------------------------------------------------- */

/* A tile holds tile_size² texels of the picture and a border of one texel copied from its
 * neighbours (or repeated at the picture's edge), so linear filtering across a seam reads
 * the same texels as it would in one texture: tiled and whole pictures look the same. */
static int tile_extent(const Picture *p, int tile, int total)
{
    int start = tile * p->tile_size;
    return total - start < p->tile_size ? total - start : p->tile_size;
}

#ifndef GL_GENERATE_MIPMAP
#define GL_GENERATE_MIPMAP 0x8191
#endif
#ifndef GL_LINEAR_MIPMAP_LINEAR
#define GL_LINEAR_MIPMAP_LINEAR 0x2703
#endif

static CloudStatus upload_picture_mip(const GLApi *gl, Picture *p, int limit, int mipmap, Diagnostic *d);

/* The summed-area table, (DEPTH_CELLS + 1)² counts, of the DEPTH_CELLS² cells of picture
 * p where some texel is not exactly 0 (premultiplied: colour and alpha both count, a
 * faint edge's radiance is visible through the tone map's steep foot). */
static void picture_coverage(const Picture *p, unsigned *sat)
{
    unsigned char cell[DEPTH_CELLS * DEPTH_CELLS];
    memset(cell, 0, sizeof cell);
    for (int y = 0; y < p->height; y++)
        for (int x = 0; x < p->width; x++) {
            size_t at = 4 * ((size_t)y * (size_t)p->width + (size_t)x);
            int shows = 0;
            for (int ch = 0; ch < 4; ch++)
                shows |= p->linear ? p->linear[at + (size_t)ch] != 0.0f : p->pixels[at + (size_t)ch] != 0;
            if (shows)
                cell[(size_t)(y * DEPTH_CELLS / p->height) * DEPTH_CELLS + (size_t)(x * DEPTH_CELLS / p->width)] = 1;
        }
    const int row = DEPTH_CELLS + 1;
    memset(sat, 0, (size_t)row * (size_t)row * sizeof *sat);
    for (int y = 0; y < DEPTH_CELLS; y++)
        for (int x = 0; x < DEPTH_CELLS; x++)
            sat[(y + 1) * row + x + 1] = cell[(size_t)(y * DEPTH_CELLS + x)] + sat[y * row + x + 1] +
                                         sat[(y + 1) * row + x] - sat[y * row + x];
}

/* The mean premultiplied radiance (RGB) of each of the DEPTH_CELLS² cells of linear
 * picture p, rows from the top like its texels (light_correction's light). */
static void picture_cell_light(const Picture *p, float *out)
{
    double sum[DEPTH_CELLS * DEPTH_CELLS][3];
    unsigned count[DEPTH_CELLS * DEPTH_CELLS];
    memset(sum, 0, sizeof sum);
    memset(count, 0, sizeof count);
    for (int y = 0; y < p->height; y++)
        for (int x = 0; x < p->width; x++) {
            size_t cell = (size_t)(y * DEPTH_CELLS / p->height) * DEPTH_CELLS + (size_t)(x * DEPTH_CELLS / p->width);
            const float *texel = p->linear + 4 * ((size_t)y * (size_t)p->width + (size_t)x);
            for (int ch = 0; ch < 3; ch++)
                sum[cell][ch] += texel[ch];
            count[cell]++;
        }
    for (size_t cell = 0; cell < (size_t)DEPTH_CELLS * DEPTH_CELLS; cell++)
        for (int ch = 0; ch < 3; ch++)
            out[3 * cell + (size_t)ch] = count[cell] ? (float)(sum[cell][ch] / count[cell]) : 0.0f;
    /* then once over 3 × 3 cells: the correction is of low frequency, and a cell of 4 × 4
     * texels still holds its view's photon noise */
    float mean[DEPTH_CELLS * DEPTH_CELLS * 3];
    memcpy(mean, out, sizeof mean);
    for (int y = 0; y < DEPTH_CELLS; y++)
        for (int x = 0; x < DEPTH_CELLS; x++)
            for (int ch = 0; ch < 3; ch++) {
                double acc = 0.0;
                int n = 0;
                for (int yy = y - 1; yy <= y + 1; yy++)
                    for (int xx = x - 1; xx <= x + 1; xx++)
                        if (xx >= 0 && yy >= 0 && xx < DEPTH_CELLS && yy < DEPTH_CELLS) {
                            acc += mean[3 * (yy * DEPTH_CELLS + xx) + ch];
                            n++;
                        }
                out[3 * (y * DEPTH_CELLS + x) + ch] = (float)(acc / n);
            }
}

static CloudStatus upload_picture(const GLApi *gl, Picture *p, int limit, Diagnostic *d)
{
    return upload_picture_mip(gl, p, limit, 0, d);
}

static CloudStatus upload_picture_mip(const GLApi *gl, Picture *p, int limit, int mipmap, Diagnostic *d)
{
    p->tile_size = p->width <= limit && p->height <= limit ? (p->width > p->height ? p->width : p->height)
                                                           : limit - 2;
    p->tiles_x = (p->width + p->tile_size - 1) / p->tile_size;
    p->tiles_y = (p->height + p->tile_size - 1) / p->tile_size;
    p->textures = calloc((size_t)(p->tiles_x * p->tiles_y), sizeof *p->textures);
    int border = p->tiles_x * p->tiles_y > 1;
    /* bytes, or (one world) floats uploaded as half floats: radiance is not limited to 1 */
    size_t texel = p->linear ? 4 * sizeof(float) : 4;
    const unsigned char *source = p->linear ? (const unsigned char *)p->linear : p->pixels;
    unsigned char *tile = malloc((size_t)(p->tile_size + 2) * (size_t)(p->tile_size + 2) * texel);
    if (!p->textures || !tile) {
        free(tile);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the cloud pictures' textures");
    }
    gl->GenTextures(p->tiles_x * p->tiles_y, p->textures);
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int ty = 0; ty < p->tiles_y; ty++)
        for (int tx = 0; tx < p->tiles_x; tx++) {
            int w = tile_extent(p, tx, p->width) + 2 * border, h = tile_extent(p, ty, p->height) + 2 * border;
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    int sx = tx * p->tile_size + x - border, sy = ty * p->tile_size + y - border;
                    sx = sx < 0 ? 0 : (sx >= p->width ? p->width - 1 : sx);
                    sy = sy < 0 ? 0 : (sy >= p->height ? p->height - 1 : sy);
                    memcpy(tile + texel * ((size_t)y * (size_t)w + (size_t)x),
                           source + texel * ((size_t)sy * (size_t)p->width + (size_t)sx), texel);
                }
            gl->BindTexture(GL_TEXTURE_2D, p->textures[ty * p->tiles_x + tx]);
            gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mipmap ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
            gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            if (mipmap) /* GL 1.4: the levels follow the base level */
                gl->TexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
            if (p->linear)
                gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F_ARB, w, h, 0, GL_RGBA, GL_FLOAT, tile);
            else
                gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, tile);
        }
    free(tile);
    free(p->pixels);
    free(p->linear);
    p->pixels = NULL;
    p->linear = NULL;
    return CLOUD_OK;
}

/* ---- one world: its GL objects ------------------------------------------------------ */

struct SceneWorld {
    SkyDome sky;
    ToneTable tone;
    float *terrain_position;          /* the terrain's points twice, for flat shading */
    float *terrain_sun, *terrain_sky; /* A/π·E_sun·max(0,n·s) and A/π·E_sky(n), RGB per vertex of
                                         terrain_position, each triangle's own (world_terrain_light) */
    unsigned sky_face[6];             /* the sky's radiance, a cube map's faces as 2D textures */
    unsigned white;                   /* 1 × 1, white: a combiner stage for per-vertex colour */
    unsigned fbo, colour, depth;      /* the linear frame */
    int width, height;                /* its size; 0: none yet */
    uint16_t *frame;                  /* read back, RGBA half floats */
    float *frame_float;               /* or RGBA floats, where the driver reads no halves */
    int read_half;                    /* GL_ARB_half_float_pixel */
    unsigned char *bytes;             /* tone-mapped */
    int bytes_hold_frame;             /* bytes are the last frame, not drawn (frame_in_memory) */
    /* the clouds' layer (SceneCloudLayer), when it is half the frame's size */
    unsigned layer_fbo, layer_colour, layer_depth;
    int layer_width, layer_height;    /* 0: none */
    float *layer;                     /* read back, RGBA floats */
    int layer_in_use;                 /* this frame's clouds are in the layer */
};

static int has_extension(const GLApi *gl, const char *name)
{
    const char *all = (const char *)gl->GetString(GL_EXTENSIONS);
    size_t n = strlen(name);
    for (const char *p = all; p && (p = strstr(p, name)) != NULL; p += n)
        if ((p == all || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return 1;
    return 0;
}

static CloudStatus world_alloc(Scene *s, Diagnostic *d)
{
    SceneWorld *w = calloc(1, sizeof *w);
    if (!w)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    s->world = w;
    world_sky(&s->desc, &w->sky);
    world_tone_table(s->desc.exposure_ev, &w->tone);
    size_t n = (size_t)s->terrain.size * (size_t)s->terrain.size;
    w->terrain_position = malloc(6 * n * sizeof *w->terrain_position);
    w->terrain_sun = malloc(6 * n * sizeof *w->terrain_sun);
    w->terrain_sky = malloc(6 * n * sizeof *w->terrain_sky);
    if (!w->terrain_position || !w->terrain_sun || !w->terrain_sky ||
        world_terrain_light(&s->desc, &w->sky, &s->terrain, w->terrain_sun, w->terrain_sky) != 0)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    memcpy(w->terrain_position, s->terrain.position, 3 * n * sizeof *w->terrain_position);
    memcpy(w->terrain_position + 3 * n, s->terrain.position, 3 * n * sizeof *w->terrain_position);
    return CLOUD_OK;
}

/* A framebuffer and its two renderbuffers deleted (none: nothing), the names zeroed. */
static void free_framebuffer(const GLApi *gl, unsigned *fbo, unsigned *colour, unsigned *depth)
{
    if (gl && *fbo) {
        gl->DeleteFramebuffersEXT(1, fbo);
        gl->DeleteRenderbuffersEXT(1, colour);
        gl->DeleteRenderbuffersEXT(1, depth);
    }
    *fbo = *colour = *depth = 0;
}

static void world_release_frame(const GLApi *gl, SceneWorld *w)
{
    free_framebuffer(gl, &w->fbo, &w->colour, &w->depth);
    w->width = w->height = 0;
    w->bytes_hold_frame = 0;
    free_framebuffer(gl, &w->layer_fbo, &w->layer_colour, &w->layer_depth);
    w->layer_width = w->layer_height = 0;
    w->layer_in_use = 0;
    free(w->layer);
    w->layer = NULL;
    free(w->frame);
    free(w->frame_float);
    free(w->bytes);
    w->frame = NULL;
    w->frame_float = NULL;
    w->bytes = NULL;
}

static void world_free(const GLApi *gl, SceneWorld *w)
{
    if (!w)
        return;
    world_release_frame(gl, w);
    if (gl && w->sky_face[0])
        gl->DeleteTextures(6, w->sky_face);
    if (gl && w->white)
        gl->DeleteTextures(1, &w->white);
    free(w->terrain_position);
    free(w->terrain_sun);
    free(w->terrain_sky);
    free(w);
}

enum { SKY_CUBE_SIZE = 256 };

static CloudStatus world_gl_init(Scene *s, const GLApi *gl, Diagnostic *d)
{
    SceneWorld *w = s->world;
    const char *missing = NULL;
    if (!has_extension(gl, "GL_EXT_framebuffer_object") && !has_extension(gl, "GL_ARB_framebuffer_object"))
        missing = "GL_EXT_framebuffer_object";
    else if (!has_extension(gl, "GL_ARB_texture_float"))
        missing = "GL_ARB_texture_float";
    else if (!gl->GenFramebuffersEXT || !gl->DeleteFramebuffersEXT || !gl->BindFramebufferEXT ||
             !gl->FramebufferRenderbufferEXT || !gl->CheckFramebufferStatusEXT || !gl->GenRenderbuffersEXT ||
             !gl->DeleteRenderbuffersEXT || !gl->BindRenderbufferEXT || !gl->RenderbufferStorageEXT)
        missing = "glGenFramebuffersEXT and its kin";
    else if (!gl->SecondaryColorPointer)
        missing = "glSecondaryColorPointer (GL 1.4)";
    else if (!gl->WindowPos2i)
        missing = "glWindowPos2i (GL 1.4)";
    w->read_half = has_extension(gl, "GL_ARB_half_float_pixel");
    if (missing)
        return diag_set(d, CLOUD_ERR_IO, NULL, 0, 0,
                        "a scene of one world (sky preetham or uniform) draws in linear light and needs "
                        "OpenGL's %s, which this driver lacks",
                        missing);
    /* the sky's radiance per direction, as cloudrender evaluates it */
    size_t face = (size_t)SKY_CUBE_SIZE * SKY_CUBE_SIZE;
    float *texels = malloc(6 * face * 3 * sizeof *texels);
    if (!texels)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    world_sky_cube(&w->sky, SKY_CUBE_SIZE, texels);
    /* A cube map's faces as six 2D textures: the sky box draws each face with its own,
     * at the coordinates the cube map would take there (world_cube_coords, exact on a
     * plane face), and clamped at its edges as a cube map without seamless filtering.
     * The same texels at the same places, without the rasteriser choosing a face and
     * dividing per pixel: the sky is most of a frame's pixels, and this was 10–25 % of
     * the valley's frame time in llvmpipe. */
    gl->GenTextures(6, w->sky_face);
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int f = 0; f < 6; f++) {
        gl->BindTexture(GL_TEXTURE_2D, w->sky_face[f]);
        gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGB16F_ARB, SKY_CUBE_SIZE, SKY_CUBE_SIZE, 0, GL_RGB, GL_FLOAT,
                       texels + (size_t)f * face * 3);
    }
    static const unsigned char white[4] = {255, 255, 255, 255};
    gl->GenTextures(1, &w->white);
    gl->BindTexture(GL_TEXTURE_2D, w->white);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
    gl->BindTexture(GL_TEXTURE_2D, 0);
    free(texels);
    return CLOUD_OK;
}

/* A framebuffer of a half-float colour and a 24-bit depth of width × height, bound; 0
 * when the driver cannot make it. */
static int make_framebuffer(const GLApi *gl, int width, int height, unsigned *fbo, unsigned *colour, unsigned *depth)
{
    gl->GenFramebuffersEXT(1, fbo);
    gl->GenRenderbuffersEXT(1, colour);
    gl->GenRenderbuffersEXT(1, depth);
    gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, *fbo);
    gl->BindRenderbufferEXT(GL_RENDERBUFFER_EXT, *colour);
    /* half floats: radiance to 0.05 %, half the memory traffic of 32-bit floats in a
     * software rasteriser's blending, and the tone map one table load per channel */
    gl->RenderbufferStorageEXT(GL_RENDERBUFFER_EXT, GL_RGBA16F_ARB, width, height);
    gl->FramebufferRenderbufferEXT(GL_FRAMEBUFFER_EXT, GL_COLOR_ATTACHMENT0_EXT, GL_RENDERBUFFER_EXT, *colour);
    gl->BindRenderbufferEXT(GL_RENDERBUFFER_EXT, *depth);
    gl->RenderbufferStorageEXT(GL_RENDERBUFFER_EXT, GL_DEPTH_COMPONENT24, width, height);
    gl->FramebufferRenderbufferEXT(GL_FRAMEBUFFER_EXT, GL_DEPTH_ATTACHMENT_EXT, GL_RENDERBUFFER_EXT, *depth);
    gl->BindRenderbufferEXT(GL_RENDERBUFFER_EXT, 0);
    return gl->CheckFramebufferStatusEXT(GL_FRAMEBUFFER_EXT) == GL_FRAMEBUFFER_COMPLETE_EXT;
}

/* Whether this frame's clouds go into a layer of half its size: asked for, there are
 * clouds, and the driver can copy depth between framebuffers and read half floats (the
 * composite reads the frame as halves); otherwise into the frame. */
static int world_wants_layer(const Scene *s)
{
    const SceneWorld *w = s->world;
    return s->cloud_layer == SCENE_LAYER_HALF && w->read_half && s->gl->BlitFramebufferEXT && s->cloud_count > 0;
}

/* Binds the linear frame of width × height, made anew when the size changed. */
static int world_begin(Scene *s, int width, int height)
{
    const GLApi *gl = s->gl;
    SceneWorld *w = s->world;
    w->bytes_hold_frame = 0;
    if (w->width != width || w->height != height || !w->fbo) {
        world_release_frame(gl, w);
        size_t pixels = (size_t)width * (size_t)height;
        if (w->read_half)
            w->frame = malloc(pixels * 4 * sizeof *w->frame);
        else
            w->frame_float = malloc(pixels * 4 * sizeof *w->frame_float);
        w->bytes = malloc(pixels * 4);
        if ((!w->frame && !w->frame_float) || !w->bytes) {
            world_release_frame(gl, w);
            return 0;
        }
        if (!make_framebuffer(gl, width, height, &w->fbo, &w->colour, &w->depth)) {
            gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, 0);
            world_release_frame(gl, w);
            return 0;
        }
        w->width = width;
        w->height = height;
    }
    w->layer_in_use = 0;
    if (world_wants_layer(s) && !w->layer_fbo) {
        int lw = (width + 1) / 2, lh = (height + 1) / 2;
        w->layer = malloc((size_t)lw * (size_t)lh * 4 * sizeof *w->layer);
        if (w->layer && make_framebuffer(gl, lw, lh, &w->layer_fbo, &w->layer_colour, &w->layer_depth)) {
            w->layer_width = lw;
            w->layer_height = lh;
        } else { /* no layer to be had: the clouds go into the frame */
            free_framebuffer(gl, &w->layer_fbo, &w->layer_colour, &w->layer_depth);
            free(w->layer);
            w->layer = NULL;
        }
    }
    gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, w->fbo);
    if (gl->ClampColorARB) { /* radiance is not limited to 1 (a float buffer never clamps) */
        gl->ClampColorARB(GL_CLAMP_VERTEX_COLOR_ARB, GL_FALSE);
        gl->ClampColorARB(GL_CLAMP_FRAGMENT_COLOR_ARB, GL_FALSE);
        gl->ClampColorARB(GL_CLAMP_READ_COLOR_ARB, GL_FALSE);
    }
    return 1;
}

/* The clouds' layer for this frame, bound: the frame's depth (terrain, or the far plane)
 * copied into it, nearest (a depth has no mean), and its colour cleared to zero. Returns
 * the layer's rows, or 0 when the clouds stay in the frame. */
static int world_layer_begin(Scene *s)
{
    const GLApi *gl = s->gl;
    SceneWorld *w = s->world;
    if (!w->layer_fbo || !world_wants_layer(s))
        return 0;
    gl->BindFramebufferEXT(GL_READ_FRAMEBUFFER_EXT, w->fbo);
    gl->BindFramebufferEXT(GL_DRAW_FRAMEBUFFER_EXT, w->layer_fbo);
    gl->BlitFramebufferEXT(0, 0, w->width, w->height, 0, 0, w->layer_width, w->layer_height, GL_DEPTH_BUFFER_BIT,
                           GL_NEAREST);
    gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, w->layer_fbo);
    gl->Viewport(0, 0, w->layer_width, w->layer_height);
    gl->ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    gl->Clear(GL_COLOR_BUFFER_BIT);
    w->layer_in_use = 1;
    return w->layer_height;
}

/* The linear frame read back, tone-mapped once per pixel, drawn into the window's buffer. */
static void world_end(Scene *s)
{
    const GLApi *gl = s->gl;
    SceneWorld *w = s->world;
    gl->PixelStorei(GL_PACK_ALIGNMENT, 4);
    size_t pixels = (size_t)w->width * (size_t)w->height;
    if (w->layer_in_use) {
        gl->ReadPixels(0, 0, w->layer_width, w->layer_height, GL_RGBA, GL_FLOAT, w->layer);
        gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, w->fbo);
        gl->Viewport(0, 0, w->width, w->height);
        gl->ReadPixels(0, 0, w->width, w->height, GL_RGBA, GL_HALF_FLOAT_ARB, w->frame);
        world_composite_tonemap(&w->tone, w->frame, w->width, w->height, w->layer, w->layer_width, w->layer_height,
                                w->bytes);
    } else if (w->read_half) {
        gl->ReadPixels(0, 0, w->width, w->height, GL_RGBA, GL_HALF_FLOAT_ARB, w->frame);
        world_tonemap_half(&w->tone, w->frame, pixels, w->bytes);
    } else {
        gl->ReadPixels(0, 0, w->width, w->height, GL_RGBA, GL_FLOAT, w->frame_float);
        world_tonemap(&w->tone, w->frame_float, pixels, w->bytes);
    }
    gl->BindFramebufferEXT(GL_FRAMEBUFFER_EXT, 0);
    /* Headless, the bytes are the frame: drawing them into OSMesa's buffer only to read
     * them back took a fifth of a frame's time (measured at 1280 × 720). */
    w->bytes_hold_frame = s->frame_in_memory;
    if (s->frame_in_memory)
        return;
    gl->Disable(GL_DEPTH_TEST);
    gl->Disable(GL_BLEND);
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl->WindowPos2i(0, 0);
    gl->DrawPixels(w->width, w->height, GL_RGBA, GL_UNSIGNED_BYTE, w->bytes);
}

const unsigned char *scene_frame_pixels(const Scene *s, int *width, int *height)
{
    const SceneWorld *w = s->world;
    if (!w || !w->bytes_hold_frame)
        return NULL;
    *width = w->width;
    *height = w->height;
    return w->bytes;
}

/* ---- the terrain's blocks -------------------------------------------------------- */

/* The terrain's vertices as drawn: its points, or in one world its points twice
 * (world_terrain_light), each triangle flat-shaded with its own light. */
static const float *terrain_vertices(const Scene *s, size_t *count)
{
    size_t n = (size_t)s->terrain.size * (size_t)s->terrain.size;
    *count = s->world ? 2 * n : n;
    return s->world ? s->world->terrain_position : s->terrain.position;
}

/* A square piece of the terrain's triangles: terrain_index[first, first + count) and
 * their bounding box. A frame draws only the blocks in the view frustum: at 1280 × 720
 * llvmpipe spends about 0.2 µs a triangle on setup, most of the terrain's time, and a
 * viewer sees about half of a terrain round it. */
typedef struct TerrainBlock {
    size_t first, count;
    vec3 box[2];
} TerrainBlock;

enum { TERRAIN_BLOCK_CELLS = 16 };

typedef struct BlockOrder {
    size_t block;
    float distance;
} BlockOrder;

static CloudStatus terrain_blocks_build(Scene *s)
{
    int n = s->terrain.size, cells = n - 1;
    int blocks_a_side = (cells + TERRAIN_BLOCK_CELLS - 1) / TERRAIN_BLOCK_CELLS;
    s->terrain_block_count = (size_t)blocks_a_side * (size_t)blocks_a_side;
    s->terrain_blocks = calloc(s->terrain_block_count, sizeof *s->terrain_blocks);
    s->terrain_block_order = calloc(s->terrain_block_count, sizeof *s->terrain_block_order);
    if (!s->terrain_blocks || !s->terrain_block_order)
        return CLOUD_ERR_NOMEM;
    size_t k = 0;
    for (int bj = 0; bj < blocks_a_side; bj++)
        for (int bi = 0; bi < blocks_a_side; bi++) {
            TerrainBlock *b = &s->terrain_blocks[(size_t)bj * (size_t)blocks_a_side + (size_t)bi];
            int i0 = bi * TERRAIN_BLOCK_CELLS, j0 = bj * TERRAIN_BLOCK_CELLS;
            int i1 = i0 + TERRAIN_BLOCK_CELLS < cells ? i0 + TERRAIN_BLOCK_CELLS : cells;
            int j1 = j0 + TERRAIN_BLOCK_CELLS < cells ? j0 + TERRAIN_BLOCK_CELLS : cells;
            b->first = k;
            glm_vec3_copy(s->terrain.position + 3 * ((size_t)j0 * (size_t)n + (size_t)i0), b->box[0]);
            glm_vec3_copy(b->box[0], b->box[1]);
            for (int j = j0; j <= j1; j++) /* the points of the block's cells, edges included */
                for (int i = i0; i <= i1; i++) {
                    float *p = s->terrain.position + 3 * ((size_t)j * (size_t)n + (size_t)i);
                    glm_vec3_minv(b->box[0], p, b->box[0]);
                    glm_vec3_maxv(b->box[1], p, b->box[1]);
                }
            for (int j = j0; j < j1; j++)
                for (int i = i0; i < i1; i++) {
                    unsigned a = (unsigned)(j * n + i), bb = a + 1, c = a + (unsigned)n, e = c + 1;
                    unsigned smooth[6] = {a, bb, c, e, c, bb};
                    /* one world: the same triangles, turned so that each ends (provokes) at
                     * the vertex that carries its light: a, and e's second copy */
                    unsigned flat[6] = {bb, c, a, c, bb, e + (unsigned)n * (unsigned)n};
                    memcpy(s->terrain_index + k, s->world ? flat : smooth, sizeof smooth);
                    k += 6;
                }
            b->count = k - b->first;
        }
    return CLOUD_OK;
}

static int nearer_first(const void *a, const void *b)
{
    float da = ((const BlockOrder *)a)->distance, db = ((const BlockOrder *)b)->distance;
    return (da > db) - (da < db);
}

/* The terrain's triangles in the frustum of `clip` (projection · view), the blocks nearest
 * the eye first so that the depth test rejects what hills hide before it is shaded.
 * Opaque triangles with a depth test give the same pixels in any order (the frames are
 * byte-identical to drawing the whole list at once). */
static void draw_terrain_blocks(Scene *s, mat4 clip, const float eye[3])
{
    vec4 planes[6];
    glm_frustum_planes(clip, planes);
    vec3 from = {eye[0], eye[1], eye[2]};
    BlockOrder *order = s->terrain_block_order;
    size_t visible = 0;
    for (size_t b = 0; b < s->terrain_block_count; b++) {
        TerrainBlock *block = &s->terrain_blocks[b];
        if (!glm_aabb_frustum(block->box, planes))
            continue;
        vec3 centre;
        glm_aabb_center(block->box, centre);
        order[visible].block = b;
        order[visible].distance = glm_vec3_distance2(centre, from);
        visible++;
    }
    qsort(order, visible, sizeof *order, nearer_first);
    for (size_t v = 0; v < visible; v++) {
        const TerrainBlock *block = &s->terrain_blocks[order[v].block];
        s->gl->DrawElements(GL_TRIANGLES, (GLsizei)block->count, GL_UNSIGNED_INT, s->terrain_index + block->first);
    }
}

CloudStatus scene_gl_init(Scene *s, const GLApi *gl, int max_texture, Diagnostic *d)
{
    s->gl = gl;
    GLint limit = 0;
    gl->GetIntegerv(GL_MAX_TEXTURE_SIZE, &limit);
    if (limit < 64)
        limit = 64;
    if (max_texture > 0 && max_texture < limit)
        limit = max_texture;
    s->max_texture = limit;
    for (size_t i = 0; i < s->cloud_count; i++) {
        SceneCloudState *c = &s->clouds[i];
        if (c->borrowed) { /* its owner, earlier in the list, has its textures now */
            size_t owner = c->owner;
            *c = s->clouds[owner];
            c->borrowed = 1;
            c->owner = owner;
            continue;
        }
        CloudStatus status = CLOUD_OK;
        int octahedral = c->m.layout == VIEWSET_LAYOUT_OCTAHEDRAL;
        if (octahedral && (c->views[0].width > limit || c->views[0].height > limit))
            return diag_set(d, CLOUD_ERR_LIMIT, s->desc.clouds[i].manifest_path, 0, 0,
                            "an octahedral set's pictures must fit one texture (%d pixels a side here), not %d x %d",
                            limit, c->views[0].width, c->views[0].height);
        if (octahedral) {
            size_t table = (DEPTH_CELLS + 1) * (DEPTH_CELLS + 1);
            c->covered = malloc(c->m.view_count * table * sizeof *c->covered);
            if (!c->covered)
                return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
            c->oct_views = malloc(c->m.view_count * sizeof *c->oct_views);
            if (!c->oct_views)
                return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
            static const double origin[3] = {0.0, 0.0, 0.0};
            for (size_t k = 0; k < c->m.view_count; k++) {
                picture_coverage(&c->views[k], c->covered + k * table);
                oct_view_of(&c->m.views[k], origin, &c->oct_views[k]);
            }
            if (c->views[0].linear) {
                size_t cells = (size_t)DEPTH_CELLS * DEPTH_CELLS * 3;
                c->cell_light = malloc(c->m.view_count * cells * sizeof *c->cell_light);
                if (!c->cell_light)
                    return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
                for (size_t k = 0; k < c->m.view_count; k++)
                    picture_cell_light(&c->views[k], c->cell_light + k * cells);
            }
        }
        for (size_t k = 0; k < c->m.view_count && status == CLOUD_OK; k++)
            status = upload_picture_mip(gl, &c->views[k], limit, octahedral, d);
        if (status == CLOUD_OK && !octahedral)
            status = upload_picture(gl, &c->below, limit, d);
        if (status == CLOUD_OK && c->m.has_above)
            status = upload_picture(gl, &c->above, limit, d);
        if (status != CLOUD_OK)
            return status;
    }
    if (s->world) {
        CloudStatus status = world_gl_init(s, gl, d);
        if (status != CLOUD_OK)
            return status;
    }
    /* the sky: horizon colour at the bottom row, zenith at the top */
    unsigned char sky[SKY_TEXTURE_ROWS * 4];
    for (int r = 0; r < SKY_TEXTURE_ROWS; r++) {
        double t = (double)r / (SKY_TEXTURE_ROWS - 1);
        for (int c = 0; c < 3; c++)
            sky[4 * r + c] = (unsigned char)lround(255.0 * ((1.0 - t) * s->desc.sky_horizon[c] + t * s->desc.sky_zenith[c]));
        sky[4 * r + 3] = 255;
    }
    gl->GenTextures(1, &s->sky_texture);
    gl->BindTexture(GL_TEXTURE_2D, s->sky_texture);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, SKY_TEXTURE_ROWS, 0, GL_RGBA, GL_UNSIGNED_BYTE, sky);
    /* the ground's shadow texture */
    s->shadow_size = limit < SHADOW_TEXTURE_MAX ? limit : SHADOW_TEXTURE_MAX;
    s->shadow = malloc((size_t)s->shadow_size * (size_t)s->shadow_size * sizeof *s->shadow);
    gl->GenTextures(1, &s->shadow_texture);
    /* the terrain's triangles */
    int n = s->terrain.size;
    size_t index_count = (size_t)(n - 1) * (size_t)(n - 1) * 6; /* two triangles a cell */
    s->terrain_index = malloc(index_count * sizeof *s->terrain_index);
    size_t vertices;
    (void)terrain_vertices(s, &vertices);
    s->terrain_fog = malloc(vertices * sizeof *s->terrain_fog);
    if (!s->shadow || !s->terrain_index || !s->terrain_fog)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    if (terrain_blocks_build(s) != CLOUD_OK)
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    s->shadow_dirty = 1;
    return gl->GetError() == GL_NO_ERROR ? CLOUD_OK
                                         : diag_set(d, CLOUD_ERR_IO, NULL, 0, 0, "OpenGL refused the scene's textures");
}

/* ---- motion ------------------------------------------------------------------------- */

void scene_update(Scene *s, const int held[KEY_COUNT], double dt)
{
    Viewer *v = &s->viewer;
    double h = v->heading_deg * CLOUD_PI / 180.0, extent = terrain_extent(&s->terrain);
    double move = ((held[KEY_FORWARD] ? 1 : 0) - (held[KEY_BACKWARD] ? 1 : 0)) * SCENE_MOVE_PER_S * dt;
    v->x += sin(h) * move;
    v->z += cos(h) * move;
    v->heading_deg += ((held[KEY_TURN_LEFT] ? 1 : 0) - (held[KEY_TURN_RIGHT] ? 1 : 0)) * SCENE_TURN_DEG_PER_S * dt;
    v->pitch_deg += ((held[KEY_LOOK_UP] ? 1 : 0) - (held[KEY_LOOK_DOWN] ? 1 : 0)) * SCENE_PITCH_DEG_PER_S * dt;
    v->pitch_deg = v->pitch_deg > 89.0 ? 89.0 : (v->pitch_deg < -89.0 ? -89.0 : v->pitch_deg);
    double orbit = ((held[KEY_ORBIT_LEFT] ? 1 : 0) - (held[KEY_ORBIT_RIGHT] ? 1 : 0)) * SCENE_ORBIT_DEG_PER_S * dt;
    if (orbit != 0.0) {
        /* about the terrain's centre, the view turning with the position */
        double cx = 0.5 * extent, cz = 0.5 * extent, a = orbit * CLOUD_PI / 180.0;
        double ox = v->x - cx, oz = v->z - cz;
        v->x = cx + cos(a) * ox + sin(a) * oz;
        v->z = cz - sin(a) * ox + cos(a) * oz;
        v->heading_deg += orbit;
    }
    v->heading_deg = wrap360(v->heading_deg);
    v->x = v->x < 0.0 ? 0.0 : (v->x > extent ? extent : v->x);
    v->z = v->z < 0.0 ? 0.0 : (v->z > extent ? extent : v->z);
    double cloud = SCENE_CLOUD_MOVE_PER_S * dt;
    double dx = ((held[KEY_CLOUDS_EAST] ? 1 : 0) - (held[KEY_CLOUDS_WEST] ? 1 : 0)) * cloud;
    double dz = ((held[KEY_CLOUDS_NORTH] ? 1 : 0) - (held[KEY_CLOUDS_SOUTH] ? 1 : 0)) * cloud;
    if (dx != 0.0 || dz != 0.0) {
        s->cloud_offset[0] += dx;
        s->cloud_offset[1] += dz;
        s->shadow_dirty = 1;
    }
}

/* ---- drawing ------------------------------------------------------------------------ */

/* ---- the eye inside a cloud (inside.h) ---------------------------------------------- */

#ifndef GL_FOG_COORDINATE_SOURCE
#define GL_FOG_COORDINATE_SOURCE 0x8450
#define GL_FOG_COORDINATE 0x8451
#define GL_FRAGMENT_DEPTH 0x8452
#define GL_FOG_COORDINATE_ARRAY 0x8457
#endif

/* The fog's optical depth by direction from the eye, on a grid of FOG_ROWS + 1 polar
 * angles from +y down and FOG_COLUMNS + 1 azimuths from −π to π, interpolated per
 * vertex: walking every cloud's cells to every vertex would cost a walk per vertex and
 * frame, and the walk from the eye leaves the box long before it reaches the terrain. */
enum { FOG_ROWS = 48, FOG_COLUMNS = 96, FOG_SKY_CELLS = 24, FOG_MAX_BOXES = 8 };

typedef struct FogState {
    int active;                  /* fog is drawn: the eye is in a box, and GL has fog coordinates */
    double radiance[3];          /* the fog's colour, linear radiance */
    float colour[4];             /* as drawn: radiance (one world) or tone-mapped (the thesis look) */
    float tau[FOG_ROWS + 1][FOG_COLUMNS + 1];
    float weight[SCENE_MAX_CLOUDS]; /* per cloud, its billboard's weight */
} FogState;

static float fog_tau(const FogState *fog, double dx, double dy, double dz)
{
    double len = sqrt(dx * dx + dy * dy + dz * dz);
    if (!(len > 0.0))
        return fog->tau[0][0];
    double polar = acos(fmax(-1.0, fmin(1.0, dy / len))) / CLOUD_PI * FOG_ROWS;
    double azimuth = (atan2(dx, dz) / CLOUD_PI + 1.0) * 0.5 * FOG_COLUMNS;
    int r = (int)polar, c = (int)azimuth;
    r = r < 0 ? 0 : (r >= FOG_ROWS ? FOG_ROWS - 1 : r);
    c = c < 0 ? 0 : (c >= FOG_COLUMNS ? FOG_COLUMNS - 1 : c);
    double fr = polar - r, fc = azimuth - c;
    fr = fr < 0.0 ? 0.0 : (fr > 1.0 ? 1.0 : fr);
    fc = fc < 0.0 ? 0.0 : (fc > 1.0 ? 1.0 : fc);
    return (float)((1 - fr) * ((1 - fc) * fog->tau[r][c] + fc * fog->tau[r][c + 1]) +
                   fr * ((1 - fc) * fog->tau[r + 1][c] + fc * fog->tau[r + 1][c + 1]));
}

static void viewer_forward(const Scene *s, double forward[3])
{
    double h = s->viewer.heading_deg * CLOUD_PI / 180.0, p = s->viewer.pitch_deg * CLOUD_PI / 180.0;
    forward[0] = sin(h) * cos(p);
    forward[1] = sin(p);
    forward[2] = cos(h) * cos(p);
}

/* The fog of every cloud the eye is near enough for its billboard to fade, each by
 * (1 − the billboard's weight): optical depths add, colours mix by the light each
 * scatters towards the eye. */
static void fog_compute(const Scene *s, FogState *fog)
{
    float e[3];
    scene_eye(s, e);
    double eye[3] = {e[0], e[1], e[2]}, forward[3];
    viewer_forward(s, forward);
    size_t box[FOG_MAX_BOXES];
    double share[FOG_MAX_BOXES], local[FOG_MAX_BOXES][3];
    int boxes = 0;
    memset(fog->radiance, 0, sizeof fog->radiance);
    fog->active = 0;
    for (size_t i = 0; i < s->cloud_count; i++) {
        fog->weight[i] = 1.0f;
        const InsideField *f = &s->clouds[i].inside;
        double pos[3], p[3];
        scene_cloud_position(s, i, pos);
        for (int a = 0; a < 3; a++)
            p[a] = eye[a] - pos[a];
        double b = f->rgba ? inside_billboard_weight(f, p) : 1.0;
        if (b >= 1.0 || boxes == FOG_MAX_BOXES)
            continue;
        fog->weight[i] = (float)b;
        box[boxes] = i;
        share[boxes] = 1.0 - b;
        memcpy(local[boxes], p, sizeof p);
        boxes++;
    }
    if (boxes == 0)
        return;
    /* the colour: each box's source along the line of sight, by what it scatters there */
    double light = 0.0, first[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < boxes; k++) {
        double rgb[3], tau;
        const InsideField *f = &s->clouds[box[k]].inside;
        inside_fog_colour(f, local[k], forward, rgb, &tau);
        double w = share[k] * (1.0 - exp(-tau));
        for (int a = 0; a < 3; a++) {
            fog->radiance[a] += w * rgb[a];
            if (k == 0)
                first[a] = rgb[a];
        }
        light += w;
    }
    for (int a = 0; a < 3; a++)
        fog->radiance[a] = light > 1e-12 ? fog->radiance[a] / light : first[a];
    for (int r = 0; r <= FOG_ROWS; r++)
        for (int c = 0; c <= FOG_COLUMNS; c++) {
            double polar = CLOUD_PI * r / FOG_ROWS, azimuth = CLOUD_PI * (2.0 * c / FOG_COLUMNS - 1.0);
            double dir[3] = {sin(polar) * sin(azimuth), cos(polar), sin(polar) * cos(azimuth)};
            double tau = 0.0;
            for (int k = 0; k < boxes; k++) {
                const InsideField *f = &s->clouds[box[k]].inside;
                double reach = sqrt(f->size[0] * f->size[0] + f->size[1] * f->size[1] + f->size[2] * f->size[2]);
                double to[3] = {local[k][0] + reach * dir[0], local[k][1] + reach * dir[1], local[k][2] + reach * dir[2]};
                tau += share[k] * inside_optical_depth(f, local[k], to);
            }
            fog->tau[r][c] = (float)tau;
        }
    /* the other clouds' billboards, dimmed by the fog between the eye and them */
    for (size_t j = 0; j < s->cloud_count; j++) {
        double pos[3], tau = 0.0;
        scene_cloud_position(s, j, pos);
        for (int k = 0; k < boxes; k++) {
            if (box[k] == j)
                continue;
            double own[3];
            scene_cloud_position(s, box[k], own);
            double to[3] = {pos[0] - own[0], pos[1] - own[1], pos[2] - own[2]};
            tau += share[k] * inside_optical_depth(&s->clouds[box[k]].inside, local[k], to);
        }
        fog->weight[j] *= (float)exp(-tau);
    }
    for (int a = 0; a < 3; a++)
        fog->colour[a] = s->world ? (float)fog->radiance[a] : (float)image_tonemap(fog->radiance[a], s->desc.exposure_ev);
    fog->colour[3] = 1.0f;
    fog->active = s->gl && s->gl->FogCoordf && s->gl->FogCoordPointer;
}

/* Exponential fog of density 1 over the optical depth given per vertex. */
static void fog_begin(const Scene *s, const FogState *fog)
{
    const GLApi *gl = s->gl;
    gl->Enable(GL_FOG);
    gl->Fogi(GL_FOG_MODE, GL_EXP);
    gl->Fogf(GL_FOG_DENSITY, 1.0f);
    gl->Fogi(GL_FOG_COORDINATE_SOURCE, GL_FOG_COORDINATE);
    gl->Fogfv(GL_FOG_COLOR, fog->colour);
}

static void fog_end(const Scene *s)
{
    s->gl->Fogi(GL_FOG_COORDINATE_SOURCE, GL_FRAGMENT_DEPTH);
    s->gl->Disable(GL_FOG);
}

/* The terrain's fog coordinates for this frame, and the fog on. */
static void fog_terrain_begin(Scene *s, const FogState *fog)
{
    float eye[3];
    scene_eye(s, eye);
    size_t vertices, n = (size_t)s->terrain.size * (size_t)s->terrain.size;
    (void)terrain_vertices(s, &vertices);
    for (size_t k = 0; k < n; k++) {
        const float *x = s->terrain.position + 3 * k;
        s->terrain_fog[k] = fog_tau(fog, x[0] - eye[0], x[1] - eye[1], x[2] - eye[2]);
    }
    if (vertices > n) /* one world draws the points twice: the same fog */
        memcpy(s->terrain_fog + n, s->terrain_fog, n * sizeof *s->terrain_fog);
    fog_begin(s, fog);
    s->gl->EnableClientState(GL_FOG_COORDINATE_ARRAY);
    s->gl->FogCoordPointer(GL_FLOAT, 0, s->terrain_fog);
}

static void fog_terrain_end(Scene *s)
{
    s->gl->DisableClientState(GL_FOG_COORDINATE_ARRAY);
    fog_end(s);
}

/* A last texture unit that scales the combiners' result, colour and alpha alike, by the
 * primary colour (the billboard's weight): the picture premultiplied, so this is the
 * cloud drawn with that much opacity. Any complete texture makes the unit work. */
static void weight_unit(const GLApi *gl, int unit, unsigned texture, float weight)
{
    gl->ActiveTexture(GL_TEXTURE0 + (GLenum)unit);
    gl->Enable(GL_TEXTURE_2D);
    gl->BindTexture(GL_TEXTURE_2D, texture);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_MODULATE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_MODULATE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_PREVIOUS);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GL_PRIMARY_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GL_PREVIOUS);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_ALPHA, GL_PRIMARY_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_SRC_ALPHA);
    gl->Color4f(weight, weight, weight, weight);
}

static void setup_unit(const GLApi *gl, int unit, unsigned texture, float weight)
{
    gl->ActiveTexture(GL_TEXTURE0 + (GLenum)unit);
    gl->Enable(GL_TEXTURE_2D);
    gl->BindTexture(GL_TEXTURE_2D, texture);
    if (unit == 0) {
        gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
        return;
    }
    /* previous·(1 − w) + this·w, for colour and alpha alike */
    float constant[4] = {0.0f, 0.0f, 0.0f, weight};
    gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_INTERPOLATE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_INTERPOLATE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_TEXTURE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GL_PREVIOUS);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE2_RGB, GL_CONSTANT);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND2_RGB, GL_SRC_ALPHA);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GL_TEXTURE);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_ALPHA, GL_PREVIOUS);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_SOURCE2_ALPHA, GL_CONSTANT);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_SRC_ALPHA);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_OPERAND2_ALPHA, GL_SRC_ALPHA);
    gl->TexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);
}

static void disable_units(const GLApi *gl, int count)
{
    for (int u = count - 1; u >= 0; u--) {
        gl->ActiveTexture(GL_TEXTURE0 + (GLenum)u);
        gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        gl->Disable(GL_TEXTURE_2D);
    }
}

typedef struct CloudOrder {
    size_t index;
    double distance;
} CloudOrder;

static int farther_first(const void *a, const void *b)
{
    double da = ((const CloudOrder *)a)->distance, db = ((const CloudOrder *)b)->distance;
    return da < db ? 1 : (da > db ? -1 : 0);
}

static void oct_view_of(const ViewPicture *v, const double centre[3], OctView *o)
{
    double az = v->azimuth_deg * CLOUD_PI / 180.0, el = v->elevation_deg * CLOUD_PI / 180.0;
    double dir[3] = {cos(el) * sin(az), sin(el), cos(el) * cos(az)};
    for (int a = 0; a < 3; a++) {
        o->origin[a] = centre[a] + v->distance * dir[a];
        o->forward[a] = -dir[a];
    }
    /* right = forward × (0,1,0), up = right × forward */
    double rx = -o->forward[2], rz = o->forward[0], rl = sqrt(rx * rx + rz * rz);
    if (rl < 1e-9) { /* straight down or up: SPEC §5's vertical rule */
        rx = o->forward[1] > 0.0 ? -1.0 : 1.0;
        rz = 0.0;
        rl = 1.0;
    }
    o->right[0] = rx / rl;
    o->right[1] = 0.0;
    o->right[2] = rz / rl;
    o->up[0] = o->right[1] * o->forward[2] - o->right[2] * o->forward[1];
    o->up[1] = o->right[2] * o->forward[0] - o->right[0] * o->forward[2];
    o->up[2] = o->right[0] * o->forward[1] - o->right[1] * o->forward[0];
    o->scale_u = v->distance / v->width;
    o->scale_v = v->distance / v->height;
}

/* View k's camera for the cloud at pos (the set's cameras are kept about a centre at 0). */
static OctView cloud_camera(const SceneCloudState *c, int k, const double pos[3])
{
    OctView o = c->oct_views[k];
    for (int a = 0; a < 3; a++)
        o.origin[a] += pos[a];
    return o;
}

/* Where world point x falls in the view's picture (texture coordinates, t down from the
 * top row); its depth along the view's axis in *along. */
static inline void oct_project(const OctView *o, const double x[3], double *u, double *t, double *along)
{
    double v[3] = {x[0] - o->origin[0], x[1] - o->origin[1], x[2] - o->origin[2]};
    double f = v[0] * o->forward[0] + v[1] * o->forward[1] + v[2] * o->forward[2];
    double r = v[0] * o->right[0] + v[1] * o->right[1] + v[2] * o->right[2];
    double up = v[0] * o->up[0] + v[1] * o->up[1] + v[2] * o->up[2];
    f = f > 1e-6 ? f : 1e-6;
    *u = 0.5 + r / f * o->scale_u;
    *t = 0.5 - up / f * o->scale_v;
    *along = f;
}

/* Bilinear between the centres of a DEPTH_CELLS² grid of `channels` floats a cell (a
 * depth picture, or cell_light), at texture coordinates (u, t), clamped to its edge. */
static inline void cell_bilinear(const float *grid, int channels, double u, double t, double *out)
{
    double x = u * DEPTH_CELLS - 0.5, y = t * DEPTH_CELLS - 0.5;
    x = x < 0.0 ? 0.0 : (x > DEPTH_CELLS - 1 ? DEPTH_CELLS - 1 : x);
    y = y < 0.0 ? 0.0 : (y > DEPTH_CELLS - 1 ? DEPTH_CELLS - 1 : y);
    int i = (int)x, j = (int)y;
    int i1 = i + 1 < DEPTH_CELLS ? i + 1 : i, j1 = j + 1 < DEPTH_CELLS ? j + 1 : j;
    double fx = x - i, fy = y - j;
    const float *a = grid + channels * (j * DEPTH_CELLS + i), *b = grid + channels * (j * DEPTH_CELLS + i1);
    const float *c = grid + channels * (j1 * DEPTH_CELLS + i), *d = grid + channels * (j1 * DEPTH_CELLS + i1);
    for (int ch = 0; ch < channels; ch++)
        out[ch] = (1 - fy) * ((1 - fx) * a[ch] + fx * b[ch]) + fy * ((1 - fx) * c[ch] + fx * d[ch]);
}

static inline double depth_sample(const float *depth, double u, double t)
{
    double z;
    cell_bilinear(depth, 1, u, t, &z);
    return z;
}

/* Cell (i, j) of an n × n octahedral grid, indices one past either edge folded back the
 * way the map folds its square's edges (the point (0, t) is the point (0, 1 − t)). */
static int oct_cell(int n, int i, int j)
{
    if (i < 0) {
        i = 0;
        j = n - 1 - j;
    } else if (i >= n) {
        i = n - 1;
        j = n - 1 - j;
    }
    if (j < 0) {
        j = 0;
        i = n - 1 - i;
    } else if (j >= n) {
        j = n - 1;
        i = n - 1 - i;
    }
    return j * n + i;
}

/* The four views around direction dir (unit, from the cloud's centre) and their
 * bilinear weights in the set's octahedral map. */
static void octahedral_weights_in(const SceneCloudState *c, const OctahedralFrame *frame, const double dir[3], int k[4],
                                  double w[4])
{
    double u, t;
    viewset_octahedral_point_in(frame, dir, &u, &t);
    int n = c->m.grid;
    double gx = u * n - 0.5, gy = t * n - 0.5;
    int i0 = (int)floor(gx), j0 = (int)floor(gy);
    double fx = gx - i0, fy = gy - j0;
    for (int q = 0; q < 4; q++) {
        int di = q & 1, dj = q >> 1;
        k[q] = oct_cell(n, i0 + di, j0 + dj);
        w[q] = (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy);
    }
}

void scene_cloud_octahedral_weights(const Scene *s, size_t cloud, int k[4], double w[4])
{
    const SceneCloudState *c = &s->clouds[cloud];
    double p[3];
    scene_cloud_position(s, cloud, p);
    float eye[3];
    scene_eye(s, eye);
    double dir[3] = {eye[0] - p[0], eye[1] - p[1], eye[2] - p[2]};
    double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (len <= 0.0)
        dir[1] = len = 1.0;
    for (int a = 0; a < 3; a++)
        dir[a] /= len;
    OctahedralFrame frame; /* the set's turned map (its axis was checked when it was read) */
    viewset_octahedral_frame(c->m.axis, &frame);
    octahedral_weights_in(c, &frame, dir, k, w);
}

/* The depth of eye e in view o. */
static double eye_depth(const OctView *o, const double e[3])
{
    return (e[0] - o->origin[0]) * o->forward[0] + (e[1] - o->origin[1]) * o->forward[1] +
           (e[2] - o->origin[2]) * o->forward[2];
}

/* Where the eye's ray through x (ray = x − e; eye_along: the eye's depth in the view, the
 * same for every vertex) meets view o's picture: the point on the ray whose depth in the
 * view is the centre's plus the view's depth picture there (two fixed-point steps), its
 * texture coordinates in *u, *t and the point in point[]. */
static void reproject(const OctView *o, const float *depth, const double e[3], double eye_along, const double x[3],
                      const double ray[3], double centre_along, double *u, double *t, double point[3])
{
    double dot = ray[0] * o->forward[0] + ray[1] * o->forward[1] + ray[2] * o->forward[2], along;
    for (int d = 0; d < 3; d++)
        point[d] = x[d];
    for (int step = 0; step < 2 && depth && fabs(dot) > 1e-6; step++) {
        oct_project(o, point, u, t, &along);
        double z = depth_sample(depth, *u, *t);
        /* the point on the eye's ray whose depth in this view is centre + z */
        double sray = (centre_along + z - eye_along) / dot;
        if (!(sray > 0.0))
            break;
        for (int d = 0; d < 3; d++)
            point[d] = e[d] + sray * ray[d];
    }
    oct_project(o, point, u, t, &along);
}

/* Whether any of the four blended views shows cloud within the quad cell whose corners
 * fall in depth cells cell[corner[m]][q] (floor of the texture coordinate times
 * DEPTH_CELLS): GL interpolates the coordinates linearly, so the cell's texels lie within
 * the corners' bounding rectangle, widened by `reach` depth cells for the filters'
 * footprint (bilinear, and the mipmap level in use). Integers, since floor is monotonic:
 * the rectangle of the corners' cells is the cells of the corners' rectangle, and a
 * frame takes 576 cells × 4 views × 4 corners of these a cloud. */
static int quad_cell_covered(const SceneCloudState *c, const int k[4], const double w[4], int (*cell)[4][2],
                             const int corner[4], int reach)
{
    if (!c->covered)
        return 1;
    for (int q = 0; q < 4; q++) {
        if (!(w[q] > 0.0))
            continue;
        int lo[2] = {cell[corner[0]][q][0], cell[corner[0]][q][1]}, hi[2] = {lo[0], lo[1]};
        for (int m = 1; m < 4; m++)
            for (int a = 0; a < 2; a++) {
                int v = cell[corner[m]][q][a];
                lo[a] = v < lo[a] ? v : lo[a];
                hi[a] = v > hi[a] ? v : hi[a];
            }
        int x0 = lo[0] - reach, x1 = hi[0] + 1 + reach;
        int y0 = lo[1] - reach, y1 = hi[1] + 1 + reach;
        /* beyond the picture the texture's edge repeats (GL_CLAMP_TO_EDGE): the edge cells */
        x0 = x0 < 0 ? 0 : (x0 > DEPTH_CELLS - 1 ? DEPTH_CELLS - 1 : x0);
        x1 = x1 < 1 ? 1 : (x1 > DEPTH_CELLS ? DEPTH_CELLS : x1);
        y0 = y0 < 0 ? 0 : (y0 > DEPTH_CELLS - 1 ? DEPTH_CELLS - 1 : y0);
        y1 = y1 < 1 ? 1 : (y1 > DEPTH_CELLS ? DEPTH_CELLS : y1);
        const unsigned *sat = c->covered + (size_t)k[q] * (DEPTH_CELLS + 1) * (DEPTH_CELLS + 1);
        const int row = DEPTH_CELLS + 1;
        unsigned count = sat[y1 * row + x1] - sat[y0 * row + x1] - sat[y1 * row + x0] + sat[y0 * row + x0];
        if (count > 0)
            return 1;
    }
    return 0;
}

/* The depth cell of texture coordinate u: floor(u · DEPTH_CELLS), held within the range
 * an int keeps (a point behind a view's camera projects far out). */
static int depth_cell_of(double u)
{
    double x = floor(u * DEPTH_CELLS);
    return x < -1e6 ? -1000000 : (x > 1e6 ? 1000000 : (int)x);
}

int scene_line_on_sphere(const double centre[3], double radius, const double point[3], const double eye[3],
                         double dir[3])
{
    double d[3] = {eye[0] - point[0], eye[1] - point[1], eye[2] - point[2]};
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 1e-9) || !(radius > 0.0))
        return 0;
    double o[3] = {point[0] - centre[0], point[1] - centre[1], point[2] - centre[2]};
    for (int a = 0; a < 3; a++)
        d[a] /= len;
    /* |o + s·d|² = R²: s² + 2bs + c = 0, the larger root */
    double b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
    double c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - radius * radius;
    double disc = b * b - c;
    if (!(disc >= 0.0))
        return 0;
    double s = -b + sqrt(disc);
    if (!(s >= 0.0))
        return 0;
    for (int a = 0; a < 3; a++)
        dir[a] = (o[a] + s * d[a]) / radius;
    return 1;
}

double scene_light_factor(double line, double central)
{
    double f = (line + SCENE_LIGHT_FLOOR) / (central + SCENE_LIGHT_FLOOR);
    return f < 0.5 ? 0.5 : (f > 2.0 ? 2.0 : f);
}

/* Vertex x's light correction (seen: where the views put x's ray, weighted; tex: x's
 * texture coordinates in the central views k). The light of a pixel comes from the four
 * views around the direction of the cloud's centre; its ray, though, leaves the cloud in
 * its own direction, and the baked views' cameras see each point along their own rays,
 * which from near (or, at the edges, from far) differ from the eye's by tens of degrees.
 * The radiance along the eye's ray is the radiance along the same line, which the views
 * whose cameras lie nearest that line see: around where the line from seen towards the
 * eye meets the sphere of the cameras. Their light at seen, at the resolution of the
 * depth cells, over the central views' light at x's coordinates, gives the vertex a
 * factor per channel that keeps the central views' detail and takes the line's light
 * (a light field's interpolation at low frequency): scene_light_factor. Where the eye
 * is on the cameras' sphere the line's views are the central ones, read at seen rather
 * than at their own depths: the factor then carries the views' mean depth to each
 * (edge-on to a flat base, where the views disagree, that is the better guess). */
static void light_correction(const SceneCloudState *c, const OctahedralFrame *frame, const double pos[3],
                             const double e[3], const double seen[3], const int k[4], const double w[4],
                             double (*tex)[2], float out[3])
{
    const size_t cells = DEPTH_CELLS * DEPTH_CELLS;
    double central[3] = {0.0, 0.0, 0.0};
    for (int q = 0; q < 4; q++) {
        if (!(w[q] > 0.0))
            continue;
        double rgb[3];
        cell_bilinear(c->cell_light + (size_t)k[q] * cells * 3, 3, tex[q][0], tex[q][1], rgb);
        for (int ch = 0; ch < 3; ch++)
            central[ch] += w[q] * rgb[ch];
    }
    /* the line from the point towards the eye, to the cameras' sphere */
    double dir[3];
    if (!scene_line_on_sphere(pos, c->m.views[0].distance, seen, e, dir))
        return;
    int kl[4];
    double wl[4];
    octahedral_weights_in(c, frame, dir, kl, wl);
    double line[3] = {0.0, 0.0, 0.0};
    for (int q = 0; q < 4; q++) {
        if (!(wl[q] > 0.0))
            continue;
        OctView view = cloud_camera(c, kl[q], pos);
        /* the point where the central views put it: these cameras lie near its line,
         * where its depth hardly moves it in their pictures (a third of the walks) */
        double u, t, along, rgb[3];
        oct_project(&view, seen, &u, &t, &along);
        cell_bilinear(c->cell_light + (size_t)kl[q] * cells * 3, 3, u, t, rgb);
        for (int ch = 0; ch < 3; ch++)
            line[ch] += wl[q] * rgb[ch];
    }
    for (int ch = 0; ch < 3; ch++)
        out[ch] = (float)scene_light_factor(line[ch], central[ch]);
}

/* An octahedral billboard prepared for drawing: everything its GL calls need, computed
 * from the scene alone (no GL), so that scene_draw prepares all clouds' at once on every
 * thread and then draws them in order on the GL's. With 20 clouds the vertices'
 * reprojection and light were half of the main thread's time, while the rasteriser's
 * threads waited for its calls. */
enum { OCT_BATCH_VERTICES = 4 * OCT_QUAD_CELLS * OCT_QUAD_CELLS, OCT_UNITS = 4 };
typedef struct OctVertex {
    float tex[OCT_UNITS][2];
    float colour[4]; /* drawn only when `correcting` */
    float position[3];
} OctVertex;
enum { BATCH_STALE, BATCH_WANTED, BATCH_READY }; /* OctBatch.ready */
/* Below this weight a cloud is not drawn: the eye is deep inside it, or fog hides it. */
#define CLOUD_FADED_OUT (1.0f / 1024.0f)
typedef struct OctBatch {
    int ready;             /* WANTED: to be prepared for this frame; READY: prepared, not drawn */
    int visible;           /* 0: nothing to draw (the eye at the cloud's centre) */
    int k[OCT_UNITS];      /* the views blended … */
    float fraction[OCT_UNITS]; /* … and the combiners' chain: lerp(previous, this, fraction) */
    int min_filter;        /* GL_LINEAR where every pixel magnifies, else mipmapped */
    int correcting;        /* the light correction in the fifth stage, the weight with it */
    float weight;          /* below 1: drawn fading (the fifth stage) */
    size_t count;          /* vertices, four a quad cell */
    OctVertex vertex[OCT_BATCH_VERTICES];
} OctBatch;

/* An octahedral set: the four views around the viewer's direction, bilinear in the
 * octahedral map (continuous over the whole sphere, the folded edges included), each
 * reprojected per vertex of a subdivided quad: the viewer's ray through the vertex is
 * carried to the depth the view's depth picture gives there (two fixed-point steps), and
 * the vertex takes, in that view's texture unit, where that point falls in its picture. */
static void oct_prepare(const Scene *s, size_t ci, const float eye[3], float weight, double pixel_scale, OctBatch *b)
{
    const SceneCloudState *c = &s->clouds[ci];
    b->visible = 0;
    b->count = 0;
    int *k = b->k;
    double w[4];
    scene_cloud_octahedral_weights(s, ci, k, w);
    double pos[3];
    scene_cloud_position(s, ci, pos);
    OctView views[4];
    for (int q = 0; q < 4; q++)
        views[q] = cloud_camera(c, k[q], pos);
    /* the quad: facing the eye through the centre, as wide as the bounding sphere the
     * pictures frame, seen from the eye's distance */
    const ViewPicture *v0 = &c->m.views[0];
    double half_angle = atan(0.5 * v0->width / v0->distance);
    double radius = v0->distance * sin(half_angle);
    double e[3] = {eye[0], eye[1], eye[2]}, to[3] = {pos[0] - e[0], pos[1] - e[1], pos[2] - e[2]};
    double dist = sqrt(to[0] * to[0] + to[1] * to[1] + to[2] * to[2]);
    if (dist <= 1e-6)
        return;
    b->visible = 1;
    double fwd[3] = {to[0] / dist, to[1] / dist, to[2] / dist};
    double ratio = radius / dist < 0.95 ? radius / dist : 0.95;
    double half = dist * tan(asin(ratio));
    double right[3] = {-fwd[2], 0.0, fwd[0]}, rl = sqrt(right[0] * right[0] + right[2] * right[2]);
    if (rl < 1e-6) {
        right[0] = 1.0;
        right[2] = 0.0;
        rl = 1.0;
    }
    for (int a = 0; a < 3; a++)
        right[a] /= rl;
    double up[3] = {right[1] * fwd[2] - right[2] * fwd[1], right[2] * fwd[0] - right[0] * fwd[2],
                    right[0] * fwd[1] - right[1] * fwd[0]};
    /* Texels per pixel ρ across the quad (the pictures frame it as the quad does). Where
     * ρ ≤ 1/2 every pixel of the cloud magnifies its pictures, even where the parallax
     * squeezes them (by well under 2) or the quad lies off the screen's centre (which only
     * magnifies more): the rasteriser takes the magnification filter, level 0, and a
     * minification filter without mipmaps gives the same pixels (llvmpipe's two paths
     * round differently: a few hundred pixels of a 1280 × 720 frame differ by one code).
     * It spares each of the four units its level of detail and second level: 10–15 %
     * of the frame time with 20 clouds near enough to fill the screen. */
    double texels_per_pixel = c->views[k[0]].width / fmax(1e-9, 2.0 * half / dist * pixel_scale);
    b->min_filter = texels_per_pixel <= 0.5 ? GL_LINEAR : GL_LINEAR_MIPMAP_LINEAR;
    double sum = 0.0;
    for (int q = 0; q < 4; q++) {
        sum += w[q];
        b->fraction[q] = q == 0 ? 1.0f : (float)(sum > 0.0 ? w[q] / sum : 0.0);
    }
    b->weight = weight;
    /* one world's light correction (light_correction) takes the fifth stage, the
     * weight with it */
    b->correcting = c->cell_light && s->world && s->world->white;
    enum { N = OCT_QUAD_CELLS + 1 };
    static const int units = OCT_UNITS;
    /* The filters' footprint: the mipmap levels up to ⌈log2 ρ⌉ blended and one more for
     * safety (the rasteriser's level of detail is its own), each texel of level l 2^l
     * wide; in depth cells, plus one for the bilinear filter's neighbour. */
    double footprint = texels_per_pixel > 1.0 ? exp2(ceil(log2(texels_per_pixel)) + 1.0) : 2.0;
    int reach = 1 + (int)ceil(footprint * DEPTH_CELLS / c->views[k[0]].width);
    double tex[N * N][4][2];
    int cell[N * N][4][2]; /* tex's depth cells (quad_cell_covered) */
    double vert[N * N][3];
    float light[N * N][3]; /* per vertex, light_correction's factor, RGB */
    const size_t cells = DEPTH_CELLS * DEPTH_CELLS;
    double centre_along = v0->distance; /* the centre's depth in every view */
    double eye_along[4];                /* the eye's in each */
    for (int q = 0; q < units; q++)
        eye_along[q] = eye_depth(&views[q], e);
    OctahedralFrame frame; /* the set's turned map (its axis was checked when it was read) */
    viewset_octahedral_frame(c->m.axis, &frame);
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            double a = (2.0 * i / (N - 1) - 1.0) * half, bb = (1.0 - 2.0 * j / (N - 1)) * half;
            double *x = vert[j * N + i];
            for (int d = 0; d < 3; d++)
                x[d] = pos[d] + a * right[d] + bb * up[d];
            double ray[3] = {x[0] - e[0], x[1] - e[1], x[2] - e[2]};
            /* where the views put the ray's point, weighted as they are: continuous in the
             * viewer's direction, as the weights are */
            double seen[3] = {0.0, 0.0, 0.0};
            for (int q = 0; q < units; q++) {
                double u, t, point[3];
                reproject(&views[q], c->depth ? c->depth + (size_t)k[q] * cells : NULL, e, eye_along[q], x, ray,
                          centre_along, &u, &t, point);
                for (int d = 0; d < 3; d++)
                    seen[d] += w[q] * point[d];
                tex[j * N + i][q][0] = u;
                tex[j * N + i][q][1] = t;
                cell[j * N + i][q][0] = depth_cell_of(u);
                cell[j * N + i][q][1] = depth_cell_of(t);
            }
            float *f = light[j * N + i];
            f[0] = f[1] = f[2] = 1.0f;
            if (b->correcting)
                light_correction(c, &frame, pos, e, seen, k, w, tex[j * N + i], f);
        }
    for (int j = 0; j + 1 < N; j++)
        for (int i = 0; i + 1 < N; i++) {
            int corner[4] = {j * N + i, j * N + i + 1, (j + 1) * N + i + 1, (j + 1) * N + i};
            if (!quad_cell_covered(c, k, w, cell, corner, reach))
                continue; /* empty in every view blended: no fragment to shade */
            for (int m = 0; m < 4; m++) {
                int at = corner[m];
                OctVertex *o = &b->vertex[b->count++];
                for (int q = 0; q < units; q++) {
                    o->tex[q][0] = (float)tex[at][q][0];
                    o->tex[q][1] = (float)tex[at][q][1];
                }
                o->colour[0] = weight * light[at][0];
                o->colour[1] = weight * light[at][1];
                o->colour[2] = weight * light[at][2];
                o->colour[3] = weight;
                for (int d = 0; d < 3; d++)
                    o->position[d] = (float)vert[at][d];
            }
        }
}

/* Draws a prepared billboard: the four views in the combiners' chain, the weight (or the
 * light correction, which carries it) in the fifth stage. */
static void oct_submit(Scene *s, size_t ci, const OctBatch *b)
{
    const GLApi *gl = s->gl;
    const SceneCloudState *c = &s->clouds[ci];
    if (!b->visible)
        return;
    for (int q = 0; q < OCT_UNITS; q++) {
        setup_unit(gl, q, c->views[b->k[q]].textures[0], b->fraction[q]);
        gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, b->min_filter);
    }
    int weighted = b->weight < 1.0f;
    if (b->correcting)
        weight_unit(gl, OCT_UNITS, s->world->white, b->weight);
    else if (weighted)
        weight_unit(gl, OCT_UNITS, c->views[b->k[0]].textures[0], b->weight);
    gl->Begin(GL_QUADS);
    for (size_t v = 0; v < b->count; v++) {
        const OctVertex *o = &b->vertex[v];
        for (int q = 0; q < OCT_UNITS; q++)
            gl->MultiTexCoord2f(GL_TEXTURE0 + (GLenum)q, o->tex[q][0], o->tex[q][1]);
        if (b->correcting)
            gl->Color4f(o->colour[0], o->colour[1], o->colour[2], o->colour[3]);
        gl->Vertex3f(o->position[0], o->position[1], o->position[2]);
    }
    gl->End();
    disable_units(gl, OCT_UNITS + (weighted || b->correcting));
    gl->Color4f(1.0f, 1.0f, 1.0f, 1.0f);
}

/* The cloud's batch, made zeroed (BATCH_STALE) on first use; NULL when out of memory. */
static OctBatch *oct_batch(SceneCloudState *c)
{
    if (!c->batch)
        c->batch = calloc(1, sizeof *c->batch);
    return c->batch;
}

/* One octahedral billboard: as scene_draw prepared it, or prepared now. */
static void draw_cloud_octahedral(Scene *s, size_t ci, const float eye[3], float weight, double pixel_scale)
{
    SceneCloudState *c = &s->clouds[ci];
    if (!oct_batch(c))
        return; /* out of memory: the cloud is missing from this frame, tried again next */
    if (c->batch->ready != BATCH_READY)
        oct_prepare(s, ci, eye, weight, pixel_scale, c->batch);
    oct_submit(s, ci, c->batch);
    c->batch->ready = BATCH_STALE;
}

/* All octahedral billboards of the frame prepared (oct_prepare) on two threads, this one
 * and one made for the frame, each taking the next cloud from a shared counter: the
 * rasteriser's threads wait for the GL calls meanwhile. A thread that ends leaves no
 * waiting worker behind (an OpenMP team spins after its loop and took the rasteriser's
 * cores: a fifth slower with 20 clouds). */
typedef struct OctPrepareJob {
    Scene *s;
    const float *eye, *weight;
    double pixel_scale;
    size_t next; /* the next cloud to take (atomic) */
} OctPrepareJob;

static void *oct_prepare_job(void *arg)
{
    OctPrepareJob *job = arg;
    Scene *s = job->s;
    for (;;) {
        size_t i = __atomic_fetch_add(&job->next, 1, __ATOMIC_RELAXED);
        if (i >= s->cloud_count)
            return NULL;
        SceneCloudState *c = &s->clouds[i];
        if (c->batch && c->batch->ready == BATCH_WANTED) {
            oct_prepare(s, i, job->eye, job->weight[i], job->pixel_scale, c->batch);
            c->batch->ready = BATCH_READY;
        }
    }
}

static void oct_prepare_all(Scene *s, const float eye[3], const float *weight, double pixel_scale)
{
    size_t wanted = 0;
    for (size_t i = 0; i < s->cloud_count; i++) {
        SceneCloudState *c = &s->clouds[i];
        if (c->m.layout != VIEWSET_LAYOUT_OCTAHEDRAL || weight[i] < CLOUD_FADED_OUT)
            continue; /* drawn otherwise, or not at all (draw_cloud) */
        if (!oct_batch(c))
            continue; /* prepared when drawn, or missing there */
        c->batch->ready = BATCH_WANTED;
        wanted++;
    }
    OctPrepareJob job = {s, eye, weight, pixel_scale, 0};
    pthread_t thread;
    int helper = wanted >= 2 && pthread_create(&thread, NULL, oct_prepare_job, &job) == 0;
    oct_prepare_job(&job);
    if (helper)
        pthread_join(thread, NULL);
}

/* Cloud ci's billboard, drawn with opacity `weight` (1: as baked; inside.h). */
static void draw_cloud(Scene *s, size_t ci, const float eye[3], float weight, double pixel_scale)
{
    const GLApi *gl = s->gl;
    SceneCloudState *c = &s->clouds[ci];
    if (weight < CLOUD_FADED_OUT)
        return;
    if (c->m.layout == VIEWSET_LAYOUT_OCTAHEDRAL) {
        draw_cloud_octahedral(s, ci, eye, weight, pixel_scale);
        return;
    }
    int weighted = weight < 1.0f;
    int k0, k1, below;
    double w0, w1, vertical;
    scene_cloud_weights(s, ci, &k0, &k1, &w0, &w1, &vertical, &below);
    Picture *p0 = &c->views[k0], *p1 = &c->views[k1], *pv = below || !c->m.has_above ? &c->below : &c->above;
    const ViewPicture *side = &c->m.views[k0], *vert = below || !c->m.has_above ? &c->m.below : &c->m.above;
    double width = (1.0 - vertical) * side->width + vertical * vert->width;
    double height = (1.0 - vertical) * side->height + vertical * vert->height;
    /* the picture's centre sits where its offset puts the cloud's centre */
    double off_right = (1.0 - vertical) * side->offset[0] + vertical * vert->offset[0];
    double off_up = (1.0 - vertical) * side->offset[1] + vertical * vert->offset[1];
    double pos[3];
    scene_cloud_position(s, ci, pos);
    vec3 centre = {(float)pos[0], (float)pos[1], (float)pos[2]};
    vec3 e = {eye[0], eye[1], eye[2]}, dir, up = {0.0f, 1.0f, 0.0f}, right, image_up;
    glm_vec3_sub(centre, e, dir);
    glm_vec3_normalize(dir);
    glm_vec3_cross(dir, up, right);
    if (glm_vec3_norm(right) < 1e-4f) { /* straight below or above: SPEC §5's vertical rule */
        up[0] = 0.0f;
        up[1] = 0.0f;
        up[2] = dir[1] > 0.0f ? 1.0f : -1.0f;
        glm_vec3_cross(dir, up, right);
    }
    glm_vec3_normalize(right);
    glm_vec3_cross(right, dir, image_up);
    for (int a = 0; a < 3; a++)
        centre[a] -= (float)(off_right * right[a] + off_up * image_up[a]);
    float side_weight = (float)(w0 + w1 > 0.0 ? w1 / (w0 + w1) : 0.0);
    double azimuth = atan2((double)eye[0] - pos[0], (double)eye[2] - pos[2]);
    if (fabs((double)eye[0] - pos[0]) + fabs((double)eye[2] - pos[2]) == 0.0)
        azimuth = 0.0;
    float cos_az = (float)cos(azimuth), sin_az = (float)sin(azimuth);
    below = below || !c->m.has_above;
    int tiles_x = p0->tiles_x, tiles_y = p0->tiles_y;
    for (int ty = 0; ty < tiles_y; ty++)
        for (int tx = 0; tx < tiles_x; tx++) {
            int t = ty * tiles_x + tx;
            setup_unit(gl, 0, p0->textures[t], 1.0f);
            setup_unit(gl, 1, p1->textures[t], side_weight);
            setup_unit(gl, 2, pv->textures[t], (float)vertical);
            if (weighted)
                weight_unit(gl, 3, p0->textures[t], weight);
            /* the tile's corners, as fractions of the picture, and its texels without the
             * border (texture coordinates inset by the border's texel) */
            int tw = tile_extent(p0, tx, p0->width), th = tile_extent(p0, ty, p0->height);
            int border = tiles_x * tiles_y > 1;
            float u0 = (float)(tx * p0->tile_size) / (float)p0->width;
            float u1 = (float)(tx * p0->tile_size + tw) / (float)p0->width;
            float v0 = (float)(ty * p0->tile_size) / (float)p0->height;
            float v1 = (float)(ty * p0->tile_size + th) / (float)p0->height;
            float us[4] = {u0, u1, u1, u0}, vs[4] = {v0, v0, v1, v1};
            float s0 = (float)border / (float)(tw + 2 * border), s1 = (float)(tw + border) / (float)(tw + 2 * border);
            float r0 = (float)border / (float)(th + 2 * border), r1 = (float)(th + border) / (float)(th + 2 * border);
            float cs[4] = {s0, s1, s1, s0}, ct[4] = {r0, r0, r1, r1};
            gl->Begin(GL_QUADS);
            for (int k = 0; k < 4; k++) {
                float a = (float)((us[k] - 0.5) * width), b = (float)((0.5 - vs[k]) * height);
                for (int unit = 0; unit < 2; unit++)
                    gl->MultiTexCoord2f(GL_TEXTURE0 + (GLenum)unit, cs[k], ct[k]);
                if (pv->tiles_x * pv->tiles_y == 1) {
                    /* The picture from below (above) keeps its place on the sky: the quad turns
                     * with the viewer's azimuth, its texture turns back. The quad's axes are
                     * the picture's +x and +z (−z) turned by the azimuth (see the camera's
                     * vertical rule), so no jump when the viewer passes under the cloud. */
                    float x = a * cos_az + (below ? b : -b) * sin_az;
                    float z = -a * sin_az + (below ? b : -b) * cos_az;
                    gl->MultiTexCoord2f(GL_TEXTURE2, 0.5f + x / (float)vert->width,
                                        below ? 0.5f - z / (float)vert->height : 0.5f + z / (float)vert->height);
                } else {
                    gl->MultiTexCoord2f(GL_TEXTURE2, cs[k], ct[k]); /* tiled: drawn as the side views */
                }
                gl->Vertex3f(centre[0] + a * right[0] + b * image_up[0], centre[1] + a * right[1] + b * image_up[1],
                             centre[2] + a * right[2] + b * image_up[2]);
            }
            gl->End();
        }
    disable_units(gl, 3 + weighted);
    gl->Color4f(1.0f, 1.0f, 1.0f, 1.0f);
}

/* The sky box: its four walls and its lid, each cut into SKY_CELLS² quads whose corners take
 * the gradient by their elevation seen from the eye (horizon at 0°, zenith at 90°), so the
 * gradient runs smoothly over the box's edges. Below the horizon the terrain covers it. */
enum { SKY_CELLS = 8 };

static void sky_vertex(const GLApi *gl, const FogState *fog, const float eye[3], float x, float y, float z)
{
    float dx = x - eye[0], dy = y - eye[1], dz = z - eye[2];
    float elevation = atan2f(dy, sqrtf(dx * dx + dz * dz));
    float t = elevation <= 0.0f ? 0.0f : elevation / (float)(0.5 * CLOUD_PI);
    gl->TexCoord2f(0.5f, t > 1.0f ? 1.0f : t);
    if (fog->active)
        gl->FogCoordf(fog_tau(fog, dx, dy, dz));
    gl->Vertex3f(x, y, z);
}

static void draw_sky(Scene *s, const FogState *fog, const float eye[3], float size)
{
    const GLApi *gl = s->gl;
    if (fog->active)
        fog_begin(s, fog);
    gl->ActiveTexture(GL_TEXTURE0);
    gl->Enable(GL_TEXTURE_2D);
    gl->BindTexture(GL_TEXTURE_2D, s->sky_texture);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    /* each face: a corner and two edge vectors */
    const float faces[5][9] = {
        {-1, -1, -1, 2, 0, 0, 0, 2, 0}, {1, -1, -1, 0, 0, 2, 0, 2, 0}, {1, -1, 1, -2, 0, 0, 0, 2, 0},
        {-1, -1, 1, 0, 0, -2, 0, 2, 0}, {-1, 1, -1, 2, 0, 0, 0, 0, 2}};
    gl->Begin(GL_QUADS);
    for (int f = 0; f < 5; f++) {
        const float *c = faces[f];
        for (int b = 0; b < SKY_CELLS; b++)
            for (int a = 0; a < SKY_CELLS; a++) {
                static const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                for (int k = 0; k < 4; k++) {
                    float u = (float)(a + corner[k][0]) / SKY_CELLS, v = (float)(b + corner[k][1]) / SKY_CELLS;
                    sky_vertex(gl, fog, eye, eye[0] + size * (c[0] + u * c[3] + v * c[6]),
                               eye[1] + size * (c[1] + u * c[4] + v * c[7]),
                               eye[2] + size * (c[2] + u * c[5] + v * c[8]));
                }
            }
    }
    gl->End();
    gl->Disable(GL_TEXTURE_2D);
    if (fog->active)
        fog_end(s);
}

static void upload_shadow(Scene *s)
{
    const GLApi *gl = s->gl;
    combine_shadows(s);
    gl->BindTexture(GL_TEXTURE_2D, s->shadow_texture);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl->TexImage2D(GL_TEXTURE_2D, 0, s->world ? GL_LUMINANCE16 : GL_LUMINANCE, s->shadow_size, s->shadow_size, 0,
                   GL_LUMINANCE, GL_FLOAT, s->shadow);
    s->shadow_dirty = 0;
}

/* The shadow texture on unit 0, modulating, its coordinates x and z over the whole
 * terrain (both looks draw the terrain this way). */
static void bind_shadow_texture(Scene *s, float extent)
{
    const GLApi *gl = s->gl;
    gl->ActiveTexture(GL_TEXTURE0);
    gl->Enable(GL_TEXTURE_2D);
    gl->BindTexture(GL_TEXTURE_2D, s->shadow_texture);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    float plane_s[4] = {1.0f / extent, 0.0f, 0.0f, 0.0f}, plane_t[4] = {0.0f, 0.0f, 1.0f / extent, 0.0f};
    gl->TexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    gl->TexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
    gl->TexGenfv(GL_S, GL_OBJECT_PLANE, plane_s);
    gl->TexGenfv(GL_T, GL_OBJECT_PLANE, plane_t);
    gl->Enable(GL_TEXTURE_GEN_S);
    gl->Enable(GL_TEXTURE_GEN_T);
}

static void draw_terrain(Scene *s, const FogState *fog, const float sun[3], mat4 clip, const float eye[3])
{
    const GLApi *gl = s->gl;
    float extent = terrain_extent(&s->terrain);
    if (s->shadow_dirty)
        upload_shadow(s);
    float light_position[4] = {-sun[0], -sun[1], -sun[2], 0.0f};
    float diffuse[4] = {0.85f, 0.85f, 0.8f, 1.0f}, ambient[4] = {0.35f, 0.37f, 0.42f, 1.0f};
    float ground[4] = {0.42f, 0.55f, 0.3f, 1.0f}, none[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    gl->Enable(GL_LIGHTING);
    gl->Enable(GL_LIGHT0);
    gl->Lightfv(GL_LIGHT0, GL_POSITION, light_position);
    gl->Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    gl->Lightfv(GL_LIGHT0, GL_AMBIENT, none);
    gl->LightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    gl->Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, ground);
    gl->ShadeModel(GL_SMOOTH);
    /* the shadow texture over x and z of the whole terrain */
    bind_shadow_texture(s, extent);
    gl->EnableClientState(GL_VERTEX_ARRAY);
    gl->EnableClientState(GL_NORMAL_ARRAY);
    gl->VertexPointer(3, GL_FLOAT, 0, s->terrain.position);
    gl->NormalPointer(GL_FLOAT, 0, s->terrain.normal);
    if (fog->active)
        fog_terrain_begin(s, fog);
    draw_terrain_blocks(s, clip, eye);
    if (fog->active)
        fog_terrain_end(s);
    gl->DisableClientState(GL_NORMAL_ARRAY);
    gl->DisableClientState(GL_VERTEX_ARRAY);
    gl->Disable(GL_TEXTURE_GEN_S);
    gl->Disable(GL_TEXTURE_GEN_T);
    gl->Disable(GL_TEXTURE_2D);
    gl->Disable(GL_LIGHTING);
}

/* One world's sky: a box around the eye, each face with its cube map face's 2D texture at
 * the coordinates the cube map takes in the direction of each corner from the eye (linear
 * on a plane face, interpolated with perspective: so each pixel is looked up in its own
 * direction). */
static void draw_world_sky(Scene *s, const FogState *fog, const float eye[3], float size)
{
    const GLApi *gl = s->gl;
    gl->ActiveTexture(GL_TEXTURE0);
    gl->Enable(GL_TEXTURE_2D);
    gl->TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    /* each box face: its corner, its two edges, and the cube map face it lies in */
    static const float faces[6][9] = {
        {-1, -1, -1, 2, 0, 0, 0, 2, 0}, {1, -1, -1, 0, 0, 2, 0, 2, 0}, {1, -1, 1, -2, 0, 0, 0, 2, 0},
        {-1, -1, 1, 0, 0, -2, 0, 2, 0}, {-1, 1, -1, 2, 0, 0, 0, 0, 2}, {-1, -1, -1, 0, 0, 2, 2, 0, 0}};
    static const int cube_face[6] = {5, 0, 4, 1, 2, 3}; /* −z, +x, +z, −x, +y, −y */
    static const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    /* in fog, each face in cells whose corners carry the fog's optical depth */
    int cells = fog->active ? FOG_SKY_CELLS : 1;
    if (fog->active)
        fog_begin(s, fog);
    for (int f = 0; f < 6; f++) {
        const float *c = faces[f];
        gl->BindTexture(GL_TEXTURE_2D, s->world->sky_face[cube_face[f]]);
        gl->Begin(GL_QUADS);
        for (int b = 0; b < cells; b++)
            for (int a = 0; a < cells; a++)
                for (int k = 0; k < 4; k++) {
                    float u = (float)(a + corner[k][0]) / (float)cells, v = (float)(b + corner[k][1]) / (float)cells;
                    float dx = c[0] + u * c[3] + v * c[6], dy = c[1] + u * c[4] + v * c[7],
                          dz = c[2] + u * c[5] + v * c[8];
                    double dir[3] = {dx, dy, dz}, ts, tt;
                    world_cube_coords(cube_face[f], dir, &ts, &tt);
                    gl->TexCoord2f((float)ts, (float)tt);
                    if (fog->active)
                        gl->FogCoordf(fog_tau(fog, dx, dy, dz));
                    gl->Vertex3f(eye[0] + size * dx, eye[1] + size * dy, eye[2] + size * dz);
                }
        gl->End();
    }
    if (fog->active)
        fog_end(s);
    gl->Disable(GL_TEXTURE_2D);
}

/* One world's terrain: (sun part)·T + (sky part), flat per triangle, T the shadow texture. */
static void draw_world_terrain(Scene *s, const FogState *fog, mat4 clip, const float eye[3])
{
    const GLApi *gl = s->gl;
    float extent = terrain_extent(&s->terrain);
    if (s->shadow_dirty)
        upload_shadow(s);
    gl->Disable(GL_LIGHTING);
    gl->ShadeModel(GL_FLAT); /* primary and secondary colour both the provoking vertex's */
    bind_shadow_texture(s, extent);
    gl->Enable(GL_COLOR_SUM);
    gl->EnableClientState(GL_VERTEX_ARRAY);
    gl->EnableClientState(GL_COLOR_ARRAY);
    gl->EnableClientState(GL_SECONDARY_COLOR_ARRAY);
    gl->VertexPointer(3, GL_FLOAT, 0, s->world->terrain_position);
    gl->ColorPointer(3, GL_FLOAT, 0, s->world->terrain_sun);
    gl->SecondaryColorPointer(3, GL_FLOAT, 0, s->world->terrain_sky);
    if (fog->active)
        fog_terrain_begin(s, fog);
    draw_terrain_blocks(s, clip, eye);
    if (fog->active)
        fog_terrain_end(s);
    gl->DisableClientState(GL_SECONDARY_COLOR_ARRAY);
    gl->DisableClientState(GL_COLOR_ARRAY);
    gl->DisableClientState(GL_VERTEX_ARRAY);
    gl->Disable(GL_COLOR_SUM);
    gl->Disable(GL_TEXTURE_GEN_S);
    gl->Disable(GL_TEXTURE_GEN_T);
    gl->Disable(GL_TEXTURE_2D);
    gl->ShadeModel(GL_SMOOTH);
    gl->Color4f(1.0f, 1.0f, 1.0f, 1.0f);
}

void scene_draw(Scene *s, int width, int height)
{
    if (s->world && !world_begin(s, width, height))
        return; /* no linear frame (out of memory): nothing drawn */
    const GLApi *gl = s->gl;
    float eye[3];
    scene_eye(s, eye);
    FogState fog;
    fog_compute(s, &fog);
    float extent = terrain_extent(&s->terrain);
    float far = 4.0f * extent + 4000.0f;
    mat4 projection, view;
    glm_perspective(glm_rad(60.0f), (float)width / (float)height, 1.0f, far, projection);
    double h = s->viewer.heading_deg * CLOUD_PI / 180.0, p = s->viewer.pitch_deg * CLOUD_PI / 180.0;
    vec3 e = {eye[0], eye[1], eye[2]};
    vec3 target = {eye[0] + (float)(sin(h) * cos(p)), eye[1] + (float)sin(p), eye[2] + (float)(cos(h) * cos(p))};
    vec3 up = {0.0f, 1.0f, 0.0f};
    glm_lookat(e, target, up, view);
    mat4 clip;
    glm_mat4_mul(projection, view, clip);

    gl->Viewport(0, 0, width, height);
    if (s->world) {
        /* Every pixel is the terrain's or the sky box's (drawn where the depth is still
         * the cleared far plane): clearing the colour too would be a pass for nothing. */
        gl->Clear(GL_DEPTH_BUFFER_BIT);
    } else {
        gl->ClearColor((float)s->desc.sky_horizon[0], (float)s->desc.sky_horizon[1], (float)s->desc.sky_horizon[2],
                       1.0f);
        gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    gl->MatrixMode(GL_PROJECTION);
    gl->LoadMatrixf((const GLfloat *)projection);
    gl->MatrixMode(GL_MODELVIEW);
    gl->LoadMatrixf((const GLfloat *)view);

    gl->Disable(GL_BLEND);
    float sun[3] = {(float)s->desc.light_vector[0], (float)s->desc.light_vector[1], (float)s->desc.light_vector[2]};
    float len = sqrtf(sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]);
    for (int a = 0; a < 3; a++)
        sun[a] /= len;
    if (s->world) {
        /* The terrain first, then the sky at the far plane where no terrain is: the
         * rasteriser's early depth test then skips the sky's texture lookups behind the
         * hills (one world's sky is a float cube map, the costliest pixels of a frame). */
        gl->Enable(GL_DEPTH_TEST);
        draw_world_terrain(s, &fog, clip, eye);
        gl->DepthFunc(GL_LEQUAL);
        gl->DepthRange(1.0, 1.0);
        gl->DepthMask(GL_FALSE);
        draw_world_sky(s, &fog, eye, 0.4f * far);
        gl->DepthMask(GL_TRUE);
        gl->DepthRange(0.0, 1.0);
        gl->DepthFunc(GL_LESS);
    } else {
        gl->Disable(GL_DEPTH_TEST);
        draw_sky(s, &fog, eye, 0.4f * far);
        gl->Enable(GL_DEPTH_TEST);
        draw_terrain(s, &fog, sun, clip, eye);
    }

    /* clouds back to front, over what is drawn, without writing depth */
    CloudOrder order[SCENE_MAX_CLOUDS];
    for (size_t i = 0; i < s->cloud_count; i++) {
        double pos[3];
        scene_cloud_position(s, i, pos);
        double dx = pos[0] - eye[0], dy = pos[1] - eye[1], dz = pos[2] - eye[2];
        order[i].index = i;
        order[i].distance = dx * dx + dy * dy + dz * dz;
    }
    qsort(order, s->cloud_count, sizeof order[0], farther_first);
    gl->Enable(GL_BLEND);
    gl->BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA); /* premultiplied pictures */
    /* A fragment of alpha 0 is a texel of empty sky in every view blended (premultiplied:
     * its colour is 0 too), which blending would leave as it is: the alpha test drops it
     * before the blend reads and writes the frame. Byte-identical frames, and a fifth
     * less time with 20 clouds, whose quads are mostly empty sky. */
    gl->Enable(GL_ALPHA_TEST);
    gl->AlphaFunc(GL_GREATER, 0.0f);
    gl->DepthMask(GL_FALSE);
    int layer_rows = s->world ? world_layer_begin(s) : 0;
    /* pixels per unit of tangent, in what the clouds are drawn into */
    double pixel_scale = 0.5 * (layer_rows > 0 ? layer_rows : height) / tan(30.0 * CLOUD_PI / 180.0);
    oct_prepare_all(s, eye, fog.weight, pixel_scale);
    for (size_t i = 0; i < s->cloud_count; i++)
        draw_cloud(s, order[i].index, eye, fog.weight[order[i].index], pixel_scale);
    gl->DepthMask(GL_TRUE);
    gl->Disable(GL_ALPHA_TEST);
    gl->Disable(GL_BLEND);
    if (s->world)
        world_end(s);
}
