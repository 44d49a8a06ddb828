/* tests/core/topography/mesh_flow_test.c: the inward active-contour flow — the operator
 * S = I + 0.1·L_p + 0.5·L_p² (symmetric, S·1 = 1, ≥ I), a uniform field translating the mesh
 * exactly, the solve, the robust Laplacian's non-negative weights on a perturbed uv mesh, the
 * shifted 1-ring solve against the direct 2-ring one and its thread invariance. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/topography/mesh_flow.h"
#include "stages/core/topography/uv_mesh.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* A uv sphere of radius R about c, perturbed by jitter·R at random (0: analytic). */
static double *uv_sphere(int M, int N, double R, const double c[3], double jitter, pyc_rng *rng) {
    double *X = malloc(sizeof *X * 3 * M * N);
    for (int r = 0; r < M; r++)
        for (int k = 0; k < N; k++) {
            const double th = -M_PI + M_PI * r / (M - 1), ph = -M_PI + 2 * M_PI * (k % (N - 1)) / (N - 1);
            double *p = X + 3 * (r * N + k);
            p[0] = c[0] + R * sin(th) * cos(ph), p[1] = c[1] + R * sin(th) * sin(ph), p[2] = c[2] + R * cos(th);
            if (jitter > 0 && r > 0 && r < M - 1 && k < N - 1)
                for (int a = 0; a < 3; a++) p[a] += jitter * R * (pyc_uniform(rng) - 0.5);
        }
    for (int r = 1; r < M - 1; r++) memcpy(X + 3 * (r * N + N - 1), X + 3 * r * N, sizeof *X * 3);
    return X;
}

static void the_robust_laplacian_should_have_non_negative_weights_where_cotan_has_not(void) {
    const int M = 30, N = 41;
    pyc_rng rng = {4};
    double *X = uv_sphere(M, N, 10, (const double[3]){0, 0, 0}, 0.02, &rng);
    int32_t *F;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    double *V = malloc(sizeof *V * 3 * nv), *Mass = malloc(sizeof *Mass * nv);
    geo_topo_uv_mesh_vertices(X, M, N, V);
    geo_csc L = {0}, C = {0};
    CHECK_OK(geo_robust_laplacian(V, nv, F, nf, 1e-5, &L, Mass, &err), &err);
    CHECK_OK(geo_cotmatrix(V, nv, F, nf, &C, &err), &err);
    int neg_robust = 0, neg_cot = 0;
    double rowsum = 0;
    for (int j = 0; j < L.n; j++) {
        double s = 0;
        for (int p = L.p[j]; p < L.p[j + 1]; p++) {
            s += L.x[p];
            if (L.i[p] != j && L.x[p] < 0) neg_robust++;
        }
        rowsum = fmax(rowsum, fabs(s));
        for (int p = C.p[j]; p < C.p[j + 1]; p++) neg_cot += C.i[p] != j && C.x[p] < -1e-12;
    }
    CHECK_INT(neg_robust, 0); /* the maximum principle after the Delaunay flips */
    CHECK(neg_cot > 0);       /* the perturbation makes some plain cotan weights negative */
    CHECK(rowsum < 1e-10);
    geo_csc_free(&L), geo_csc_free(&C);
    free(X), free(V), free(Mass), free(F);
}

static void a_uniform_field_should_translate_the_mesh_and_the_solve_should_hold(void) {
    const int M = 24, N = 33, K = 4;
    pyc_rng rng = {9};
    double *X = uv_sphere(M, N, 6, (const double[3]){10, 10, 10}, 0.01, &rng);
    int32_t *F;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    double *V = malloc(sizeof *V * 3 * nv), *U = malloc(sizeof *U * 3 * nv * (K + 1)), *W = malloc(sizeof *W * 3 * nv * (K + 1));
    geo_topo_uv_mesh_vertices(X, M, N, V);
    const size_t d[3] = {21, 21, 21}, n = 21 * 21 * 21;
    double *gx = calloc(n, sizeof *gx), *gy = calloc(n, sizeof *gy), *g0 = calloc(n, sizeof *g0);
    for (size_t e = 0; e < n; e++) gy[e] = 0.5;
    geo_topo_field up = geo_topo_field_of(d, gx, gy, gx, 1), none = geo_topo_field_of(d, g0, g0, g0, 1);
    geo_topo_flow_opts o;
    o = geo_topo_flow_opts_default();
    o.niters = K, o.step_size = 0.7;
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &up, &o, U, NULL, &err), &err);
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &none, &o, W, NULL, &err), &err);
    /* S⁻¹(U + αe) = S⁻¹U + αe since S·1 = 1: the field only translates the smoothing flow */
    double worst = 0;
    for (int k = 0; k <= K; k++)
        for (int i = 0; i < nv; i++)
            for (int c = 0; c < 3; c++) {
                const size_t e = 3 * ((size_t)k * nv + i) + c;
                worst = fmax(worst, fabs(U[e] - W[e] - (c == 1 ? k * 0.7 : 0.0)));
            }
    CHECK(worst < 1e-9);
    /* the operator: symmetric, S·1 = 1, x·Sx ≥ x·x, and S·U_1 = U_0 for the field-free flow */
    geo_csc L = {0};
    double *Mass = malloc(sizeof *Mass * nv);
    CHECK_OK(geo_robust_laplacian(V, nv, F, nf, 1e-5, &L, Mass, &err), &err);
    double *y = malloc(sizeof *y * nv), *z = malloc(sizeof *z * nv), res = 0;
    for (int c = 0; c < 3; c++) {
        double *u1 = malloc(sizeof *u1 * nv), *u0 = malloc(sizeof *u0 * nv);
        for (int i = 0; i < nv; i++) u1[i] = W[3 * ((size_t)nv + i) + c], u0[i] = V[3 * i + c];
        geo_csc_mul(&L, u1, y);
        geo_csc_mul(&L, y, z);
        for (int i = 0; i < nv; i++) res = fmax(res, fabs(u1[i] - 0.1 * y[i] + 0.5 * z[i] - u0[i]));
        free(u1), free(u0);
    }
    CHECK(res < 1e-10);
    double xSx = 0, xx = 0;
    for (int i = 0; i < nv; i++) y[i] = pyc_uniform(&rng) - 0.5;
    geo_csc_mul(&L, y, z);
    for (int i = 0; i < nv; i++) xSx += y[i] * y[i] - 0.1 * y[i] * z[i], xx += y[i] * y[i];
    double Lz = 0;
    for (int i = 0; i < nv; i++) Lz += z[i] * z[i];
    CHECK(xSx + 0.5 * Lz >= xx);
    geo_csc_free(&L);
    free(X), free(V), free(U), free(W), free(F), free(gx), free(gy), free(g0), free(Mass), free(y), free(z);
}

static int stop(void *u) { return ++*(int *)u > 2; }

static void the_flow_should_stop_when_cancelled(void) {
    const int M = 10, N = 11;
    double *X = uv_sphere(M, N, 3, (const double[3]){5, 5, 5}, 0, NULL);
    int32_t *F;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    double *V = malloc(sizeof *V * 3 * nv), *U = malloc(sizeof *U * 3 * nv * 11), g[8] = {0};
    geo_topo_uv_mesh_vertices(X, M, N, V);
    geo_topo_field f = geo_topo_field_of((const size_t[3]){2, 2, 2}, g, g, g, 1);
    geo_topo_flow_opts o;
    o = geo_topo_flow_opts_default();
    int calls = 0;
    o.cancelled = stop, o.user = &calls;
    CHECK(geo_topo_mesh_flow(V, nv, F, nf, &f, &o, U, NULL, &err) == UF_ECANCEL);
    free(X), free(V), free(U), free(F);
}

/* The unit field −(x − c)/|x − c| on the n³ grid (planar storage, C order), 0 at c. */
static double *radial_field(int n, const double c[3]) {
    const size_t m = (size_t)n * n * n;
    double *g = malloc(sizeof *g * 3 * m);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++) {
                const size_t e = ((size_t)i * n + j) * n + k;
                const double d[3] = {i - c[0], j - c[1], k - c[2]}, r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                for (int a = 0; a < 3; a++) g[a * m + e] = r > 0 ? -d[a] / r : 0;
            }
    return g;
}

static double max_rel_diff(const double *a, const double *b, size_t n) {
    double d = 0, m = 0;
    for (size_t i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i])), m = fmax(m, fabs(b[i]));
    return d / m;
}

/* Step 5's parameters (γ, α, β = 1, 0.1, 0.5, robust L) on a jittered uv sphere of 7 802
 * vertices shrinking 10 steps along a radial field: every iterate of the shifted complex
 * 1-ring solve (the default) within 1e-10 of max |U| of the direct 2-ring one (the same
 * SPD system solved to rounding twice; S's condition ≲ 1 + 0.1·ρ + 0.5·ρ² with ρ the spectral
 * radius of L), and not identical to it (two computations); the same bytes with 1 and 2
 * threads (the field look-ups run on threads; the solve is serial). */
static void the_shifted_solve_should_agree_with_the_direct_one_whatever_the_threads(void) {
    const int M = 80, N = 101, K = 10, G = 41;
    const double c[3] = {20, 20, 20};
    pyc_rng rng = {17};
    double *X = uv_sphere(M, N, 12, c, 0.02, &rng);
    int32_t *F;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    CHECK_INT(nv, 7802);
    const size_t n3 = 3 * (size_t)nv * (K + 1), m = (size_t)G * G * G;
    double *V = malloc(sizeof *V * 3 * nv), *Ud = malloc(sizeof *Ud * 3 * n3), *Us = Ud + n3, *U1 = Us + n3;
    geo_topo_uv_mesh_vertices(X, M, N, V);
    double *g = radial_field(G, c);
    const geo_topo_field f = geo_topo_field_of((const size_t[3]){G, G, G}, g, g + m, g + 2 * m, 1);
    geo_topo_flow_opts o = geo_topo_flow_opts_default();
    CHECK_INT(o.direct, 0);
    geo_topo_flow_stats st;
    o.direct = 1;
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &o, Ud, &st, &err), &err);
    CHECK_INT(st.shifted, 0);
    const double nnz_direct = st.nnz_factor;
    o.direct = 0;
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &o, Us, &st, &err), &err);
    CHECK_INT(st.shifted, 1);
    printf("  factor entries: direct 2-ring %.0f, shifted 1-ring %.0f (complex)\n", nnz_direct, st.nnz_factor);
    CHECK(st.nnz_factor < nnz_direct);
    double worst = 0, shrink = 0;
    for (int k = 1; k <= K; k++) {
        const size_t off = 3 * (size_t)nv * k;
        worst = fmax(worst, max_rel_diff(Us + off, Ud + off, 3 * (size_t)nv));
    }
    for (int i = 0; i < nv; i++) { /* the flow did move: the mean radius drops by several voxels */
        const double *p = Us + 3 * ((size_t)nv * K + i);
        shrink += (12 - sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]))) / nv;
    }
    printf("  shifted vs direct, %d steps: %.2e of max |U| (worst iterate); mean radius down %.2f\n", K, worst, shrink);
    CHECK(worst < 1e-10);
    CHECK(worst > 0);
    CHECK(shrink > 3);
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
    omp_set_num_threads(saved == 1 ? 2 : 1);
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &o, U1, &st, &err), &err);
    omp_set_num_threads(saved);
    CHECK(memcmp(U1, Us, sizeof *U1 * n3) == 0);
#endif
    free(X), free(F), free(V), free(Ud), free(g);
}

/* Real roots (α² = 1 ≥ 4βγ = 0.8) and β = 0 take the direct solve, bytes and all. */
static void parameters_with_real_roots_should_take_the_direct_solve(void) {
    const int M = 30, N = 41, K = 4, G = 41;
    const double c[3] = {20, 20, 20};
    pyc_rng rng = {5};
    double *X = uv_sphere(M, N, 12, c, 0.02, &rng);
    int32_t *F;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    const size_t n3 = 3 * (size_t)nv * (K + 1), m = (size_t)G * G * G;
    double *V = malloc(sizeof *V * 3 * nv), *Ur = malloc(sizeof *Ur * 2 * n3), *U1 = Ur + n3;
    geo_topo_uv_mesh_vertices(X, M, N, V);
    double *g = radial_field(G, c);
    const geo_topo_field f = geo_topo_field_of((const size_t[3]){G, G, G}, g, g + m, g + 2 * m, 1);
    geo_topo_flow_opts o = geo_topo_flow_opts_default();
    o.niters = K;
    geo_topo_flow_stats st;
    CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &o, Ur, &st, &err), &err);
    CHECK_INT(st.shifted, 1); /* the default parameters have complex roots */
    /* real roots: α² = 1 ≥ 4βγ = 0.8, and β = 0: the direct solve */
    geo_topo_flow_opts q[2] = {o, o};
    q[0].alpha = 1.0, q[0].beta = 0.2, q[1].beta = 0;
    for (int k = 0; k < 2; k++) {
        CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &q[k], Ur, &st, &err), &err);
        CHECK_INT(st.shifted, 0);
        q[k].direct = 1;
        CHECK_OK(geo_topo_mesh_flow(V, nv, F, nf, &f, &q[k], U1, &st, &err), &err);
        CHECK(memcmp(U1, Ur, sizeof *U1 * n3) == 0);
    }
    free(X), free(F), free(V), free(Ur), free(g);
}

int main(void) {
    UF_RUN(the_robust_laplacian_should_have_non_negative_weights_where_cotan_has_not);
    UF_RUN(a_uniform_field_should_translate_the_mesh_and_the_solve_should_hold);
    UF_RUN(the_flow_should_stop_when_cancelled);
    UF_RUN(the_shifted_solve_should_agree_with_the_direct_one_whatever_the_threads);
    UF_RUN(parameters_with_real_roots_should_take_the_direct_solve);
    return uf_test_done();
}
