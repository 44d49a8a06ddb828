/* engine/heap.c: see heap.h.
 *
 * glibc's malloc grows the main heap with brk by the request plus M_TOP_PAD; a heap grown in
 * one step of `reserve` bytes is one mapping in which every aligned 2 MiB range can be a
 * huge page once madvise(MADV_HUGEPAGE) has marked it (the system's THP mode is "madvise"
 * on Debian).  M_MMAP_THRESHOLD keeps blocks below `reserve` in that heap instead of their
 * own mappings, M_TRIM_THRESHOLD stops free() from giving the top back, and M_ARENA_MAX 1
 * puts the look-ahead thread's blocks there too (its own arena would be a fresh, small-page
 * heap).  If brk cannot grow (glibc then maps instead), the advice misses and nothing else
 * changes.
 */
#include "engine/heap.h"

#include <limits.h>
#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

enum { HUGE = 2 << 20 };

/* Grows the heap now, unless its free top already holds half of `want`: a block larger than
 * the top makes malloc grow it by that block + M_TOP_PAD; then advises huge pages over the
 * aligned free top. */
static void grow_and_advise(size_t want) {
    char *probe = malloc(256 << 10);
    if (!probe) return;
    uintptr_t top = (uintptr_t)sbrk(0);
    if (top > (uintptr_t)probe && top - (uintptr_t)probe < want / 2) { /* too little: grow it */
        size_t more = (size_t)(top - (uintptr_t)probe) + HUGE;
        free(probe);
        if (!(probe = malloc(more))) return;
        top = (uintptr_t)sbrk(0);
    }
    uintptr_t from = ((uintptr_t)probe + HUGE - 1) & ~(uintptr_t)(HUGE - 1);
    free(probe);
    if (top > from + HUGE) (void)madvise((void *)from, (top - from) & ~(uintptr_t)(HUGE - 1), MADV_HUGEPAGE);
}

int uf_heap_prepare(size_t reserve) {
    if (reserve < HUGE) return 0;
    if (reserve > ((size_t)1 << 30)) reserve = (size_t)1 << 30;
    int pad = (int)reserve;
    if (!mallopt(M_ARENA_MAX, 1) || !mallopt(M_MMAP_THRESHOLD, pad) || !mallopt(M_TRIM_THRESHOLD, INT_MAX) ||
        !mallopt(M_TOP_PAD, pad)) {
        uf_heap_restore();
        return 0;
    }
    grow_and_advise(reserve);
    return 1;
}

/* The stages' thresholds and pad (heap.h); 0 when glibc refused one. */
static int stage_settings(void) {
    return mallopt(M_MMAP_THRESHOLD, UF_HEAP_STAGE_KEEP) && mallopt(M_TOP_PAD, UF_HEAP_STAGE_KEEP) &&
           mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

void uf_heap_restore(void) {
    mallopt(M_ARENA_MAX, 0); /* 0: glibc's own limit (8 per core) */
    (void)stage_settings();
}

int uf_heap_for_stages(void) {
    if (!stage_settings()) return 0;
    grow_and_advise(UF_HEAP_STAGE_KEEP);
    return 1;
}
