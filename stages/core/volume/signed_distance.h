/* stages/core/volume/signed_distance.h: the signed distance function of a binary volume, built as
 * u-Unwrap3D's sdf_distance_transform(binary, rev_sign=True, method='edt') builds it.
 *
 * With pos = (binary != 0), neg = not pos, D_out = EDT(neg) (at background voxels: the
 * distance to the nearest foreground voxel) and D_in = EDT(pos) (at foreground voxels: the
 * distance to the nearest background voxel inside the array; the outside of the array is
 * not background), the reference computes, in float64,
 *
 *     res = D_out·neg − (D_in − 1)·pos,     phi = res · (−1)
 *
 * so  phi = D_in − 1 ≥ 0 inside (0 on the inner boundary layer, increasing inward) and
 *     phi = −D_out ≤ −1 outside.
 * The expression is evaluated term by term as numpy does (bool factors as 0.0 / 1.0), so the
 * signs of zeros match too.  EDTs are in voxel units (no sampling), as the reference calls
 * scipy.ndimage.distance_transform_edt without one.  An all-foreground binary inherits
 * scipy's phantom-feature distances (see edt.h); an all-background one gives
 * phi = −(phantom distance) everywhere, as the reference would.
 *
 * Shapes: binary n0×n1×n2 uint8 (C order, last index fastest); phi n0×n1×n2 double,
 * caller-allocated, must not alias binary.
 */
#ifndef UF_STAGES_CORE_VOLUME_SIGNED_DISTANCE_H
#define UF_STAGES_CORE_VOLUME_SIGNED_DISTANCE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* Fills phi (see above), with one two-sided EDT and no temporary volume.  Returns 0,
 * UF_EINVAL for a zero dim, UF_ENOMEM when sizes overflow or line buffers cannot be had. */
int geo_signed_distance(const uint8_t *binary, const size_t dims[3], double *phi, uf_error *err);

#endif
