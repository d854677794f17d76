/* bench_render — issue 3's figures for method nishita: a 100³ cloud of ten ellipsoids at
 * 256×256 with the thesis' per-stage table beside ours, then how time grows with grid
 * size, image size and pattern size (including 200³ at 512×512).
 *
 * Each configuration runs in a child process of its own (fork), so the peak resident
 * memory reported (wait4's ru_maxrss) is that render's alone; times are the best of
 * --repeat runs (default 3). The grids come from bench/ten_ellipsoids.cloud, scaled.
 * Usage: bench_render [BENCH.cloud] [--repeat N] [--quick]
 */
#define _DEFAULT_SOURCE /* wait4 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cloud_desc.h"
#include "generator.h"
#include "pathtrace.h"
#include "full.h"
#include "method.h"
#include "nishita.h"
#include "raycast.h"
#include "render.h"
#include "viewset.h"

#ifdef _OPENMP
#include <omp.h>
#endif

typedef struct Result {
    RenderStats stats;
    double best_total;
    double relative_standard_error; /* pathtrace only */
    double paths_per_second;
} Result;

static void fail(const Diagnostic *d)
{
    diag_write(stderr, d);
    exit(1);
}

/* The bench cloud scaled to n voxels per axis (the file is written for 100). */
static void make_grid(const char *cloud_path, int n, VoxelGrid *grid)
{
    Diagnostic d;
    CloudDesc desc;
    if (cloud_desc_load(cloud_path, &desc, &d) != CLOUD_OK)
        fail(&d);
    double s = n / 100.0;
    for (int a = 0; a < 3; a++) {
        desc.min[a] = 0;
        desc.max[a] = n - 1;
    }
    for (size_t e = 0; e < desc.ellipsoid_count; e++)
        for (int a = 0; a < 3; a++) {
            desc.ellipsoids[e].center[a] *= s;
            desc.ellipsoids[e].semiaxis[a] *= s;
        }
    if (generator_build_grid(&desc, NULL, grid, &d) != CLOUD_OK)
        fail(&d);
    cloud_desc_free(&desc);
}

/* Seen from the side at three grid widths, sun from the upper left behind the viewer. */
static RenderParams make_params(int n, int pixels, int pattern_size)
{
    RenderParams p;
    render_params_init(&p);
    p.observer[0] = 0.4 * n;
    p.observer[1] = 0.3 * n;
    p.observer[2] = -3.0 * n;
    p.view_direction[0] = -0.13;
    p.view_direction[1] = -0.1;
    p.view_direction[2] = 1.0;
    p.light_vector[0] = 1.0;
    p.light_vector[1] = -2.0;
    p.light_vector[2] = 1.0;
    p.picture_plane_distance = 1.0;
    p.pixel_distance = 0.45 / pixels;
    p.width = p.height = pixels;
    p.pattern_size = pattern_size;
    return p;
}

/* method nishita (pattern_size), pathtrace (pathtrace_spp paths per pixel, highest order
 * pathtrace_order, 0 = all) or full (all orders, `photons`). */
typedef struct Run {
    RenderMethod method;
    int pattern_size;
    int pathtrace_spp, pathtrace_order;
    long long photons;
} Run;

static Result run(const char *cloud_path, int n, int pixels, Run how, int repeat, long *peak_kb)
{
    const int pattern_size = how.pattern_size, pathtrace_spp = how.pathtrace_spp,
              pathtrace_order = how.pathtrace_order;
    int fds[2];
    fflush(stdout);
    if (pipe(fds) != 0)
        exit(1);
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        VoxelGrid grid;
        make_grid(cloud_path, n, &grid);
        RenderParams p = make_params(n, pixels, pattern_size);
        Result best;
        best.best_total = 1e30;
        for (int r = 0; r < repeat; r++) {
            Diagnostic d;
            RenderStats stats;
            const CloudMethod *method = cloud_method_of(how.method);
            p.method = how.method;
            p.order = how.method == RENDER_METHOD_PATHTRACE ? pathtrace_order : method->default_order;
            p.photons = how.photons > 0 ? how.photons : p.photons;
            p.samples_per_pixel = pathtrace_spp > 0 ? pathtrace_spp : p.samples_per_pixel;
            MethodOutput out;
            if (cloud_method_render_one(method, &grid, &p, NULL, &out, &stats, &d) != CLOUD_OK)
                fail(&d);
            best.relative_standard_error = method_output_figure(&out, "relative_standard_error", 0.0);
            best.paths_per_second = method_output_figure(&out, "paths_per_second", 0.0);
            method_output_free(&out);
            if (stats.total_seconds < best.best_total) {
                best.stats = stats;
                best.best_total = stats.total_seconds;
            }
        }
        grid_free(&grid);
        if (write(fds[1], &best, sizeof best) != (ssize_t)sizeof best)
            exit(1);
        exit(0);
    }
    close(fds[1]);
    Result result;
    memset(&result, 0, sizeof result);
    ssize_t got = read(fds[0], &result, sizeof result);
    close(fds[0]);
    int status = 0;
    struct rusage usage;
    if (wait4(pid, &status, 0, &usage) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        got != (ssize_t)sizeof result) {
        fprintf(stderr, "bench_render: the run %d³ at %d² failed\n", n, pixels);
        exit(1);
    }
    *peak_kb = usage.ru_maxrss;
    return result;
}

int main(int argc, char **argv)
{
    const char *cloud_path = "ten_ellipsoids.cloud";
    int repeat = 3, quick = 0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc)
            repeat = atoi(argv[++a]);
        else if (strcmp(argv[a], "--quick") == 0)
            quick = 1;
        else
            cloud_path = argv[a];
    }
    if (repeat < 1)
        repeat = 1;
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    long peak;
    const Run nishita = {RENDER_METHOD_NISHITA, 11, 0, 0, 0};
    Result r = run(cloud_path, 100, 256, nishita, repeat, &peak);
    printf("method nishita, order 3, pattern 11³: 100³ voxels (ten ellipsoids), 256×256 pixels, "
           "%d thread%s, best of %d\n", threads, threads == 1 ? "" : "s", repeat);
    static const char *thesis_time[STAGE_COUNT] = {"-", "32 s", "44 s", "328 s", "334 s"};
    static const char *thesis_memory[STAGE_COUNT] = {"-", "5.2 KB", "3.8 MB", "3.8 MB", "256 KB"};
    printf("| step | time | memory | thesis time | thesis memory |\n|---|---|---|---|---|\n");
    for (int s = 0; s < STAGE_COUNT; s++)
        printf("| %s | %.3f s | %.2f MB | %s | %s |\n", render_stage_name((RenderStage)s),
               r.stats.seconds[s], (double)r.stats.bytes[s] / (1024.0 * 1024.0), thesis_time[s],
               thesis_memory[s]);
    printf("| renderer total | %.3f s | %.1f MB peak | 738 s | 11.7 MB |\n", r.stats.total_seconds,
           (double)peak / 1024.0);
    printf("targets: <= 1.0 s (%s), <= 64 MB peak (%s)\n\n", r.stats.total_seconds <= 1.0 ? "met" : "MISSED",
           (double)peak / 1024.0 <= 64.0 ? "met" : "MISSED");

    printf("| grid | image | pattern | pattern s | sunlight s | scattering s | ray casting s | total s | peak MB |\n");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    struct { int n, pixels, pattern; } cases[] = {
        {50, 256, 11}, {100, 256, 11}, {200, 256, 11},
        {100, 128, 11}, {100, 512, 11},
        {100, 256, 5}, {100, 256, 7}, {100, 256, 15}, {100, 256, 21},
        {200, 512, 11},
    };
    size_t count = sizeof cases / sizeof cases[0];
    for (size_t c = 0; c < count; c++) {
        if (quick && cases[c].n > 100)
            continue;
        Run how = nishita;
        how.pattern_size = cases[c].pattern;
        Result x = run(cloud_path, cases[c].n, cases[c].pixels, how, repeat, &peak);
        printf("| %d³ | %d² | %d³ | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n", cases[c].n,
               cases[c].pixels, cases[c].pattern, x.stats.seconds[STAGE_PATTERN],
               x.stats.seconds[STAGE_SUNLIGHT], x.stats.seconds[STAGE_SCATTERING],
               x.stats.seconds[STAGE_RAYCAST], x.stats.total_seconds, (double)peak / 1024.0);
    }

    /* Method pathtrace: paths per second, and the time a 1 % relative standard error over
     * the cloud's pixels takes, extrapolated with the 1/√N law from a short run. */
    printf("\nmethod pathtrace, 100³ voxels at 256×256, 16 paths per pixel:\n");
    printf("| orders | time | paths/s | relative standard error | paths per pixel for 1 %% | time for 1 %% |\n");
    printf("|---|---|---|---|---|---|\n");
    int pt_orders[2] = {3, 0};
    for (int i = 0; i < 2; i++) {
        const Run traced = {RENDER_METHOD_PATHTRACE, 11, 16, pt_orders[i], 0};
        Result x = run(cloud_path, 100, 256, traced, 1, &peak);
        double factor = pow(x.relative_standard_error / 0.01, 2.0);
        printf("| %s | %.2f s | %.3g | %.2f %% | %.0f | %.0f s |\n", pt_orders[i] == 0 ? "all" : "1-3",
               x.stats.total_seconds, x.paths_per_second, 100.0 * x.relative_standard_error, 16.0 * factor,
               x.stats.total_seconds * factor);
    }

    /* Method full: the issue-7 figure, then how it grows with grid, image and photons. */
    const Run full = {RENDER_METHOD_FULL, 11, 0, 0, RENDER_DEFAULT_PHOTONS};
    Result f = run(cloud_path, 100, 256, full, repeat, &peak);
    printf("\nmethod full, all orders, %lld photons: 100³ voxels, 256×256 pixels, %d thread%s, best of %d\n",
           (long long)RENDER_DEFAULT_PHOTONS, threads, threads == 1 ? "" : "s", repeat);
    printf("| step | time | memory |\n|---|---|---|\n");
    static const RenderStage full_stages[3] = {STAGE_PHASE, STAGE_SCATTERING, STAGE_RAYCAST};
    static const char *full_names[3] = {"phase function table", "light tracing", "image (ray casting)"};
    for (int s = 0; s < 3; s++)
        printf("| %s | %.3f s | %.2f MB |\n", full_names[s], f.stats.seconds[full_stages[s]],
               (double)f.stats.bytes[full_stages[s]] / (1024.0 * 1024.0));
    printf("| renderer total | %.3f s | %.1f MB peak |\n", f.stats.total_seconds, (double)peak / 1024.0);
    printf("light traced: %lld photons, %lld scattering events, smoothing %d passes\n",
           f.stats.photons_sun + f.stats.photons_sky, f.stats.events, f.stats.smoothing_passes);
    printf("target: <= 2.0 s (%s)\n\n", f.stats.total_seconds <= 2.0 ? "met" : "MISSED");
    printf("| grid | image | photons | light tracing s | ray casting s | total s | events | peak MB |\n");
    printf("|---|---|---|---|---|---|---|---|\n");
    struct { int n, pixels; long long photons; } full_cases[] = {
        {50, 256, RENDER_DEFAULT_PHOTONS}, {100, 256, RENDER_DEFAULT_PHOTONS}, {200, 256, RENDER_DEFAULT_PHOTONS},
        {100, 128, RENDER_DEFAULT_PHOTONS}, {100, 512, RENDER_DEFAULT_PHOTONS},
        {100, 256, 400000}, {100, 256, 800000}, {100, 256, 3200000},
    };
    for (size_t c = 0; c < sizeof full_cases / sizeof full_cases[0]; c++) {
        if (quick && full_cases[c].n > 100)
            continue;
        Run how = full;
        how.photons = full_cases[c].photons;
        Result x = run(cloud_path, full_cases[c].n, full_cases[c].pixels, how, repeat, &peak);
        printf("| %d³ | %d² | %lld | %.3f | %.3f | %.3f | %lld | %.1f |\n", full_cases[c].n, full_cases[c].pixels,
               full_cases[c].photons, x.stats.seconds[STAGE_SCATTERING], x.stats.seconds[STAGE_RAYCAST],
               x.stats.total_seconds, x.stats.events, (double)peak / 1024.0);
    }

    /* View sets: 8 views, below and the shadow, written to a scratch folder; nishita, then full. */
    for (int with_full = 0; with_full < 2; with_full++) {
        VoxelGrid grid;
        make_grid(cloud_path, 100, &grid);
        RenderParams p = make_params(100, 256, 11);
        p.cloud_position[1] = 150.0; /* above the ground plane */
        p.observer[1] += 150.0;
        char data_name[] = "bench.txt";
        p.data_file = data_name;
        char folder[] = "/tmp/bench_viewset_XXXXXX";
        if (!mkdtemp(folder))
            return 1;
        char out_dir[64];
        snprintf(out_dir, sizeof out_dir, "%s/set", folder);
        ViewSetOptions options = {.views = 8, .out_dir = out_dir, .name = "bench"};
        ViewSetStats vs;
        memset(&vs, 0, sizeof vs);
        Diagnostic d;
        if (with_full) {
            p.method = RENDER_METHOD_FULL;
            p.order = 0;
        }
        vs.seconds_total = 1e30;
        for (int k = 0; k < repeat; k++) { /* the best of --repeat sets, each replacing the last */
            ViewSetStats this_run;
            if (viewset_render(&grid, &p, &options, NULL, &this_run, &d) != CLOUD_OK)
                fail(&d);
            if (this_run.seconds_total < vs.seconds_total)
                vs = this_run;
        }
        if (!with_full)
            printf("\nview set (nishita), 100³ voxels, 8 views + below at 256×256 + shadow, best of %d: %.2f s (target <= 3 s: %s)\n"
                   "  sunlight once %.3f s, %d pictures %.2f s, shadow %.3f s, written to %s\n",
                   repeat, vs.seconds_total, vs.seconds_total <= 3.0 ? "met" : "MISSED", vs.seconds_sunlight,
                   vs.pictures - 1, vs.seconds_views, vs.seconds_shadow, out_dir);
        else
            printf("\nview set (full, %lld photons), 100³ voxels, 8 views + below at 256×256 + shadow, best of %d: %.2f s\n"
                   "  light traced once for the 9 cameras %.3f s, %d pictures %.2f s, shadow %.3f s, written to %s\n",
                   p.photons, repeat, vs.seconds_total, vs.seconds_sunlight, vs.pictures - 1, vs.seconds_views,
                   vs.seconds_shadow, out_dir);
        grid_free(&grid);
    }
    return 0;
}
