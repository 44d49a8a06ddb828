/* stages/core/volume/edt.h: exact Euclidean distance transform of a 3D binary volume.
 *
 * Semantics of scipy.ndimage.distance_transform_edt(input, sampling): every voxel with a
 * non-zero value gets the Euclidean distance to the nearest voxel whose value is zero; zero
 * voxels get 0.  Voxels outside the array do not count as zero.  Exact (no chamfer
 * approximation) and linear in the number of voxels: the squared distance is separable,
 *
 *     D²(p) = min over zero voxels q of  Σ_d (s_d (p_d − q_d))²,
 *
 * so one 1-D pass per axis computes it (Felzenszwalb & Huttenlocher 2012, "Distance
 * transforms of sampled functions": the lower envelope of parabolas f(q) + (s(p − q))²).
 *
 * Shapes and units:
 *   in     n0×n1×n2 uint8, C order (element [i0,i1,i2] at (i0*n1+i1)*n2+i2); 0 = background
 *   dims   (n0, n1, n2); every entry ≥ 1 (use 1 for a 2-D or 1-D volume)
 *   sampling  voxel size per axis (s0, s1, s2) > 0, or NULL for (1,1,1); distances are in
 *          the units of sampling
 *   out    n0×n1×n2 double, caller-allocated; must not alias `in`
 *
 * Rounding: the squared distance is accumulated as ((s0·d0)² + (s1·d1)²) + (s2·d2)² with
 * integer voxel offsets d, as scipy accumulates it, then square-rooted; for unit sampling
 * every squared distance is an exact integer, so the result is bit-identical to scipy.
 *
 * Quirk kept from scipy: when the volume has no zero voxel at all, scipy's feature transform
 * points every voxel at the phantom index (−1, 0, 0) and reports the distance to it,
 * sqrt((s0(i0+1))² + (s1 i1)² + (s2 i2)²).  geo_edt returns the same values, so that callers
 * (the signed distance of an all-foreground binary) agree with the reference.
 *
 * Threads: lines are distributed over OpenMP threads when the build has OpenMP; every output
 * element is computed by exactly one thread, so the result does not depend on the count.
 */
#ifndef UF_STAGES_CORE_VOLUME_EDT_H
#define UF_STAGES_CORE_VOLUME_EDT_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* Fills out with the distance (squared = 0) or the squared distance (squared = 1) from each
 * voxel to the nearest zero voxel of in.  Returns 0, UF_EINVAL for a zero dim or a
 * sampling entry that is not finite and > 0, UF_ENOMEM when the sizes overflow or the
 * per-thread line buffers cannot be allocated (out is then unspecified). */
int geo_edt(const uint8_t *in, const size_t dims[3], const double *sampling, int squared,
            double *out, uf_error *err);

/* The two-sided transform: out[x] = distance from x to the nearest voxel of the other class
 * ((in != 0) differs from x's), i.e. EDT(in) on the non-zero voxels and EDT(in == 0) on the
 * zero voxels, in one buffer and one run (the two transforms are zero on each other's
 * support, so one buffer holds both).  Equal, bit for bit, to combining two geo_edt calls.
 * When one class is empty every voxel gets the phantom-feature distance, as scipy's EDT of
 * the non-empty class would give.  Errors as geo_edt. */
int geo_edt_two_sided(const uint8_t *in, const size_t dims[3], const double *sampling, int squared,
                      double *out, uf_error *err);

#endif
