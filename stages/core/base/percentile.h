/* stages/core/base/percentile.h: numpy.percentile with its default linear method.
 *
 * The value at position q = p/100·(n−1) of the sorted x, between x[⌊q⌋] and x[⌊q⌋+1] with
 * numpy's lerp (a + t(b − a), or b − (b − a)(1 − t) for t ≥ ½), found by a deterministic
 * quickselect on a private copy: x is not changed, no full sort.  NaN ordering is not
 * defined (numpy's would give NaN): callers pass finite values.
 */
#ifndef UF_STAGES_CORE_BASE_PERCENTILE_H
#define UF_STAGES_CORE_BASE_PERCENTILE_H

#include <stddef.h>

#include "base/error.h"

/* numpy.percentile(x, p), n ≥ 1, 0 ≤ p ≤ 100.  Returns 0 or UF_ENOMEM. */
int geo_percentile(const double *x, size_t n, double p, double *out, uf_error *err);
/* The same for the m percentiles p[0..m-1] at once, from one copy of x: out[0..m-1]. */
int geo_percentiles(const double *x, size_t n, const double *p, size_t m, double *out, uf_error *err);

#endif
