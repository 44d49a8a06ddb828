/* stages/core/topography/mesh_flow.h: the implicit active-contour flow of a closed mesh along a
 * unit vector field — u-Unwrap3D's parametric_mesh_constant_img_flow as build_topography_
 * space_from_Suv calls it through parametric_uv_unwrap_mesh_constant_img_flow (method
 * 'implicit', conformalize False).
 *
 * L = the Laplacian of the start positions V0 in libigl's sign (negative semi-definite):
 * the robust Laplacian (Sharp & Crane, sparse/robust_laplacian.h) when robust_L, else the
 * cotangent matrix; computed once.  The system
 *     S = γI − αL + βL²     (the reference's gamma, alpha, beta; Step 5: 1, 0.1, 0.5)
 * is SPD with eigenvalues ≥ γ; it is assembled once (column j of L² by Gustavson's product,
 * so S is exactly symmetric), analysed and factorised once by CHOLMOD (the reference rebuilds
 * S and, without pypardiso, refactorises it every step: the same matrix).  Then for
 * k = 0..niters−1:
 *     g_i = field(U_k,i)  (trilinear, 0 outside the grid, interp.h),
 *     ĝ_i = g_i / (|g_i| + eps),                       (Step 5: eps = 1e-20)
 *     S U_{k+1} = U_k + step_size·ĝ                    (three right-hand sides).
 * No clipping, no NaN check (as the reference).  Units: voxels (positions and the field's grid
 * share coordinates).
 *
 * Shapes: V0 nv×3 row-major; F nf×3 int32 0-based; Usteps (niters+1)×nv×3 row-major,
 * caller-allocated, slice k = U_k (slice 0 = V0).  Deterministic: the factorisation and the
 * solves are CHOLMOD's (single-threaded BLAS), the look-ups per point.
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
    /* optional hooks, once per step: progress in [0,1]; cancelled → UF_ECANCEL */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_topo_flow_opts;

/* Step 5's inward call: niters 10, step 1, γ 1, α 0.1, β 0.5, eps 1e-20, robust_L,
 * mollify 1e-5, no hooks. */
geo_topo_flow_opts geo_topo_flow_opts_default(void);

typedef struct geo_topo_flow_stats {
    long flips;            /* intrinsic Delaunay flips of the robust Laplacian */
    double nnz_factor;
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
 * rejects; UF_ENOMEM; UF_ECANCEL. */
int geo_topo_mesh_flow(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_field *field,
                       const geo_topo_flow_opts *o, double *Usteps, geo_topo_flow_stats *st, uf_error *err);

#endif
