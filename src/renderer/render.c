/* render.c — what every method shares (see render.h). */
#include "render.h"

#ifdef _OPENMP
#include <omp.h>
#endif

int render_threads_begin(const RenderOptions *options)
{
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    if (options && options->threads > 0)
        omp_set_num_threads(options->threads);
    return saved;
#else
    (void)options;
    return 1;
#endif
}

void render_threads_end(int saved)
{
#ifdef _OPENMP
    omp_set_num_threads(saved);
#else
    (void)saved;
#endif
}

const char *render_stage_name(RenderStage stage)
{
    switch (stage) {
    case STAGE_PHASE: return "phase function table";
    case STAGE_PATTERN: return "reference pattern";
    case STAGE_SUNLIGHT: return "sunlight (absorption)";
    case STAGE_SCATTERING: return "scattered intensities";
    case STAGE_RAYCAST: return "image (ray casting)";
    case STAGE_COUNT: break;
    }
    return "?";
}
