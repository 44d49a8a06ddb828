/* stages/core/sphere/sphere_rotation.h: the weighted principal-axes "rotation" of a sphere
 * parameterisation (meshtools.optimize_sphere_rotation_from_weights and
 * apply_optimized_sphere_rotation_from_weights).
 *
 * Optimise (V nv×3, F nf×3 int32, w and σ per vertex):
 *   1. per face: barycentre b_f, area fraction a_f = dblA_f / Σ dblA, face weight
 *      ω_f = a_f · (w_i0 + w_i1 + w_i2)/3;
 *   2. μ = (1/nf) Σ a_f b_f (the reference divides the area-weighted centroid by nf);
 *   3. q_f = (b_f − μ) ω_f / Σ ω_f;  C = cov(q) with ddof 1 (numpy.cov);
 *   4. eigenvectors of C by LAPACK dsyevd('V', 'L') (numpy.linalg.eigh), sorted ascending
 *      by |λ|: E = [e_small, e_mid, e_large];
 *   5. if det E < 0: negate column k (k = 0, 1) when E[k,k] < 0, then column 2 :=
 *      (col0 × col1)/(|col0 × col1| + 1e-12) (geometry.fix_improper_rot_matrix_3D);
 *   6. R = [col2, col1, col0]ᵀ (rows: large, mid, small).  det R = −1 always: R is a
 *      rotation composed with a mirror, and it is kept so (uv images match the reference's
 *      handedness);
 *   7. extra = (Σ_i σ_i (R p_i)_x < 0), NaN terms skipped.
 *   The eigenvector signs of step 4 are LAPACK's; the properness fix and step 7 fix the
 *   large axis, while the (mid, small) pair keeps LAPACK's joint sign.
 * Apply: p'' = Rz(θ) R p with Rz(θ) = [[cos θ, −sin θ, 0], [sin θ, cos θ, 0], [0, 0, 1]],
 *   θ = (π − π/2) + α if extra, else (0 − π/2) + α, α = degrees·π/180.
 *
 * R is 3×3 row-major; the reference's rot_matrix is R in the top-left of a 4×4 with zero
 * translation and 1 in the corner.
 */
#ifndef UF_STAGES_CORE_SPHERE_SPHERE_ROTATION_H
#define UF_STAGES_CORE_SPHERE_SPHERE_ROTATION_H

#include <stdint.h>

#include "base/error.h"

/* Fills R[9] and *extra.  UF_ENUMERIC when Σ ω_f is 0 or not finite (no weight on the
 * surface: the reference's covariance is NaN) or when dsyevd fails. */
int geo_sphere_rotation_optimize(const double *V, int nv, const int32_t *F, int nf,
                                 const double *w, const double *sigma, double R[9], int *extra,
                                 uf_error *err);

/* Steps 5–7 from the eigenvectors sorted ascending (the columns of E, row-major). */
void geo_sphere_rotation_from_axes(const double E[9], const double *V, int nv, const double *sigma,
                                   double R[9], int *extra);

/* Step 5 on a 3×3 row-major matrix, in place. */
void geo_fix_improper_rotation(double E[9]);

/* out[nv×3] = Rz(θ) R V (out may be V). */
void geo_sphere_rotation_apply(const double *V, int nv, const double R[9], int extra,
                               double additional_rotation_angle_degrees, double *out);

#endif
