/* stages/core/sparse/sparse.c: CHOLMOD analyse-once / refactorise / solve, factor-preconditioned CG,
 * and the UMFPACK fallback, for A = diag(d) + α·L (see sparse.h).
 *
 * A is held as CHOLMOD's lower triangle (stype −1).  map[k] gives, for the k-th stored
 * lower entry, its position in the caller's full CSC, so a new value set is one pass.
 */
#include "stages/core/sparse/sparse.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <umfpack.h>

struct geo_spd {
    cholmod_common c;
    cholmod_sparse *A;  /* lower triangle */
    cholmod_factor *L;
    int *map;           /* lower entry → position in the full CSC */
    int n, factored;
    cholmod_dense *X, *Y, *E; /* cholmod_solve2 workspaces */
    double *cg;               /* geo_spd_pcg's four n×nrhs blocks, kept between calls */
    size_t cg_len;            /* doubles in cg */
    geo_spd_stats st;
};

static const int kOrdering[] = {CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS, CHOLMOD_NATURAL};

const char *geo_ordering_name(geo_ordering o) {
    static const char *const names[] = {"amd", "metis", "nesdis", "natural"};
    return (unsigned)o < 4 ? names[o] : "?";
}

void geo_spd_free(geo_spd *s) {
    if (!s) return;
    cholmod_free_sparse(&s->A, &s->c);
    cholmod_free_factor(&s->L, &s->c);
    cholmod_free_dense(&s->X, &s->c);
    cholmod_free_dense(&s->Y, &s->c);
    cholmod_free_dense(&s->E, &s->c);
    cholmod_finish(&s->c);
    free(s->map);
    free(s->cg);
    free(s);
}

geo_spd *geo_spd_new(const geo_csc *L, const geo_spd_opts *opts, uf_error *err) {
    geo_spd *s = calloc(1, sizeof *s);
    if (!s) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the solver"), NULL;
    cholmod_start(&s->c);
    s->c.print = 0;
    s->c.error_handler = NULL;
    s->c.nmethods = 1;
    s->c.method[0].ordering = kOrdering[opts->ordering];
    s->c.postorder = 1;
    s->c.supernodal = opts->supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    s->n = L->n;
    size_t nnz = 0;
    for (int j = 0; j < L->n; j++)
        for (int k = L->p[j]; k < L->p[j + 1]; k++) nnz += L->i[k] >= j;
    s->A = cholmod_allocate_sparse((size_t)L->n, (size_t)L->n, nnz, 1, 1, -1, CHOLMOD_REAL, &s->c);
    s->map = malloc(sizeof *s->map * (nnz + 1));
    if (!s->A || !s->map) {
        geo_spd_free(s);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %dx%d system", L->n, L->n), NULL;
    }
    int *Ap = s->A->p, *Ai = s->A->i;
    double *Ax = s->A->x;
    int w = 0;
    Ap[0] = 0;
    for (int j = 0; j < L->n; j++) {
        for (int k = L->p[j]; k < L->p[j + 1]; k++)
            if (L->i[k] >= j) {
                Ai[w] = L->i[k];
                Ax[w] = 0.0;
                s->map[w++] = k;
            }
        if (w == Ap[j] || Ai[Ap[j]] != j) {
            geo_spd_free(s);
            return UF_ERR(err, UF_EINTERNAL, NULL, "the matrix pattern lacks diagonal entry %d", j), NULL;
        }
        Ap[j + 1] = w;
    }
    s->L = cholmod_analyze(s->A, &s->c);
    if (!s->L || s->c.status != CHOLMOD_OK) {
        int status = s->c.status; /* read before the free */
        geo_spd_free(s);
        return UF_ERR(err, UF_ENUMERIC, NULL, "cholmod_analyze failed (status %d) with ordering '%s'",
                      status, geo_ordering_name(opts->ordering)), NULL;
    }
    return s;
}

const int *geo_spd_perm(const geo_spd *s) { return (const int *)s->L->Perm; }

void geo_spd_set(geo_spd *s, const double *d, double alpha, const geo_csc *L) {
    int *Ap = s->A->p;
    double *Ax = s->A->x;
    for (int k = 0; k < Ap[s->n]; k++) Ax[k] = alpha * L->x[s->map[k]];
    for (int j = 0; j < s->n; j++) Ax[Ap[j]] += d[j];
}

int geo_spd_factor(geo_spd *s, uf_error *err) {
    s->factored = 0;
    if (!cholmod_factorize(s->A, s->L, &s->c) && s->c.status < 0)
        return UF_ERR(err, UF_ENOMEM, NULL, "cholmod_factorize failed (status %d)", s->c.status);
    int bad = s->c.status == CHOLMOD_NOT_POSDEF || s->L->minor < s->L->n;
    if (!bad && !s->L->is_super && !s->L->is_ll) { /* LDLᵀ: D must be positive */
        const int *Lp = s->L->p;
        const double *Lx = s->L->x;
        for (int j = 0; j < s->n && !bad; j++) bad = !(Lx[Lp[j]] > 0.0);
    }
    s->st.nnz_factor = s->c.lnz;
    if (bad) return UF_ERR(err, UF_ENUMERIC, NULL, "the system matrix is not positive definite");
    s->factored = 1;
    return 0;
}

static cholmod_dense dense_view(double *x, int n, int nrhs) {
    cholmod_dense D;
    memset(&D, 0, sizeof D);
    D.nrow = (size_t)n, D.ncol = (size_t)nrhs, D.nzmax = (size_t)n * (size_t)nrhs, D.d = (size_t)n;
    D.x = x, D.xtype = CHOLMOD_REAL, D.dtype = CHOLMOD_DOUBLE;
    return D;
}

static int precond(geo_spd *s, const double *B, int nrhs, double *X, uf_error *err) {
    cholmod_dense Bv = dense_view((double *)B, s->n, nrhs);
    if (!cholmod_solve2(CHOLMOD_A, s->L, &Bv, NULL, &s->X, NULL, &s->Y, &s->E, &s->c))
        return UF_ERR(err, UF_ENUMERIC, NULL, "cholmod_solve failed (status %d)", s->c.status);
    memcpy(X, s->X->x, sizeof *X * (size_t)s->n * (size_t)nrhs);
    return 0;
}

int geo_spd_solve(geo_spd *s, const double *B, int nrhs, double *X, uf_error *err) {
    if (!s->factored) return UF_ERR(err, UF_EINTERNAL, NULL, "solve before a successful factorisation");
    return precond(s, B, nrhs, X, err);
}

/* Y = A·X (A symmetric, lower stored) */
static void amul(geo_spd *s, const double *X, int nrhs, double *Y) {
    cholmod_dense Xv = dense_view((double *)X, s->n, nrhs), Yv = dense_view(Y, s->n, nrhs);
    double one[2] = {1, 0}, zero[2] = {0, 0};
    cholmod_sdmult(s->A, 0, one, zero, &Xv, &Yv, &s->c);
}

/* Preconditioned CG per column (Saad, Alg. 9.1), the preconditioner solves batched:
 *   r = b − Ax, z = P⁻¹r, p = z;  repeat: α = (r·z)/(p·Ap), x += αp, r −= αAp,
 *   z = P⁻¹r, β = (r·z)_new/(r·z)_old, p = z + βp;  until ‖r‖ ≤ tol‖b‖. */
int geo_spd_pcg(geo_spd *s, const double *B, int nrhs, double *X, double tol, int maxit,
                uf_error *err) {
    if (!s->factored) return UF_ERR(err, UF_EINTERNAL, NULL, "pcg before a successful factorisation");
    size_t n = (size_t)s->n, nn = n * (size_t)nrhs;
    if (nrhs > 16) return UF_ERR(err, UF_EINTERNAL, NULL, "pcg supports up to 16 right-hand sides");
    if (s->cg_len < 4 * nn) { /* one allocation for the solver's life (a fresh one per call costs page faults) */
        free(s->cg);
        s->cg_len = 0;
        if (!(s->cg = malloc(sizeof *s->cg * 4 * nn))) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for cg");
        s->cg_len = 4 * nn;
    }
    double *R = s->cg, *Z = R + nn, *P = Z + nn, *Q = P + nn;
    double rz[16], bn[16];
    int done[16], rc = 0, it = 0;
    amul(s, X, nrhs, Q);
    for (size_t k = 0; k < nn; k++) R[k] = B[k] - Q[k];
    double worst = 0.0;
    for (int c = 0; c < nrhs; c++) {
        double b2 = 0.0, r2 = 0.0;
        for (size_t k = 0; k < n; k++) b2 += B[c * n + k] * B[c * n + k], r2 += R[c * n + k] * R[c * n + k];
        bn[c] = sqrt(b2);
        done[c] = sqrt(r2) <= tol * bn[c];
    }
    if ((rc = precond(s, R, nrhs, Z, err))) goto out;
    memcpy(P, Z, sizeof *P * nn);
    for (int c = 0; c < nrhs; c++) {
        rz[c] = 0.0;
        for (size_t k = 0; k < n; k++) rz[c] += R[c * n + k] * Z[c * n + k];
    }
    for (;;) {
        int all = 1;
        worst = 0.0;
        for (int c = 0; c < nrhs; c++) all &= done[c];
        if (all) break;
        if (it >= maxit) {
            rc = UF_ERR(err, UF_ENUMERIC, NULL, "cg did not converge in %d iterations", maxit);
            goto out;
        }
        it++;
        amul(s, P, nrhs, Q);
        for (int c = 0; c < nrhs; c++) {
            if (done[c]) continue;
            double pq = 0.0, r2 = 0.0;
            for (size_t k = 0; k < n; k++) pq += P[c * n + k] * Q[c * n + k];
            double a = rz[c] / pq;
            for (size_t k = 0; k < n; k++) {
                X[c * n + k] += a * P[c * n + k];
                R[c * n + k] -= a * Q[c * n + k];
                r2 += R[c * n + k] * R[c * n + k];
            }
            double rel = bn[c] > 0 ? sqrt(r2) / bn[c] : sqrt(r2);
            if (rel > worst) worst = rel;
            done[c] = rel <= tol;
        }
        if ((rc = precond(s, R, nrhs, Z, err))) goto out;
        for (int c = 0; c < nrhs; c++) {
            if (done[c]) continue;
            double rzn = 0.0;
            for (size_t k = 0; k < n; k++) rzn += R[c * n + k] * Z[c * n + k];
            double beta = rzn / rz[c];
            rz[c] = rzn;
            for (size_t k = 0; k < n; k++) P[c * n + k] = Z[c * n + k] + beta * P[c * n + k];
        }
    }
out:
    s->st.pcg_iterations = it;
    s->st.pcg_residual = worst;
    return rc;
}

int geo_spd_solve_lu(geo_spd *s, const double *B, int nrhs, double *X, uf_error *err) {
    int n = s->n, *Ap = s->A->p, *Ai = s->A->i;
    double *Ax = s->A->x;
    int nnz = 2 * Ap[n] - n;
    int *p = calloc((size_t)n + 1, sizeof *p), *ii = malloc(sizeof *ii * (size_t)nnz);
    int *fill = malloc(sizeof *fill * ((size_t)n + 1));
    double *xx = malloc(sizeof *xx * (size_t)nnz), *x = malloc(sizeof *x * (size_t)n);
    void *sym = NULL, *num = NULL;
    int rc = 0;
    if (!p || !ii || !fill || !xx || !x) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the LU fallback");
        goto out;
    }
    /* mirror the lower triangle into a full CSC (rows sorted: upper part first) */
    for (int j = 0; j < n; j++)
        for (int k = Ap[j]; k < Ap[j + 1]; k++) {
            p[j + 1]++;
            if (Ai[k] != j) p[Ai[k] + 1]++;
        }
    for (int j = 0; j < n; j++) p[j + 1] += p[j];
    memcpy(fill, p, sizeof *fill * (size_t)n);
    for (int j = 0; j < n; j++)
        for (int k = Ap[j]; k < Ap[j + 1]; k++) {
            int i = Ai[k];
            if (i != j) ii[fill[i]] = j, xx[fill[i]++] = Ax[k];
        }
    for (int j = 0; j < n; j++)
        for (int k = Ap[j]; k < Ap[j + 1]; k++) ii[fill[j]] = Ai[k], xx[fill[j]++] = Ax[k];
    int st = umfpack_di_symbolic(n, n, p, ii, xx, &sym, NULL, NULL);
    if (st == UMFPACK_OK) st = umfpack_di_numeric(p, ii, xx, sym, &num, NULL, NULL);
    if (st != UMFPACK_OK) {
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "umfpack could not factorise the system (status %d)", st);
        goto out;
    }
    for (int c = 0; c < nrhs && !rc; c++) {
        st = umfpack_di_solve(UMFPACK_A, p, ii, xx, x, B + (size_t)c * (size_t)n, num, NULL, NULL);
        if (st != UMFPACK_OK) rc = UF_ERR(err, UF_ENUMERIC, NULL, "umfpack solve failed (status %d)", st);
        else memcpy(X + (size_t)c * (size_t)n, x, sizeof *x * (size_t)n);
    }
out:
    if (sym) umfpack_di_free_symbolic(&sym);
    if (num) umfpack_di_free_numeric(&num);
    free(p), free(ii), free(fill), free(xx), free(x);
    return rc;
}

geo_spd_stats geo_spd_get_stats(const geo_spd *s) { return s->st; }
