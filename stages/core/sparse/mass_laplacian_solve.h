/* stages/core/sparse/mass_laplacian_solve.h: the linear solve of one Step 2/3 iteration, A·X = B with
 * A = diag(d) + α·L on a fixed pattern, three right-hand sides, shared by the Tutte map and
 * the distortion flows.
 *
 * Direct: CHOLMOD refactorises A numerically each call (the symbolic analysis is done once
 * by the caller's geo_spd).  PCG (for large meshes, where the factorisation dominates): CG
 * on the new A preconditioned by the factor of an earlier A, warm-started from the guess in
 * X, to a relative residual of 1e-13 per column; refactorised when CG needed more than 10
 * iterations (next call) or failed after 80 (this call).  A matrix CHOLMOD finds not positive
 * definite is solved by UMFPACK LU (counted).  X: n×3 column-major, in: guess (PCG), out:
 * solution.
 */
#ifndef UF_STAGES_CORE_SPARSE_MASS_LAPLACIAN_SOLVE_H
#define UF_STAGES_CORE_SPARSE_MASS_LAPLACIAN_SOLVE_H

#include "stages/core/sparse/sparse.h"

typedef struct geo_sphere_solver {
    geo_spd *s;          /* owned by the caller */
    int pcg;             /* 1: factor-preconditioned CG between refactorisations */
    int have_factor, stale;
    int factorisations, cg_iterations, lu_solves;
} geo_sphere_solver;

/* The direct path below this many vertices, PCG from it on (as stages/core/curvature/cmcf.c). */
enum { GEO_SPHERE_PCG_MIN_VERTICES = 20000 };

/* 0, or UF_ENUMERIC when even the LU solve failed (singular), or another error. */
int geo_sphere_solve(geo_sphere_solver *ss, const double *d, double alpha, const geo_csc *L, const double *B,
                     double *X, uf_error *err);

#endif
