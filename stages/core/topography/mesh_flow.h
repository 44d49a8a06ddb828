/* stages/core/topography/mesh_flow.h: the implicit active-contour flow of a closed mesh along a
 * unit vector field — u-Unwrap3D's parametric_mesh_constant_img_flow as build_topography_
 * space_from_Suv calls it through parametric_uv_unwrap_mesh_constant_img_flow (method
 * 'implicit', conformalize False).
 *
 * L = the Laplacian of the start positions V0 in libigl's sign (negative semi-definite):
 * the robust Laplacian (Sharp & Crane, sparse/robust_laplacian.h) when robust_L, else the
 * cotangent matrix; computed once.  The system
 *     S = γI − αL + βL²     (the reference's gamma, alpha, beta; Step 5: 1, 0.1, 0.5)
 * is SPD with eigenvalues ≥ γ and the same matrix every step (the reference rebuilds S and,
 * without pypardiso, refactorises it every step), so it is factorised once:
 *   shifted (the default, when β > 0 and α² < 4βγ): βx² − αx + γ has the complex roots σ, σ̄
 *     = (α ± i√(4βγ − α²))/(2β), S = β(L − σI)(L − σ̄I), and by partial fractions
 *     S⁻¹b = Im((L − σI)⁻¹b)/(β·Im σ) for real b: one complex symmetric LDLᵀ of the 1-ring
 *     L − σI in the METIS order of L (sparse/shifted_ldl.h; stable without pivoting as
 *     −L ⪰ 0 and Re σ ≥ 0), S is never assembled (Step 5: σ = 0.1 ± 1.411i);
 *   direct (opts.direct, or real roots, or a zero pivot of the shifted factor): S assembled
 *     (column j of L² by Gustavson's product, so S is exactly symmetric), METIS, CHOLMOD's
 *     supernodal LLᵀ.  The two agree to rounding: on blobby_vox, Step 5 with each differs by
 *     3.6e-9 voxels at most (2.6e-11 of max |T|; topography_bench --compare).
 * Then for k = 0..niters−1:
 *     g_i = field(U_k,i)  (trilinear, 0 outside the grid, interp.h),
 *     ĝ_i = g_i / (|g_i| + eps),                       (Step 5: eps = 1e-20)
 *     S U_{k+1} = U_k + step_size·ĝ                    (three right-hand sides).
 * No clipping, no NaN check (as the reference).  Units: voxels (positions and the field's grid
 * share coordinates).
 *
 * Shapes: V0 nv×3 row-major; F nf×3 int32 0-based; Usteps (niters+1)×nv×3 row-major,
 * caller-allocated, slice k = U_k (slice 0 = V0).  Deterministic whatever the thread count:
 * the factorisations are serial (CHOLMOD with single-threaded BLAS, or shifted_ldl's), the
 * shifted solve runs one serial computation per axis, the look-ups are per point.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_MESH_FLOW_H
#define UF_STAGES_CORE_TOPOGRAPHY_MESH_FLOW_H

#include <stdint.h>

#include "base/error.h"
#include "stages/core/topography/interp.h"

typedef struct geo_topo_flow_opts {
    int niters;
    double step_size;
    double gamma, alpha, beta;
    double eps;
    int robust_L;
    double mollify_factor;
    int direct; /* 1: always the direct 2-ring solve (tests, benchmarks); 0: shifted when it applies */
    /* optional hooks, once per step: progress in [0,1]; cancelled → UF_ECANCEL */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_topo_flow_opts;

/* Step 5's inward call: niters 10, step 1, γ 1, α 0.1, β 0.5, eps 1e-20, robust_L,
 * mollify 1e-5, the shifted solve, no hooks. */
geo_topo_flow_opts geo_topo_flow_opts_default(void);

typedef struct geo_topo_flow_stats {
    long flips;            /* intrinsic Delaunay flips of the robust Laplacian */
    double nnz_factor;     /* entries of the factor (with the diagonal; complex ones for shifted) */
    int shifted;           /* 1 when the shifted 1-ring factor is used, 0 for the direct one */
    double t_laplacian, t_factor, t_steps; /* wall seconds */
} geo_topo_flow_stats;

/* The system of V0 (L, S and its factor), to run the flow once or more.  NULL on error (as
 * geo_topo_mesh_flow's); st (may be NULL) gets the flips, the factor size and the times. */
typedef struct geo_topo_flow geo_topo_flow;
geo_topo_flow *geo_topo_flow_new(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_flow_opts *o,
                                 geo_topo_flow_stats *st, uf_error *err);
void geo_topo_flow_free(geo_topo_flow *fl);
/* The steps from V0 (the mesh fl was made of) along field into Usteps; st->t_steps (st may
 * be NULL) is increased by their time.  Errors as geo_topo_mesh_flow. */
int geo_topo_flow_run(geo_topo_flow *fl, const double *V0, const geo_topo_field *field, const geo_topo_flow_opts *o,
                      double *Usteps, geo_topo_flow_stats *st, uf_error *err);

/* Runs the flow (see above); st may be NULL.  Returns 0; GEO_TOPO_OUTSIDE_BOX (interp.h) when a
 * vertex left the field's valid box; UF_EINVAL for bad options or mesh;
 * UF_ENUMERIC for a non-finite Laplacian (degenerate faces without robust_L) or an S CHOLMOD
 * rejects (a shifted factor with a zero pivot falls back to the direct one, not an error); UF_ENOMEM; UF_ECANCEL. */
int geo_topo_mesh_flow(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_field *field,
                       const geo_topo_flow_opts *o, double *Usteps, geo_topo_flow_stats *st, uf_error *err);

#endif
