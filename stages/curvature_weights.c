/* stages/curvature_weights.c: stage — the seed's Step 4 weights for the sphere rotation.
 *
 *     binary_H_Sref = H_Sref > curvature_cutoff_voxels
 *     binary_H_S    = H_S > curvature_cutoff_voxels
 *     weights       = 0.5*binary_H_Sref + 0.5*binary_H_S        (values 0, 0.5, 1)
 *     weights_proj  = weights                                   (the signed orientation weights)
 *
 * H_Sref and H_S are two vertex scalars of the input mesh (S_ref with its own curvature from
 * compute_mean_curvature and the curvature of S transferred onto it); NaN counts as below
 * the threshold, as numpy's comparison does.  When no vertex passes the threshold the
 * reference's rotation fails on a NaN covariance; here this stage stops with an error that
 * names the threshold and the largest curvatures found.
 *
 * Output `weights`: a record with weights and weights_proj (1×n doubles, as savemat stores
 * the seed's arrays).  Metrics: protrusion_vertices_Sref, protrusion_vertices_S, weighted_vertices.
 */
#include <math.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/stages.h"

static const double *scalar_or_error(const geo_mesh *m, const char *name, const char *param, uf_error *err) {
    const double *h = geo_mesh_scalar(m, name);
    if (!h) {
        UF_ERR(err, UF_EINVAL, NULL, "the input mesh has no vertex scalar '%.64s' (parameter '%s')", name, param);
        if (m->n_scalars) uf_error_hint(err, "its vertex scalars start with '%.64s'", m->scalar_names[0]);
    }
    return h;
}

static double nanmax(const double *x, int n) {
    double m = NAN;
    for (int i = 0; i < n; i++)
        if (!isnan(x[i]) && (isnan(m) || x[i] > m)) m = x[i];
    return m;
}

int curvature_weights_run(uf_stage_ctx *sc, uf_error *err) {
    const double c = uf_param_number(sc, "curvature_cutoff_voxels");
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (rc) return rc;
    const double *hr = scalar_or_error(&m, uf_param_string(sc, "H_Sref"), "H_Sref", err);
    const double *hs = hr ? scalar_or_error(&m, uf_param_string(sc, "H_S"), "H_S", err) : NULL;
    double *w = hs ? malloc(sizeof *w * (size_t)(m.nv ? m.nv : 1)) : NULL;
    if (!hs) rc = err->code;
    else if (!w) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d weights", m.nv);
    int nr = 0, ns = 0, nw = 0;
    for (int i = 0; !rc && i < m.nv; i++) {
        int a = hr[i] > c, b = hs[i] > c;
        w[i] = 0.5 * a + 0.5 * b;
        nr += a, ns += b, nw += a || b;
    }
    if (!rc && nw == 0)
        rc = UF_ERR(err, UF_EINVAL, NULL,
                    "no vertex has a curvature above curvature_cutoff_voxels '%g' (largest H_Sref %g, largest H_S %g): "
                    "there is no protrusion to orient the sphere by; lower the threshold",
                    c, nanmax(hr, m.nv), nanmax(hs, m.nv));
    geo_record *r = rc ? NULL : geo_record_new();
    if (!rc && !r) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the weights record");
    if (!rc) rc = geo_record_add_row(r, "weights", w, (size_t)m.nv, err);
    if (!rc) rc = geo_record_add_row(r, "weights_proj", w, (size_t)m.nv, err);
    if (!rc) rc = uf_write_record_output(sc, "weights", r, err);
    if (!rc) {
        uf_metric_number(sc, "protrusion_vertices_Sref", nr);
        uf_metric_number(sc, "protrusion_vertices_S", ns);
        uf_metric_number(sc, "weighted_vertices", nw);
    }
    geo_record_free(r);
    free(w);
    geo_mesh_free(&m);
    return rc;
}
