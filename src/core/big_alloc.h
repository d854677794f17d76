/* big_alloc.h — zeroed arrays large enough for the TLB to matter, on huge pages.
 *
 * A photon's or a view ray's walk through a 256 × 192 × 256 grid steps 196 KB at each z
 * step: with 4 KB pages nearly every step of the walk is a TLB miss as well as a cache
 * miss. Where the system has transparent huge pages in `madvise` mode (Debian's
 * default), an array of 4 MB or more is aligned to 2 MB and marked MADV_HUGEPAGE, so
 * the grid, the light tracer's sums and the voxel fields are mapped 2 MB at a time
 * (light tracing of examples/cumulus_mediocris: 12 % less CPU). Smaller arrays, and
 * systems without it, get calloc. Free with free().
 */
#ifndef CLOUD_BIG_ALLOC_H
#define CLOUD_BIG_ALLOC_H

#include <stddef.h>

/* count × size bytes of zeros, or NULL when out of memory (or the product overflows). */
void *big_calloc(size_t count, size_t size);

#endif
