/* terrain.c — heights and weighted normals (see terrain.h). */
#include "terrain.h"

#include <math.h>
#include <stdlib.h>

#include "random.h"

static void triangle_normal(const float *a, const float *b, const float *c, float out[3])
{
    float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    out[0] = u[1] * v[2] - u[2] * v[1];
    out[1] = u[2] * v[0] - u[0] * v[2];
    out[2] = u[0] * v[1] - u[1] * v[0];
    float len = sqrtf(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
    float sign = out[1] < 0.0f ? -1.0f : 1.0f; /* thesis: the y component is positive */
    for (int a_ = 0; a_ < 3; a_++)
        out[a_] = len > 0.0f ? sign * out[a_] / len : (a_ == 1 ? 1.0f : 0.0f);
}

/* The normals of cell (i, j)'s two triangles (terrain.h): A = (i,j)(i+1,j)(i,j+1), its right
 * angle at (i,j), and B = (i+1,j+1)(i,j+1)(i+1,j), its right angle at (i+1,j+1). */
static void cell_normals(const Terrain *t, int i, int j, float a[3], float b[3])
{
    const float *p = t->position + 3 * ((size_t)j * (size_t)t->size + (size_t)i), *right = p + 3,
                *up = p + 3 * t->size, *far = up + 3;
    triangle_normal(p, right, up, a);
    triangle_normal(far, up, right, b);
}

CloudStatus terrain_build(Terrain *t, int size, double spacing, double height_scale, uint32_t seed,
                          Diagnostic *d)
{
    t->size = size;
    t->spacing = (float)spacing;
    size_t points = (size_t)size * (size_t)size;
    t->position = malloc(points * 3 * sizeof *t->position);
    t->normal = calloc(points * 3, sizeof *t->normal);
    if (!t->position || !t->normal) {
        terrain_free(t);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory for the terrain");
    }
    Random rng;
    random_seed(&rng, seed, 0x7e77a1u);
    for (int j = 0; j < size; j++)
        for (int i = 0; i < size; i++) {
            float *p = t->position + 3 * ((size_t)j * (size_t)size + (size_t)i);
            int z = (int)(random_next_u32(&rng) % 5u);
            p[0] = (float)(i * spacing);
            p[1] = (float)(height_scale * 0.5 * sin(i / 2.0) * cos(j / 2.0) * (z / 4.0 + 1.0));
            p[2] = (float)(j * spacing);
        }
#define N(i, j) (t->normal + 3 * ((size_t)(j) * (size_t)size + (size_t)(i)))
    for (int j = 0; j + 1 < size; j++)
        for (int i = 0; i + 1 < size; i++) {
            float na[3], nb[3];
            cell_normals(t, i, j, na, nb);
            for (int a = 0; a < 3; a++) {
                N(i, j)[a] += 2.0f * na[a];
                N(i + 1, j)[a] += na[a] + nb[a];
                N(i, j + 1)[a] += na[a] + nb[a];
                N(i + 1, j + 1)[a] += 2.0f * nb[a];
            }
        }
    for (size_t k = 0; k < points; k++) {
        float *n = t->normal + 3 * k;
        float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0.0f)
            for (int a = 0; a < 3; a++)
                n[a] /= len;
        else
            n[1] = 1.0f;
    }
#undef N
    return CLOUD_OK;
}

void terrain_face_normals(const Terrain *t, float *normals)
{
    const int n = t->size;
    for (int j = 0; j + 1 < n; j++)
        for (int i = 0; i + 1 < n; i++) {
            float *out = normals + 6 * ((size_t)j * (size_t)(n - 1) + (size_t)i);
            cell_normals(t, i, j, out, out + 3);
        }
}

void terrain_free(Terrain *t)
{
    if (!t)
        return;
    free(t->position);
    free(t->normal);
    t->position = t->normal = NULL;
}

float terrain_height_at(const Terrain *t, float x, float z)
{
    float u = x / t->spacing, v = z / t->spacing, hi = (float)(t->size - 1);
    /* written so that a NaN clamps to 0 too: no float reaches the index unclamped */
    u = !(u >= 0.0f) ? 0.0f : (u > hi ? hi : u);
    v = !(v >= 0.0f) ? 0.0f : (v > hi ? hi : v);
    int i = (int)u, j = (int)v;
    if (i >= t->size - 1)
        i = t->size - 2;
    if (j >= t->size - 1)
        j = t->size - 2;
    float fu = u - (float)i, fv = v - (float)j;
    const float *p00 = t->position + 3 * ((size_t)j * (size_t)t->size + (size_t)i);
    float h00 = p00[1], h10 = p00[4], h01 = p00[3 * t->size + 1], h11 = p00[3 * t->size + 4];
    /* the cell's two triangles meet on the diagonal (i+1,j)–(i,j+1) */
    if (fu + fv <= 1.0f)
        return h00 + fu * (h10 - h00) + fv * (h01 - h00);
    return h11 + (1.0f - fu) * (h01 - h11) + (1.0f - fv) * (h10 - h11);
}
