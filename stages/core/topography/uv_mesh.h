/* stages/core/topography/uv_mesh.h: the closed triangle mesh of a spherical uv grid and the way
 * back to the grid — u-Unwrap3D's get_uv_grid_tri_connectivity and the reassembly at the end
 * of parametric_uv_unwrap_mesh_constant_img_flow.
 *
 * Grid: M rows (u) × N columns (v); column N−1 duplicates column 0 (the seam), rows 0 and M−1
 * are the poles.  Mesh vertices, n_v = (M−2)(N−1) + 2:
 *     vertex (r−1)(N−1) + c  ↔ grid point (r, c), r = 1..M−2, c = 0..N−2;
 *     vertex n_v−2           ↔ grid point (0, ⌊N/2⌋)       (pole 0)
 *     vertex n_v−1           ↔ grid point (M−1, ⌊N/2⌋)     (pole M−1)
 * Faces, 2(M−2)(N−1), in the reference's order: for every quad of interior rows r, r+1 and
 * columns c, c⁺ (c⁺ = c+1, wrapping from N−2 to 0), a = (r,c), b = (r+1,c), C = (r+1,c⁺),
 * d = (r,c⁺): first all triangles (C, b, a) (quads row by row), then all (a, d, C); then the
 * fans (pole0, (1,c⁺), (1,c)) and ((M−2,c), (M−2,c⁺), pole_{M−1}).  Consistently oriented
 * (trimesh's fix_winding, which the reference calls next, changes nothing).
 *
 * Back to the grid (per slice): rows 1..M−2, columns 0..N−2 from the interior vertices;
 * row 0 := row M−3 and row M−1 := row M−2 (the reference's bug: the pole vertices' own
 * positions are dropped and the rings near the opposite pole are copied in), or with
 * fix_pole_rows the pole vertices repeated along their rows; column N−1 := column 0.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_UV_MESH_H
#define UF_STAGES_CORE_TOPOGRAPHY_UV_MESH_H

#include <stdint.h>

#include "base/error.h"

/* *F (2(M−2)(N−1) × 3 int32, malloc'd, the caller frees) and the counts; M ≥ 3, N ≥ 3. */
int geo_topo_uv_mesh_faces(int M, int N, int32_t **F, int *nf, int *nv, uf_error *err);

/* The mesh vertices (n_v × 3) of a grid X (M×N×3). */
void geo_topo_uv_mesh_vertices(const double *X, int M, int N, double *V);

/* The grid (M×N×3) of mesh vertex positions U (n_v × 3), as above. */
void geo_topo_uv_mesh_to_grid(const double *U, int M, int N, int fix_pole_rows, double *X);

#endif
