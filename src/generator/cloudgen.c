/* cloudgen — turns a cloud description into a voxel density grid (SPEC §3–4).
 *
 * A thin front: arguments in, library calls, exit code out (0 success, 1 input or
 * runtime error, 2 usage error).
 */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cleanup.h"
#include "cloud_limits.h"
#include "cloud_desc.h"
#include "diag.h"
#include "generator.h"
#include "grid.h"
#include "vdb.h"
#include "version.h"

static void print_usage(FILE *stream)
{
    fputs("Usage: cloudgen [OPTION]... DESCRIPTION.cloud\n"
          "Generate the voxel density grid of a cloud described as ellipsoids plus noise.\n"
          "DESCRIPTION may be '-' for standard input. The grid goes to standard output in\n"
          "the density text format (nx, ny, nz, then one value per line, x fastest)\n"
          "unless -o names a file.\n"
          "\n"
          "Options:\n"
          "  -o, --output=FILE   write the grid to FILE ('-' for standard output); the file\n"
          "                      appears only when the whole grid was written; a name\n"
          "                      ending in .vdb gets an OpenVDB fog volume (grid 'density')\n"
          "  -s, --seed=N        noise seed (0..4294967295), overriding the file's\n"
          "  -j, --threads=N     worker threads (default: all cores); the output does not\n"
          "                      depend on it\n"
          "      --summary       print a short summary of the grid on standard error\n"
          "  -h, --help          show this help and exit\n"
          "  -V, --version       show the version and exit\n"
          "\n"
          "The description (grammars/cloud.ebnf): 'cloud', 'minimal coordinates <x,y,z>',\n"
          "'maximal coordinates <x,y,z>', optional settings, then any number of\n"
          "'ellipsoid center <x,y,z> semiaxis <a,b,c> [center density D] [border density D]\n"
          "[noise factor PERCENT]'. Settings: 'noise factor PERCENT', 'noise seed N' (or\n"
          "'seed N'), 'noise octaves N', 'noise scale VOXELS', 'noise interpolation\n"
          "cosine|cubic|gradient', 'noise smoothing', and the shape model:\n"
          "  shape ellipsoids    the default: each ellipsoid's density falls linearly to\n"
          "                      its surface (the thesis)\n"
          "  shape cumulus       billowing cumulus from the same ellipsoids: each surface\n"
          "                      moves out and in by multi-scale round lobes (Worley\n"
          "                      noise), a flat base, wisps at the bottom; then, optional:\n"
          "    billows A         how far, as a fraction of each radius (0..0.5, 0.2)\n"
          "    lobe size VOXELS  the largest lobes (default 0.6 x each ellipsoid's mean\n"
          "                      semi-axis)\n"
          "    roughness G       each octave of half-size lobes G times as strong as the\n"
          "                      last (0.3..0.8, 0.6)\n"
          "    base Y            the flat base's y (default: the ellipsoids' lowest point)\n"
          "    wisps F           the lowest fraction of the height that is wispy (0..1,\n"
          "                      0.1)\n"
          "    relief V          lobes V x the lobe size tall, in voxels along the normal,\n"
          "                      alike on every axis, instead of billows (0.1..2; the\n"
          "                      finest lobes are then 4 voxels)\n"
          "    turrets C         the fraction of cells that raise a lobe, so lobes stand\n"
          "                      apart with clefts between (0.1..1, 1)\n"
          "    taper F [over T]  the base F as wide as the body, which widens over the\n"
          "                      lowest T of the height (0.1..1, 1; T 0.05..1, 0.4)\n"
          "  Give the ellipsoids a border density (0.5-0.8) for a cumulus' sharp edge; a\n"
          "  description without 'shape cumulus' gives the thesis' densities exactly.\n"
          "\n",
          stream);
    fprintf(stream,
            "Limits: a description of at most %d MiB and %d ellipsoids; a grid of\n"
            "at most %d voxels per axis and %zu voxels in all (4 bytes each).\n",
            CLOUD_DESC_MAX_FILE_BYTES >> 20, CLOUD_DESC_MAX_ELLIPSOIDS, CLOUD_DESC_MAX_EXTENT,
            (size_t)GRID_MAX_VOXELS);
    fputs("Files: an input named by path is read if it is a regular file or a FIFO; a\n"
          "folder, a device or a socket is refused. Output goes to a temporary file that is\n"
          "renamed into place when complete (its mode kept); a FIFO or a device is written\n"
          "directly, a symbolic link's target is what gets replaced. Ctrl-C, SIGTERM and\n"
          "SIGHUP remove the temporaries.\n"
          "\n"
          "Exit status: 0 on success, 1 on bad input or a failed write, 2 on a usage error.\n"
          "Examples:\n"
          "  cloudgen examples/cumulus.cloud -o cumulus.txt --summary\n"
          "  cloudgen examples/cumulus_mediocris.cloud -o cumulus_mediocris.vdb\n",
          stream);
}

static int parse_unsigned(const char *text, unsigned long long max, unsigned long long *out)
{
    if (!text[0] || text[0] == '-' || text[0] == '+')
        return 0;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    if (errno || *end || v > max)
        return 0;
    *out = v;
    return 1;
}

static void print_summary(const char *name, const CloudDesc *desc, const VoxelGrid *grid)
{
    GridSummary s = grid_summarize(grid);
    fprintf(stderr, "%s: %d x %d x %d grid (%zu voxels), %zu ellipsoid%s", name, grid->nx,
            grid->ny, grid->nz, s.voxel_count, desc->ellipsoid_count,
            desc->ellipsoid_count == 1 ? "" : "s");
    if (desc->noise.factor_percent > 0.0)
        fprintf(stderr, ", cloud noise %g %% (seed %u)", desc->noise.factor_percent,
                (unsigned)desc->noise.seed);
    fputc('\n', stderr);
    if (s.occupied_count == 0) {
        fputs("  empty: no voxel has a density above 0\n", stderr);
        return;
    }
    fprintf(stderr, "  occupied: %zu voxels (%.1f %%), voxels (%d,%d,%d) to (%d,%d,%d)\n",
            s.occupied_count, 100.0 * (double)s.occupied_count / (double)s.voxel_count,
            s.occupied_min[0], s.occupied_min[1], s.occupied_min[2], s.occupied_max[0],
            s.occupied_max[1], s.occupied_max[2]);
    fprintf(stderr, "  density: max %.4g, mean %.4g over occupied voxels, total %.6g\n",
            (double)s.max_density, s.mean_occupied, s.total_density);
}

int main(int argc, char **argv)
{
    static const struct option options[] = {
        {"output", required_argument, NULL, 'o'},
        {"seed", required_argument, NULL, 's'},
        {"threads", required_argument, NULL, 'j'},
        {"summary", no_argument, NULL, 'S'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    cleanup_install_signal_handlers(); /* no temporary outlives Ctrl-C */
    const char *output = "-";
    int have_seed = 0, summary = 0;
    unsigned long long seed = 0, threads = 0;
    int c;
    while ((c = getopt_long(argc, argv, "o:s:j:hV", options, NULL)) != -1) {
        switch (c) {
        case 'o': output = optarg; break;
        case 's':
            if (!parse_unsigned(optarg, 4294967295ULL, &seed)) {
                fprintf(stderr, "cloudgen: --seed wants an integer from 0 to 4294967295, not '%s'\n", optarg);
                return 2;
            }
            have_seed = 1;
            break;
        case 'j':
            if (!parse_unsigned(optarg, 1024, &threads) || threads == 0) {
                fprintf(stderr, "cloudgen: --threads wants an integer from 1 to 1024, not '%s'\n", optarg);
                return 2;
            }
            break;
        case 'S': summary = 1; break;
        case 'h': print_usage(stdout); return 0;
        case 'V': printf("cloudgen (cloudtools) %s\n", CLOUD_VERSION); return 0;
        default:
            fputs("Try 'cloudgen --help' for more information.\n", stderr);
            return 2;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "cloudgen: %s\nTry 'cloudgen --help' for more information.\n",
                optind == argc ? "missing the cloud description file" : "more than one description file given");
        return 2;
    }
    const char *input = argv[optind];

    Diagnostic diag;
    diag_clear(&diag);
    CloudDesc desc;
    if (cloud_desc_load(input, &desc, &diag) != CLOUD_OK) {
        diag_write(stderr, &diag);
        return 1;
    }
    if (have_seed)
        desc.noise.seed = (uint32_t)seed;

    GeneratorOptions gen = {.threads = (int)threads};
    VoxelGrid grid;
    int exit_code = 0;
    /* -o NAME.vdb: an OpenVDB fog volume, voxel size 1 (world units are voxels) and
     * voxel (0,0,0) at the description's minimal coordinates; anything else: text. */
    size_t out_length = strlen(output);
    int as_vdb = out_length > 4 && strcasecmp(output + out_length - 4, ".vdb") == 0;
    VdbPlacement placement = {"density", 1.0, {(double)desc.min[0], (double)desc.min[1], (double)desc.min[2]}};
    if (generator_build_grid(&desc, &gen, &grid, &diag) != CLOUD_OK ||
        (as_vdb ? vdb_save_density(&grid, output, &placement, &diag)
                : grid_save_text(&grid, output, &diag)) != CLOUD_OK) {
        diag_write(stderr, &diag);
        exit_code = 1;
    } else if (summary) {
        print_summary(strcmp(input, "-") == 0 ? "<stdin>" : input, &desc, &grid);
    }
    grid_free(&grid);
    cloud_desc_free(&desc);
    return exit_code;
}
