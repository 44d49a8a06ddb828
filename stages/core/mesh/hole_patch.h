/* stages/core/mesh/hole_patch.h: closing the holes of a surface by fan stitching —
 * u-Unwrap3D's clean_mesh_loops and patch_all_holes_exhaustive(method='fanstitch',
 * subdivisions=0), the last repair step of remove_nonshrinkwrap_triangles.
 *
 * A boundary edge is an undirected edge used by exactly one face (trimesh's count; an edge
 * of ≥ 3 faces is not boundary).  Its half-edge runs the way its face walks it.
 *
 * geo_clean_mesh_loops: libigl's all_boundary_loop walk — from the lowest unvisited
 * boundary vertex, step to the first (in ascending face order) unvisited vertex reached
 * along a boundary half-edge of an incident face, until there is none — and, while a loop
 * of fewer than min_size (≥ 3) vertices exists, every face touching a vertex of such a loop
 * is deleted.  Such short "loops" are the partial walks libigl makes through pinched
 * (bow-tie) boundary vertices.  Vertices are kept (unreferenced ones are dropped by the
 * final clean-up).  *removed = faces deleted.
 *
 * geo_patch_holes_fanstitch: while boundary edges remain, the longest boundary loop L
 * (ties: the one found first, loops being started from the lowest unused boundary
 * half-edge) gets a new vertex at the mean of its vertices and the faces
 * (new, L_{k+1}, L_k), k cyclic, which run each boundary half-edge backwards: the
 * orientation of the surrounding faces carries over.  Loops follow boundary half-edges
 * (at a vertex, the lowest unused boundary corner leaving it), and a walk through a
 * pinched vertex is split into simple cycles there, so every filled loop has distinct
 * vertices (≥ 3) and each fill leaves every edge it touches with exactly two faces.
 * (The reference walks vertices, which gives partial loops at pinched vertices and may
 * never finish; here at most max_fills fills are made, then UF_ENUMERIC.)
 * *patched = number of holes filled.  Vertices and faces are appended; nothing is renumbered.
 *
 * Both change m in place (arrays reallocated; scalars and colours are dropped when vertices
 * are added).  Errors: UF_ENOMEM, UF_ENUMERIC as above.
 */
#ifndef UF_STAGES_CORE_MESH_HOLE_PATCH_H
#define UF_STAGES_CORE_MESH_HOLE_PATCH_H

#include "stages/core/mesh/mesh.h"

int geo_clean_mesh_loops(geo_mesh *m, int min_size, int *removed, uf_error *err);
int geo_patch_holes_fanstitch(geo_mesh *m, int max_fills, int *patched, uf_error *err);

/* The number of boundary edges of F (edges used by exactly one face); −1 on out of memory. */
long long geo_boundary_edge_count(const int32_t *F, int nf);

#endif
