/* stages/core/remesh/surface_remesh.h: the mesh-level remeshing steps of u-Unwrap3D's
 * marching_cubes_mesh_binary and decimate_resample_mesh, on
 * geo_mesh, built on the CGAL shim (stages/cgal/cgal_shim.h), ACVD (acvd.h), subdivision
 * (upsample.h) and the trimesh clean-up (mesh_clean.h).
 *
 * Every function changes `m` in place and leaves it valid; scalars and colours are dropped
 * where the connectivity changes.  On failure m is unchanged or empty.  Errors: UF_EINVAL
 * (bad parameter, a mesh CGAL cannot load), UF_ENUMERIC (CGAL failure), UF_ENOMEM.
 */
#ifndef UF_STAGES_CORE_REMESH_SURFACE_REMESH_H
#define UF_STAGES_CORE_REMESH_SURFACE_REMESH_H

#include "stages/core/mesh/mesh.h"
#include "stages/core/remesh/upsample.h"

/* igl::avg_edge_length: the mean length over the distinct undirected edges (0 if none). */
double geo_avg_edge_length(const double *V, const int32_t *F, int nf);

/* Keeps the face components (mesh_topology.h adjacency) with at least `min_size` faces
 * (by_vertices = 0) or vertices (1), grouped by component in label order, faces ascending
 * within each: trimesh's concatenation of split() components (vertices renumbered in
 * ascending original order, a documented difference). */
int geo_mesh_keep_components(geo_mesh *m, int min_size, int by_vertices, uf_error *err);

/* Removes zero-area triangles without opening the surface: a face (x, y, z) that trimesh's
 * validate would drop (|a×b|/|a| ≤ 1e-8 or |a×b|/|b| ≤ 1e-8, a = y − x, b = z − x) has its
 * longest edge x→y flipped with the neighbour (y, x, w) across it, which becomes (y, z, w)
 * and (z, x, w): z lies on xy, so the two new faces tile the neighbour exactly and the
 * surface is unchanged.  Passes repeat until nothing flips (at most 32).  Faces whose long
 * edge has no unique neighbour are left (validate then drops them).  *n_flips may be NULL. */
int geo_mesh_flip_degenerate_faces(geo_mesh *m, int *n_flips, uf_error *err);

/* Separates distinct vertices at exactly equal coordinates (our marching cubes makes two
 * where two surface sheets touch at a cube-face centre): each moves by `step` × (the mean
 * of its neighbours − itself), into its own fan, so that trimesh's coordinate merge
 * (geo_mesh_clean) does not weld the sheets into a non-manifold edge.  *n_moved may be NULL. */
int geo_mesh_separate_coincident_vertices(geo_mesh *m, double step, int *n_moved, uf_error *err);

/* Makes every vertex manifold: where the faces around a vertex form k > 1 fans (groups
 * connected through edges at the vertex that belong to exactly two faces), fans 2..k get
 * copies of the vertex (appended, with its colour and scalars).  *n_split (may be NULL) =
 * copies added.  An edge of ≥ 3 faces is not repaired (it separates fans). */
int geo_mesh_split_nonmanifold_vertices(geo_mesh *m, int *n_split, uf_error *err);

/* libigl decimate's replacement: CGAL edge collapse (shortest edge first, midpoint placement)
 * to at most `target_faces` faces. */
int geo_mesh_decimate(geo_mesh *m, int target_faces, uf_error *err);

/* The 'CGAL' remesh of marching_cubes_mesh_binary: with predecimate, decimate to
 * int(0.9·nf) faces and clean (validate); then isotropic remeshing at
 * L = avg_edge_length / remesh_samples, 5 iterations. */
int geo_mesh_remesh_cgal(geo_mesh *m, double remesh_samples, int predecimate, uf_error *err);

/* decimate_resample_mesh (the 'pyacvd' remesh): with predecimate, decimate to int(0.9·nf)
 * faces, clean (validate), keep the components of ≥ min_comp_size vertices; then two ACVD
 * rounds, each to int(remesh_samples·nv) clusters with the dual mesh cleaned (process +
 * validate), so about remesh_samples² of the vertices remain; then the largest component. */
int geo_mesh_remesh_pyacvd(geo_mesh *m, double remesh_samples, int predecimate, int min_comp_size, uf_error *err);

/* The min_mesh_size loop: while the largest component has fewer than min_size vertices,
 * replace m by that component subdivided once (`method`); a mesh already large enough is
 * returned as it is (possibly several components).  At most 12 rounds; *rounds (may be NULL)
 * = subdivisions done. */
int geo_mesh_upsample_to_size(geo_mesh *m, int min_size, geo_upsample_method method, int *rounds, uf_error *err);

#endif
