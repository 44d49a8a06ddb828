/* stages/core/curvature/principal_curvature.h: principal curvatures of a triangle mesh by local
 * quadric fitting on k-rings, with libigl 2.5.0 principal_curvature's choices (radius,
 * useKring = true), for the punch-out detector (stages/core/shrinkwrap/punchout.h).
 *
 *   V  nv×3 double row-major;  F  nf×3 int32 row-major, 0-based, indices in [0, nv).
 *   k1[i] ≥ k2[i]: the principal curvatures at vertex i, 1/(mesh units).  The sign follows
 *   the faces' orientation: with outward faces (positive signed volume) a sphere of radius
 *   R gives k1 ≈ k2 ≈ +1/R, convex parts are positive; reversing the faces flips both.
 *   A vertex whose k-ring (itself included) has fewer than 6 vertices gets k1 = k2 = 0
 *   (libigl's "bad vertex" value), as does one whose fit is degenerate (NaN).
 *
 * Per vertex (libigl's CurvatureCalculator with localMode and projectionPlaneCheck on):
 *   ring      vertices at ring distance ≤ radius (BFS over the edge graph, i first);
 *   n         the area-weighted vertex normal of i (per_vertex_normals, AREA); the
 *             members whose own normal has n_j·n > 0 replace the ring when there are ≥ 6
 *             of them and fewer than all;
 *   frame     e_x = the tangent-plane projection of (v_q − v_i), q the lowest-index
 *             neighbour, normalised; e_y = n × e_x normalised; e_z = n;
 *   fit       w = a u² + b uv + c v² + d u + e v over the members' local (u, v, w), in
 *             the least-squares sense with the minimum-norm solution (what Eigen's SVD
 *             solve returns), here through the normal equations and a Jacobi
 *             eigen-decomposition;
 *   curvature E = 1+d², F = de, G = 1+e², ν = 1/√(1+d²+e²), L = 2aν, M = bν, N = 2cν;
 *             shape matrix S = [[LG−MF, ME−LF], [ME−LF, NE−MF]] / (EG−F²); κ = −eig(S).
 * radius < 2 is raised to 2 (as libigl does).
 *
 * Vertices run in parallel under OpenMP; each value is computed by one thread from shared
 * read-only data, so the output is bit-identical for any thread count.
 */
#ifndef UF_STAGES_CORE_CURVATURE_PRINCIPAL_CURVATURE_H
#define UF_STAGES_CORE_CURVATURE_PRINCIPAL_CURVATURE_H

#include <stdint.h>

#include "base/error.h"

/* k1[nv], k2[nv] caller-allocated.  Errors: UF_EINVAL (an index out of range), UF_ENOMEM. */
int geo_principal_curvature(const double *V, int nv, const int32_t *F, int nf, int radius, double *k1,
                            double *k2, uf_error *err);

#endif
