/* pathtrace.h — method `pathtrace`: the project's Monte-Carlo ground truth (SPEC §6).
 *
 * Unbiased volume path tracing of the same scene as method nishita: the same camera
 * (one ray through each pixel's centre), grid, extinction, albedo and tabulated phase
 * function. From the eye, free paths are sampled exactly through the piecewise-constant
 * voxels (regular tracking: exponential optical depth, voxel traversal until it is used
 * up — exact, so no majorant is needed); at each scattering event the sun is connected
 * (next-event estimation) with its exact transmittance (ratio tracking against the voxels'
 * own extinction, which leaves no variance); the path goes on in a direction sampled from
 * the phase table. The first event is forced into the cloud (weighted by its probability).
 * No Russian roulette: with albedo 1 a path ends when it leaves the grid.
 *
 * Scattering order k = the k-th scattering event, so `order 3` here and in nishita
 * estimate the same quantity; max_order 0 means all orders. Alpha is the exact view-ray
 * transmittance, as in nishita. Each pixel's random stream is seeded from (seed, pixel),
 * so the image is the same for any thread count.
 */
#ifndef CLOUD_PATHTRACE_H
#define CLOUD_PATHTRACE_H

#include <stdint.h>

#include "diag.h"
#include "grid.h"
#include "image.h"
#include "camera.h"
#include "physics.h"
#include "render.h"
#include "render_params.h"

enum { PATHTRACE_ORDER_IMAGES = 4 }; /* orders 1, 2, 3, and all above 3 */

typedef struct PathTraceResult {
    Image image;                          /* radiance (all orders asked for) and alpha */
    Image orders[PATHTRACE_ORDER_IMAGES]; /* each order's share; alpha copied from image */
    Image standard_error;                 /* per pixel standard error of the radiance; alpha 1 */
    double relative_standard_error;       /* RMS standard error over covered pixels / their mean radiance */
    double samples_per_second;            /* camera paths per second of wall time */
    long long paths;
} PathTraceResult;

/* Renders with params->samples_per_pixel paths per pixel, params->seed, params->order
 * (0 = all). stats, when not NULL, gets the time in its STAGE_RAYCAST row and total. */
CloudStatus render_pathtrace(const VoxelGrid *grid, const RenderParams *params,
                             const RenderOptions *options, PathTraceResult *out,
                             RenderStats *stats, Diagnostic *d);

void pathtrace_result_free(PathTraceResult *result);

#endif
