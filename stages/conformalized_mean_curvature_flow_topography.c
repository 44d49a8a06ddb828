/* stages/conformalized_mean_curvature_flow_topography.c: stage — the topographic cMCF (Step 7).
 *
 * u-Unwrap3D: meshtools.conformalized_mean_curvature_flow_topography(mesh, max_iter, delta,
 * min_diff, conformalize, robust_L, mollify_factor) → (Usteps, F, metrics dict); the kernel is
 * stages/core/topography/topo_cmcf.h (the block solve there; docs/COMPATIBILITY.md).
 * Outputs: `iterations` ('v', 'f' as the tutorial saves them), `measures` (the metrics dict in
 * its order; canonical_c_all empty, V0_max 1), `mesh` (the last iterate with the input's
 * colours and scalars, the tutorial's flattened_mesh).  Metrics: iterations, loop_vertices,
 * stopped_on_nan, flat_level (mean d of the last iterate), flat_d_std, seconds_per_iteration.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/topo_cmcf.h"
#include "stages/glue/artifact.h"
#include "stages/stages.h"

static int iterations_record(const geo_topo_cmcf_result *r, const geo_mesh *m, uf_error *err, geo_record *rec) {
    const size_t dv[3] = {(size_t)m->nv, 3, (size_t)r->n_iter + 1}, df[2] = {(size_t)m->nf, 3};
    int64_t *f = malloc(sizeof *f * 3 * (size_t)(m->nf ? m->nf : 1));
    if (!f) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    for (int i = 0; i < m->nf; i++)
        for (int k = 0; k < 3; k++) f[(size_t)k * m->nf + i] = m->F[3 * i + k];
    int rc = geo_record_add(rec, "v", GEO_CLASS_DOUBLE, 3, dv, r->Usteps, err);
    if (!rc) rc = geo_record_add(rec, "f", GEO_CLASS_INT64, 2, df, f, err);
    free(f);
    return rc;
}

static int measures_record(const geo_topo_cmcf_result *r, uf_error *err, geo_record *rec) {
    const size_t K = (size_t)r->n_iter, dc[2] = {0, 0};
    int rc = geo_record_add_row(rec, "mean_curvature_iter", r->mean_curvature_iter, K, err);
    if (!rc) rc = geo_record_add_row(rec, "max_curvature_iter", r->max_curvature_iter, K, err);
    if (!rc) rc = geo_record_add_row(rec, "gauss_curvature_iter", r->gauss_curvature_iter, K, err);
    if (!rc) rc = geo_record_add(rec, "canonical_c_all", GEO_CLASS_DOUBLE, 2, dc, NULL, err);
    if (!rc) rc = geo_record_add_row(rec, "canonical_area_all", r->canonical_area_all, K, err);
    if (!rc) rc = geo_record_add_row(rec, "flow_d_all", r->flow_d_all, K, err);
    if (!rc) rc = geo_record_add_double(rec, "V0_max", 1.0, err);
    return rc;
}

static int write_record(uf_stage_ctx *sc, const char *port, const geo_topo_cmcf_result *r, const geo_mesh *m,
                        int (*fill)(const geo_topo_cmcf_result *, const geo_mesh *, uf_error *, geo_record *),
                        uf_error *err) {
    geo_record *rec = geo_record_new();
    if (!rec) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the '%s' record", port);
    int rc = fill(r, m, err, rec);
    if (!rc) rc = uf_write_record_output(sc, port, rec, err);
    geo_record_free(rec);
    return rc;
}

static int fill_measures(const geo_topo_cmcf_result *r, const geo_mesh *m, uf_error *err, geo_record *rec) {
    (void)m;
    return measures_record(r, err, rec);
}

int conformalized_mean_curvature_flow_topography_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_topo_cmcf_opts o;
    o = geo_topo_cmcf_opts_default();
    o.max_iter = (int)uf_param_int(sc, "max_iter");
    o.delta = uf_param_number(sc, "delta");
    o.conformalize = uf_param_bool(sc, "conformalize");
    o.robust_L = uf_param_bool(sc, "robust_L");
    o.mollify_factor = uf_param_number(sc, "mollify_factor");
    o.measures = uf_param_bool(sc, "measures");
    o.progress = uf_progress_hook, o.cancelled = uf_cancelled_hook, o.user = sc;
    uf_progress_iterations(sc, o.max_iter, "topographic-cMCF"); /* the kernel reports (k + 1) / max_iter */
    geo_mesh m;
    geo_mesh_init(&m);
    geo_topo_cmcf_result r = {0};
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);

    /* ---- compute ---- */
    if (!rc) rc = geo_topo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, err);

    /* ---- outputs ---- */
    if (!rc) rc = write_record(sc, "iterations", &r, &m, iterations_record, err);
    if (!rc) rc = write_record(sc, "measures", &r, &m, fill_measures, err);
    if (!rc) {
        const size_t nv = (size_t)m.nv, last = 3 * nv * (size_t)r.n_iter;
        double s = 0, s2 = 0;
        for (size_t i = 0; i < nv; i++)
            for (int c = 0; c < 3; c++) m.V[3 * i + c] = r.Usteps[last + nv * c + i];
        for (size_t i = 0; i < nv; i++) s += m.V[3 * i], s2 += m.V[3 * i] * m.V[3 * i];
        s /= (double)nv;
        rc = uf_write_mesh_output(sc, "mesh", &m, err);
        uf_metric_number(sc, "iterations", r.n_iter);
        uf_metric_number(sc, "loop_vertices", r.n_loop);
        uf_metric_bool(sc, "stopped_on_nan", r.stopped_on_nan);
        uf_metric_number(sc, "flat_level", s);
        uf_metric_number(sc, "flat_d_std", sqrt(fmax(0, s2 / (double)nv - s * s)));
        if (r.n_iter) uf_metric_number(sc, "seconds_per_iteration", r.t_steps / r.n_iter);
        if (r.stopped_on_nan)
            uf_warn(sc, "the flow gave non-finite positions at step %d and stopped there; the last finite step "
                    "is the result (a smaller 'delta' may go further)", r.n_iter + 1);
    }
    geo_topo_cmcf_result_free(&r);
    geo_mesh_free(&m);
    return rc;
}
