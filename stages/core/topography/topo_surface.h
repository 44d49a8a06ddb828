/* stages/core/topography/topo_surface.h: the seed's Step 6 glue around the topographic surface —
 * the cell binary mapped into topography space, and the orientation fix of the sheet by the
 * sign of trimesh's volume.
 *
 * Topographic binary: for every (d, u, v) of the space T (D×M×N×3, mesh-frame (x,y,z)),
 *     binary[d,u,v] = trilinear(255·[cell > 0]) at index (z, y, x) / 255 > 0.5
 * — the cell binary is in image frame (the seed's mesh_S_binary, axes (z, y, x)), so the point
 * is reversed, as the seed's [..., ::-1]; outside the cell's grid the value is 0.  The
 * look-up is interp.h's (scipy's RegularGridInterpolator), so the result is the reference's.
 *
 * Orientation: trimesh's volume of a mesh is Eberly's first-coordinate surface integral
 *     V = Σ_faces (c_x / 6)·(x0 + x1 + x2),   c = (v1 − v0) × (v2 − v0),
 * which for the open topographic sheet (its boundary on the faces u = 0, M−1, v = 0, N−1) is
 * ± the volume between the sheet and the plane d = 0: the sign is the orientation.  Marching
 * cubes on the binary gives normals towards the inside (−d), V < 0, and the seed then reverses
 * every face ((a,b,c) → (c,b,a)) so that they point to +d, out of the cell.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_TOPO_SURFACE_H
#define UF_STAGES_CORE_TOPOGRAPHY_TOPO_SURFACE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* binary (D·M·N bytes, 0/1, C order (d, u, v)) of the cell (cell_dims, image frame, non-zero =
 * inside) in the space T (dims = (D, M, N)).  Returns 0, UF_EINVAL for a cell axis < 2,
 * UF_ENOMEM. */
int geo_topo_binary_from_cell(const double *T, const size_t dims[3], const uint8_t *cell, const size_t cell_dims[3],
                              uint8_t *binary, uf_error *err);

/* V as above, the faces summed in order. */
double geo_topo_first_coordinate_volume(const double *V, const int32_t *F, int nf);

/* The seed's fix: when V < 0 every face is reversed; returns 1 when it reversed them. */
int geo_topo_orient_sheet(const double *V, int32_t *F, int nf);

#endif
