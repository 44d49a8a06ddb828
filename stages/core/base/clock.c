/* stages/core/base/clock.c: the kernels' clocks (see clock.h). */
#include "stages/core/base/clock.h"

#include <time.h>

static double seconds(clockid_t id) {
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double geo_wall_seconds(void) { return seconds(CLOCK_MONOTONIC); }

double geo_thread_cpu_seconds(void) { return seconds(CLOCK_THREAD_CPUTIME_ID); }

double geo_process_cpu_seconds(void) { return seconds(CLOCK_PROCESS_CPUTIME_ID); }
