/* stages/core/shrinkwrap/active_contour.h: u-Unwrap3D's parametric_mesh_constant_img_flow — a mesh
 * pushed along an external unit vector field by implicit active-contour steps.
 *
 * L = cotangent Laplacian of the start positions V0 (raw, no mass; negative semidefinite),
 * computed once.  Active-contour branch (conformalize = 0):
 *     S = γ·I − α·L + β·L·L  (SPD, eigenvalues ≥ γ), factorised ONCE (see geo_ac_solver);
 *     for t = 1..niters:  g_i = field(U_i) (trilinear, 0 outside the grid),
 *                         g_i ← g_i / (|g_i| + 1e-12),  U ← S⁻¹ (U + step_size·g).
 * Conformalize branch: S_t = M(U) − deltaL·L, M the barycentric lumped mass of the current
 * positions (recomputed every step), U ← S_t⁻¹ M(U)(U + step_size·g) — symbolic analysis once.
 * Units: voxels (positions and field grid share coordinates).  V0, U: nv×3 row-major.
 * deltaL is used only when conformalize.  Pure function; deterministic.
 * Cost (the shrinkwrap's 69k-vertex epoch-0 mesh of the bundled cell, niters 10, CPU; bench/
 * active_contour_bench): shifted 1-ring 0.86 s (METIS order 0.29, complex factor 0.29, 10
 * solves 0.28); direct 2-ring 2.26 s (assembly 0.13, METIS 0.66, supernodal factor with
 * Debian's reference BLAS 1.08, 10 solves 0.40).
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_ACTIVE_CONTOUR_H
#define UF_STAGES_CORE_SHRINKWRAP_ACTIVE_CONTOUR_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/sparse/laplacian.h"

/* How the active-contour branch solves S·U = U + lr·g (the conformalize branch is always
 * direct).  GEO_AC_DIRECT: the 2-ring S assembled, analysed and factorised once per call
 * (CHOLMOD, METIS, supernodal), each step a solve.  GEO_AC_SHIFTED (when β > 0 and
 * α² < 4βγ, as the seed's 0.1, 0.5, 1; otherwise direct): S = β(L − σI)(L − σ̄I), σ =
 * (α + i√(4βγ − α²))/(2β), so each step is S⁻¹b = Im((L − σI)⁻¹b)/(β·Im σ) with one complex
 * symmetric LDLᵀ of the 1-ring L − σI (stages/core/sparse/shifted_ldl.h): the same system,
 * solved to rounding (about 1e-13 relative here, against 1e-14 for the direct one), at
 * about half the cost.  A bad pivot there (not expected: −(L − σI) has a positive definite
 * real part) hands the call to the direct solve. */
typedef enum geo_ac_solver { GEO_AC_DIRECT = 0, GEO_AC_SHIFTED = 1 } geo_ac_solver;

/* Which path calls took (benchmarks and tests; accumulated, the caller zeroes them). */
typedef struct geo_active_contour_stats {
    int n_shifted, n_direct; /* active-contour-branch calls solved by each; conformalize counts as direct */
} geo_active_contour_stats;

typedef struct geo_active_contour_opts {
    int niters;        /* steps; default 10 */
    double step_size;  /* lr, voxels per step; default 1 */
    double alpha;      /* stiffness on −L; default 0.1 */
    double beta;       /* bending on L²; default 0.5 */
    double gamma;      /* identity weight; 1 (hard-coded in the reference) */
    int conformalize;  /* default 0 */
    double deltaL;     /* default 5e-4, conformalize only */
    geo_ac_solver solver; /* default GEO_AC_SHIFTED */
    geo_active_contour_stats *stats; /* may be NULL */
} geo_active_contour_opts;

/* The reference's defaults, as above. */
geo_active_contour_opts geo_active_contour_opts_default(void);

/* Runs the flow from V0 (nv×3) on faces F through field (interleaved, dims, see
 * attract_field.h; sampled by geo_field_sample) and writes the last positions into U
 * (nv×3, may alias V0).  Options: niters ≥ 0, step_size finite, alpha, beta ≥ 0, gamma > 0,
 * deltaL ≥ 0 (all finite).  Returns 0; UF_EINVAL for bad options / indices / non-finite V0;
 * UF_ENUMERIC when L has non-finite entries (degenerate triangles: message says so and
 * names a zero-area face) or S is not positive definite (e.g. an unreferenced vertex in
 * the conformalize branch, whose mass is 0); UF_ENOMEM.  U is untouched on error. */
int geo_active_contour(const double *V0, int nv, const int32_t *F, int nf, const double *field,
                       const size_t dims[3], const geo_active_contour_opts *o, double *U, uf_error *err);

/* The active-contour system S = γI − αL + βL·L of (V0, F) that geo_active_contour
 * factorises (conformalize is ignored), as a full CSC (both triangles, rows ascending,
 * diagonal stored, exactly symmetric) into *S (freed first; the caller frees it with
 * geo_csc_free).  For tests and benchmarks.  Errors as geo_active_contour. */
int geo_active_contour_system(const double *V0, int nv, const int32_t *F, int nf, const geo_active_contour_opts *o,
                              geo_csc *S, uf_error *err);

#endif
