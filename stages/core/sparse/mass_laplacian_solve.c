/* stages/core/sparse/mass_laplacian_solve.c: direct or factor-preconditioned CG solve of diag(d) + α·L
 * (see mass_laplacian_solve.h). */
#include "stages/core/sparse/mass_laplacian_solve.h"

#include <math.h>
#include <string.h>

static int direct(geo_sphere_solver *ss, const double *B, double *X, uf_error *err) {
    uf_error e2 = {0};
    ss->factorisations++;
    ss->stale = 0;
    if (geo_spd_factor(ss->s, &e2)) { /* not positive definite: LU, as SuperLU/pardiso would */
        ss->have_factor = 0, ss->lu_solves++;
        return geo_spd_solve_lu(ss->s, B, 3, X, err);
    }
    ss->have_factor = 1;
    return geo_spd_solve(ss->s, B, 3, X, err);
}

int geo_sphere_solve(geo_sphere_solver *ss, const double *d, double alpha, const geo_csc *L, const double *B,
                     double *X, uf_error *err) {
    geo_spd_set(ss->s, d, alpha, L);
    if (!ss->pcg || !ss->have_factor || ss->stale) return direct(ss, B, X, err);
    uf_error e2 = {0};
    int rc = geo_spd_pcg(ss->s, B, 3, X, 1e-13, 80, &e2);
    int its = geo_spd_get_stats(ss->s).pcg_iterations;
    ss->cg_iterations += its;
    if (its > 10) ss->stale = 1; /* bench: the least factorisation + CG time at 28k vertices (25 cost 40 % more) */
    for (size_t k = 0; !rc && k < 3 * (size_t)L->n; k++)
        if (!isfinite(X[k])) rc = UF_ENUMERIC;
    return rc ? direct(ss, B, X, err) : 0;
}
