/* stages/core/mesh/mesh_repair.h: trimesh's mesh-changing operations — sub-meshes, split into
 * components (the largest, or the largest watertight one) and fill_holes, as trimesh 4.x.
 * The Trimesh(process, validate) clean-up is in mesh_clean.h.
 *
 * Deliberate difference (docs/COMPATIBILITY.md): faces keep their ascending original order
 * everywhere; trimesh permutes a component's faces with numpy's unstable argsort.  Where
 * trimesh walks networkx graphs in an order that depends on hash grouping (fix_winding),
 * the walk here starts at the lowest face index and visits neighbours in ascending order.
 *
 * All functions take a valid mesh (geo_mesh_check) and fill a caller-owned output (freed
 * first, left empty on failure) or change the mesh in place; errors are UF_ENOMEM unless
 * said otherwise.
 */
#ifndef UF_STAGES_CORE_MESH_MESH_REPAIR_H
#define UF_STAGES_CORE_MESH_MESH_REPAIR_H

#include <stdint.h>

#include "stages/core/mesh/mesh.h"

/* The sub-mesh of faces[0..n-1] (in that order): its vertices are the referenced ones in
 * ascending original order, with their colours and scalars. */
int geo_mesh_submesh(const geo_mesh *m, const int32_t *faces, int n, geo_mesh *out, uf_error *err);

/* trimesh fill_holes, in place: on a mesh that is not watertight and has ≥ 3
 * faces, the boundary edges (those of exactly one face) form a graph; in its networkx
 * cycle basis (replicated as networkx ≥ 3 computes it: nodes in order of first appearance
 * over the boundary edges sorted by (max, min) vertex, roots taken from the last node) every 3-cycle
 * (h0,h1,h2) gets the face (h0,h1,h2) and every 4-cycle (h0,h1,h2), (h2,h3,h0); a new face
 * is reversed unless h0 is the second vertex of the boundary edge along (h0,h1); new faces
 * with |cross| ≤ 1e-13 are dropped; the rest are appended.  *added = faces added. */
int geo_mesh_fill_holes(geo_mesh *m, int *added, uf_error *err);

/* split(only_watertight=False) then the component with the most vertices (the first on a
 * tie), passed through fill_holes: read_mesh's keep_largest_only and measure_props' main
 * component.  *n_components = number of face components of m (may be NULL). */
int geo_mesh_largest_component(const geo_mesh *m, geo_mesh *out, int *n_components, uf_error *err);

/* The component with the most vertices (the first, by lowest face index, on a tie) among
 * the watertight face components with ≥ 4 faces (trimesh split(only_watertight), with the
 * adjacency of mesh_topology.h), its vertices in ascending original order: the alpha wraps'
 * pick (stages/core/shrinkwrap/alphawrap_genus0.h).  *n_components / *n_watertight (may be
 * NULL) = the face components and the watertight ones among them.  UF_ENUMERIC when there
 * is none (the message names the alpha wrap, its callers' input). */
int geo_mesh_largest_watertight(const geo_mesh *m, geo_mesh *out, int *n_components, int *n_watertight,
                                uf_error *err);

#endif
