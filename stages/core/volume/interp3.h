/* stages/core/volume/interp3.h: trilinear interpolation of a volume at points, with the semantics of
 * scipy.interpolate.RegularGridInterpolator((arange(n0), arange(n1), arange(n2)), vol,
 * method='linear', bounds_error=…, fill_value=…) — what u-Unwrap3D's map_intensity_interp3
 * builds (it passes bounds_error=False, fill_value=0).
 *
 * The grid is the voxel index grid: point (x0, x1, x2) is in voxel-index units, the same axis
 * order as the volume (mesh axis order for volumes made from meshes).  Per axis, with n ≥ 2:
 *     i = clamp(floor(x), 0, n−2),   y = x − i        (scipy's find_interval + norm distance)
 * and the value is the sum over the 8 corners c ∈ {0,1}³, in the order c = (0,0,0), (0,0,1),
 * (0,1,0), …, (1,1,1), of vol[i0+c0, i1+c1, i2+c2] · ((w0·w1)·w2) with w_d = y_d if c_d else
 * 1 − y_d, accumulated from 0.0 left to right: exactly scipy's arithmetic, so the result is
 * bit-identical.  An axis with n = 1 contributes its single sample with weight 1 (scipy's
 * wrap-around at index −1 gives the same).
 *
 * Out of bounds (some x_d < 0 or x_d > n_d − 1):
 *   bounds_error = 1                 the call fails with UF_EINVAL (NaN coordinates fail too)
 *   bounds_error = 0, fill_value     out = *fill_value (the reference: 0)
 *   bounds_error = 0, fill NULL      linear extrapolation from the edge cell (scipy None)
 * A point with a NaN coordinate gives NaN (when bounds_error is 0).
 *
 * Shapes: vol n0×n1×n2 doubles, C order (last index fastest); pts npts×3 doubles, row k =
 * (x0, x1, x2) of point k; out npts doubles, caller-allocated.
 */
#ifndef UF_STAGES_CORE_VOLUME_INTERP3_H
#define UF_STAGES_CORE_VOLUME_INTERP3_H

#include <stddef.h>

#include "base/error.h"

/* Samples vol at pts (see above).  Returns 0; UF_EINVAL for a zero dim or, with bounds_error,
 * the first point out of bounds (out unspecified); UF_ENOMEM when the volume size overflows. */
int geo_interp3_linear(const double *vol, const size_t dims[3], const double *pts, size_t npts, int bounds_error,
                       const double *fill_value, double *out, uf_error *err);

#endif
