/* tests/core/sparse/sparse_test.c: the CHOLMOD wrapper — every ordering and both factor kinds
 * solve diag(M) − δL exactly (small residual, identical solutions), refactorising with new
 * values reuses the analysis, factor-preconditioned CG converges to the direct solution,
 * and an indefinite matrix is reported and then solved by the UMFPACK fallback. */
#include "stages/core/sparse/sparse.h"

#include <stdlib.h>

#include "stages/core/sparse/laplacian.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

typedef struct sys {
    fx_mesh m;
    geo_csc L;
    double *M, *B;
} sys;

static sys make_sys(void) {
    double c[3] = {50, 60, 70};
    sys s = {fx_icosphere(3, 30, c), {0}, NULL, NULL};
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(s.m.V, s.m.nv, s.m.F, s.m.nf, &s.L, &err), &err);
    s.M = malloc(sizeof(double) * (size_t)s.m.nv);
    s.B = malloc(sizeof(double) * 3 * (size_t)s.m.nv);
    geo_massmatrix_barycentric(s.m.V, s.m.nv, s.m.F, s.m.nf, s.M);
    for (int i = 0; i < s.m.nv; i++)
        for (int d = 0; d < 3; d++) s.B[d * s.m.nv + i] = s.M[i] * s.m.V[3 * i + d];
    return s;
}

static void free_sys(sys *s) {
    fx_free(&s->m), geo_csc_free(&s->L), free(s->M), free(s->B);
}

/* max relative residual ‖B − (diag(d) + αL)X‖∞ / ‖B‖∞ */
static double residual(const sys *s, const double *d, double alpha, const double *X) {
    int n = s->m.nv;
    double *y = malloc(sizeof(double) * (size_t)n), worst = 0, bn = 0;
    for (int c = 0; c < 3; c++) {
        geo_csc_mul(&s->L, X + c * n, y);
        for (int i = 0; i < n; i++) {
            double r = s->B[c * n + i] - (d[i] * X[c * n + i] + alpha * y[i]);
            worst = fmax(worst, fabs(r)), bn = fmax(bn, fabs(s->B[c * n + i]));
        }
    }
    free(y);
    return worst / bn;
}

static void every_ordering_solves_the_flow_system_to_round_off(void) {
    sys s = make_sys();
    int n = s.m.nv;
    double *X0 = malloc(sizeof(double) * 3 * (size_t)n), *X = malloc(sizeof(double) * 3 * (size_t)n);
    uf_error err;
    uf_error_clear(&err);
    for (int o = 0; o < 4; o++)
        for (int sup = 0; sup < 2; sup++) {
            geo_spd_opts opts = {(geo_ordering)o, sup};
            geo_spd *sp = geo_spd_new(&s.L, &opts, &err);
            CHECK(sp != NULL);
            if (!sp) continue;
            geo_spd_set(sp, s.M, -1e-1, &s.L);
            CHECK_OK(geo_spd_factor(sp, &err), &err);
            CHECK_OK(geo_spd_solve(sp, s.B, 3, o + sup ? X : X0, &err), &err);
            CHECK(residual(&s, s.M, -1e-1, o + sup ? X : X0) < 1e-13);
            if (o + sup)
                for (int k = 0; k < 3 * n; k++) CHECK_NEAR(X[k], X0[k], 1e-11 * fabs(X0[k]) + 1e-12);
            CHECK(geo_spd_get_stats(sp).nnz_factor >= s.L.p[n] / 2);
            geo_spd_free(sp);
        }
    free(X0), free(X);
    free_sys(&s);
}

static void refactorising_and_factor_preconditioned_cg_agree_with_a_fresh_solve(void) {
    sys s = make_sys();
    int n = s.m.nv;
    double *d2 = malloc(sizeof(double) * (size_t)n), *X = malloc(sizeof(double) * 3 * (size_t)n),
           *Y = malloc(sizeof(double) * 3 * (size_t)n);
    for (int i = 0; i < n; i++) d2[i] = s.M[i] * (1.0 + 0.05 * sin(i)); /* a later step's mass */
    uf_error err;
    uf_error_clear(&err);
    geo_spd_opts opts = {GEO_ORDER_NESDIS, 0};
    geo_spd *sp = geo_spd_new(&s.L, &opts, &err);
    geo_spd_set(sp, s.M, -1e-1, &s.L);
    CHECK_OK(geo_spd_factor(sp, &err), &err);
    geo_spd_set(sp, d2, -1e-1, &s.L); /* new values, old factor: CG */
    for (int k = 0; k < 3 * n; k++) Y[k] = s.B[k] / d2[k % n]; /* any warm start */
    CHECK_OK(geo_spd_pcg(sp, s.B, 3, Y, 1e-14, 200, &err), &err);
    CHECK(geo_spd_get_stats(sp).pcg_iterations > 0);
    CHECK(residual(&s, d2, -1e-1, Y) < 1e-13);
    CHECK_OK(geo_spd_factor(sp, &err), &err); /* refactorise with the new values */
    CHECK_OK(geo_spd_solve(sp, s.B, 3, X, &err), &err);
    CHECK(residual(&s, d2, -1e-1, X) < 1e-13);
    for (int k = 0; k < 3 * n; k++) CHECK_NEAR(Y[k], X[k], 1e-11 * fabs(X[k]) + 1e-12);
    /* a CG budget too small is an error, not a silent wrong answer */
    for (int k = 0; k < 3 * n; k++) Y[k] = 0;
    geo_spd_set(sp, s.M, -1e-1, &s.L);
    CHECK(geo_spd_pcg(sp, s.B, 3, Y, 1e-300, 2, &err) == UF_ENUMERIC);
    geo_spd_free(sp);
    free(d2), free(X), free(Y);
    free_sys(&s);
}

static void indefinite_matrix_is_reported_and_solved_by_lu(void) {
    sys s = make_sys();
    int n = s.m.nv;
    double *d = malloc(sizeof(double) * (size_t)n), *X = malloc(sizeof(double) * 3 * (size_t)n);
    for (int i = 0; i < n; i++) d[i] = i % 7 ? s.M[i] : -5.0 * s.M[i];
    uf_error err;
    uf_error_clear(&err);
    for (int sup = 0; sup < 2; sup++) {
        geo_spd_opts opts = {GEO_ORDER_AMD, sup};
        geo_spd *sp = geo_spd_new(&s.L, &opts, &err);
        geo_spd_set(sp, d, -1e-3, &s.L);
        uf_error e2;
        uf_error_clear(&e2);
        CHECK(geo_spd_factor(sp, &e2) == UF_ENUMERIC);
        CHECK(strstr(e2.msg, "positive definite") != NULL);
        CHECK(geo_spd_solve(sp, s.B, 3, X, &e2) == UF_EINTERNAL);
        CHECK_OK(geo_spd_solve_lu(sp, s.B, 3, X, &err), &err);
        CHECK(residual(&s, d, -1e-3, X) < 1e-10);
        geo_spd_free(sp);
    }
    geo_spd_free(NULL);
    free(d), free(X);
    free_sys(&s);
}

int main(void) {
    UF_RUN(every_ordering_solves_the_flow_system_to_round_off);
    UF_RUN(refactorising_and_factor_preconditioned_cg_agree_with_a_fresh_solve);
    UF_RUN(indefinite_matrix_is_reported_and_solved_by_lu);
    return uf_test_done();
}
