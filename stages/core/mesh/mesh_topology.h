/* stages/core/mesh/mesh_topology.h: connectivity and global properties of a triangle mesh, with
 * trimesh 4.x's definitions.
 *
 *   V  nv×3 double, row-major        F  nf×3 int32, 0-based, row-major, all in [0, nv)
 *
 * Edges.  The face edges are (v0,v1), (v1,v2), (v2,v0) of every face, 3·nf in all; an
 * undirected edge is the sorted pair.  Two faces are *adjacent* when they share an
 * undirected edge that occurs in exactly two face edges (an edge of 1 or ≥ 3 faces connects
 * nothing); a face is never adjacent to itself.
 *   watertight          every undirected edge occurs in exactly two face edges (nf > 0)
 *   winding consistent  the two face edges of every such pair run in opposite directions
 *                       (nf > 0; true when there are no pairs)
 *   euler number χ      #referenced vertices − #distinct undirected edges + nf
 *   body count          connected components of the vertex graph over all nv vertices
 *                       (an unreferenced vertex is a body of its own)
 *   signed volume       (1/6) Σ_f v0·(v1×v2): positive for outward (counter-clockwise seen
 *                       from outside) winding of a closed surface
 * Face components are the connected components of the adjacency graph, labelled 0, 1, …
 * in the order of their lowest face index.
 *
 * All functions are pure; outputs are caller-owned; errors are UF_ENOMEM only (the mesh
 * must satisfy geo_mesh_check).
 */
#ifndef UF_STAGES_CORE_MESH_MESH_TOPOLOGY_H
#define UF_STAGES_CORE_MESH_MESH_TOPOLOGY_H

#include <stdint.h>

#include "stages/core/mesh/mesh.h"

/* Face adjacency: n pairs (a, b) with a < b in pairs[2i..2i+1], the shared undirected edge
 * (u < w) in edges[2i..2i+1], ordered by the shared edge.  Caller frees both with free();
 * both are NULL when n = 0. */
int geo_face_adjacency(const int32_t *F, int nf, int32_t **pairs, int32_t **edges, int *n, uf_error *err);

typedef struct geo_edge_stats {
    long long n_unique;      /* distinct undirected edges */
    long long n_paired;      /* face edges in groups of exactly two */
    int watertight;          /* as above */
    int winding_consistent;  /* as above */
} geo_edge_stats;

int geo_edge_stats_compute(const int32_t *F, int nf, geo_edge_stats *out, uf_error *err);
/* χ as above: no merging or cleaning, degenerate and duplicate faces included. */
int geo_euler_number(const int32_t *F, int nf, int nv, long long *chi, uf_error *err);
int geo_body_count(const int32_t *F, int nf, int nv, int *count, uf_error *err);
double geo_signed_volume(const double *V, const int32_t *F, int nf);

/* Face component label of every face (labels[nf], caller-allocated) and their number. */
int geo_face_components(const int32_t *F, int nf, int32_t *labels, int *n_components, uf_error *err);

/* trimesh is_convex: false unless watertight with one body; over the adjacent pairs
 * (A, B) whose faces both have area > 1e-13, the largest dot(v_B − u, n_A) — v_B the
 * corner of B off the shared edge (u < w), n_A the unit normal of A (the lower face index)
 * — must be < 1e-5 × the diagonal of the referenced vertices' bounding box; false when no
 * pair qualifies. */
int geo_is_convex(const double *V, int nv, const int32_t *F, int nf, int *convex, uf_error *err);

/* What measure_props_trimesh reports, measured on the mesh as it is. */
typedef struct geo_mesh_props {
    int convex, volume, watertight, orientability;
    long long euler_number;
    double genus;            /* (2 − χ)/2 if winding consistent, else 2 − χ */
} geo_mesh_props;

/* volume = watertight ∧ winding consistent ∧ finite centre of mass ∧ signed volume > 0. */
int geo_mesh_props_measure(const geo_mesh *m, geo_mesh_props *out, uf_error *err);

#endif
