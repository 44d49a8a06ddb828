/* stages/core/volume/gaussian.h: Gaussian filter of a 3D double volume, scipy.ndimage semantics.
 *
 * geo_gaussian_filter(in, dims, sigma, mode, cval, truncate, out) computes what
 * scipy.ndimage.gaussian_filter(in, sigma, mode=mode, cval=cval, truncate=truncate) computes
 * (order 0): for each axis d with sigma[d] > 1e-15, in the order 0, 1, 2, a 1-D correlation
 *
 *     y[i] = Σ_{j=−r…r} w[j] · x[i + j],      r = int(truncate·σ + 0.5)
 *     w[j] = exp(−0.5/σ² · j²) / Σ_k exp(−0.5/σ² · k²)
 *
 * with x extended beyond [0, n−1] by the boundary mode.  The sum runs as scipy's symmetric
 * correlate1d does it, y[i] = w[0]x[i] + Σ_{j=r…1} (x[i−j] + x[i+j])·w[j], and the kernel sum is
 * numpy's pairwise sum: given the same weights the result is bit-identical to scipy's (tested).
 * The weights themselves can differ by an ulp where numpy's vectorised exp and the C library's
 * exp round differently, which moves outputs by ~1e-16 (measured ≤ 2.2e-16 on values in
 * [−0.5, 1.5]).
 * skimage.filters.gaussian(..., mode='nearest', preserve_range=True) is the same filter with
 * GEO_BOUNDARY_NEAREST.  Axes with sigma ≤ 1e-15 are skipped, as in scipy.
 *
 * Shapes and units: in and out are n0×n1×n2 doubles in C order (last index fastest); sigma is
 * in voxels per axis; dims entries ≥ 1.  out may alias in (then a temporary copy of the
 * volume is made).  Axis 0 is one pass over the volume into out, axes 1 and 2 follow slab by
 * slab in out; work is split over OpenMP threads (static schedule) with every output element
 * computed by one thread with the operations above in that order, so results do not depend on
 * the thread count or the CPU's SIMD width.  Per thread the filter allocates O((2r+2)·n2)
 * doubles of buffers.
 */
#ifndef UF_STAGES_CORE_VOLUME_GAUSSIAN_H
#define UF_STAGES_CORE_VOLUME_GAUSSIAN_H

#include <stddef.h>

#include "base/error.h"

/* How a line is extended past its ends (scipy.ndimage `mode` names). */
typedef enum geo_boundary {
    GEO_BOUNDARY_REFLECT = 0, /* 'reflect' (scipy's default): d c b a | a b c d | d c b a */
    GEO_BOUNDARY_NEAREST,     /* 'nearest':                   a a a a | a b c d | d d d d */
    GEO_BOUNDARY_CONSTANT,    /* 'constant' (cval):           k k k k | a b c d | k k k k */
    GEO_BOUNDARY_MIRROR,      /* 'mirror':                      d c b | a b c d | c b a   */
    GEO_BOUNDARY_WRAP         /* 'wrap':                      a b c d | a b c d | a b c d */
} geo_boundary;

/* The index in [0, n) that position i (any integer) of a line of length n ≥ 1 reads under
 * `mode`, or −1 where the constant mode reads cval. */
ptrdiff_t geo_boundary_index(geo_boundary mode, ptrdiff_t i, size_t n);

/* scipy's kernel radius int(truncate·sigma + 0.5); −1 if sigma or truncate is negative or
 * not finite or the radius would exceed 1<<20. */
int geo_gaussian_radius(double sigma, double truncate);

/* Fills w[0..2r] with the normalised sampled Gaussian of `sigma` (> 0) on offsets −r…r, as
 * scipy's _gaussian_kernel1d(sigma, 0, r). */
void geo_gaussian_kernel(double sigma, int radius, double *w);

/* Filters in into out (see above).  sigma[3] ≥ 0 per axis, truncate ≥ 0 (scipy: 4.0), cval
 * only read for GEO_BOUNDARY_CONSTANT.  Returns 0; UF_EINVAL for a zero dim, a bad sigma,
 * truncate or mode; UF_ENOMEM when sizes overflow or memory runs out (out unspecified). */
int geo_gaussian_filter(const double *in, const size_t dims[3], const double sigma[3], geo_boundary mode,
                        double cval, double truncate, double *out, uf_error *err);

#endif
