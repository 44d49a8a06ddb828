/* stages/core/topography/mesh_flow.c: the active-contour flow with one factorisation (see
 * mesh_flow.h).
 *
 * S = γI − αL + βL² is assembled column by column: column j of L² = Σ_k L_kj · column k of L
 * over the rows k of column j in ascending order, so entries (i,j) and (j,i) add the same
 * products in the same order and S is exactly symmetric.  Positions are kept column-major
 * (one column per axis) for the solver and as rows for the look-ups.
 */
#include "stages/core/topography/mesh_flow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/sparse/sparse.h"

void geo_topo_flow_opts_default(geo_topo_flow_opts *o) {
    *o = (geo_topo_flow_opts){10, 1.0, 1.0, 0.1, 0.5, 1e-20, 1, 1e-5, NULL, NULL, NULL};
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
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
    if (o->niters < 0) return UF_ERR(err, UF_EINVAL, NULL, "the number of steps must be ≥ 0, got '%d'", o->niters);
    if (!isfinite(o->step_size)) return UF_ERR(err, UF_EINVAL, NULL, "the step size must be finite");
    if (!(o->gamma > 0) || !(o->alpha >= 0) || !(o->beta >= 0) || !isfinite(o->gamma + o->alpha + o->beta))
        return UF_ERR(err, UF_EINVAL, NULL, "'gamma' must be > 0 and 'alpha', 'beta' ≥ 0, all finite");
    if (!(o->eps >= 0 && isfinite(o->eps))) return UF_ERR(err, UF_EINVAL, NULL, "'eps' must be finite and ≥ 0");
    for (long k = 0; k < 3L * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %ld has vertex '%d' out of range", k / 3, F[k]);
    for (long k = 0; k < 3L * nv; k++)
        if (!isfinite(V0[k])) return UF_ERR(err, UF_EINVAL, NULL, "vertex %ld has a non-finite coordinate", k / 3);
    return 0;
}

int geo_topo_mesh_flow(const double *V0, int nv, const int32_t *F, int nf, const geo_topo_field *field,
                       const geo_topo_flow_opts *o, double *Usteps, geo_topo_flow_stats *st, uf_error *err) {
    geo_topo_flow_stats local;
    if (!st) st = &local;
    memset(st, 0, sizeof *st);
    int rc = check(V0, nv, F, nf, o, err);
    if (rc) return rc;
    const size_t n3 = 3 * (size_t)nv;
    geo_csc L = {0}, S = {0};
    geo_spd *sp = NULL;
    double *X = malloc(sizeof *X * (3 * n3 + (size_t)nv));
    if (!X) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flow of %d vertices", nv);
    double *g = X + n3, *B = g + n3, *M = B + n3;
    double t0 = now();
    if (o->robust_L) {
        geo_robust_stats rs = {0};
        rc = geo_robust_laplacian_stats(V0, nv, F, nf, o->mollify_factor, &L, M, &rs, err);
        st->flips = rs.flips;
    } else
        rc = geo_cotmatrix(V0, nv, F, nf, &L, err);
    if (!rc && !geo_csc_finite(&L))
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the Laplacian has non-finite entries (degenerate triangles); use robust_L");
    if (!rc) rc = assemble(&L, o->gamma, o->alpha, o->beta, &S, err);
    st->t_laplacian = now() - t0, t0 = now();
    if (!rc) {
        const geo_spd_opts so = {GEO_ORDER_METIS, 1};
        sp = geo_spd_new(&S, &so, err);
        if (!sp) rc = err && err->code ? err->code : UF_ENUMERIC;
    }
    if (!rc) {
        memset(M, 0, sizeof *M * (size_t)nv);
        geo_spd_set(sp, M, 1.0, &S); /* A = diag(0) + 1·S */
        rc = geo_spd_factor(sp, err);
        if (rc == UF_ENUMERIC) uf_error_context(err, "while factorising the active-contour system of %d vertices", nv);
        st->nnz_factor = geo_spd_get_stats(sp).nnz_factor;
    }
    st->t_factor = now() - t0, t0 = now();
    memcpy(Usteps, V0, sizeof *Usteps * n3);
    for (int k = 0; k < o->niters && !rc; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        const double *U = Usteps + (size_t)k * n3;
        geo_topo_field_sample(field, U, (size_t)nv, g);
        for (int i = 0; i < nv; i++) {
            const double *gi = g + 3 * (size_t)i, s = sqrt((gi[0] * gi[0] + gi[1] * gi[1]) + gi[2] * gi[2]) + o->eps;
            for (int c = 0; c < 3; c++) B[(size_t)c * nv + i] = U[3 * (size_t)i + c] + (gi[c] / s) * o->step_size;
        }
        rc = geo_spd_solve(sp, B, 3, X, err);
        double *next = Usteps + (size_t)(k + 1) * n3;
        for (int i = 0; i < nv && !rc; i++)
            for (int c = 0; c < 3; c++) next[3 * (size_t)i + c] = X[(size_t)c * nv + i];
        if (o->progress) o->progress(o->user, (double)(k + 1) / o->niters);
    }
    st->t_steps = now() - t0;
    geo_spd_free(sp);
    geo_csc_free(&L);
    geo_csc_free(&S);
    free(X);
    return rc;
}
