/* bench_generator — issue 2's figures: for a 100³ grid with ten ellipsoids, generation
 * time without and with noise, text write and read time, and each phase's peak memory.
 *
 * Each phase runs in a child process of its own, so its peak resident memory
 * (wait4's ru_maxrss) is its own, and is compared with the grid's size (4 bytes a voxel).
 * Times are the best of --repeat runs (default 5) of wall-clock time.
 * Usage: bench_generator [BENCH.cloud] [--repeat N] [--generate-only [--target S]]
 * --generate-only times generation alone (the description as written, its shape model
 * included, without noise) against a target of S seconds (default 2, issue 15's for a
 * 256×192×256 cumulus).
 */
#define _DEFAULT_SOURCE /* wait4, for the peak memory of each phase */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "clock.h"
#include "cloud_desc.h"
#include "generator.h"
#include "grid.h"

#ifdef _OPENMP
#include <omp.h>
#endif

typedef enum Phase {
    PHASE_GENERATE,
    PHASE_GENERATE_NOISE,
    PHASE_WRITE,
    PHASE_READ,
    PHASE_WRITE_DENSE, /* every voxel a 9-digit value: the largest file of this size */
    PHASE_READ_DENSE
} Phase;

static void fill_dense(VoxelGrid *grid)
{
    uint32_t state = 1;
    size_t n = grid_voxel_count(grid);
    for (size_t i = 0; i < n; i++) {
        state = state * 1664525u + 1013904223u;
        grid->density[i] = (float)((double)(state >> 8) / 16777216.0);
    }
}

/* A phase's child leaves with _exit: OpenVDB's logging library (log4cplus, linked through
 * cloudcore) joins its thread pool in an atexit handler, and in a forked child those
 * threads do not exist, so exit() would wait forever. */
static void fail(const Diagnostic *d)
{
    diag_write(stderr, d);
    fflush(NULL);
    _exit(1);
}

/* Runs one phase `repeat` times in this (child) process; prints the best time on the pipe. */
static void run_phase(Phase phase, const char *cloud_path, const char *text_path, int repeat,
                      int fd)
{
    Diagnostic d;
    CloudDesc desc;
    if (cloud_desc_load(cloud_path, &desc, &d) != CLOUD_OK)
        fail(&d);
    /* Writing and reading use the noisy grid: fewer round values, the harder case. */
    desc.noise.factor_percent = phase == PHASE_GENERATE ? 0.0 : 30.0;
    VoxelGrid grid;
    double best = 1e30;
    for (int r = 0; r < repeat; r++) {
        double t0 = clock_seconds();
        switch (phase) {
        case PHASE_GENERATE:
        case PHASE_GENERATE_NOISE:
            if (generator_build_grid(&desc, NULL, &grid, &d) != CLOUD_OK)
                fail(&d);
            break;
        case PHASE_WRITE:
            if (r == 0 && generator_build_grid(&desc, NULL, &grid, &d) != CLOUD_OK)
                fail(&d);
            t0 = clock_seconds();
            if (grid_save_text(&grid, text_path, &d) != CLOUD_OK)
                fail(&d);
            break;
        case PHASE_WRITE_DENSE:
            if (r == 0) {
                if (generator_build_grid(&desc, NULL, &grid, &d) != CLOUD_OK)
                    fail(&d);
                fill_dense(&grid);
            }
            t0 = clock_seconds();
            if (grid_save_text(&grid, text_path, &d) != CLOUD_OK)
                fail(&d);
            break;
        case PHASE_READ:
        case PHASE_READ_DENSE:
            if (grid_load_text(text_path, &grid, &d) != CLOUD_OK)
                fail(&d);
            break;
        }
        double t = clock_seconds() - t0;
        if (t < best)
            best = t;
        if ((phase != PHASE_WRITE && phase != PHASE_WRITE_DENSE) || r == repeat - 1)
            grid_free(&grid);
    }
    cloud_desc_free(&desc);
    if (write(fd, &best, sizeof best) != (ssize_t)sizeof best)
        _exit(1);
    _exit(0);
}

static void measure(Phase phase, const char *label, const char *cloud_path, const char *text_path,
                    int repeat, double target_s, double grid_mb)
{
    int fds[2];
    fflush(stdout); /* or the child would print the parent's buffered lines again */
    if (pipe(fds) != 0) {
        perror("pipe");
        exit(1);
    }
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        run_phase(phase, cloud_path, text_path, repeat, fds[1]);
    }
    close(fds[1]);
    double best = -1.0;
    if (read(fds[0], &best, sizeof best) != (ssize_t)sizeof best)
        best = -1.0;
    close(fds[0]);
    int status = 0;
    struct rusage usage;
    if (wait4(pid, &status, 0, &usage) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        best < 0.0) {
        fprintf(stderr, "bench_generator: phase '%s' failed\n", label);
        exit(1);
    }
    double peak_mb = (double)usage.ru_maxrss / 1024.0;
    printf("%-28s %8.3f s  (target %4.2f s %s)  peak %6.1f MB = %4.2f x grid\n", label, best,
           target_s, best <= target_s ? "met" : "MISSED", peak_mb, peak_mb / grid_mb);
}

static double file_mb(const char *path)
{
    FILE *f = fopen(path, "rb");
    long size = 0;
    if (f) {
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fclose(f);
    }
    return (double)size / (1024.0 * 1024.0);
}

int main(int argc, char **argv)
{
    const char *cloud_path = "ten_ellipsoids.cloud";
    int repeat = 5, generate_only = 0;
    double target = 2.0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--repeat") == 0 && a + 1 < argc)
            repeat = atoi(argv[++a]);
        else if (strcmp(argv[a], "--generate-only") == 0)
            generate_only = 1;
        else if (strcmp(argv[a], "--target") == 0 && a + 1 < argc)
            target = atof(argv[++a]);
        else
            cloud_path = argv[a];
    }
    if (repeat < 1)
        repeat = 1;
    char text_path[] = "/tmp/bench_generator_XXXXXX";
    int fd = mkstemp(text_path);
    if (fd < 0) {
        perror("mkstemp");
        return 1;
    }
    close(fd);

    Diagnostic d;
    CloudDesc desc;
    if (cloud_desc_load(cloud_path, &desc, &d) != CLOUD_OK)
        fail(&d);
    int n[3];
    for (int a = 0; a < 3; a++)
        n[a] = desc.max[a] - desc.min[a] + 1;
    double grid_mb = 4.0 * (double)n[0] * (double)n[1] * (double)n[2] / (1024.0 * 1024.0);
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    printf("%s: %d x %d x %d grid (%.1f MB as floats), %zu ellipsoids, %d thread%s, best of %d\n",
           cloud_path, n[0], n[1], n[2], grid_mb, desc.ellipsoid_count, threads,
           threads == 1 ? "" : "s", repeat);
    cloud_desc_free(&desc);

    if (generate_only) {
        measure(PHASE_GENERATE, "generate, no noise", cloud_path, text_path, repeat, target, grid_mb);
        unlink(text_path);
        return 0;
    }
    measure(PHASE_GENERATE, "generate, no noise", cloud_path, text_path, repeat, 0.1, grid_mb);
    measure(PHASE_GENERATE_NOISE, "generate, noise 30 %", cloud_path, text_path, repeat, 0.3, grid_mb);
    measure(PHASE_WRITE, "write text (noisy grid)", cloud_path, text_path, repeat, 0.5, grid_mb);
    printf("%-28s %8.1f MB\n", "  its text file", file_mb(text_path));
    measure(PHASE_READ, "read text", cloud_path, text_path, repeat, 0.5, grid_mb);
    measure(PHASE_WRITE_DENSE, "write text (all 9-digit)", cloud_path, text_path, repeat, 0.5, grid_mb);
    printf("%-28s %8.1f MB\n", "  its text file", file_mb(text_path));
    measure(PHASE_READ_DENSE, "read text (all 9-digit)", cloud_path, text_path, repeat, 0.5, grid_mb);
    printf("thesis (K6-II 400 MHz): 18 s per ellipsoid without noise, 156 s with noise\n");
    unlink(text_path);
    return 0;
}
