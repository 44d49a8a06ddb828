/* stages/core/volume/resample_iso.h: a binary volume of anisotropic voxels on an isotropic
 * working grid, by shape-based interpolation (Raya & Udupa 1990; Herman et al. 1992).
 *
 * Interpolating the 0/1 values themselves between slices far apart gives terraces: the
 * surface of a binary sampled every 0.5 µm along z and every 0.16 µm across is a staircase,
 * whose area is several per cent too large.  Instead the signed distance to the other class
 * is interpolated:
 *     f(p) = D_in(p) at a foreground voxel, −D_out(p) at a background one,
 * D the exact Euclidean distance in µm to the nearest voxel centre of the other class
 * (edt.h with sampling = spacing), so that along any axis f changes sign halfway between
 * two voxels of different classes.  f is sampled by trilinear interpolation (interp3.h) at
 * the working grid's points, point j at j·w µm (the same origin as voxel 0), which are at
 * source index u_k = j_k · w / spacing_k; and the result is the ramp
 *     out = clamp(½ + f / w, 0, 1)
 * (½ on the interpolated boundary, 0 or 1 half a working voxel away), a field the marching
 * cubes at level ½ meshes as it meshes a binary.
 *
 * Shapes and units: mask n0×n1×n2 bytes (non-zero = foreground), C order; spacing (s0, s1,
 * s2) µm per axis, > 0; w µm > 0.  out_dims[k] = ⌊(n_k − 1)·s_k / w⌋ + 1; *out (malloc'ed,
 * caller frees) out_dims[0]·out_dims[1]·out_dims[2] doubles, C order.  UF_ENOMEM when the
 * working grid would not fit; UF_EINVAL for a bad spacing or w.
 */
#ifndef UF_STAGES_CORE_VOLUME_RESAMPLE_ISO_H
#define UF_STAGES_CORE_VOLUME_RESAMPLE_ISO_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

int geo_resample_binary_iso(const uint8_t *mask, const size_t dims[3], const double spacing[3], double w,
                            size_t out_dims[3], double **out, uf_error *err);

#endif
