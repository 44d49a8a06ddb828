/* stages/conformalized_mean_curvature_flow.c: meshtools.conformalized_mean_curvature_flow —
 * the (conformalized) mean curvature flow of a surface, every iteration kept.
 *
 * The kernel is stages/core/curvature/cmcf.h, which does as the reference does: the first step
 * at the scale 1/V0_max, the reference's rescale formula, the NaN break on column 0
 * (docs/COMPATIBILITY.md).  `solver`:
 * 'cholmod' runs CHOLMOD (simplicial LDLᵀ, NESDIS ordering), analysed once and
 * refactorised every step; 'cholmod-pcg' solves a step by CG preconditioned with the
 * factor of an earlier step, warm-started at U_{k−1}, to a relative residual of 1e-13
 * (refactorising when CG needs more than 6 iterations); the reference's 'pardiso' and
 * 'scipy' take 'cholmod' below 20,000 vertices and 'cholmod-pcg' above (the metric
 * `solver` says which ran).  A step CHOLMOD finds not positive definite is solved by
 * UMFPACK's LU, with a warning.
 *
 * Outputs: `iterations`, the seed's MCF_iterations_<name>.mat: 'v' = Usteps (n×3×(K+1)
 * double) and 'f' = faces (m×3 int64, 0-based); `measures`, the reference's dict in its
 * order: mean_curvature_iter, max_curvature_iter, gauss_curvature_iter (1×K),
 * canonical_c_all (K×3), canonical_area_all, flow_d_all (1×K), V0_max (1×1).
 * Metrics: iterations (K), solver (what ran), lu_fallback_steps, factorisations,
 * cg_iterations, stopped_on_nan, cpu_seconds_per_iteration.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/params.h"
#include "stages/core/curvature/cmcf.h"
#include "stages/stages.h"

static int iterations_record(const geo_cmcf_result *r, const geo_mesh *m, geo_record *rec, uf_error *err) {
    size_t dv[3] = {(size_t)m->nv, 3, (size_t)r->n_iter + 1}, df[2] = {(size_t)m->nf, 3};
    int64_t *f = malloc(sizeof *f * 3 * (size_t)m->nf);
    if (!f) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    for (int i = 0; i < m->nf; i++)
        for (int k = 0; k < 3; k++) f[(size_t)k * m->nf + i] = m->F[3 * i + k];
    int rc = geo_record_add(rec, "v", GEO_CLASS_DOUBLE, 3, dv, r->Usteps, err);
    if (!rc) rc = geo_record_add(rec, "f", GEO_CLASS_INT64, 2, df, f, err);
    free(f);
    return rc;
}

static int measures_record(const geo_cmcf_result *r, geo_record *rec, uf_error *err) {
    size_t K = (size_t)r->n_iter, dc[2] = {K, 3};
    double *c = malloc(sizeof *c * 3 * (K ? K : 1));
    if (!c) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the measures");
    for (size_t k = 0; k < K; k++)
        for (int d = 0; d < 3; d++) c[d * K + k] = r->canonical_c_all[3 * k + d];
    int rc = geo_record_add_row(rec, "mean_curvature_iter", r->mean_curvature_iter, K, err);
    if (!rc) rc = geo_record_add_row(rec, "max_curvature_iter", r->max_curvature_iter, K, err);
    if (!rc) rc = geo_record_add_row(rec, "gauss_curvature_iter", r->gauss_curvature_iter, K, err);
    if (!rc) rc = geo_record_add(rec, "canonical_c_all", GEO_CLASS_DOUBLE, 2, dc, c, err);
    if (!rc) rc = geo_record_add_row(rec, "canonical_area_all", r->canonical_area_all, K, err);
    if (!rc) rc = geo_record_add_row(rec, "flow_d_all", r->flow_d_all, K, err);
    if (!rc) rc = geo_record_add_double(rec, "V0_max", r->V0_max, err);
    free(c);
    return rc;
}

/* 'cholmod' → direct; 'cholmod-pcg' → CG; the reference's 'pardiso' | 'scipy' → whichever
 * measured faster for the mesh size (bench/cmcf_bench.c: equal up to ~20k vertices, CG
 * 1.5× faster at 130k; both within 1e-12 of each other); else an error */
static int parse_solver(const char *s, int nv, geo_cmcf_opts *o, uf_error *err) {
    if (!s || !strcmp(s, "pardiso") || !strcmp(s, "scipy")) o->solver = nv >= 20000 ? GEO_CMCF_PCG : GEO_CMCF_CHOLMOD;
    else if (!strcmp(s, "cholmod")) o->solver = GEO_CMCF_CHOLMOD;
    else if (!strcmp(s, "cholmod-pcg")) o->solver = GEO_CMCF_PCG;
    else return UF_ERR(err, UF_EINVAL, NULL, "unknown 'solver' '%s' (pardiso, scipy, cholmod, cholmod-pcg)", s);
    return 0;
}

int conformalized_mean_curvature_flow_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_cmcf_opts o = geo_cmcf_opts_default();
    long long max_iter = uf_param_int(sc, "max_iter");
    o.max_iter = max_iter > 100000 ? 100000 : (int)max_iter;
    o.delta = uf_param_number(sc, "delta");
    o.rescale_output = uf_param_bool(sc, "rescale_output");
    o.conformalize = uf_param_bool(sc, "conformalize");
    o.robust_L = uf_param_bool(sc, "robust_L");
    o.mollify_factor = uf_param_number(sc, "mollify_factor");
    uf_param_unused(sc, "min_diff", "1e-13"); /* documented, never read by the reference */
    o.progress = uf_progress_hook, o.cancelled = uf_cancelled_hook, o.user = sc;
    uf_progress_iterations(sc, o.max_iter, uf_param_bool(sc, "conformalize") ? "cMCF" : "MCF"); /* the kernel reports k / max_iter */
    const char *solver = uf_param_string(sc, "solver");
    geo_mesh m;
    geo_mesh_init(&m);
    geo_cmcf_result r;
    memset(&r, 0, sizeof r);
    geo_record *it = geo_record_new(), *ms = geo_record_new();
    int rc = it && ms ? uf_read_mesh_input(sc, "mesh", &m, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) rc = parse_solver(solver, m.nv, &o, err);
    /* ---- compute ---- */
    if (!rc) rc = geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, err);
    if (rc) uf_error_context(err, "while running the flow");
    /* ---- outputs ---- */
    if (!rc) rc = iterations_record(&r, &m, it, err);
    if (!rc) rc = measures_record(&r, ms, err);
    if (!rc) rc = uf_write_record_output(sc, "iterations", it, err);
    if (!rc) rc = uf_write_record_output(sc, "measures", ms, err);
    if (!rc) {
        char what[160];
        snprintf(what, sizeof what, "%s: %s (simplicial LDLt, %s ordering%s)", solver ? solver : "pardiso",
                 o.solver == GEO_CMCF_PCG ? "cholmod-pcg" : "cholmod",
                 geo_ordering_name(o.ordering), o.solver == GEO_CMCF_PCG ? ", factor-preconditioned CG" : ", refactorised every step");
        uf_metric_string(sc, "solver", what);
        uf_metric_number(sc, "iterations", r.n_iter);
        uf_metric_number(sc, "lu_fallback_steps", r.lu_steps);
        uf_metric_number(sc, "factorisations", r.refactorisations);
        uf_metric_number(sc, "cg_iterations", r.cg_iterations);
        uf_metric_bool(sc, "stopped_on_nan", r.stopped_on_nan);
        double k = r.n_iter > 0 ? r.n_iter : 1;
        uf_metric_number(sc, "cpu_seconds_per_iteration", (r.t_assembly + r.t_factor + r.t_solve + r.t_measures) / k);
        if (r.lu_steps)
            uf_warn(sc, "%d step(s) were not positive definite for CHOLMOD and were solved by UMFPACK LU; "
                    "check the mesh for degenerate faces or set 'robust_L: true'", r.lu_steps);
        if (r.stopped_on_nan)
            uf_warn(sc, "the flow gave non-finite positions at step %d and stopped there (as the reference does "
                    "on NaN); the steps before it are the result (a smaller 'delta' may go further)", r.n_iter + 1);
    }
    geo_record_free(it);
    geo_record_free(ms);
    geo_cmcf_result_free(&r);
    geo_mesh_free(&m);
    return rc;
}
