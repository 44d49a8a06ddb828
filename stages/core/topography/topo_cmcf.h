/* stages/core/topography/topo_cmcf.h: u-Unwrap3D's conformalized_mean_curvature_flow_topography —
 * the boundary-fixed cMCF that flattens the topographic sheet S(d,u,v), and
 * libigl's boundary_loop it relies on.
 *
 * V: the sheet's vertices (d, u, v) in index units, F its faces.  b = the longest boundary
 * loop (libigl's walk: from the lowest unvisited boundary vertex, along the boundary edge of
 * the first incident face, in ascending face order, that leads to an unvisited vertex), E its
 * consecutive pairs, closed.  With l_e the length of loop edge e:
 *     A_b(U)   symmetric, A_ij = |U_i − U_j| on loop edges (a length, not its inverse)
 *     L_b(U)   = A_b − diag(rowsum A_b),   M_b(U) = diag(rowsum A_b)
 *     L        = the cotangent Laplacian of V (robust_L: the robust one), libigl's sign, its
 *                loop rows replaced by those of L_b(V) (conformalize: fixed; otherwise rebuilt
 *                from U_k every step)
 *     U_0      = V with the mean of its d column subtracted from that column
 * Step k: M = the barycentric lumped mass of U_k (robust_L: the robust one), its loop rows
 * replaced by M_b(U_k); S = M − δL; the right-hand side M·U_k plus, on the loop rows of the
 * u and v columns, −δ(L·U_k).  Solved as the block system it is :
 *   loop, u and v:  (M_b − δL_b)(U_{k+1} − U_k) = 0, so they stay exactly where they are;
 *   loop, d:        (M_b − δL_b) d_{k+1} = M_b d_k   (SPD cyclic, CHOLMOD);
 *   the rest:       (M_II − δL_II) U_I = M_II U_I,k + δ L_IB U_B,k+1   (SPD, CHOLMOD, the
 *                   pattern analysed once).
 * The reference solves the whole non-symmetric system by SuperLU: the same solution up to
 * round-off (its loop (u,v) move by ~1e-11).  The flow stops before storing a step whose d
 * column has a NaN.  Per step: total area (Σ libigl doublearea / 2), the convergence number
 * Σ_c (ΔU_c·M ΔU_c)² (M with the loop rows), and with `measures` the mean and max |H| of
 * principal_curvature (radius 5) and the mean |K| of gaussian_curvature.  Afterwards the
 * subtracted mean is added back to the d column of every stored step.
 *
 * Usteps: nv × 3 × (K+1) in MATLAB order (column-major; (i, c, k) at i + nv·c + 3·nv·k), as the
 * tutorial saves it; K ≤ max_iter steps.  Owned by the result (geo_topo_cmcf_result_free
 * accepts NULL).  Deterministic for any thread count.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_TOPO_CMCF_H
#define UF_STAGES_CORE_TOPOGRAPHY_TOPO_CMCF_H

#include <stdint.h>

#include "base/error.h"

/* libigl's boundary_loop(F) (the longest loop) into *loop (malloc'd) of *n vertices; *n = 0 and
 * NULL for a closed mesh.  Returns 0, UF_EINVAL (an index out of range), UF_ENOMEM. */
int geo_topo_boundary_loop(const int32_t *F, int nf, int nv, int32_t **loop, int *n, uf_error *err);

typedef struct geo_topo_cmcf_opts {
    int max_iter;          /* 50 (the tutorial passes 10) */
    double delta;          /* 5e-4 (the tutorial passes 1e4) */
    int conformalize;      /* 1 */
    int robust_L;          /* 0 (the tutorial passes 1) */
    double mollify_factor; /* 1e-5 */
    int measures;          /* 1: the curvature curves (the costly part of a step) */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_topo_cmcf_opts;

geo_topo_cmcf_opts geo_topo_cmcf_opts_default(void);

typedef struct geo_topo_cmcf_result {
    int nv, n_iter;          /* K completed steps */
    double *Usteps;          /* nv×3×(K+1), see above */
    double *mean_curvature_iter, *max_curvature_iter, *gauss_curvature_iter; /* K (NaN without measures) */
    double *canonical_area_all, *flow_d_all;                                  /* K */
    int n_loop;              /* vertices of the fixed boundary loop */
    int stopped_on_nan;
    double t_setup, t_steps; /* wall seconds */
} geo_topo_cmcf_result;

void geo_topo_cmcf_result_free(geo_topo_cmcf_result *r);

/* Runs the flow (see above).  Returns 0; UF_EINVAL for a mesh without a boundary loop of ≥ 3
 * vertices, bad options or indices; UF_ENUMERIC when a system is not positive definite
 * (unreferenced vertices: zero mass) or the first step is NaN; UF_ENOMEM; UF_ECANCEL. */
int geo_topo_cmcf(const double *V, int nv, const int32_t *F, int nf, const geo_topo_cmcf_opts *o,
                  geo_topo_cmcf_result *out, uf_error *err);

#endif
