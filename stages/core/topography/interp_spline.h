/* stages/core/topography/interp_spline.h: scipy RegularGridInterpolator's 'cubic', 'quintic'
 * and 'pchip' on the unit voxel grid (the maths in interp_spline.c); used by
 * geo_topo_map_intensity (interp.h), which handles fill, NaN and cast_uint8. */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_INTERP_SPLINE_H
#define UF_STAGES_CORE_TOPOGRAPHY_INTERP_SPLINE_H

#include <stddef.h>

#include "base/error.h"
#include "stages/core/volume/volume.h"

/* out[p] for the n points pts (n×3, voxel-index units, inside [0, n_d − 1] on every axis)
 * whose skip[p] is 0 (others untouched): the not-a-knot interpolating spline of degree 3 or 5
 * (pchip = 0), or scipy's axis-by-axis pchip (pchip = 1, degree ignored).  Every axis needs
 * more than degree samples (pchip: 4), as scipy requires: UF_EINVAL naming it; UF_ENOMEM (the
 * B-splines hold one double per voxel). */
int geo_topo_spline_interp(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                           int degree, int pchip, const unsigned char *skip, double *out, uf_error *err);

#endif
