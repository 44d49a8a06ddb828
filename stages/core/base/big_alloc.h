/* stages/core/base/big_alloc.h: allocations of large arrays (volumes, stacks) backed by
 * transparent huge pages where the kernel offers them (THP in "madvise" mode, Debian's
 * default).  A volume of 100 MB touched for the first time costs 25,600 page faults with 4 KiB
 * pages and 50 with 2 MiB ones, and the random-access look-ups into it (trilinear sampling,
 * strided passes along axis 0) miss the TLB far less.  On this project's 2-core VM that was
 * 0.6–0.9 s of the 3.3–3.9 s CPU of build_topography_space_from_Suv on blobby_vox
 * (bench/topography_bench.c).  Contents and arithmetic are unchanged: only where the bytes
 * live.
 *
 * geo_big_malloc(bytes)  like malloc; blocks of at least 4 MiB are 2 MiB-aligned and advised
 *                        MADV_HUGEPAGE (the advice may be ignored; failure to advise is not an
 *                        error).  NULL when out of memory (bytes 0 gives a valid pointer).
 * geo_big_calloc(n, size) like calloc (zeroed; NULL on overflow or out of memory).
 * Ownership: the caller frees the block with free() (accepts NULL).  Thread-safe, no state.
 */
#ifndef UF_STAGES_CORE_BASE_BIG_ALLOC_H
#define UF_STAGES_CORE_BASE_BIG_ALLOC_H

#include <stddef.h>

void *geo_big_malloc(size_t bytes);
void *geo_big_calloc(size_t n, size_t size);

#endif
