/* generator.c — densities from ellipsoids and noise (see generator.h). */
#include "generator.h"

#include <math.h>
#include <stdlib.h>

#include "cumulus.h"
#include "noise.h"

#ifdef _OPENMP
#include <omp.h>
#endif

double generator_ellipsoid_density(const Ellipsoid *e, double px, double py, double pz)
{
    double u = (px - e->center[0]) / e->semiaxis[0];
    double v = (py - e->center[1]) / e->semiaxis[1];
    double w = (pz - e->center[2]) / e->semiaxis[2];
    double r2 = u * u + v * v + w * w;
    if (r2 > 1.0)
        return 0.0;
    double r = sqrt(r2);
    return e->center_density + (e->border_density - e->center_density) * r;
}

static double clamp01(double v)
{
    return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
}

/* The rows of ellipsoid e (with the given semi-axes) that voxel row (j,k) crosses: [*first, *last] in i, empty when
 * first > last. Computed from the ellipsoid equation, widened by one voxel on each side
 * so rounding can never drop a voxel that generator_ellipsoid_density would count. */
static void ellipsoid_row_span(const Ellipsoid *e, const double semiaxis[3], const int min[3],
                               int nx, double py, double pz, int *first, int *last)
{
    double v = (py - e->center[1]) / semiaxis[1];
    double w = (pz - e->center[2]) / semiaxis[2];
    double rest = 1.0 - v * v - w * w;
    *first = 1;
    *last = 0;
    if (rest < 0.0)
        return;
    double half = semiaxis[0] * sqrt(rest);
    double lo = floor(e->center[0] - half) - 1.0 - min[0];
    double hi = ceil(e->center[0] + half) + 1.0 - min[0];
    if (hi < 0.0 || lo > (double)(nx - 1))
        return;
    *first = lo < 0.0 ? 0 : (int)lo;
    *last = hi > (double)(nx - 1) ? nx - 1 : (int)hi;
}

CloudStatus generator_build_grid(const CloudDesc *desc, const GeneratorOptions *options,
                                 VoxelGrid *out, Diagnostic *d)
{
    int n[3];
    for (int a = 0; a < 3; a++)
        n[a] = desc->max[a] - desc->min[a] + 1;
    CloudStatus status = grid_init(out, n[0], n[1], n[2], d);
    if (status != CLOUD_OK)
        return status;

    const int cumulus = desc->shape.kind == CLOUD_SHAPE_CUMULUS;
    CumulusModel model = {0};
    if (cumulus) {
        status = cumulus_model_init(&model, desc, d);
        if (status != CLOUD_OK) {
            grid_free(out);
            return status;
        }
    }
    int any_ellipsoid_noise = 0;
    for (size_t e = 0; e < desc->ellipsoid_count; e++)
        if (desc->ellipsoids[e].noise_factor_percent > 0.0)
            any_ellipsoid_noise = 1;
    NoiseField *cloud_noise = NULL, *ellipsoid_noise = NULL;
    if (desc->noise.factor_percent > 0.0) {
        cloud_noise = noise_field_create(&desc->noise, 0, desc->min, desc->max, d);
        if (!cloud_noise) {
            cumulus_model_free(&model);
            grid_free(out);
            return d ? d->status : CLOUD_ERR_NOMEM;
        }
    }
    if (any_ellipsoid_noise) {
        ellipsoid_noise = noise_field_create(&desc->noise, 1, desc->min, desc->max, d);
        if (!ellipsoid_noise) {
            noise_field_destroy(cloud_noise);
            cumulus_model_free(&model);
            grid_free(out);
            return d ? d->status : CLOUD_ERR_NOMEM;
        }
    }

    /* Per thread: the running sum of one voxel row, in double so the order of
     * ellipsoids is the only thing that fixes the rounding. */
    int threads = options && options->threads > 0 ? options->threads : 0;
#ifdef _OPENMP
    if (threads == 0)
        threads = omp_get_max_threads();
#else
    threads = 1;
#endif
    double *rows = malloc((size_t)threads * (size_t)n[0] * sizeof *rows);
    if (!rows) {
        cumulus_model_free(&model);
        noise_field_destroy(cloud_noise);
        noise_field_destroy(ellipsoid_noise);
        grid_free(out);
        return diag_set(d, CLOUD_ERR_NOMEM, NULL, 0, 0, "out of memory");
    }
    const double cloud_factor = desc->noise.factor_percent / 100.0;
    const int rows_total = n[1] * n[2];

#pragma omp parallel for schedule(dynamic, 4) num_threads(threads)
    for (int row = 0; row < rows_total; row++) {
        int thread = 0;
#ifdef _OPENMP
        thread = omp_get_thread_num();
#endif
        double *sum = rows + (size_t)thread * (size_t)n[0];
        int j = row % n[1], k = row / n[1];
        double py = desc->min[1] + j, pz = desc->min[2] + k;
        int touched = 0;
        for (size_t e = 0; e < desc->ellipsoid_count; e++) {
            const Ellipsoid *el = &desc->ellipsoids[e];
            int first, last;
            ellipsoid_row_span(el, cumulus ? model.ellipsoids[e].outer : el->semiaxis, desc->min,
                               n[0], py, pz, &first, &last);
            if (first > last)
                continue;
            if (!touched) {
                for (int i = 0; i < n[0]; i++)
                    sum[i] = 0.0;
                touched = 1;
            }
            double factor = el->noise_factor_percent / 100.0;
            for (int i = first; i <= last; i++) {
                /* A sum at 1 stays 1 (densities are never negative, the sum is clamped):
                 * the cumulus model, costly per voxel, skips the rest exactly. */
                if (cumulus && sum[i] >= 1.0)
                    continue;
                double px = desc->min[0] + i;
                double rho = cumulus ? cumulus_density(&model, e, px, py, pz)
                                     : generator_ellipsoid_density(el, px, py, pz);
                if (rho <= 0.0)
                    continue;
                if (factor > 0.0)
                    rho *= 1.0 + factor * noise_field_sample(ellipsoid_noise, px, py, pz);
                if (rho > 0.0)
                    sum[i] += rho;
            }
        }
        if (!touched)
            continue; /* the grid starts zeroed */
        float *dst = out->density + grid_index(out, 0, j, k);
        for (int i = 0; i < n[0]; i++) {
            double rho = clamp01(sum[i]);
            if (rho > 0.0 && cloud_noise)
                rho = clamp01(rho * (1.0 + cloud_factor *
                                               noise_field_sample(cloud_noise, desc->min[0] + i,
                                                                  py, pz)));
            dst[i] = (float)rho;
        }
    }
    free(rows);
    cumulus_model_free(&model);
    noise_field_destroy(cloud_noise);
    noise_field_destroy(ellipsoid_noise);
    return CLOUD_OK;
}
