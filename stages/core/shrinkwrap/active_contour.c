/* stages/core/shrinkwrap/active_contour.c: parametric_mesh_constant_img_flow — implicit active-contour
 * steps of a mesh along an external unit vector field (see active_contour.h).
 *
 * Active-contour branch.  With L = cotmatrix(V0, F) (symmetric, L·1 = 0, −L ⪰ 0),
 *     S = γI − αL + βL²,   (L²)_ij = Σ_k L_ik L_kj  over the common neighbours k of i and j,
 * is SPD with eigenvalues ≥ γ, and S·1 = γ·1, so 1ᵀS⁻¹ = 1ᵀ/γ: for γ = 1 a step keeps the
 * vertex mean of U + lr·g.  S has the pattern of the 2-ring; it is assembled column by
 * column (Gustavson: column j of L² = Σ_k L_kj · column k of L, k ascending), so entry
 * (i,j) and entry (j,i) add the same products in the same order: S is exactly symmetric.
 * It is analysed and factorised once (CHOLMOD, METIS, supernodal), then each step is
 *     g_i = field(U_i),  g_i ← g_i/(|g_i| + 1e-12),  U ← S⁻¹(U + lr·g)   (3 right-hand sides).
 * Shifted solve (the default when β > 0 and α² < 4βγ): βx² − αx + γ has the complex roots
 * σ, σ̄ = (α ± i√(4βγ − α²))/(2β), so S = β(L − σI)(L − σ̄I) and, by partial fractions
 * (1/((x−σ)(x−σ̄)) = Im(1/(x−σ))/Im σ for real x), S⁻¹b = Im((L − σI)⁻¹b)/(β·Im σ): S is
 * never assembled; L − σI (the 1-ring pattern) is factorised once by a complex symmetric
 * LDLᵀ in the METIS order of L (stages/core/sparse/shifted_ldl.h).  It is better conditioned
 * than S: |λ − σ| ≥ Im σ for every eigenvalue λ of L, while S's condition grows as λ².
 * Conformalize branch: S_t = M(U) − δ·L, M the barycentric lumped mass of the current U; the
 * pattern of L is analysed once, S_t refactorised numerically every step, and
 *     U ← S_t⁻¹ M(U)(U + lr·g).
 * Positions are kept column-major (one column per axis) for the solver and transposed to
 * rows for the field sampling.
 */
#include "stages/core/shrinkwrap/active_contour.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"
#include "stages/core/shrinkwrap/attract_field.h"
#include "stages/core/sparse/shifted_ldl.h"
#include "stages/core/sparse/sparse.h"

geo_active_contour_opts geo_active_contour_opts_default(void) {
    return (geo_active_contour_opts){.niters = 10, .step_size = 1.0, .alpha = 0.1, .beta = 0.5, .gamma = 1.0,
                                     .conformalize = 0, .deltaL = 5e-4,
                                     .solver = GEO_AC_SHIFTED, .stats = NULL};
}

static int check_opts(const geo_active_contour_opts *o, uf_error *err) {
    if (o->niters < 0) return UF_ERR(err, UF_EINVAL, NULL, "'niters' must be >= 0, got '%d'", o->niters);
    if (!isfinite(o->step_size)) return UF_ERR(err, UF_EINVAL, NULL, "'step_size' must be finite");
    if (!(o->alpha >= 0 && isfinite(o->alpha)) || !(o->beta >= 0 && isfinite(o->beta)))
        return UF_ERR(err, UF_EINVAL, NULL, "'alpha' and 'beta' must be finite and >= 0, got '%g' and '%g'", o->alpha,
                      o->beta);
    if (!(o->gamma > 0 && isfinite(o->gamma)))
        return UF_ERR(err, UF_EINVAL, NULL, "'gamma' must be finite and > 0, got '%g'", o->gamma);
    if (o->conformalize && !(o->deltaL >= 0 && isfinite(o->deltaL)))
        return UF_ERR(err, UF_EINVAL, NULL, "'deltaL' must be finite and >= 0, got '%g'", o->deltaL);
    if (o->solver != GEO_AC_DIRECT && o->solver != GEO_AC_SHIFTED)
        return UF_ERR(err, UF_EINVAL, NULL, "unknown active-contour solver '%d'", (int)o->solver);
    return 0;
}

/* L of V0 with all entries finite, else UF_ENUMERIC naming the first zero-area face. */
static int finite_laplacian(const double *V0, int nv, const int32_t *F, int nf, geo_csc *L, uf_error *err) {
    for (long k = 0; k < 3L * nv; k++)
        if (!isfinite(V0[k]))
            return UF_ERR(err, UF_EINVAL, NULL, "vertex %ld has a non-finite coordinate", k / 3);
    int rc = geo_cotmatrix(V0, nv, F, nf, L, err);
    if (rc) return rc;
    if (geo_csc_finite(L)) return 0;
    int bad = -1;
    double *A2 = malloc(sizeof *A2 * ((size_t)nf + 1));
    if (A2) {
        geo_doublearea(V0, F, nf, A2);
        for (int f = 0; f < nf && bad < 0; f++)
            if (!(A2[f] > 0)) bad = f;
        free(A2);
    }
    geo_csc_free(L);
    if (bad >= 0)
        return UF_ERR(err, UF_ENUMERIC, NULL,
                      "the cotangent Laplacian has non-finite entries: degenerate (zero-area) triangles, e.g. face %d",
                      bad);
    return UF_ERR(err, UF_ENUMERIC, NULL, "the cotangent Laplacian has non-finite entries: degenerate triangles");
}

/* S = γI − αL + βL² (full symmetric CSC, rows ascending) from L. */
static int assemble_system(const geo_csc *L, double gamma, double alpha, double beta, geo_csc *S, uf_error *err) {
    int n = L->n;
    int *mark = malloc(sizeof *mark * (size_t)n);
    double *acc = malloc(sizeof *acc * (size_t)n);
    S->n = n;
    S->p = malloc(sizeof *S->p * ((size_t)n + 1));
    S->i = NULL, S->x = NULL;
    int rc = 0;
    if (!mark || !acc || !S->p) goto nomem;
    /* symbolic: column j of S has the union of the patterns of the columns k ∈ col j of L */
    for (int i = 0; i < n; i++) mark[i] = -1;
    S->p[0] = 0;
    for (int j = 0; j < n; j++) {
        int cnt = 0;
        for (int a = L->p[j]; a < L->p[j + 1]; a++) {
            int k = L->i[a];
            for (int b = L->p[k]; b < L->p[k + 1]; b++)
                if (mark[L->i[b]] != j) mark[L->i[b]] = j, cnt++;
        }
        if ((long)S->p[j] + cnt > 0x7fffffffL) goto nomem;
        S->p[j + 1] = S->p[j] + cnt;
    }
    S->i = malloc(sizeof *S->i * ((size_t)S->p[n] + 1));
    S->x = malloc(sizeof *S->x * ((size_t)S->p[n] + 1));
    if (!S->i || !S->x) goto nomem;
    for (int i = 0; i < n; i++) mark[i] = -1;
    for (int j = 0; j < n; j++) {
        int *rows = S->i + S->p[j], cnt = 0;
        for (int a = L->p[j]; a < L->p[j + 1]; a++) {
            int k = L->i[a];
            double lkj = L->x[a];
            for (int b = L->p[k]; b < L->p[k + 1]; b++) {
                int i = L->i[b];
                if (mark[i] != j) mark[i] = j, acc[i] = 0.0, rows[cnt++] = i;
                acc[i] += L->x[b] * lkj;
            }
        }
        for (int a = 1; a < cnt; a++) { /* insertion sort: columns hold a few dozen rows */
            int r = rows[a], b = a - 1;
            for (; b >= 0 && rows[b] > r; b--) rows[b + 1] = rows[b];
            rows[b + 1] = r;
        }
        double *x = S->x + S->p[j];
        for (int a = 0; a < cnt; a++) x[a] = beta * acc[rows[a]];
        /* − αL_ij: the pattern of column j of L lies inside that of S (k = j above) */
        for (int a = L->p[j], b = 0; a < L->p[j + 1]; a++) {
            while (rows[b] != L->i[a]) b++;
            x[b] -= alpha * L->x[a];
            if (L->i[a] == j) x[b] += gamma;
        }
    }
    goto out;
nomem:
    geo_csc_free(S);
    rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the active-contour system of %d vertices", n);
out:
    free(mark);
    free(acc);
    return rc;
}

int geo_active_contour_system(const double *V0, int nv, const int32_t *F, int nf, const geo_active_contour_opts *o,
                              geo_csc *S, uf_error *err) {
    geo_csc_free(S);
    if (nv < 1 || nf < 1)
        return UF_ERR(err, UF_EINVAL, NULL, "an active contour needs a mesh, got %d vertices and %d faces", nv, nf);
    int rc = check_opts(o, err);
    geo_csc L = {0};
    if (!rc) rc = finite_laplacian(V0, nv, F, nf, &L, err);
    if (!rc) rc = assemble_system(&L, o->gamma, o->alpha, o->beta, S, err);
    geo_csc_free(&L);
    return rc;
}

/* g ← field(P) normalised (rows), B ← X + lr·g (columns). */
static void forcing(const double *field, const size_t dims[3], const double *P, int n, double lr, const double *X,
                    double *g, double *B) {
    geo_field_sample(field, dims, P, (size_t)n, g);
    for (int i = 0; i < n; i++) {
        double *gi = g + 3 * (size_t)i;
        double s = sqrt(gi[0] * gi[0] + gi[1] * gi[1] + gi[2] * gi[2]) + 1e-12;
        for (int c = 0; c < 3; c++) B[(size_t)c * n + i] = X[(size_t)c * n + i] + lr * (gi[c] / s);
    }
}

static void to_rows(const double *X, int n, double *P) {
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) P[3 * (size_t)i + c] = X[(size_t)c * n + i];
}

/* The two direct flows on prepared buffers: X (3n, columns) in/out, P, g, B (3n each), M (n). */
static int flow(const geo_csc *L, const geo_csc *S, const int32_t *F, int nf, const double *field,
                const size_t dims[3], const geo_active_contour_opts *o, double *X, double *P, double *g, double *B,
                double *M, uf_error *err) {
    int n = L->n, rc = 0;
    /* The 2-ring S: METIS + supernodal (≈ 40 % fewer flops than AMD at 90k vertices, which
     * outweighs its slower analysis with Debian's reference BLAS).  The 1-ring M − δL,
     * refactorised every step: AMD + simplicial, as cMCF. */
    geo_spd_opts so = S ? (geo_spd_opts){GEO_ORDER_METIS, 1} : (geo_spd_opts){GEO_ORDER_AMD, 0};
    geo_spd *sp = geo_spd_new(S ? S : L, &so, err);
    if (!sp) return err && err->code ? err->code : UF_ENUMERIC;
    if (S) { /* A = diag(0) + 1·S, factorised once */
        memset(M, 0, sizeof *M * (size_t)n);
        geo_spd_set(sp, M, 1.0, S);
        rc = geo_spd_factor(sp, err);
    }
    for (int t = 0; t < o->niters && !rc; t++) {
        to_rows(X, n, P);
        forcing(field, dims, P, n, o->step_size, X, g, B);
        if (!S) {
            geo_massmatrix_barycentric(P, n, F, nf, M);
            for (int c = 0; c < 3; c++)
                for (int i = 0; i < n; i++) B[(size_t)c * n + i] *= M[i];
            geo_spd_set(sp, M, -o->deltaL, L);
            rc = geo_spd_factor(sp, err);
        }
        if (!rc) rc = geo_spd_solve(sp, B, 3, X, err);
    }
    if (rc == UF_ENUMERIC && err) uf_error_context(err, "while solving the active-contour system of %d vertices", n);
    geo_spd_free(sp);
    return rc;
}

/* The shifted branch (α² < 4βγ, β > 0): S = β(L − σI)(L − σ̄I) with σ = (α + i·√(4βγ − α²))/(2β),
 * so S⁻¹b = Im((L − σI)⁻¹b)/(β·Im σ): one complex 1-ring factor (METIS order of L) instead
 * of the 2-ring S.  Returns 0 and sets *done when it ran; *done = 0 (not an error) when
 * the factor met a bad pivot, for the direct branch to take over from the start. */
static int flow_shifted(const geo_csc *L, const double *field, const size_t dims[3], const geo_active_contour_opts *o,
                        double *X, double *P, double *g, double *B, int *done, uf_error *err) {
    int n = L->n, rc = 0;
    double sr = o->alpha / (2 * o->beta), si = sqrt(4 * o->beta * o->gamma - o->alpha * o->alpha) / (2 * o->beta);
    *done = 0;
    geo_spd_opts so = {GEO_ORDER_METIS, 0};
    geo_spd *order = geo_spd_new(L, &so, err); /* analysis only: the fill-reducing order of L */
    if (!order) return err && err->code ? err->code : UF_ENUMERIC;
    uf_error ferr;
    uf_error_clear(&ferr);
    geo_shifted_ldl *f = geo_shifted_ldl_new(L, geo_spd_perm(order), sr, si, &ferr);
    geo_spd_free(order);
    if (!f) return ferr.code == UF_ENUMERIC ? 0 : (*err = ferr, ferr.code);
    for (int t = 0; t < o->niters && !rc; t++) {
        to_rows(X, n, P);
        forcing(field, dims, P, n, o->step_size, X, g, B);
        rc = geo_shifted_ldl_solve_im(f, B, 3, 1.0 / (o->beta * si), X, err);
    }
    geo_shifted_ldl_free(f);
    *done = !rc;
    return rc;
}

int geo_active_contour(const double *V0, int nv, const int32_t *F, int nf, const double *field,
                       const size_t dims[3], const geo_active_contour_opts *o, double *U, uf_error *err) {
    if (nv < 1 || nf < 1)
        return UF_ERR(err, UF_EINVAL, NULL, "an active contour needs a mesh, got %d vertices and %d faces", nv, nf);
    if (!dims[0] || !dims[1] || !dims[2])
        return UF_ERR(err, UF_EINVAL, NULL, "the field grid has a zero size (%zux%zux%zu)", dims[0], dims[1],
                      dims[2]);
    int rc = check_opts(o, err);
    if (rc) return rc;
    size_t n3 = 3 * (size_t)nv;
    geo_csc L = {0}, S = {0};
    double *X = malloc(sizeof *X * (4 * n3 + (size_t)nv));
    if (!X) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for an active contour of %d vertices", nv);
    double *P = X + n3, *g = P + n3, *B = g + n3, *M = B + n3;
    rc = finite_laplacian(V0, nv, F, nf, &L, err);
    int done = 0;
    if (!rc) {
        for (int i = 0; i < nv; i++)
            for (int c = 0; c < 3; c++) X[(size_t)c * nv + i] = V0[3 * (size_t)i + c];
        if (!o->conformalize && o->solver == GEO_AC_SHIFTED && o->beta > 0 &&
            o->alpha * o->alpha < 4 * o->beta * o->gamma)
            rc = flow_shifted(&L, field, dims, o, X, P, g, B, &done, err);
    }
    if (!rc && !done) {
        if (!o->conformalize) rc = assemble_system(&L, o->gamma, o->alpha, o->beta, &S, err);
        if (!rc) rc = flow(&L, o->conformalize ? NULL : &S, F, nf, field, dims, o, X, P, g, B, M, err);
    }
    if (o->stats) o->stats->n_shifted += done, o->stats->n_direct += !rc && !done;
    if (!rc) to_rows(X, nv, U);
    geo_csc_free(&L);
    geo_csc_free(&S);
    free(X);
    return rc;
}
