/* inside.c — the arithmetic of a cloud's inside field (see inside.h). */
#include "inside.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

CloudStatus inside_load(const char *path, const int cells[3], const double size[3], InsideField *out,
                        Diagnostic *d)
{
    memset(out, 0, sizeof *out);
    Image image;
    CloudStatus status = image_read(path, &image, d);
    if (status != CLOUD_OK)
        return status;
    if (image.width != cells[0] || image.height != cells[1] * cells[2]) {
        int width = image.width, height = image.height;
        image_free(&image);
        return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                        "the inside field is %d x %d pixels where its manifest's %d x %d x %d cells make %d x %d",
                        width, height, cells[0], cells[1], cells[2], cells[0], cells[1] * cells[2]);
    }
    size_t values = (size_t)image.width * (size_t)image.height * 4;
    for (size_t i = 0; i < values; i++)
        if (!(image.rgba[i] >= 0.0f && isfinite(image.rgba[i]))) {
            size_t pixel = i / 4;
            image_free(&image);
            return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0,
                            "the inside field's pixel (%zu, %zu) holds a negative or non-finite value: its "
                            "radiance and extinction must be finite and not negative",
                            pixel % (size_t)cells[0], pixel / (size_t)cells[0]);
        }
    /* rows as written: cell (i, j, k) at pixel (i, k·ny + j), which is x, then y, then z */
    out->rgba = image.rgba;
    memcpy(out->cells, cells, sizeof out->cells);
    memcpy(out->size, size, sizeof out->size);
    return CLOUD_OK;
}

void inside_free(InsideField *field)
{
    free(field->rgba);
    memset(field, 0, sizeof *field);
}

static const float *cell_at(const InsideField *f, int i, int j, int k)
{
    return f->rgba + 4 * ((size_t)i + (size_t)f->cells[0] * ((size_t)j + (size_t)f->cells[1] * (size_t)k));
}

/* How far p (relative to the box's centre) lies inside the box: the distance to its
 * nearest face, ≤ 0 outside. */
static double inside_depth(const InsideField *f, const double p[3])
{
    double depth = INFINITY;
    for (int a = 0; a < 3; a++) {
        double to_face = 0.5 * f->size[a] - fabs(p[a]);
        depth = to_face < depth ? to_face : depth;
    }
    return depth;
}

void inside_sample(const InsideField *f, const double p[3], double rgb[3], double *sigma)
{
    rgb[0] = rgb[1] = rgb[2] = 0.0;
    *sigma = 0.0;
    if (!f->rgba || inside_depth(f, p) < 0.0)
        return;
    int c0[3];
    double w[3];
    for (int a = 0; a < 3; a++) {
        /* cell coordinates with cell centres at integers, clamped to the outer centres */
        double q = (p[a] / f->size[a] + 0.5) * f->cells[a] - 0.5;
        q = q < 0.0 ? 0.0 : (q > f->cells[a] - 1 ? f->cells[a] - 1 : q);
        c0[a] = (int)q;
        if (c0[a] > f->cells[a] - 2)
            c0[a] = f->cells[a] > 1 ? f->cells[a] - 2 : 0;
        w[a] = f->cells[a] > 1 ? q - c0[a] : 0.0;
    }
    for (int corner = 0; corner < 8; corner++) {
        int c[3];
        double weight = 1.0;
        for (int a = 0; a < 3; a++) {
            int upper = (corner >> a) & 1;
            c[a] = c0[a] + (f->cells[a] > 1 ? upper : 0);
            weight *= upper ? w[a] : 1.0 - w[a];
        }
        if (weight <= 0.0)
            continue;
        const float *v = cell_at(f, c[0], c[1], c[2]);
        for (int ch = 0; ch < 3; ch++)
            rgb[ch] += weight * v[ch];
        *sigma += weight * v[3];
    }
}

static double smoothstep(double x)
{
    x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
    return x * x * (3.0 - 2.0 * x);
}

double inside_billboard_weight(const InsideField *f, const double p[3])
{
    double radius = 0.5 * sqrt(f->size[0] * f->size[0] + f->size[1] * f->size[1] + f->size[2] * f->size[2]);
    double distance = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return smoothstep((distance - SCENE_FADE_INNER * radius) / ((SCENE_FADE_OUTER - SCENE_FADE_INNER) * radius));
}

/* The part [t0, t1] of the ray p + t·dir, t ≥ 0, inside the box; 0 when none. */
static int clip_to_box(const InsideField *f, const double p[3], const double dir[3], double *t0, double *t1)
{
    double lo = 0.0, hi = *t1;
    for (int a = 0; a < 3; a++) {
        double h = 0.5 * f->size[a];
        if (fabs(dir[a]) < 1e-300) {
            if (fabs(p[a]) > h)
                return 0;
            continue;
        }
        double ta = (-h - p[a]) / dir[a], tb = (h - p[a]) / dir[a];
        if (ta > tb) {
            double swap = ta;
            ta = tb;
            tb = swap;
        }
        lo = ta > lo ? ta : lo;
        hi = tb < hi ? tb : hi;
    }
    *t0 = lo;
    *t1 = hi;
    return hi > lo;
}

/* The step of the walks: the smallest cell (the midpoint rule is exact where the
 * trilinear field is linear, within each cell along the ray), so the fog is smooth from
 * vertex to vertex and from frame to frame. */
static double walk_step(const InsideField *f)
{
    double step = INFINITY;
    for (int a = 0; a < 3; a++)
        step = fmin(step, f->size[a] / f->cells[a]);
    return step;
}

double inside_optical_depth(const InsideField *f, const double a[3], const double b[3])
{
    double dir[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double length = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (!f->rgba || !(length > 0.0))
        return 0.0;
    for (int k = 0; k < 3; k++)
        dir[k] /= length;
    double t0, t1 = length;
    if (!clip_to_box(f, a, dir, &t0, &t1))
        return 0.0;
    double step = walk_step(f);
    int steps = (int)ceil((t1 - t0) / step);
    double h = (t1 - t0) / steps, tau = 0.0;
    for (int s = 0; s < steps && tau < INSIDE_TAU_MAX; s++) { /* midpoints */
        double t = t0 + (s + 0.5) * h, x[3], rgb[3], sigma;
        for (int k = 0; k < 3; k++)
            x[k] = a[k] + t * dir[k];
        inside_sample(f, x, rgb, &sigma);
        tau += sigma * h;
    }
    return tau;
}

void inside_fog_colour(const InsideField *f, const double p[3], const double dir[3], double rgb[3], double *tau_out)
{
    double here_sigma;
    inside_sample(f, p, rgb, &here_sigma);
    double t0, t1 = INFINITY;
    double tau = 0.0;
    if (f->rgba && clip_to_box(f, p, dir, &t0, &t1)) {
        double step = walk_step(f);
        int steps = (int)ceil((t1 - t0) / step);
        double h = (t1 - t0) / steps, sum[3] = {0.0, 0.0, 0.0}, weight = 0.0;
        for (int s = 0; s < steps; s++) {
            double t = t0 + (s + 0.5) * h, x[3], source[3], sigma;
            for (int k = 0; k < 3; k++)
                x[k] = p[k] + t * dir[k];
            inside_sample(f, x, source, &sigma);
            /* e^{−τ}·(1 − e^{−σh}), τ to this step's start: the share of what is seen
             * that this step scatters towards the eye */
            double share = exp(-tau) * (1.0 - exp(-sigma * h));
            for (int k = 0; k < 3; k++)
                sum[k] += share * source[k];
            weight += share;
            tau += sigma * h;
        }
        if (weight > 1e-12)
            for (int k = 0; k < 3; k++)
                rgb[k] = sum[k] / weight;
    }
    if (tau_out)
        *tau_out = tau;
}
