/* test_image — images and their files (image.h): exact EXR round trips, PNG within its
 * quantisation, EXR files of other pixel types and layouts written here with
 * OpenEXRCore, the tone curve at known points, differences computed by hand, and
 * failures that report and leave no file behind or damaged.
 */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openexr.h>

#include "check.h"
#include "image.h"

static const double PI = 3.14159265358979323846;

/* The scratch folder of this run, made by mkdtemp and removed at the end. */
static char work[256];

static const char *in_work(const char *name)
{
    static char buf[4][512];
    static int next = 0;
    char *p = buf[next++ % 4];
    snprintf(p, sizeof buf[0], "%s/%s", work, name);
    return p;
}

static int temp_files_left(void)
{
    DIR *dir = opendir(work);
    int n = 0;
    if (!dir)
        return -1;
    for (struct dirent *e; (e = readdir(dir)) != NULL;)
        if (strstr(e->d_name, ".tmp-"))
            n++;
    closedir(dir);
    return n;
}

static void remove_work(void)
{
    DIR *dir = opendir(work);
    if (!dir)
        return;
    for (struct dirent *e; (e = readdir(dir)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        const char *p = in_work(e->d_name);
        if (remove(p) != 0)
            rmdir(p);
    }
    closedir(dir);
    rmdir(work);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int write_bytes(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    size_t put = fwrite(data, 1, n, f);
    return fclose(f) == 0 && put == n;
}

/* The whole file, malloc'ed; NULL when unreadable. */
static unsigned char *read_bytes(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    unsigned char *data = NULL;
    size_t cap = 0, len = 0;
    for (;;) {
        if (len == cap) {
            cap = cap ? 2 * cap : 4096;
            unsigned char *grown = realloc(data, cap);
            if (!grown) {
                free(data);
                fclose(f);
                return NULL;
            }
            data = grown;
        }
        size_t got = fread(data + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    fclose(f);
    *n = len;
    return data;
}

static int same_file_bytes(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    unsigned char *da = read_bytes(a, &na), *db = read_bytes(b, &nb);
    int same = da && db && na == nb && memcmp(da, db, na) == 0;
    free(da);
    free(db);
    return same;
}

static int file_holds(const char *path, const char *text)
{
    size_t n = 0;
    unsigned char *data = read_bytes(path, &n);
    int same = data && n == strlen(text) && memcmp(data, text, n) == 0;
    free(data);
    return same;
}

/* A reproducible pseudo-random float in [0, 1) (a 32-bit LCG's high bits). */
static float next_random(uint32_t *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (float)(*state >> 8) / 16777216.0f;
}

static void fill_noise(Image *image, uint32_t seed)
{
    size_t n = (size_t)image->width * (size_t)image->height * 4;
    for (size_t i = 0; i < n; i++)
        image->rgba[i] = next_random(&seed) * 8.0f;
}

static void set_pixel(Image *image, int x, int y, float r, float g, float b, float a)
{
    float *p = image_pixel(image, x, y);
    p[0] = r;
    p[1] = g;
    p[2] = b;
    p[3] = a;
}

/* ---------------------------------------------------------------------------------- */

static void test_create(void)
{
    Diagnostic d;
    Image image;
    CHECK(image_create(&image, 0, 5, &d) == CLOUD_ERR_VALUE);
    CHECK(image.rgba == NULL && image.width == 0);
    CHECK(image_create(&image, 4, -1, &d) == CLOUD_ERR_VALUE);
    CHECK(image_create(&image, 16385, 1, &d) == CLOUD_ERR_LIMIT);
    CHECK_STR(d.message, "image size 16385 x 1 is beyond the limit of 16384 per side and 67108864 pixels");
    CHECK(image_create(&image, 16384, 4097, &d) == CLOUD_ERR_LIMIT); /* 2^26 pixels and one row */
    CHECK(image.rgba == NULL && image.width == 0);
    CHECK(image_create(&image, 3, 2, &d) == CLOUD_OK);
    CHECK(image.width == 3 && image.height == 2 && image.rgba != NULL);
    int zero = 1;
    for (int i = 0; i < 3 * 2 * 4; i++)
        zero &= image.rgba[i] == 0.0f;
    CHECK(zero);
    CHECK(image_pixel(&image, 2, 1) == image.rgba + 4 * 5);
    image_free(&image);
    image_free(&image); /* twice is harmless */
    image_free(NULL);
    CHECK(image.rgba == NULL);
}

static void test_tonemap(void)
{
    CHECK(image_tonemap(0.0, 0.0) == 0.0);
    CHECK(image_tonemap(-1.0, 0.0) == 0.0);
    CHECK(image_tonemap(NAN, 0.0) == 0.0);
    CHECK(image_tonemap(INFINITY, 0.0) == 1.0);
    /* x = π·L = 1: v = 1 − 1/e, then the sRGB curve. */
    double v = 1.0 - exp(-1.0);
    CHECK_NEAR(image_tonemap(1.0 / PI, 0.0), 1.055 * pow(v, 1.0 / 2.4) - 0.055, 1e-12);
    CHECK_NEAR(image_tonemap(1.0 / PI, 0.0), 0.81646997, 1e-8);
    /* The linear toe of sRGB: x = 1e-4 gives v ≈ 1e-4 − 5e-9 ≤ 0.0031308. */
    CHECK_NEAR(image_tonemap(1e-4 / PI, 0.0), 12.92 * -expm1(-1e-4), 1e-15);
    /* One stop of exposure doubles x. */
    CHECK_NEAR(image_tonemap(0.3, 1.0), image_tonemap(0.6, 0.0), 1e-15);
    CHECK_NEAR(image_tonemap(0.3, -2.0), image_tonemap(0.075, 0.0), 1e-15);
    /* Monotone (strictly up to L = 1), within [0,1], and soft: large values approach 1
     * without clipping. */
    double last = 0.0;
    int monotone = 1, in_range = 1;
    for (int i = 1; i <= 4000; i++) {
        double radiance = pow(10.0, -6.0 + i * 0.002);
        double t = image_tonemap(radiance, 0.0);
        monotone &= radiance <= 1.0 ? t > last : t >= last;
        in_range &= t >= 0.0 && t <= 1.0;
        last = t;
    }
    CHECK(monotone);
    CHECK(in_range);
    CHECK(image_tonemap(1.0, 0.0) < 1.0);
}

/* An image holding the values an EXR file must keep bit for bit. */
static void make_hdr_image(Image *image)
{
    static const float values[] = {0.0f,   -0.0f,  1.0f,    0.5f,   1e-30f, 1e-40f /* denormal */,
                                   1e30f,  65504.0f, 1234.5f, 3.0e38f, -2.5f, 0.1f,
                                   1e-7f,  7.25f,  100.0f,  0.333333f};
    size_t n = (size_t)image->width * (size_t)image->height;
    uint32_t seed = 7;
    for (size_t i = 0; i < n; i++) {
        float *p = image->rgba + 4 * i;
        for (int c = 0; c < 3; c++)
            p[c] = i < 16 ? values[(i + (size_t)c * 5) % 16] : next_random(&seed) * 20.0f;
        p[3] = i % 3 == 0 ? 0.0f : i % 3 == 1 ? 1.0f : next_random(&seed);
    }
}

static void test_exr_round_trip(void)
{
    Diagnostic d;
    Image image, back;
    /* 37 rows: three ZIP chunks of 16 lines, the last one short. */
    CHECK(image_create(&image, 23, 37, &d) == CLOUD_OK);
    make_hdr_image(&image);
    const char *path = in_work("round.exr");
    CHECK(image_write_exr(&image, path, &d) == CLOUD_OK);
    CHECK(temp_files_left() == 0);
    CHECK(image_read(path, &back, &d) == CLOUD_OK);
    CHECK(back.width == 23 && back.height == 37);
    if (back.rgba)
        CHECK(memcmp(back.rgba, image.rgba, sizeof(float) * 4 * 23 * 37) == 0);
    image_free(&back);

    /* By extension, any case; a 1 x 1 image. */
    Image one;
    CHECK(image_create(&one, 1, 1, &d) == CLOUD_OK);
    set_pixel(&one, 0, 0, 0.25f, 2.0f, 1e6f, 0.75f);
    CHECK(image_write(&one, in_work("one.EXR"), 3.0, &d) == CLOUD_OK);
    CHECK(image_read(in_work("one.EXR"), &back, &d) == CLOUD_OK);
    if (back.rgba)
        CHECK(memcmp(back.rgba, one.rgba, sizeof(float) * 4) == 0);
    image_free(&back);
    image_free(&one);
    image_free(&image);
}

/* ---------------------------------------------------------------------------------- */
/* EXR files as other programs write them, made here with OpenEXRCore directly. */

typedef struct TestChannel {
    const char *name;
    exr_pixel_type_t type;
    const void *data; /* planar over the data window, rows top to bottom, in `type` */
} TestChannel;

static int write_test_exr(const char *path, exr_attr_box2i_t display, exr_attr_box2i_t data,
                          const TestChannel *channels, int count, exr_compression_t compression,
                          int tile_size)
{
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    int part = 0, ok = 1;
    if (exr_start_write(&ctxt, path, EXR_INTERMEDIATE_TEMP_FILE, &init) != EXR_ERR_SUCCESS)
        return 0;
    exr_attr_v2f_t center = {{{0.0f, 0.0f}}};
    ok &= exr_add_part(ctxt, "test", tile_size ? EXR_STORAGE_TILED : EXR_STORAGE_SCANLINE, &part) ==
          EXR_ERR_SUCCESS;
    ok &= exr_initialize_required_attr(ctxt, part, &display, &data, 1.0f, &center, 1.0f,
                                       EXR_LINEORDER_INCREASING_Y, compression) == EXR_ERR_SUCCESS;
    if (tile_size)
        ok &= exr_set_tile_descriptor(ctxt, part, (uint32_t)tile_size, (uint32_t)tile_size,
                                      EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN) == EXR_ERR_SUCCESS;
    for (int i = 0; i < count; i++)
        ok &= exr_add_channel(ctxt, part, channels[i].name, channels[i].type,
                              EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1) == EXR_ERR_SUCCESS;
    ok &= exr_write_header(ctxt) == EXR_ERR_SUCCESS;
    int width = data.max.x - data.min.x + 1, height = data.max.y - data.min.y + 1;
    int step_y = tile_size, step_x = tile_size ? tile_size : width;
    if (!tile_size)
        ok &= exr_get_scanlines_per_chunk(ctxt, part, &step_y) == EXR_ERR_SUCCESS;
    for (int y = 0; ok && y < height; y += step_y) {
        for (int x = 0; ok && x < width; x += step_x) {
            exr_chunk_info_t cinfo;
            exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
            if (tile_size)
                ok &= exr_write_tile_chunk_info(ctxt, part, x / tile_size, y / tile_size, 0, 0,
                                                &cinfo) == EXR_ERR_SUCCESS;
            else
                ok &= exr_write_scanline_chunk_info(ctxt, part, data.min.y + y, &cinfo) ==
                      EXR_ERR_SUCCESS;
            ok &= ok && exr_encoding_initialize(ctxt, part, &cinfo, &enc) == EXR_ERR_SUCCESS;
            if (!ok)
                break;
            for (int i = 0; i < enc.channel_count; i++) {
                exr_coding_channel_info_t *ch = &enc.channels[i];
                for (int k = 0; k < count; k++) {
                    if (strcmp(channels[k].name, ch->channel_name) != 0)
                        continue;
                    size_t bytes = channels[k].type == EXR_PIXEL_HALF ? 2 : 4;
                    ch->encode_from_ptr = (const uint8_t *)channels[k].data +
                                          ((size_t)y * (size_t)width + (size_t)x) * bytes;
                    ch->user_pixel_stride = (int32_t)bytes;
                    ch->user_line_stride = (int32_t)(bytes * (size_t)width);
                    ch->user_data_type = (uint16_t)channels[k].type;
                    ch->user_bytes_per_element = (int16_t)bytes;
                }
            }
            ok &= exr_encoding_choose_default_routines(ctxt, part, &enc) == EXR_ERR_SUCCESS;
            ok &= ok && exr_encoding_run(ctxt, part, &enc) == EXR_ERR_SUCCESS;
            exr_encoding_destroy(ctxt, &enc);
        }
    }
    ok &= exr_finish(&ctxt) == EXR_ERR_SUCCESS;
    return ok;
}

static exr_attr_box2i_t box(int x0, int y0, int x1, int y1)
{
    exr_attr_box2i_t b;
    b.min.x = x0;
    b.min.y = y0;
    b.max.x = x1;
    b.max.y = y1;
    return b;
}

static void test_exr_other_files(void)
{
    Diagnostic d;
    Image back;

    /* Half RGBA on a 3 x 2 data window inside a 5 x 4 display window that starts at
     * (-1, 10): the image is the display window, transparent black around the data. */
    static const uint16_t half_r[6] = {0x0000, 0x3800, 0x3c00, 0x4000, 0x6400, 0xc280};
    static const float want_r[6] = {0.0f, 0.5f, 1.0f, 2.0f, 1024.0f, -3.25f};
    static const uint16_t half_g[6] = {0x7bff, 0x3c00, 0x3c00, 0x3c00, 0x3c00, 0x0001};
    static const float want_g[6] = {65504.0f, 1.0f, 1.0f, 1.0f, 1.0f, 5.9604644775390625e-8f};
    static const uint16_t half_b[6] = {0x3400, 0x3400, 0x3400, 0x3400, 0x3400, 0x3400}; /* 0.25 */
    static const uint16_t half_a[6] = {0x3c00, 0x0000, 0x3800, 0x3c00, 0x3c00, 0x3c00};
    static const float want_a[6] = {1.0f, 0.0f, 0.5f, 1.0f, 1.0f, 1.0f};
    TestChannel half_channels[4] = {{"A", EXR_PIXEL_HALF, half_a},
                                    {"B", EXR_PIXEL_HALF, half_b},
                                    {"G", EXR_PIXEL_HALF, half_g},
                                    {"R", EXR_PIXEL_HALF, half_r}};
    const char *path = in_work("half.exr");
    CHECK(write_test_exr(path, box(-1, 10, 3, 13), box(0, 11, 2, 12), half_channels, 4,
                         EXR_COMPRESSION_ZIP, 0));
    CHECK(image_read(path, &back, &d) == CLOUD_OK);
    CHECK(back.width == 5 && back.height == 4);
    if (back.rgba) {
        int exact = 1, outside_zero = 1;
        for (int y = 0; y < 4; y++) {
            for (int x = 0; x < 5; x++) {
                const float *p = image_pixel(&back, x, y);
                int dx = x - 1, dy = y - 1; /* data window (0, 11) is pixel (1, 1) */
                if (dx < 0 || dx > 2 || dy < 0 || dy > 1) {
                    outside_zero &= p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f && p[3] == 0.0f;
                    continue;
                }
                int k = dy * 3 + dx;
                exact &= p[0] == want_r[k] && p[1] == want_g[k] && p[2] == 0.25f &&
                         p[3] == want_a[k];
            }
        }
        CHECK(exact);
        CHECK(outside_zero);
    }
    image_free(&back);

    /* Only a uint R channel (and an unrelated Z): G and B copy R, alpha is 1. */
    static const uint32_t uint_r[4] = {0, 1, 4000000000u, 12345};
    static const float zs[4] = {9.0f, 9.0f, 9.0f, 9.0f};
    TestChannel r_only[2] = {{"R", EXR_PIXEL_UINT, uint_r}, {"Z", EXR_PIXEL_FLOAT, zs}};
    path = in_work("uint.exr");
    CHECK(write_test_exr(path, box(0, 0, 1, 1), box(0, 0, 1, 1), r_only, 2, EXR_COMPRESSION_NONE, 0));
    CHECK(image_read(path, &back, &d) == CLOUD_OK);
    if (back.rgba) {
        int ok = 1;
        for (int i = 0; i < 4; i++) {
            const float *p = back.rgba + 4 * i;
            float r = (float)uint_r[i];
            ok &= p[0] == r && p[1] == r && p[2] == r && p[3] == 1.0f;
        }
        CHECK(ok);
    }
    image_free(&back);

    /* Tiled float RGBA, 10 x 7 in tiles of 4 (partial tiles at the right and bottom),
     * the data window offset from the origin. */
    enum { TW = 10, TH = 7 };
    static float planes[4][TW * TH];
    uint32_t seed = 99;
    for (int c = 0; c < 4; c++)
        for (int i = 0; i < TW * TH; i++)
            planes[c][i] = next_random(&seed) * 3.0f;
    TestChannel tiled[4] = {{"R", EXR_PIXEL_FLOAT, planes[0]},
                            {"G", EXR_PIXEL_FLOAT, planes[1]},
                            {"B", EXR_PIXEL_FLOAT, planes[2]},
                            {"A", EXR_PIXEL_FLOAT, planes[3]}};
    path = in_work("tiled.exr");
    CHECK(write_test_exr(path, box(5, 3, 5 + TW - 1, 3 + TH - 1), box(5, 3, 5 + TW - 1, 3 + TH - 1),
                         tiled, 4, EXR_COMPRESSION_ZIP, 4));
    CHECK(image_read(path, &back, &d) == CLOUD_OK);
    CHECK(back.width == TW && back.height == TH);
    if (back.rgba) {
        int exact = 1;
        for (int i = 0; i < TW * TH; i++)
            for (int c = 0; c < 4; c++)
                exact &= back.rgba[4 * i + c] == planes[c][i];
        CHECK(exact);
    }
    image_free(&back);

    /* No R channel: refused by name. */
    TestChannel y_only[1] = {{"Y", EXR_PIXEL_FLOAT, zs}};
    path = in_work("y.exr");
    CHECK(write_test_exr(path, box(0, 0, 1, 1), box(0, 0, 1, 1), y_only, 1, EXR_COMPRESSION_NONE, 0));
    CHECK(image_read(path, &back, &d) == CLOUD_ERR_VALUE);
    CHECK_STR(d.message, "the image has no channel named R");
    CHECK(back.rgba == NULL);
}

/* ---------------------------------------------------------------------------------- */

static int code_of(double v)
{
    if (!(v > 0.0))
        return 0;
    if (v >= 1.0)
        return 255;
    return (int)floor(v * 255.0 + 0.5);
}

/* The 8-bit code the PNG writer gives channel c (0..2) of a premultiplied pixel. */
static int png_code(const float *p, int c, double ev)
{
    if (!(p[3] > 0.0f))
        return 0;
    double a = p[3] > 1.0f ? 1.0 : p[3];
    return code_of(image_tonemap(p[c] / a, ev));
}

static void test_png_round_trip(void)
{
    Diagnostic d;
    Image image, back;
    CHECK(image_create(&image, 17, 9, &d) == CLOUD_OK);
    uint32_t seed = 3;
    for (int y = 0; y < 9; y++) {
        for (int x = 0; x < 17; x++) {
            float a = x == 0 ? 0.0f : x == 1 ? 1.0f / 255.0f : x == 2 ? 1.0f : next_random(&seed);
            float scale = y < 3 ? 0.05f : y < 6 ? 1.0f : 100.0f; /* dark, mid, HDR */
            set_pixel(&image, x, y, next_random(&seed) * scale * a, next_random(&seed) * scale * a,
                      next_random(&seed) * scale * a, a);
        }
    }
    set_pixel(&image, 0, 0, 5.0f, 5.0f, 5.0f, 0.0f); /* colour without alpha: black */
    set_pixel(&image, 3, 0, 1e9f, 0.0f, 1.0f, 1.0f); /* saturates to 255 */
    const char *path = in_work("round.png");
    CHECK(image_write_png(&image, path, 0.0, &d) == CLOUD_OK);
    CHECK(temp_files_left() == 0);
    CHECK(image_read(path, &back, &d) == CLOUD_OK);
    CHECK(back.width == 17 && back.height == 9);
    if (back.rgba) {
        int codes_equal = 1, alpha_exact = 1;
        for (int y = 0; y < 9; y++) {
            for (int x = 0; x < 17; x++) {
                const float *p = image_pixel(&image, x, y), *q = image_pixel(&back, x, y);
                for (int c = 0; c < 3; c++)
                    codes_equal &= png_code(p, c, 0.0) == png_code(q, c, 0.0) ||
                                   code_of(p[3]) == 0; /* invisible: colour is lost */
                alpha_exact &= q[3] == (float)code_of(p[3]) / 255.0f;
                alpha_exact &= fabsf(q[3] - p[3]) <= 0.5f / 255.0f + 1e-7f;
            }
        }
        CHECK(codes_equal);
        CHECK(alpha_exact);
        const float *black = image_pixel(&back, 0, 0), *hot = image_pixel(&back, 3, 0);
        CHECK(black[0] == 0.0f && black[3] == 0.0f);
        CHECK(isfinite(hot[0]) && hot[0] > 1.0f && hot[2] > 0.0f);
        /* Written again, a read PNG gives the same bytes. */
        CHECK(image_write_png(&back, in_work("again.png"), 0.0, &d) == CLOUD_OK);
        CHECK(same_file_bytes(path, in_work("again.png")));
    }
    image_free(&back);

    /* Exposure: one stop up equals twice the radiance. */
    Image doubled;
    CHECK(image_create(&doubled, 17, 9, &d) == CLOUD_OK);
    for (size_t i = 0; i < 17 * 9; i++) {
        for (int c = 0; c < 3; c++)
            doubled.rgba[4 * i + (size_t)c] = 2.0f * image.rgba[4 * i + (size_t)c];
        doubled.rgba[4 * i + 3] = image.rgba[4 * i + 3];
    }
    CHECK(image_write(&image, in_work("ev1.png"), 1.0, &d) == CLOUD_OK);
    CHECK(image_write(&doubled, in_work("ev0.PNG"), 0.0, &d) == CLOUD_OK);
    CHECK(same_file_bytes(in_work("ev1.png"), in_work("ev0.PNG")));
    image_free(&doubled);
    image_free(&image);
}

/* ---------------------------------------------------------------------------------- */

static void test_compare(void)
{
    Diagnostic d;
    Image ref, test, other, diff;
    ImageDifference r;
    CHECK(image_create(&ref, 2, 1, &d) == CLOUD_OK);
    CHECK(image_create(&test, 2, 1, &d) == CLOUD_OK);
    set_pixel(&ref, 0, 0, 1, 2, 3, 1);
    set_pixel(&ref, 1, 0, 0, 0, 0, 0);
    set_pixel(&test, 0, 0, 1, 2, 4, 1);
    set_pixel(&test, 1, 0, 0.5f, 0, 0, 0.5f);

    CHECK(image_compare(&ref, &ref, &r, &d) == CLOUD_OK);
    CHECK(r.rmse_rgb == 0.0 && r.rmse_alpha == 0.0 && r.max_abs_rgb == 0.0);
    CHECK(isinf(r.psnr_rgb) && r.psnr_rgb > 0.0);
    CHECK(r.relative_rmse_rgb == 0.0);

    /* By hand: squared RGB differences 1 (B of pixel 0) and 0.25 (R of pixel 1) over
     * 6 values; alpha 0.25 over 2; pixel 0 alone is covered, mean (1+2+3)/3 = 2, its RMSE
     * sqrt(1/3); peak 3. */
    CHECK(image_compare(&test, &ref, &r, &d) == CLOUD_OK);
    CHECK_NEAR(r.rmse_rgb, sqrt(1.25 / 6.0), 1e-15);
    CHECK_NEAR(r.rmse_alpha, sqrt(0.25 / 2.0), 1e-15);
    CHECK(r.max_abs_rgb == 1.0);
    CHECK(r.max_abs_alpha == 0.5);
    CHECK(r.covered_pixels == 1);
    CHECK(r.mean_rgb_reference == 2.0);
    CHECK_NEAR(r.relative_rmse_rgb, sqrt(1.0 / 3.0) / 2.0, 1e-15);
    CHECK_NEAR(r.psnr_rgb, 20.0 * log10(3.0 / sqrt(1.25 / 6.0)), 1e-12);

    /* A black reference: peak 1; covered but mean 0, so the absolute RMSE. */
    Image black, grey;
    CHECK(image_create(&black, 2, 2, &d) == CLOUD_OK);
    CHECK(image_create(&grey, 2, 2, &d) == CLOUD_OK);
    for (int i = 0; i < 4; i++) {
        set_pixel(&black, i % 2, i / 2, 0, 0, 0, 1);
        set_pixel(&grey, i % 2, i / 2, 0.125f, 0.125f, 0.125f, 1);
    }
    CHECK(image_compare(&grey, &black, &r, &d) == CLOUD_OK);
    CHECK(r.rmse_rgb == 0.125);
    CHECK_NEAR(r.psnr_rgb, 20.0 * log10(8.0), 1e-12);
    CHECK(r.relative_rmse_rgb == 0.125);
    CHECK(r.covered_pixels == 4 && r.mean_rgb_reference == 0.0);

    /* Nothing covered: rmse_rgb when the test image has a value, else 0. */
    Image empty, empty2;
    CHECK(image_create(&empty, 2, 2, &d) == CLOUD_OK);
    CHECK(image_create(&empty2, 2, 2, &d) == CLOUD_OK);
    CHECK(image_compare(&grey, &empty, &r, &d) == CLOUD_OK);
    CHECK(r.covered_pixels == 0);
    CHECK(r.relative_rmse_rgb == r.rmse_rgb && r.rmse_rgb == 0.125);
    CHECK(image_compare(&empty2, &empty, &r, &d) == CLOUD_OK);
    CHECK(r.relative_rmse_rgb == 0.0 && isinf(r.psnr_rgb));

    /* A NaN fails every comparison. */
    set_pixel(&grey, 1, 1, NAN, 0.125f, 0.125f, 1);
    CHECK(image_compare(&grey, &black, &r, &d) == CLOUD_OK);
    CHECK(isnan(r.rmse_rgb) && isnan(r.max_abs_rgb) && isnan(r.relative_rmse_rgb));
    CHECK(r.max_abs_alpha == 0.0);

    /* Sizes must match. */
    CHECK(image_create(&other, 1, 2, &d) == CLOUD_OK);
    CHECK(image_compare(&test, &other, &r, &d) == CLOUD_ERR_VALUE);
    CHECK_STR(d.message, "image sizes differ: test 2 x 1, reference 1 x 2");
    CHECK(image_difference(&test, &other, &diff, &d) == CLOUD_ERR_VALUE);
    CHECK(diff.rgba == NULL);

    /* The difference picture. */
    CHECK(image_difference(&test, &ref, &diff, &d) == CLOUD_OK);
    const float *p0 = image_pixel(&diff, 0, 0), *p1 = image_pixel(&diff, 1, 0);
    CHECK(p0[0] == 0.0f && p0[1] == 0.0f && p0[2] == 1.0f && p0[3] == 1.0f);
    CHECK(p1[0] == 0.5f && p1[1] == 0.0f && p1[2] == 0.0f && p1[3] == 1.0f);

    Image *all[] = {&ref, &test, &other, &diff, &black, &grey, &empty, &empty2};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        image_free(all[i]);
}

/* ---------------------------------------------------------------------------------- */

static void expect_read_failure(const char *path, const char *message_part)
{
    Diagnostic d;
    Image image = {5, 5, NULL};
    diag_clear(&d);
    CHECK(image_read(path, &image, &d) != CLOUD_OK);
    CHECK(image.rgba == NULL && image.width == 0);
    CHECK(d.message[0] != '\0');
    CHECK_STR(d.path, path);
    if (!strstr(d.message, message_part)) {
        fprintf(stderr, "reading %s: message '%s' lacks '%s'\n", path, d.message, message_part);
        check_failures++;
    }
}

static void test_read_failures(void)
{
    Diagnostic d;
    expect_read_failure(in_work("missing.exr"), "cannot open: No such file or directory");
    expect_read_failure(work, "cannot read");

    const char *text = "this is not an image\n";
    CHECK(write_bytes(in_work("text.exr"), text, strlen(text)));
    expect_read_failure(in_work("text.exr"), "not an OpenEXR or PNG image");
    CHECK(write_bytes(in_work("empty.png"), "", 0));
    expect_read_failure(in_work("empty.png"), "not an OpenEXR or PNG image");
    static const unsigned char magic_only[] = {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, 'x'};
    CHECK(write_bytes(in_work("magic.exr"), magic_only, sizeof magic_only));
    expect_read_failure(in_work("magic.exr"), "OpenEXR");

    /* Truncated files: a real EXR and a real PNG cut in the middle of their pixels,
     * and an EXR cut inside its header. */
    Image image;
    CHECK(image_create(&image, 64, 64, &d) == CLOUD_OK);
    fill_noise(&image, 5);
    CHECK(image_write(&image, in_work("full.exr"), 0.0, &d) == CLOUD_OK);
    CHECK(image_write(&image, in_work("full.png"), 0.0, &d) == CLOUD_OK);
    image_free(&image);
    size_t n = 0;
    unsigned char *bytes = read_bytes(in_work("full.exr"), &n);
    CHECK(bytes && n > 1000);
    if (bytes) {
        CHECK(write_bytes(in_work("cut.exr"), bytes, n / 2));
        expect_read_failure(in_work("cut.exr"), "cannot read OpenEXR");
        CHECK(write_bytes(in_work("cut-header.exr"), bytes, 40));
        expect_read_failure(in_work("cut-header.exr"), "not a readable OpenEXR file");
        /* Scrambled bytes in every part of the file: no crash; a failure says why.
         * (Noise does not compress, so ZIP stores those chunks raw and scrambled pixel
         * data may well read as other pixels.) */
        for (size_t start = 8; start + 64 < n; start += n / 7) {
            unsigned char *garbled = malloc(n);
            CHECK(garbled != NULL);
            if (!garbled)
                break;
            memcpy(garbled, bytes, n);
            for (size_t i = start; i < start + 64; i++)
                garbled[i] ^= 0x5a;
            CHECK(write_bytes(in_work("garbled.exr"), garbled, n));
            free(garbled);
            Image maybe;
            diag_clear(&d);
            if (image_read(in_work("garbled.exr"), &maybe, &d) != CLOUD_OK)
                CHECK(d.message[0] != '\0' && maybe.rgba == NULL);
            image_free(&maybe);
        }
    }
    free(bytes);
    bytes = read_bytes(in_work("full.png"), &n);
    CHECK(bytes && n > 1000);
    if (bytes) {
        CHECK(write_bytes(in_work("cut.png"), bytes, n / 2));
        expect_read_failure(in_work("cut.png"), "cannot read PNG");
        CHECK(write_bytes(in_work("cut-header.png"), bytes, 12));
        expect_read_failure(in_work("cut-header.png"), "PNG");
    }
    free(bytes);
}

static void test_write_failures(void)
{
    Diagnostic d;
    Image image, bad = {0, 0, NULL};
    CHECK(image_create(&image, 128, 128, &d) == CLOUD_OK);
    fill_noise(&image, 11); /* noise: about 256 KiB of EXR, 64 KiB of PNG */

    /* A folder that does not exist: an error and nothing made. */
    CHECK(image_write_exr(&image, in_work("no/such/folder.exr"), &d) == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "No such file or directory") != NULL);
    CHECK(image_write_png(&image, in_work("no/such/folder.png"), 0.0, &d) == CLOUD_ERR_IO);
    CHECK(!file_exists(in_work("no")));

    /* Refused before anything is opened. */
    CHECK(image_write(&image, "-", 0.0, &d) == CLOUD_ERR_IO);
    CHECK_STR(d.message, "images cannot be written to standard output; name a file");
    CHECK(image_write_png(&image, "-", 0.0, &d) == CLOUD_ERR_IO);
    CHECK(image_write(&image, in_work("picture.tiff"), 0.0, &d) == CLOUD_ERR_VALUE);
    CHECK_STR(d.message, "unknown image format: the name must end in .exr or .png");
    CHECK(image_write_exr(&bad, in_work("bad.exr"), &d) == CLOUD_ERR_VALUE);
    CHECK(!file_exists(in_work("bad.exr")));
    CHECK(!file_exists(in_work("picture.tiff")));

    /* Over an existing file: success replaces it and leaves no temporary file. */
    const char *exr = in_work("old.exr"), *png = in_work("old.png");
    CHECK(write_bytes(exr, "precious", 8));
    CHECK(write_bytes(png, "precious", 8));
    CHECK(image_write_exr(&image, exr, &d) == CLOUD_OK);
    CHECK(!file_holds(exr, "precious"));
    CHECK(temp_files_left() == 0);

    /* A failure in the middle of writing: a file size limit (RLIMIT_FSIZE, with SIGXFSZ
     * ignored so that write() fails with EFBIG) far below the image's size. The old
     * files must stay as they were and no temporary file may remain. */
    CHECK(write_bytes(exr, "precious", 8));
    struct rlimit saved;
    if (getrlimit(RLIMIT_FSIZE, &saved) == 0) {
        struct rlimit low = saved;
        low.rlim_cur = 8192;
        void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &low) == 0) {
            CloudStatus exr_status = image_write_exr(&image, exr, &d);
            char exr_message[DIAG_MESSAGE_MAX];
            snprintf(exr_message, sizeof exr_message, "%s", d.message);
            CloudStatus png_status = image_write_png(&image, png, 0.0, &d);
            setrlimit(RLIMIT_FSIZE, &saved);
            CHECK(exr_status == CLOUD_ERR_IO);
            CHECK(png_status == CLOUD_ERR_IO);
            if (exr_status != CLOUD_OK && !strstr(exr_message, "too large")) {
                fprintf(stderr, "EXR write under a size limit: '%s'\n", exr_message);
                check_failures++;
            }
            CHECK(file_holds(exr, "precious"));
            CHECK(file_holds(png, "precious"));
            CHECK(temp_files_left() == 0);
        }
        signal(SIGXFSZ, old_handler);
    }

    /* A failure at the very end: the name is taken by a folder, so the rename fails
     * after the whole file was written. The folder stays, the temporary file goes. */
    CHECK(mkdir(in_work("folder.exr"), 0777) == 0);
    CHECK(image_write_exr(&image, in_work("folder.exr"), &d) == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "cannot write") != NULL);
    CHECK(image_write_png(&image, in_work("folder.exr/"), 0.0, &d) == CLOUD_ERR_IO);
    struct stat st;
    CHECK(stat(in_work("folder.exr"), &st) == 0 && S_ISDIR(st.st_mode));
    CHECK(temp_files_left() == 0);
    image_free(&image);
}

int main(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(work, sizeof work, "%s/test_image-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(work)) {
        fprintf(stderr, "cannot make a scratch folder: %s\n", strerror(errno));
        return 1;
    }
    test_create();
    test_tonemap();
    test_exr_round_trip();
    test_exr_other_files();
    test_png_round_trip();
    test_compare();
    test_read_failures();
    test_write_failures();
    remove_work();
    CHECK_DONE();
}
