/* stages/core/sparse/sparse.h: a small CHOLMOD wrapper for the SPD systems of the curvature flows.
 *
 * The system is A = diag(d) + α·L for a symmetric L of fixed pattern (cMCF: d = M_k,
 * α = −δ, L = L₀).  The pattern is analysed once with an explicitly chosen fill-reducing
 * ordering; each step writes new values, refactorises numerically (LDLᵀ, simplicial or
 * supernodal) and solves all right-hand sides at once.  Alternatively a step can be
 * solved by conjugate gradients on the new A, preconditioned by the last factor and warm-
 * started from a given guess ("factor-preconditioned CG"), which is cheaper when A changes
 * little between steps.  A matrix CHOLMOD finds not positive definite is reported as
 * UF_ENUMERIC; geo_spd_solve_lu then solves the same system by UMFPACK's LU.
 *
 * Dense blocks are column-major n×nrhs.  The solver owns its cholmod_common (no globals);
 * geo_spd_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_SPARSE_SPARSE_H
#define UF_STAGES_CORE_SPARSE_SPARSE_H

#include "base/error.h"
#include "stages/core/sparse/csc.h"

typedef enum geo_ordering {
    GEO_ORDER_AMD = 0,
    GEO_ORDER_METIS,
    GEO_ORDER_NESDIS,
    GEO_ORDER_NATURAL
} geo_ordering;

typedef struct geo_spd_opts {
    geo_ordering ordering;
    int supernodal; /* 0: simplicial LDLᵀ (faster on surface meshes), 1: supernodal LLᵀ */
} geo_spd_opts;

typedef struct geo_spd geo_spd; /* opaque */

/* Statistics of the last operations, for benchmarks and provenance. */
typedef struct geo_spd_stats {
    double nnz_factor;     /* entries of the factor */
    int pcg_iterations;    /* of the last geo_spd_pcg (max over the columns) */
    double pcg_residual;   /* its final relative residual (max over the columns) */
} geo_spd_stats;

/* Analyses the pattern of L (full symmetric CSC, must contain its diagonal).  L is only
 * read; the solver keeps its own lower triangle.  NULL on failure. */
geo_spd *geo_spd_new(const geo_csc *L, const geo_spd_opts *opts, uf_error *err);
/* The fill-reducing permutation the analysis settled on (n entries, perm[k] the k-th pivot,
 * postordered; owned by s): e.g. for a factorisation of the same pattern outside CHOLMOD. */
const int *geo_spd_perm(const geo_spd *s);
void geo_spd_free(geo_spd *s);
/* Sets A = diag(d) + α·L (L of the pattern given to geo_spd_new; values may differ). */
void geo_spd_set(geo_spd *s, const double *d, double alpha, const geo_csc *L);
/* Numeric factorisation of the current A.  UF_ENUMERIC when not positive definite. */
int geo_spd_factor(geo_spd *s, uf_error *err);
/* X = A⁻¹ B with the last factor (B, X: n×nrhs column-major; may alias). */
int geo_spd_solve(geo_spd *s, const double *B, int nrhs, double *X, uf_error *err);
/* Conjugate gradients on the current A for each column, preconditioned by the last factor,
 * starting from X (in: guess, out: solution), until ‖B − AX‖ ≤ tol·‖B‖ per column or
 * maxit iterations (then UF_ENUMERIC).  Needs a successful geo_spd_factor before. */
int geo_spd_pcg(geo_spd *s, const double *B, int nrhs, double *X, double tol, int maxit,
                uf_error *err);
/* X = A⁻¹ B for the current A by UMFPACK (unsymmetric LU with pivoting), for matrices that
 * are not positive definite. */
int geo_spd_solve_lu(geo_spd *s, const double *B, int nrhs, double *X, uf_error *err);
geo_spd_stats geo_spd_get_stats(const geo_spd *s);
/* "amd", "metis", "nesdis", "natural". */
const char *geo_ordering_name(geo_ordering o);

#endif
