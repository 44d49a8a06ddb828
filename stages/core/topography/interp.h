/* stages/core/topography/interp.h: the look-ups of Steps 5-7 — u-Unwrap3D's map_intensity_interp3
 * (image_fn) and uv_depth_pts3D_to_xyz_pts3D (topo_tools), and the sampling of 3-component
 * vector fields that the propagations do at every step.
 *
 * Grid: the voxel index grid 0..n_d−1 per axis (unit spacing, origin 0), as
 * scipy.interpolate.RegularGridInterpolator((arange(n0), arange(n1), arange(n2)), …) with
 * bounds_error=False.  A query point (q0, q1, q2) is in voxel-index units, component d along
 * axis d of the volume (no reordering: callers reverse (x,y,z) to (z,y,x) themselves for
 * image-frame volumes).
 *   linear   per axis i = clamp(floor(q), 0, n−2), t = q − i; the value is the sum over the 8
 *            corners c in the order (0,0,0), (0,0,1), …, (1,1,1) of v[i+c]·(((1·w0)·w1)·w2),
 *            w_d = t_d or 1 − t_d, added from 0.0 left to right: scipy 1.10's arithmetic, so
 *            results are bit-identical to it.  Affine functions of q are reproduced exactly (up
 *            to rounding); an integer point returns the stored value.
 *   nearest  per axis i + 1 when t > 0.5, else i (the lower index on an exact tie).
 * A point with some q_d < 0 or q_d > n_d − 1 gets fill_value (the boundary is inside); a NaN
 * coordinate gives NaN.  Every axis needs ≥ 2 samples (scipy's requirement).
 *
 * cast_uint8 (map_intensity_interp3's option): the value is converted as numpy's uint8() does
 * on x86-64 — truncated toward zero to a 32-bit integer whose low byte is kept (so values in
 * [0, 256) truncate, others wrap); NaN and values beyond ±2^31 give 0.  The result stays a
 * double array holding those integers.
 *
 *   cubic, quintic, pchip  scipy's spline methods (stages/core/topography/interp_spline.h);
 *            the same fill and NaN rules.
 *
 * Threads: points are split over OpenMP threads; each output is computed by one thread, so
 * results do not depend on the thread count.  No allocation, except for the spline methods.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_INTERP_H
#define UF_STAGES_CORE_TOPOGRAPHY_INTERP_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/volume/volume.h"

typedef enum geo_topo_method {
    GEO_TOPO_LINEAR = 0,
    GEO_TOPO_NEAREST,
    GEO_TOPO_CUBIC,   /* scipy's 'cubic', 'quintic', 'pchip': interp_spline.h (≥ 4, 6, 4 samples per axis) */
    GEO_TOPO_QUINTIC,
    GEO_TOPO_PCHIP
} geo_topo_method;

/* "linear" / "slinear" (the same interpolant) → LINEAR, "nearest" → NEAREST, "cubic",
 * "quintic", "pchip" (every method of scipy 1.10's RegularGridInterpolator); UF_EINVAL else. */
int geo_topo_method_parse(const char *name, geo_topo_method *out, uf_error *err);

/* A 3-component vector field on the n0×n1×n2 grid `dims` (which decides bounds, fill and the
 * cell a point falls in), stored for a box of it: the array holds the voxels origin + (0 ..
 * sdims−1); component k of grid voxel g is c[k][e·stride] with e the C-order index of g − origin
 * in the sdims array.  Planar storage: c[k] = base + k·n, stride 1; interleaved (…, 3):
 * c[k] = base + k, stride 3.  Only corners in the valid box [lo, hi) (grid coordinates, inside
 * the stored box) may be read: a point in the grid whose cell reaches beyond it is a miss (NaN,
 * counted).  geo_topo_field_of describes a whole grid stored whole.  Borrowed pointers. */
typedef struct geo_topo_field {
    size_t dims[3];
    const double *c[3];
    size_t stride;
    size_t origin[3], sdims[3];
    size_t lo[3], hi[3];
} geo_topo_field;

/* What a flow returns (err untouched) when a point needed a voxel outside its field's valid
 * box: the caller computes the field on a larger box and runs the flow again. */
enum { GEO_TOPO_OUTSIDE_BOX = 1 };

geo_topo_field geo_topo_field_of(const size_t dims[3], const double *c0, const double *c1, const double *c2,
                                 size_t stride);

/* map_intensity_interp3(pts, vol.shape, vol, method, cast_uint8, fill_value): out[k] for the
 * n points pts (n×3 row-major).  vol is dims[0]·dims[1]·dims[2] elements of dtype (uint8,
 * uint16, float32 or float64; integers are converted to double as scipy does).  Returns 0;
 * UF_EINVAL for an axis with < 2 samples (or fewer than a spline method needs), UF_ENOMEM. */
int geo_topo_map_intensity(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                           geo_topo_method method, int cast_uint8, double fill_value, double *out, uf_error *err);

/* Linear look-up of all three components of f at the n points P (n×3) into out (n×3, not
 * aliasing P), fill 0 outside the grid, NaN for a NaN coordinate: three map_intensity_interp3
 * calls of the reference fused into one gather per point.  f's dims must be ≥ 2 each (not
 * checked).  Returns the number of misses (points needing corners outside f's valid box; their
 * output is NaN); 0 for a whole field. */
size_t geo_topo_field_sample(const geo_topo_field *f, const double *P, size_t n, double *out);

/* uv_depth_pts3D_to_xyz_pts3D(duv, T): T is the topography space, D×M×N×3 doubles
 * (dims = (D, M, N), last axis (x,y,z)); each query (d, u, v) of duv (n×3) is clipped to
 * [0, D−1] × [0, M−1] × [0, N−1] (NaN stays NaN) and the three channels of T are looked up
 * linearly, into xyz (n×3, may not alias duv).  At integer (d,u,v) the stored point is
 * returned exactly.  Returns 0, or UF_EINVAL when a dimension is < 2. */
int geo_topo_uv_depth_to_xyz(const double *T, const size_t dims[3], const double *duv, size_t n, double *xyz,
                             uf_error *err);

/* numpy's uint8(x) on x86-64, as described above. */
double geo_topo_cast_uint8(double x);

#endif
