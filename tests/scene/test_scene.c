/* test_scene — the fly-through's state without GL (SPEC §8): the terrain's heights and
 * normals against the thesis' formula and a hand computation, the pictures' weights
 * (sum, continuity round a cloud, which view wins where), and the motion (frame-rate
 * independence, F1 moves the clouds, the pitch's clamp), and the sky box's texture
 * coordinates on each cube face against the cube map's directions, the depth pictures'
 * filling, the light correction's line and factor, and the clouds' layer's composite
 * against closed forms.
 * Usage: test_scene WORLD.scene   (the fixture of tests/scene/make_fixture.sh: terrain
 * size 33 spacing 16 height 20 seed 1; cloud 0 at <256, 220, 256> with 8 views 45° apart
 * from azimuth 180°, elevation 0, and pictures from below and above)
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../unit/check.h"
#include "scene.h"
#include "world.h"

#define PI 3.14159265358979323846

static const float *point(const Terrain *t, int i, int j)
{
    return t->position + 3 * ((size_t)j * (size_t)t->size + (size_t)i);
}

/* the unit normal of triangle a b c, turned to y > 0, in double */
static void normal_of(const float *a, const float *b, const float *c, double out[3])
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), s = n[1] < 0.0 ? -1.0 : 1.0;
    for (int k = 0; k < 3; k++)
        out[k] = s * n[k] / len;
}

static void test_terrain(const Scene *s)
{
    const Terrain *t = &s->terrain;
    CHECK(t->size == 33);
    CHECK_NEAR(t->spacing, 16.0, 0.0);
    CHECK_NEAR(terrain_extent(t), 512.0, 0.0);
    int counts[5] = {0, 0, 0, 0, 0}, checked = 0;
    for (int j = 0; j < t->size; j++)
        for (int i = 0; i < t->size; i++) {
            const float *p = point(t, i, j);
            CHECK_NEAR(p[0], i * 16.0, 1e-4);
            CHECK_NEAR(p[2], j * 16.0, 1e-4);
            double base = 20.0 * 0.5 * sin(i / 2.0) * cos(j / 2.0);
            if (fabs(base) < 0.5) { /* too flat to tell z apart */
                CHECK(fabs(p[1]) <= 2.0 * fabs(base) + 1e-4);
                continue;
            }
            double z = (p[1] / base - 1.0) * 4.0; /* h = base·(z/4 + 1) */
            int zi = (int)lround(z);
            CHECK(zi >= 0 && zi <= 4);
            CHECK_NEAR(z, zi, 1e-3);
            if (zi >= 0 && zi <= 4)
                counts[zi]++;
            checked++;
        }
    CHECK(checked > 800);
    for (int k = 0; k < 5; k++) /* every z of 0..4 occurs (seeded stream, ~1/5 each) */
        CHECK(counts[k] > checked / 10);
    for (int k = 0; k < t->size * t->size; k++) {
        const float *n = t->normal + 3 * k;
        CHECK_NEAR(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
        CHECK(n[1] > 0.0f);
    }
    /* an interior vertex: its 6 triangles, those with the right angle there weighted twice */
    for (int sample = 0; sample < 3; sample++) {
        int i = 5 + 7 * sample, j = 9 + 5 * sample;
        double sum[3] = {0, 0, 0}, n[3];
        struct {
            int a[2], b[2], c[2], w;
        } tris[6] = {
            {{i, j}, {i + 1, j}, {i, j + 1}, 2},         /* cell (i,j), A: right angle here */
            {{i - 1, j}, {i, j}, {i - 1, j + 1}, 1},     /* cell (i-1,j), A */
            {{i, j + 1}, {i - 1, j + 1}, {i, j}, 1},     /* cell (i-1,j), B */
            {{i, j - 1}, {i + 1, j - 1}, {i, j}, 1},     /* cell (i,j-1), A */
            {{i + 1, j}, {i, j}, {i + 1, j - 1}, 1},     /* cell (i,j-1), B */
            {{i, j}, {i, j - 1}, {i - 1, j}, 2},         /* cell (i-1,j-1), B: right angle here */
        };
        for (int k = 0; k < 6; k++) {
            normal_of(point(t, tris[k].a[0], tris[k].a[1]), point(t, tris[k].b[0], tris[k].b[1]),
                      point(t, tris[k].c[0], tris[k].c[1]), n);
            for (int a = 0; a < 3; a++)
                sum[a] += tris[k].w * n[a];
        }
        double len = sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
        const float *got = t->normal + 3 * ((size_t)j * (size_t)t->size + (size_t)i);
        for (int a = 0; a < 3; a++)
            CHECK_NEAR(got[a], sum[a] / len, 2e-5);
    }
}

/* every picture's weight for the current viewer: views 0..n-1, then below, then above */
static void weights(const Scene *s, size_t cloud, double *w, size_t n)
{
    int k0, k1, below;
    double w0, w1, v;
    scene_cloud_weights(s, cloud, &k0, &k1, &w0, &w1, &v, &below);
    for (size_t k = 0; k < n + 2; k++)
        w[k] = 0.0;
    CHECK(k0 >= 0 && (size_t)k0 < n && k1 >= 0 && (size_t)k1 < n);
    w[k0] += w0;
    w[k1] += w1;
    w[below ? n : n + 1] += v;
    CHECK(w0 >= 0.0 && w1 >= 0.0 && v >= 0.0 && v <= 1.0);
    CHECK_NEAR(w0 + w1 + v, 1.0, 1e-12);
}

/* the viewer at azimuth az (degrees, from +z towards +x, of the cloud-to-eye direction),
 * horizontal distance r, eye height such that the eye is dy above the cloud's centre */
static void place(Scene *s, size_t cloud, double az, double r, double dy)
{
    double p[3];
    scene_cloud_position(s, cloud, p);
    s->viewer.x = p[0] + r * sin(az * PI / 180.0);
    s->viewer.z = p[2] + r * cos(az * PI / 180.0);
    s->viewer.eye_height = 0.0;
    float eye[3];
    scene_eye(s, eye);
    s->viewer.eye_height = p[1] + dy - eye[1];
}

static void test_weights(Scene *s)
{
    enum { N = 8 };
    double w[N + 2], prev[N + 2], largest = 0.0;
    /* round the cloud in 0.5° steps, the eye 10 below its centre: every weight moves smoothly */
    for (int step = 0; step <= 720; step++) {
        place(s, 0, 0.5 * step, 100.0, -10.0);
        weights(s, 0, w, N);
        if (step > 0)
            for (int k = 0; k < N + 2; k++)
                largest = fmax(largest, fabs(w[k] - prev[k]));
        memcpy(prev, w, sizeof w);
    }
    /* 0.5° of 45° moves a view's weight by 1/90 ≈ 0.011 */
    CHECK(largest <= 0.02);
    CHECK(largest > 0.005); /* and the weights did move */
    /* the same walk, the eye keeping its height above the hilly ground */
    for (int step = 0; step <= 720; step++) {
        double p[3];
        scene_cloud_position(s, 0, p);
        s->viewer.x = p[0] + 120.0 * sin(0.5 * step * PI / 180.0);
        s->viewer.z = p[2] + 120.0 * cos(0.5 * step * PI / 180.0);
        s->viewer.eye_height = 200.0;
        weights(s, 0, w, N);
        if (step > 0)
            for (int k = 0; k < N + 2; k++)
                CHECK(fabs(w[k] - prev[k]) <= 0.02);
        memcpy(prev, w, sizeof w);
    }
    /* at view k's azimuth (180° + 45°·k) and elevation (0), view k has all the weight */
    for (int k = 0; k < N; k++) {
        place(s, 0, fmod(180.0 + 45.0 * k, 360.0), 100.0, 0.0);
        weights(s, 0, w, N);
        CHECK_NEAR(w[k], 1.0, 1e-4);
    }
    /* halfway between two views at their elevation: half each */
    place(s, 0, 202.5, 100.0, 0.0);
    weights(s, 0, w, N);
    CHECK_NEAR(w[0], 0.5, 1e-4);
    CHECK_NEAR(w[1], 0.5, 1e-4);
    /* straight under the cloud: the view from below alone; straight above: from above */
    place(s, 0, 0.0, 0.0, -150.0);
    weights(s, 0, w, N);
    CHECK_NEAR(w[N], 1.0, 1e-12);
    place(s, 0, 0.0, 0.0, 150.0);
    weights(s, 0, w, N);
    CHECK_NEAR(w[N + 1], 1.0, 1e-12);
    /* 45° below: halfway between the side views (elevation 0) and the view from below */
    place(s, 0, 180.0, 100.0, -100.0);
    weights(s, 0, w, N);
    CHECK_NEAR(w[N], 0.5, 1e-4);
    CHECK_NEAR(w[0], 0.5, 1e-4);
}

static void run(Scene *s, int key, double seconds, int steps)
{
    int held[KEY_COUNT] = {0};
    if (key >= 0)
        held[key] = 1;
    for (int i = 0; i < steps; i++)
        scene_update(s, held, seconds / steps);
}

static void test_motion(Scene *s)
{
    Viewer start = {100.0, 120.0, 50.0, 30.0, 5.0};
    double x30, z30;
    s->viewer = start;
    run(s, KEY_FORWARD, 1.0, 30);
    x30 = s->viewer.x;
    z30 = s->viewer.z;
    s->viewer = start;
    run(s, KEY_FORWARD, 1.0, 120);
    CHECK_NEAR(s->viewer.x, x30, 1e-9);
    CHECK_NEAR(s->viewer.z, z30, 1e-9);
    CHECK_NEAR(s->viewer.x, 100.0 + SCENE_MOVE_PER_S * sin(30.0 * PI / 180.0), 1e-9);
    CHECK_NEAR(s->viewer.z, 120.0 + SCENE_MOVE_PER_S * cos(30.0 * PI / 180.0), 1e-9);
    CHECK_NEAR(s->viewer.heading_deg, 30.0, 1e-12);
    CHECK_NEAR(s->viewer.eye_height, 50.0, 0.0);
    /* turning: frame-rate independent as well */
    s->viewer = start;
    run(s, KEY_TURN_LEFT, 0.5, 15);
    double h15 = s->viewer.heading_deg;
    s->viewer = start;
    run(s, KEY_TURN_LEFT, 0.5, 60);
    CHECK_NEAR(s->viewer.heading_deg, h15, 1e-9);

    /* F1 for t seconds: every cloud −60·t in x, nothing else */
    double before[2][3], after[3];
    for (size_t c = 0; c < s->cloud_count && c < 2; c++)
        scene_cloud_position(s, c, before[c]);
    s->viewer = start;
    s->shadow_dirty = 0;
    run(s, KEY_CLOUDS_WEST, 0.7, 21);
    CHECK(s->shadow_dirty);
    for (size_t c = 0; c < s->cloud_count && c < 2; c++) {
        scene_cloud_position(s, c, after);
        CHECK_NEAR(after[0], before[c][0] - SCENE_CLOUD_MOVE_PER_S * 0.7, 1e-9);
        CHECK_NEAR(after[1], before[c][1], 0.0);
        CHECK_NEAR(after[2], before[c][2], 0.0);
    }
    CHECK_NEAR(s->viewer.x, start.x, 0.0);
    run(s, KEY_CLOUDS_EAST, 0.7, 7); /* and F2 brings them back */
    scene_cloud_position(s, 0, after);
    CHECK_NEAR(after[0], before[0][0], 1e-9);

    /* the pitch stops at ±89° */
    s->viewer = start;
    run(s, KEY_LOOK_UP, 10.0, 300);
    CHECK_NEAR(s->viewer.pitch_deg, 89.0, 0.0);
    run(s, KEY_LOOK_DOWN, 10.0, 300);
    CHECK_NEAR(s->viewer.pitch_deg, -89.0, 0.0);
    run(s, KEY_LOOK_UP, 1.0, 30);
    CHECK_NEAR(s->viewer.pitch_deg, -89.0 + SCENE_PITCH_DEG_PER_S, 1e-9);
}

/* world_cube_coords inverts world_cube_direction on every face (the sky box draws each
 * face with its own 2D texture at these coordinates: they must be the cube map's), and a
 * direction's face is the one whose axis is its largest component. */
static void test_cube_coords(void)
{
    static const int axis[6] = {0, 0, 1, 1, 2, 2};
    double worst = 0.0;
    for (int face = 0; face < 6; face++)
        for (int i = 0; i <= 8; i++)
            for (int j = 0; j <= 8; j++) {
                double s = i / 8.0, t = j / 8.0 * 0.9 + 0.03, dir[3], s2, t2;
                world_cube_direction(face, s, t, dir);
                double scaled[3] = {3.0 * dir[0], 3.0 * dir[1], 3.0 * dir[2]}; /* any length */
                world_cube_coords(face, scaled, &s2, &t2);
                worst = fmax(worst, fmax(fabs(s2 - s), fabs(t2 - t)));
                double major = fabs(dir[axis[face]]);
                CHECK(major >= fabs(dir[0]) - 1e-12 && major >= fabs(dir[1]) - 1e-12 && major >= fabs(dir[2]) - 1e-12);
                CHECK((dir[axis[face]] > 0.0) == (face % 2 == 0));
            }
    CHECK(worst < 1e-12);
}

/* scene_depth_fill_empty: known cells keep their depth; a pass reads only the cells known
 * before it (between a 2 and an 8 the middle column is their mean 5, the corners beside
 * one of them its depth); one known cell spreads to all; an empty picture stays 0. */
static void test_depth_fill(void)
{
    float depth[9] = {0, 0, 0, 2, 0, 8, 0, 0, 0};
    unsigned char known[9] = {0, 0, 0, 1, 0, 1, 0, 0, 0};
    scene_depth_fill_empty(depth, known, 3);
    static const float want[9] = {2, 5, 8, 2, 5, 8, 2, 5, 8};
    for (int i = 0; i < 9; i++) {
        CHECK_NEAR(depth[i], want[i], 1e-6);
        CHECK(known[i] == 1);
    }
    float big[7 * 7] = {0};
    unsigned char big_known[7 * 7] = {0};
    big[0] = -3.5f;
    big_known[0] = 1;
    scene_depth_fill_empty(big, big_known, 7);
    for (int i = 0; i < 49; i++)
        CHECK_NEAR(big[i], -3.5, 1e-6);
    float none[4] = {0};
    unsigned char none_known[4] = {0};
    scene_depth_fill_empty(none, none_known, 2);
    for (int i = 0; i < 4; i++)
        CHECK(none[i] == 0.0f && none_known[i] == 0);
}

/* The light correction's two parts. scene_line_on_sphere: from an eye on the sphere the
 * line meets it at the eye, whatever the point; from a far eye the line through a point
 * 300 off the axis of a sphere of 700 meets it at (3/7, 0, √(1 − 9/49)); from an eye
 * inside, beyond the eye; no point outside. scene_light_factor: 1 for equal lights and
 * for none, (line + floor)/(central + floor) between, held within [1/2, 2]. */
static void test_light_correction(void)
{
    const double centre[3] = {1, 2, 3}, R = 700;
    double dir[3];
    double on[3] = {centre[0] + 0.6 * R, centre[1], centre[2] + 0.8 * R}, near[3] = {11, -18, 8};
    CHECK(scene_line_on_sphere(centre, R, near, on, dir));
    CHECK_NEAR(dir[0], 0.6, 1e-12);
    CHECK_NEAR(dir[1], 0.0, 1e-12);
    CHECK_NEAR(dir[2], 0.8, 1e-12);
    double off_axis[3] = {centre[0] + 300, centre[1], centre[2]}, far[3] = {off_axis[0], off_axis[1], off_axis[2] + 1e7};
    CHECK(scene_line_on_sphere(centre, R, off_axis, far, dir));
    CHECK_NEAR(dir[0], 3.0 / 7.0, 1e-12);
    CHECK_NEAR(dir[1], 0.0, 1e-12);
    CHECK_NEAR(dir[2], sqrt(1.0 - 9.0 / 49.0), 1e-12);
    double inside[3] = {centre[0], centre[1] + 100, centre[2]};
    CHECK(scene_line_on_sphere(centre, R, centre, inside, dir));
    CHECK_NEAR(dir[0], 0.0, 1e-12);
    CHECK_NEAR(dir[1], 1.0, 1e-12);
    CHECK_NEAR(dir[2], 0.0, 1e-12);
    double outside[3] = {centre[0] + 2 * R, centre[1], centre[2]};
    CHECK(!scene_line_on_sphere(centre, R, outside, far, dir));
    CHECK(!scene_line_on_sphere(centre, R, near, near, dir));
    const double fl = SCENE_LIGHT_FLOOR;
    CHECK_NEAR(scene_light_factor(0.37, 0.37), 1.0, 1e-15);
    CHECK_NEAR(scene_light_factor(0.0, 0.0), 1.0, 1e-15);
    CHECK_NEAR(scene_light_factor(0.2, 0.3), (0.2 + fl) / (0.3 + fl), 1e-15);
    CHECK_NEAR(scene_light_factor(0.3, 0.2), (0.3 + fl) / (0.2 + fl), 1e-15);
    CHECK_NEAR(scene_light_factor(5.0, 0.1), 2.0, 1e-15);
    CHECK_NEAR(scene_light_factor(0.0, 5.0), 0.5, 1e-15);
}

/* world_composite_tonemap against closed forms, frames of 7 × 5 over layers of 4 × 3 (odd
 * sizes: the layer is (n + 1)/2, the last texel doubled at the edge). An empty layer gives
 * world_tonemap_half's bytes; a uniform layer (C, A) gives tone(C + (1 − A)·L) at every
 * pixel; one texel of colour and alpha 1 gives its bilinear weight at each pixel, the
 * tent max(0, 1 − |u − 1|)·max(0, 1 − |v − 1|), where pixel x of 7 falls at texel
 * u = (x + ½)·4/7 − ½ (held at 0 before the first texel's centre), and so for rows. */
static void test_composite(void)
{
    enum { W = 7, H = 5, LW = 4, LH = 3 };
    static ToneTable table;
    world_tone_table(0.0, &table);
    uint16_t frame[W * H * 4];
    for (int i = 0; i < W * H * 4; i++)
        frame[i] = (uint16_t)(0x2c00 + 37 * i); /* halves from 1/16 upwards */
    float layer[LW * LH * 4];
    unsigned char got[W * H * 4], want[W * H * 4];
    memset(layer, 0, sizeof layer);
    world_tonemap_half(&table, frame, W * H, want);
    world_composite_tonemap(&table, frame, W, H, layer, LW, LH, got);
    CHECK(memcmp(got, want, sizeof got) == 0);

    const float C[3] = {0.3f, 0.5f, 0.9f}, A = 0.6f;
    for (int i = 0; i < LW * LH; i++) {
        memcpy(layer + 4 * i, C, sizeof C);
        layer[4 * i + 3] = A;
    }
    world_composite_tonemap(&table, frame, W, H, layer, LW, LH, got);
    int uniform_ok = 1;
    for (int i = 0; i < W * H; i++)
        for (int c = 0; c < 3; c++) {
            float l = C[c] + (1.0f - A) * world_half_to_float(frame[4 * i + c]);
            uniform_ok &= got[4 * i + c] == world_tone_lookup(&table, l) && got[4 * i + 3] == 255;
        }
    CHECK(uniform_ok);

    /* one texel (1, 1) of colour 1 and alpha 1 over a black frame: each pixel's red is the
     * texel's bilinear weight there, tone-mapped */
    memset(layer, 0, sizeof layer);
    memset(frame, 0, sizeof frame);
    for (int c = 0; c < 4; c++)
        layer[4 * (1 * LW + 1) + c] = 1.0f;
    world_composite_tonemap(&table, frame, W, H, layer, LW, LH, got);
    int weights_ok = 1;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double u = (x + 0.5) * LW / W - 0.5, v = (y + 0.5) * LH / H - 0.5;
            u = u < 0 ? 0 : u;
            v = v < 0 ? 0 : v;
            double wx = fabs(u - 1.0) < 1.0 ? 1.0 - fabs(u - 1.0) : 0.0;
            double wy = fabs(v - 1.0) < 1.0 ? 1.0 - fabs(v - 1.0) : 0.0;
            unsigned char expect = world_tone_lookup(&table, (float)(wx * wy));
            weights_ok &= got[4 * (y * W + x)] == expect;
            if (got[4 * (y * W + x)] != expect)
                fprintf(stderr, "composite: pixel %d,%d: %d, want %d (weight %g)\n", x, y, got[4 * (y * W + x)],
                        expect, wx * wy);
        }
    CHECK(weights_ok);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fputs("Usage: test_scene WORLD.scene\n", stderr);
        return 2;
    }
    Diagnostic d;
    diag_clear(&d);
    Scene s;
    if (scene_load(&s, argv[1], &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 1;
    }
    CHECK(s.cloud_count == 2);
    test_terrain(&s);
    test_weights(&s);
    test_motion(&s);
    test_cube_coords();
    test_depth_fill();
    test_light_correction();
    test_composite();
    scene_free(&s);
    CHECK_DONE();
}
