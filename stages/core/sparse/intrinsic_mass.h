/* stages/core/sparse/intrinsic_mass.h: the lumped mass of the intrinsic Delaunay triangulation of
 * a closed, consistently oriented, edge-manifold triangle mesh — what
 * robust_laplacian.mesh_laplacian's M is for such a mesh (the robust mass of the sphere
 * stages: its tufted cover is then two identical sheets and the ½ cancels), without building the cover or L.
 *
 * M_i = Σ over the intrinsic triangles at i of (Heron area)/3, after (1) mollification:
 * every edge length += ε = max(0, max over faces and corners of l_c − l_a − l_b + δ),
 * δ = mollify_factor × the mean edge length; (2) Lawson edge flips on lengths while
 * ½(cot α + cot β) < −1e-6, skipping flips that would make a numerically flat triangle.
 * Same conventions as stages/core/sparse/robust_laplacian.c (Kahan's Heron, the flip layout), so
 * the two agree to rounding on such meshes; this one reuses the connectivity across calls
 * and costs O(n) per call.
 *
 * F nf×3 int32 0-based; V nv×3 double; M nv (length²).  geo_intrinsic_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_SPARSE_INTRINSIC_MASS_H
#define UF_STAGES_CORE_SPARSE_INTRINSIC_MASS_H

#include <stdint.h>

#include "base/error.h"

typedef struct geo_intrinsic geo_intrinsic; /* opaque: the halfedge connectivity of F */

/* NULL with UF_EINVAL when an edge does not have exactly two faces of opposite directions
 * (non-manifold, boundary or inconsistently oriented: use geo_robust_laplacian then). */
geo_intrinsic *geo_intrinsic_new(const int32_t *F, int nf, int nv, uf_error *err);
void geo_intrinsic_free(geo_intrinsic *g);

/* M of the intrinsic Delaunay triangulation of (V, F); flips done into *flips (may be NULL). */
int geo_intrinsic_delaunay_mass(geo_intrinsic *g, const double *V, double mollify_factor, double *M, long *flips,
                                uf_error *err);

#endif
