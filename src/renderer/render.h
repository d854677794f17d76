/* render.h — what every method shares: the stages of the thesis' table and their figures,
 * render options (threads, progress) and the thread-count helpers. The methods themselves
 * are method.h's table: nishita (nishita.h), pathtrace (pathtrace.h), full (full.h); the
 * ray caster two of them share is raycast.h.
 */
#ifndef CLOUD_RENDER_H
#define CLOUD_RENDER_H

#include <stddef.h>

#include "diag.h"

typedef enum RenderStage {
    STAGE_PHASE = 0,
    STAGE_PATTERN,
    STAGE_SUNLIGHT,
    STAGE_SCATTERING,
    STAGE_RAYCAST,
    STAGE_COUNT
} RenderStage;

typedef struct RenderStats {
    double seconds[STAGE_COUNT];
    size_t bytes[STAGE_COUNT];  /* memory each stage's results hold */
    double pattern_density;     /* ρ_p the pattern assumed */
    double total_seconds;
    /* method full: what its light tracing did */
    long long events, photons_sun, photons_sky;
    int cell, smoothing_passes;
} RenderStats;

/* Called now and then from the ray casting, with the fraction of rows done. */
typedef void (*RenderProgress)(void *user, double fraction);

typedef struct RenderOptions {
    int threads;                /* 0: all */
    RenderProgress progress;    /* may be NULL */
    void *progress_user;
} RenderOptions;

/* Sets the OpenMP thread count that options ask for (0: leave it) and returns the one
 * before, for render_threads_end to put back. */
int render_threads_begin(const RenderOptions *options);
void render_threads_end(int saved);

/* The stage names of the thesis' table (SPEC §9). */
const char *render_stage_name(RenderStage stage);

#endif
