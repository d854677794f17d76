/* cumulus.c — the cumulus shape model (see cumulus.h). */
#include "cumulus.h"

#include <math.h>
#include <stdlib.h>

#include "noise.h" /* noise_mix32 */

enum { STREAM_BILLOWS = 2 }; /* noise.c's fields are streams 0 and 1 */

static const double EDGE_VOXELS = 1.5; /* w: the width of the surface's ramp */

static uint32_t octave_key(uint32_t seed, int octave)
{
    uint32_t h = noise_mix32(seed ^ 0x9e3779b9U);
    h = noise_mix32(h ^ ((uint32_t)STREAM_BILLOWS * 0x85ebca6bU) ^ (uint32_t)octave);
    return noise_mix32(h ^ 0x27d4eb2fU);
}

/* B(q) = 1 − min(F1² / R², 1): one feature point per unit cell, placed by the cell's hash
 * within [0.15, 0.85) on each axis, and lobes of radius R = 0.65 around them. A point
 * outside the 2×2×2 cells nearest to it (its own cell and, on each axis, the neighbour on
 * its nearer side) is at least 0.5 + 0.15 = R away, so searching those 8 cells is exact
 * (Worley 1996; the restricted jitter is Gustavson's 2×2×2 search, made exact by the
 * radius). A cell is visited only when it could hold a point nearer than the best so far. */
#define BILLOW_JITTER_MIN 0.15
#define BILLOW_RADIUS2 (0.65 * 0.65)
static double billow_key(uint32_t key, uint32_t cover, double x, double y, double z)
{
    double fx = floor(x), fy = floor(y), fz = floor(z);
    uint32_t ix = (uint32_t)(int)fx, iy = (uint32_t)(int)fy, iz = (uint32_t)(int)fz;
    double dx = x - fx, dy = y - fy, dz = z - fz;
    /* The near neighbour on each axis and its squared distance from the point. */
    int sx = dx < 0.5 ? -1 : 1, sy = dy < 0.5 ? -1 : 1, sz = dz < 0.5 ? -1 : 1;
    const double mx[2] = {0.0, sx < 0 ? dx * dx : (1.0 - dx) * (1.0 - dx)};
    const double my[2] = {0.0, sy < 0 ? dy * dy : (1.0 - dy) * (1.0 - dy)};
    const double mz[2] = {0.0, sz < 0 ? dz * dz : (1.0 - dz) * (1.0 - dz)};
    const double scale = (1.0 - 2.0 * BILLOW_JITTER_MIN) / 1024.0;
    double best = BILLOW_RADIUS2;
    for (int n = 0; n < 8; n++) {
        int a = n & 1, b = (n >> 1) & 1, c = n >> 2;
        if (mx[a] + my[b] + mz[c] >= best)
            continue;
        int ox = a ? sx : 0, oy = b ? sy : 0, oz = c ? sz : 0;
        uint32_t h = noise_mix32(key ^ ((ix + (uint32_t)ox) * 0x8da6b343U +
                                  (iy + (uint32_t)oy) * 0xd8163841U +
                                  (iz + (uint32_t)oz) * 0xcb1ab31fU));
        if (cover < CUMULUS_COVER_ALL && (noise_mix32(h ^ 0x5bd1e995U) >> 8) >= cover)
            continue; /* this cell raises no lobe */
        double px = (double)ox + BILLOW_JITTER_MIN + ((double)(h & 0x3ffU) + 0.5) * scale - dx;
        double py = (double)oy + BILLOW_JITTER_MIN + ((double)((h >> 10) & 0x3ffU) + 0.5) * scale - dy;
        double pz = (double)oz + BILLOW_JITTER_MIN + ((double)((h >> 20) & 0x3ffU) + 0.5) * scale - dz;
        double d2 = px * px + py * py + pz * pz;
        if (d2 < best)
            best = d2;
    }
    return sqrt(1.0 - best / BILLOW_RADIUS2);
}

double cumulus_billow(uint32_t seed, int octave, double x, double y, double z)
{
    return billow_key(octave_key(seed, octave), CUMULUS_COVER_ALL, x, y, z);
}

double cumulus_billow_cover(uint32_t seed, int octave, uint32_t cover_threshold, double x,
                            double y, double z)
{
    return billow_key(octave_key(seed, octave), cover_threshold, x, y, z);
}

/* The lattice of each octave is shifted by a hash of its key, so no two octaves share
 * their cell corners. */
static double octave_offset(uint32_t key, int axis)
{
    uint32_t h = noise_mix32(key ^ (0x68e31da4U * (uint32_t)(axis + 1)));
    return (double)(h >> 8) * (64.0 / 16777216.0);
}

CloudStatus cumulus_model_init(CumulusModel *model, const CloudDesc *desc, Diagnostic *d)
{
    const ShapeSettings *shape = &desc->shape;
    model->desc = desc;
    model->seed = desc->noise.seed;
    model->billows = shape->billows;
    model->relief = shape->relief;
    model->cover_threshold =
        shape->cover < 1.0 ? (uint32_t)(shape->cover * (double)CUMULUS_COVER_ALL) : CUMULUS_COVER_ALL;
    model->taper = shape->taper;
    model->ellipsoids = NULL;
    for (int o = 0; o < CUMULUS_MAX_OCTAVES; o++) {
        model->key[o] = octave_key(model->seed, o);
        for (int a = 0; a < 3; a++)
            model->offset[o][a] = octave_offset(model->key[o], a);
    }
    if (desc->ellipsoid_count > 0) {
        model->ellipsoids = calloc(desc->ellipsoid_count, sizeof *model->ellipsoids);
        if (!model->ellipsoids)
            return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the cumulus model");
    }
    double A = shape->billows;
    double lowest = 0.0, highest = 0.0;
    for (size_t i = 0; i < desc->ellipsoid_count; i++) {
        const Ellipsoid *e = &desc->ellipsoids[i];
        CumulusEllipsoid *c = &model->ellipsoids[i];
        double mean = cbrt(e->semiaxis[0] * e->semiaxis[1] * e->semiaxis[2]);
        double lobe = shape->lobe_size_voxels > 0.0 ? shape->lobe_size_voxels : 0.6 * mean;
        if (lobe < 2.0)
            lobe = 2.0;
        c->lobe_voxels = lobe;
        c->octaves = 1;
        /* With relief the finest lobes are 4 voxels: 2-voxel lobes as tall as wide would
         * be single-voxel spikes. */
        double finest = shape->relief > 0.0 ? 4.0 : 2.0;
        while (c->octaves < CUMULUS_MAX_OCTAVES && lobe / (double)(1 << c->octaves) >= finest)
            c->octaves++;
        double sum = 0.0, amplitude = 1.0;
        for (int o = 0; o < c->octaves; o++) {
            c->inverse_cell[o] = (double)(1 << o) / lobe;
            c->weight[o] = amplitude;
            sum += amplitude;
            amplitude *= shape->roughness;
        }
        for (int o = 0; o < c->octaves; o++)
            c->weight[o] /= sum;
        c->rest[c->octaves] = 0.0;
        for (int o = c->octaves - 1; o >= 0; o--)
            c->rest[o] = c->rest[o + 1] + c->weight[o];
        double top;
        if (shape->relief > 0.0) {
            /* Along a ray from the centre ρ > 0 reaches at most V·L_0 voxels beyond the
             * (tapered) ellipsoid, plus the ramp's half, w/2 along the normal, which along
             * the ray is at most w/2 · max a / min a (the taper F dividing min a); the
             * ellipsoid of semi-axes a + k holds every point k beyond the ellipsoid along
             * its ray (power means), so this is exact. */
            double smallest = fmin(e->semiaxis[0], fmin(e->semiaxis[1], e->semiaxis[2]));
            double largest = fmax(e->semiaxis[0], fmax(e->semiaxis[1], e->semiaxis[2]));
            double ramp = 2.0 * EDGE_VOXELS * largest / (smallest * shape->taper);
            for (int a = 0; a < 3; a++)
                c->outer[a] = e->semiaxis[a] + shape->relief * lobe + ramp;
            top = e->center[1] + e->semiaxis[1] + shape->relief * lobe;
        } else {
            for (int a = 0; a < 3; a++)
                c->outer[a] = e->semiaxis[a] * (1.0 + A) + 2.0 * EDGE_VOXELS;
            top = e->center[1] + e->semiaxis[1] * (1.0 + A);
        }
        double bottom = e->center[1] - e->semiaxis[1];
        if (i == 0 || bottom < lowest)
            lowest = bottom;
        if (i == 0 || top > highest)
            highest = top;
    }
    model->base_y = shape->has_base ? shape->base_y : lowest;
    model->top_y = highest;
    model->wisp_height =
        highest > model->base_y ? shape->wisps * (highest - model->base_y) : 0.0;
    model->taper_height =
        highest > model->base_y ? shape->taper_height * (highest - model->base_y) : 0.0;
    return CLOUD_OK;
}

void cumulus_model_free(CumulusModel *model)
{
    if (!model)
        return;
    free(model->ellipsoids);
    model->ellipsoids = NULL;
}

double cumulus_density(const CumulusModel *model, size_t index, double px, double py, double pz)
{
    const Ellipsoid *e = &model->desc->ellipsoids[index];
    const CumulusEllipsoid *c = &model->ellipsoids[index];
    double qx = px - e->center[0], qy = py - e->center[1], qz = pz - e->center[2];
    double ou = qx / c->outer[0], ov = qy / c->outer[1], ow = qz / c->outer[2];
    if (ou * ou + ov * ov + ow * ow > 1.0)
        return 0.0;
    double base_mask = (py - model->base_y) / EDGE_VOXELS + 0.5;
    if (base_mask <= 0.0)
        return 0.0;
    if (base_mask > 1.0)
        base_mask = 1.0;

    double ax = e->semiaxis[0], ay = e->semiaxis[1], az = e->semiaxis[2];
    double h = model->taper < 1.0 && model->taper_height > 0.0
                   ? (py - model->base_y) / model->taper_height
                   : 1.0;
    if (h < 1.0) {
        /* The body bulges above a narrower base: F + (1 − F)·smoothstep; above the taper
         * the axes are the ellipsoid's own, bit for bit. */
        h = h < 0.0 ? 0.0 : h;
        double width = model->taper + (1.0 - model->taper) * h * h * (3.0 - 2.0 * h);
        ax *= width;
        az *= width;
    }
    double u = qx / ax, v = qy / ay, w = qz / az;
    double r = sqrt(u * u + v * v + w * w);
    /* |∇r| in r per voxel, so that the surface ramp is w voxels wide whatever the axes. */
    double gradient;
    if (r > 1e-9) {
        double gx = u / ax, gy = v / ay, gz = w / az;
        gradient = sqrt(gx * gx + gy * gy + gz * gz) / r;
    } else {
        double smallest = fmin(ax, fmin(ay, az));
        gradient = 1.0 / smallest;
    }
    double ramp = EDGE_VOXELS * gradient; /* in units of r */

    double t = 1.0;
    if (model->wisp_height > 0.0) {
        t = (py - model->base_y) / model->wisp_height;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    }
    /* relief: A in units of r that moves the surface by V·L_0 voxels along the ray from
     * the centre (∂r/∂|q| = r/|q|), Wrenninge's pyroclastic displacement. */
    double A = model->billows;
    if (model->relief > 0.0) {
        double distance = sqrt(qx * qx + qy * qy + qz * qz);
        A = model->relief * c->lobe_voxels * (distance > 1e-9 ? r / distance : gradient);
    }
    /* r_s = 1 − 2A + A·t + 2A·D',  D' = (1 − t) + (2t − 1)·D */
    const double r0 = 1.0 - 2.0 * A + A * t + 2.0 * A * (1.0 - t);
    const double slope = 2.0 * A * (2.0 * t - 1.0); /* dr_s / dD */

    double D = 0.0;
    for (int o = 0; o < c->octaves; o++) {
        /* The largest r_s the octaves still to come allow: beyond it, nothing. */
        double hi = r0 + (slope > 0.0 ? slope * (D + c->rest[o]) : slope * D);
        if ((hi - r) / ramp + 0.5 <= 0.0)
            return 0.0;
        double s = c->inverse_cell[o];
        double x = px * s + model->offset[o][0];
        double y = py * s + model->offset[o][1];
        double z = pz * s + model->offset[o][2];
        D += c->weight[o] * billow_key(model->key[o], model->cover_threshold, x, y, z);
    }
    double rs = r0 + slope * D;
    double mask = (rs - r) / ramp + 0.5;
    if (mask <= 0.0)
        return 0.0;
    if (mask > 1.0)
        mask = 1.0;
    double radial = rs > 0.0 ? r / rs : 1.0;
    if (radial > 1.0)
        radial = 1.0;
    return (e->center_density + (e->border_density - e->center_density) * radial) * mask * base_mask;
}
