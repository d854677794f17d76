/* world_check — closed forms of cloudscene's frames of one world (SPEC §10), on the 8-bit
 * frames of tests/scene/world_test.sh:
 *   world_check sky FRAME HEADING PITCH      the fixture's Preetham sky (turbidity 3, sun
 *       <1,-2,1>): each pixel whose ray looks more than 2° above the horizon and 10° away
 *       from the sun is the renderer's sky radiance in that direction (sky.h, as
 *       cloudrender evaluates it), tone-mapped, to within one code (8-bit rounding);
 *   world_check flat FRAME R G B             every pixel is the tone map of radiance R,G,B;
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
 * Exit 0 when it holds, 1 when not (with the worst pixel), 2 on a usage error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"
#include "inside.h"
#include "sky.h"
#include "viewset_manifest.h"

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
    /* cloudscene's camera: 60° vertical field of view, looking along heading and pitch */
    double hd = heading_deg * PI / 180.0, pt = pitch_deg * PI / 180.0;
    double f[3] = {sin(hd) * cos(pt), sin(pt), cos(hd) * cos(pt)};
    double r[3] = {f[1] * 0.0 - f[2] * 1.0, f[2] * 0.0 - f[0] * 0.0, f[0] * 1.0 - f[1] * 0.0}; /* f × y */
    double rl = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int a = 0; a < 3; a++)
        r[a] /= rl;
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    double t = tan(PI / 6.0), aspect = (double)w / h;
    int checked = 0, worst = 0, wx = 0, wy = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double nx = (2.0 * (x + 0.5) / w - 1.0) * t * aspect, ny = (1.0 - 2.0 * (y + 0.5) / h) * t, d[3];
            for (int a = 0; a < 3; a++)
                d[a] = f[a] + nx * r[a] + ny * u[a];
            double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int a = 0; a < 3; a++)
                d[a] /= dl;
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
    if (argc == 4 && strcmp(argv[1], "picture") == 0)
        return check_picture(argv[2], argv[3]);
    fputs("Usage: world_check sky FRAME HEADING PITCH | flat FRAME R G B | picture FRAME PICTURE.exr\n"
          "       | inside FRAME MANIFEST X Y Z DX DY DZ\n", stderr);
    return 2;
}
