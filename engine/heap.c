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

#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

enum { HUGE = 2 << 20 };

int uf_heap_prepare(size_t reserve) {
    if (reserve < HUGE) return 0;
    if (reserve > ((size_t)1 << 30)) reserve = (size_t)1 << 30;
    int pad = (int)reserve;
    if (!mallopt(M_ARENA_MAX, 1) || !mallopt(M_MMAP_THRESHOLD, pad) || !mallopt(M_TRIM_THRESHOLD, 2 * pad) ||
        !mallopt(M_TOP_PAD, pad)) {
        uf_heap_restore();
        return 0;
    }
    /* a block larger than the current top makes malloc grow the heap now, by itself + pad */
    char *probe = malloc(256 << 10);
    if (!probe) return 1;
    uintptr_t from = ((uintptr_t)probe + HUGE - 1) & ~(uintptr_t)(HUGE - 1), to = (uintptr_t)sbrk(0);
    free(probe);
    if (to > from + HUGE) (void)madvise((void *)from, (to - from) & ~(uintptr_t)(HUGE - 1), MADV_HUGEPAGE);
    return 1;
}

void uf_heap_restore(void) {
    mallopt(M_ARENA_MAX, 0); /* 0: glibc's own limit (8 per core) */
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
    mallopt(M_TRIM_THRESHOLD, 128 << 10);
    mallopt(M_TOP_PAD, 128 << 10);
}
