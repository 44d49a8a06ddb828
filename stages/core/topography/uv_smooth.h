/* stages/core/topography/uv_smooth.h: the "spherical" box smoothing of a uv grid of vectors —
 * u-Unwrap3D's smooth_unwrap_params_3D_spherical(x, sigma_window=w, filter1d=True,
 * filter2d=False, filterALS=False) with its padding pad_unwrap_params_3D_spherical(x, 3w)
 *, which the outward propagation applies to its step directions.
 *
 * Input x: an M×N grid of 3-vectors (row r = u, column c = v; M·N·3 doubles, row-major,
 * component fastest).  With p = 3w the grid is extended to (M+2p)×(N+2p):
 *   columns, period N:  ext(r, c) = x(r, c mod N)                 (c in [−p, N+p−1])
 *   rows, through the poles with a column reversal, for k = 1..p:
 *       ext(−k, c) = ext(k, N−1−c),   ext(M−1+k, c) = ext(M−1−k, N−1−c)
 *   (rows 0 and M−1 are not repeated).  The period is N although column N−1 duplicates
 *   column 0, and c ↦ N−1−c reflects the longitude instead of continuing through the pole
 *   (φ ↦ φ+π): the reference's padding, kept by default.
 *   antipodal = 1 (an option, not the reference): period N−1 and ext(−k, c) = x(k, c + (N−1)/2)
 *   (and likewise at the other pole), the sphere's continuation, read with linear
 *   interpolation between two columns when N−1 is odd.
 * Then a box of 2w+1 taps, each 1/(2w+1), along the rows (axis 0) and then along the columns
 * (axis 1), in scipy's convolve1d arithmetic for a symmetric kernel
 *     y[i] = x[i]·b + Σ_{j=w..1} (x[i−j] + x[i+j])·b,
 * and the central M×N block is kept: y = (2w+1)⁻² Σ_{|a|,|b'|≤w} ext(r+a, c+b') up to
 * rounding, bit-identical to the reference.  w = 0 returns x (the reference fails there).
 *
 * Needs 3w ≤ N and 3w + 1 ≤ M (the reference's padding breaks beyond).  The smoother owns
 * its padded buffers (≈ (M+6w)(N+6w)·48 bytes); geo_topo_uv_smoother_free accepts NULL.  Rows
 * are split over OpenMP threads, each output computed by one thread in the order above.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_UV_SMOOTH_H
#define UF_STAGES_CORE_TOPOGRAPHY_UV_SMOOTH_H

#include "base/error.h"

typedef struct geo_topo_uv_smoother geo_topo_uv_smoother;

/* NULL with UF_EINVAL for M < 2, N < 2, w < 0 or a window too wide for the grid (the message
 * names the window), UF_ENOMEM. */
geo_topo_uv_smoother *geo_topo_uv_smoother_new(int M, int N, int w, int antipodal, uf_error *err);
void geo_topo_uv_smoother_free(geo_topo_uv_smoother *s);

/* out = the smoothed x (both M×N×3; out may alias x). */
void geo_topo_uv_smooth(geo_topo_uv_smoother *s, const double *x, double *out);

/* The padded grid itself ((M+6w)·(N+6w)·3 doubles into ext), for tests. */
void geo_topo_uv_pad(const geo_topo_uv_smoother *s, const double *x, double *ext);

#endif
