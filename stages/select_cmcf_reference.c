/* stages/select_cmcf_reference.c: the seed's glue after the cMCF change points — pick the
 * reference iteration, build cMCF_mesh_S, save the measures with ind/inds, draw the figure.
 *
 * As the notebook: ind = inds[0], or 0 when there is none (the `ind` parameter overrides
 * it); cMCF_mesh_S is the input surface (same faces, same vertex colours) with vertices
 * Usteps[..., ind] — the mesh after ind flow steps, one step before the mesh whose
 * curvature is gauss_curvature_iter[ind] (the seed's off-by-one, kept as is so that the
 * reference shape is the seed's; docs/COMPATIBILITY.md).  Its Euler number (trimesh's
 * euler_number: referenced vertices - unique edges + faces, on the mesh as it is) is a
 * metric: the seed shrinkwraps when it is not 2.
 * The figure: ⟨|K|⟩ against 1..K with dashed lines at every index in inds, x limits
 * [0, K], 'Iteration Number' / 'Abs. Gaussian Curvature' (the seed's plot).
 *
 * Outputs: `mesh` (cMCF_mesh_S.obj), `measures` (MCF_convergence_measures_<name>.mat:
 * every input measure, then ind 1×1 int64 and inds 1×n int64), `plot` (SVG).
 */
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/plot/curve_plot.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/stages.h"

static const geo_field *field(const geo_record *r, const char *name, geo_class cls, uf_error *err) {
    const geo_field *f = r ? geo_record_get(r, name) : NULL;
    if (!f || f->cls != cls)
        UF_ERR(err, UF_EINVAL, NULL, "the input record lacks field '%s' of the expected class", name);
    return f && f->cls == cls ? f : NULL;
}

static size_t count(const geo_field *f) {
    size_t c = 1;
    for (int k = 0; k < f->rank; k++) c *= f->dims[k];
    return c;
}

static int draw(uf_stage_ctx *sc, const geo_field *g, const geo_field *fi, uf_error *err) {
    size_t K = count(g), ni = count(fi);
    double *x = malloc(sizeof *x * (K + 1)), *marks = malloc(sizeof *marks * (ni + 1));
    if (!x || !marks) {
        free(x), free(marks);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the plot");
    }
    for (size_t k = 0; k < K; k++) x[k] = (double)(k + 1);
    for (size_t k = 0; k < ni; k++) marks[k] = (double)((const int64_t *)fi->data)[k];
    geo_curve_plot p = {x, g->data, (int)K, marks, (int)ni, 0, (double)K,
                        "Iteration Number", "Abs. Gaussian Curvature", 360, 360};
    int rc = geo_curve_plot_svg(uf_output_path(sc, "plot"), &p, err);
    free(x), free(marks);
    return rc;
}

int select_cmcf_reference_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    int has_ind = !uf_param_is_null(sc, "ind");
    long long want = has_ind ? uf_param_int(sc, "ind") : 0;
    geo_mesh m;
    geo_mesh_init(&m);
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    geo_record *it = rc ? NULL : uf_read_record_input(sc, "iterations", err);
    geo_record *ms = it ? uf_read_record_input(sc, "measures", err) : NULL;
    geo_record *in = ms ? uf_read_record_input(sc, "inds", err) : NULL;
    if (!rc && !in) rc = err->code ? err->code : UF_EINVAL;
    const geo_field *v = rc ? NULL : field(it, "v", GEO_CLASS_DOUBLE, err);
    const geo_field *fi = v ? field(in, "inds", GEO_CLASS_INT64, err) : NULL;
    const geo_field *g = fi ? field(ms, "gauss_curvature_iter", GEO_CLASS_DOUBLE, err) : NULL;
    if (!rc && !g) rc = err->code;
    /* ---- compute ---- */
    size_t ni = rc ? 0 : count(fi), steps = 0;
    if (!rc && (v->rank != 3 || v->dims[0] != (size_t)m.nv || v->dims[1] != 3))
        rc = UF_ERR(err, UF_EINVAL, NULL, "the iterations are not %d x 3 x K for this mesh", m.nv);
    if (!rc) steps = v->dims[2];
    long long ind = has_ind ? want : ni ? ((const int64_t *)fi->data)[0] : 0;
    if (!rc && (ind < 0 || (size_t)ind >= steps))
        rc = UF_ERR(err, UF_EINVAL, NULL, "'ind' %lld is outside the %zu iterations", ind, steps);
    if (!rc) {
        const double *X = (const double *)v->data + (size_t)3 * m.nv * (size_t)ind;
        for (int i = 0; i < m.nv; i++)
            for (int d = 0; d < 3; d++) m.V[3 * i + d] = X[(size_t)d * m.nv + i];
    }
    long long chi = 0;
    if (!rc) rc = geo_euler_number(m.F, m.nf, m.nv, &chi, err);
    /* ---- outputs ---- */
    /* the plot first: g points into ms, whose fields move when ind and inds are added */
    size_t dims[2] = {1, ni};
    if (!rc) rc = draw(sc, g, fi, err);
    if (!rc) rc = geo_record_add_int64(ms, "ind", ind, err);
    if (!rc) rc = geo_record_add(ms, "inds", GEO_CLASS_INT64, 2, dims, fi->data, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc) rc = uf_write_record_output(sc, "measures", ms, err);
    if (!rc) {
        uf_metric_number(sc, "ind", (double)ind);
        uf_metric_number(sc, "n_candidates", (double)ni);
        uf_metric_number(sc, "euler_number", (double)chi);
        uf_metric_bool(sc, "genus0", chi == 2);
    }
    geo_record_free(it), geo_record_free(ms), geo_record_free(in);
    geo_mesh_free(&m);
    return rc;
}
