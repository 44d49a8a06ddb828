/* stages/core/sphere/area_distortion_flow.h: u-Unwrap3D's area-distortion relaxation of a sphere
 * parameterisation (meshtools.area_distortion_flow_relax_sphere),
 * the shared iteration of uniform_distortion_flow.h, and the seed's first-rise pick.
 *
 * Per face f the distortion of the current sphere v is d_f = r_f / (dblA_f(v)/A(v)),
 * r_f = dblA_f(S_ref)/A(S_ref) (area flow) or 2/m (uniform flow), A the total area: the
 * ideal value is 1; > 1 means the sphere face is too small.  One iteration k:
 *   d_i  = plain average of d_f over the faces at i (libigl average_onto_vertices),
 *          optionally smoothed smooth_iters times (per_vertex_attribute_smoothing);
 *   g_f  = ∇(−log d_i) on face f (libigl grad), σ = mean edge length / nanmedian_f |g_f|;
 *   a_i  = average of σ·g_f over the faces at i, its part along the uniform-weighted
 *          vertex normal removed;
 *   (m − δ·L)·v' = m·(v + τ·a + τ_N·N)     m barycentric mass, L cotangent Laplacian of v
 *          (robust ones with robust_L; those of the start sphere with conformalize),
 *          N the area-weighted vertex normals;
 *   v  ← scale·(v' − c(v'))/|v' − c(v')|   c the area-weighted centroid, no eps;
 *   with lloyd_relax, when k is a multiple of lloyd_every_iter (k = 0, e, 2e, ...):
 *        v ← lloyd_relax_iters rounds of spherical Lloyd relaxation with lloyd_omega on the
 *        sphere of radius scale (lloyd.h), after the re-projection and before v_{k+1} is
 *        measured, as the reference's loop does.
 * curve[k] = the unweighted mean of d_f at v_k (before update k).  The pick (the seed's
 * min_area_distort) is the smallest k with curve[k+1] > curve[k].
 *
 * Differences from the reference, by design: the loop stops at the first rise (unless
 * run_to_max_iter) — the pick and its vertices are the same as after a full run, since
 * iterations do not look ahead; it never carries NaN: a non-finite distortion, scale
 * factor or iterate ends the run (stop reason set) where the reference would continue with
 * NaN to max_iter; a zero median gradient (an already-uniform sphere) gives zero advection
 * (the reference gets inf·0 = NaN).  A system CHOLMOD finds not positive definite is solved
 * by UMFPACK LU (counted), as pardiso/SuperLU would solve it.  From 20,000 vertices on the
 * systems are solved by factor-preconditioned CG to a relative residual of 1e-13.
 *
 * Arrays: V nv×3 double row-major; F nf×3 int32 0-based.  Results own their arrays;
 * geo_adf_result_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_SPHERE_AREA_DISTORTION_FLOW_H
#define UF_STAGES_CORE_SPHERE_AREA_DISTORTION_FLOW_H

#include <stdint.h>

#include "base/error.h"

typedef struct geo_adf_opts {
    int max_iter;           /* reference default 50 (seed 500) */
    int smooth_iters;       /* 0 */
    double delta;           /* stiffness, 0.1 */
    double stepsize;        /* τ, 0.1 (seed 1) */
    double stepsize_N;      /* τ_N, 0 */
    double scale;           /* sphere radius, 1 */
    int conformalize;       /* keep L, m of the start sphere */
    int robust_L;           /* robust Laplacian and mass (re-analysed every iteration) */
    double mollify_factor;  /* for robust_L, 1e-5 */
    int run_to_max_iter;    /* 0: stop at the first rise of the curve */
    int lloyd_relax;        /* lloyd_relax_bool, 0 */
    int lloyd_every_iter;   /* 5: relax after updates k = 0, 5, 10, ... (>= 1) */
    int lloyd_relax_iters;  /* 10 rounds each time (>= 0) */
    double lloyd_omega;     /* 1: move onto the dual-cell centroid (finite) */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_adf_opts;

geo_adf_opts geo_adf_opts_default(void);

typedef enum geo_adf_stop {
    GEO_ADF_STOP_RISE = 0,   /* the curve rose (first local minimum found) */
    GEO_ADF_STOP_MAX_ITER,   /* max_iter iterations ran */
    GEO_ADF_STOP_NONFINITE,  /* the distortion or the iterate became non-finite */
    GEO_ADF_STOP_SOLVE       /* the linear solve failed (singular system) */
} geo_adf_stop;

typedef struct geo_adf_result {
    int nv, nf;
    int n_curve;            /* entries of curve (measured states v_0 .. v_{n_curve−1}) */
    double *curve;          /* n_curve mean distortions */
    int pick;               /* first-rise index, or −1 when the curve never rose */
    double *V_pick;         /* nv×3: v_pick, or the last measured state when pick < 0 */
    double *d_pick;         /* nf per-face distortion at that state */
    double *V_last;         /* nv×3: the last state reached (v_{n_updates}) */
    int n_updates;          /* iterations (updates) completed */
    geo_adf_stop stop;
    int first_nonfinite;    /* the iteration that would have produced NaN, or −1 */
    int lu_solves;          /* systems solved by the LU fallback */
    int factorisations, cg_iterations; /* of the solver (stages/core/sparse/mass_laplacian_solve.h) */
    double *iter_seconds;   /* n_updates wall seconds per iteration */
    double t_setup, t_assembly, t_factor, t_solve, t_other; /* wall seconds, summed */
} geo_adf_result;

void geo_adf_result_free(geo_adf_result *r);

/* The flow with per-face target fractions ref_frac[nf] (Σ = 2 for the area flow).
 * UF_EINVAL on bad options or indices; UF_ECANCEL when cancelled.  A breakdown is not an
 * error: it ends the run with r->stop set. */
int geo_distortion_flow(const double *V, int nv, const int32_t *F, int nf, const double *ref_frac,
                        const geo_adf_opts *o, geo_adf_result *out, uf_error *err);

/* area_distortion_flow_relax_sphere: ref_frac from S_ref (Vref, same F and vertex order). */
int geo_area_distortion_flow(const double *Vsphere, const double *Vref, int nv, const int32_t *F, int nf,
                             const geo_adf_opts *o, geo_adf_result *out, uf_error *err);

/* The seed's pick on a curve: the smallest k in [0, n−2] with c[k+1] − c[k] > 0 (NaN never
 * qualifies), or −1. */
int geo_first_rise(const double *c, int n);

#endif
