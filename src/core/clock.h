/* clock.h — wall-clock seconds for the stage timings and benchmarks (CLOCK_MONOTONIC). */
#ifndef CLOUD_CLOCK_H
#define CLOUD_CLOCK_H

#include <time.h>

static inline double clock_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#endif
