/* stages/core/topography/topo_cmcf.c: the boundary-fixed topographic cMCF as the block system it is
 * (see topo_cmcf.h): the loop's d by a small cyclic SPD solve, the rest by an SPD solve on the
 * interior vertices with the loop's new values moved to the right-hand side. */
#include "stages/core/base/clock.h"
#include "stages/core/base/vec3.h"
#include "stages/core/topography/topo_cmcf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"
#include "stages/core/base/finite.h"
#include "stages/core/curvature/curvature_measures.h"
#include "stages/core/curvature/principal_curvature.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/sparse/sparse.h"
#include "stages/core/topography/np_sum.h"

geo_topo_cmcf_opts geo_topo_cmcf_opts_default(void) {
    return (geo_topo_cmcf_opts){50, 5e-4, 1, 0, 1e-5, 1, NULL, NULL, NULL};
}

void geo_topo_cmcf_result_free(geo_topo_cmcf_result *r) {
    if (!r) return;
    free(r->Usteps), free(r->mean_curvature_iter), free(r->max_curvature_iter), free(r->gauss_curvature_iter);
    free(r->canonical_area_all), free(r->flow_d_all);
    memset(r, 0, sizeof *r);
}

/* ---- libigl's boundary_loop ---- */

typedef struct corner_edge {
    int32_t lo, hi, slot;
} corner_edge;

static int cmp_corner_edge(const void *a, const void *b) {
    const corner_edge *x = a, *y = b;
    if (x->lo != y->lo) return x->lo < y->lo ? -1 : 1;
    if (x->hi != y->hi) return x->hi < y->hi ? -1 : 1;
    return (x->slot > y->slot) - (x->slot < y->slot);
}

int geo_topo_boundary_loop(const int32_t *F, int nf, int nv, int32_t **loop, int *n, uf_error *err) {
    *loop = NULL, *n = 0;
    for (long k = 0; k < 3L * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %ld has vertex '%d' out of range", k / 3, F[k]);
    const size_t m = 3 * (size_t)nf;
    corner_edge *ce = malloc(sizeof *ce * (m ? m : 1));
    uint8_t *bnd = calloc(m ? m : 1, 1), *border = calloc((size_t)nv + 1, 1), *unvisited = NULL;
    int *vf_ptr = calloc((size_t)nv + 1, sizeof *vf_ptr), *vf = malloc(sizeof *vf * (m ? m : 1));
    int32_t *cur = malloc(sizeof *cur * ((size_t)nv + 1)), *best = NULL;
    int rc = 0, best_n = 0;
    if (!ce || !bnd || !border || !vf_ptr || !vf || !cur) goto nomem;
    for (size_t s = 0; s < m; s++) {
        const int32_t a = F[s], b = F[3 * (s / 3) + (s % 3 + 1) % 3];
        ce[s] = (corner_edge){a < b ? a : b, a < b ? b : a, (int32_t)s};
    }
    qsort(ce, m, sizeof *ce, cmp_corner_edge);
    for (size_t s = 0; s < m;) { /* an edge of one face is a boundary edge */
        size_t t = s + 1;
        while (t < m && ce[t].lo == ce[s].lo && ce[t].hi == ce[s].hi) t++;
        if (t - s == 1) bnd[ce[s].slot] = 1, border[ce[s].lo] = border[ce[s].hi] = 1;
        s = t;
    }
    for (size_t s = 0; s < m; s++) vf_ptr[F[s] + 1]++;
    for (int v = 0; v < nv; v++) vf_ptr[v + 1] += vf_ptr[v];
    int *fill = cur; /* reuse as a cursor while filling VF (faces ascending) */
    for (int v = 0; v < nv; v++) fill[v] = vf_ptr[v];
    for (int f = 0; f < nf; f++) /* libigl's vertex_triangle_adjacency: one entry per corner */
        for (int k = 0; k < 3; k++) vf[fill[F[3 * f + k]]++] = f;
    unvisited = border;
    for (int start = 0; start < nv; start++) {
        if (!unvisited[start]) continue;
        int len = 0;
        cur[len++] = start, unvisited[start] = 0;
        for (;;) {
            const int v = cur[len - 1];
            int next = -1;
            for (int p = vf_ptr[v]; p < vf_ptr[v + 1] && next < 0; p++) {
                const int f = vf[p];
                if (!(bnd[3 * f] || bnd[3 * f + 1] || bnd[3 * f + 2])) continue;
                int loc = -1; /* libigl takes the last corner equal to v */
                for (int k = 0; k < 3; k++)
                    if (F[3 * f + k] == v) loc = k;
                const int w = F[3 * f + (loc + 1) % 3];
                if (unvisited[w] && bnd[3 * f + loc]) next = w;
            }
            if (next < 0) break;
            cur[len++] = next, unvisited[next] = 0;
        }
        if (len > best_n) {
            free(best);
            best = malloc(sizeof *best * (size_t)len);
            if (!best) goto nomem;
            memcpy(best, cur, sizeof *best * (size_t)len), best_n = len;
        }
    }
    *loop = best, *n = best_n, best = NULL;
    goto out;
nomem:
    rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary loop of %d faces", nf);
out:
    free(ce), free(bnd), free(border), free(vf_ptr), free(vf), free(cur), free(best);
    return rc;
}

/* ---- the flow ---- */

typedef struct flow {
    int nv, nf, nb, ni;
    const int32_t *F;
    int32_t *loop;   /* nb loop vertices */
    int *iid;        /* nv: interior index, or −1 on the loop */
    int *inner;      /* ni: vertex of each interior index */
    geo_csc L;       /* the full Laplacian (libigl sign) of the current reference positions */
    geo_csc LII;     /* its interior block (pattern fixed, values refilled) */
    geo_csc Lb;      /* nb×nb: L_b of the reference positions */
    geo_spd *sII, *sb;
    double *M, *Mb, *len, *rhs, *x, *bd, *bx;
} flow;

static void flow_free(flow *f) {
    free(f->loop), free(f->iid), free(f->inner);
    geo_csc_free(&f->L), geo_csc_free(&f->LII), geo_csc_free(&f->Lb);
    geo_spd_free(f->sII), geo_spd_free(f->sb);
    free(f->M), free(f->Mb), free(f->len), free(f->rhs), free(f->x), free(f->bd), free(f->bx);
}

/* Edge lengths of the loop at positions U (nv×3 row-major): len[t] = |U_{b_t} − U_{b_{t+1}}|. */
static void loop_lengths(const flow *f, const double *U, double *len) {
    for (int t = 0; t < f->nb; t++) {
        double d[3];
        geo_vec3_sub(U + 3 * (size_t)f->loop[t], U + 3 * (size_t)f->loop[(t + 1) % f->nb], d);
        len[t] = geo_vec3_norm(d);
    }
}

/* L of positions U (cotangent or robust), finite. */
static int laplacian(const double *U, const flow *f, const geo_topo_cmcf_opts *o, geo_csc *L, double *M, uf_error *err) {
    int rc = o->robust_L ? geo_robust_laplacian(U, f->nv, f->F, f->nf, o->mollify_factor, L, M, err)
                         : geo_cotmatrix(U, f->nv, f->F, f->nf, L, err);
    if (!rc && !geo_csc_finite(L))
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the Laplacian has non-finite entries (degenerate triangles); use 'robust_L'");
    return rc;
}

/* The interior block of f->L and the loop's L_b at positions U, and their analyses. */
static int systems(flow *f, const double *U, uf_error *err) {
    geo_csc_free(&f->LII), geo_csc_free(&f->Lb);
    geo_spd_free(f->sII), geo_spd_free(f->sb);
    f->sII = f->sb = NULL;
    const geo_csc *L = &f->L;
    long nnz = 0;
    for (int j = 0; j < f->ni; j++) {
        const int v = f->inner[j];
        for (int p = L->p[v]; p < L->p[v + 1]; p++) nnz += f->iid[L->i[p]] >= 0;
    }
    f->LII = (geo_csc){f->ni, malloc(sizeof(int) * ((size_t)f->ni + 1)), malloc(sizeof(int) * (size_t)(nnz + 1)),
                       malloc(sizeof(double) * (size_t)(nnz + 1))};
    f->Lb = (geo_csc){f->nb, malloc(sizeof(int) * ((size_t)f->nb + 1)), malloc(sizeof(int) * 3 * (size_t)f->nb),
                      malloc(sizeof(double) * 3 * (size_t)f->nb)};
    if (!f->LII.p || !f->LII.i || !f->LII.x || !f->Lb.p || !f->Lb.i || !f->Lb.x)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topographic flow's systems");
    int w = 0;
    f->LII.p[0] = 0;
    for (int j = 0; j < f->ni; j++) { /* rows ascending: iid is increasing in the vertex index */
        const int v = f->inner[j];
        for (int p = L->p[v]; p < L->p[v + 1]; p++)
            if (f->iid[L->i[p]] >= 0) f->LII.i[w] = f->iid[L->i[p]], f->LII.x[w++] = L->x[p];
        f->LII.p[j + 1] = w;
    }
    loop_lengths(f, U, f->len);
    w = 0, f->Lb.p[0] = 0;
    for (int t = 0; t < f->nb; t++) { /* rows t−1, t, t+1 (cyclic), ascending */
        const int prev = (t + f->nb - 1) % f->nb, next = (t + 1) % f->nb;
        int rows[3] = {prev, t, next};
        double vals[3] = {f->len[prev], -(f->len[prev] + f->len[t]), f->len[t]};
        for (int a = 0; a < 3; a++)
            for (int b = a + 1; b < 3; b++)
                if (rows[b] < rows[a]) {
                    int ri = rows[a];
                    double rv = vals[a];
                    rows[a] = rows[b], vals[a] = vals[b], rows[b] = ri, vals[b] = rv;
                }
        for (int a = 0; a < 3; a++) f->Lb.i[w] = rows[a], f->Lb.x[w++] = vals[a];
        f->Lb.p[t + 1] = w;
    }
    const geo_spd_opts so = {GEO_ORDER_AMD, 0};
    f->sII = f->ni ? geo_spd_new(&f->LII, &so, err) : NULL;
    f->sb = geo_spd_new(&f->Lb, &so, err);
    if ((f->ni && !f->sII) || !f->sb) return err && err->code ? err->code : UF_ENUMERIC;
    return 0;
}

static int setup(flow *f, const double *V, int nv, const int32_t *F, int nf, const geo_topo_cmcf_opts *o, uf_error *err) {
    f->nv = nv, f->nf = nf, f->F = F;
    int rc = geo_topo_boundary_loop(F, nf, nv, &f->loop, &f->nb, err);
    if (rc) return rc;
    if (f->nb < 3)
        return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no boundary loop of 3 or more vertices (found %d)", f->nb);
    f->iid = malloc(sizeof *f->iid * (size_t)nv), f->inner = malloc(sizeof *f->inner * (size_t)nv);
    f->M = malloc(sizeof *f->M * (size_t)nv), f->Mb = malloc(sizeof *f->Mb * (size_t)f->nb);
    f->len = malloc(sizeof *f->len * (size_t)f->nb), f->rhs = malloc(sizeof *f->rhs * 3 * (size_t)nv);
    f->x = malloc(sizeof *f->x * 3 * (size_t)nv), f->bd = malloc(sizeof *f->bd * (size_t)f->nb);
    f->bx = malloc(sizeof *f->bx * (size_t)f->nb);
    if (!f->iid || !f->inner || !f->M || !f->Mb || !f->len || !f->rhs || !f->x || !f->bd || !f->bx)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topographic flow of %d vertices", nv);
    for (int v = 0; v < nv; v++) f->iid[v] = 0;
    for (int t = 0; t < f->nb; t++) f->iid[f->loop[t]] = -1;
    f->ni = 0;
    for (int v = 0; v < nv; v++)
        if (f->iid[v] == 0) f->iid[v] = f->ni, f->inner[f->ni++] = v;
    rc = laplacian(V, f, o, &f->L, f->M, err);
    return rc ? rc : systems(f, V, err);
}

/* One step from U (nv×3 rows) to W; the mass of U is in f->M with the loop's in f->Mb. */
static int step(flow *f, const double *U, double delta, double *W, uf_error *err) {
    const int nb = f->nb, ni = f->ni;
    for (int t = 0; t < nb; t++) f->bd[t] = f->Mb[t] * U[3 * (size_t)f->loop[t]];
    geo_spd_set(f->sb, f->Mb, -delta, &f->Lb);
    int rc = geo_spd_factor(f->sb, err);
    if (!rc) rc = geo_spd_solve(f->sb, f->bd, 1, f->bx, err);
    if (rc) return rc;
    memcpy(W, U, sizeof *W * 3 * (size_t)f->nv); /* the loop's u and v stay */
    for (int t = 0; t < nb; t++) W[3 * (size_t)f->loop[t]] = f->bx[t];
    if (!ni) return 0;
    double *MI = f->x; /* the interior masses, then the solution */
    for (int j = 0; j < ni; j++) MI[j] = f->M[f->inner[j]];
    geo_spd_set(f->sII, MI, -delta, &f->LII);
    rc = geo_spd_factor(f->sII, err);
    if (rc) return rc;
    for (int c = 0; c < 3; c++)
        for (int j = 0; j < ni; j++) {
            const int v = f->inner[j];
            double r = f->M[v] * U[3 * (size_t)v + c];
            for (int p = f->L.p[v]; p < f->L.p[v + 1]; p++) { /* δ·L_IB·U_B (L symmetric: column v) */
                const int q = f->L.i[p];
                if (f->iid[q] < 0) r += delta * f->L.x[p] * W[3 * (size_t)q + c];
            }
            f->rhs[(size_t)c * ni + j] = r;
        }
    rc = geo_spd_solve(f->sII, f->rhs, 3, f->x, err);
    for (int c = 0; c < 3 && !rc; c++)
        for (int j = 0; j < ni; j++) W[3 * (size_t)f->inner[j] + c] = f->x[(size_t)c * ni + j];
    return rc;
}

/* The mass of U into f->M (barycentric or robust) and the loop's M_b into f->Mb. */
static int masses(flow *f, const double *U, const geo_topo_cmcf_opts *o, uf_error *err) {
    int rc = 0;
    if (o->robust_L) {
        geo_csc tmp = {0};
        rc = geo_robust_laplacian(U, f->nv, f->F, f->nf, o->mollify_factor, &tmp, f->M, err);
        geo_csc_free(&tmp);
    } else
        geo_massmatrix_barycentric(U, f->nv, f->F, f->nf, f->M);
    loop_lengths(f, U, f->len);
    for (int t = 0; t < f->nb; t++) f->Mb[t] = f->len[(t + f->nb - 1) % f->nb] + f->len[t];
    return rc;
}

static void measures(const double *U, int nv, const int32_t *F, int nf, const geo_topo_cmcf_opts *o, double *A2,
                     double *k1, double *k2, double *area, double *hmean, double *hmax, double *kmean, uf_error *err) {
    geo_doublearea(U, F, nf, A2);
    for (int t = 0; t < nf; t++) A2[t] *= 0.5;
    *area = geo_topo_np_sum(A2, (size_t)nf, 1);
    *hmean = *hmax = *kmean = NAN;
    if (!o->measures || geo_principal_curvature(U, nv, F, nf, 5, k1, k2, err)) return;
    for (int v = 0; v < nv; v++) k1[v] = 0.5 * (k1[v] + k2[v]);
    *hmean = geo_nanmean_abs(k1, nv), *hmax = geo_nanmax_abs(k1, nv);
    geo_gaussian_curvature(U, nv, F, nf, k2);
    *kmean = geo_nanmean_abs(k2, nv);
}

int geo_topo_cmcf(const double *V, int nv, const int32_t *F, int nf, const geo_topo_cmcf_opts *o,
                  geo_topo_cmcf_result *out, uf_error *err) {
    geo_topo_cmcf_result_free(out);
    if (nv < 3 || nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the flow needs a mesh, got %d vertices and %d faces", nv, nf);
    if (o->max_iter < 0) return UF_ERR(err, UF_EINVAL, NULL, "'max_iter' must be >= 0, got '%d'", o->max_iter);
    if (!(o->delta >= 0 && isfinite(o->delta))) return UF_ERR(err, UF_EINVAL, NULL, "'delta' must be finite and >= 0");
    for (long k = 0; k < 3L * nv; k++)
        if (!isfinite(V[k])) return UF_ERR(err, UF_EINVAL, NULL, "vertex %ld has a non-finite coordinate", k / 3);
    const size_t n3 = 3 * (size_t)nv, K = (size_t)o->max_iter;
    double t0 = geo_wall_seconds();
    flow f = {0};
    double *rows = malloc(sizeof *rows * n3 * (K + 1)), *A2 = malloc(sizeof *A2 * (size_t)nf);
    double *k1 = malloc(sizeof *k1 * (size_t)nv), *k2 = malloc(sizeof *k2 * (size_t)nv);
    out->mean_curvature_iter = malloc(sizeof(double) * (K + 1)), out->max_curvature_iter = malloc(sizeof(double) * (K + 1));
    out->gauss_curvature_iter = malloc(sizeof(double) * (K + 1)), out->canonical_area_all = malloc(sizeof(double) * (K + 1));
    out->flow_d_all = malloc(sizeof(double) * (K + 1));
    int rc = 0;
    if (!rows || !A2 || !k1 || !k2 || !out->mean_curvature_iter || !out->max_curvature_iter || !out->gauss_curvature_iter ||
        !out->canonical_area_all || !out->flow_d_all) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d steps of the topographic flow", o->max_iter);
        goto done;
    }
    rc = setup(&f, V, nv, F, nf, o, err);
    const double d_mean = geo_topo_np_nanmean(V, (size_t)nv, 3);
    memcpy(rows, V, sizeof *rows * n3);
    for (int v = 0; v < nv; v++) rows[3 * (size_t)v] = V[3 * (size_t)v] - d_mean;
    out->t_setup = geo_wall_seconds() - t0, t0 = geo_wall_seconds();
    int k = 0;
    for (; k < o->max_iter && !rc; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        const double *U = rows + n3 * (size_t)k;
        double *W = rows + n3 * (size_t)(k + 1);
        rc = masses(&f, U, o, err);
        if (!rc && !o->conformalize) { /* L of the current positions, with the loop rows of L_b(U) */
            geo_csc_free(&f.L);
            rc = laplacian(U, &f, o, &f.L, k1, err);
            if (!rc) rc = systems(&f, U, err);
        }
        if (!rc) rc = step(&f, U, o->delta, W, err);
        if (rc == UF_ENUMERIC) uf_error_context(err, "in step %d of the topographic flow", k + 1);
        if (rc) break;
        if (geo_first_nonfinite(W, n3) < n3) { /* the reference: NaN in the first column only */
            out->stopped_on_nan = 1;
            break;
        }
        double conv = 0.0; /* Σ_c (ΔU_c·M ΔU_c)², M with the loop's rows */
        for (int t = 0; t < f.nb; t++) f.M[f.loop[t]] = f.Mb[t];
        for (int c = 0; c < 3; c++) {
            double s = 0.0;
            for (int v = 0; v < nv; v++) {
                const double dv = W[3 * (size_t)v + c] - U[3 * (size_t)v + c];
                s += dv * f.M[v] * dv;
            }
            conv += s * s;
        }
        out->flow_d_all[k] = conv;
        measures(W, nv, F, nf, o, A2, k1, k2, &out->canonical_area_all[k], &out->mean_curvature_iter[k],
                 &out->max_curvature_iter[k], &out->gauss_curvature_iter[k], err);
        if (o->progress) o->progress(o->user, (double)(k + 1) / o->max_iter);
    }
    if (!rc && k == 0 && o->max_iter > 0 && out->stopped_on_nan)
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the first step of the topographic flow gave non-finite positions: "
                    "'delta' (%g) is too large for this mesh; try a smaller one", o->delta);
    out->t_steps = geo_wall_seconds() - t0;
    if (!rc) {
        out->nv = nv, out->n_iter = k, out->n_loop = f.nb;
        out->Usteps = malloc(sizeof *out->Usteps * n3 * ((size_t)k + 1));
        if (!out->Usteps) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flow's steps");
        for (int s = 0; s <= k && !rc; s++)
            for (int v = 0; v < nv; v++)
                for (int c = 0; c < 3; c++)
                    out->Usteps[(size_t)v + (size_t)nv * c + n3 * s] = rows[n3 * s + 3 * (size_t)v + c] + (c == 0 ? d_mean : 0.0);
    }
done:
    flow_free(&f);
    free(rows), free(A2), free(k1), free(k2);
    if (rc) geo_topo_cmcf_result_free(out);
    return rc;
}
