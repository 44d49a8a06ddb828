/* stages/core/base/big_alloc.c: huge-page advised allocations (see big_alloc.h). */
#include "stages/core/base/big_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

enum { HUGE_PAGE = 2u << 20, BIG_ENOUGH = 4u << 20 };

void *geo_big_malloc(size_t bytes) {
    if (bytes < BIG_ENOUGH) return malloc(bytes ? bytes : 1);
    void *p = NULL;
    if (posix_memalign(&p, HUGE_PAGE, bytes)) return NULL;
#ifdef MADV_HUGEPAGE
    (void)madvise(p, bytes & ~(size_t)(HUGE_PAGE - 1), MADV_HUGEPAGE); /* advice only */
#endif
    return p;
}

void *geo_big_calloc(size_t n, size_t size) {
    if (size && n > SIZE_MAX / size) return NULL;
    const size_t bytes = n * size;
    if (bytes < BIG_ENOUGH) return calloc(n ? n : 1, size ? size : 1);
    void *p = geo_big_malloc(bytes);
    if (p) memset(p, 0, bytes);
    return p;
}
