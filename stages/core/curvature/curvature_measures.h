/* stages/core/curvature/curvature_measures.h: the per-iteration measures of u-Unwrap3D's cMCF —
 * libigl 2.5.0's gaussian_curvature (angle defect, no area division) and the mean
 * curvature of principal_curvature (quadric fits on 5-rings), and their summaries.
 *
 *   V nv×3 double row-major, F nf×3 int32 row-major 0-based.
 *   K[i] = 2π − Σ corner angles at i (radians; Σ K = 2πχ on a closed mesh).  The corner
 *        angle at y between x and z is 2·atan(|û − ŵ| / |û + ŵ|), û, ŵ the unit edge
 *        vectors; a zero-length edge gives NaN.  Unreferenced vertices get 2π.
 *   h[i] = ½(κ1 + κ2) from libigl's quadric fit (principal_curvature); with
 *        outward normals (positive signed volume) a sphere of radius r gives +1/r.
 *        A vertex whose k-ring has fewer than 6 vertices gets NaN (libigl leaves it
 *        undefined).  Units: 1/length.
 */
#ifndef UF_STAGES_CORE_CURVATURE_CURVATURE_MEASURES_H
#define UF_STAGES_CORE_CURVATURE_CURVATURE_MEASURES_H

#include <stdint.h>

#include "base/error.h"
#include "stages/core/sparse/laplacian.h"

void geo_gaussian_curvature(const double *V, int nv, const int32_t *F, int nf, double *K);

/* Area-weighted vertex normals (libigl per_vertex_normals, AREA): Σ_f A2_f·n̂_f over the
 * incident faces (n̂ = 0 for a degenerate face), normalised; a zero sum stays the zero
 * vector (Eigen's normalize).  N nv×3. */
void geo_vertex_normals(const double *V, int nv, const int32_t *F, int nf, double *N);

/* k-rings: ring distance ≤ k from each vertex by BFS over the mesh neighbours, the vertex
 * itself first (libigl getKRing order).  Vertex i's ring is idx[ptr[i] .. ptr[i+1]-1].
 * Connectivity only: build once per mesh.  geo_krings_free accepts NULL. */
typedef struct geo_krings {
    int n;
    long *ptr; /* n+1 */
    int *idx;
} geo_krings;

/* adj: any symmetric pattern whose column i holds i and its mesh neighbours, ascending
 * (geo_laplacian_pattern). */
int geo_krings_build(const geo_csc *adj, int k, geo_krings *out, uf_error *err);
void geo_krings_free(geo_krings *r);

/* Mean curvature h[nv] by quadric fitting on the rings (libigl's default radius is 5).
 * adj gives the lowest-index neighbour for the tangent frame.  The normal equations are
 * summed four rows at a time (lane j takes the rows ≡ j mod 4), so h differs from a plain
 * sequential sum by round-off only; it is bit-identical for any OpenMP thread count.
 * Fails only on out of memory. */
int geo_mean_curvature_quadric(const double *V, int nv, const int32_t *F, int nf,
                               const geo_csc *adj, const geo_krings *rings, double *h,
                               uf_error *err);

/* NaN-ignoring summaries of |x|: mean and max (NaN when every value is NaN). */
double geo_nanmean_abs(const double *x, int n);
double geo_nanmax_abs(const double *x, int n);

#endif
