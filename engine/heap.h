/* engine/heap.h: the allocator settings of an engine process that is about to plan a big
 * workflow.
 *
 * A no-op rerun of a 5000-stage workflow touches about 16 MiB of fresh heap (the parsed
 * YAML, params, results, the plan state), and on the VMs we run on a page fault costs
 * 12-45 us: 4000 of them were a third of the run's CPU time.  uf_heap_prepare grows the heap
 * once by `reserve` bytes of address space, keeps large blocks and the look-ahead thread's
 * blocks in it (one arena), and advises the kernel to back it with transparent huge pages,
 * so fresh memory comes 2 MiB per fault.  Only address space is reserved: the memory used
 * is what is touched, rounded to 2 MiB.  Stage children get glibc's default values back
 * (uf_heap_restore), so a stage allocates as it would anywhere else, except that glibc's
 * sliding mmap threshold stays at its starting 128 KiB once set explicitly.
 * These are process-wide settings: only the program (cli.c), never library code, calls
 * uf_heap_prepare, and only before it starts threads.
 */
#ifndef UF_ENGINE_HEAP_H
#define UF_ENGINE_HEAP_H

#include <stddef.h>

/* Returns 1 when the settings were applied (then children should call uf_heap_restore). */
int uf_heap_prepare(size_t reserve);
/* glibc's default thresholds, top pad and arena count (in a child after fork). */
void uf_heap_restore(void);

#endif
