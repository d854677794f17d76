/* noise.c — lattice value noise and gradient noise (see noise.h). */
#include "noise.h"

#include <math.h>
#include <stdlib.h>

#include "cloud_math.h"
#include <string.h>

enum { MAX_OCTAVES = 12 };

/* One octave's lattice values over the box, margins included, x fastest. */
typedef struct Lattice {
    double spacing;   /* voxels per lattice cell */
    double amplitude;
    int origin[3];    /* lattice coordinate of the first stored value */
    int size[3];
    float *values;    /* value noise only */
} Lattice;

struct NoiseField {
    NoiseSettings settings;
    uint32_t stream;
    int octave_count;
    double amplitude_sum;
    Lattice octaves[MAX_OCTAVES];
};


static uint32_t lattice_hash(const NoiseField *f, int octave, int ix, int iy, int iz)
{
    uint32_t h = noise_mix32(f->settings.seed ^ 0x9e3779b9U);
    h = noise_mix32(h ^ (f->stream * 0x85ebca6bU) ^ (uint32_t)octave);
    h = noise_mix32(h ^ (uint32_t)ix);
    h = noise_mix32(h ^ (uint32_t)iy);
    h = noise_mix32(h ^ (uint32_t)iz);
    return h;
}

/* A uniform value in [−1,1]. */
static double lattice_random(const NoiseField *f, int octave, int ix, int iy, int iz)
{
    return (double)lattice_hash(f, octave, ix, iy, iz) / 2147483647.5 - 1.0;
}

/* Thesis 3.2.2, R_G(x) = R(x−1)/4 + R(x)/2 + R(x+1)/4, taken to 3-D as the tensor product. */
static double lattice_smoothed(const NoiseField *f, int octave, int ix, int iy, int iz)
{
    static const double w[3] = {0.25, 0.5, 0.25};
    double sum = 0.0;
    for (int c = -1; c <= 1; c++)
        for (int b = -1; b <= 1; b++)
            for (int a = -1; a <= 1; a++)
                sum += w[a + 1] * w[b + 1] * w[c + 1] *
                       lattice_random(f, octave, ix + a, iy + b, iz + c);
    return sum;
}

double noise_cosine_interpolate(double a, double b, double x)
{
    double ft = x * CLOUD_PI;
    double t = (1.0 - cos(ft)) * 0.5;
    return a * (1.0 - t) + b * t;
}

double noise_cubic_interpolate(double v0, double v1, double v2, double v3, double x)
{
    double p = (v3 - v2) - (v0 - v1);
    double q = (v0 - v1) - p;
    double r = v2 - v0;
    double s = v1;
    return ((p * x + q) * x + r) * x + s;
}

static double lattice_at(const Lattice *l, int ix, int iy, int iz)
{
    int x = ix - l->origin[0], y = iy - l->origin[1], z = iz - l->origin[2];
    /* Queries outside the box clamp to its lattice rather than read out of bounds. */
    x = x < 0 ? 0 : (x >= l->size[0] ? l->size[0] - 1 : x);
    y = y < 0 ? 0 : (y >= l->size[1] ? l->size[1] - 1 : y);
    z = z < 0 ? 0 : (z >= l->size[2] ? l->size[2] - 1 : z);
    return (double)l->values[(size_t)x + (size_t)l->size[0] * ((size_t)y + (size_t)l->size[1] * (size_t)z)];
}

static double value_noise_cosine(const Lattice *l, double u, double v, double w)
{
    double fu = floor(u), fv = floor(v), fw = floor(w);
    int i = (int)fu, j = (int)fv, k = (int)fw;
    double tu = u - fu, tv = v - fv, tw = w - fw;
    double plane[2];
    for (int c = 0; c < 2; c++) {
        double row[2];
        for (int b = 0; b < 2; b++)
            row[b] = noise_cosine_interpolate(lattice_at(l, i, j + b, k + c),
                                              lattice_at(l, i + 1, j + b, k + c), tu);
        plane[c] = noise_cosine_interpolate(row[0], row[1], tv);
    }
    return noise_cosine_interpolate(plane[0], plane[1], tw);
}

static double value_noise_cubic(const Lattice *l, double u, double v, double w)
{
    double fu = floor(u), fv = floor(v), fw = floor(w);
    int i = (int)fu, j = (int)fv, k = (int)fw;
    double tu = u - fu, tv = v - fv, tw = w - fw;
    double plane[4];
    for (int c = 0; c < 4; c++) {
        double row[4];
        for (int b = 0; b < 4; b++) {
            int y = j + b - 1, z = k + c - 1;
            row[b] = noise_cubic_interpolate(lattice_at(l, i - 1, y, z), lattice_at(l, i, y, z),
                                             lattice_at(l, i + 1, y, z),
                                             lattice_at(l, i + 2, y, z), tu);
        }
        plane[c] = noise_cubic_interpolate(row[0], row[1], row[2], row[3], tv);
    }
    return noise_cubic_interpolate(plane[0], plane[1], plane[2], plane[3], tw);
}

/* Perlin 2002: gradients from the 12 cube-edge directions, quintic fade. */
static double gradient_dot(uint32_t h, double x, double y, double z)
{
    switch (h % 12u) {
    case 0: return x + y;
    case 1: return -x + y;
    case 2: return x - y;
    case 3: return -x - y;
    case 4: return x + z;
    case 5: return -x + z;
    case 6: return x - z;
    case 7: return -x - z;
    case 8: return y + z;
    case 9: return -y + z;
    case 10: return y - z;
    default: return -y - z;
    }
}

static double fade(double t)
{
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

static double gradient_noise(const NoiseField *f, int octave, double u, double v, double w)
{
    double fu = floor(u), fv = floor(v), fw = floor(w);
    int i = (int)fu, j = (int)fv, k = (int)fw;
    double x = u - fu, y = v - fv, z = w - fw;
    double a = fade(x), b = fade(y), c = fade(z);
    double corner[8];
    for (int n = 0; n < 8; n++) {
        int di = n & 1, dj = (n >> 1) & 1, dk = (n >> 2) & 1;
        corner[n] = gradient_dot(lattice_hash(f, octave, i + di, j + dj, k + dk), x - di, y - dj,
                                 z - dk);
    }
    double x00 = corner[0] + a * (corner[1] - corner[0]);
    double x10 = corner[2] + a * (corner[3] - corner[2]);
    double x01 = corner[4] + a * (corner[5] - corner[4]);
    double x11 = corner[6] + a * (corner[7] - corner[6]);
    double y0 = x00 + b * (x10 - x00);
    double y1 = x01 + b * (x11 - x01);
    return y0 + c * (y1 - y0);
}

NoiseField *noise_field_create(const NoiseSettings *settings, uint32_t stream,
                               const int box_min[3], const int box_max[3], Diagnostic *d)
{
    NoiseField *f = calloc(1, sizeof *f);
    if (!f) {
        diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the noise field");
        return NULL;
    }
    f->settings = *settings;
    f->stream = stream;
    int wanted = settings->octaves < 1 ? 1 : (settings->octaves > MAX_OCTAVES ? MAX_OCTAVES : settings->octaves);
    double spacing = settings->scale_voxels > 0.0 ? settings->scale_voxels : 32.0;
    double amplitude = 1.0;
    for (int o = 0; o < wanted; o++) {
        if (o > 0 && spacing < 1.0)
            break;
        Lattice *l = &f->octaves[o];
        l->spacing = spacing;
        l->amplitude = amplitude;
        f->amplitude_sum += amplitude;
        f->octave_count++;
        if (settings->interpolation != NOISE_INTERP_GRADIENT) {
            size_t count = 1;
            for (int a = 0; a < 3; a++) {
                /* The cubic needs one lattice point before and two after the cell. */
                l->origin[a] = (int)floor((double)box_min[a] / spacing) - 1;
                int last = (int)floor((double)box_max[a] / spacing) + 2;
                l->size[a] = last - l->origin[a] + 1;
                count *= (size_t)l->size[a];
            }
            l->values = malloc(count * sizeof *l->values);
            if (!l->values) {
                noise_field_destroy(f);
                diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the noise lattice");
                return NULL;
            }
            int sx = l->size[0], sy = l->size[1], sz = l->size[2];
#pragma omp parallel for schedule(static)
            for (int z = 0; z < sz; z++)
                for (int y = 0; y < sy; y++)
                    for (int x = 0; x < sx; x++) {
                        int ix = l->origin[0] + x, iy = l->origin[1] + y, iz = l->origin[2] + z;
                        double v = settings->smoothing ? lattice_smoothed(f, o, ix, iy, iz)
                                                       : lattice_random(f, o, ix, iy, iz);
                        l->values[(size_t)x + (size_t)sx * ((size_t)y + (size_t)sy * (size_t)z)] = (float)v;
                    }
        }
        spacing *= 0.5;
        amplitude *= 0.5;
    }
    return f;
}

double noise_field_sample(const NoiseField *f, double x, double y, double z)
{
    double sum = 0.0;
    for (int o = 0; o < f->octave_count; o++) {
        const Lattice *l = &f->octaves[o];
        double u = x / l->spacing, v = y / l->spacing, w = z / l->spacing;
        double n;
        switch (f->settings.interpolation) {
        case NOISE_INTERP_CUBIC: n = value_noise_cubic(l, u, v, w); break;
        case NOISE_INTERP_GRADIENT: n = gradient_noise(f, o, u, v, w); break;
        case NOISE_INTERP_COSINE:
        default: n = value_noise_cosine(l, u, v, w); break;
        }
        sum += l->amplitude * n;
    }
    double result = sum / f->amplitude_sum;
    /* The cubic overshoots its lattice values a little, gradient noise reaches about
     * ±1.04: clamp so that N stays in [−1,1] as SPEC §3 requires. */
    return result < -1.0 ? -1.0 : (result > 1.0 ? 1.0 : result);
}

int noise_field_octaves(const NoiseField *f)
{
    return f->octave_count;
}

void noise_field_destroy(NoiseField *f)
{
    if (!f)
        return;
    for (int o = 0; o < MAX_OCTAVES; o++)
        free(f->octaves[o].values);
    free(f);
}
