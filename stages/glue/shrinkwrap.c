/* stages/glue/shrinkwrap.c: parameters, iterations record and metrics shared by the
 * shrinkwrap stages (see shrinkwrap.h). */
#include "stages/glue/shrinkwrap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/params.h"

/* the schemas bound these counts (pads 1000, radii 64, iterations 1e5); clamped as well, so
 * that any value fits an int */
enum { MAX_COUNT = 100000000 };

int uf_shrinkwrap_params(uf_stage_ctx *sc, int attract, geo_shrinkwrap_opts *o, uf_error *err) {
    *o = geo_shrinkwrap_opts_default();
    o->use_GVF = uf_param_bool(sc, "use_GVF");
    o->GVF_mu = uf_param_number(sc, "GVF_mu");
    o->GVF_iterations = uf_param_count(sc, "GVF_iterations", MAX_COUNT);
    o->voxelize_padsize = uf_param_count(sc, "voxelize_padsize", MAX_COUNT);
    o->voxelize_dilate_ksize = uf_param_count(sc, "voxelize_dilate_ksize", MAX_COUNT);
    o->voxelize_erode_ksize =
        uf_param_is_null(sc, "voxelize_erode_ksize") ? -1 : uf_param_count(sc, "voxelize_erode_ksize", MAX_COUNT);
    o->extra_pad = uf_param_count(sc, "extra_pad", MAX_COUNT);
    if (!attract) {
        o->genus0_alpha_frac = uf_param_number(sc, "genus0_alpha_frac");
        o->genus0_alpha_auto = uf_param_bool(sc, "genus0_alpha_auto");
        o->genus0_offset = uf_param_number(sc, "genus0_offset");
        o->genus0_tol = uf_param_number(sc, "genus0_tol");
    } else { /* attract_surface_mesh makes no alpha wrap: the reference never reads these */
        uf_param_unused(sc, "genus0_alpha_frac", "0.1"), uf_param_unused(sc, "genus0_alpha_auto", "false");
        uf_param_unused(sc, "genus0_offset", "0.1"), uf_param_unused(sc, "genus0_tol", "0.1");
    }
    o->make_manifold = uf_param_bool(sc, "make_manifold"); /* of the input (basic) / the reference (attract) */
    o->watertight_fraction = uf_param_number(sc, "watertight_fraction");
    /* never read by the reference; noprogress_prop_mesh only hides its progress bar */
    uf_param_unused(sc, "tightest_genus0_initial", "true"), uf_param_unused(sc, "noprogress_prop_mesh", "true");
    o->total_shrinkwrap_iters = uf_param_count(sc, "total_shrinkwrap_iters", MAX_COUNT);
    o->decay_rate = uf_param_number(sc, "decay_rate");
    o->remesh_iters = uf_param_count(sc, "remesh_iters", MAX_COUNT);
    o->conformalize = uf_param_bool(sc, "conformalize");
    o->min_size = (int)uf_param_number(sc, "min_size"); /* the schemas bound it to [0, 1e8]; the seed passes 40e3 */
    o->upsample = uf_param_number(sc, "upsample");
    o->min_lr = uf_param_number(sc, "min_lr");
    o->deltaL = uf_param_number(sc, "deltaL");
    o->alpha = uf_param_number(sc, "alpha");
    o->beta = uf_param_number(sc, "beta");
    o->curvature_weighting = uf_param_bool(sc, "curvature_weighting");
    o->keep_all_meshes = uf_param_bool(sc, "keep_all_meshes");
    /* solver: every choice is the same SPD system, solved by CHOLMOD; debugviz: plots only */
    (void)uf_param_string(sc, "solver"), (void)uf_param_bool(sc, "debugviz");
    o->progress = uf_progress_hook, o->cancelled = uf_cancelled_hook, o->user = sc;
    /* remesh_iters ≥ 1: the schema and the kernel check it */
    if (o->total_shrinkwrap_iters < o->remesh_iters)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "total_shrinkwrap_iters (%d) is smaller than remesh_iters (%d): no epoch would run; raise "
                      "total_shrinkwrap_iters",
                      o->total_shrinkwrap_iters, o->remesh_iters);
    return 0;
}

/* ---- the iterations record ---- */

static const geo_field *get(const geo_record *r, const char *name, geo_class cls, size_t want, uf_error *err) {
    const geo_field *f = geo_record_get(r, name);
    size_t c = 0;
    if (!f || f->cls != cls || geo_field_count(f, &c, err) != 0 || (want != (size_t)-1 && c != want)) {
        UF_ERR(err, UF_EINVAL, NULL, "the iterations record lacks field '%s' of the expected class and size "
                                     "(is it the 'iterations' output of a shrinkwrap stage?)", name);
        return NULL;
    }
    return f;
}

int uf_sw_iters_view(const geo_record *r, uf_sw_iters *it, uf_error *err) {
    memset(it, 0, sizeof *it);
    const geo_field *ch = get(r, "chamfer", GEO_CLASS_DOUBLE, (size_t)-1, err);
    if (!ch) return err->code;
    geo_field_count(ch, &it->n, err);
    const geo_field *eu = get(r, "euler_number", GEO_CLASS_INT64, it->n, err);
    const geo_field *lr = eu ? get(r, "lr", GEO_CLASS_DOUBLE, it->n, err) : NULL;
    const geo_field *ro = lr ? get(r, "round", GEO_CLASS_INT64, it->n, err) : NULL;
    const geo_field *nv = ro ? get(r, "nv", GEO_CLASS_INT64, it->n, err) : NULL;
    const geo_field *nf = nv ? get(r, "nf", GEO_CLASS_INT64, it->n, err) : NULL;
    const geo_field *sk = nf ? get(r, "skipped", GEO_CLASS_LOGICAL, 1, err) : NULL;
    if (!sk) return err->code;
    it->chamfer = ch->data, it->euler = eu->data, it->lr = lr->data, it->round = ro->data;
    it->nv = nv->data, it->nf = nf->data, it->skipped = *(const uint8_t *)sk->data != 0;
    for (size_t k = 0; k < it->n; k++) {
        if (it->nv[k] < 0 || it->nf[k] < 0 || it->nv[k] > GEO_MESH_MAX_ELEMS || it->nf[k] > GEO_MESH_MAX_ELEMS)
            return UF_ERR(err, UF_EINVAL, NULL, "the iterations record has a bad mesh size at entry %zu", k);
        it->sum_nv += (size_t)it->nv[k], it->sum_nf += (size_t)it->nf[k];
    }
    const geo_field *V = get(r, "V", GEO_CLASS_DOUBLE, 3 * it->sum_nv, err);
    const geo_field *F = V ? get(r, "F", GEO_CLASS_INT32, 3 * it->sum_nf, err) : NULL;
    if (!F) return err->code;
    it->V = V->data, it->F = F->data;
    return 0;
}

int uf_sw_iters_mesh(const uf_sw_iters *it, size_t k, geo_mesh *out, uf_error *err) {
    if (k >= it->n || it->nv[k] == 0)
        return UF_ERR(err, UF_EINVAL, NULL, "iterate %zu of the shrinkwrap was not kept (keep_all_meshes: true keeps "
                                            "every iterate)", k);
    size_t v0 = 0, f0 = 0;
    for (size_t j = 0; j < k; j++) v0 += (size_t)it->nv[j], f0 += (size_t)it->nf[j];
    int nv = (int)it->nv[k], nf = (int)it->nf[k];
    int rc = geo_mesh_alloc(out, nv, nf, err);
    if (rc) return rc;
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) out->V[3 * i + d] = it->V[v0 + i + it->sum_nv * d];
    for (int i = 0; i < nf; i++)
        for (int d = 0; d < 3; d++) {
            int32_t x = it->F[f0 + i + it->sum_nf * d];
            if (x < 0 || x >= nv) {
                geo_mesh_free(out);
                return UF_ERR(err, UF_EINVAL, NULL, "the iterations record has a face index out of range at entry %zu", k);
            }
            out->F[3 * i + d] = x;
        }
    return 0;
}

/* One entry to append: a mesh (may be empty), its statistics. */
typedef struct entry {
    const double *V;     /* row-major nv×3, or column-major inside a history (cm = 1) */
    const int32_t *F;
    size_t nv, nf, stride_v, stride_f; /* column strides when cm */
    int cm;
    double chamfer, lr;
    int64_t euler, round;
} entry;

static int build(const entry *e, size_t n, int skipped, geo_record **out, uf_error *err) {
    size_t snv = 0, snf = 0;
    for (size_t k = 0; k < n; k++) snv += e[k].nv, snf += e[k].nf;
    double *ch = malloc(sizeof *ch * (n + 1)), *lr = malloc(sizeof *lr * (n + 1));
    int64_t *eu = malloc(sizeof *eu * (n + 1)), *ro = malloc(sizeof *ro * (n + 1));
    int64_t *nv = malloc(sizeof *nv * (n + 1)), *nf = malloc(sizeof *nf * (n + 1));
    double *V = malloc(sizeof *V * (3 * snv + 1));
    int32_t *F = malloc(sizeof *F * (3 * snf + 1));
    geo_record *r = geo_record_new();
    int rc = 0;
    if (!ch || !lr || !eu || !ro || !nv || !nf || !V || !F || !r) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    size_t v0 = 0, f0 = 0;
    for (size_t k = 0; !rc && k < n; k++) {
        ch[k] = e[k].chamfer, lr[k] = e[k].lr, eu[k] = e[k].euler, ro[k] = e[k].round;
        nv[k] = (int64_t)e[k].nv, nf[k] = (int64_t)e[k].nf;
        for (size_t i = 0; i < e[k].nv; i++)
            for (int d = 0; d < 3; d++)
                V[v0 + i + snv * d] = e[k].cm ? e[k].V[i + e[k].stride_v * d] : e[k].V[3 * i + d];
        for (size_t i = 0; i < e[k].nf; i++)
            for (int d = 0; d < 3; d++)
                F[f0 + i + snf * d] = e[k].cm ? e[k].F[i + e[k].stride_f * d] : e[k].F[3 * i + d];
        v0 += e[k].nv, f0 += e[k].nf;
    }
    size_t row[2] = {1, n}, dv[2] = {snv, 3}, df[2] = {snf, 3};
    if (!rc) rc = geo_record_add(r, "chamfer", GEO_CLASS_DOUBLE, 2, row, ch, err);
    if (!rc) rc = geo_record_add(r, "euler_number", GEO_CLASS_INT64, 2, row, eu, err);
    if (!rc) rc = geo_record_add(r, "lr", GEO_CLASS_DOUBLE, 2, row, lr, err);
    if (!rc) rc = geo_record_add(r, "round", GEO_CLASS_INT64, 2, row, ro, err);
    if (!rc) rc = geo_record_add(r, "nv", GEO_CLASS_INT64, 2, row, nv, err);
    if (!rc) rc = geo_record_add(r, "nf", GEO_CLASS_INT64, 2, row, nf, err);
    if (!rc) rc = geo_record_add(r, "V", GEO_CLASS_DOUBLE, 2, dv, V, err);
    if (!rc) rc = geo_record_add(r, "F", GEO_CLASS_INT32, 2, df, F, err);
    if (!rc) rc = geo_record_add_logical(r, "skipped", skipped, err);
    free(ch), free(lr), free(eu), free(ro), free(nv), free(nf), free(V), free(F);
    if (rc) {
        geo_record_free(r);
        r = NULL;
    }
    *out = r;
    return rc;
}

static void history_entries(const uf_sw_iters *h, entry *e) {
    size_t v0 = 0, f0 = 0;
    for (size_t k = 0; k < h->n; k++) {
        e[k] = (entry){h->V + v0, h->F + f0, (size_t)h->nv[k], (size_t)h->nf[k], h->sum_nv, h->sum_nf, 1,
                       h->chamfer[k], h->lr[k], h->euler[k], h->round[k]};
        v0 += (size_t)h->nv[k], f0 += (size_t)h->nf[k];
    }
}

int uf_sw_record_from_result(const geo_shrinkwrap_result *r, int round, const uf_sw_iters *history,
                             geo_record **out, uf_error *err) {
    size_t nh = history ? history->n : 0, n = nh + (size_t)r->n;
    entry *e = calloc(n + 1, sizeof *e);
    if (!e) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (history) history_entries(history, e);
    for (int k = 0; k < r->n; k++)
        e[nh + k] = (entry){r->iter[k].V, r->iter[k].F, (size_t)r->iter[k].nv, (size_t)r->iter[k].nf, 0, 0, 0,
                            r->chamfer[k], r->lr[k], r->euler[k], round};
    int rc = build(e, n, 0, out, err);
    free(e);
    if (!rc) {
        rc = geo_record_add_double(*out, "alpha_lo", r->alpha_lo, err);
        if (!rc) rc = geo_record_add_double(*out, "alpha_hi", r->alpha_hi, err);
        if (!rc) rc = geo_record_add_double(*out, "alpha_used", r->alpha_used, err);
        if (!rc) rc = geo_record_add_int64(*out, "n_wraps", r->n_wraps, err);
        if (!rc) rc = geo_record_add_logical(*out, "genus0_reached", r->genus0_reached, err);
        if (rc) geo_record_free(*out), *out = NULL;
    }
    return rc;
}

int uf_sw_record_skipped(const geo_mesh *in, long long euler, geo_record **out, uf_error *err) {
    entry e = {in->V, in->F, (size_t)in->nv, (size_t)in->nf, 0, 0, 0, 0.0, 0.0, euler, 0};
    return build(&e, 1, 1, out, err);
}

/* ---- metrics ---- */

void uf_shrinkwrap_metrics(uf_stage_ctx *sc, const geo_shrinkwrap_result *r, int attract) {
    if (!attract) {
        uf_metric_number(sc, "alpha_lo", r->alpha_lo);
        uf_metric_number(sc, "alpha_hi", r->alpha_hi);
        uf_metric_number(sc, "alpha_used", r->alpha_used);
        uf_metric_number(sc, "n_wraps", r->n_wraps);
        uf_metric_bool(sc, "genus0_reached", r->genus0_reached);
        if (!r->genus0_reached)
            uf_warn(sc, "the alpha wrap at the upper bound of the search (alpha %g) is not genus 0: the shrinkwrap "
                        "starts from a mesh that is not genus 0 (raise genus0_alpha_frac, or set "
                        "genus0_alpha_auto: false with a larger alpha)", r->alpha_used);
    }
    uf_metric_bool(sc, "made_watertight", r->made_watertight);
    if (r->made_watertight) uf_metric_number(sc, "watertight_leaf_size", r->watertight_leaf);
    int best = 0, n_bad = 0;
    for (int k = 0; k < r->n; k++) {
        if (r->chamfer[k] < r->chamfer[best]) best = k;
        if (r->euler[k] != 2) n_bad++;
    }
    if (r->n > 0) {
        uf_metric_number(sc, "chamfer_first", r->chamfer[0]);
        uf_metric_number(sc, "chamfer_last", r->chamfer[r->n - 1]);
        uf_metric_number(sc, "chamfer_best", r->chamfer[best]);
        uf_metric_number(sc, "best_iterate", best);
        uf_metric_number(sc, "euler_number_last", (double)r->euler[r->n - 1]);
    }
    if (n_bad)
        uf_warn(sc, "%d of the %d iterates are not genus 0 (Euler number != 2); select_genus0_reference skips them",
                n_bad, r->n);
    uf_metric_number(sc, "n_vertices_last", r->last.nv);
    uf_metric_number(sc, "seconds_voxelize", r->t_voxelize);
    uf_metric_number(sc, "seconds_alpha_search", r->t_alpha);
    uf_metric_number(sc, "alpha_wraps_speculative", r->n_speculative); /* two threads: wraps made ahead, unused */
    uf_metric_number(sc, "seconds_field", r->t_field);
    uf_metric_number(sc, "seconds_active_contour", r->t_solve);
    uf_metric_number(sc, "seconds_remesh", r->t_remesh);
    uf_metric_number(sc, "seconds_chamfer", r->t_chamfer);
}
