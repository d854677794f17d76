/* world.c — the light of one physical world, without GL (see world.h). */
#include "world.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cloud_math.h"
#include "image.h"

void world_to_sun(const SceneDesc *desc, double to_sun[3])
{
    const double *l = desc->light_vector;
    double m = fmax(fabs(l[0]), fmax(fabs(l[1]), fabs(l[2]))); /* never 0: y < 0 */
    double x = l[0] / m, y = l[1] / m, z = l[2] / m, len = sqrt(x * x + y * y + z * z);
    to_sun[0] = -x / len;
    to_sun[1] = -y / len;
    to_sun[2] = -z / len;
}

void world_sky(const SceneDesc *desc, SkyDome *sky)
{
    double to_sun[3];
    world_to_sun(desc, to_sun);
    SkyDomeKind kind = desc->sky_kind == SCENE_SKY_PREETHAM  ? SKY_DOME_PREETHAM
                       : desc->sky_kind == SCENE_SKY_UNIFORM ? SKY_DOME_UNIFORM
                                                             : SKY_DOME_NONE;
    sky_dome_init(sky, kind, desc->sky_radiance, desc->sky_below, desc->sky_turbidity, desc->sky_scale, to_sun);
}

/* sky_dome_irradiance's midpoint rule, with the sky's radiance in each cell evaluated once
 * for every normal of the table. */
void world_irradiance_table(const SkyDome *sky, IrradianceTable *table)
{
    enum { RINGS = WORLD_IRRADIANCE_RINGS, SECTORS = 4 * WORLD_IRRADIANCE_RINGS, CELLS = RINGS * SECTORS };
    static const double cell = (1.0 / RINGS) * (2.0 * CLOUD_PI / SECTORS);
    double *dir = malloc(CELLS * 3 * sizeof *dir), *radiance = malloc(CELLS * 3 * sizeof *radiance);
    if (!dir || !radiance) { /* 440 KB; without it, each normal on its own */
        free(dir);
        free(radiance);
        for (int i = 0; i < WORLD_TABLE_ZENITH; i++)
            for (int k = 0; k < WORLD_TABLE_AZIMUTH; k++) {
                double theta = 0.5 * CLOUD_PI * i / (WORLD_TABLE_ZENITH - 1), phi = 2.0 * CLOUD_PI * k / WORLD_TABLE_AZIMUTH;
                double n[3] = {sin(theta) * sin(phi), cos(theta), sin(theta) * cos(phi)}, rgb[3];
                sky_dome_irradiance(sky, n, RINGS, rgb);
                for (int c = 0; c < 3; c++)
                    table->rgb[i][k][c] = (float)rgb[c];
            }
        return;
    }
    for (int i = 0; i < RINGS; i++) {
        double c = (i + 0.5) / RINGS, sn = sqrt(fmax(0.0, 1.0 - c * c));
        for (int k = 0; k < SECTORS; k++) {
            double phi = 2.0 * CLOUD_PI * (k + 0.5) / SECTORS, *d = dir + 3 * (i * SECTORS + k);
            d[0] = sn * cos(phi);
            d[1] = c;
            d[2] = sn * sin(phi);
            sky_dome_radiance(sky, d, radiance + 3 * (i * SECTORS + k));
        }
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < WORLD_TABLE_ZENITH; i++) {
        double theta = 0.5 * CLOUD_PI * i / (WORLD_TABLE_ZENITH - 1);
        for (int k = 0; k < WORLD_TABLE_AZIMUTH; k++) {
            double phi = 2.0 * CLOUD_PI * k / WORLD_TABLE_AZIMUTH;
            double n[3] = {sin(theta) * sin(phi), cos(theta), sin(theta) * cos(phi)}, sum[3] = {0.0, 0.0, 0.0};
            for (int q = 0; q < CELLS; q++) {
                const double *d = dir + 3 * q;
                double cosine = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
                if (cosine <= 0.0)
                    continue;
                for (int c = 0; c < 3; c++)
                    sum[c] += radiance[3 * q + c] * cosine;
            }
            for (int c = 0; c < 3; c++)
                table->rgb[i][k][c] = (float)(sum[c] * cell);
        }
    }
    free(dir);
    free(radiance);
}

void world_irradiance(const IrradianceTable *table, const float n[3], float rgb[3])
{
    double y = n[1] > 1.0f ? 1.0 : (n[1] < 0.0f ? 0.0 : (double)n[1]);
    double u = acos(y) / (0.5 * CLOUD_PI) * (WORLD_TABLE_ZENITH - 1);
    double phi = atan2((double)n[0], (double)n[2]);
    double v = (phi < 0.0 ? phi + 2.0 * CLOUD_PI : phi) / (2.0 * CLOUD_PI) * WORLD_TABLE_AZIMUTH;
    int i = (int)floor(u), k = (int)floor(v);
    i = i < 0 ? 0 : (i > WORLD_TABLE_ZENITH - 2 ? WORLD_TABLE_ZENITH - 2 : i);
    double fu = u - i, fv = v - k;
    fu = fu < 0.0 ? 0.0 : (fu > 1.0 ? 1.0 : fu);
    k = ((k % WORLD_TABLE_AZIMUTH) + WORLD_TABLE_AZIMUTH) % WORLD_TABLE_AZIMUTH;
    int k1 = (k + 1) % WORLD_TABLE_AZIMUTH;
    for (int c = 0; c < 3; c++)
        rgb[c] = (float)((1.0 - fu) * ((1.0 - fv) * table->rgb[i][k][c] + fv * table->rgb[i][k1][c]) +
                         fu * ((1.0 - fv) * table->rgb[i + 1][k][c] + fv * table->rgb[i + 1][k1][c]));
}

/* A/π·E_sun·max(0, n·s) and A/π·E_sky(n) for one normal. */
static void lambert(const SceneDesc *desc, const IrradianceTable *t, const double to_sun[3], const float *n,
                    float *sun, float *sky_part)
{
    double cosine = n[0] * to_sun[0] + n[1] * to_sun[1] + n[2] * to_sun[2];
    float e[3];
    world_irradiance(t, n, e);
    for (int c = 0; c < 3; c++) {
        double a = desc->ground_albedo[c] / CLOUD_PI;
        sun[c] = (float)(a * desc->sun_colour[c] * (cosine > 0.0 ? cosine : 0.0));
        sky_part[c] = (float)(a * e[c]);
    }
}

/* The vertex that carries face f's light (world.h): f = 2·(j·(size − 1) + i) + second, the
 * point (i, j), or for a cell's second triangle the second copy of (i + 1, j + 1). */
static size_t face_vertex(size_t f, int size)
{
    size_t cells = (size_t)size - 1, i = f / 2 % cells, j = f / 2 / cells;
    return f % 2 == 0 ? j * (size_t)size + i : (size_t)size * (size_t)size + (j + 1) * (size_t)size + i + 1;
}

const float world_sun_sample[WORLD_SUN_SAMPLES][2] = {
    /* the six upright small triangles' centroids, then the three upside-down ones' */
    {1.0f / 9, 1.0f / 9}, {4.0f / 9, 1.0f / 9}, {7.0f / 9, 1.0f / 9}, {1.0f / 9, 4.0f / 9}, {4.0f / 9, 4.0f / 9},
    {1.0f / 9, 7.0f / 9}, {2.0f / 9, 2.0f / 9}, {5.0f / 9, 2.0f / 9}, {2.0f / 9, 5.0f / 9}};

/* Möller–Trumbore: whether the ray o + t·d, t > 0, meets the triangle a b c. */
static int ray_meets(const float o[3], const double d[3], const float *a, const float *b, const float *c)
{
    double e1[3], e2[3], s[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = (double)b[k] - a[k];
        e2[k] = (double)c[k] - a[k];
        s[k] = (double)o[k] - a[k];
    }
    double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (fabs(det) < 1e-12)
        return 0;
    double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]};
    double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    double t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    return u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0;
}

/* Whether the ray from p towards the sun s (rising, not vertical) leaves the terrain without
 * meeting it: the grid's cells it passes over, walked in order (Amanatides & Woo), each
 * cell's two triangles tested exactly, until it is off the grid or above the highest
 * point. */
static int sunlit_from(const Terrain *t, const float p[3], const double s[3], float top)
{
    const int size = t->size, cells = size - 1;
    const double h = t->spacing;
    int i = (int)floor(p[0] / h), j = (int)floor(p[2] / h);
    i = i < 0 ? 0 : i >= cells ? cells - 1 : i;
    j = j < 0 ? 0 : j >= cells ? cells - 1 : j;
    int di = s[0] > 0.0 ? 1 : -1, dj = s[2] > 0.0 ? 1 : -1;
    double next_x = s[0] != 0.0 ? ((i + (di > 0)) * h - p[0]) / s[0] : HUGE_VAL;
    double next_z = s[2] != 0.0 ? ((j + (dj > 0)) * h - p[2]) / s[2] : HUGE_VAL;
    double step_x = s[0] != 0.0 ? h / fabs(s[0]) : HUGE_VAL, step_z = s[2] != 0.0 ? h / fabs(s[2]) : HUGE_VAL;
    for (;;) {
        const float *a = t->position + 3 * ((size_t)j * (size_t)size + (size_t)i);
        const float *b = a + 3, *c = a + 3 * size, *d = c + 3;
        if (ray_meets(p, s, a, b, c) || ray_meets(p, s, d, c, b))
            return 0;
        double leave = fmin(next_x, next_z); /* where the ray leaves this cell */
        if (p[1] + leave * s[1] > top)
            return 1;
        if (next_x < next_z) {
            i += di;
            next_x += step_x;
        } else {
            j += dj;
            next_z += step_z;
        }
        if (i < 0 || i >= cells || j < 0 || j >= cells)
            return 1;
    }
}

void world_terrain_sunlit(const Terrain *terrain, const float *normals, const double to_sun[3], float *share)
{
    const int size = terrain->size, cells = size - 1;
    const size_t faces = 2 * (size_t)cells * (size_t)cells, points = (size_t)size * (size_t)size;
    if (!(to_sun[1] > 0.0) || (to_sun[0] == 0.0 && to_sun[2] == 0.0)) {
        /* at or below the horizon nothing is lit; straight overhead nothing of a height
         * field is above a face */
        for (size_t f = 0; f < faces; f++)
            share[f] = to_sun[1] > 0.0 ? 1.0f : 0.0f;
        return;
    }
    const float *pos = terrain->position;
    float top = -FLT_MAX;
    for (size_t k = 0; k < points; k++)
        top = pos[3 * k + 1] > top ? pos[3 * k + 1] : top;
    const float lift = 0.01f * terrain->spacing;
    for (size_t f = 0; f < faces; f++) {
        size_t cell = f / 2, i = cell % (size_t)cells, j = cell / (size_t)cells;
        size_t a = j * (size_t)size + i, b = a + 1, c = a + (size_t)size, d = c + 1;
        const float *p0 = pos + 3 * (f % 2 == 0 ? a : d), *p1 = pos + 3 * (f % 2 == 0 ? b : c),
                    *p2 = pos + 3 * (f % 2 == 0 ? c : b), *n = normals + 3 * f;
        int lit = 0;
        for (int k = 0; k < WORLD_SUN_SAMPLES; k++) {
            float u = world_sun_sample[k][0], v = world_sun_sample[k][1], p[3];
            for (int q = 0; q < 3; q++)
                p[q] = p0[q] + u * (p1[q] - p0[q]) + v * (p2[q] - p0[q]) + lift * n[q];
            lit += sunlit_from(terrain, p, to_sun, top);
        }
        share[f] = (float)lit / WORLD_SUN_SAMPLES;
    }
}

int world_terrain_light(const SceneDesc *desc, const SkyDome *sky, const Terrain *terrain, float *sun,
                        float *sky_part)
{
    const int size = terrain->size, cells = size - 1;
    const size_t points = (size_t)size * (size_t)size, faces = 2 * (size_t)cells * (size_t)cells;
    float *normal = malloc(3 * faces * sizeof *normal), *sunlit = malloc(faces * sizeof *sunlit);
    if (!normal || !sunlit) {
        free(normal);
        free(sunlit);
        return -1;
    }
    terrain_face_normals(terrain, normal);
    IrradianceTable local; /* 29 KB */
    IrradianceTable *t = &local;
    world_irradiance_table(sky, t);
    double to_sun[3];
    world_to_sun(desc, to_sun);
    world_terrain_sunlit(terrain, normal, to_sun, sunlit);
    memset(sun, 0, 6 * points * sizeof *sun);
    memset(sky_part, 0, 6 * points * sizeof *sky_part);
    /* The ground's own light: a face tilted by θ sees the ground below the horizon over
     * (1 − cos θ)/2 of its irradiance's cosine-weighted hemisphere, and there the terrain
     * is, on average, as bright as the terrain: L̄ = mean over the faces of their light,
     * which includes this term again (L̄ = L̄₀ / (1 − A·mean (1 − n_y)/2), every bounce). */
    double mean[3] = {0.0, 0.0, 0.0}, tilt = 0.0;
    for (size_t f = 0; f < faces; f++) {
        size_t v = face_vertex(f, size);
        lambert(desc, t, to_sun, normal + 3 * f, sun + 3 * v, sky_part + 3 * v);
        for (int c = 0; c < 3; c++)
            sun[3 * v + (size_t)c] *= sunlit[f]; /* the terrain's own shadow */
        for (int c = 0; c < 3; c++)
            mean[c] += (double)sun[3 * v + (size_t)c] + (double)sky_part[3 * v + (size_t)c];
        tilt += 0.5 * (1.0 - (double)normal[3 * f + 1]);
    }
    tilt /= (double)faces;
    for (int c = 0; c < 3; c++)
        mean[c] = mean[c] / (double)faces / (1.0 - desc->ground_albedo[c] * tilt);
    for (size_t f = 0; f < faces; f++)
        for (int c = 0; c < 3; c++)
            sky_part[3 * face_vertex(f, size) + (size_t)c] +=
                (float)(desc->ground_albedo[c] * mean[c] * 0.5 * (1.0 - normal[3 * f + 1]));
    free(normal);
    free(sunlit);
    return 0;
}

void world_cube_coords(int face, const double dir[3], double *s, double *t)
{
    double sc, tc, ma;
    switch (face) { /* the OpenGL specification's table of cube map faces */
    case 0: sc = -dir[2], tc = -dir[1], ma = dir[0]; break;  /* +x */
    case 1: sc = dir[2], tc = -dir[1], ma = -dir[0]; break;  /* −x */
    case 2: sc = dir[0], tc = dir[2], ma = dir[1]; break;    /* +y */
    case 3: sc = dir[0], tc = -dir[2], ma = -dir[1]; break;  /* −y */
    case 4: sc = dir[0], tc = -dir[1], ma = dir[2]; break;   /* +z */
    default: sc = -dir[0], tc = -dir[1], ma = -dir[2]; break; /* −z */
    }
    *s = 0.5 * (sc / ma + 1.0);
    *t = 0.5 * (tc / ma + 1.0);
}

void world_cube_direction(int face, double s, double t, double dir[3])
{
    double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
    switch (face) {
    case 0: dir[0] = 1.0; dir[1] = -tc; dir[2] = -sc; break;  /* +x */
    case 1: dir[0] = -1.0; dir[1] = -tc; dir[2] = sc; break;  /* −x */
    case 2: dir[0] = sc; dir[1] = 1.0; dir[2] = tc; break;    /* +y */
    case 3: dir[0] = sc; dir[1] = -1.0; dir[2] = -tc; break;  /* −y */
    case 4: dir[0] = sc; dir[1] = -tc; dir[2] = 1.0; break;   /* +z */
    default: dir[0] = -sc; dir[1] = -tc; dir[2] = -1.0; break; /* −z */
    }
    double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    for (int a = 0; a < 3; a++)
        dir[a] /= len;
}

void world_sky_cube(const SkyDome *sky, int face_size, float *rgb)
{
    size_t face_texels = (size_t)face_size * (size_t)face_size;
#pragma omp parallel for schedule(static)
    for (int row = 0; row < 6 * face_size; row++) {
        int face = row / face_size, j = row % face_size;
        for (int i = 0; i < face_size; i++) {
            double d[3], l[3];
            world_cube_direction(face, (i + 0.5) / face_size, (j + 0.5) / face_size, d);
            sky_dome_radiance(sky, d, l);
            float *px = rgb + 3 * ((size_t)face * face_texels + (size_t)j * (size_t)face_size + (size_t)i);
            for (int c = 0; c < 3; c++)
                px[c] = (float)l[c];
        }
    }
}

void world_tone_table(double exposure_ev, ToneTable *table)
{
    /* The octaves that matter: x = π·L·2^EV from about 2^-19 (code 0) to 2^6 (code 255). */
    int ev = (int)floor(exposure_ev);
    table->low_exponent = 127 - 21 - ev;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < WORLD_TONE_TABLE; i++) {
        /* the middle of the bin: the leading bits of i, then a 1 and zeros */
        uint32_t bits = ((uint32_t)(i + (table->low_exponent << WORLD_TONE_MANTISSA_BITS))
                         << (23 - WORLD_TONE_MANTISSA_BITS)) |
                        (1u << (22 - WORLD_TONE_MANTISSA_BITS));
        float v;
        memcpy(&v, &bits, sizeof v);
        table->code[i] = image_tonemap_byte((double)v, exposure_ev);
    }
#pragma omp parallel for schedule(static)
    for (int h = 0; h < 1 << 16; h++)
    {
        table->half_value[h] = world_half_to_float((uint16_t)h);
        table->half_code[h] = image_tonemap_byte((double)table->half_value[h], exposure_ev);
    }
}

float world_half_to_float(uint16_t half)
{
    int sign = half >> 15, exponent = (half >> 10) & 0x1f, mantissa = half & 0x3ff;
    float v;
    if (exponent == 0)
        v = ldexpf((float)mantissa, -24); /* subnormal */
    else if (exponent == 31)
        v = mantissa ? NAN : INFINITY;
    else
        v = ldexpf((float)(mantissa | 0x400), exponent - 25);
    return sign ? -v : v;
}

typedef struct ToneJob {
    const ToneTable *table;
    const uint16_t *rgba;
    size_t pixels;
    unsigned char *out;
} ToneJob;

/* count RGBA half-float pixels from in, tone-mapped into RGBA bytes at o (alpha 255) */
static void tonemap_half_run(const unsigned char *code, const uint16_t *in, unsigned char *o, size_t count)
{
    for (size_t x = 0; x < count; x++, in += 4, o += 4) {
        o[0] = code[in[0]];
        o[1] = code[in[1]];
        o[2] = code[in[2]];
        o[3] = 255;
    }
}

static void *tonemap_half_job(void *arg)
{
    const ToneJob *job = arg;
    tonemap_half_run(job->table->half_code, job->rgba, job->out, job->pixels);
    return NULL;
}

void world_tonemap_half(const ToneTable *t, const uint16_t *rgba, size_t pixels, unsigned char *out)
{
    /* The second half on a thread of its own, made for this frame (tens of µs against
     * the ~1.5 ms of a 1280 × 720 frame's table loads): the GL driver's threads are idle
     * by now, and a thread that ends leaves no waiting worker behind to take their cores
     * in the next frame, as OpenMP's would. */
    size_t first = pixels / 2;
    ToneJob head = {t, rgba, first, out}, tail = {t, rgba + 4 * first, pixels - first, out + 4 * first};
    pthread_t thread;
    if (pixels < WORLD_TONE_THREAD_PIXELS || pthread_create(&thread, NULL, tonemap_half_job, &tail) != 0) {
        head.pixels = pixels; /* small, or no thread to be had: all here */
        tonemap_half_job(&head);
        return;
    }
    tonemap_half_job(&head);
    pthread_join(thread, NULL);
}

typedef struct CompositeJob {
    const ToneTable *table;
    const uint16_t *frame;
    int width, height, first_row, row_step; /* rows first_row, + row_step, ... */
    const float *layer;
    int layer_width, layer_height;
    const int *column;   /* per pixel column: its left texel column (the right one is + 1, clamped) */
    const float *across; /* and the right one's weight */
    const int *span;     /* per layer row: the first and last column of alpha > 0 (first > last: none) */
    const int *first_x;  /* per layer column c: the first pixel column whose texels reach c */
    const int *last_x;   /* and the last one */
    unsigned char *out;
} CompositeJob;

/* Where the centre of pixel i of n falls between the texels of a layer of m: texel *first
 * and the next (the last one doubled at the edge), the next weighing *weight. */
static void layer_taps(int i, int n, int m, int *first, float *weight)
{
    double u = ((double)i + 0.5) * (double)m / (double)n - 0.5;
    int k = (int)floor(u);
    double f = u - k;
    if (k < 0) {
        k = 0;
        f = 0.0;
    }
    if (k >= m - 1) {
        k = m - 1;
        f = 0.0;
    }
    *first = k;
    *weight = (float)f;
}

static void *composite_job(void *arg)
{
    const CompositeJob *job = arg;
    const ToneTable *t = job->table;
    const int lw = job->layer_width;
    for (int y = job->first_row; y < job->height; y += job->row_step) {
        int r0;
        float fy;
        layer_taps(y, job->height, job->layer_height, &r0, &fy);
        int r1 = r0 + 1 < job->layer_height ? r0 + 1 : r0;
        const uint16_t *in = job->frame + 4 * (size_t)y * (size_t)job->width;
        unsigned char *o = job->out + 4 * (size_t)y * (size_t)job->width;
        /* Most of a frame has no cloud: the pixels outside the columns the two rows' clouds
         * reach are the frame's own tone map. */
        int lo = job->span[2 * r0] < job->span[2 * r1] ? job->span[2 * r0] : job->span[2 * r1];
        int hi = job->span[2 * r0 + 1] > job->span[2 * r1 + 1] ? job->span[2 * r0 + 1] : job->span[2 * r1 + 1];
        if (lo > hi) {
            tonemap_half_run(t->half_code, in, o, (size_t)job->width);
            continue;
        }
        int x_lo = job->first_x[lo], x_hi = job->last_x[hi];
        tonemap_half_run(t->half_code, in, o, (size_t)x_lo);
        tonemap_half_run(t->half_code, in + 4 * (size_t)(x_hi + 1), o + 4 * (size_t)(x_hi + 1),
                         (size_t)(job->width - 1 - x_hi));
        const float *row0 = job->layer + 4 * (size_t)r0 * (size_t)lw, *row1 = job->layer + 4 * (size_t)r1 * (size_t)lw;
        in += 4 * (size_t)x_lo;
        o += 4 * (size_t)x_lo;
        for (int x = x_lo; x <= x_hi; x++, in += 4, o += 4) {
            int c0 = job->column[x], c1 = c0 + 1 < lw ? c0 + 1 : c0;
            float fx = job->across[x];
            const float *a = row0 + 4 * c0, *b = row0 + 4 * c1, *c = row1 + 4 * c0, *d = row1 + 4 * c1;
            /* the alpha test keeps a cloud's fragments of alpha 0 out of the layer, so
             * alpha 0 is a texel no cloud touched: colour 0 as cleared */
            if (a[3] == 0.0f && b[3] == 0.0f && c[3] == 0.0f && d[3] == 0.0f) {
                tonemap_half_run(t->half_code, in, o, 1);
                continue;
            }
            float w00 = (1.0f - fx) * (1.0f - fy), w01 = fx * (1.0f - fy), w10 = (1.0f - fx) * fy, w11 = fx * fy;
            float cloud[4];
            for (int k = 0; k < 4; k++)
                cloud[k] = w00 * a[k] + w01 * b[k] + w10 * c[k] + w11 * d[k];
            float behind = 1.0f - cloud[3];
            for (int k = 0; k < 3; k++)
                o[k] = world_tone_lookup(t, cloud[k] + behind * t->half_value[in[k]]);
            o[3] = 255;
        }
    }
    return NULL;
}

void world_composite_tonemap(const ToneTable *table, const uint16_t *frame, int width, int height,
                             const float *layer, int layer_width, int layer_height, unsigned char *out)
{
    int *column = malloc((size_t)width * sizeof *column);
    float *across = malloc((size_t)width * sizeof *across);
    int *span = malloc(2 * (size_t)layer_height * sizeof *span);
    int *first_x = malloc(2 * (size_t)layer_width * sizeof *first_x);
    if (!column || !across || !span || !first_x) { /* no memory for the taps: the clouds are left out */
        free(column);
        free(across);
        free(span);
        free(first_x);
        world_tonemap_half(table, frame, (size_t)width * (size_t)height, out);
        return;
    }
    int *last_x = first_x + layer_width;
    for (int c = 0; c < layer_width; c++) {
        first_x[c] = width - 1;
        last_x[c] = 0;
    }
    for (int x = 0; x < width; x++) {
        layer_taps(x, width, layer_width, &column[x], &across[x]);
        /* pixel x reads texels column[x] and the next: it is reached from either */
        int c0 = column[x], c1 = c0 + 1 < layer_width ? c0 + 1 : c0;
        first_x[c0] = x < first_x[c0] ? x : first_x[c0];
        first_x[c1] = x < first_x[c1] ? x : first_x[c1];
        last_x[c0] = x > last_x[c0] ? x : last_x[c0];
        last_x[c1] = x > last_x[c1] ? x : last_x[c1];
    }
    for (int r = 0; r < layer_height; r++) {
        const float *row = layer + 4 * (size_t)r * (size_t)layer_width;
        int lo = layer_width, hi = -1;
        for (int c = 0; c < layer_width; c++)
            if (row[4 * c + 3] != 0.0f) {
                lo = c < lo ? c : lo;
                hi = c;
            }
        span[2 * r] = lo;
        span[2 * r + 1] = hi;
    }
    /* every other row to each thread: the clouds often fill one half of a frame (the sky
     * over the horizon), which a split into halves would leave to one thread */
    CompositeJob head = {table, frame, width, height, 0, 2, layer, layer_width, layer_height,
                         column, across, span, first_x, last_x, out};
    CompositeJob tail = head;
    tail.first_row = 1;
    pthread_t thread;
    if ((size_t)width * (size_t)height < WORLD_TONE_THREAD_PIXELS ||
        pthread_create(&thread, NULL, composite_job, &tail) != 0) {
        head.row_step = 1;
        composite_job(&head);
    } else {
        composite_job(&head);
        pthread_join(thread, NULL);
    }
    free(column);
    free(across);
    free(span);
    free(first_x);
}

unsigned char world_tone_lookup(const ToneTable *t, float radiance)
{
    uint32_t bits;
    memcpy(&bits, &radiance, sizeof bits);
    if (bits >> 31) /* negative (or −0, or a NaN with its sign set) */
        return 0;
    int exponent = (int)(bits >> 23);
    if (exponent < t->low_exponent)
        return 0;
    if (exponent >= t->low_exponent + WORLD_TONE_OCTAVES) /* also infinity and NaN */
        return 255;
    return t->code[(bits >> (23 - WORLD_TONE_MANTISSA_BITS)) -
                   ((uint32_t)t->low_exponent << WORLD_TONE_MANTISSA_BITS)];
}

void world_tonemap(const ToneTable *t, const float *rgba, size_t pixels, unsigned char *out)
{
    for (long long i = 0; i < (long long)pixels; i++) {
        const float *p = rgba + 4 * i;
        unsigned char *o = out + 4 * i;
        o[0] = world_tone_lookup(t, p[0]);
        o[1] = world_tone_lookup(t, p[1]);
        o[2] = world_tone_lookup(t, p[2]);
        o[3] = 255;
    }
}
