/* stages/core/sparse/shifted_ldl.c: complex symmetric LDLᵀ of L − σI (see shifted_ldl.h).
 *
 * With C = P·A·Pᵀ (C_ij = A_{perm[i], perm[j]}, pinv the inverse permutation):
 * symbolic (elimination tree, column counts): for each k, for every i < k with C_ik ≠ 0,
 *     walk i → parent(i) → … until a node already marked for k, counting one entry of row
 *     k in each column on the way; parent(i) = k where unset.
 * numeric, row k of the factor (up-looking): solve L₁:k−1 · y = C_1:k−1,k by the sparse
 *     triangular solve along the same tree reach (topological order), then
 *         l_ki = y_i / d_i,   d_k = C_kk − Σ_i l_ki · y_i,
 * all in complex arithmetic (no conjugation: A is complex symmetric, not Hermitian).
 * Complex numbers are kept as separate real and imaginary arrays and multiplied out by hand
 * (no C99 complex: its multiplication calls a NaN-aware helper that is several times slower).
 * Solve: z = P·b, L·w = z, D·v = w, Lᵀ·u = v, x = Pᵀ·u.  The fused solve does the same per
 * column, the block's columns interleaved (entry k of column c at k·nb + c), each factor
 * entry applied to all of them in turn: every column sees the same operations in the same
 * order as alone.
 */
#include "stages/core/sparse/shifted_ldl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct geo_shifted_ldl {
    int n;
    int *perm, *pinv;
    int *Lp, *Li;    /* strict lower factor, by columns */
    double *Lr, *Lm; /* its real and imaginary parts */
    double *Dr, *Dm; /* the diagonal */
};

void geo_shifted_ldl_free(geo_shifted_ldl *f) {
    if (!f) return;
    free(f->perm), free(f->pinv), free(f->Lp), free(f->Li), free(f->Lr), free(f->Lm), free(f->Dr), free(f->Dm);
    free(f);
}

double geo_shifted_ldl_nnz(const geo_shifted_ldl *f) { return f ? (double)f->Lp[f->n] : 0; }

/* parent[] and the column counts Lp[] of the factor of C (symbolic LDL). */
static void symbolic(const geo_csc *A, const int *perm, const int *pinv, int *parent, int *Lp, int *flag) {
    int n = A->n;
    for (int k = 0; k < n; k++) {
        parent[k] = -1, flag[k] = k, Lp[k + 1] = 0;
        int kk = perm[k];
        for (int p = A->p[kk]; p < A->p[kk + 1]; p++)
            for (int i = pinv[A->i[p]]; i < k && flag[i] != k; i = parent[i]) {
                if (parent[i] == -1) parent[i] = k;
                Lp[i + 1]++;
                flag[i] = k;
            }
    }
    Lp[0] = 0;
    for (int k = 0; k < n; k++) Lp[k + 1] += Lp[k];
}

/* Numeric LDL of C − σI; returns the first bad pivot's row or −1. */
static int numeric(const geo_csc *A, geo_shifted_ldl *f, double sr, double si, const int *parent, int *lnz, int *flag,
                   int *pattern, double *yr, double *ym) {
    int n = A->n;
    const int *perm = f->perm, *pinv = f->pinv, *Lp = f->Lp;
    for (int k = 0; k < n; k++) {
        yr[k] = -sr, ym[k] = -si; /* the shift; C_kk (if stored) is added below */
        int top = n, kk = perm[k];
        flag[k] = k, lnz[k] = 0;
        for (int p = A->p[kk]; p < A->p[kk + 1]; p++) {
            int i = pinv[A->i[p]];
            if (i > k) continue;
            yr[i] += A->x[p];
            int len = 0;
            for (; flag[i] != k; i = parent[i]) pattern[len++] = i, flag[i] = k;
            while (len > 0) pattern[--top] = pattern[--len];
        }
        double dr = yr[k], dm = ym[k];
        yr[k] = ym[k] = 0;
        for (; top < n; top++) {
            int i = pattern[top];
            double ar = yr[i], am = ym[i];
            yr[i] = ym[i] = 0;
            int p2 = Lp[i] + lnz[i];
            for (int p = Lp[i]; p < p2; p++) { /* y −= L(:,i)·y_i */
                int r = f->Li[p];
                yr[r] -= f->Lr[p] * ar - f->Lm[p] * am;
                ym[r] -= f->Lr[p] * am + f->Lm[p] * ar;
            }
            /* l_ki = y_i / d_i */
            double er = f->Dr[i], em = f->Dm[i], den = er * er + em * em;
            double lr = (ar * er + am * em) / den, lm = (am * er - ar * em) / den;
            dr -= lr * ar - lm * am, dm -= lr * am + lm * ar;
            f->Li[p2] = k, f->Lr[p2] = lr, f->Lm[p2] = lm;
            lnz[i]++;
        }
        f->Dr[k] = dr, f->Dm[k] = dm;
        if (!(dr * dr + dm * dm > 0) || !isfinite(dr) || !isfinite(dm)) return k;
    }
    return -1;
}

geo_shifted_ldl *geo_shifted_ldl_new(const geo_csc *L, const int *perm, double sr, double si, uf_error *err) {
    int n = L->n;
    geo_shifted_ldl *f = calloc(1, sizeof *f);
    int *work = malloc(sizeof *work * (4 * (size_t)n + 1));
    double *y = malloc(sizeof *y * (2 * (size_t)n + 1));
    if (f) {
        f->n = n;
        f->perm = malloc(sizeof *f->perm * ((size_t)n + 1)), f->pinv = malloc(sizeof *f->pinv * ((size_t)n + 1));
        f->Lp = malloc(sizeof *f->Lp * ((size_t)n + 1));
        f->Dr = malloc(sizeof *f->Dr * ((size_t)n + 1)), f->Dm = malloc(sizeof *f->Dm * ((size_t)n + 1));
    }
    if (!f || !work || !y || !f->perm || !f->pinv || !f->Lp || !f->Dr || !f->Dm) goto nomem;
    for (int k = 0; k < n; k++) f->pinv[k] = -1;
    for (int k = 0; k < n; k++) {
        int j = perm ? perm[k] : k;
        if (j < 0 || j >= n || f->pinv[j] >= 0) {
            UF_ERR(err, UF_EINVAL, NULL, "entry %d of the permutation ('%d') is outside [0, %d) or repeated", k, j, n);
            goto fail;
        }
        f->perm[k] = j, f->pinv[j] = k;
    }
    int *parent = work, *lnz = work + n, *flag = lnz + n, *pattern = flag + n;
    symbolic(L, f->perm, f->pinv, parent, f->Lp, flag);
    size_t nz = (size_t)f->Lp[n] + 1;
    f->Li = malloc(sizeof *f->Li * nz), f->Lr = malloc(sizeof *f->Lr * nz), f->Lm = malloc(sizeof *f->Lm * nz);
    if (!f->Li || !f->Lr || !f->Lm) goto nomem;
    memset(y, 0, sizeof *y * 2 * (size_t)n);
    int bad = numeric(L, f, sr, si, parent, lnz, flag, pattern, y, y + n);
    if (bad >= 0) {
        UF_ERR(err, UF_ENUMERIC, NULL, "the shifted system has a zero or non-finite pivot at row %d (vertex %d)", bad,
               f->perm[bad]);
        goto fail;
    }
    free(work), free(y);
    return f;
nomem:
    UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the complex factor of a %dx%d system", n, n);
fail:
    free(work), free(y);
    geo_shifted_ldl_free(f);
    return NULL;
}

/* One column: x = scale·Im(P ᵀ L⁻ᵀ D⁻¹ L⁻¹ P b), with xr, xm (n each) as workspace. */
static void solve_column(const geo_shifted_ldl *f, const double *b, double scale, double *x, double *xr, double *xm) {
    int n = f->n;
    const int *Lp = f->Lp, *Li = f->Li;
    const double *Lr = f->Lr, *Lm = f->Lm;
    for (int k = 0; k < n; k++) xr[k] = b[f->perm[k]], xm[k] = 0;
    for (int j = 0; j < n; j++) { /* L w = z */
        double ar = xr[j], am = xm[j];
        for (int p = Lp[j]; p < Lp[j + 1]; p++) {
            xr[Li[p]] -= Lr[p] * ar - Lm[p] * am;
            xm[Li[p]] -= Lr[p] * am + Lm[p] * ar;
        }
    }
    for (int j = 0; j < n; j++) { /* D v = w */
        double er = f->Dr[j], em = f->Dm[j], den = er * er + em * em, ar = xr[j], am = xm[j];
        xr[j] = (ar * er + am * em) / den, xm[j] = (am * er - ar * em) / den;
    }
    for (int j = n - 1; j >= 0; j--) { /* Lᵀ u = v */
        double sr = xr[j], sm = xm[j];
        for (int p = Lp[j]; p < Lp[j + 1]; p++) {
            sr -= Lr[p] * xr[Li[p]] - Lm[p] * xm[Li[p]];
            sm -= Lr[p] * xm[Li[p]] + Lm[p] * xr[Li[p]];
        }
        xr[j] = sr, xm[j] = sm;
    }
    for (int k = 0; k < n; k++) x[f->perm[k]] = scale * xm[k];
}

/* The columns are independent: one per thread (each the same serial computation). */
int geo_shifted_ldl_solve_im(const geo_shifted_ldl *f, const double *B, int nrhs, double scale, double *X,
                             uf_error *err) {
    size_t n = (size_t)f->n;
    double *w = malloc(sizeof *w * (2 * n * (size_t)(nrhs > 0 ? nrhs : 1) + 1));
    if (!w) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a solve of %d unknowns", f->n);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (nrhs > 1 && n > 20000)
#endif
    for (int c = 0; c < nrhs; c++)
        solve_column(f, B + (size_t)c * n, scale, X + (size_t)c * n, w + 2 * n * (size_t)c, w + 2 * n * (size_t)c + n);
    free(w);
    return 0;
}

/* Columns c0 .. c0+nb−1 (nb ≤ 4) as solve_column, interleaved in xr, xm (nb·n each).  Inlined
 * once per block size (below), so that the loops over the columns are unrolled. */
static inline void solve_block(const geo_shifted_ldl *f, const double *B, int nb, double scale, double *X, double *xr,
                               double *xm) {
    const int n = f->n;
    const size_t ns = (size_t)n;
    const int *Lp = f->Lp, *Li = f->Li;
    const double *Lr = f->Lr, *Lm = f->Lm;
    for (int k = 0; k < n; k++)
        for (int c = 0; c < nb; c++)
            xr[(size_t)k * nb + c] = B[c * ns + (size_t)f->perm[k]], xm[(size_t)k * nb + c] = 0;
    for (int j = 0; j < n; j++) { /* L w = z */
        double ar[4], am[4];
        for (int c = 0; c < nb; c++) ar[c] = xr[(size_t)j * nb + c], am[c] = xm[(size_t)j * nb + c];
        for (int p = Lp[j]; p < Lp[j + 1]; p++) {
            const double lr = Lr[p], lm = Lm[p];
            double *yr = xr + (size_t)Li[p] * nb, *ym = xm + (size_t)Li[p] * nb;
            for (int c = 0; c < nb; c++) {
                yr[c] -= lr * ar[c] - lm * am[c];
                ym[c] -= lr * am[c] + lm * ar[c];
            }
        }
    }
    for (int j = 0; j < n; j++) { /* D v = w */
        const double er = f->Dr[j], em = f->Dm[j], den = er * er + em * em;
        for (int c = 0; c < nb; c++) {
            const double ar = xr[(size_t)j * nb + c], am = xm[(size_t)j * nb + c];
            xr[(size_t)j * nb + c] = (ar * er + am * em) / den, xm[(size_t)j * nb + c] = (am * er - ar * em) / den;
        }
    }
    for (int j = n - 1; j >= 0; j--) { /* Lᵀ u = v */
        double sr[4], sm[4];
        for (int c = 0; c < nb; c++) sr[c] = xr[(size_t)j * nb + c], sm[c] = xm[(size_t)j * nb + c];
        for (int p = Lp[j]; p < Lp[j + 1]; p++) {
            const double lr = Lr[p], lm = Lm[p], *yr = xr + (size_t)Li[p] * nb, *ym = xm + (size_t)Li[p] * nb;
            for (int c = 0; c < nb; c++) {
                sr[c] -= lr * yr[c] - lm * ym[c];
                sm[c] -= lr * ym[c] + lm * yr[c];
            }
        }
        for (int c = 0; c < nb; c++) xr[(size_t)j * nb + c] = sr[c], xm[(size_t)j * nb + c] = sm[c];
    }
    for (int k = 0; k < n; k++)
        for (int c = 0; c < nb; c++) X[c * ns + (size_t)f->perm[k]] = scale * xm[(size_t)k * nb + c];
}

int geo_shifted_ldl_solve_im_fused(const geo_shifted_ldl *f, const double *B, int nrhs, double scale, double *X,
                                   uf_error *err) {
    const size_t n = (size_t)f->n;
    const int nb = nrhs < 4 ? (nrhs > 0 ? nrhs : 1) : 4;
    double *w = malloc(sizeof *w * (2 * n * (size_t)nb + 1));
    if (!w) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a solve of %d unknowns", f->n);
    for (int c = 0; c < nrhs; c += nb) {
        const int m = nrhs - c < nb ? nrhs - c : nb;
        const double *b = B + (size_t)c * n;
        double *x = X + (size_t)c * n, *wr = w, *wm = w + n * (size_t)m;
        switch (m) { /* constant block sizes */
            case 1: solve_block(f, b, 1, scale, x, wr, wm); break;
            case 2: solve_block(f, b, 2, scale, x, wr, wm); break;
            case 3: solve_block(f, b, 3, scale, x, wr, wm); break;
            default: solve_block(f, b, 4, scale, x, wr, wm); break;
        }
    }
    free(w);
    return 0;
}
