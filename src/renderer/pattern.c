/* pattern.c — the reference pattern (see pattern.h for the definition and quadrature). */
#include "pattern.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "medium.h"

#include "cloud_math.h"

enum {
    DIRECTIONS_BASE = 32768, /* leg-1 directions for N = 11, scaled with N² */
    DIRECTIONS_NEAR = 65536, /* for the kernel of the 27 nearest voxels */
    DIRECTIONS_SELF = 1024,  /* leg-1 directions of W₃'s self voxel */
    DIRECTIONS_AVERAGE = 4096,
    AVERAGE_TABLE = 257,     /* ⟨p p⟩ over μ = L·ω₁ ∈ [−1,1] */
    CHUNKS = 8               /* fixed partition of the directions: sums do not depend on threads */
};

vec3s pattern_sphere_direction(int i, int n)
{
    /* A spherical Fibonacci set of n/8 points folded into the first octant and mirrored
     * into all eight: the quadrature keeps the mirror symmetries of the grid's axes, so a
     * mirror-symmetric scene gets a mirror-symmetric pattern. n should be a multiple of 8. */
    const double golden_angle = CLOUD_PI * (3.0 - sqrt(5.0));
    int per_octant = n / 8 > 0 ? n / 8 : 1;
    int base = i % per_octant, octant = i / per_octant;
    double z = 1.0 - (2.0 * base + 1.0) / per_octant;
    double r = sqrt(fmax(0.0, 1.0 - z * z));
    double phi = golden_angle * base;
    double x = fabs(r * cos(phi)), y = fabs(r * sin(phi)), w = fabs(z);
    vec3s v = {{(float)((octant & 1) ? -x : x), (float)((octant & 2) ? -y : y),
                (float)((octant & 4) ? -w : w)}};
    return v;
}

/* ∫_{r0}^{r1} exp(−σr) dr */
static double transmitted_length(double sigma, double r0, double r1)
{
    if (sigma <= 0.0)
        return r1 - r0;
    return (exp(-sigma * r0) - exp(-sigma * r1)) / sigma;
}

/* A box of n³ unit voxels centred on the origin, for marching with the voxel walker. */
static Medium centred_box(int n)
{
    Medium box;
    memset(&box, 0, sizeof box);
    for (int a = 0; a < 3; a++) {
        box.n[a] = n;
        box.origin.raw[a] = -0.5f * (float)n;
        box.lo[a] = 0;
        box.hi[a] = n;
    }
    return box;
}

/* G(Δ) = ∫_{voxel Δ} exp(−σr)/r² dV seen from a voxel centre, for Δ ∈ [−m, m]³. */
static double *kernel_table(double sigma, int m, Diagnostic *d)
{
    int side = 2 * m + 1;
    size_t count = (size_t)side * (size_t)side * (size_t)side;
    double *g = calloc(count, sizeof *g);
    if (!g) {
        diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the reference pattern");
        return NULL;
    }
#define G_INDEX(x, y, z) ((size_t)((x) + m) + (size_t)side * ((size_t)((y) + m) + (size_t)side * (size_t)((z) + m)))
    /* The 27 nearest voxels: exact geometry by marching a 3³ block. */
    Medium block = centred_box(3);
    vec3s centre = {{0.0f, 0.0f, 0.0f}};
    double near[27] = {0};
    for (int i = 0; i < DIRECTIONS_NEAR; i++) {
        vec3s dir = pattern_sphere_direction(i, DIRECTIONS_NEAR);
        VoxelWalk walk;
        if (!voxel_walk_begin(&walk, &block, centre, dir, 0.0f, FLT_MAX))
            continue;
        size_t index;
        float t0, t1;
        while (voxel_walk_next(&walk, &index, &t0, &t1))
            near[index] += transmitted_length(sigma, t0, t1);
    }
    for (int z = -1; z <= 1; z++)
        for (int y = -1; y <= 1; y++)
            for (int x = -1; x <= 1; x++)
                if (abs(x) <= m && abs(y) <= m && abs(z) <= m)
                    g[G_INDEX(x, y, z)] = near[(x + 1) + 3 * ((y + 1) + 3 * (z + 1))] *
                                          (4.0 * CLOUD_PI / DIRECTIONS_NEAR);
    /* Beyond: 4³ sub-points per voxel. */
    for (int z = -m; z <= m; z++)
        for (int y = -m; y <= m; y++)
            for (int x = -m; x <= m; x++) {
                if (abs(x) <= 1 && abs(y) <= 1 && abs(z) <= 1)
                    continue;
                double sum = 0.0;
                for (int c = 0; c < 4; c++)
                    for (int b = 0; b < 4; b++)
                        for (int a = 0; a < 4; a++) {
                            double px = x - 0.375 + 0.25 * a, py = y - 0.375 + 0.25 * b,
                                   pz = z - 0.375 + 0.25 * c;
                            double r2 = px * px + py * py + pz * pz, r = sqrt(r2);
                            sum += exp(-sigma * r) / r2;
                        }
                g[G_INDEX(x, y, z)] = sum / 64.0;
            }
#undef G_INDEX
    return g;
}

/* ⟨p(L·ω) p(ω·ω₁)⟩ over ω uniform on the sphere, tabulated over μ = L·ω₁. */
static void average_table(const PhaseTable *phase, vec3s light, float *table)
{
    vec3s helper = fabsf(light.raw[0]) < 0.9f ? (vec3s){{1.0f, 0.0f, 0.0f}} : (vec3s){{0.0f, 1.0f, 0.0f}};
    vec3s t = glms_vec3_normalize(glms_vec3_cross(light, helper));
#pragma omp parallel for schedule(static)
    for (int i = 0; i < AVERAGE_TABLE; i++) {
        float mu = -1.0f + 2.0f * (float)i / (AVERAGE_TABLE - 1);
        vec3s w1 = glms_vec3_add(glms_vec3_scale(light, mu), glms_vec3_scale(t, sqrtf(fmaxf(0.0f, 1.0f - mu * mu))));
        double sum = 0.0;
        for (int k = 0; k < DIRECTIONS_AVERAGE; k++) {
            vec3s w = pattern_sphere_direction(k, DIRECTIONS_AVERAGE);
            sum += (double)phase_lookup(phase, glms_vec3_dot(light, w)) *
                   (double)phase_lookup(phase, glms_vec3_dot(w, w1));
        }
        table[i] = (float)(sum / DIRECTIONS_AVERAGE);
    }
}

static float average_lookup(const float *table, float mu)
{
    float x = (mu + 1.0f) * 0.5f * (AVERAGE_TABLE - 1);
    if (!(x > 0.0f))
        return table[0];
    if (x >= AVERAGE_TABLE - 1)
        return table[AVERAGE_TABLE - 1];
    int i = (int)x;
    float f = x - (float)i;
    return table[i] + f * (table[i + 1] - table[i]);
}

void pattern_basis_free(PatternBasis *b)
{
    if (!b)
        return;
    free(b->average);
    free(b->light_kernel);
    free(b->unit);
    free(b->out);
    free(b->out_average);
    free(b->self_dir);
    free(b->self_transmitted);
    free(b->self_light_average);
    memset(b, 0, sizeof *b);
}

size_t pattern_basis_bytes(const PatternBasis *b)
{
    if (b->order < 3)
        return 0;
    size_t side = 2 * (size_t)b->size - 1, cells = (size_t)b->size * (size_t)b->size * (size_t)b->size;
    return AVERAGE_TABLE * sizeof(float) + side * side * side * (sizeof(double) + sizeof(vec3s)) +
           cells * (sizeof(vec3s) + sizeof(float)) + DIRECTIONS_SELF * (sizeof(vec3s) + 2 * sizeof(float));
}

CloudStatus pattern_basis_init(PatternBasis *b, const PhaseTable *phase, vec3s light, double sigma_p,
                               int size, int order, Diagnostic *d)
{
    memset(b, 0, sizeof *b);
    if (size < 1 || size % 2 == 0)
        return diag_set(d, CLOUD_ERR_VALUE, NULL, 0, 0, "pattern size must be odd, not %d", size);
    b->phase = phase;
    b->light = light;
    b->sigma_p = sigma_p;
    b->size = size;
    b->half = (size - 1) / 2;
    b->order = order;
    if (order < 3)
        return CLOUD_OK;

    /* Leg 2 of W₃ goes voxel to voxel: from y to z along u(z − y), then from z towards c,
     * direction out(z) = −z/|z|. None of it but leg 1's light depends on the eye, so it is
     * tabulated here once. */
    const int h = b->half, m = size - 1, side = 2 * m + 1;
    const size_t cells = (size_t)size * (size_t)size * (size_t)size;
    const size_t offsets = (size_t)side * (size_t)side * (size_t)side;
    double *g = kernel_table(sigma_p, m, d);
    b->average = malloc(AVERAGE_TABLE * sizeof *b->average);
    b->light_kernel = malloc(offsets * sizeof *b->light_kernel);
    b->unit = malloc(offsets * sizeof *b->unit);
    b->out = malloc(cells * sizeof *b->out);
    b->out_average = malloc(cells * sizeof *b->out_average);
    b->self_dir = malloc(DIRECTIONS_SELF * sizeof *b->self_dir);
    b->self_transmitted = malloc(DIRECTIONS_SELF * sizeof *b->self_transmitted);
    b->self_light_average = malloc(DIRECTIONS_SELF * sizeof *b->self_light_average);
    if (!g || !b->average || !b->light_kernel || !b->unit || !b->out || !b->out_average ||
        !b->self_dir || !b->self_transmitted || !b->self_light_average) {
        free(g);
        pattern_basis_free(b);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the reference pattern");
    }
    average_table(phase, light, b->average);
    for (size_t v = 0; v < offsets; v++) {
        int vx = (int)(v % (size_t)side) - m, vy = (int)((v / (size_t)side) % (size_t)side) - m,
            vz = (int)(v / ((size_t)side * (size_t)side)) - m;
        if ((vx | vy | vz) == 0) {
            b->g_self = g[v];
            b->light_kernel[v] = 0.0;
            b->unit[v] = (vec3s){{0.0f, 0.0f, 0.0f}};
            continue;
        }
        float vlen = sqrtf((float)(vx * vx + vy * vy + vz * vz));
        vec3s u = {{(float)vx / vlen, (float)vy / vlen, (float)vz / vlen}};
        b->unit[v] = u;
        b->light_kernel[v] = g[v] * phase_lookup(phase, glms_vec3_dot(light, u));
    }
    free(g);
    for (size_t zi = 0; zi < cells; zi++) {
        int zx = (int)(zi % (size_t)size) - h, zy = (int)((zi / (size_t)size) % (size_t)size) - h,
            zz = (int)(zi / ((size_t)size * (size_t)size)) - h;
        if ((zx | zy | zz) == 0) {
            b->out[zi] = (vec3s){{0.0f, 0.0f, 0.0f}};
            b->out_average[zi] = 0.0f;
            continue;
        }
        float zlen = sqrtf((float)(zx * zx + zy * zy + zz * zz));
        b->out[zi] = (vec3s){{(float)-zx / zlen, (float)-zy / zlen, (float)-zz / zlen}};
        b->out_average[zi] = average_lookup(b->average, glms_vec3_dot(light, b->out[zi]));
    }
    /* Self voxel of leg 1: its directions kept one by one. */
    Medium one = centred_box(1);
    const vec3s centre = {{0.0f, 0.0f, 0.0f}};
    for (int i = 0; i < DIRECTIONS_SELF; i++) {
        vec3s omega = pattern_sphere_direction(i, DIRECTIONS_SELF);
        VoxelWalk walk;
        float r_exit = 0.0f;
        if (voxel_walk_begin(&walk, &one, centre, glms_vec3_negate(omega), 0.0f, FLT_MAX))
            r_exit = walk.t_end;
        b->self_dir[i] = omega;
        b->self_transmitted[i] = (float)(4.0 * CLOUD_PI / DIRECTIONS_SELF * transmitted_length(sigma_p, 0.0, r_exit));
        b->self_light_average[i] = average_lookup(b->average, glms_vec3_dot(light, omega));
    }
    return CLOUD_OK;
}

/* The pattern for an eye towards `eye`, or with eye NULL for the mean over every direction
 * an eye could be in: p(ω·e) is then its mean over e, 1/4π (a normalised phase function),
 * and the pattern is exactly the mean of the eyes' patterns, since it is linear in p(ω·e). */
static CloudStatus compute_pattern(ReferencePattern *p, const PatternBasis *b, const vec3s *eye, double albedo,
                                   Diagnostic *d)
{
    memset(p, 0, sizeof *p);
    const PhaseTable *phase = b->phase;
    const vec3s light = b->light;
    const double sigma_p = b->sigma_p;
    const int size = b->size, order = b->order;
    p->size = size;
    p->half = b->half;
    p->sigma_p = sigma_p;
    p->albedo = albedo;
    const size_t cells = (size_t)size * (size_t)size * (size_t)size;
    p->w2 = calloc(cells, sizeof *p->w2);
    p->w3 = calloc(cells, sizeof *p->w3);
    double *partial = calloc((size_t)CHUNKS * 2 * cells, sizeof *partial);
    double *a1 = calloc(cells, sizeof *a1);
    float *self_weight = malloc(DIRECTIONS_SELF * sizeof *self_weight);
    if (!p->w2 || !p->w3 || !partial || !a1 || !self_weight) {
        free(partial);
        free(a1);
        free(self_weight);
        pattern_free(p);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the reference pattern");
    }

    /* Leg 1: W₂ and A₁(Δ) = ∫_{voxel Δ} p(ω·e) T/r² dV, by marching directions from c.
     * ω is the direction the light travels into c; the march goes against it. */
    int directions = (int)((double)DIRECTIONS_BASE * (size / 11.0) * (size / 11.0));
    directions -= directions % 8;
    if (directions < DIRECTIONS_BASE)
        directions = DIRECTIONS_BASE;
    const double weight = 4.0 * CLOUD_PI / directions;
    Medium box = centred_box(size);
    const vec3s centre = {{0.0f, 0.0f, 0.0f}};
#pragma omp parallel for schedule(static, 1)
    for (int chunk = 0; chunk < CHUNKS; chunk++) {
        double *w2 = partial + (size_t)chunk * 2 * cells, *a1_part = w2 + cells;
        for (int i = chunk; i < directions; i += CHUNKS) {
            vec3s omega = pattern_sphere_direction(i, directions);
            double p_eye = eye ? phase_lookup(phase, glms_vec3_dot(omega, *eye)) : 1.0 / (4.0 * CLOUD_PI);
            double p_sun = phase_lookup(phase, glms_vec3_dot(light, omega));
            VoxelWalk walk;
            if (!voxel_walk_begin(&walk, &box, centre, glms_vec3_negate(omega), 0.0f, FLT_MAX))
                continue;
            size_t index;
            float t0, t1;
            while (voxel_walk_next(&walk, &index, &t0, &t1)) {
                double seg = transmitted_length(sigma_p, t0, t1);
                w2[index] += p_sun * p_eye * seg;
                a1_part[index] += p_eye * seg;
            }
        }
    }
    for (size_t c = 0; c < cells; c++) {
        double w2 = 0.0, a = 0.0;
        for (int chunk = 0; chunk < CHUNKS; chunk++) {
            w2 += partial[(size_t)chunk * 2 * cells + c];
            a += partial[(size_t)chunk * 2 * cells + cells + c];
        }
        p->w2[c] = (float)(w2 * weight);
        a1[c] = a * weight;
    }
    free(partial);
    if (order < 3) {
        free(a1);
        free(self_weight);
        return CLOUD_OK;
    }

    double self_average = 0.0;
    for (int i = 0; i < DIRECTIONS_SELF; i++) {
        float p_eye = eye ? phase_lookup(phase, glms_vec3_dot(b->self_dir[i], *eye)) : (float)(1.0 / (4.0 * CLOUD_PI));
        self_weight[i] = b->self_transmitted[i] * p_eye;
        self_average += (double)self_weight[i] * b->self_light_average[i];
    }
    const int h = b->half, m = size - 1, side = 2 * m + 1;
    /* offset z − y as an index into the basis' tables, split into z's and y's parts */
#define OFFSET(x, y, z) ((size_t)((x) + m) + (size_t)side * ((size_t)((y) + m) + (size_t)side * (size_t)((z) + m)))
    const int total = (int)cells;
#pragma omp parallel for schedule(dynamic, 8)
    for (int yi = 0; yi < total; yi++) {
        int yx = yi % size - h, yy = (yi / size) % size - h, yz = yi / (size * size) - h;
        double sum = 0.0;
        /* Intermediate voxels z ≠ c: leg-1 light leaves z towards c, direction out(z). */
        for (int zi = 0; zi < total; zi++) {
            double a = a1[zi];
            if (a == 0.0 || zi == total / 2) /* the centre, z = c, is below */
                continue;
            if (zi == yi) {
                sum += a * b->g_self * b->out_average[zi];
                continue;
            }
            int zx = zi % size - h, zy = (zi / size) % size - h, zz = zi / (size * size) - h;
            size_t v = OFFSET(zx - yx, zy - yy, zz - yz);
            sum += a * b->light_kernel[v] * phase_lookup(phase, glms_vec3_dot(b->unit[v], b->out[zi]));
        }
        /* Intermediate voxel z = c. */
        if (yi == total / 2) {
            sum += b->g_self * self_average;
        } else {
            vec3s u = b->out[yi];
            double directional = 0.0;
            for (int i = 0; i < DIRECTIONS_SELF; i++)
                directional += (double)self_weight[i] * phase_lookup(phase, glms_vec3_dot(u, b->self_dir[i]));
            sum += b->light_kernel[OFFSET(-yx, -yy, -yz)] * directional;
        }
        p->w3[yi] = (float)(albedo * sigma_p * sum);
    }
#undef OFFSET
    free(self_weight);
    free(a1);
    return CLOUD_OK;
}

CloudStatus pattern_compute_for_eye(ReferencePattern *p, const PatternBasis *b, vec3s eye, double albedo,
                                    Diagnostic *d)
{
    return compute_pattern(p, b, &eye, albedo, d);
}

CloudStatus pattern_compute_mean(ReferencePattern *p, const PatternBasis *b, double albedo, Diagnostic *d)
{
    return compute_pattern(p, b, NULL, albedo, d);
}

CloudStatus pattern_compute(ReferencePattern *p, const PhaseTable *phase, vec3s light, vec3s eye,
                            double sigma_p, double albedo, int size, int order, Diagnostic *d)
{
    memset(p, 0, sizeof *p);
    PatternBasis basis;
    CloudStatus status = pattern_basis_init(&basis, phase, light, sigma_p, size, order, d);
    if (status == CLOUD_OK)
        status = pattern_compute_for_eye(p, &basis, eye, albedo, d);
    pattern_basis_free(&basis);
    return status;
}

void pattern_free(ReferencePattern *p)
{
    if (!p)
        return;
    free(p->w2);
    free(p->w3);
    p->w2 = p->w3 = NULL;
}
