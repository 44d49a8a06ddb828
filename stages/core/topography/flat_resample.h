/* stages/core/topography/flat_resample.h: the tutorial's Step 7 resampling of a flattened
 * topographic sheet onto the 2-D (u, v) image grid.
 *
 * With d̄ = numpy.nanmean of the sheet's d column, every pixel (r, c) of the M×N grid is the
 * query (d̄, r, c); its closest point on the sheet (trimesh's ProximityQuery.on_surface:
 * spatial/triangle_bvh.h, with trimesh's tie rule), the 'cross' barycentric coordinates of
 * that point in its triangle (spatial/barycentric.h) and the blend of the triangle's vertex
 * data give the pixel: meshtools.transfer_mesh_measurements on the grid, as the tutorial calls
 * it.  (The tutorial then casts colours with numpy's uint8; callers do that.)
 *
 * Shapes: V nv×3 (d, u, v) rows, F nf×3 int32, S nv×D vertex data rows; out M·N×D rows, pixel
 * (r, c) at r·N + c.  Pixels run in parallel (OpenMP), each computed by one thread.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_FLAT_RESAMPLE_H
#define UF_STAGES_CORE_TOPOGRAPHY_FLAT_RESAMPLE_H

#include <stdint.h>

#include "base/error.h"

/* *level (may be NULL) gets d̄.  Returns 0; UF_EINVAL (empty mesh, bad sizes, indices, all-NaN
 * d), UF_ENOMEM. */
int geo_topo_flat_resample(const double *V, int nv, const int32_t *F, int nf, const double *S, int D, int M, int N,
                           double *out, double *level, uf_error *err);

#endif
