/* big_alloc.c — zeroed large arrays on huge pages (see big_alloc.h). */
#define _DEFAULT_SOURCE /* madvise() and MADV_HUGEPAGE */
#include "big_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

enum { HUGE_PAGE = 2u << 20, BIG_ARRAY = 2 * HUGE_PAGE };

void *big_calloc(size_t count, size_t size)
{
    if (size != 0 && count > SIZE_MAX / size)
        return NULL;
    size_t bytes = count * size;
#ifdef MADV_HUGEPAGE
    if (bytes >= BIG_ARRAY && bytes <= SIZE_MAX - HUGE_PAGE) {
        size_t rounded = (bytes + HUGE_PAGE - 1) / HUGE_PAGE * HUGE_PAGE;
        void *p = aligned_alloc(HUGE_PAGE, rounded);
        if (p) {
            (void)madvise(p, rounded, MADV_HUGEPAGE); /* a hint: refused, it is plain memory */
            memset(p, 0, bytes);
            return p;
        }
    }
#endif
    return calloc(count, size);
}
