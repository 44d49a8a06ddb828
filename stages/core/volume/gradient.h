/* stages/core/volume/gradient.h: numpy.gradient and the divergence built from it, on 3D volumes.
 *
 * numpy.gradient(f, h, axis=d) with edge_order=1, along one axis of length n ≥ 2:
 *     g[i]   = (f[i+1] − f[i−1]) / (2·h)       0 < i < n−1   (second-order central)
 *     g[0]   = (f[1] − f[0]) / h                              (first-order one-sided)
 *     g[n−1] = (f[n−1] − f[n−2]) / h
 * evaluated exactly in this form, so results are bit-identical to numpy's.  h is the sample
 * spacing along that axis (numpy's scalar `varargs`).  Like numpy, an axis with fewer than 2
 * samples is an error.  Exact for polynomials of degree ≤ 2 in the interior and degree ≤ 1
 * at the two edge samples.
 *
 * Shapes: f and every output are n0×n1×n2 doubles in C order (element [i0,i1,i2] at
 * (i0*n1+i1)*n2+i2, last index fastest), caller-allocated, not aliasing an input.
 * spacing = (h0, h1, h2) or NULL for (1, 1, 1); units of the result: f per spacing unit.
 */
#ifndef UF_STAGES_CORE_VOLUME_GRADIENT_H
#define UF_STAGES_CORE_VOLUME_GRADIENT_H

#include <stddef.h>

#include "base/error.h"

/* g = ∂f/∂i_axis (see above); axis 0, 1 or 2.  Returns 0 or UF_EINVAL (bad axis, an axis
 * with < 2 samples, spacing not finite and non-zero), UF_ENOMEM if sizes overflow. */
int geo_gradient_axis(const double *f, const size_t dims[3], int axis, double h, double *g, uf_error *err);

/* The three components of numpy.gradient(f, h0, h1, h2): g0 = ∂f/∂i0, g1, g2 (any of them
 * may be NULL to skip it).  Errors as geo_gradient_axis. */
int geo_gradient(const double *f, const size_t dims[3], const double *spacing, double *g0, double *g1, double *g2,
                 uf_error *err);

/* div = ∂v0/∂i0 + ∂v1/∂i1 + ∂v2/∂i2, each term as numpy.gradient along its axis, summed
 * in that order ((t0 + t1) + t2) as numpy sums the three arrays; no temporaries.  Errors as
 * geo_gradient_axis. */
int geo_divergence(const double *v0, const double *v1, const double *v2, const size_t dims[3],
                   const double *spacing, double *div, uf_error *err);

#endif
