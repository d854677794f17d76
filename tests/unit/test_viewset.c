/* test_viewset — view sets (src/renderer/viewset.h, grammars/viewset.ebnf):
 *   1. the picture at azimuth 0 is bit for bit the single render of the same parameters;
 *   2. a cloud symmetric under 90° turns about y, lit from straight above, looks the same
 *      from every azimuth (exactly at 90° steps; up to the voxels' staircase at 45°);
 *   3. the shadow of a homogeneous sphere is exp(−σ·chord) along each sun ray;
 *   4. viewset_describe and viewset_rotated_view against hand-computed cameras;
 *   5. the manifest survives write → parse unchanged;
 *   6. damaged manifests are refused with the exact message and place;
 *   7. viewset_render refuses bad input and leaves nothing behind;
 *   8. a second set replaces the first atomically; an unrelated folder is not touched;
 *   and the inside field: a lit homogeneous box in closed form, further orders adding
 *   light, none from the path tracer. */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cglm/struct.h>

#include "check.h"
#include "full.h"
#include "pathtrace.h"
#include "render_fixture.h"
#include "nishita.h"
#include "raycast.h"
#include "render.h"
#include "viewset.h"
#include "viewset_manifest.h"
#include "medium.h"

#define PI 3.14159265358979323846

/* ---- helpers ------------------------------------------------------------------------ */


/* viewset_describe of a parameter file's own camera. */
static void describe_params(const RenderParams *p, ViewPicture *v)
{
    CameraSpec camera = camera_spec_of(p);
    viewset_describe(&camera, p->cloud_position, v);
}

static char *join(const char *a, const char *b)
{
    size_t n = strlen(a) + strlen(b) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", a, b);
    return s;
}

static int exists(const char *path)
{
    struct stat info;
    return stat(path, &info) == 0;
}

static int exists_in(const char *folder, const char *name)
{
    char *p = join(folder, name);
    int e = p && exists(p);
    free(p);
    return e;
}

/* Removes a folder with its files and the files of its subfolders (what tests make). */
static void remove_tree(const char *folder)
{
    DIR *dir = opendir(folder);
    if (dir) {
        struct dirent *e;
        while ((e = readdir(dir)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            char *p = join(folder, e->d_name);
            struct stat info;
            if (p && lstat(p, &info) == 0 && S_ISDIR(info.st_mode))
                remove_tree(p);
            else if (p)
                unlink(p);
            free(p);
        }
        closedir(dir);
    }
    rmdir(folder);
}

/* The number of entries of a folder, and of those whose name contains `part`. */
static int count_entries(const char *folder, const char *part)
{
    DIR *dir = opendir(folder);
    if (!dir)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(dir)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0 && (!part || strstr(e->d_name, part)))
            n++;
    closedir(dir);
    return n;
}

static char *make_temp_folder(void)
{
    const char *base = getenv("TMPDIR");
    char *t = join(base && *base ? base : "/tmp", "test_viewset-XXXXXX");
    if (t && !mkdtemp(t)) {
        free(t);
        t = NULL;
    }
    CHECK(t != NULL);
    return t;
}

/* A soft blob, not symmetric (so views from different azimuths differ). */
static VoxelGrid blob_grid(int n)
{
    VoxelGrid g;
    grid_init(&g, n, n, n, NULL);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double x = (i + 0.5 - n / 2.0) / (0.42 * n), y = (j + 0.5 - n / 2.0) / (0.3 * n),
                       z = (k + 0.5 - n / 2.0) / (0.36 * n) + 0.3 * x * x;
                double r = sqrt(x * x + y * y + z * z);
                g.density[grid_index(&g, i, j, k)] = r < 1.0 ? (float)(1.0 - 0.8 * r) : 0.0f;
            }
    return g;
}

/* A camera at `distance` from the cloud centre (the origin) at the given azimuth and
 * elevation (degrees), looking at it. */
static RenderParams camera_params(double azimuth, double elevation, double distance, int pixels, double field)
{
    RenderParams p;
    render_params_init(&p);
    double a = azimuth * PI / 180.0, e = elevation * PI / 180.0;
    set3(p.observer, distance * cos(e) * sin(a), distance * sin(e), distance * cos(e) * cos(a));
    set3(p.view_direction, -p.observer[0], -p.observer[1], -p.observer[2]);
    set3(p.light_vector, 1, -2, 1);
    p.picture_plane_distance = 1.0;
    p.width = p.height = pixels;
    p.pixel_distance = field / distance / pixels; /* `field` world units across at the centre */
    return p;
}

static int same_pixels(const Image *a, const Image *b)
{
    return a->width == b->width && a->height == b->height &&
           memcmp(a->rgba, b->rgba, sizeof(float) * 4 * (size_t)a->width * (size_t)a->height) == 0;
}

static Image read_image(const char *folder, const char *name)
{
    Image img = {0, 0, NULL};
    Diagnostic d;
    char *p = join(folder, name);
    CloudStatus s = p ? image_read(p, &img, &d) : CLOUD_ERR_NOMEM;
    if (s != CLOUD_OK)
        fprintf(stderr, "cannot read %s: %s\n", p ? p : name, d.message);
    CHECK(s == CLOUD_OK);
    free(p);
    return img;
}

static CloudStatus make_set(const VoxelGrid *g, const RenderParams *p, int views, int above,
                            const char *out_dir, const char *name, Diagnostic *d)
{
    ViewSetOptions o = {.views = views, .above = above, .out_dir = out_dir, .name = name};
    RenderOptions ro = {0, NULL, NULL};
    ViewSetStats stats;
    CloudStatus s = viewset_render(g, p, &o, &ro, &stats, d);
    if (s == CLOUD_OK) {
        CHECK(stats.pictures == views + 2 + (above ? 1 : 0));
        CHECK(stats.seconds_total >= stats.seconds_views && stats.seconds_views >= 0.0);
    }
    return s;
}

/* ---- 1. view 0 is the single render ------------------------------------------------- */

static void test_view0_is_single_render(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "blob-views");
    VoxelGrid g = blob_grid(24);
    RenderParams p = camera_params(200.0, 15.0, 70.0, 32, 32.0);
    static char data_file[] = "blob.txt";
    p.data_file = data_file; /* not owned: never freed below */
    Diagnostic d;
    CloudStatus s = make_set(&g, &p, 3, 1, out, "blob", &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "viewset_render: %s\n", d.message);
    CHECK(s == CLOUD_OK);

    Image single;
    RenderOptions ro = {0, NULL, NULL};
    CHECK(render_nishita(&g, &p, &ro, &single, NULL, &d) == CLOUD_OK);
    Image view0 = read_image(out, "blob_view00.exr"), view1 = read_image(out, "blob_view01.exr");
    CHECK(view0.rgba && same_pixels(&view0, &single));
    /* The EXR holds the floats exactly: the single render written and read back is the same. */
    char *exr = join(tmp, "single.exr");
    Image back = {0, 0, NULL};
    CHECK(image_write_exr(&single, exr, &d) == CLOUD_OK && image_read(exr, &back, &d) == CLOUD_OK);
    CHECK(back.rgba && same_pixels(&view0, &back));
    /* The test can tell pictures apart: view 1 looks from 120° further round. */
    CHECK(view1.rgba && !same_pixels(&view0, &view1));
    double peak = 0.0;
    for (size_t i = 0; i < 32 * 32; i++)
        peak = fmax(peak, single.rgba[4 * i + 3]);
    CHECK(peak > 0.5); /* the cloud is in the picture */

    /* Every file the manifest names exists, and its cameras are the rotated ones. */
    ViewSetManifest m;
    char *manifest = join(out, "blob.views");
    s = viewset_manifest_load(manifest, &m, &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "manifest: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    if (s == CLOUD_OK) {
        CHECK(m.view_count == 3);
        CHECK(m.has_above);
        CHECK_STR(m.cloud_file, "blob.txt");
        CHECK(m.grid_size[0] == 24 && m.grid_size[1] == 24 && m.grid_size[2] == 24);
        CHECK(m.light_vector[0] == 1.0 && m.light_vector[1] == -2.0 && m.light_vector[2] == 1.0);
        for (size_t i = 0; i < m.view_count; i++) {
            CHECK(exists(m.views[i].path));
            char want[64];
            snprintf(want, sizeof want, "blob_view%02d.png", (int)i);
            CHECK_STR(m.views[i].file, want);
            ViewPicture described;
            CameraSpec v = viewset_rotated_view(&p, 120.0 * (double)i);
            viewset_describe(&v, p.cloud_position, &described);
            CHECK(m.views[i].azimuth_deg == described.azimuth_deg);
            CHECK_NEAR(m.views[i].azimuth_deg, fmod(200.0 + 120.0 * (double)i, 360.0), 1e-9);
            CHECK_NEAR(m.views[i].elevation_deg, 15.0, 1e-9);
            CHECK_NEAR(m.views[i].distance, 70.0, 1e-9);
            CHECK_NEAR(m.views[i].width, 32.0, 1e-9);
        }
        CHECK(exists(m.below.path) && exists(m.above.path) && exists(m.shadow_path));
        CHECK_STR(m.below.file, "blob_below.png");
        CHECK_STR(m.above.file, "blob_above.png");
        CHECK_STR(m.shadow_file, "blob_shadow.png");
        /* nishita knows the light inside: one cell per voxel of a grid of 24 a side */
        CHECK(m.inside_file && m.inside_path && exists(m.inside_path));
        CHECK_STR(m.inside_file, "blob_inside.exr");
        CHECK(m.inside_cells[0] == 24 && m.inside_cells[1] == 24 && m.inside_cells[2] == 24);
        CHECK_NEAR(m.below.elevation_deg, -90.0, 1e-9);
        CHECK_NEAR(m.above.elevation_deg, 90.0, 1e-9);
        CHECK_NEAR(m.below.distance, 70.0, 1e-9);
        CHECK(m.ground == 0.0);
        viewset_manifest_free(&m);
    }
    /* 3 views, below, above, shadow: PNG and EXR each, the inside field, the manifest. */
    CHECK(count_entries(out, NULL) == 14);
    CHECK(count_entries(out, ".png") == 6 && count_entries(out, ".exr") == 7);
    CHECK(count_entries(tmp, NULL) == 2); /* blob-views and single.exr: nothing temporary */
    image_free(&single);
    image_free(&view0);
    image_free(&view1);
    image_free(&back);
    free(manifest);
    free(exr);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* Method full bakes a set too, its light traced once for every camera of it; each view's
 * field is its own (its smoothing too), so picture 0 is still the single render. */
static void test_full_view_set(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "blob-full");
    VoxelGrid g = blob_grid(24);
    RenderParams p = camera_params(200.0, 15.0, 70.0, 32, 32.0);
    p.method = RENDER_METHOD_FULL;
    p.order = 0;
    p.photons = 200000;
    Diagnostic d;
    CloudStatus s = make_set(&g, &p, 3, 0, out, "blob", &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "viewset_render (full): %s\n", d.message);
    CHECK(s == CLOUD_OK);
    Image single = {0, 0, NULL};
    CHECK(render_full(&g, &p, NULL, &single, NULL, &d) == CLOUD_OK);
    Image view0 = read_image(out, "blob_view00.exr"), view1 = read_image(out, "blob_view01.exr");
    Image below = read_image(out, "blob_below.exr");
    CHECK(view0.rgba && single.rgba && same_pixels(&view0, &single));
    CHECK(view1.rgba && !same_pixels(&view0, &view1));
    CHECK(below.rgba != NULL);
    /* brighter than nishita's three orders: the light of every order is in it */
    Image thesis = {0, 0, NULL};
    p.method = RENDER_METHOD_NISHITA;
    p.order = 3;
    CHECK(render_nishita(&g, &p, NULL, &thesis, NULL, &d) == CLOUD_OK);
    double sum_full = 0.0, sum_thesis = 0.0;
    for (size_t i = 0; thesis.rgba && view0.rgba && i < 32 * 32; i++) {
        sum_full += view0.rgba[4 * i];
        sum_thesis += thesis.rgba[4 * i];
    }
    CHECK(sum_full > sum_thesis);
    image_free(&single);
    image_free(&view0);
    image_free(&view1);
    image_free(&below);
    image_free(&thesis);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* Method pathtrace bakes a set through the method table like the others (issue 13): each
 * pixel's stream is seeded from (seed, pixel), so picture 0 is the single render, bit for
 * bit, and the other pictures differ. */
static void test_pathtrace_view_set(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "blob-pt");
    VoxelGrid g = blob_grid(24);
    RenderParams p = camera_params(200.0, 15.0, 70.0, 24, 32.0);
    p.method = RENDER_METHOD_PATHTRACE;
    p.order = 0;
    p.samples_per_pixel = 8;
    Diagnostic d;
    CloudStatus s = make_set(&g, &p, 2, 1, out, "blob", &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "viewset_render (pathtrace): %s\n", d.message);
    CHECK(s == CLOUD_OK);
    PathTraceResult single;
    CHECK(render_pathtrace(&g, &p, NULL, &single, NULL, &d) == CLOUD_OK);
    Image view0 = read_image(out, "blob_view00.exr"), view1 = read_image(out, "blob_view01.exr");
    Image above = read_image(out, "blob_above.exr");
    CHECK(view0.rgba && single.image.rgba && same_pixels(&view0, &single.image));
    CHECK(view1.rgba && !same_pixels(&view0, &view1));
    CHECK(above.rgba && !same_pixels(&view0, &above));
    CHECK(count_entries(out, ".png") == 5 && count_entries(out, ".exr") == 5);
    /* no light field, so no inside field: no file, no line in the manifest */
    CHECK(count_entries(out, "_inside") == 0);
    ViewSetManifest m;
    char *manifest = join(out, "blob.views");
    CHECK(manifest && viewset_manifest_load(manifest, &m, &d) == CLOUD_OK);
    if (manifest && m.views) {
        CHECK(m.inside_file == NULL && m.inside_path == NULL);
        viewset_manifest_free(&m);
    }
    free(manifest);
    pathtrace_result_free(&single);
    image_free(&view0);
    image_free(&view1);
    image_free(&above);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* ---- 1b. the inside field ---------------------------------------------------------- */

/* A set's inside field (the manifest's cells and the EXR it names), read back; the
 * picture's rgba NULL when the set failed or names none. */
static Image inside_of(const VoxelGrid *g, const RenderParams *p, const ViewSetOptions *o, int cells[3])
{
    Image img = {0, 0, NULL};
    RenderOptions ro = {0, NULL, NULL};
    Diagnostic d;
    CloudStatus s = viewset_render(g, p, o, &ro, NULL, &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "viewset_render: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    char *manifest = join(o->out_dir, "c.views");
    ViewSetManifest m;
    if (s == CLOUD_OK && manifest && viewset_manifest_load(manifest, &m, &d) == CLOUD_OK) {
        CHECK(m.inside_file != NULL);
        if (m.inside_path && image_read(m.inside_path, &img, &d) != CLOUD_OK)
            fprintf(stderr, "cannot read %s: %s\n", m.inside_path, d.message);
        memcpy(cells, m.inside_cells, sizeof m.inside_cells);
        viewset_manifest_free(&m);
    }
    CHECK(img.rgba != NULL);
    if (img.rgba)
        CHECK(img.width == cells[0] && img.height == cells[1] * cells[2]);
    free(manifest);
    return img;
}

/* A homogeneous box lit straight down, method full at order 1 without a sky: no light
 * beyond the first scattering, so each cell's RGB is albedo · sun colour · the mean of
 * e^{−τ} over its voxels' centres / 4π, τ = σ·(depth below the top), and A is σ. The box
 * is 40 × 11 × 7: cells of 2 voxels, the last ones along y and z partial. */
static void test_inside_closed_form(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "box");
    const int nx = 40, ny = 11, nz = 7;
    VoxelGrid g = filled_grid(nx, ny, nz, 1.0f);
    RenderParams p = camera_params(30.0, 10.0, 90.0, 8, 50.0);
    set3(p.light_vector, 0, -1, 0);
    set3(p.sun_colour, 1.0, 0.8, 0.5);
    p.method = RENDER_METHOD_FULL;
    p.order = 1;
    p.albedo = 0.9;
    p.voxel_size_m = 10.0;
    p.extinction_per_km = 25.0; /* σ = 0.25 per voxel */
    const double sigma = 0.25;
    ViewSetOptions o = {.views = 1, .out_dir = out, .name = "c"};
    int cells[3] = {0, 0, 0};
    Image img = inside_of(&g, &p, &o, cells);
    CHECK(cells[0] == 20 && cells[1] == 6 && cells[2] == 4);
    double worst = 0.0;
    for (int k = 0; img.rgba && k < cells[2]; k++)
        for (int j = 0; j < cells[1]; j++)
            for (int i = 0; i < cells[0]; i++) {
                double sum = 0.0;
                int count = 0;
                for (int v = 2 * j; v < 2 * j + 2 && v < ny; v++, count++)
                    sum += exp(-sigma * (ny - v - 0.5));
                const float *px = image_pixel(&img, i, k * cells[1] + j);
                for (int c = 0; c < 3; c++) {
                    double want = p.albedo * p.sun_colour[c] * sum / count / (4.0 * PI);
                    worst = fmax(worst, fabs(px[c] / want - 1.0));
                }
                worst = fmax(worst, fabs(px[3] / sigma - 1.0));
            }
    fprintf(stderr, "inside field of the box: worst relative error %g\n", worst);
    CHECK(worst <= 1e-4);
    image_free(&img);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* Light of further orders adds to the first: method full with every order (an octahedral
 * set, so its light is in spherical harmonics) and nishita with three give more light in
 * every occupied cell than the same method at order 1, finite and not negative, and the
 * same extinction; empty cells have none. */
static void test_inside_multiple(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "round");
    VoxelGrid g = small_round_cloud();
    RenderParams p = camera_params(30.0, 10.0, 60.0, 8, 30.0);
    ViewSetOptions oct = {.out_dir = out, .name = "c", .layout = VIEWSET_LAYOUT_OCTAHEDRAL, .grid = 5,
                          .picture_size = 8};
    ViewSetOptions ring = {.views = 1, .out_dir = out, .name = "c"};
    for (int method = 0; method < 2; method++) {
        p.method = method == 0 ? RENDER_METHOD_FULL : RENDER_METHOD_NISHITA;
        p.photons = 200000;
        p.order = method == 0 ? 0 : 3;
        int cells[3], cells_1[3];
        Image all = inside_of(&g, &p, method == 0 ? &oct : &ring, cells);
        p.order = 1;
        Image first = inside_of(&g, &p, method == 0 ? &oct : &ring, cells_1);
        CHECK(cells[0] == 24 && cells[1] == 12 && cells[2] == 24 && memcmp(cells, cells_1, sizeof cells) == 0);
        int occupied = 0, brighter = 0, bad = 0;
        for (int i = 0; all.rgba && first.rgba && i < all.width * all.height; i++) {
            const float *a = all.rgba + 4 * i, *b = first.rgba + 4 * i;
            for (int c = 0; c < 4; c++)
                bad += !isfinite(a[c]) || a[c] < 0.0f;
            bad += a[3] != b[3];
            if (a[3] > 0.0f) {
                occupied++;
                brighter += a[0] > b[0] && a[1] > b[1] && a[2] > b[2];
            } else {
                bad += a[0] != 0.0f || a[1] != 0.0f || a[2] != 0.0f;
            }
        }
        fprintf(stderr, "inside field, %s: %d of %d occupied cells brighter, %d bad values\n",
                method == 0 ? "full" : "nishita", brighter, occupied, bad);
        CHECK(occupied > 1000 && brighter == occupied && bad == 0);
        image_free(&all);
        image_free(&first);
    }
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* ---- 2. a rotationally symmetric cloud ---------------------------------------------- */

static double relative_rmse(const Image *test, const Image *reference)
{
    ImageDifference diff;
    Diagnostic d;
    CHECK(image_compare(test, reference, &diff, &d) == CLOUD_OK);
    return diff.relative_rmse_rgb;
}

static void test_symmetric_cloud(void)
{
    /* Density falling off with the distance from the vertical axis and the middle height:
     * a squat column whose voxel grid is exactly symmetric under 90° turns about y (and
     * under x → −x, z → −z), as voxel centres sit at ±0.5, ±1.5, … on x and z. */
    const int n = 24, ny = 16;
    VoxelGrid g;
    grid_init(&g, n, ny, n, NULL);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < n; i++) {
                double x = i + 0.5 - n / 2.0, y = (j + 0.5 - ny / 2.0) / 7.0, z = k + 0.5 - n / 2.0;
                double r = sqrt(x * x + z * z) / 10.5, q = sqrt(r * r + y * y);
                g.density[grid_index(&g, i, j, k)] = q < 1.0 ? (float)(0.9 - 0.6 * q) : 0.0f;
            }
    /* Seen from below, so forward scattering makes the picture bright. */
    RenderParams p = camera_params(0.0, -40.0, 60.0, 32, 30.0);
    set3(p.light_vector, 0, -1, 0);
    char *tmp = make_temp_folder();
    char *out = join(tmp, "sym");
    Diagnostic d;
    /* {views, order}: 90° steps at orders 1–2 and at order 3; 45° steps. */
    const int configs[4][2] = {{4, 1}, {4, 2}, {4, 3}, {8, 2}};
    for (int c = 0; c < 4; c++) {
        const int views = configs[c][0];
        p.order = configs[c][1];
        CloudStatus s = make_set(&g, &p, views, 0, out, "sym", &d);
        if (s != CLOUD_OK)
            fprintf(stderr, "viewset_render: %s\n", d.message);
        CHECK(s == CLOUD_OK);
        Image first = read_image(out, "sym_view00.exr");
        double worst_right = 0.0, worst_oblique = 0.0, max_right = 0.0, peak = 0.0;
        for (size_t i = 0; first.rgba && i < 32 * 32 * 4; i++)
            peak = fmax(peak, first.rgba[i]);
        for (int i = 1; i < views; i++) {
            char name[32];
            snprintf(name, sizeof name, "sym_view%02d.exr", i);
            Image img = read_image(out, name);
            if (img.rgba && first.rgba) {
                double e = relative_rmse(&img, &first);
                if ((i * 360 / views) % 90 == 0) {
                    worst_right = fmax(worst_right, e);
                    for (size_t k = 0; k < 32 * 32 * 4; k++)
                        max_right = fmax(max_right, fabs(img.rgba[k] - first.rgba[k]));
                } else {
                    worst_oblique = fmax(worst_oblique, e);
                }
            }
            image_free(&img);
        }
        fprintf(stderr,
                "symmetric cloud, %d views, order %d: relative RMSE %.3g at 90° steps (largest "
                "difference %.3g of peak %.3g), %.3g at 45°\n",
                views, p.order, worst_right, max_right, peak, worst_oblique);
        CHECK(peak > 0.5);
        if (p.order <= 2) {
            /* 90° steps: the same voxels along the same rays, up to float rounding.
             * Measured: relative RMSE 1.5e-6 (order 1) and 4.6e-6 (order 2), largest
             * difference 5.4e-7 (peak 0.8). */
            CHECK(worst_right <= 1e-5);
            CHECK(max_right <= 1e-5 * peak);
        } else {
            /* Order 3: the reference pattern's W₃ is a quadrature over a direction set
             * that is symmetric under sign changes of x and z (so 180° is exact) but not
             * under swapping them, and the pattern is made per view (it depends on the eye
             * direction): 90° views differ by that quadrature. Measured 3.9e-4 relative
             * RMSE, 2.8e-5 largest difference (peak 0.8); bound twice that. */
            CHECK(worst_right <= 8e-4);
            CHECK(max_right <= 6e-5);
        }
        /* 45°: the staircase of the voxelised column seen along its diagonal. Measured
         * 0.0457 relative RMSE (order 2); the bound is twice that. It must differ at all,
         * or the views would not have been turned. */
        if (views == 8)
            CHECK(worst_oblique <= 0.09 && worst_oblique > 1e-3);
        image_free(&first);
    }
    remove_tree(tmp);
    free(out);
    free(tmp);
    grid_free(&g);
}

/* ---- 3. the shadow of a homogeneous sphere ------------------------------------------- */

static void test_sphere_shadow(void)
{
    /* A sphere of radius R = 12.5 voxels, off the middle of its grid so the footprint's
     * orientation (first row at z1, first column at x0) matters. τ through the centre = 2. */
    const int nx = 40, ny = 30, nz = 34;
    const double radius = 12.5, ci = 15.0, cj = 15.0, ck = 19.0; /* centre, in grid coordinates */
    VoxelGrid g;
    grid_init(&g, nx, ny, nz, NULL);
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                double x = i + 0.5 - ci, y = j + 0.5 - cj, z = k + 0.5 - ck;
                g.density[grid_index(&g, i, j, k)] = x * x + y * y + z * z <= radius * radius ? 1.0f : 0.0f;
            }
    const double sigma = 1.0 / (2.0 * radius);
    const double position[3] = {3.0, 40.0, -5.0};
    Medium vol;
    medium_init(&vol, &g, position, 16.33, sigma * 1000.0 / 16.33);
    CHECK_NEAR(vol.sigma_per_density, sigma, 1e-6);
    vec3s light = {{0.7f, -1.5f, -0.4f}};
    const double ground = 2.0, spacing = 0.5;
    Image img = {0, 0, NULL};
    double xr[2], zr[2];
    Diagnostic d;
    CloudStatus s = shadow_render(&vol, light, ground, spacing, &img, xr, zr, &d);
    CHECK(s == CLOUD_OK);
    if (s != CLOUD_OK) {
        grid_free(&g);
        return;
    }
    double centre[3];
    for (int a = 0; a < 3; a++)
        centre[a] = (double)vol.origin.raw[a] + (a == 0 ? ci : a == 1 ? cj : ck);
    vec3s l = glms_vec3_normalize(light);
    double dir[3] = {-l.raw[0], -l.raw[1], -l.raw[2]}; /* towards the sun */

    /* The footprint: the grid's box projected along L, on the pixel grid. */
    double lo[2] = {1e30, 1e30}, hi[2] = {-1e30, -1e30};
    for (int c = 0; c < 8; c++) {
        double q[3];
        for (int a = 0; a < 3; a++)
            q[a] = (double)vol.origin.raw[a] + ((c >> a) & 1 ? vol.n[a] : 0);
        double t = (ground - q[1]) / l.raw[1];
        lo[0] = fmin(lo[0], q[0] + t * l.raw[0]);
        hi[0] = fmax(hi[0], q[0] + t * l.raw[0]);
        lo[1] = fmin(lo[1], q[2] + t * l.raw[2]);
        hi[1] = fmax(hi[1], q[2] + t * l.raw[2]);
    }
    CHECK_NEAR(xr[0], lo[0], 1e-4);
    CHECK_NEAR(zr[0], lo[1], 1e-4);
    CHECK(xr[1] >= hi[0] - 1e-4 && xr[1] < hi[0] + spacing + 1e-4);
    CHECK(zr[1] >= hi[1] - 1e-4 && zr[1] < hi[1] + spacing + 1e-4);
    CHECK_NEAR(xr[1] - xr[0], img.width * spacing, 1e-9);
    CHECK_NEAR(zr[1] - zr[0], img.height * spacing, 1e-9);
    /* The sphere's own shadow lies inside: project points of its surface. */
    int outside = 0;
    for (int a = 0; a < 36; a++)
        for (int b = -8; b <= 8; b++) {
            double th = a * PI / 18.0, ph = b * PI / 16.0;
            double q[3] = {centre[0] + radius * cos(ph) * cos(th), centre[1] + radius * sin(ph),
                           centre[2] + radius * cos(ph) * sin(th)};
            double t = (ground - q[1]) / l.raw[1];
            double gx = q[0] + t * l.raw[0], gz = q[2] + t * l.raw[2];
            outside += gx < xr[0] || gx > xr[1] || gz < zr[0] || gz > zr[1];
        }
    CHECK(outside == 0);

    double worst = 0.0, worst_rms = 0.0;
    int compared = 0, misses = 0, miss_not_one = 0, alpha_wrong = 0;
    for (int v = 0; v < img.height; v++)
        for (int u = 0; u < img.width; u++) {
            const float *px = image_pixel(&img, u, v);
            alpha_wrong += px[0] != px[1] || px[0] != px[2] || px[3] != 1.0f - px[0];
            double gp[3] = {xr[0] + (u + 0.5) * spacing, ground, zr[1] - (v + 0.5) * spacing};
            /* Does the sun ray from here meet the grid's box? (slab test) */
            double t0 = 0.0, t1 = 1e30;
            for (int a = 0; a < 3; a++) {
                double b0 = (double)vol.origin.raw[a], b1 = b0 + vol.n[a];
                if (fabs(dir[a]) < 1e-12) {
                    if (gp[a] < b0 || gp[a] > b1)
                        t1 = -1.0;
                    continue;
                }
                double ta = (b0 - gp[a]) / dir[a], tb = (b1 - gp[a]) / dir[a];
                t0 = fmax(t0, fmin(ta, tb));
                t1 = fmin(t1, fmax(ta, tb));
            }
            if (t1 < t0 - 0.01) { /* clearly misses (not grazing an edge) */
                misses++;
                miss_not_one += px[0] != 1.0f;
                continue;
            }
            /* The sun ray's closest approach to the sphere's centre. */
            double w[3], along = 0.0, b2 = 0.0;
            for (int a = 0; a < 3; a++) {
                w[a] = centre[a] - gp[a];
                along += w[a] * dir[a];
            }
            for (int a = 0; a < 3; a++)
                b2 += (w[a] - along * dir[a]) * (w[a] - along * dir[a]);
            if (b2 >= 0.64 * radius * radius)
                continue;
            double want = exp(-sigma * 2.0 * sqrt(radius * radius - b2));
            double e = fabs(px[0] / want - 1.0);
            worst = fmax(worst, e);
            worst_rms += e * e;
            compared++;
        }
    worst_rms = sqrt(worst_rms / (compared ? compared : 1));
    fprintf(stderr,
            "sphere shadow: %dx%d pixels, %d compared, worst relative error %.4f (rms %.4f), "
            "%d miss the box\n",
            img.width, img.height, compared, worst, worst_rms, misses);
    CHECK(compared > 1000);
    CHECK(misses > 100);
    CHECK(miss_not_one == 0);
    CHECK(alpha_wrong == 0);
    /* The staircase: where a sun ray enters and leaves the voxelised sphere, its chord
     * differs from the true sphere's by up to about a voxel in all (σ = 0.04 per voxel, so
     * a few % of τ ≤ 2 and of T). Measured: worst 0.0565, rms 0.0190 over 1432 pixels;
     * bounds 1.5× that (a bug in the footprint's orientation or the ground points, or a
     * wrong σ, errs by tens of %). */
    CHECK(worst <= 0.085);
    CHECK(worst_rms <= 0.03);

    /* A light vector that does not point down casts no shadow. */
    Image none = {0, 0, NULL};
    CHECK(shadow_render(&vol, (vec3s){{1, 0, 0}}, ground, spacing, &none, xr, zr, &d) == CLOUD_ERR_VALUE);
    CHECK(none.rgba == NULL);
    CHECK(strstr(d.message, "does not point down") != NULL);
    CHECK(shadow_render(&vol, (vec3s){{0, 1, 0}}, ground, spacing, &none, xr, zr, &d) == CLOUD_ERR_VALUE);
    image_free(&img);
    grid_free(&g);
}

/* ---- 4. cameras ---------------------------------------------------------------------- */

static void test_cameras(void)
{
    RenderParams p;
    render_params_init(&p);
    /* offset from the cloud (−24, 30, −32): horizontal 40, distance 50;
     * azimuth atan2(−24, −32) = 180° + 36.8699°, elevation atan2(30, 40) = 36.8699°. */
    set3(p.cloud_position, 10, 5, -3);
    set3(p.observer, 10 - 24, 5 + 30, -3 - 32);
    set3(p.view_direction, 24, -30, 32);
    p.picture_plane_distance = 2.0;
    p.pixel_distance = 0.01;
    p.width = 40;
    p.height = 30;
    ViewPicture v;
    describe_params(&p, &v);
    double a = atan2(3.0, 4.0) * 180.0 / PI;
    CHECK_NEAR(v.azimuth_deg, 180.0 + a, 1e-9);
    CHECK_NEAR(v.elevation_deg, a, 1e-9);
    CHECK_NEAR(v.distance, 50.0, 1e-9);
    CHECK_NEAR(v.width, 40 * 0.01 * 50.0 / 2.0, 1e-9);  /* 10 */
    CHECK_NEAR(v.height, 30 * 0.01 * 50.0 / 2.0, 1e-9); /* 7.5 */
    /* Looking past the centre at 45°: the centre's depth is 100·cos 45°. */
    set3(p.cloud_position, 0, 0, 0);
    set3(p.observer, 0, 0, -100);
    set3(p.view_direction, 1, 0, 1);
    describe_params(&p, &v);
    CHECK_NEAR(v.azimuth_deg, 180.0, 1e-9);
    CHECK_NEAR(v.elevation_deg, 0.0, 1e-9);
    CHECK_NEAR(v.distance, 100.0, 1e-9);
    CHECK_NEAR(v.width, 40 * 0.01 * 100.0 * sqrt(0.5) / 2.0, 1e-9);
    /* On the +x axis: azimuth 90 (from +z towards +x). Just left of +z: close to 360, never 360. */
    set3(p.observer, 7, 0, 0);
    describe_params(&p, &v);
    CHECK_NEAR(v.azimuth_deg, 90.0, 1e-9);
    for (int e = 12; e <= 300; e += 48) {
        set3(p.observer, -pow(10.0, -e), 0, 5);
        describe_params(&p, &v);
        CHECK(v.azimuth_deg >= 0.0 && v.azimuth_deg < 360.0);
    }

    /* A 90° turn: from (0, 10, −100) (azimuth 180°) to azimuth 270°, i.e. (−100, 10, 0);
     * the view direction and up vector turn with it. */
    set3(p.observer, 0, 10, -100);
    set3(p.view_direction, 0, -0.1, 1);
    set3(p.up_vector, 0.2, 1, 0);
    CameraSpec r = viewset_rotated_view(&p, 90.0);
    CHECK_NEAR(r.observer[0], -100.0, 1e-9);
    CHECK_NEAR(r.observer[1], 10.0, 1e-12);
    CHECK_NEAR(r.observer[2], 0.0, 1e-9);
    CHECK_NEAR(r.view_direction[0], 1.0, 1e-12);
    CHECK_NEAR(r.view_direction[1], -0.1, 1e-12);
    CHECK_NEAR(r.view_direction[2], 0.0, 1e-12);
    CHECK_NEAR(r.up_vector[0], 0.0, 1e-12);
    CHECK_NEAR(r.up_vector[1], 1.0, 1e-12);
    CHECK_NEAR(r.up_vector[2], -0.2, 1e-12);
    viewset_describe(&r, p.cloud_position, &v);
    CHECK_NEAR(v.azimuth_deg, 270.0, 1e-9);
    /* Rotation 0 is exactly the file's camera. */
    r = viewset_rotated_view(&p, 0.0);
    CHECK(memcmp(r.observer, p.observer, sizeof p.observer) == 0 &&
          memcmp(r.view_direction, p.view_direction, sizeof p.view_direction) == 0 &&
          memcmp(r.up_vector, p.up_vector, sizeof p.up_vector) == 0);

    /* The convention for a set of N: view k at azimuth(view 0) + k·360/N (mod 360), same
     * elevation, distance and size, still looking at the centre. */
    set3(p.cloud_position, 4, -2, 9);
    set3(p.observer, 4 + 30, -2 + 12, 9 - 55);
    set3(p.view_direction, -30, -12, 55);
    set3(p.up_vector, 0, 1, 0);
    ViewPicture v0;
    describe_params(&p, &v0);
    const int views = 7;
    for (int k = 0; k < views; k++) {
        r = viewset_rotated_view(&p, 360.0 * k / views);
        viewset_describe(&r, p.cloud_position, &v);
        double want = fmod(v0.azimuth_deg + 360.0 * k / views, 360.0);
        double diff = fmod(v.azimuth_deg - want + 540.0, 360.0) - 180.0;
        CHECK_NEAR(diff, 0.0, 1e-9);
        CHECK_NEAR(v.elevation_deg, v0.elevation_deg, 1e-9);
        CHECK_NEAR(v.distance, v0.distance, 1e-9);
        CHECK_NEAR(v.width, v0.width, 1e-9);
        CHECK_NEAR(v.height, v0.height, 1e-9);
        double off[3], cross = 0.0, dot = 0.0;
        for (int c = 0; c < 3; c++)
            off[c] = p.cloud_position[c] - r.observer[c];
        for (int c = 0; c < 3; c++) {
            double x = off[(c + 1) % 3] * r.view_direction[(c + 2) % 3] -
                       off[(c + 2) % 3] * r.view_direction[(c + 1) % 3];
            cross += x * x;
            dot += off[c] * r.view_direction[c];
        }
        CHECK(dot > 0.0 && sqrt(cross) <= 1e-9 * dot);
        CHECK(r.up_vector[1] == 1.0);
    }

    /* Straight below, looking up, at the same distance; straight above looking down. */
    CameraSpec below = viewset_vertical_view(&p, 1), above = viewset_vertical_view(&p, 0);
    viewset_describe(&below, p.cloud_position, &v);
    CHECK_NEAR(v.elevation_deg, -90.0, 1e-9);
    CHECK_NEAR(v.distance, v0.distance, 1e-9);
    CHECK(below.view_direction[1] > 0.0);
    CHECK_NEAR(v.width, v0.width, 1e-9);
    viewset_describe(&above, p.cloud_position, &v);
    CHECK_NEAR(v.elevation_deg, 90.0, 1e-9);
    CHECK_NEAR(v.distance, v0.distance, 1e-9);
    CHECK(above.view_direction[1] < 0.0);
    CHECK(below.observer[0] == p.cloud_position[0] && below.observer[2] == p.cloud_position[2]);
}

/* ---- 5. manifest round trip ---------------------------------------------------------- */

static char *write_manifest(const ViewSetManifest *m)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    CHECK(f != NULL);
    if (!f)
        return NULL;
    Diagnostic d;
    CHECK(viewset_manifest_write(m, f, "mem.views", &d) == CLOUD_OK);
    fclose(f);
    return text;
}

static void check_picture(const ViewPicture *got, const ViewPicture *want, const char *folder)
{
    CHECK_STR(got->file, want->file);
    char *path = join(folder, want->file);
    if (path && got->path)
        CHECK_STR(got->path, path);
    free(path);
    CHECK(got->azimuth_deg == want->azimuth_deg);
    CHECK(got->elevation_deg == want->elevation_deg);
    CHECK(got->distance == want->distance);
    CHECK(got->width == want->width);
    CHECK(got->height == want->height);
    CHECK(got->offset[0] == want->offset[0] && got->offset[1] == want->offset[1]);
}

static void test_manifest_round_trip(void)
{
    static char names[7][48] = {"my \"cloud\" data.txt", "view 0 of \"it\".png", "view one.png",
                                "back\\slash view.png", "from below.png", "from \"above\".png",
                                "its shadow.png"};
    ViewPicture views[3];
    memset(views, 0, sizeof views);
    for (int i = 0; i < 3; i++) {
        views[i].file = names[1 + i];
        views[i].path = NULL;
        views[i].azimuth_deg = fmod(1.0 / 3.0 + 120.0 * i, 360.0) + (i == 2 ? 119.0 + 0.1 : 0.0);
        views[i].elevation_deg = -89.999999999999986; /* one elevation for the set, awkward in binary */
        views[i].distance = 1e-7 + PI * 1000 * (i + 1);
        views[i].width = sqrt(2.0) * (i + 1);
        views[i].height = 1.0 / 7.0 + i;
        views[i].offset[0] = i == 1 ? 0.1 : 0.0; /* written only where not 0 */
        views[i].offset[1] = i == 1 ? -1e-3 : 0.0;
    }
    ViewSetManifest m;
    memset(&m, 0, sizeof m);
    m.cloud_file = names[0];
    set3(m.position, 0.1, -2.5e-300, 999999999.99999988);
    m.grid_size[0] = 1;
    m.grid_size[1] = 65536;
    m.grid_size[2] = 77;
    set3(m.light_vector, 0.1, -1e-10, -PI);
    m.views = views;
    m.view_count = 3;
    m.below = (ViewPicture){names[4], NULL, 0.0, -90.0, 12.25, 3.0000000000000004, 0.30000000000000004, {0.0, 0.0}, NULL, NULL};
    m.above = (ViewPicture){names[5], NULL, 359.99999999999994, 90.0, 12.25, 1.0000000000000001e-9, 2.5e-9, {-1.5e-7, 3.25}, NULL, NULL};
    m.shadow_file = names[6];
    m.ground = -0.0;
    m.shadow_x[0] = -1.0 / 3.0;
    m.shadow_x[1] = -1.0 / 3.0 + 1e-8;
    m.shadow_z[0] = 1e8;
    m.shadow_z[1] = 1e8 + 0.125;
    char inside_name[] = "the \"inside\".exr";
    for (int above = 0; above <= 1; above++) {
        m.has_above = above;
        /* the inside field with the picture from above, none without */
        m.inside_file = above ? inside_name : NULL;
        m.inside_cells[0] = above ? 1 : 0;
        m.inside_cells[1] = above ? 64 : 0;
        m.inside_cells[2] = above ? 17 : 0;
        char *text = write_manifest(&m);
        if (!text)
            return;
        ViewSetManifest r;
        Diagnostic d;
        CloudStatus s = viewset_manifest_parse("some dir/sets/set.views", text, strlen(text), &r, &d);
        if (s != CLOUD_OK) {
            char line[1024];
            diag_format(&d, line, sizeof line);
            fprintf(stderr, "round trip: %s\n%s", line, text);
        }
        CHECK(s == CLOUD_OK);
        if (s == CLOUD_OK) {
            CHECK_STR(r.cloud_file, m.cloud_file);
            for (int a = 0; a < 3; a++) {
                CHECK(r.position[a] == m.position[a]);
                CHECK(r.grid_size[a] == m.grid_size[a]);
                CHECK(r.light_vector[a] == m.light_vector[a]);
            }
            CHECK(r.view_count == 3);
            for (size_t i = 0; i < 3 && i < r.view_count; i++)
                check_picture(&r.views[i], &m.views[i], "some dir/sets");
            check_picture(&r.below, &m.below, "some dir/sets");
            CHECK(r.has_above == above);
            if (above)
                check_picture(&r.above, &m.above, "some dir/sets");
            else
                CHECK(r.above.file == NULL && r.above.path == NULL);
            CHECK_STR(r.shadow_file, m.shadow_file);
            CHECK_STR(r.shadow_path, "some dir/sets/its shadow.png");
            CHECK(r.ground == 0.0);
            CHECK(r.shadow_x[0] == m.shadow_x[0] && r.shadow_x[1] == m.shadow_x[1]);
            CHECK(r.shadow_z[0] == m.shadow_z[0] && r.shadow_z[1] == m.shadow_z[1]);
            if (above) {
                CHECK_STR(r.inside_file, inside_name);
                CHECK_STR(r.inside_path, "some dir/sets/the \"inside\".exr");
                CHECK(r.inside_cells[0] == 1 && r.inside_cells[1] == 64 && r.inside_cells[2] == 17);
            } else {
                CHECK(r.inside_file == NULL && r.inside_path == NULL);
            }
            /* Written again, the same text. */
            char *again = write_manifest(&r);
            CHECK(again && strcmp(again, text) == 0);
            free(again);
            viewset_manifest_free(&r);
        }
        free(text);
    }
    /* A manifest without a folder: paths relative to "."; a picture's name with a folder
     * part is refused (pictures lie beside their manifest: internals.md). */
    const char *text = "view set cloud c.txt position <0,0,0> size <2,2,2> light vector <0,-1,0>\n"
                       "view v.png azimuth 0 elevation 0 distance 1 width 1 height 1\n"
                       "below b.png azimuth 0 elevation -90 distance 1 width 1 height 1\n"
                       "shadow s.png ground 0 x 0 to 1 z 0 to 1\n";
    ViewSetManifest r;
    Diagnostic d;
    CHECK(viewset_manifest_parse("set.views", text, strlen(text), &r, &d) == CLOUD_OK);
    if (r.views) {
        CHECK_STR(r.views[0].path, "v.png");
        CHECK_STR(r.below.path, "b.png");
        CHECK_STR(r.shadow_path, "s.png");
    }
    viewset_manifest_free(&r);
    static const char *const elsewhere[] = {"/abs/b.png", "../b.png", "sub/b.png", ".."};
    for (size_t i = 0; i < sizeof elsewhere / sizeof elsewhere[0]; i++) {
        char bad[512];
        snprintf(bad, sizeof bad,
                 "view set cloud c.txt position <0,0,0> size <2,2,2> light vector <0,-1,0>\n"
                 "view v.png azimuth 0 elevation 0 distance 1 width 1 height 1\n"
                 "below %s azimuth 0 elevation -90 distance 1 width 1 height 1\n"
                 "shadow s.png ground 0 x 0 to 1 z 0 to 1\n",
                 elsewhere[i]);
        CHECK(viewset_manifest_parse("set.views", bad, strlen(bad), &r, &d) == CLOUD_ERR_VALUE);
        CHECK_STR(d.message, "a picture's name must be a plain file name in the manifest's folder (no '/')");
        CHECK(d.line == 3 && d.column == 7);
    }
}

/* ---- 6. damaged manifests ------------------------------------------------------------ */

typedef struct BadManifest {
    const char *text;
    CloudStatus status;
    const char *message; /* diag_format's line: "m.views:LINE:COL: error: ..." */
} BadManifest;

#define M1 "view set\n"
#define M2 M1 "cloud c.txt position <0, 0, 0> size <16, 16, 16>\n"
#define M3 M2 "light vector <1, -2, 1>\n"
#define MV "view v0.png azimuth 0 elevation 10 distance 60 width 20 height 20\n"
#define M4 M3 MV
#define MB "below b.png azimuth 0 elevation -90 distance 60 width 20 height 20\n"
#define M5 M4 MB
#define MA "above a.png azimuth 0 elevation 90 distance 60 width 20 height 20\n"
#define MS "shadow s.png ground 0 x -10 to 10 z -12 to 12\n"
#define SYN CLOUD_ERR_SYNTAX
#define VAL CLOUD_ERR_VALUE

static const BadManifest bad_manifests[] = {
    {"", SYN,
     "m.views:1:1: error: not a view-set manifest: it must begin with 'view set'"},
    {"cloud c.txt", SYN,
     "m.views:1:1: error: not a view-set manifest: it must begin with 'view set'"},
    {"view sets\n", SYN,
     "m.views:1:6: error: expected 'view set' at the start of the file, found 'sets'"},
    {M1, SYN, "m.views:2:1: error: expected 'cloud' after 'view set', found end of file"},
    {M1 "cloud", SYN, "m.views:2:6: error: expected a file name after 'cloud', found end of file"},
    {M1 "cloud c.txt position <0, 0", SYN,
     "m.views:2:27: error: expected ',' between the triple's numbers, found end of file"},
    {M2, SYN, "m.views:3:1: error: expected 'light vector' after the cloud's size, found end of file"},
    {M3, SYN, "m.views:4:1: error: expected 'view' after the light vector, found end of file"},
    {M3 MB MS, SYN, "m.views:4:1: error: expected 'view' after the light vector, found 'below'"},
    {M3 "view v0.png azimuth", SYN,
     "m.views:4:20: error: expected a number for the azimuth, found end of file"},
    {M3 "view v0.png azimuth 0 elevation 10 distance 60 width 20 height", SYN,
     "m.views:4:63: error: expected a number for the height, found end of file"},
    {M3 "view v0.png azimuth 0 elevation 10 distance 60 width 20\n" MB MS, SYN,
     "m.views:5:1: error: expected 'height' after the width, found 'below'"},
    {M3 "view v0.png azimuth 360 elevation 10 distance 60 width 20 height 20\n" MB MS, VAL,
     "m.views:4:21: error: azimuth must be in [0, 360), not 360"},
    {M3 "view v0.png azimuth -0.5 elevation 10 distance 60 width 20 height 20\n" MB MS, VAL,
     "m.views:4:21: error: azimuth must be in [0, 360), not -0.5"},
    {M3 "view v0.png azimuth 0 elevation 91 distance 60 width 20 height 20\n" MB MS, VAL,
     "m.views:4:33: error: elevation must be in [-90, 90], not 91"},
    {M3 "view v0.png azimuth 0 elevation 10 distance 0 width 20 height 20\n" MB MS, VAL,
     "m.views:4:45: error: distance must be between 1e-9 and 1e9, not 0"},
    {M3 "view v0.png azimuth 0 elevation 10 distance 60 width -1 height 20\n" MB MS, VAL,
     "m.views:4:54: error: width must be between 1e-9 and 1e9, not -1"},
    {M3 "view \"\" azimuth 0 elevation 10 distance 60 width 20 height 20\n" MB MS, VAL,
     "m.views:4:6: error: the file name must not be empty"},
    {M3 "view azimuth 0 elevation 10 distance 60 width 20 height 20\n" MB MS, SYN,
     "m.views:4:14: error: expected 'azimuth' after the view picture's name, found '0'"},
    {M1 "cloud c.txt position <0, 0, 0> size <16, 1.5, 16>\nlight vector <1, -2, 1>\n" MV MB MS, VAL,
     "m.views:2:42: error: the grid size must be a whole number of voxels from 1 to 65536, not 1.5"},
    {M1 "cloud c.txt position <0, 0, 0> size <0, 16, 16>\nlight vector <1, -2, 1>\n" MV MB MS, VAL,
     "m.views:2:38: error: the grid size must be a whole number of voxels from 1 to 65536, not 0"},
    {M2 "light vector <1, 2, 1>\n" MV MB MS, VAL,
     "m.views:3:14: error: the light vector must point down (negative y) for a shadow on the ground"},
    {M2 "light vector <1, 0, 1>\n" MV MB MS, VAL,
     "m.views:3:14: error: the light vector must point down (negative y) for a shadow on the ground"},
    {M4, SYN, "m.views:5:1: error: expected 'below' after the last view, found end of file"},
    {M4 "below", SYN, "m.views:5:6: error: expected a file name after 'below', found end of file"},
    {M5, SYN, "m.views:6:1: error: expected 'shadow' after the picture from below, found end of file"},
    {M5 "shadow s.png ground 0 x -10 to", SYN,
     "m.views:6:31: error: expected a number for the end of the range, found end of file"},
    {M5 "shadow s.png ground 0 x 10 to 10 z -12 to 12\n", VAL,
     "m.views:6:31: error: the end of the range must be greater than its start, and at most 1e9, not 10"},
    {M5 "shadow s.png ground 0 x -10 to 10 z 12 to -12\n", VAL,
     "m.views:6:43: error: the end of the range must be greater than its start, and at most 1e9, not -12"},
    {M5 MS "view v1.png\n", SYN,
     "m.views:7:1: error: expected 'inside' or end of file after the shadow picture, found 'view'"},
    {M5 MS "inside i.exr cells 4 4\n", SYN,
     "m.views:8:1: error: expected a number for the cells along z, found end of file"},
    {M5 MS "inside i.exr cells 4 65 4\n", VAL,
     "m.views:7:22: error: the cells along y must be a whole number from 1 to 64, not 65"},
    {M5 MS "inside i.exr cells 4 4 0.5\n", VAL,
     "m.views:7:24: error: the cells along z must be a whole number from 1 to 64, not 0.5"},
    {M5 MS "inside sub/i.exr cells 4 4 4\n", VAL,
     "m.views:7:8: error: a picture's name must be a plain file name in the manifest's folder (no '/')"},
    {M5 MS "inside i.exr cells 4 4 4 view\n", SYN,
     "m.views:7:26: error: expected end of file after the inside picture's cells, found 'view'"},
    {M5 MA MA MS, SYN,
     "m.views:7:1: error: expected 'shadow' after the picture from above, found 'above'"},
    {M4 MA MB MS, SYN, "m.views:5:1: error: expected 'below' after the last view, found 'above'"},
    {M5 "shadow s.png ground 0 x -10 to 10 z -12 to 12 junk\n", SYN,
     "m.views:6:47: error: expected 'inside' or end of file after the shadow picture, found 'junk'"},
    {M5 "shadow \"s.png ground 0\n", SYN,
     "m.views:6:8: error: unfinished quoted name (it must end on its line)"},
    /* the light a set was baked under (SPEC §10) */
    {M3 "sun colour <1, 1, 1>\n" MV MB MS, SYN, "m.views:5:1: error: expected 'sky' after the sun colour, found 'view'"},
    {M3 "sun colour <1, -1, 1> sky none below <0,0,0>\n" MV MB MS, VAL,
     "m.views:4:16: error: the sun colour must be between 0 and 1e9, not -1"},
    {M3 "sun colour <1, 1, 1> sky foggy below <0,0,0>\n" MV MB MS, SYN,
     "m.views:4:26: error: expected 'none' after 'sky' (or 'uniform', 'preetham'), found 'foggy'"},
    {M3 "sun colour <1, 1, 1> sky preetham turbidity 12 scale 0.01 below <0,0,0>\n" MV MB MS, VAL,
     "m.views:4:45: error: turbidity must be between 1.7 and 10, not 12"},
    {M3 "sun colour <1, 1, 1> sky none\n" MV MB MS, SYN, "m.views:5:1: error: expected 'below' after the sky, found 'view'"},
};

/* The baked light's record: written, read back, and absent from older manifests. */
static void test_manifest_light(void)
{
    ViewSetManifest m;
    Diagnostic d;
    const char *text = M3 "sun colour <1, 0.9, 0.8> sky preetham turbidity 3.5 scale 0.02 below <0.1, 0.2, 0.3>\n" MV MB MS;
    CHECK(viewset_manifest_parse("m.views", text, strlen(text), &m, &d) == CLOUD_OK);
    CHECK(m.has_light && m.sky == VIEWSET_SKY_PREETHAM);
    CHECK(m.sun_colour[1] == 0.9 && m.sky_turbidity == 3.5 && m.sky_scale == 0.02 && m.sky_below[2] == 0.3);
    char buffer[4096];
    FILE *f = fmemopen(buffer, sizeof buffer, "w");
    CHECK(f && viewset_manifest_write(&m, f, "mem.views", &d) == CLOUD_OK);
    if (f)
        fclose(f);
    ViewSetManifest r;
    CHECK(viewset_manifest_parse("m.views", buffer, strlen(buffer), &r, &d) == CLOUD_OK);
    CHECK(r.has_light && r.sky == VIEWSET_SKY_PREETHAM && r.sky_scale == 0.02 && r.sun_colour[2] == 0.8);
    viewset_manifest_free(&r);
    viewset_manifest_free(&m);
    text = M3 "sun colour <1, 1, 1> sky uniform <0.5, 0.6, 0.7> below <0, 0, 0>\n" MV MB MS;
    CHECK(viewset_manifest_parse("m.views", text, strlen(text), &m, &d) == CLOUD_OK);
    CHECK(m.sky == VIEWSET_SKY_UNIFORM && m.sky_radiance[1] == 0.6);
    viewset_manifest_free(&m);
    text = M5 MS;
    CHECK(viewset_manifest_parse("m.views", text, strlen(text), &m, &d) == CLOUD_OK);
    CHECK(!m.has_light);
    viewset_manifest_free(&m);
}

static void test_bad_manifests(void)
{
    size_t count = sizeof bad_manifests / sizeof bad_manifests[0];
    CHECK(count >= 15);
    for (size_t i = 0; i < count; i++) {
        const BadManifest *b = &bad_manifests[i];
        ViewSetManifest m;
        Diagnostic d;
        diag_clear(&d);
        CloudStatus status = viewset_manifest_parse("m.views", b->text, strlen(b->text), &m, &d);
        char line[1024];
        diag_format(&d, line, sizeof line);
        int ok = status == b->status && d.status == b->status && strcmp(line, b->message) == 0;
        CHECK(ok);
        if (!ok)
            fprintf(stderr, "  case %zu: got status %d \"%s\"\n          want status %d \"%s\"\n", i,
                    (int)status, line, (int)b->status, b->message);
        CHECK(m.views == NULL && m.view_count == 0 && m.cloud_file == NULL && m.shadow_file == NULL);
        viewset_manifest_free(&m);
    }
}

/* A camera that does not aim at the cloud's centre: the manifest says where the centre
 * falls in the picture (README's cumulus: 10 units below the picture's centre). */
static void test_describe_offset(void)
{
    RenderParams p;
    render_params_init(&p);
    set3(p.cloud_position, 0, 30, 0);
    set3(p.observer, 0, 40, -300);
    set3(p.view_direction, 0, 0, 1);
    p.picture_plane_distance = 1.0;
    p.pixel_distance = 0.0021;
    p.width = p.height = 256;
    ViewPicture v;
    describe_params(&p, &v);
    CHECK_NEAR(v.offset[0], 0.0, 1e-9);
    CHECK_NEAR(v.offset[1], -10.0, 1e-4);
    /* off to the side as well: right is −x for a camera looking along +z */
    set3(p.observer, 20, 40, -300);
    describe_params(&p, &v);
    CHECK_NEAR(v.offset[0], 20.0, 1e-4);
    /* rotated views keep the same offset */
    CameraSpec r = viewset_rotated_view(&p, 135.0);
    ViewPicture w;
    viewset_describe(&r, p.cloud_position, &w);
    CHECK_NEAR(w.offset[0], v.offset[0], 1e-4);
    CHECK_NEAR(w.offset[1], v.offset[1], 1e-4);
}

/* The viewer blends neighbours in list order, so the parser wants the views round once in
 * increasing azimuth at one elevation. */
static void test_manifest_view_order(void)
{
    static const char *head = "view set\ncloud d.txt position <0,0,0> size <4,4,4>\nlight vector <0,-1,0>\n";
    static const char *tail = "below b.png azimuth 0 elevation -90 distance 5 width 1 height 1\n"
                              "shadow s.png ground 0 x 0 to 1 z 0 to 1\n";
    static const struct {
        const char *views, *message;
    } cases[] = {
        {"view a.png azimuth 0 elevation 5 distance 5 width 1 height 1\n"
         "view b.png azimuth 240 elevation 5 distance 5 width 1 height 1\n"
         "view c.png azimuth 120 elevation 5 distance 5 width 1 height 1\n",
         "the views must go round once in increasing azimuth (in this order they turn 720 degrees)"},
        {"view a.png azimuth 0 elevation 5 distance 5 width 1 height 1\n"
         "view b.png azimuth 180 elevation 6 distance 5 width 1 height 1\n",
         "the views must share one elevation: this one is at 6, the first at 5"},
        {"view a.png azimuth 10 elevation 5 distance 5 width 1 height 1\n"
         "view b.png azimuth 10 elevation 5 distance 5 width 1 height 1\n",
         "this view repeats the azimuth 10 of the one before"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[1024];
        snprintf(text, sizeof text, "%s%s%s", head, cases[c].views, tail);
        ViewSetManifest m;
        Diagnostic d;
        CHECK(viewset_manifest_parse("o.views", text, strlen(text), &m, &d) == CLOUD_ERR_VALUE);
        CHECK_STR(d.message, cases[c].message);
        CHECK(m.views == NULL);
    }
    /* round from 300: 300, 60, 180 is increasing mod 360 */
    char text[1024];
    snprintf(text, sizeof text, "%s%s%s", head,
             "view a.png azimuth 300 elevation 5 distance 5 width 1 height 1\n"
             "view b.png azimuth 60 elevation 5 distance 5 width 1 height 1\n"
             "view c.png azimuth 180 elevation 5 distance 5 width 1 height 1\n",
             tail);
    ViewSetManifest m;
    Diagnostic d;
    CHECK(viewset_manifest_parse("o.views", text, strlen(text), &m, &d) == CLOUD_OK);
    viewset_manifest_free(&m);
}

/* The manifest of a set from parameters that name no data file (a grid made in memory)
 * must still be one the parser reads back. */
static void test_manifest_without_data_file(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "set");
    VoxelGrid g = blob_grid(8);
    RenderParams p = camera_params(30.0, 10.0, 40.0, 8, 12.0);
    CHECK(p.data_file == NULL);
    Diagnostic d;
    CHECK(make_set(&g, &p, 2, 0, out, "mem", &d) == CLOUD_OK);
    char *manifest = join(out, "mem.views");
    ViewSetManifest m;
    CloudStatus s = viewset_manifest_load(manifest, &m, &d);
    if (s != CLOUD_OK) {
        char line[1024];
        diag_format(&d, line, sizeof line);
        fprintf(stderr, "manifest of a set without a data file: %s\n", line);
    }
    CHECK(s == CLOUD_OK);
    CHECK(m.view_count == 2);
    viewset_manifest_free(&m);
    free(manifest);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* 360 views parse; the 361st is refused at its own place. */
static void test_manifest_view_limit(void)
{
    size_t cap = 400 * 80 + 400;
    char *text = malloc(cap);
    CHECK(text != NULL);
    if (!text)
        return;
    for (int views = 360; views <= 361; views++) {
        size_t n = (size_t)snprintf(text, cap, "%s", M3);
        for (int i = 0; i < views; i++)
            n += (size_t)snprintf(text + n, cap - n,
                                  "view v%d.png azimuth %d elevation 0 distance 1 width 1 height 1\n", i,
                                  i % 360);
        snprintf(text + n, cap - n, "%s%s", MB, MS);
        ViewSetManifest m;
        Diagnostic d;
        CloudStatus s = viewset_manifest_parse("m.views", text, strlen(text), &m, &d);
        char line[1024];
        diag_format(&d, line, sizeof line);
        if (views == 360) {
            CHECK(s == CLOUD_OK && m.view_count == 360);
            if (m.view_count == 360)
                CHECK_STR(m.views[359].file, "v359.png");
        } else {
            CHECK(s == CLOUD_ERR_LIMIT);
            CHECK_STR(line, "m.views:364:5: error: too many views (limit is 360)");
        }
        viewset_manifest_free(&m);
    }
    free(text);
}

/* ---- 7. bad input to viewset_render -------------------------------------------------- */

static void test_refused(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "set");
    VoxelGrid g = blob_grid(8);
    RenderParams p = camera_params(0.0, 10.0, 40.0, 8, 12.0);
    Diagnostic d;
    struct {
        int views;
        double light[3];
        RenderMethod method;
        const char *message;
    } cases[] = {
        {0, {1, -2, 1}, RENDER_METHOD_NISHITA, "a view set needs 1 to 360 views, not 0"},
        {361, {1, -2, 1}, RENDER_METHOD_NISHITA, "a view set needs 1 to 360 views, not 361"},
        {-3, {1, -2, 1}, RENDER_METHOD_NISHITA, "a view set needs 1 to 360 views, not -3"},
        {3, {1, 0, 0}, RENDER_METHOD_NISHITA,
         "the light vector <1, 0, 0> is parallel to the ground or points up: a view set needs the "
         "cloud's shadow on the ground"},
        {3, {0, 1, 0}, RENDER_METHOD_NISHITA,
         "the light vector <0, 1, 0> is parallel to the ground or points up: a view set needs the "
         "cloud's shadow on the ground"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        set3(p.light_vector, cases[i].light[0], cases[i].light[1], cases[i].light[2]);
        p.method = cases[i].method;
        diag_clear(&d);
        CloudStatus s = make_set(&g, &p, cases[i].views, 1, out, "set", &d);
        CHECK(s == CLOUD_ERR_VALUE);
        CHECK_STR(d.message, cases[i].message);
        CHECK(count_entries(tmp, NULL) == 0); /* no folder, no set.tmp-* */
    }
    /* The observer at the cloud's centre has no distance to keep. */
    p.method = RENDER_METHOD_NISHITA;
    set3(p.light_vector, 0, -1, 0);
    set3(p.observer, 0, 0, 0);
    CHECK(make_set(&g, &p, 2, 0, out, "set", &d) == CLOUD_ERR_VALUE);
    CHECK(count_entries(tmp, NULL) == 0);
    /* A parent folder that does not exist: an I/O error naming the folder. */
    p = camera_params(0.0, 10.0, 40.0, 8, 12.0);
    char *deep = join(tmp, "no/such/set");
    CHECK(make_set(&g, &p, 2, 0, deep, "set", &d) == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "cannot create the view set's folder") != NULL);
    CHECK(count_entries(tmp, NULL) == 0);
    free(deep);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* ---- 8. replacing a set ------------------------------------------------------------- */

static void test_replace(void)
{
    char *tmp = make_temp_folder();
    char *out = join(tmp, "set");
    VoxelGrid g = blob_grid(10);
    RenderParams p = camera_params(0.0, 10.0, 40.0, 12, 14.0);
    static char data_file[] = "c.txt";
    p.data_file = data_file;
    Diagnostic d;
    CHECK(make_set(&g, &p, 4, 1, out, "c", &d) == CLOUD_OK);
    CHECK(exists_in(out, "c_view03.exr") && exists_in(out, "c_above.png"));
    Image before = read_image(out, "c_view00.exr");

    /* Again, with two views, no picture from above and another sun: the old files go. */
    set3(p.light_vector, -1, -1, 0);
    CloudStatus s = make_set(&g, &p, 2, 0, out, "c", &d);
    if (s != CLOUD_OK)
        fprintf(stderr, "second set: %s\n", d.message);
    CHECK(s == CLOUD_OK);
    CHECK(count_entries(tmp, NULL) == 1); /* just set/: no set.old-*, no set.tmp-* */
    CHECK(count_entries(out, NULL) == 10); /* 2 views, below, shadow (PNG + EXR), inside, manifest */
    CHECK(!exists_in(out, "c_view03.exr") && !exists_in(out, "c_above.png"));
    CHECK(!exists_in(out, "c_above.exr"));
    Image after = read_image(out, "c_view00.exr");
    CHECK(before.rgba && after.rgba && !same_pixels(&before, &after));
    ViewSetManifest m;
    char *manifest = join(out, "c.views");
    s = viewset_manifest_load(manifest, &m, &d);
    if (s != CLOUD_OK) {
        char line[1024];
        diag_format(&d, line, sizeof line);
        fprintf(stderr, "second set's manifest: %s\n", line);
    }
    CHECK(s == CLOUD_OK);
    CHECK(m.view_count == 2 && !m.has_above && m.light_vector[0] == -1.0);
    viewset_manifest_free(&m);
    image_free(&before);
    image_free(&after);

    /* A trailing slash names the same folder. */
    char *slashed = join(out, "");
    CHECK(make_set(&g, &p, 2, 0, slashed, "c", &d) == CLOUD_OK);
    CHECK(count_entries(tmp, NULL) == 1);
    free(slashed);

    /* A folder with an unrelated file is refused and left as it was. */
    char *other = join(tmp, "other");
    CHECK(mkdir(other, 0755) == 0);
    char *precious = join(other, "precious.txt");
    FILE *f = fopen(precious, "w");
    if (f) {
        fputs("keep me\n", f);
        fclose(f);
    }
    s = make_set(&g, &p, 2, 0, other, "c", &d);
    CHECK(s == CLOUD_ERR_IO);
    CHECK(strstr(d.message, "exists and is not an empty folder or a view set named 'c'") != NULL);
    CHECK(count_entries(other, NULL) == 1);
    f = fopen(precious, "r");
    char buf[32] = "";
    if (f) {
        CHECK(fgets(buf, sizeof buf, f) != NULL);
        fclose(f);
    }
    CHECK_STR(buf, "keep me\n");
    /* A set of another name is not ours to replace either; nor is a plain file. */
    s = make_set(&g, &p, 2, 0, out, "d", &d);
    CHECK(s == CLOUD_ERR_IO);
    CHECK(count_entries(out, NULL) == 10 && exists_in(out, "c.views"));
    char *plain = join(tmp, "plain");
    f = fopen(plain, "w");
    if (f)
        fclose(f);
    CHECK(make_set(&g, &p, 2, 0, plain, "c", &d) == CLOUD_ERR_IO);
    CHECK(count_entries(tmp, NULL) == 3); /* set, other, plain */
    /* An empty folder is filled. */
    char *empty = join(tmp, "empty");
    CHECK(mkdir(empty, 0755) == 0);
    CHECK(make_set(&g, &p, 1, 0, empty, "c", &d) == CLOUD_OK);
    CHECK(count_entries(empty, NULL) == 8);
    CHECK(count_entries(tmp, NULL) == 4);
    free(empty);
    free(plain);
    free(precious);
    free(other);
    free(manifest);
    grid_free(&g);
    remove_tree(tmp);
    free(out);
    free(tmp);
}

/* The octahedral map turned along an axis (viewset_manifest.h, OctahedralFrame): an
 * orthonormal right-handed frame whose y is the axis, the unturned map for (0, 1, 0), the
 * map and its inverse still each other's inverse, cells smallest around the axis;
 * and a manifest that says its axis reads back with it, its views checked in its frame. */
static void test_octahedral_frame(void)
{
    const double axes[][3] = {{0, 1, 0}, {-1, 2, -1}, {0, 0, 1}, {0, 0, -1}, {1e-300, -3, 2e-5},
                              {0.0017, 0, 1}, {-0.6, 0.57, -0.56}, {1e300, 1e300, -1e300}};
    for (size_t k = 0; k < sizeof axes / sizeof axes[0]; k++) {
        OctahedralFrame f;
        CHECK(viewset_octahedral_frame(axes[k], &f));
        const double *x = f.x, *y = f.y, *z = f.z;
        double big = fmax(fabs(axes[k][0]), fmax(fabs(axes[k][1]), fabs(axes[k][2])));
        double n = sqrt(pow(axes[k][0] / big, 2) + pow(axes[k][1] / big, 2) + pow(axes[k][2] / big, 2));
        for (int a = 0; a < 3; a++)
            CHECK_NEAR(y[a], axes[k][a] / big / n, 1e-15);
        CHECK_NEAR(x[0] * x[0] + x[1] * x[1] + x[2] * x[2], 1.0, 1e-14);
        CHECK_NEAR(z[0] * z[0] + z[1] * z[1] + z[2] * z[2], 1.0, 1e-14);
        CHECK_NEAR(x[0] * y[0] + x[1] * y[1] + x[2] * y[2], 0.0, 1e-14);
        CHECK_NEAR(x[0] * z[0] + x[1] * z[1] + x[2] * z[2], 0.0, 1e-14);
        CHECK_NEAR(y[0] * z[0] + y[1] * z[1] + y[2] * z[2], 0.0, 1e-14);
        /* right-handed: x × y = z */
        CHECK_NEAR(x[1] * y[2] - x[2] * y[1], z[0], 1e-14);
        CHECK_NEAR(x[2] * y[0] - x[0] * y[2], z[1], 1e-14);
        CHECK_NEAR(x[0] * y[1] - x[1] * y[0], z[2], 1e-14);
        /* s, t → direction → s, t, and the turned map is the unturned one turned */
        for (int i = 0; i < 40; i++) {
            double s = (i % 7 + 0.37) / 7.2, t = (i / 7 + 0.61) / 6.3, d[3], u, v, plain[3];
            viewset_octahedral_direction_in(&f, s, t, d);
            viewset_octahedral_point_in(&f, d, &u, &v);
            CHECK_NEAR(u, s, 1e-12);
            CHECK_NEAR(v, t, 1e-12);
            viewset_octahedral_direction(s, t, plain);
            for (int a = 0; a < 3; a++)
                CHECK_NEAR(d[a], plain[0] * x[a] + plain[1] * y[a] + plain[2] * z[a], 1e-15);
        }
    }
    OctahedralFrame up;
    CHECK(viewset_octahedral_frame((double[3]){0, 1, 0}, &up));
    CHECK(up.x[0] == 1 && up.x[1] == 0 && up.x[2] == 0 && up.z[0] == 0 && up.z[1] == 0 && up.z[2] == 1);
    CHECK(!viewset_octahedral_frame((double[3]){0, 0, 0}, &up));
    CHECK(!viewset_octahedral_frame((double[3]){INFINITY, 0, 1}, &up));
    CHECK(!viewset_octahedral_frame((double[3]){NAN, 0, 1}, &up));
    /* Why the map is turned: in a 16² set a cell next to the map's +y covers about 3.4
     * times less solid angle than one at a face's centre (s = t = 1/3), each summed from
     * 8 × 8 small parallelograms on the sphere. */
    const int n = 16, sub = 8;
    double cell_area[2];
    for (int at = 0; at < 2; at++) {
        int i = at == 0 ? n / 2 - 1 : n / 3;
        cell_area[at] = 0.0;
        for (int a = 0; a < sub; a++)
            for (int b = 0; b < sub; b++) {
                double h = 1.0 / (n * sub), s0 = (double)i / n + a * h, t0 = (double)i / n + b * h, p[3], q[3], r[3];
                viewset_octahedral_direction(s0, t0, p);
                viewset_octahedral_direction(s0 + h, t0, q);
                viewset_octahedral_direction(s0, t0 + h, r);
                double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
                double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
                cell_area[at] += sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            }
    }
    CHECK(cell_area[1] > 3.0 * cell_area[0] && cell_area[1] < 3.8 * cell_area[0]);

    /* A turned set's manifest: written with its axis, read back with it exactly; its views
     * are checked in its frame, so the same views under the unturned map are refused. */
    const double axis[3] = {-0.35, 0.866, -0.35};
    OctahedralFrame f;
    viewset_octahedral_frame(axis, &f);
    char files[4][16] = {"v0.png", "v1.png", "v2.png", "v3.png"}, shadow[] = "s.png", cloud[] = "c.txt";
    ViewPicture views[4];
    memset(views, 0, sizeof views);
    for (int k = 0; k < 4; k++) {
        double d[3];
        viewset_octahedral_direction_in(&f, (k % 2 + 0.5) / 2, (k / 2 + 0.5) / 2, d);
        views[k].file = files[k];
        views[k].azimuth_deg = fmod(atan2(d[0], d[2]) * 180.0 / PI + 360.0, 360.0);
        views[k].elevation_deg = asin(d[1]) * 180.0 / PI;
        views[k].distance = 100;
        views[k].width = views[k].height = 50;
    }
    ViewSetManifest m;
    memset(&m, 0, sizeof m);
    m.cloud_file = cloud;
    set3(m.light_vector, 0.35, -0.866, 0.35);
    m.layout = VIEWSET_LAYOUT_OCTAHEDRAL;
    m.grid = 2;
    memcpy(m.axis, axis, sizeof m.axis);
    m.views = views;
    m.view_count = 4;
    m.shadow_file = shadow;
    m.shadow_x[1] = m.shadow_z[1] = 1;
    for (int a = 0; a < 3; a++)
        m.grid_size[a] = 8;
    char *text = write_manifest(&m);
    if (!text)
        return;
    CHECK(strstr(text, "layout octahedral 2 axis <-0.34999999999999998, 0.86599999999999999, -0.34999999999999998>\n"));
    ViewSetManifest r;
    Diagnostic d;
    CHECK(viewset_manifest_parse("set.views", text, strlen(text), &r, &d) == CLOUD_OK);
    CHECK(r.axis[0] == axis[0] && r.axis[1] == axis[1] && r.axis[2] == axis[2]);
    viewset_manifest_free(&r);
    /* without its axis: the views do not lie where the unturned map's cells do */
    char *cut = strstr(text, " axis <");
    if (cut) {
        memmove(cut, strchr(cut, '>') + 1, strlen(strchr(cut, '>') + 1) + 1);
        CHECK(viewset_manifest_parse("set.views", text, strlen(text), &r, &d) == CLOUD_ERR_VALUE);
        char line[1024];
        diag_format(&d, line, sizeof line);
        CHECK(strstr(line, "view 0 of an octahedral set must look from its cell's direction") != NULL);
    }
    free(text);
    /* an axis of zero: refused where it stands */
    const char *zero = "view set cloud c.txt position <0,0,0> size <2,2,2> light vector <0,-1,0>\n"
                       "layout octahedral 2 axis <0, 0, 0>\n";
    CHECK(viewset_manifest_parse("z.views", zero, strlen(zero), &r, &d) == CLOUD_ERR_VALUE);
    char line[1024];
    diag_format(&d, line, sizeof line);
    CHECK_STR(line, "z.views:2:26: error: the octahedral map's axis must not be zero");
}

int main(void)
{
    test_manifest_light();
    test_manifest_view_order();
    test_describe_offset();
    test_view0_is_single_render();
    test_full_view_set();
    test_pathtrace_view_set();
    test_inside_closed_form();
    test_inside_multiple();
    test_symmetric_cloud();
    test_sphere_shadow();
    test_cameras();
    test_manifest_round_trip();
    test_octahedral_frame();
    test_bad_manifests();
    test_manifest_view_limit();
    test_manifest_without_data_file();
    test_refused();
    test_replace();
    CHECK_DONE();
}
