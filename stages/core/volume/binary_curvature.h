/* stages/core/volume/binary_curvature.h: mean curvature of the surface of a binary volume, from its
 * signed distance function, as u-Unwrap3D's mean_curvature_binary computes it.
 *
 *     Φ  = signed distance (signed_distance.h): ≥ 0 inside, increasing inward
 *     g  = numpy.gradient(Φ) per axis, each component Gaussian-smoothed (σ = smooth_gradient,
 *          reflect mode, truncate 4) when smooth_gradient > 0
 *     n  = g / (|g| + eps)                       (points inward)
 *     H  = −½ ∇·n                                (a ball of radius R: H ≈ +1/R, convex > 0)
 *     H  ← gaussian_filter(H, σ = smooth)        when smooth > 0
 *     mask: H = NaN outside dilation(B, ball(smooth)) \ erosion(B, ball(smooth)), skimage's
 *           border rules (dilation reads 0 outside, erosion 1); smooth must be an integer then
 *
 * Shapes: binary n0×n1×n2 uint8 (non-zero = inside), C order, last index fastest; H and sdf
 * n0×n1×n2 doubles; normals 3·n0·n1·n2 doubles, component c at normals + c·N (the reference's
 * (3, n0, n1, n2) array).  Units: 1/voxel.  All outputs caller-allocated; normals and sdf may
 * be NULL when not wanted.
 */
#ifndef UF_STAGES_CORE_VOLUME_BINARY_CURVATURE_H
#define UF_STAGES_CORE_VOLUME_BINARY_CURVATURE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef struct geo_binary_curvature_opts {
    double smooth;          /* σ of the final smoothing of H; ≤ 0 = none (the reference's None) */
    int mask;               /* set H to NaN off the surface shell of width `smooth` */
    double smooth_gradient; /* σ of the gradient smoothing; ≤ 0 = none */
    double eps;             /* added to |g|; the reference's 1e-12 */
} geo_binary_curvature_opts;

/* Computes H (and normals, sdf when non-NULL).  Uses about 8·N·8 bytes of temporaries.
 * Returns 0; UF_EINVAL for a dimension < 2 or a non-integer smooth with mask; UF_ENOMEM. */
int geo_mean_curvature_binary(const uint8_t *binary, const size_t dims[3], const geo_binary_curvature_opts *o,
                              double *H, double *normals, double *sdf, uf_error *err);

#endif
