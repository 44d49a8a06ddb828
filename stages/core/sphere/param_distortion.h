/* stages/core/sphere/param_distortion.h: the parameterisation quality measures of u-Unwrap3D
 * for two meshes with the same faces and vertex order: mesh 1 (the surface, e.g. S_ref) and
 * mesh 2 (its map, e.g. the sphere).
 *
 * Per face f, both triangles are laid flat isometrically ((0,0), (|a|,0), (a·b, |a×b|)/|a|
 * with a = p1−p0, b = p2−p0) and J (2×2) is the linear map from the first flat triangle to
 * the second; σ1 ≥ σ2 are its singular values (√ of the eigenvalues of JᵀJ).
 *   quasi-conformal error  σ1/σ2 (meshtools.quasi_conformal_error's stretch factor; both
 *                          flat triangles are positively oriented, so folds are invisible);
 *                          mean: Σ A1_f·s_f / ΣA1 (NaN terms skipped), ideal 1
 *   area distortion        (A1_f/ΣA1)/(A2_f/ΣA2) (meshtools.area_distortion_measure);
 *                          mean: unweighted nanmean (the notebooks' "mean equiareal error")
 *   MIPS                   σ1/σ2 + σ2/σ1; area-MIPS = MIPS·(σ1σ2 + 1/(σ1σ2))^θ;
 *                          MIPS+ = σ1/σ2 + σ1σ2 (meshtools.MIPS_cost; with norm_pts each mesh
 *                          is divided by its total area — not its square root, as the
 *                          reference); means weighted by A1 as above
 *   angle distortion       per corner k, angle_k(mesh 2) − angle_k(mesh 1) in degrees
 *                          (meshtools.angle_distortion; arccos without clipping, so NaN is
 *                          possible at |cos| ≈ 1, as the reference); summarised here as the
 *                          nanmean and max of |δ| (the reference only returns the array)
 * Arrays: V1, V2 nv×3 double row-major; F nf×3 int32 0-based.  The result owns its arrays;
 * geo_param_distortion_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_SPHERE_PARAM_DISTORTION_H
#define UF_STAGES_CORE_SPHERE_PARAM_DISTORTION_H

#include <stdint.h>

#include "base/error.h"

typedef struct geo_param_distortion {
    int nf;
    double *sigma1, *sigma2;          /* nf singular values of J (un-normalised meshes) */
    double *stretch;                  /* nf quasi-conformal error */
    double *area_distortion;          /* nf */
    double *mips, *area_mips, *mips_plus; /* nf */
    double *angle_distortion;         /* nf×3 row-major, degrees */
    double mean_stretch, mean_area_distortion;
    double mean_mips, mean_area_mips, mean_mips_plus;
    double mean_abs_angle_distortion, max_abs_angle_distortion;
} geo_param_distortion;

void geo_param_distortion_free(geo_param_distortion *d);

/* All measures; area_mips_theta and norm_pts as MIPS_cost (defaults 1, 1).  UF_EINVAL on an
 * index out of range. */
int geo_param_distortion_measure(const double *V1, const double *V2, int nv, const int32_t *F, int nf,
                                 double area_mips_theta, int norm_pts, geo_param_distortion *out, uf_error *err);

#endif
