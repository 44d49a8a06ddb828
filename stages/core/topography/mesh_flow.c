/* stages/core/topography/mesh_flow.c: the active-contour flow with one factorisation (see
 * mesh_flow.h).
 *
 * Shifted: S⁻¹b = Im((L − σI)⁻¹b)/(β·Im σ), σ = (α + i√(4βγ − α²))/(2β); the factor of L − σI
 * is shifted_ldl's in the METIS order CHOLMOD's analysis of L gives (as the shrinkwrap's
 * active contour).  Direct:
 * S = γI − αL + βL² is assembled column by column: column j of L² = Σ_k L_kj · column k of L
 * over the rows k of column j in ascending order, so entries (i,j) and (j,i) add the same
 * products in the same order and S is exactly symmetric.  Positions are kept column-major
 * (one column per axis) for the solver and as rows for the look-ups.
 */
#include "stages/core/base/clock.h"
#include "stages/core/topography/mesh_flow.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/sparse/shifted_ldl.h"
#include "stages/core/sparse/sparse.h"

geo_topo_flow_opts geo_topo_flow_opts_default(void) {
    return (geo_topo_flow_opts){.niters = 10, .step_size = 1.0, .gamma = 1.0, .alpha = 0.1, .beta = 0.5,
                                .eps = 1e-20, .robust_L = 1, .mollify_factor = 1e-5, .direct = 0,
                                .progress = NULL, .cancelled = NULL, .user = NULL};
}

/* S = γI − αL + βL² (full symmetric CSC, rows ascending) into *S. */
static int assemble(const geo_csc *L, double gamma, double alpha, double beta, geo_csc *S, uf_error *err) {
    const int n = L->n;
    int *mark = malloc(sizeof *mark * (size_t)n);
    double *acc = malloc(sizeof *acc * (size_t)n);
    *S = (geo_csc){n, malloc(sizeof(int) * ((size_t)n + 1)), NULL, NULL};
    if (!mark || !acc || !S->p) goto nomem;
    for (int i = 0; i < n; i++) mark[i] = -1;
    S->p[0] = 0;
    for (int j = 0; j < n; j++) { /* the pattern: the union of the columns k of column j */
        long cnt = 0;
        for (int a = L->p[j]; a < L->p[j + 1]; a++)
            for (int b = L->p[L->i[a]]; b < L->p[L->i[a] + 1]; b++)
                if (mark[L->i[b]] != j) mark[L->i[b]] = j, cnt++;
        if (S->p[j] + cnt > 0x7fffffffL) goto nomem;
        S->p[j + 1] = S->p[j] + (int)cnt;
    }
    S->i = malloc(sizeof *S->i * ((size_t)S->p[n] + 1));
    S->x = malloc(sizeof *S->x * ((size_t)S->p[n] + 1));
    if (!S->i || !S->x) goto nomem;
    for (int i = 0; i < n; i++) mark[i] = -1;
    for (int j = 0; j < n; j++) {
        int *rows = S->i + S->p[j], cnt = 0;
        for (int a = L->p[j]; a < L->p[j + 1]; a++) {
            const int k = L->i[a];
            const double lkj = L->x[a];
            for (int b = L->p[k]; b < L->p[k + 1]; b++) {
                const int i = L->i[b];
                if (mark[i] != j) mark[i] = j, acc[i] = 0.0, rows[cnt++] = i;
                acc[i] += L->x[b] * lkj;
            }
        }
        for (int a = 1; a < cnt; a++) { /* insertion sort: a column holds a few dozen rows */
            const int r = rows[a];
            int b = a - 1;
            for (; b >= 0 && rows[b] > r; b--) rows[b + 1] = rows[b];
            rows[b + 1] = r;
        }
        double *x = S->x + S->p[j];
        for (int a = 0; a < cnt; a++) x[a] = beta * acc[rows[a]];
        for (int a = L->p[j], b = 0; a < L->p[j + 1]; a++) { /* column j of L lies in that of S */
            while (rows[b] != L->i[a]) b++;
            x[b] -= alpha * L->x[a];
            if (L->i[a] == j) x[b] += gamma;
        }
    }
    free(mark), free(acc);
    return 0;
nomem:
    free(mark), free(acc);
    geo_csc_free(S);
    return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the active-contour system of %d vertices", n);
}

static int check(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_flow_opts *o, uf_error *err) {
    if (nv < 1 || nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the flow needs a mesh, got %d vertices and %d faces", nv, nf);
    if (o->niters < 0) return UF_ERR(err, UF_EINVAL, NULL, "the number of steps must be >= 0, got '%d'", o->niters);
    if (!isfinite(o->step_size)) return UF_ERR(err, UF_EINVAL, NULL, "the step size must be finite");
    if (!(o->gamma > 0) || !(o->alpha >= 0) || !(o->beta >= 0) || !isfinite(o->gamma + o->alpha + o->beta))
        return UF_ERR(err, UF_EINVAL, NULL, "'gamma' must be > 0 and 'alpha', 'beta' >= 0, all finite");
    if (!(o->eps >= 0 && isfinite(o->eps))) return UF_ERR(err, UF_EINVAL, NULL, "'eps' must be finite and >= 0");
    for (long k = 0; k < 3L * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %ld has vertex '%d' out of range", k / 3, F[k]);
    for (long k = 0; k < 3L * nv; k++)
        if (!isfinite(V0[k])) return UF_ERR(err, UF_EINVAL, NULL, "vertex %ld has a non-finite coordinate", k / 3);
    return 0;
}

/* The prepared system: the shifted factor of L − σI and its scale 1/(β·Im σ), or CHOLMOD's
 * factor of S. */
struct geo_topo_flow {
    cholmod_common c;
    cholmod_factor *L;
    geo_shifted_ldl *shifted;
    double scale;
    int n;
};

void geo_topo_flow_free(geo_topo_flow *fl) {
    if (!fl) return;
    geo_shifted_ldl_free(fl->shifted);
    cholmod_free_factor(&fl->L, &fl->c);
    cholmod_finish(&fl->c);
    free(fl);
}

/* S (full symmetric CSC) analysed (METIS) and factorised (supernodal LLᵀ), the factor then
 * turned simplicial: its triangular solves are faster than the supernodal ones with 3
 * right-hand sides and a reference BLAS. */
static int factorise(geo_topo_flow *fl, const geo_csc *S, uf_error *err) {
    cholmod_common *c = &fl->c;
    size_t nnz = 0;
    for (int j = 0; j < S->n; j++)
        for (int k = S->p[j]; k < S->p[j + 1]; k++) nnz += S->i[k] >= j;
    cholmod_sparse *A = cholmod_allocate_sparse((size_t)S->n, (size_t)S->n, nnz, 1, 1, -1, CHOLMOD_REAL, c);
    if (!A) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the active-contour system of %d vertices", S->n);
    int *Ap = A->p, *Ai = A->i, w = 0;
    double *Ax = A->x;
    Ap[0] = 0;
    for (int j = 0; j < S->n; j++) {
        for (int k = S->p[j]; k < S->p[j + 1]; k++)
            if (S->i[k] >= j) Ai[w] = S->i[k], Ax[w++] = S->x[k];
        Ap[j + 1] = w;
    }
    c->nmethods = 1, c->method[0].ordering = CHOLMOD_METIS, c->postorder = 1, c->supernodal = CHOLMOD_SUPERNODAL;
    fl->L = cholmod_analyze(A, c);
    int rc = 0;
    if (!fl->L) rc = UF_ERR(err, UF_ENOMEM, NULL, "the analysis of the active-contour system failed (CHOLMOD status %d)", c->status);
    else if (!cholmod_factorize(A, fl->L, c) || c->status == CHOLMOD_NOT_POSDEF)
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the active-contour system of %d vertices is not positive definite", S->n);
    else if (!cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, fl->L, c))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory converting the active-contour factor");
    cholmod_free_sparse(&A, c);
    return rc;
}

/* The shifted factor of L − σI when the roots of βx² − αx + γ are complex.  0 with
 * fl->shifted unset (not an error) when they are real or the factor met a zero pivot: the
 * direct solve then takes over. */
static int factorise_shifted(geo_topo_flow *fl, const geo_csc *L, const geo_topo_flow_opts *o, uf_error *err) {
    if (!(o->beta > 0) || !(o->alpha * o->alpha < 4 * o->beta * o->gamma)) return 0;
    const double sr = o->alpha / (2 * o->beta), si = sqrt(4 * o->beta * o->gamma - o->alpha * o->alpha) / (2 * o->beta);
    const geo_spd_opts so = {GEO_ORDER_METIS, 0};
    geo_spd *order = geo_spd_new(L, &so, err); /* analysis only: the fill-reducing order of L */
    if (!order) return err && err->code ? err->code : UF_ENOMEM;
    uf_error ferr;
    uf_error_clear(&ferr);
    fl->shifted = geo_shifted_ldl_new(L, geo_spd_perm(order), sr, si, &ferr);
    geo_spd_free(order);
    if (!fl->shifted && ferr.code != UF_ENUMERIC) {
        if (err) *err = ferr;
        return ferr.code;
    }
    fl->scale = 1.0 / (o->beta * si);
    return 0;
}

geo_topo_flow *geo_topo_flow_new(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_flow_opts *o,
                                 geo_topo_flow_stats *st, uf_error *err) {
    geo_topo_flow_stats local;
    if (!st) st = &local;
    memset(st, 0, sizeof *st);
    if (check(V0, nv, F, nf, o, err)) return NULL;
    geo_topo_flow *fl = calloc(1, sizeof *fl);
    double *M = malloc(sizeof *M * (size_t)nv);
    if (!fl || !M) {
        free(fl), free(M);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flow of %d vertices", nv);
        return NULL;
    }
    cholmod_start(&fl->c);
    fl->c.print = 0, fl->c.error_handler = NULL, fl->n = nv;
    geo_csc L = {0}, S = {0};
    double t0 = geo_wall_seconds();
    int rc;
    if (o->robust_L) {
        geo_robust_stats rs = {0};
        rc = geo_robust_laplacian_stats(V0, nv, F, nf, o->mollify_factor, &L, M, &rs, err);
        st->flips = rs.flips;
    } else
        rc = geo_cotmatrix(V0, nv, F, nf, &L, err);
    if (!rc && !geo_csc_finite(&L))
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the Laplacian has non-finite entries (degenerate triangles); use robust_L");
    st->t_laplacian = geo_wall_seconds() - t0, t0 = geo_wall_seconds();
    if (!rc && !o->direct) rc = factorise_shifted(fl, &L, o, err);
    if (!rc && fl->shifted)
        st->shifted = 1, st->nnz_factor = geo_shifted_ldl_nnz(fl->shifted) + nv;
    else if (!rc) {
        rc = assemble(&L, o->gamma, o->alpha, o->beta, &S, err);
        if (!rc) rc = factorise(fl, &S, err);
        if (!rc) st->nnz_factor = fl->c.lnz;
    }
    st->t_factor = geo_wall_seconds() - t0;
    geo_csc_free(&L), geo_csc_free(&S);
    free(M);
    if (rc) {
        geo_topo_flow_free(fl);
        return NULL;
    }
    return fl;
}

int geo_topo_flow_run(geo_topo_flow *fl, const double *V0, const geo_topo_field *field, const geo_topo_flow_opts *o,
                      double *Usteps, geo_topo_flow_stats *st, uf_error *err) {
    const int nv = fl->n;
    const size_t n3 = 3 * (size_t)nv;
    cholmod_common *c = &fl->c;
    cholmod_dense *B = cholmod_allocate_dense((size_t)nv, 3, (size_t)nv, CHOLMOD_REAL, c), *X = NULL, *Y = NULL,
                  *E = NULL;
    double *g = malloc(sizeof *g * n3);
    if (!B || !g) {
        cholmod_free_dense(&B, c), free(g);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flow of %d vertices", nv);
    }
    double *b = B->x, t0 = geo_wall_seconds();
    int rc = 0;
    memcpy(Usteps, V0, sizeof *Usteps * n3);
    for (int k = 0; k < o->niters && !rc; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        const double *U = Usteps + (size_t)k * n3;
        if (geo_topo_field_sample(field, U, (size_t)nv, g)) {
            rc = GEO_TOPO_OUTSIDE_BOX;
            break;
        }
        for (int i = 0; i < nv; i++) {
            const double *gi = g + 3 * (size_t)i, s = sqrt((gi[0] * gi[0] + gi[1] * gi[1]) + gi[2] * gi[2]) + o->eps;
            for (int d = 0; d < 3; d++) b[(size_t)d * nv + i] = U[3 * (size_t)i + d] + (gi[d] / s) * o->step_size;
        }
        const double *x = b; /* shifted: solved in place */
        if (fl->shifted)
            rc = geo_shifted_ldl_solve_im_fused(fl->shifted, b, 3, fl->scale, b, err);
        else if (!cholmod_solve2(CHOLMOD_A, fl->L, B, NULL, &X, NULL, &Y, &E, c)) /* X, Y, E reused */
            rc = UF_ERR(err, UF_ENOMEM, NULL, "the active-contour solve failed (CHOLMOD status %d)", c->status);
        else
            x = X->x;
        if (rc) break;
        double *next = Usteps + (size_t)(k + 1) * n3;
        for (int i = 0; i < nv; i++)
            for (int d = 0; d < 3; d++) next[3 * (size_t)i + d] = x[(size_t)d * nv + i];
        if (o->progress) o->progress(o->user, (double)(k + 1) / o->niters);
    }
    if (st) st->t_steps += geo_wall_seconds() - t0;
    cholmod_free_dense(&B, c), cholmod_free_dense(&X, c), cholmod_free_dense(&Y, c), cholmod_free_dense(&E, c);
    free(g);
    return rc;
}

int geo_topo_mesh_flow(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_field *field,
                       const geo_topo_flow_opts *o, double *Usteps, geo_topo_flow_stats *st, uf_error *err) {
    geo_topo_flow_stats local;
    if (!st) st = &local;
    geo_topo_flow *fl = geo_topo_flow_new(V0, nv, F, nf, o, st, err);
    if (!fl) return err && err->code ? err->code : UF_ENOMEM;
    int rc = geo_topo_flow_run(fl, V0, field, o, Usteps, st, err);
    geo_topo_flow_free(fl);
    return rc;
}
