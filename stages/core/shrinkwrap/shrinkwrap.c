/* stages/core/shrinkwrap/shrinkwrap.c: the drivers of shrinkwrap_genus0_basic and attract_surface_mesh
 * on top of the voxeliser, the alpha wrap, the attraction field,
 * the active contour, the remesh chain and the kd-tree chamfer.
 *
 * Coordinates: the binary is voxelised from the unpadded mesh and then padded by e_p =
 * extra_pad zeros on every side, so the mesh lives in "padded space" x + e_p while it is
 * wrapped, attracted and compared (the reference's chamfer values are padded-space
 * distances, which equal unpadded ones up to rounding).  Every mesh handed back is shifted by
 * −e_p again (the reference's round trip, last-ulp differences included), except
 * `watertight`, copied as given.
 *
 * Epoch loop (E = total_shrinkwrap_iters / remesh_iters, integer division):
 *     d_0 = chamfer(W_0, R), lr = 1
 *     for e = 0..E−1:  W ← remesh(W) and subdivide to ≥ min_size  (e > 0 only)
 *                      W ← active_contour(W, field, remesh_iters steps of lr)
 *                      d_{e+1} = chamfer(W, R);  lr ← next_lr(lr, d_e, d_{e+1})
 * with R the reference vertices (the input's, or ref's for attract), W_0 the start mesh.
 */
#include "stages/core/shrinkwrap/shrinkwrap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/clock.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/shrinkwrap/active_contour.h"
#include "stages/core/shrinkwrap/alphawrap_genus0.h"
#include "stages/core/shrinkwrap/attract_field.h"
#include "stages/core/shrinkwrap/field_weight.h"
#include "stages/core/spatial/kdtree.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/core/remesh/upsample.h"
#include "stages/core/isosurface/voxelize.h"

geo_shrinkwrap_opts geo_shrinkwrap_opts_default(void) {
    const geo_attract_field_opts fo = geo_attract_field_opts_default();
    const geo_active_contour_opts ao = geo_active_contour_opts_default();
    geo_shrinkwrap_opts o;
    memset(&o, 0, sizeof o);
    o.use_GVF = fo.use_GVF;
    o.GVF_mu = fo.GVF_mu;
    o.GVF_iterations = fo.GVF_iterations;
    o.voxelize_padsize = 25;
    o.voxelize_dilate_ksize = 3;
    o.voxelize_erode_ksize = 3;
    o.extra_pad = 25;
    o.genus0_alpha_frac = 0.1;
    o.genus0_alpha_auto = 0;
    o.genus0_offset = 0.1;
    o.genus0_tol = 0.1;
    o.total_shrinkwrap_iters = 100;
    o.decay_rate = 1.0;
    o.remesh_iters = 10;
    o.conformalize = ao.conformalize;
    o.min_size = 80000;
    o.upsample = 1;
    o.min_lr = 0.24;
    o.deltaL = ao.deltaL;
    o.watertight_fraction = 0.1;
    o.alpha = 0.2; /* the shrinkwrap's own: the contour's default is 0.1 */
    o.beta = ao.beta;
    o.keep_all_meshes = 1;
    return o;
}

void geo_shrinkwrap_result_init(geo_shrinkwrap_result *r) {
    memset(r, 0, sizeof *r);
    geo_mesh_init(&r->last), geo_mesh_init(&r->watertight), geo_mesh_init(&r->genus0);
    r->best = -1;
}

void geo_shrinkwrap_result_free(geo_shrinkwrap_result *r) {
    if (!r) return;
    geo_mesh_free(&r->last), geo_mesh_free(&r->watertight), geo_mesh_free(&r->genus0);
    for (int k = 0; r->iter && k < r->n; k++) geo_mesh_free(&r->iter[k]);
    free(r->iter), free(r->chamfer), free(r->euler), free(r->lr);
    geo_shrinkwrap_result_init(r);
}

/* The learning-rate schedule: only a strictly worse chamfer changes lr (a NaN compares false: unchanged, as numpy);
 * the decayed value must stay above min_lr, else the cycle restarts at 1. */
double geo_shrinkwrap_next_lr(double lr, double d_prev, double d_new, double decay_rate, double min_lr) {
    if (!(d_new > d_prev)) return lr;
    return lr * decay_rate > min_lr ? lr * decay_rate : 1.0;
}

static int check_opts(const geo_shrinkwrap_opts *o, int basic, uf_error *err) {
    if (o->upsample != 1)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "'upsample' %g is not supported: only 1 (the reference zooms the binary but not the mesh, "
                      "so any other value misaligns them)", o->upsample);
    if (o->remesh_iters < 1) return UF_ERR(err, UF_EINVAL, NULL, "'remesh_iters' must be >= 1, got '%d'", o->remesh_iters);
    if (o->total_shrinkwrap_iters < 0)
        return UF_ERR(err, UF_EINVAL, NULL, "'total_shrinkwrap_iters' must be >= 0, got '%d'", o->total_shrinkwrap_iters);
    if (o->extra_pad < 0) return UF_ERR(err, UF_EINVAL, NULL, "'extra_pad' must be >= 0, got '%d'", o->extra_pad);
    if (o->min_size < 0 || o->min_size > GEO_MESH_MAX_ELEMS / 4)
        return UF_ERR(err, UF_EINVAL, NULL, "'min_size' must be in [0, %d], got '%d'", GEO_MESH_MAX_ELEMS / 4, o->min_size);
    if (!(o->decay_rate > 0) || !isfinite(o->decay_rate))
        return UF_ERR(err, UF_EINVAL, NULL, "'decay_rate' must be > 0, got '%g'", o->decay_rate);
    if (!isfinite(o->min_lr)) return UF_ERR(err, UF_EINVAL, NULL, "'min_lr' must be finite, got '%g'", o->min_lr);
    if (basic && !(o->genus0_alpha_frac > 0 && isfinite(o->genus0_alpha_frac)))
        return UF_ERR(err, UF_EINVAL, NULL, "'genus0_alpha_frac' must be > 0, got '%g'", o->genus0_alpha_frac);
    if (basic && !(o->genus0_tol > 0 && isfinite(o->genus0_tol)))
        return UF_ERR(err, UF_EINVAL, NULL, "'genus0_tol' must be > 0, got '%g'", o->genus0_tol);
    if (basic && o->genus0_alpha_auto && !(o->genus0_offset > 0 && isfinite(o->genus0_offset)))
        return UF_ERR(err, UF_EINVAL, NULL, "'genus0_offset' must be > 0, got '%g'", o->genus0_offset);
    return 0;
}

static int check_mesh(const geo_mesh *m, const char *what, uf_error *err) {
    if (m->nv == 0 || m->nf == 0) return UF_ERR(err, UF_EINVAL, NULL, "the %s mesh is empty", what);
    int rc = geo_mesh_check(m, err);
    if (rc) uf_error_context(err, "while checking the %s mesh", what);
    return rc;
}

/* dst = (src.V + d, src.F), no colours or scalars. */
static int shifted(geo_mesh *dst, const geo_mesh *src, double d, uf_error *err) {
    int rc = geo_mesh_alloc(dst, src->nv, src->nf, err);
    if (rc) return rc;
    for (size_t i = 0; i < 3 * (size_t)src->nv; i++) dst->V[i] = src->V[i] + d;
    memcpy(dst->F, src->F, 3 * (size_t)src->nf * sizeof *dst->F);
    return 0;
}

/* The reference's `while len(V) < min_size: upsample_mesh(inplane)` (all components kept). */
static int subdivide_to(geo_mesh *m, int min_size, uf_error *err) {
    while (m->nv < min_size) {
        double *V;
        int32_t *F;
        int nv, nf;
        int rc = geo_upsample(m->V, m->nv, m->F, m->nf, GEO_UPSAMPLE_INPLANE, &V, &nv, &F, &nf, err);
        if (rc) return rc;
        geo_mesh_free(m);
        m->V = V, m->F = F, m->nv = nv, m->nf = nf;
    }
    return 0;
}

/* field hooks: the attraction field reports into [0.1, 0.2] of the whole run */
static void field_progress(void *user, double f) {
    const geo_shrinkwrap_opts *o = user;
    o->progress(o->user, 0.1 + 0.1 * f);
}

static int field_cancelled(void *user) {
    const geo_shrinkwrap_opts *o = user;
    return o->cancelled(o->user);
}

static void report(const geo_shrinkwrap_opts *o, double f) {
    if (o->progress) o->progress(o->user, f);
}

/* Voxelises `src` (unpadded), pads e_p zeros on every side and computes the field into
 * *field (3·N doubles, malloc'ed). */
static int make_field(const geo_mesh *src, const geo_shrinkwrap_opts *o, int renormalize, double **field,
                      geo_shrinkwrap_result *r, uf_error *err) {
    double t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
    geo_voxelize_opts vo = geo_voxelize_opts_default();
    vo.pad = o->voxelize_padsize, vo.dilate_ksize = o->voxelize_dilate_ksize, vo.erode_ksize = o->voxelize_erode_ksize;
    uint8_t *bin = NULL, *padded = NULL;
    size_t d[3], *D = r->vol_dims, e = (size_t)o->extra_pad;
    int rc = geo_voxelize_mesh(src->V, src->nv, src->F, src->nf, &vo, &bin, d, NULL, err);
    if (rc) return rc;
    for (int k = 0; k < 3; k++) D[k] = d[k] + 2 * e;
    size_t n = D[0] * D[1] * D[2];
    if (D[1] && D[2] && (n / D[2] / D[1] != D[0] || n > SIZE_MAX / (3 * sizeof(double))))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "a %zux%zux%zu field does not fit in memory", D[0], D[1], D[2]);
    if (!rc && !(padded = calloc(n, 1)))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu binary", D[0], D[1], D[2]);
    for (size_t i = 0; !rc && i < d[0]; i++)
        for (size_t j = 0; j < d[1]; j++)
            memcpy(padded + ((i + e) * D[1] + j + e) * D[2] + e, bin + (i * d[1] + j) * d[2], d[2]);
    free(bin);
    r->t_voxelize += geo_wall_seconds() - t0, r->c_voxelize += geo_process_cpu_seconds() - c0;
    if (rc) return rc;
    report(o, 0.02);

    t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
    geo_attract_field_opts fo = geo_attract_field_opts_default();
    fo.use_GVF = o->use_GVF, fo.GVF_mu = o->GVF_mu, fo.GVF_iterations = o->GVF_iterations;
    fo.renormalize = renormalize;
    fo.progress = o->progress ? field_progress : NULL;
    fo.cancelled = o->cancelled ? field_cancelled : NULL;
    fo.user = (void *)o;
    if (!(*field = malloc(3 * n * sizeof **field)))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu field", D[0], D[1], D[2]);
    double *sdf = NULL;
    if (!rc && o->curvature_weighting && !(sdf = malloc(n * sizeof *sdf)))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu distance map", D[0], D[1], D[2]);
    if (!rc) rc = geo_attract_field(padded, D, &fo, *field, sdf, err);
    /* curvature_weighting: the field times the normalised |H| of the binary's SDF */
    if (!rc && sdf) rc = geo_curvature_weight_field(sdf, D, *field, err);
    free(sdf);
    free(padded);
    if (rc) free(*field), *field = NULL;
    r->t_field += geo_wall_seconds() - t0, r->c_field += geo_process_cpu_seconds() - c0;
    return rc;
}

static int result_alloc(geo_shrinkwrap_result *r, int n, uf_error *err) {
    r->chamfer = calloc((size_t)n, sizeof *r->chamfer);
    r->euler = calloc((size_t)n, sizeof *r->euler);
    r->lr = calloc((size_t)n, sizeof *r->lr);
    r->iter = calloc((size_t)n, sizeof *r->iter);
    if (!r->chamfer || !r->euler || !r->lr || !r->iter)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d iterates", n);
    r->n = n;
    for (int k = 0; k < n; k++) geo_mesh_init(&r->iter[k]);
    return 0;
}

/* Records entry k (chamfer already in r->chamfer[k]): the mesh shifted back, its Euler
 * number, the running argmin; with keep_all_meshes = 0 only entries 0, best and k stay. */
static int record(geo_shrinkwrap_result *r, int k, const geo_mesh *w, double e_p, int keep_all, uf_error *err) {
    int rc = shifted(&r->iter[k], w, -e_p, err);
    if (!rc) rc = geo_euler_number(w->F, w->nf, w->nv, &r->euler[k], err);
    if (rc) return rc;
    if (r->best < 0 || r->chamfer[k] < r->chamfer[r->best] || (isnan(r->chamfer[k]) && !isnan(r->chamfer[r->best])))
        r->best = k; /* numpy argmin: the first minimum; a NaN wins over numbers */
    for (int j = 1; !keep_all && j < k; j++)
        if (j != r->best) geo_mesh_free(&r->iter[j]);
    return 0;
}

static int has_nonfinite(const double *V, int nv) {
    for (size_t i = 0; i < 3 * (size_t)nv; i++)
        if (!isfinite(V[i])) return 1;
    return 0;
}

/* The epoch loop of the banner on the start mesh w (padded space, consumed). */
static int epochs(geo_mesh *w, const double *R, int nR, const double *field, const geo_shrinkwrap_opts *o,
                  geo_shrinkwrap_result *r, uf_error *err) {
    int E = o->total_shrinkwrap_iters / o->remesh_iters, rc;
    double e_p = o->extra_pad, lr = 1, t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
    if ((rc = result_alloc(r, E + 1, err)) != 0) return rc;
    geo_kdtree *tR = geo_kdtree_new(R, (size_t)nR, err);
    if (!tR) return err->code ? (int)err->code : UF_ENOMEM;
    rc = geo_chamfer_distance(w->V, (size_t)w->nv, NULL, R, (size_t)nR, tR, &r->chamfer[0], err);
    r->t_chamfer += geo_wall_seconds() - t0, r->c_chamfer += geo_process_cpu_seconds() - c0;
    if (!rc) rc = record(r, 0, w, e_p, o->keep_all_meshes, err);
    geo_active_contour_opts ao = geo_active_contour_opts_default();
    ao.niters = o->remesh_iters, ao.alpha = o->alpha, ao.beta = o->beta, ao.gamma = 1;
    ao.conformalize = o->conformalize, ao.deltaL = o->deltaL;
    if (o->direct_solve) ao.solver = GEO_AC_DIRECT;
    geo_active_contour_stats st = {0};
    ao.stats = &st;
    for (int e = 0; !rc && e < E; e++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        if (e > 0) {
            t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
            rc = geo_mesh_remesh_pyacvd(w, 0.5, 1, 100, err);
            if (!rc) rc = subdivide_to(w, o->min_size, err);
            r->t_remesh += geo_wall_seconds() - t0, r->c_remesh += geo_process_cpu_seconds() - c0;
            if (rc) break;
        }
        t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
        ao.step_size = lr;
        rc = geo_active_contour(w->V, w->nv, w->F, w->nf, field, r->vol_dims, &ao, w->V, err);
        if (!rc && has_nonfinite(w->V, w->nv))
            rc = UF_ERR(err, UF_ENUMERIC, NULL, "the active contour gave non-finite vertex positions");
        r->t_solve += geo_wall_seconds() - t0, r->c_solve += geo_process_cpu_seconds() - c0;
        if (rc) break;
        t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
        rc = geo_chamfer_distance(w->V, (size_t)w->nv, NULL, R, (size_t)nR, tR, &r->chamfer[e + 1], err);
        r->t_chamfer += geo_wall_seconds() - t0, r->c_chamfer += geo_process_cpu_seconds() - c0;
        if (rc) break;
        r->lr[e + 1] = lr;
        lr = geo_shrinkwrap_next_lr(lr, r->chamfer[e], r->chamfer[e + 1], o->decay_rate, o->min_lr);
        if ((rc = record(r, e + 1, w, e_p, o->keep_all_meshes, err)) != 0) break;
        report(o, 0.2 + 0.8 * (e + 1) / E);
    }
    r->n_shifted = st.n_shifted, r->n_direct = st.n_direct;
    if (rc && rc != UF_ECANCEL && E > 0) uf_error_context(err, "while running the shrinkwrap epochs");
    if (!rc) rc = geo_mesh_copy(&r->last, &r->iter[r->n - 1], err);
    geo_kdtree_free(tR);
    return rc;
}

/* V + e_p of every vertex (n×3, malloc'ed). */
static double *padded_points(const geo_mesh *m, double e_p, uf_error *err) {
    double *P = malloc(3 * (size_t)m->nv * sizeof *P);
    if (!P) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", m->nv);
        return NULL;
    }
    for (size_t i = 0; i < 3 * (size_t)m->nv; i++) P[i] = m->V[i] + e_p;
    return P;
}

/* trimesh extents: per-axis max − min over the referenced vertices, averaged. */
static double mean_extent(const double *P, const int32_t *F, int nf) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * (size_t)nf; i++)
        for (int k = 0; k < 3; k++) {
            double x = P[3 * (size_t)F[i] + k];
            lo[k] = fmin(lo[k], x), hi[k] = fmax(hi[k], x);
        }
    return ((hi[0] - lo[0]) + (hi[1] - lo[1]) + (hi[2] - lo[2])) / 3;
}

static int genus0_start(const geo_mesh *in, const double *P, const geo_shrinkwrap_opts *o, geo_mesh *wrap,
                        geo_shrinkwrap_result *r, uf_error *err) {
    double t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
    geo_alphawrap_info info;
    r->mean_extent = mean_extent(P, in->F, in->nf);
    r->avg_edge = geo_avg_edge_length(P, in->F, in->nf);
    int rc;
    if (o->genus0_alpha_auto) {
        /* the reference multiplies by the mean extent twice: hi = frac·extent² */
        r->alpha_min = 2 * r->avg_edge;
        r->alpha_max = o->genus0_alpha_frac * r->mean_extent * r->mean_extent;
        rc = geo_alphawrap_genus0(P, in->nv, r->alpha_min, r->alpha_max, o->genus0_offset, o->genus0_tol, o->cancelled,
                                  o->user, wrap, &info, err);
    } else { /* manual: offset = genus0_tol (not genus0_offset), no component filtering, as the reference */
        r->alpha_min = r->alpha_max = o->genus0_alpha_frac * r->mean_extent;
        rc = geo_alphawrap_once(P, in->nv, r->alpha_min, o->genus0_tol, wrap, &info, err);
    }
    r->t_alpha += geo_wall_seconds() - t0, r->c_alpha += geo_process_cpu_seconds() - c0;
    if (rc) return rc;
    r->alpha_lo = info.search.lo, r->alpha_hi = info.search.hi, r->alpha_used = info.search.alpha_used;
    r->n_wraps = info.search.n_wraps, r->n_tests = info.search.n_tests, r->n_failures = info.search.n_failures;
    r->n_speculative = info.search.n_speculative, r->n_rounds = info.search.n_rounds;
    r->genus0_reached = info.euler_raw == 2;
    r->genus0_euler = info.euler;
    r->genus0_components = info.n_components;
    report(o, 0.1);
    return 0;
}

/* shrinkwrap_genus0_basic with the binary made from `bin_src` (the input itself, or its
 * watertight version under make_manifold). */
static int basic(const geo_mesh *in, const geo_mesh *bin_src, const geo_shrinkwrap_opts *o, geo_shrinkwrap_result *r,
                 uf_error *err) {
    double e_p = o->extra_pad, *field = NULL, *P = padded_points(in, e_p, err);
    geo_mesh wrap;
    geo_mesh_init(&wrap);
    int rc = P ? make_field(bin_src, o, 1, &field, r, err) : UF_ENOMEM;
    if (!rc) rc = genus0_start(in, P, o, &wrap, r, err);
    if (!rc) rc = shifted(&r->genus0, &wrap, -e_p, err);
    if (!rc) rc = geo_mesh_copy(&r->watertight, bin_src, err);
    double t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
    if (!rc) rc = subdivide_to(&wrap, o->min_size, err);
    r->t_remesh += geo_wall_seconds() - t0, r->c_remesh += geo_process_cpu_seconds() - c0;
    if (!rc) rc = epochs(&wrap, P, in->nv, field, o, r, err);
    geo_mesh_free(&wrap);
    free(field), free(P);
    return rc;
}

static void move(geo_mesh *m, const double d[3]) {
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) m->V[3 * i + k] += d[k];
}

int geo_shrinkwrap_genus0_basic(const geo_mesh *in, const geo_shrinkwrap_opts *o, geo_shrinkwrap_result *r,
                                uf_error *err) {
    geo_shrinkwrap_result_free(r);
    int rc = check_opts(o, 1, err);
    if (!rc) rc = check_mesh(in, "input", err);
    if (rc) return rc;
    geo_edge_stats es;
    if ((rc = geo_edge_stats_compute(in->F, in->nf, &es, err)) != 0) return rc;
    if (!o->make_manifold || es.watertight) {
        rc = basic(in, in, o, r, err);
    } else {
        /* make_manifold: the binary from a watertight version W; the input moved by
         * c_W − c_in for the wrap and the flow, every result moved back */
        geo_mesh W, moved;
        geo_mesh_init(&W), geo_mesh_init(&moved);
        double t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds(), cw[3], ci[3], off[3], back[3];
        rc = geo_alphawrap_watertight(in, o->watertight_fraction, &W, &r->watertight_leaf, err);
        r->t_alpha += geo_wall_seconds() - t0, r->c_alpha += geo_process_cpu_seconds() - c0;
        if (!rc) rc = geo_mesh_copy(&moved, in, err);
        if (!rc) {
            geo_surface_centroid(W.V, W.F, W.nf, cw), geo_surface_centroid(in->V, in->F, in->nf, ci);
            for (int k = 0; k < 3; k++) off[k] = cw[k] - ci[k], back[k] = -off[k];
            move(&moved, off);
            rc = basic(&moved, &W, o, r, err);
        }
        if (!rc) {
            move(&r->last, back), move(&r->genus0, back), move(&r->watertight, back);
            for (int k = 0; k < r->n; k++) move(&r->iter[k], back);
            r->made_watertight = 1;
        }
        geo_mesh_free(&W), geo_mesh_free(&moved);
    }
    if (rc) geo_shrinkwrap_result_free(r);
    return rc;
}

/* attract_surface_mesh with the binary made from `bin_src` (ref itself, or its watertight
 * version under make_manifold) and the chamfer distance to ref. */
static int attract(const geo_mesh *in, const geo_mesh *ref, const geo_mesh *bin_src, const geo_shrinkwrap_opts *o,
                   geo_shrinkwrap_result *r, uf_error *err) {
    double e_p = o->extra_pad, *field = NULL, *R = padded_points(ref, e_p, err);
    geo_mesh wrap;
    geo_mesh_init(&wrap);
    int rc = R ? make_field(bin_src, o, 0, &field, r, err) : UF_ENOMEM;
    if (!rc) rc = shifted(&wrap, in, e_p, err);
    if (!rc) rc = shifted(&r->genus0, &wrap, -e_p, err);
    if (!rc) rc = geo_mesh_copy(&r->watertight, bin_src, err);
    if (!rc) rc = geo_euler_number(in->F, in->nf, in->nv, &r->genus0_euler, err);
    r->genus0_reached = r->genus0_euler == 2;
    if (!rc) rc = epochs(&wrap, R, ref->nv, field, o, r, err);
    geo_mesh_free(&wrap);
    free(field), free(R);
    return rc;
}

int geo_attract_surface_mesh(const geo_mesh *in, const geo_mesh *ref, const geo_shrinkwrap_opts *o,
                             geo_shrinkwrap_result *r, uf_error *err) {
    geo_shrinkwrap_result_free(r);
    int rc = check_opts(o, 0, err);
    if (!rc) rc = check_mesh(in, "input", err);
    if (!rc) rc = check_mesh(ref, "reference", err);
    if (rc) return rc;
    geo_edge_stats es;
    if ((rc = geo_edge_stats_compute(ref->F, ref->nf, &es, err)) != 0) return rc;
    if (!o->make_manifold || es.watertight) {
        rc = attract(in, ref, ref, o, r, err);
    } else {
        /* make_manifold: the binary from a watertight version W of the reference.  W wraps
         * the reference's own vertices, so it is in their frame and nothing is moved (the
         * reference translates Manifold's output to a minimum of 20 and re-aligns by area
         * centroids, which an open surface and its closed version do not share) */
        geo_mesh W;
        geo_mesh_init(&W);
        double t0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
        rc = geo_alphawrap_watertight(ref, o->watertight_fraction, &W, &r->watertight_leaf, err);
        r->t_alpha += geo_wall_seconds() - t0, r->c_alpha += geo_process_cpu_seconds() - c0;
        if (!rc) rc = attract(in, ref, &W, o, r, err);
        if (!rc) r->made_watertight = 1;
        geo_mesh_free(&W);
    }
    if (rc) geo_shrinkwrap_result_free(r);
    return rc;
}
