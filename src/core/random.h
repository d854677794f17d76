/* random.h — PCG32 (O'Neill 2014, pcg-random.org), explicit state, no globals.
 *
 * Each pixel of a Monte-Carlo render gets its own stream, seeded from (seed, pixel), so
 * results do not depend on how pixels are shared among threads.
 */
#ifndef CLOUD_RANDOM_H
#define CLOUD_RANDOM_H

#include <stdint.h>

typedef struct Random {
    uint64_t state, increment;
} Random;

static inline uint32_t random_next_u32(Random *r)
{
    uint64_t old = r->state;
    r->state = old * 6364136223846793005ULL + r->increment;
    uint32_t xorshifted = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = (uint32_t)(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
}

/* Stream `sequence` of generator `seed`. */
static inline void random_seed(Random *r, uint64_t seed, uint64_t sequence)
{
    r->state = 0u;
    r->increment = (sequence << 1u) | 1u;
    random_next_u32(r);
    r->state += seed;
    random_next_u32(r);
}

/* Uniform in [0,1), with 32 random bits. */
static inline double random_uniform(Random *r)
{
    return (double)random_next_u32(r) * (1.0 / 4294967296.0);
}

#endif
