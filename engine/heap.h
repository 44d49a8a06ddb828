/* engine/heap.h: the allocator settings of an engine process that is about to plan a big
 * workflow.
 *
 * A no-op rerun of a 5000-stage workflow touches about 16 MiB of fresh heap (the parsed
 * YAML, params, results, the plan state), and on the VMs we run on a page fault costs
 * 12-45 us: 4000 of them were a third of the run's CPU time.  uf_heap_prepare grows the heap
 * once by `reserve` bytes of address space, keeps large blocks and the look-ahead thread's
 * blocks in it (one arena), and advises the kernel to back it with transparent huge pages,
 * so fresh memory comes 2 MiB per fault.  Only address space is reserved: the memory used
 * is what is touched, rounded to 2 MiB.  Stage children get the stages' settings back
 * (uf_heap_restore, uf_heap_for_stages below).
 * These are process-wide settings: only the program (cli.c), never library code, calls
 * uf_heap_prepare and uf_heap_for_stages, and only before it starts threads.
 */
#ifndef UF_ENGINE_HEAP_H
#define UF_ENGINE_HEAP_H

#include <stddef.h>

/* Returns 1 when the settings were applied (then children should call uf_heap_restore). */
int uf_heap_prepare(size_t reserve);
/* Back to the stages' settings (uf_heap_for_stages) and glibc's top pad and arena count, in
 * a child after fork. */
void uf_heap_restore(void);

/* The allocator settings of a process that runs stages, set by the program (cli.c) once at
 * its start, before any thread, and inherited by every stage's forked child.
 *
 * A stage touches fresh memory for most of what it holds: the seed workflow's stages took
 * 1.85 million minor faults (7.4 GB in 4 KiB pages: volumes, meshes read in, CHOLMOD's
 * factors), at 5-10 us each here 16 s of system time out of 125 s of CPU.  So: the heap is
 * grown once by UF_HEAP_STAGE_KEEP of address space (M_TOP_PAD) and advised huge pages
 * (MADV_HUGEPAGE), so that memory comes 2 MiB per fault; every child inherits that untouched
 * reservation.  Blocks below UF_HEAP_STAGE_KEEP come from the heap (M_MMAP_THRESHOLD: glibc
 * would map a block of 128 KiB..32 MiB and more with a mapping of its own, in small pages,
 * unmapped again by free()), and free() never gives the top back (M_TRIM_THRESHOLD), so a
 * kernel that frees and reallocates a big array per iteration reuses the same pages.  A
 * stage's resident memory then does not shrink after its peak, which is what its peak memory
 * (the provenance's peak_rss_kb, the scheduler's need) counts anyway; it is counted in 2 MiB
 * steps.  Returns 1 when applied, 0 when glibc refused (an ASan build: nothing changes). */
enum { UF_HEAP_STAGE_KEEP = 1 << 30 };
int uf_heap_for_stages(void);

#endif
