/* stages/core/topography/poisson.h: the "harmonic" inner distance of Step 5 — u-Unwrap3D's
 * poisson_dist_tform_3D(Bd, pts) with laplacian_3D_kron.
 *
 * The reference pads the down-sampled binary Bd (dims q) by one layer of ones, builds the
 * 7-point Laplacian of the padded grid (diagonal 6, −1 to each in-array neighbour, nothing
 * beyond the array), turns the rows of the background nodes (Bd = 0) into identity rows and
 * solves A x = b by a general LU, with b = 1 on Bd = 1 (0 on the pad layer and background),
 * or, with source points, b = 1 at the sources only; it crops the pad and subtracts the
 * minimum.  That system is the discrete torsion problem
 *     6 u_p − Σ_{q ∈ N6(p)} u_q = b_p   on Ω = {Bd = 1} (and on the pad layer),
 *     u_q = b_q                          on the background (identity rows),
 * and, eliminating the known background values, a symmetric positive definite system
 * A_UU u_U = b_U + Σ_{background neighbours} b_q with A_UU = 6I − Adj(U) on the unknowns U =
 * Ω, plus the pad layer when Ω reaches the border of the q-grid (otherwise the pad layer is
 * decoupled from Ω and only affects voxels that are cropped).  It is solved by CHOLMOD
 * (METIS ordering, supernodal; the symbolic analysis once) or, for many unknowns, by
 * conjugate gradients (matrix-free 7-point stencil, dot products summed in fixed blocks so
 * the result does not depend on the thread count).  u > 0 on Ω, u = b off Ω (0 without
 * sources); for a digital ball of radius R, max u ≈ (R + 0.3)²/6.
 *
 * Sources (the reference's pts = argwhere(source mask)): src is a mask on the q-grid or NULL.
 * The reference writes the unpadded indices into the padded grid without the +1 offset, so
 * its sources sit one voxel lower on every axis (and can land in the pad layer); that is
 * the default, fix_source_offset = 1 puts them where the mask has them.
 *
 * Shapes: Bd, src and u are q0×q1×q2 in C order (last index fastest); u is caller-allocated.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_POISSON_H
#define UF_STAGES_CORE_TOPOGRAPHY_POISSON_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef enum geo_topo_poisson_solver {
    GEO_TOPO_POISSON_AUTO = 0, /* CHOLMOD up to direct_max unknowns, CG beyond */
    GEO_TOPO_POISSON_CHOLMOD,
    GEO_TOPO_POISSON_CG
} geo_topo_poisson_solver;

typedef struct geo_topo_poisson_opts {
    geo_topo_poisson_solver solver;
    long direct_max;       /* default 60000 (a 3-D factor grows as n^4/3: CG beyond) */
    double cg_tol;         /* relative residual ‖b − Au‖/‖b‖; default 1e-13 */
    int cg_maxit;          /* default 20000 */
    int fix_source_offset; /* default 0: the reference's −1 shift of the sources */
    int (*cancelled)(void *user); /* optional, checked during CG */
    void *user;
} geo_topo_poisson_opts;

geo_topo_poisson_opts geo_topo_poisson_opts_default(void);

typedef struct geo_topo_poisson_stats {
    long unknowns;        /* |U| */
    long domain;          /* |Ω| */
    int pad_layer;        /* 1 when the pad layer had to be solved for */
    int used_cg;
    int cg_iterations;
    double residual;      /* final relative residual (CG), or of the direct solution */
    double u_max;
} geo_topo_poisson_stats;

/* Solves for u (see above).  st may be NULL.  Returns 0; UF_EINVAL for a zero dimension;
 * UF_ENUMERIC when CG does not converge; UF_ENOMEM; UF_ECANCEL. */
int geo_topo_poisson_distance(const uint8_t *Bd, const size_t q[3], const uint8_t *src,
                              const geo_topo_poisson_opts *o, double *u, geo_topo_poisson_stats *st, uf_error *err);

#endif
