/* stages/core/volume/morphology.h: binary morphology on 3D volumes, scipy.ndimage / skimage semantics.
 *
 * Volumes are n0×n1×n2 uint8 in C order (element [i0,i1,i2] at (i0*n1+i1)*n2+i2, last index
 * fastest); any non-zero value is true; outputs hold 0 or 1.  A structuring element S is a
 * k0×k1×k2 uint8 array with odd k_d, centred at (k0/2, k1/2, k2/2) (scipy origin 0); its
 * true entries are the offsets s.
 *
 *   ball(r)        skimage.morphology.ball(r): the (2r+1)³ offsets with s0²+s1²+s2² ≤ r²
 *                  (7, 33, 123, 515 voxels for r = 1, 2, 3, 5)
 *   dilation       scipy binary_dilation:  out[x] = OR over s in S of in[x − s]
 *   erosion        scipy binary_erosion:   out[x] = AND over s in S of in[x + s]
 *                  In both, a position x ± s outside the array reads `border_value` (scipy's
 *                  default 0; skimage.morphology.binary_erosion passes 1, binary_dilation 0).
 *                  `iterations` ≥ 1 repeats the operation; < 1 repeats until nothing changes.
 *   fill_holes     scipy binary_fill_holes: every false voxel that is not connected to the
 *                  outside of the array through false voxels becomes true.  Connectivity 6
 *                  (scipy's default structure, faces), 18 (faces and edges) or 26 (all).
 *                  A scanline flood of the background from the array border: linear time.
 *
 * Outputs are caller-allocated; `out` must not alias `in`.  Results do not depend on the
 * number of OpenMP threads (each output voxel is written by one thread).
 */
#ifndef UF_STAGES_CORE_VOLUME_MORPHOLOGY_H
#define UF_STAGES_CORE_VOLUME_MORPHOLOGY_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* Fills ball[(2r+1)³] with skimage's ball(radius) as 0/1 bytes.  radius ≥ 0 (0 gives the single
 * voxel [1]); UF_EINVAL for a negative radius or one above 1024. */
int geo_ball(int radius, uint8_t *ball, uf_error *err);

/* Binary dilation of in by strel (sdims odd), see above.  UF_EINVAL for a zero dim or an even
 * strel dim, UF_ENOMEM when sizes overflow or memory runs out. */
int geo_binary_dilation(const uint8_t *in, const size_t dims[3], const uint8_t *strel, const size_t sdims[3],
                        int iterations, int border_value, uint8_t *out, uf_error *err);

/* Binary erosion of in by strel, see above; errors as geo_binary_dilation. */
int geo_binary_erosion(const uint8_t *in, const size_t dims[3], const uint8_t *strel, const size_t sdims[3],
                       int iterations, int border_value, uint8_t *out, uf_error *err);

/* scipy binary_fill_holes of in with 6-, 18- or 26-connectivity.  UF_EINVAL for a zero dim or
 * another connectivity, UF_ENOMEM when the queue cannot grow. */
int geo_binary_fill_holes(const uint8_t *in, const size_t dims[3], int connectivity, uint8_t *out, uf_error *err);

#endif
