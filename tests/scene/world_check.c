/* world_check — closed forms of cloudscene's frames of one world (SPEC §10), on the 8-bit
 * frames of tests/scene/world_test.sh:
 *   world_check sky FRAME HEADING PITCH      the fixture's Preetham sky (turbidity 3, sun
 *       <1,-2,1>): each pixel whose ray looks more than 2° above the horizon and 10° away
 *       from the sun is the renderer's sky radiance in that direction (sky.h, as
 *       cloudrender evaluates it), tone-mapped, to within one code (8-bit rounding);
 *   world_check flat FRAME R G B             every pixel is the tone map of radiance R,G,B;
 *   world_check faces FRAME SCENE X Z EYE HEADING PITCH SR SG SB AR AG AB
 *       the scene's hilly terrain of albedo A under a uniform sky S and no sun, seen from the
 *       eye EYE above the ground at (X, Z) along HEADING and PITCH: each terrain pixel is the
 *       tone map of A·S·(1 + n_y)/2 + A·L̄·(1 − n_y)/2, n the normal of the triangle its
 *       centre's ray meets (a plane tilted by θ sees a uniform sky above the horizon with
 *       irradiance π·S·(1 + cos θ)/2, and below it the ground, of mean radiance L̄ =
 *       mean(A·S·(1 + n_y)/2) / (1 − A·mean (1 − n_y)/2) over the triangles): 99 % of the
 *       channels within one code, none off by more than 3 (pixels whose ray passes within a
 *       hundredth of a cell of an edge are not counted);
 *   world_check picture FRAME PICTURE.exr    the frame shows the picture (premultiplied, over
 *       black) tone-mapped: 99 % of the channels within one code, none off by more than 8
 *       (the billboard's texels are filtered at the frame's pixel centres);
 *   world_check inside FRAME MANIFEST X Y Z DX DY DZ   the eye deep inside the set's cloud,
 *       at X,Y,Z from its centre, looking along DX,DY,DZ: the frame's mean is the tone map
 *       of the baked source radiance the eye sees there (the inside field's, inside.h:
 *       along the line of sight, weighted by what each point scatters to the eye, times
 *       1 − e^{−τ} to the box's edge, the world behind being black) within 2 codes a
 *       channel, and no pixel strays from the mean by more than 4 (fog of that light is
 *       all the eye sees; off the axis the optical depth to the edge differs a little).
 *       The source at the point itself is printed beside it.
 *   world_check sunlit SIZE SPACING HEIGHT SEED ELEVATION AZIMUTH   the terrain's own
 *       shadows (world_terrain_sunlit) for a sun at ELEVATION and AZIMUTH (degrees, from +z
 *       towards +x): from each face's sample points a ray towards the sun tested exactly
 *       against every triangle gives the face's share in sunlight; of the faces turned to
 *       the sun (the others get none of its light whatever their share) 99.9 % must
 *       agree with the walked share and none be off by more than 1 of its 9 points. The
 *       share of faces in some shadow is printed, for the caller to check it is not none.
 * Exit 0 when it holds, 1 when not (with the worst pixel), 2 on a usage error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"
#include "inside.h"
#include "scene.h"
#include "sky.h"
#include "terrain.h"
#include "viewset_manifest.h"
#include "world.h"

#define PI 3.14159265358979323846

static int load(const char *path, int *w, int *h, unsigned char **rgba)
{
    Diagnostic d;
    if (image_read_png_bytes(path, w, h, rgba, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 0;
    }
    return 1;
}

/* cloudscene's camera (scene.c: glm_lookat, glm_perspective with a 60° vertical field of
 * view) looking along heading and pitch: the unit ray through the centre of pixel (x, y)
 * of a w × h frame, row 0 at the top. */
static void camera_ray(double heading_deg, double pitch_deg, int w, int h, int x, int y, double d[3])
{
    double hd = heading_deg * PI / 180.0, pt = pitch_deg * PI / 180.0;
    double f[3] = {sin(hd) * cos(pt), sin(pt), cos(hd) * cos(pt)};
    double r[3] = {-f[2], 0.0, f[0]}; /* f × y */
    double rl = sqrt(r[0] * r[0] + r[2] * r[2]);
    r[0] /= rl;
    r[2] /= rl;
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    double t = tan(PI / 6.0), aspect = (double)w / h;
    double nx = (2.0 * (x + 0.5) / w - 1.0) * t * aspect, ny = (1.0 - 2.0 * (y + 0.5) / h) * t;
    for (int a = 0; a < 3; a++)
        d[a] = f[a] + nx * r[a] + ny * u[a];
    double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int a = 0; a < 3; a++)
        d[a] /= dl;
}

static int check_sky(const char *frame, double heading_deg, double pitch_deg)
{
    int w, h;
    unsigned char *px;
    if (!load(frame, &w, &h, &px))
        return 2;
    RenderParams p;
    render_params_init(&p);
    p.sky = SKY_PREETHAM;
    p.sky_turbidity = 3.0;
    double l = sqrt(6.0);
    vec3s to_sun = {{(float)(-1.0 / l), (float)(2.0 / l), (float)(-1.0 / l)}};
    SkyModel sky;
    sky_model_init(&sky, &p, to_sun);
    int checked = 0, worst = 0, wx = 0, wy = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double d[3];
            camera_ray(heading_deg, pitch_deg, w, h, x, y, d);
            double cos_sun = d[0] * to_sun.raw[0] + d[1] * to_sun.raw[1] + d[2] * to_sun.raw[2];
            if (d[1] < sin(2.0 * PI / 180.0) || cos_sun > cos(10.0 * PI / 180.0))
                continue;
            double rgb[3];
            sky_radiance(&sky, (vec3s){{(float)d[0], (float)d[1], (float)d[2]}}, rgb);
            for (int c = 0; c < 3; c++) {
                int want = image_tonemap_byte(rgb[c], 0.0), got = px[4 * ((size_t)y * (size_t)w + (size_t)x) + (size_t)c];
                if (abs(want - got) > worst) {
                    worst = abs(want - got);
                    wx = x;
                    wy = y;
                }
            }
            checked++;
        }
    free(px);
    printf("sky: %d pixels checked, largest difference %d codes (at %d,%d)\n", checked, worst, wx, wy);
    return checked > w * h / 4 && worst <= 1 ? 0 : 1;
}

static int check_flat(const char *frame, const double radiance[3])
{
    int w, h;
    unsigned char *px;
    if (!load(frame, &w, &h, &px))
        return 2;
    int worst = 0;
    unsigned char want[3];
    for (int c = 0; c < 3; c++)
        want[c] = image_tonemap_byte(radiance[c], 0.0);
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        for (int c = 0; c < 3; c++) {
            int diff = abs((int)px[4 * i + (size_t)c] - (int)want[c]);
            worst = diff > worst ? diff : worst;
        }
    free(px);
    printf("flat: every pixel against <%d, %d, %d>: largest difference %d codes\n", want[0], want[1], want[2], worst);
    return worst <= 1 ? 0 : 1;
}

/* The ray o + t·d against the triangle (a, b, c): t > 0 and the barycentric coordinates'
 * smallest into *edge, or 0 when it misses. */
static double ray_triangle(const double o[3], const double d[3], const float *a, const float *b, const float *c,
                           double *edge)
{
    double e1[3], e2[3], s[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = b[k] - a[k];
        e2[k] = c[k] - a[k];
        s[k] = o[k] - a[k];
    }
    double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (fabs(det) < 1e-12)
        return 0.0;
    double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]};
    double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    double t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    if (u < 0.0 || v < 0.0 || u + v > 1.0 || t <= 0.0)
        return 0.0;
    *edge = fmin(fmin(u, v), 1.0 - u - v);
    return t;
}

/* world_check sunlit: world_terrain_sunlit against the terrain's own triangles. From each
 * of its sample points (world.h) a ray towards the sun is tested against every triangle
 * exactly; the walked shares must agree. The intersection is this file's ray_triangle,
 * kept apart from world.c's on purpose (duplicates reports the pair): the oracle must not
 * share a fault with what it checks, and it tests every triangle where world.c walks. */
static int check_sunlit(int size, double spacing, double height, unsigned seed, double elevation_deg,
                        double azimuth_deg)
{
    Terrain t;
    Diagnostic d;
    if (terrain_build(&t, size, spacing, height, seed, &d) != CLOUD_OK)
        return 2;
    double el = elevation_deg * PI / 180.0, az = azimuth_deg * PI / 180.0;
    double s[3] = {cos(el) * sin(az), sin(el), cos(el) * cos(az)};
    if (elevation_deg >= 90.0)
        s[0] = s[2] = 0.0, s[1] = 1.0;
    const int cells = size - 1;
    const size_t faces = 2 * (size_t)cells * (size_t)cells;
    float *share = malloc(faces * sizeof *share), *normals = malloc(3 * faces * sizeof *normals);
    if (!share || !normals) {
        free(share);
        free(normals);
        terrain_free(&t);
        return 2;
    }
    terrain_face_normals(&t, normals);
    world_terrain_sunlit(&t, normals, s, share);
    free(normals);
    size_t same = 0, shaded = 0, worst_face = 0, facing = 0;
    double worst = 0.0;
    for (size_t f = 0; f < faces; f++) {
        size_t cell = f / 2, i = cell % (size_t)cells, j = cell / (size_t)cells;
        size_t a = j * (size_t)size + i, b = a + 1, c = a + (size_t)size, e = c + 1;
        const float *p0 = t.position + 3 * (f % 2 == 0 ? a : e), *p1 = t.position + 3 * (f % 2 == 0 ? b : c),
                    *p2 = t.position + 3 * (f % 2 == 0 ? c : b);
        double e1[3], e2[3], n[3];
        for (int q = 0; q < 3; q++) {
            e1[q] = p1[q] - p0[q];
            e2[q] = p2[q] - p0[q];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * (n[1] < 0.0 ? -1.0 : 1.0);
        int lit = 0;
        for (int k = 0; k < WORLD_SUN_SAMPLES; k++) {
            double o[3];
            for (int q = 0; q < 3; q++)
                o[q] = p0[q] + world_sun_sample[k][0] * e1[q] + world_sun_sample[k][1] * e2[q] +
                       0.01 * spacing * n[q] / len;
            int blocked = 0;
            for (size_t g = 0; g < faces && !blocked && s[1] > 0.0; g++) {
                size_t cg = g / 2, ig = cg % (size_t)cells, jg = cg / (size_t)cells;
                size_t ga = jg * (size_t)size + ig, gb = ga + 1, gc = ga + (size_t)size, ge = gc + 1;
                double edge;
                blocked = ray_triangle(o, s, t.position + 3 * (g % 2 == 0 ? ga : ge),
                                       t.position + 3 * (g % 2 == 0 ? gb : gc),
                                       t.position + 3 * (g % 2 == 0 ? gc : gb), &edge) > 0.0;
            }
            lit += s[1] > 0.0 && !blocked;
        }
        /* a face turned from the sun gets none of its light whatever its share */
        if (!((n[0] * s[0] + n[1] * s[1] + n[2] * s[2]) / len > 0.0))
            continue;
        facing++;
        double want = (double)lit / WORLD_SUN_SAMPLES, diff = fabs(share[f] - want);
        same += diff < 1e-6;
        shaded += want < 1.0;
        if (diff > worst)
            worst = diff, worst_face = f;
    }
    double agree = facing ? (double)same / (double)facing : 1.0, dark = facing ? (double)shaded / (double)facing : 0.0;
    printf("sunlit: %zu of %zu faces turned to the sun, %.1f %% agree, %.1f %% in some shadow of the terrain, "
           "worst face %zu off by %.3f\n", facing, faces, 100.0 * agree, 100.0 * dark, worst_face, worst);
    free(share);
    terrain_free(&t);
    return agree >= 0.999 && worst <= 1.0 / WORLD_SUN_SAMPLES + 1e-6 ? 0 : 1;
}

static int check_faces(const char *frame, const char *scene_path, const double *camera, const double sky[3],
                       const double albedo[3])
{
    int w, h;
    unsigned char *px;
    if (!load(frame, &w, &h, &px))
        return 2;
    Scene scene;
    Diagnostic d;
    if (scene_load(&scene, scene_path, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        free(px);
        return 2;
    }
    const Terrain *terrain = &scene.terrain;
    const int n = terrain->size;
    double o[3] = {camera[0], terrain_height_at(terrain, (float)camera[0], (float)camera[1]) + camera[2], camera[1]};
    /* the ground's mean radiance, every bounce */
    size_t faces = 2 * (size_t)(n - 1) * (size_t)(n - 1);
    float *normals = malloc(3 * faces * sizeof *normals);
    if (!normals) {
        free(px);
        scene_free(&scene);
        return 2;
    }
    terrain_face_normals(terrain, normals);
    double up = 0.0, ground[3];
    for (size_t f = 0; f < faces; f++)
        up += normals[3 * f + 1];
    up /= (double)faces; /* mean n_y */
    free(normals);
    for (int c = 0; c < 3; c++)
        ground[c] = albedo[c] * sky[c] * (1.0 + up) / 2.0 / (1.0 - albedo[c] * (1.0 - up) / 2.0);
    size_t within = 0, total = 0;
    int worst = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double dir[3];
            camera_ray(camera[3], camera[4], w, h, x, y, dir);
            double nearest = 0.0, edge = 0.0, normal_y = 0.0;
            for (int j = 0; j + 1 < n; j++)
                for (int i = 0; i + 1 < n; i++) {
                    const float *a = terrain->position + 3 * ((size_t)j * (size_t)n + (size_t)i), *b = a + 3,
                                *c = a + 3 * n, *e = c + 3;
                    const float *tri[2][3] = {{a, b, c}, {e, c, b}};
                    for (int k = 0; k < 2; k++) {
                        double at_edge, hit = ray_triangle(o, dir, tri[k][0], tri[k][1], tri[k][2], &at_edge);
                        if (hit > 0.0 && (nearest == 0.0 || hit < nearest)) {
                            nearest = hit;
                            edge = at_edge;
                            double e1[3], e2[3];
                            for (int q = 0; q < 3; q++) {
                                e1[q] = tri[k][1][q] - tri[k][0][q];
                                e2[q] = tri[k][2][q] - tri[k][0][q];
                            }
                            double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                            e1[0] * e2[1] - e1[1] * e2[0]};
                            normal_y = fabs(cr[1]) / sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
                        }
                    }
                }
            if (nearest == 0.0 || edge < 0.01)
                continue;
            for (int c = 0; c < 3; c++) {
                int want = image_tonemap_byte(
                    albedo[c] * (sky[c] * (1.0 + normal_y) + ground[c] * (1.0 - normal_y)) / 2.0, 0.0);
                int diff = abs(want - (int)px[4 * ((size_t)y * (size_t)w + (size_t)x) + (size_t)c]);
                worst = diff > worst ? diff : worst;
                within += diff <= 1;
                total++;
            }
        }
    free(px);
    scene_free(&scene);
    printf("faces: %zu terrain channels, %.2f %% within one code of A·(S·(1 + n_y) + L̄·(1 − n_y))/2, largest "
           "difference %d codes\n",
           total / 3, total ? 100.0 * (double)within / (double)total : 0.0, worst);
    return total > (size_t)w * (size_t)h && (double)within >= 0.99 * (double)total && worst <= 3 ? 0 : 1;
}

static int check_picture(const char *frame, const char *picture)
{
    int w, h;
    unsigned char *px;
    if (!load(frame, &w, &h, &px))
        return 2;
    Image image;
    Diagnostic d;
    if (image_read(picture, &image, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        free(px);
        return 2;
    }
    if (image.width != w || image.height != h) {
        fprintf(stderr, "world_check: the frame is %dx%d, the picture %dx%d\n", w, h, image.width, image.height);
        free(px);
        image_free(&image);
        return 1;
    }
    size_t within = 0, total = 0;
    int worst = 0;
    double covered = 0.0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        covered += image.rgba[4 * i + 3] > 0.01f;
        for (int c = 0; c < 3; c++) {
            int want = image_tonemap_byte(image.rgba[4 * i + (size_t)c], 0.0), diff = abs(want - (int)px[4 * i + (size_t)c]);
            within += diff <= 1;
            worst = diff > worst ? diff : worst;
            total++;
        }
    }
    free(px);
    image_free(&image);
    double share = (double)within / (double)total;
    printf("picture: %.2f %% of the channels within one code, largest difference %d; the cloud covers %.1f %% of the frame\n",
           100.0 * share, worst, 100.0 * covered / ((double)w * h));
    return share >= 0.99 && worst <= 8 && covered > 0.02 * w * h ? 0 : 1;
}

static int check_inside(const char *frame, const char *manifest, const double at[3], const double dir[3])
{
    ViewSetManifest m;
    Diagnostic d;
    if (viewset_manifest_load(manifest, &m, &d) != CLOUD_OK) {
        diag_write(stderr, &d);
        return 2;
    }
    InsideField field;
    double size[3] = {m.grid_size[0], m.grid_size[1], m.grid_size[2]};
    if (!m.inside_path || inside_load(m.inside_path, m.inside_cells, size, &field, &d) != CLOUD_OK) {
        if (m.inside_path)
            diag_write(stderr, &d);
        else
            fprintf(stderr, "world_check: %s has no inside field\n", manifest);
        viewset_manifest_free(&m);
        return 2;
    }
    double here[3], rgb[3], sigma, tau;
    inside_sample(&field, at, here, &sigma);
    inside_fog_colour(&field, at, dir, rgb, &tau);
    inside_free(&field);
    viewset_manifest_free(&m);
    int w, h;
    unsigned char *px;
    if (!load(frame, &w, &h, &px))
        return 2;
    double mean[3] = {0.0, 0.0, 0.0};
    size_t n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            mean[c] += px[4 * i + (size_t)c] / (double)n;
    double worst_mean = 0.0, worst_pixel = 0.0;
    /* over a black world: what the fog lets through of the frame behind is black */
    for (int c = 0; c < 3; c++)
        rgb[c] *= 1.0 - exp(-tau);
    for (int c = 0; c < 3; c++) {
        double want = image_tonemap_byte(rgb[c], 0.0);
        worst_mean = fmax(worst_mean, fabs(mean[c] - want));
        for (size_t i = 0; i < n; i++)
            worst_pixel = fmax(worst_pixel, fabs(px[4 * i + (size_t)c] - mean[c]));
    }
    free(px);
    printf("inside: sigma %.4g, source here <%.4g, %.4g, %.4g>, along the line of sight (tau %.3g to the "
           "box's edge) <%.4g, %.4g, %.4g>, tone-mapped <%d, %d, %d>; the frame's mean <%.2f, %.2f, %.2f> is off "
           "by %.2f codes, its pixels stray from it by %.2f\n",
           sigma, here[0], here[1], here[2], tau, rgb[0], rgb[1], rgb[2], image_tonemap_byte(rgb[0], 0.0),
           image_tonemap_byte(rgb[1], 0.0), image_tonemap_byte(rgb[2], 0.0), mean[0], mean[1], mean[2], worst_mean,
           worst_pixel);
    return worst_mean <= 2.0 && worst_pixel <= 4.0 && sigma > 0.0 && tau > 1.0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc == 10 && strcmp(argv[1], "inside") == 0) {
        double at[3] = {atof(argv[4]), atof(argv[5]), atof(argv[6])}, dir[3] = {atof(argv[7]), atof(argv[8]), atof(argv[9])};
        double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        if (!(len > 0.0))
            return 2;
        for (int a = 0; a < 3; a++)
            dir[a] /= len;
        return check_inside(argv[2], argv[3], at, dir);
    }
    if (argc == 5 && strcmp(argv[1], "sky") == 0)
        return check_sky(argv[2], atof(argv[3]), atof(argv[4]));
    if (argc == 6 && strcmp(argv[1], "flat") == 0) {
        double r[3] = {atof(argv[3]), atof(argv[4]), atof(argv[5])};
        return check_flat(argv[2], r);
    }
    if (argc == 15 && strcmp(argv[1], "faces") == 0) {
        double camera[5], sky[3], albedo[3];
        for (int k = 0; k < 5; k++)
            camera[k] = atof(argv[4 + k]);
        for (int k = 0; k < 3; k++) {
            sky[k] = atof(argv[9 + k]);
            albedo[k] = atof(argv[12 + k]);
        }
        return check_faces(argv[2], argv[3], camera, sky, albedo);
    }
    if (argc == 4 && strcmp(argv[1], "picture") == 0)
        return check_picture(argv[2], argv[3]);
    if (argc == 8 && strcmp(argv[1], "sunlit") == 0)
        return check_sunlit(atoi(argv[2]), atof(argv[3]), atof(argv[4]), (unsigned)atoi(argv[5]), atof(argv[6]),
                            atof(argv[7]));
    fputs("Usage: world_check sky FRAME HEADING PITCH | flat FRAME R G B | picture FRAME PICTURE.exr\n"
          "       | faces FRAME SCENE X Z EYE HEADING PITCH SR SG SB AR AG AB\n"
          "       | inside FRAME MANIFEST X Y Z DX DY DZ\n"
          "       | sunlit SIZE SPACING HEIGHT SEED ELEVATION AZIMUTH\n", stderr);
    return 2;
}
