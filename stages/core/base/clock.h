/* stages/core/base/clock.h: the two clocks the kernels time their phases with, in seconds
 * as a double (for the timings they report in their results; never for a decision that
 * changes an output).
 *   geo_wall_seconds        CLOCK_MONOTONIC: elapsed time, from an arbitrary origin
 *   geo_thread_cpu_seconds  CLOCK_THREAD_CPUTIME_ID: CPU time of the calling thread (robust to
 *                           a loaded machine; it does not count other threads' work)
 *   geo_process_cpu_seconds CLOCK_PROCESS_CPUTIME_ID: CPU time of the whole process, all its
 *                           threads (for a phase that runs OpenMP loops)
 */
#ifndef UF_STAGES_CORE_BASE_CLOCK_H
#define UF_STAGES_CORE_BASE_CLOCK_H

double geo_wall_seconds(void);
double geo_thread_cpu_seconds(void);
double geo_process_cpu_seconds(void);

#endif
