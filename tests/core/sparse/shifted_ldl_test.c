/* tests/core/sparse/shifted_ldl_test.c: the complex symmetric LDLᵀ of L − σI — on a cotangent
 * Laplacian, scale·Im((L − σI)⁻¹b) solves the real S = β(L − σI)(L − σ̄I) = γI − αL + βL² to
 * rounding, whatever the permutation (natural, METIS, reversed); X may alias B; a repeated
 * permutation entry and a zero pivot are refused; the fused solve gives the per-column solve's
 * bytes for 1 to 9 right-hand sides (blocks of 4, 4 and 1), in place too. */
#include "stages/core/sparse/shifted_ldl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/sparse.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

/* r = b − S·x with S = γI − αL + βL², relative to |b| (max norms) */
static double rel_residual(const geo_csc *L, double g, double a, double be, const double *x, const double *b) {
    int n = L->n;
    double *t = malloc(sizeof *t * 2 * (size_t)n), *u = t + n, r = 0, m = 0;
    geo_csc_mul(L, x, t);
    geo_csc_mul(L, t, u);
    for (int i = 0; i < n; i++) {
        r = fmax(r, fabs(b[i] - (g * x[i] - a * t[i] + be * u[i])));
        m = fmax(m, fabs(b[i]));
    }
    free(t);
    return r / m;
}

static void solves_the_real_product_system_under_any_permutation(void) {
    const double c[3] = {1, 2, 3};
    fx_mesh m = fx_icosphere(3, 5, c);
    uf_error err;
    uf_error_clear(&err);
    geo_csc L = {0};
    CHECK_OK(geo_cotmatrix(m.V, m.nv, m.F, m.nf, &L, &err), &err);
    int n = L.n;
    const double al = 0.1, be = 0.5, g = 1.0, sr = al / (2 * be), si = sqrt(4 * be * g - al * al) / (2 * be);
    double *B = malloc(sizeof *B * 2 * (size_t)n), *X = malloc(sizeof *X * 2 * (size_t)n * 3);
    for (int i = 0; i < 2 * n; i++) B[i] = sin(0.7 * i) + 0.001 * i;
    geo_spd_opts so = {GEO_ORDER_METIS, 0};
    geo_spd *ord = geo_spd_new(&L, &so, &err);
    CHECK(ord != NULL);
    int *rev = malloc(sizeof *rev * (size_t)n);
    for (int k = 0; k < n; k++) rev[k] = n - 1 - k;
    const int *perms[3] = {NULL, ord ? geo_spd_perm(ord) : NULL, rev};
    for (int v = 0; v < 3; v++) {
        geo_shifted_ldl *f = geo_shifted_ldl_new(&L, perms[v], sr, si, &err);
        CHECK(f != NULL);
        if (!f) continue;
        CHECK(geo_shifted_ldl_nnz(f) >= n - 1);
        double *x = X + (size_t)v * 2 * n;
        CHECK_OK(geo_shifted_ldl_solve_im(f, B, 2, 1.0 / (be * si), x, &err), &err);
        for (int col = 0; col < 2; col++) {
            double e = rel_residual(&L, g, al, be, x + (size_t)col * n, B + (size_t)col * n);
            printf("  permutation %d, column %d: residual %.2e\n", v, col, e);
            CHECK(e < 1e-13);
        }
        if (v > 0)
            for (int i = 0; i < 2 * n; i++) CHECK_NEAR(x[i], X[i], 1e-12 * (1 + fabs(X[i])));
        /* in place */
        double *Y = malloc(sizeof *Y * 2 * (size_t)n);
        memcpy(Y, B, sizeof *Y * 2 * (size_t)n);
        CHECK_OK(geo_shifted_ldl_solve_im(f, Y, 2, 1.0 / (be * si), Y, &err), &err);
        CHECK(memcmp(Y, x, sizeof *Y * 2 * (size_t)n) == 0);
        free(Y);
        geo_shifted_ldl_free(f);
    }
    geo_shifted_ldl_free(NULL);
    free(B), free(X), free(rev);
    geo_spd_free(ord);
    geo_csc_free(&L);
    fx_free(&m);
}

static void bad_permutations_and_zero_pivots_are_refused(void) {
    /* 2×2: [[1, 0.5], [0.5, 2]] */
    int p[3] = {0, 2, 4}, i[4] = {0, 1, 0, 1};
    double x[4] = {1, 0.5, 0.5, 2};
    geo_csc A = {2, p, i, x};
    uf_error err;
    uf_error_clear(&err);
    int bad[2] = {1, 1}, out[2] = {0, 2};
    CHECK(geo_shifted_ldl_new(&A, bad, 0, 1, &err) == NULL);
    CHECK_INT(err.code, UF_EINVAL);
    uf_error_clear(&err);
    CHECK(geo_shifted_ldl_new(&A, out, 0, 1, &err) == NULL);
    CHECK_INT(err.code, UF_EINVAL);
    uf_error_clear(&err);
    /* σ = 1 (real): the first pivot A_00 − 1 is exactly zero */
    CHECK(geo_shifted_ldl_new(&A, NULL, 1, 0, &err) == NULL);
    CHECK_INT(err.code, UF_ENUMERIC);
    uf_error_clear(&err);
    geo_shifted_ldl *f = geo_shifted_ldl_new(&A, NULL, 0, 1, &err);
    CHECK(f != NULL);
    geo_shifted_ldl_free(f);
}

static void the_fused_solve_gives_the_same_bytes_as_the_per_column_one(void) {
    const double c[3] = {0, 0, 0};
    fx_mesh m = fx_icosphere(3, 2, c);
    uf_error err;
    uf_error_clear(&err);
    geo_csc L = {0};
    CHECK_OK(geo_cotmatrix(m.V, m.nv, m.F, m.nf, &L, &err), &err);
    const int n = L.n, R = 9;
    const double si = sqrt(1.99);
    geo_spd_opts so = {GEO_ORDER_METIS, 0};
    geo_spd *ord = geo_spd_new(&L, &so, &err);
    geo_shifted_ldl *f = ord ? geo_shifted_ldl_new(&L, geo_spd_perm(ord), 0.1, si, &err) : NULL;
    CHECK(f != NULL);
    double *B = malloc(sizeof *B * (size_t)n * R), *X = malloc(sizeof *X * (size_t)n * R),
           *Y = malloc(sizeof *Y * (size_t)n * R);
    for (int i = 0; i < n * R; i++) B[i] = cos(0.37 * i) - 0.002 * i;
    for (int r = 1; f && r <= R; r++) {
        CHECK_OK(geo_shifted_ldl_solve_im(f, B, r, 2.0 / si, X, &err), &err);
        CHECK_OK(geo_shifted_ldl_solve_im_fused(f, B, r, 2.0 / si, Y, &err), &err);
        CHECK(memcmp(X, Y, sizeof *X * (size_t)n * r) == 0);
        memcpy(Y, B, sizeof *Y * (size_t)n * r);
        CHECK_OK(geo_shifted_ldl_solve_im_fused(f, Y, r, 2.0 / si, Y, &err), &err);
        CHECK(memcmp(X, Y, sizeof *X * (size_t)n * r) == 0);
    }
    CHECK(rel_residual(&L, 1.0, 0.1, 0.5, Y + (size_t)n * (R - 1), B + (size_t)n * (R - 1)) < 1e-13);
    free(B), free(X), free(Y);
    geo_shifted_ldl_free(f);
    geo_spd_free(ord);
    geo_csc_free(&L);
    fx_free(&m);
}

int main(void) {
    UF_RUN(solves_the_real_product_system_under_any_permutation);
    UF_RUN(bad_permutations_and_zero_pivots_are_refused);
    UF_RUN(the_fused_solve_gives_the_same_bytes_as_the_per_column_one);
    return uf_test_done();
}
