/* stages/core/remesh/acvd.h: approximated centroidal Voronoi diagram (ACVD) clustering of a
 * triangle mesh's vertices and the dual remesh — a port of pyacvd 0.2.10 (Valette &
 * Chassery 2004, "Approximated centroidal Voronoi diagrams for uniform polygonal mesh
 * coarsening"), the `pyacvd` remesh of u-Unwrap3D.
 *
 *   V  nv×3 double, row-major;  F  nf×3 int32, 0-based.
 *
 * Maths.  Vertex i carries the weight w_i = Σ area(f) over its incident faces (full areas)
 * and the weighted point c_i = w_i·x_i.  A cluster C has mass ρ_C = Σ w_i, moment
 * γ_C = Σ c_i and "energy" E_C = |γ_C|²/ρ_C; maximising Σ_C E_C over partitions is the same
 * as minimising the discrete CVT energy Σ_C Σ_{i∈C} w_i|x_i − γ_C/ρ_C|² (the total
 * Σ w_i|x_i|² is constant).  The optimisation moves single vertices across cluster
 * boundaries, edge by edge, whenever that increases Σ E (see acvd.c), as pyacvd does:
 *   neighbours   faces in order, directed edges (a,b), (b,c), (c,a): b is appended to a's
 *                list if new, and a to b's; edges = (i, j), j > i, i ascending, j in list order
 *   init         region growing of k clusters to the target area ΣA/k, seeds at the first
 *                free vertex, breadth-first in neighbour-list order, a neighbour joins while
 *                its weight keeps the area below the target t_i = A_left − (ΣA/k)(k − i − 1)
 *   grow_null    free vertices take the cluster of a neighbour along the edge list sweeps
 *   minimise     ≤ maxiter sweeps over the edges between two clusters, at least one of which
 *                changed in the last sweep; the larger strict gain of moving b into A or a
 *                into B (a cluster of one vertex never gives it up)
 *   disconnected pyacvd's null_disconnected (a flood fill per cluster from its first vertex;
 *                everything not reached is freed and regrown), up to iso_try rounds; the
 *                statistics are not recomputed afterwards (as pyacvd)
 *   renumber     clusters numbered in order of first appearance along the vertex index.
 * Mesh (create_mesh, flipnorm = True).  The output points are all cluster centroids
 * γ_C/ρ_C (not projected onto the surface; some may end up unreferenced — the caller's
 * trimesh clean-up drops them).  Every input face whose three vertices lie in three
 * different clusters gives the face of its sorted cluster ids; duplicates are removed and
 * the faces ordered as numpy.unique orders the raw bytes of the int32 rows (memcmp of the
 * little-endian triple).  A face is reversed when its right-hand normal points against the
 * normalised sum of its clusters' normals, a cluster's normal being the normalised Σ w_i n_i
 * with n_i the normalised sum of the unit normals of the faces around vertex i (VTK's point
 * normals without splitting).
 *
 * Ownership: clusters[nv] is caller-allocated; mesh outputs are malloc'ed, caller frees.
 * Errors: UF_EINVAL (k < 1 or k > number of vertices), UF_ENOMEM.
 */
#ifndef UF_STAGES_CORE_REMESH_ACVD_H
#define UF_STAGES_CORE_REMESH_ACVD_H

#include <stdint.h>

#include "base/error.h"

typedef struct geo_acvd_opts {
    int maxiter;  /* energy sweeps per minimisation (pyacvd 100) */
    int iso_try;  /* rounds of the disconnected-cluster repair (pyacvd 10) */
} geo_acvd_opts;

geo_acvd_opts geo_acvd_opts_default(void);

/* Clustering(mesh).cluster(k): clusters[i] ∈ [0, *n_clusters) for every vertex;
 * *disconnected = 1 when some cluster is still in several pieces at the end (may be NULL). */
int geo_acvd_cluster(const double *V, int nv, const int32_t *F, int nf, int k, const geo_acvd_opts *opts,
                     int32_t *clusters, int *n_clusters, int *disconnected, uf_error *err);

/* create_mesh(flipnorm=True) from a clustering as above: *nvo = n_clusters centroids. */
int geo_acvd_create_mesh(const double *V, int nv, const int32_t *F, int nf, const int32_t *clusters,
                         int n_clusters, double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err);

#endif
