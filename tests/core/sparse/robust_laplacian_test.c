/* tests/core/sparse/robust_laplacian_test.c: the tufted-cover intrinsic Delaunay Laplacian —
 * equal to the cotangent one on a Delaunay closed mesh, non-negative weights after flips
 * on a non-Delaunay one (area preserved), and a valid operator (finite, symmetric,
 * L·1 = 0, negative semi-definite, positive mass) on a mesh with duplicate vertices,
 * zero-area faces, a needle and a non-manifold edge, where the cotangent one is not. */
#include "stages/core/sparse/robust_laplacian.h"

#include <stdlib.h>

#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

static double entry(const geo_csc *L, int i, int j) {
    for (int k = L->p[j]; k < L->p[j + 1]; k++)
        if (L->i[k] == i) return L->x[k];
    return 0.0;
}

/* smallest eigenvalue of −L by dense Cholesky of −L + s·I: succeeds ⇔ λ_min(−L) > −s */
static int neg_psd(const geo_csc *L, double shift) {
    int n = L->n, ok = 1;
    double *A = calloc((size_t)n * n, sizeof *A);
    for (int j = 0; j < n; j++)
        for (int k = L->p[j]; k < L->p[j + 1]; k++) A[L->i[k] * n + j] = -L->x[k];
    for (int j = 0; j < n; j++) A[j * n + j] += shift;
    for (int j = 0; j < n && ok; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) ok = 0;
        else {
            A[j * n + j] = sqrt(d);
            for (int i = j + 1; i < n; i++) {
                double x = A[i * n + j];
                for (int k = 0; k < j; k++) x -= A[i * n + k] * A[j * n + k];
                A[i * n + j] = x / A[j * n + j];
            }
        }
    }
    free(A);
    return ok;
}

static int valid_operator(const geo_csc *L, const double *M, int nv) {
    if (!geo_csc_finite(L)) return 0;
    double mx = 0;
    for (int k = 0; k < L->p[L->n]; k++) mx = fmax(mx, fabs(L->x[k]));
    int ok = 1;
    for (int j = 0; j < nv; j++) {
        double s = 0;
        for (int k = L->p[j]; k < L->p[j + 1]; k++) {
            s += L->x[k];
            ok &= L->x[k] == entry(L, j, L->i[k]);
        }
        ok &= fabs(s) <= 1e-12 * mx;
        if (M) ok &= M[j] > 0;
    }
    return ok && neg_psd(L, 1e-10 * mx + 1e-300);
}

static void robust_laplacian_equals_cotangent_on_a_delaunay_sphere(void) {
    double c[3] = {0, 0, 0};
    fx_mesh m = fx_icosphere(2, 1.0, c);
    geo_csc R = {0}, L = {0};
    double *M = malloc(sizeof(double) * (size_t)m.nv), *Mb = malloc(sizeof(double) * (size_t)m.nv);
    geo_robust_stats st;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_robust_laplacian_stats(m.V, m.nv, m.F, m.nf, 0.0, &R, M, &st, &err), &err);
    CHECK_OK(geo_cotmatrix(m.V, m.nv, m.F, m.nf, &L, &err), &err);
    geo_massmatrix_barycentric(m.V, m.nv, m.F, m.nf, Mb);
    CHECK_INT(st.flips, 0);
    for (int j = 0; j < m.nv; j++) {
        CHECK_NEAR(M[j], Mb[j], 1e-14);
        for (int k = L.p[j]; k < L.p[j + 1]; k++) CHECK_NEAR(entry(&R, L.i[k], j), L.x[k], 1e-12);
    }
    CHECK_INT(R.p[R.n], L.p[L.n]);
    /* mollification by 1e-5 of the mean edge length changes the weights only slightly */
    CHECK_OK(geo_robust_laplacian_stats(m.V, m.nv, m.F, m.nf, 1e-5, &R, M, &st, &err), &err);
    CHECK(st.epsilon == 0.0); /* every face already satisfies the inequalities with margin */
    free(M), free(Mb);
    geo_csc_free(&R), geo_csc_free(&L);
    fx_free(&m);
}

static void flips_make_weights_nonnegative_and_keep_the_area(void) {
    /* a flat fan where one long edge faces two very obtuse angles */
    static const double V[] = {0, 0, 0, 4, 0, 0, 2, 0.2, 0, 2, -0.2, 0, 2, 3, 0, 2, -3, 0};
    static const int32_t F[] = {0, 1, 2, 1, 0, 3, 0, 2, 4, 2, 1, 4, 1, 3, 5, 3, 0, 5};
    geo_csc L = {0}, R = {0};
    double M[6], Mb[6];
    geo_robust_stats st;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(V, 6, F, 6, &L, &err), &err);
    CHECK(entry(&L, 0, 1) < 0); /* cot of two ~169° angles */
    CHECK_OK(geo_robust_laplacian_stats(V, 6, F, 6, 0.0, &R, M, &st, &err), &err);
    CHECK(st.flips >= 1);
    double sm = 0, sb = 0;
    geo_massmatrix_barycentric(V, 6, F, 6, Mb);
    for (int j = 0; j < 6; j++) {
        sm += M[j], sb += Mb[j];
        for (int k = R.p[j]; k < R.p[j + 1]; k++)
            if (R.i[k] != j) CHECK(R.x[k] >= -1e-6);
    }
    CHECK_NEAR(sm, sb, 1e-12 * sb);
    CHECK(entry(&R, 2, 3) > 0); /* the flipped edge joins the two obtuse corners */
    CHECK(valid_operator(&R, M, 6));
    geo_csc_free(&L), geo_csc_free(&R);
}

static void robust_laplacian_is_valid_where_the_cotangent_one_is_not(void) {
    /* two tetrahedra sharing edge 0–1, plus a fin (0, 1, 6) through vertex 6, a duplicate
     * of vertex 2, and a zero-area face (0, 1, 7) with 7 on the segment: six faces around
     * the non-manifold edge 0–1; and a needle (4, 5, 8) with one edge of length 1e-9 */
    static const double V[] = {0, 0, 0,   1, 0, 0,   0.5, 1, 0,   0.5, 0.3, 1,  0.5, -1, 0,
                               0.5, -0.3, -1,  0.5, 1, 0,  0.5, 0, 0,  0.5, -1, 1e-9};
    static const int32_t F[] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3,   /* tetra A */
                                1, 0, 4, 0, 5, 4, 1, 4, 5, 0, 1, 5,   /* tetra B on edge 0–1 */
                                0, 1, 6,                              /* fin through duplicate */
                                0, 1, 7,                              /* zero area */
                                4, 5, 8};                             /* needle */
    int nv = 9, nf = 11;
    geo_csc L = {0}, R = {0};
    double M[9];
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(V, nv, F, nf, &L, &err), &err);
    CHECK(!geo_csc_finite(&L) || !valid_operator(&L, NULL, nv));
    geo_robust_stats st;
    CHECK_OK(geo_robust_laplacian_stats(V, nv, F, nf, 1e-5, &R, M, &st, &err), &err);
    CHECK(st.epsilon > 0);
    CHECK(valid_operator(&R, M, nv));
    geo_csc_free(&L), geo_csc_free(&R);
}

static void robust_laplacian_is_valid_on_the_shared_meshes(void) {
    const char *names[] = {"blobby_3cc.off", "handle.off"};
    for (int k = 0; k < 2; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/data/meshes/%s", uf_test_shared_dir(), names[k]);
        fx_mesh m;
        if (fx_read_off(path, &m)) {
            uf_test_skip(path);
            continue;
        }
        geo_csc R = {0};
        double *M = malloc(sizeof(double) * (size_t)m.nv);
        uf_error err;
        uf_error_clear(&err);
        CHECK_OK(geo_robust_laplacian(m.V, m.nv, m.F, m.nf, 1e-5, &R, M, &err), &err);
        CHECK(geo_csc_finite(&R));
        for (int j = 0; j < m.nv; j++) {
            double s = 0;
            for (int q = R.p[j]; q < R.p[j + 1]; q++) {
                s += R.x[q];
                if (R.i[q] != j) CHECK(R.x[q] >= -1e-5);
            }
            CHECK_NEAR(s, 0.0, 1e-9);
        }
        free(M);
        geo_csc_free(&R);
        fx_free(&m);
    }
}

static void repeated_vertex_in_a_face_is_rejected(void) {
    static const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const int32_t F[] = {0, 1, 1};
    geo_csc R = {0};
    double M[3];
    uf_error err;
    uf_error_clear(&err);
    CHECK(geo_robust_laplacian(V, 3, F, 1, 1e-5, &R, M, &err) == UF_EINVAL);
}

int main(void) {
    UF_RUN(robust_laplacian_equals_cotangent_on_a_delaunay_sphere);
    UF_RUN(flips_make_weights_nonnegative_and_keep_the_area);
    UF_RUN(robust_laplacian_is_valid_where_the_cotangent_one_is_not);
    UF_RUN(robust_laplacian_is_valid_on_the_shared_meshes);
    UF_RUN(repeated_vertex_in_a_face_is_rejected);
    return uf_test_done();
}
