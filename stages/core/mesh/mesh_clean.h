/* stages/core/mesh/mesh_clean.h: trimesh's Trimesh(V, F, process, validate) clean-up of a mesh,
 * in place, as trimesh 4.x does it.
 *
 * Deliberate difference (docs/COMPATIBILITY.md, as mesh_repair.h): faces keep their ascending
 * original order, and fix_winding walks from the lowest face index, visiting neighbours in
 * ascending order, where trimesh's order depends on hash grouping.
 */
#ifndef UF_STAGES_CORE_MESH_MESH_CLEAN_H
#define UF_STAGES_CORE_MESH_MESH_CLEAN_H

#include "stages/core/mesh/mesh.h"

/* Trimesh(V, F, process, validate) in place; nothing when both are 0.  Errors: UF_ENOMEM.
 *   validate: keep the first of every face with the same sorted corners and drop
 *             degenerate faces (with a = v1−v0, b = v2−v0: |a×b|/|a| ≤ 1e-8 or
 *             |a×b|/|b| ≤ 1e-8); fix_winding (breadth-first over the adjacency, reversing
 *             a face whose shared edge runs the same way as its parent's); then, on a
 *             watertight mesh, fix_inversion: one body with negative signed volume is
 *             reversed whole, several bodies per face component.
 *   then (process or validate, as trimesh): drop vertices with non-finite coordinates and
 *             their faces; merge the referenced vertices whose round(v·1e8) agree, the
 *             first occurrence kept, in order; unreferenced vertices are dropped. */
int geo_mesh_clean(geo_mesh *m, int process, int validate, uf_error *err);

#endif
