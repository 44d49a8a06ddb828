/* stages/core/spatial/barycentric.h: barycentric coordinates of closest points and the
 * interpolation of vertex data through them — u-Unwrap3D's 'cross' barycentrics,
 * mesh_vertex_interpolate_scalar and the label mode of transfer_mesh_measurements.  The closest points themselves come from the CGAL AABB tree
 * (stages/cgal/cgal_shim.h, geo_cgal_aabb_closest).
 *
 *   F    source faces nf×3 int32;  tri[n] matched face per query;  lam n×3 barycentrics
 *   S    source vertex data nv×D row-major;  out n×D row-major (caller-allocated)
 * Pure functions, no allocation, no errors.
 */
#ifndef UF_STAGES_CORE_SPATIAL_BARYCENTRIC_H
#define UF_STAGES_CORE_SPATIAL_BARYCENTRIC_H

#include <stdint.h>

/* 'cross' method for q in triangle (a, b, c): e1 = b − a, e2 = c − a, w = q − a,
 * n = e1 × e2; λ2 = ((e1 × w)·n)/(n·n), λ1 = ((w × e2)·n)/(n·n), λ0 = 1 − λ1 − λ2.  Exact
 * for q in the triangle's plane; a degenerate triangle gives NaN or ±inf, as the reference. */
void geo_barycentric_cross(const double a[3], const double b[3], const double c[3], const double q[3], double lam[3]);

/* out[i,d] = Σ_k lam[i,k] · S[F[tri[i],k], d]. */
void geo_interpolate_corners(const int32_t *F, const int32_t *tri, const double *lam, int n, const double *S, int D,
                             double *out);

/* out[i,d] = the mode of S[F[tri[i],k], d] over the 3 corners k; with three different values
 * the smallest (scipy.stats.mode's tie rule). */
void geo_mode_corners(const int32_t *F, const int32_t *tri, int n, const double *S, int D, double *out);

#endif
