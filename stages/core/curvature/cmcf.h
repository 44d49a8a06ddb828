/* stages/core/curvature/cmcf.h: the (conformalized) mean curvature flow of u-Unwrap3D
 * (meshtools.conformalized_mean_curvature_flow) on plain arrays.
 *
 * Each step k = 1..max_iter solves (M_k − δ·L)·W = M_k·U_{k−1} for the three coordinate
 * columns (L: cotangent, or robust, Laplacian of the input for cMCF, of U_{k−1} for plain
 * MCF; M_k: mass of U_{k−1}), then normalises W to unit area about its area-weighted
 * centroid.  The input is first divided by V0_max (the largest coordinate value, signed),
 * so step 1 runs at another scale than the later ones, as in the reference.  With
 * rescale_output the iterations are mapped back by the reference's own (approximate)
 * formula X_k = V0_max·(U_k·Π_{j≤k}√area_j + Σ_{j≤k} c_j); without it, by the first
 * step's area and centroid only.
 *
 * With OpenMP and ≥ 2 threads (OMP_NUM_THREADS), the curvature measures of step k run on a
 * second thread while step k+1 is solved; every result is bit-identical for any number of
 * threads.
 *
 * Usteps is nv × 3 × (n_iter+1) in MATLAB order (column-major): element (i, d, k) at
 * i + nv·d + 3·nv·k, the layout the seed's MCF_iterations_<name>.mat 'v' has.
 * The result owns its arrays; geo_cmcf_result_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_CURVATURE_CMCF_H
#define UF_STAGES_CORE_CURVATURE_CMCF_H

#include <stdint.h>

#include "base/error.h"
#include "stages/core/sparse/sparse.h"

typedef enum geo_cmcf_solver {
    GEO_CMCF_CHOLMOD = 0, /* refactorise every step, direct solve */
    GEO_CMCF_PCG          /* CG preconditioned by an earlier factor, warm-started */
} geo_cmcf_solver;

typedef struct geo_cmcf_opts {
    int max_iter;
    double delta;
    int rescale_output, conformalize, robust_L;
    double mollify_factor;
    geo_cmcf_solver solver;
    geo_ordering ordering;
    int supernodal;     /* CHOLMOD supernodal LLᵀ instead of simplicial LDLᵀ */
    int measures;       /* compute the mean/max curvature curves (quadric fits) */
    double pcg_tol;     /* relative residual for GEO_CMCF_PCG (e.g. 1e-12) */
    int pcg_refactor;   /* refactorise when CG needs more than this many iterations */
    /* optional hooks, called once per step: progress in [0,1]; cancelled → stop */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_cmcf_opts;

/* The reference's defaults for the seed (max_iter 50, δ 1e-4, rescale, conformalize,
 * cotangent L, mollify 1e-5), our direct CHOLMOD path with NESDIS ordering. */
geo_cmcf_opts geo_cmcf_opts_default(void);

typedef struct geo_cmcf_result {
    int nv, n_iter;             /* completed steps K */
    double *Usteps;             /* nv×3×(K+1), see above */
    double *gauss_curvature_iter, *mean_curvature_iter, *max_curvature_iter; /* K */
    double *canonical_c_all;    /* K×3 row-major */
    double *canonical_area_all, *flow_d_all; /* K */
    double V0_max;
    int stopped_on_nan;         /* 1 when the flow broke on a NaN before max_iter */
    int lu_steps;               /* steps solved by the UMFPACK fallback */
    int refactorisations, cg_iterations;
    double t_setup;             /* CPU seconds: L₀, pattern, rings and the symbolic analysis */
    double t_assembly, t_factor, t_solve, t_measures; /* CPU seconds of the thread doing each, summed over steps */
    double t_wall;              /* wall seconds of all steps (the measures overlap the solves) */
} geo_cmcf_result;

void geo_cmcf_result_free(geo_cmcf_result *r);

/* Runs the flow on (V, F).  Fails (UF_EINVAL) when the largest coordinate is 0 or not
 * finite, on unreferenced vertices, or on a non-finite Laplacian (degenerate faces: use
 * robust_L); UF_ENUMERIC when the first step already gives NaN; UF_ECANCEL when cancelled.
 * Steps solved by the LU fallback are counted in lu_steps (the caller warns). */
int geo_cmcf(const double *V, int nv, const int32_t *F, int nf, const geo_cmcf_opts *o,
             geo_cmcf_result *out, uf_error *err);

#endif
