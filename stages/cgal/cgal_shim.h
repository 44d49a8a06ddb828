/* stages/cgal/cgal_shim.h: the CGAL 5.5 algorithms unwrapflow uses, behind a plain C interface.
 *
 * Everything CGAL lives in one C++ translation unit (stages/cgal/cgal_shim.cpp, library
 * uf_cgal); no other file includes a CGAL header.  Every entry point catches every C++
 * exception (CGAL precondition failures, std::bad_alloc, ...) and returns it as a uf_error:
 * UF_ENOMEM for bad_alloc, UF_ENUMERIC for a CGAL failure on degenerate input, UF_EINVAL for
 * input the shim rejects itself (non-manifold, out-of-range indices, bad parameters).
 *
 * Meshes are plain arrays as in stages/core/mesh/mesh.h:
 *   V  nv×3 double, row-major;  F  nf×3 int32, 0-based, right-hand normals outward.
 * Outputs (*Vo, *Fo, labels, pairs) are malloc'ed and owned by the caller (free()); on
 * failure they are NULL and the counts 0.  Inputs are only read.  Output meshes never have
 * unreferenced vertices: they are numbered in order of first appearance along the faces
 * (faces in CGAL's container order, corners from facet.halfedge() along next()), the
 * read-back rule of u-Unwrap3D's cgal_vertices_faces_triangle_mesh without its coordinate
 * merge and without its trailing (0,0,0) rows.
 *
 * CGAL is called with the default geometric kernel Epick (exact predicates, inexact
 * constructions) and Surface_mesh.  Functions are pure (no state survives a call except in
 * a geo_cgal_aabb the caller owns) and deterministic.
 */
#ifndef UF_STAGES_CGAL_CGAL_SHIM_H
#define UF_STAGES_CGAL_CGAL_SHIM_H

#include <stdint.h>

#include "base/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CGAL_VERSION_STR of the headers the shim was compiled with ("5.5.1"); static storage. */
const char *geo_cgal_version(void);

/* PMP::isotropic_remeshing(faces(m), L, m, number_of_iterations(n_iters)) with every other
 * named parameter at its default (1 relaxation step, projection onto the input surface,
 * split > 4/3 L, collapse < 4/5 L, valence flips; no constraints: border edges of an open
 * mesh are CGAL's only implicit constraints).  The input must be an oriented 2-manifold
 * (possibly with boundary) whose every vertex is referenced: else UF_EINVAL naming the first
 * face that cannot be added.  L > 0, n_iters ≥ 0.  Orientation is preserved. */
int geo_cgal_isotropic_remesh(const double *V, int nv, const int32_t *F, int nf, double target_edge_length,
                              int n_iters, double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err);

/* CGAL::alpha_wrap_3(points, alpha, offset, mesh): the point-set overload (the triangles of
 * a mesh are not used, as u-Unwrap3D's alpha_wrap).  alpha: carving-ball radius, offset:
 * distance of the wrap from the points, both absolute (> 0).  The result is watertight,
 * 2-manifold, outward, free of self-intersections; it may have several components. */
int geo_cgal_alpha_wrap_points(const double *P, int n, double alpha, double offset, double **Vo, int *nvo,
                               int32_t **Fo, int *nfo, uf_error *err);

/* Surface_mesh_simplification::edge_collapse with Edge_length_cost and Midpoint_placement
 * (libigl decimate's shortest-edge-first, midpoint rule) until the mesh has at most
 * `target_faces` faces or no collapse is valid (link condition).  The stop is on the face
 * count (nf − 2 per interior collapse).  Same input requirements as the remesh. */
int geo_cgal_simplify_edge_collapse(const double *V, int nv, const int32_t *F, int nf, int target_faces,
                                    double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err);

/* PMP::connected_components of the faces (two faces connected when they share an edge of
 * the halfedge structure; the mesh must load as for the remesh).  labels[nf] (caller-
 * allocated) get 0, 1, ... in order of the lowest face index of each component. */
int geo_cgal_connected_components(const double *V, int nv, const int32_t *F, int nf, int32_t *labels,
                                  int *n_components, uf_error *err);

/* PMP::does_self_intersect / self_intersections on the triangle soup (any input: faces that
 * share a vertex or an edge intersect only if they overlap beyond it).  *intersects = 0/1;
 * if pairs is non-NULL, *pairs gets the *n_pairs intersecting face pairs (a < b, sorted),
 * caller frees. Degenerate (zero-area) faces are UF_EINVAL. */
int geo_cgal_self_intersections(const double *V, int nv, const int32_t *F, int nf, int *intersects,
                                int32_t **pairs, int *n_pairs, uf_error *err);

/* An AABB tree over the triangles of a mesh (CGAL AABB_tree of AABB_triangle_primitive),
 * for closest-point queries.  Degenerate (collinear) triangles are left out of the tree:
 * they cannot be closer than their edges' neighbours on a valid surface, and CGAL's
 * point-triangle projection is undefined on them.  Owned by the caller: free with
 * geo_cgal_aabb_free (accepts NULL).  Queries do not modify the tree. */
typedef struct geo_cgal_aabb geo_cgal_aabb;

/* Builds the tree (copies V and F).  UF_EINVAL when no face is non-degenerate. */
geo_cgal_aabb *geo_cgal_aabb_new(const double *V, int nv, const int32_t *F, int nf, uf_error *err);
void geo_cgal_aabb_free(geo_cgal_aabb *t);
/* For each of the nq query points Q (nq×3): the closest point on the surface (closest nq×3,
 * may be NULL), the face it lies on (face[nq], input face index, may be NULL) and the
 * squared distance (sqdist[nq], may be NULL).  Ties between faces go to CGAL's traversal
 * order (deterministic). */
int geo_cgal_aabb_closest(const geo_cgal_aabb *t, const double *Q, int nq, double *closest, int32_t *face,
                          double *sqdist, uf_error *err);

#ifdef __cplusplus
}
#endif

#endif
