/* stages/glue/distortion_flow.c: parameters and outputs shared by the sphere
 * relaxation stages (see distortion_flow.h). */
#include "stages/glue/distortion_flow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/params.h"
#include "stages/core/plot/curve_plot.h"

int uf_distortion_flow_params(uf_stage_ctx *sc, geo_adf_opts *o, uf_error *err) {
    (void)err; /* every value is already checked by the schema */
    *o = geo_adf_opts_default();
    /* the schemas bound both, max_iter to 1e6 and smooth_iters to 1e4: the clamps never act */
    o->max_iter = uf_param_count(sc, "max_iter", 1000000);
    o->smooth_iters = uf_param_count(sc, "smooth_iters", 1000000);
    o->delta = uf_param_number(sc, "delta");
    o->stepsize = uf_param_number(sc, "stepsize");
    o->stepsize_N = uf_param_number(sc, "stepsize_N");
    o->scale = uf_param_number(sc, "scale");
    o->conformalize = uf_param_bool(sc, "conformalize");
    o->robust_L = uf_param_bool(sc, "robust_L");
    o->mollify_factor = uf_param_number(sc, "mollify_factor");
    o->run_to_max_iter = uf_param_bool(sc, "run_to_max_iter");
    o->lloyd_relax = uf_param_bool(sc, "lloyd_relax_bool");
    o->lloyd_every_iter = uf_param_count(sc, "lloyd_every_iter", 1000000);
    o->lloyd_relax_iters = uf_param_count(sc, "lloyd_relax_iters", 1000000);
    o->lloyd_omega = uf_param_number(sc, "lloyd_omega");
    o->progress = uf_progress_hook, o->cancelled = uf_cancelled_hook, o->user = sc;
    uf_progress_iterations(sc, o->max_iter, "relax"); /* the kernel reports (k + 1) / max_iter */
    /* flip_delaunay, eps, debugviz: accepted, no effect (as in the reference) */
    (void)uf_param_bool(sc, "flip_delaunay"), (void)uf_param_number(sc, "eps"), (void)uf_param_bool(sc, "debugviz");
    return 0;
}

static const char *stop_name(geo_adf_stop s) {
    switch (s) {
    case GEO_ADF_STOP_RISE: return "first_rise";
    case GEO_ADF_STOP_MAX_ITER: return "max_iter";
    case GEO_ADF_STOP_NONFINITE: return "nonfinite";
    default: return "singular_solve";
    }
}

static int draw(uf_stage_ctx *sc, const geo_adf_result *r, uf_error *err) {
    int n = r->n_curve;
    double *x = malloc(sizeof *x * (size_t)(n + 1)), *y = malloc(sizeof *y * (size_t)(n + 1));
    if (!x || !y) {
        free(x), free(y);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the plot");
    }
    for (int k = 0; k < n; k++) x[k] = k, y[k] = log(r->curve[k]);
    double mark = r->pick >= 0 ? r->pick : n - 1;
    geo_curve_plot p = {x, y, n, &mark, n > 0, 0, (double)n, "Iteration Number", "Area distortion", 360, 360};
    int rc = geo_curve_plot_svg(uf_output_path(sc, "plot"), &p, err);
    free(x), free(y);
    return rc;
}

static int record(uf_stage_ctx *sc, const geo_adf_result *r, uf_error *err) {
    geo_record *rec = geo_record_new();
    if (!rec) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the record");
    int rc = geo_record_add_row(rec, "area_distortion_iter_curve", r->curve, (size_t)r->n_curve, err);
    if (!rc) rc = geo_record_add_int64(rec, "min_area_distort", r->pick, err);
    if (!rc) rc = geo_record_add_row(rec, "area_distortion_at_min", r->d_pick, (size_t)r->nf, err);
    if (!rc) rc = geo_record_add_string(rec, "stop_reason", stop_name(r->stop), err);
    if (!rc) rc = geo_record_add_int64(rec, "first_nonfinite_iteration", r->first_nonfinite, err);
    if (!rc) rc = uf_write_record_output(sc, "record", rec, err);
    geo_record_free(rec);
    return rc;
}

int uf_distortion_flow_outputs(uf_stage_ctx *sc, const geo_mesh *start, const geo_adf_result *r,
                               const geo_adf_opts *o, uf_error *err) {
    /* broken at the first update: the "result" would be the input sphere, unchanged (issue 16) */
    if ((r->stop == GEO_ADF_STOP_NONFINITE || r->stop == GEO_ADF_STOP_SOLVE) && r->n_curve <= 1)
        return UF_ERR(err, UF_ENUMERIC, NULL,
                      "the flow broke down at its first update (%s), so it would return the input sphere "
                      "unchanged: 'stepsize' (%g) is too large or 'delta' (%g) too small; try a smaller "
                      "'stepsize' or a larger 'delta'",
                      r->stop == GEO_ADF_STOP_SOLVE ? "a singular system" : "non-finite distortion or positions",
                      o->stepsize, o->delta);
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = geo_mesh_copy(&m, start, err);
    if (!rc) memcpy(m.V, r->V_pick, sizeof(double) * 3 * (size_t)m.nv);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    geo_mesh_free(&m);
    if (!rc) rc = record(sc, r, err);
    if (!rc) rc = draw(sc, r, err);
    if (rc) return rc;
    int at = r->pick >= 0 ? r->pick : r->n_curve - 1;
    uf_metric_number(sc, "min_area_distort", r->pick);
    uf_metric_number(sc, "distortion_at_min", at >= 0 ? r->curve[at] : NAN);
    uf_metric_number(sc, "distortion_first", r->n_curve ? r->curve[0] : NAN);
    uf_metric_number(sc, "iterations", r->n_updates);
    uf_metric_bool(sc, "found_minimum", r->pick >= 0);
    uf_metric_string(sc, "stop_reason", stop_name(r->stop));
    uf_metric_number(sc, "lu_solves", r->lu_solves);
    double t = 0;
    for (int k = 0; k < r->n_updates; k++) t += r->iter_seconds[k];
    uf_metric_number(sc, "seconds_per_iteration", r->n_updates ? t / r->n_updates : 0);
    if (r->stop == GEO_ADF_STOP_NONFINITE || r->stop == GEO_ADF_STOP_SOLVE)
        uf_warn(sc, "the flow broke down at iteration %d (%s; the reference would carry NaN on to max_iter) and stopped "
                "there; try a larger 'delta' or a smaller 'stepsize'", r->first_nonfinite,
                r->stop == GEO_ADF_STOP_SOLVE ? "singular system" : "non-finite distortion or positions");
    if (r->pick < 0)
        uf_warn(sc, "the mean area distortion never rose within %d iterations (the seed's pick would fail); the last "
                "measured iterate %d is used: raise 'max_iter' (now %d) or 'stepsize' (now %g)", r->n_curve,
                r->n_curve - 1, o->max_iter, o->stepsize);
    if (r->lu_solves)
        uf_warn(sc, "%d system(s) were not positive definite for CHOLMOD and were solved by UMFPACK LU", r->lu_solves);
    return 0;
}
