/* stages/core/topography/resample.h: the two re-samplings around the Poisson distance of Step 5,
 * with the reference's (different) conventions.
 *
 * Down: scipy.ndimage.zoom(a, 1/ds, order=1) (grid_mode False, mode 'constant', cval 0):
 *     output length Q = round(P/ds), Python's round (half to even, on the double P·(1/ds));
 *     output sample o reads input position c = o·z with z = (P−1)/(Q−1) (1 when Q = 1):
 *     corner-aligned, first and last samples on the first and last input samples;
 *     multilinear, i = floor(c), t = c − i, per axis weights (1 − t, t), a neighbour past the
 *     end reads 0; value = Σ over the 8 corners (axis 2 fastest) of ((v·w0)·w1)·w2.
 *   geo_topo_downsample_binary applies it to 255·B and keeps value/255 > 0.5.
 * Up: skimage.transform.resize(u, P, order=1, preserve_range=True) (skimage ≥ 0.19):
 *     ndimage.zoom(u, P/Q, order=1, mode='mirror', grid_mode=True): output voxel p reads
 *     c = (p + 0.5)·(Q/P) − 0.5 (centre-aligned), reflected about the edge samples
 *     (c < 0 → −c, c > Q−1 → 2(Q−1) − c), multilinear as above; then clipped to
 *     [min u, max u].
 * The two maps do not invert each other: a ramp comes back magnified by ≈ 0.86 % about the
 * centre for P = 350, Q = 88 — the reference's behaviour, kept.
 *
 * Volumes are C order (last index fastest).  Voxels are split over OpenMP threads, each
 * computed by one thread: the result does not depend on the thread count.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_RESAMPLE_H
#define UF_STAGES_CORE_TOPOGRAPHY_RESAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* round(P·z) with ties to even (Python's round of the double product). */
size_t geo_topo_zoom_size(size_t P, double z);

/* The down-sampled binary of B (dims P) into *out (malloc'd, freed by the caller) of dims q:
 * zoom(255·B, 1/ds)/255 > 0.5.  ds finite and > 0.  Returns 0, UF_EINVAL (bad ds, an output
 * axis of length 0), UF_ENOMEM. */
int geo_topo_downsample_binary(const uint8_t *B, const size_t P[3], double ds, uint8_t **out, size_t q[3],
                               uf_error *err);

/* resize(u, P, order=1, preserve_range=True) of u (dims Q) into out (dims P, caller-allocated).
 * Returns 0, UF_EINVAL for a zero dimension. */
int geo_topo_resize_linear(const double *u, const size_t Q[3], const size_t P[3], double *out, uf_error *err);

/* The same for the output voxels lo + (0 .. n−1) only (out n0×n1×n2): equal to those voxels of
 * the whole resize (the clip still uses u's global range). */
int geo_topo_resize_linear_box(const double *u, const size_t Q[3], const size_t P[3], const size_t lo[3],
                               const size_t n[3], double *out, uf_error *err);

#endif
