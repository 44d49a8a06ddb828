/* stages/core/base/finite.h: the finiteness check of an iterate (a flow's positions after each
 * step), so that a flow that goes NaN or ±inf stops there or fails, never hands the values on.
 * Header-only: one loop, called once per iterate. */
#ifndef UF_STAGES_CORE_BASE_FINITE_H
#define UF_STAGES_CORE_BASE_FINITE_H

#include <math.h>
#include <stddef.h>

/* The index of the first entry of x[0..n-1] that is NaN or ±inf, or n when all are finite. */
static inline size_t geo_first_nonfinite(const double *x, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i])) return i;
    return n;
}

#endif
