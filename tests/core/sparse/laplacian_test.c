/* tests/core/sparse/laplacian_test.c: the cotangent Laplacian and barycentric mass against hand
 * values (tetrahedron, cube) and their invariants (symmetry, L·1 = 0, negative
 * semi-definite, positive mass summing to the area) on spheres and the shared meshes. */
#include "stages/core/sparse/laplacian.h"

#include <stdlib.h>

#include "stages/core/base/face_measures.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

static double entry(const geo_csc *L, int i, int j) {
    for (int k = L->p[j]; k < L->p[j + 1]; k++)
        if (L->i[k] == i) return L->x[k];
    return 0.0;
}

/* dense Cholesky of −L + shift·I succeeds ⇔ −L ⪰ −shift (n small) */
static int neg_psd(const geo_csc *L, double shift) {
    int n = L->n;
    double *A = calloc((size_t)n * n, sizeof *A);
    for (int j = 0; j < n; j++)
        for (int k = L->p[j]; k < L->p[j + 1]; k++) A[L->i[k] * n + j] = -L->x[k];
    for (int j = 0; j < n; j++) A[j * n + j] += shift;
    int ok = 1;
    for (int j = 0; j < n && ok; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) {
            ok = 0;
            break;
        }
        A[j * n + j] = sqrt(d);
        for (int i = j + 1; i < n; i++) {
            double x = A[i * n + j];
            for (int k = 0; k < j; k++) x -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = x / A[j * n + j];
        }
    }
    free(A);
    return ok;
}

static void check_invariants(const fx_mesh *m) {
    geo_csc L = {0};
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(m->V, m->nv, m->F, m->nf, &L, &err), &err);
    double maxabs = 0;
    for (int k = 0; k < L.p[L.n]; k++) maxabs = fmax(maxabs, fabs(L.x[k]));
    double *one = malloc(sizeof(double) * (size_t)m->nv), *y = malloc(sizeof(double) * (size_t)m->nv);
    for (int i = 0; i < m->nv; i++) one[i] = 1.0;
    geo_csc_mul(&L, one, y);
    for (int i = 0; i < m->nv; i++) CHECK_NEAR(y[i], 0.0, 1e-13 * maxabs);
    for (int j = 0; j < m->nv; j++) {
        CHECK(entry(&L, j, j) < 0);
        for (int k = L.p[j]; k < L.p[j + 1]; k++) CHECK(L.x[k] == entry(&L, j, L.i[k]));
    }
    if (m->nv <= 700) CHECK(neg_psd(&L, 1e-10 * maxabs));
    double *M = malloc(sizeof(double) * (size_t)m->nv), *A2 = malloc(sizeof(double) * (size_t)m->nf);
    geo_massmatrix_barycentric(m->V, m->nv, m->F, m->nf, M);
    geo_doublearea(m->V, m->F, m->nf, A2);
    double sm = 0, sa = 0;
    for (int i = 0; i < m->nv; i++) {
        CHECK(M[i] > 0);
        sm += M[i];
    }
    for (int f = 0; f < m->nf; f++) sa += 0.5 * A2[f];
    CHECK_NEAR(sm, sa, 1e-12 * sa);
    free(one), free(y), free(M), free(A2);
    geo_csc_free(&L);
}

static void tetrahedron_laplacian_equals_hand_computed_cotangents(void) {
    fx_mesh m = fx_tetrahedron();
    geo_csc L = {0};
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(m.V, m.nv, m.F, m.nf, &L, &err), &err);
    /* right angles at the origin: L_0j = ½(cot 45° + cot 45°) = 1; the equilateral face
     * (side √2) gives ½ cot 60° = 1/(2√3) on the edges between 1, 2 and 3 */
    for (int j = 1; j < 4; j++) CHECK_NEAR(entry(&L, 0, j), 1.0, 1e-15);
    CHECK_NEAR(entry(&L, 1, 2), 1.0 / (2.0 * sqrt(3.0)), 1e-15);
    CHECK_NEAR(entry(&L, 2, 3), 1.0 / (2.0 * sqrt(3.0)), 1e-15);
    CHECK_NEAR(entry(&L, 0, 0), -3.0, 1e-15);
    CHECK_NEAR(entry(&L, 3, 3), -(1.0 + 1.0 / sqrt(3.0)), 1e-15);
    double M[4];
    geo_massmatrix_barycentric(m.V, m.nv, m.F, m.nf, M);
    CHECK_NEAR(M[0], 3 * 0.5 / 3.0, 1e-15);                     /* three right triangles */
    CHECK_NEAR(M[1], (2 * 0.5 + sqrt(3.0) / 2.0) / 3.0, 1e-15); /* two right, one equilateral */
    check_invariants(&m);
    geo_csc_free(&L);
    fx_free(&m);
}

static void cube_laplacian_has_unit_edge_weights_and_zero_on_diagonals(void) {
    fx_mesh m = fx_cube();
    geo_csc L = {0};
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(m.V, m.nv, m.F, m.nf, &L, &err), &err);
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++) {
            if (i == j) {
                CHECK_NEAR(entry(&L, i, i), -3.0, 1e-14);
                continue;
            }
            int diff = 0;
            for (int d = 0; d < 3; d++) diff += m.V[3 * i + d] != m.V[3 * j + d];
            CHECK_NEAR(entry(&L, i, j), diff == 1 ? 1.0 : 0.0, 1e-14);
        }
    check_invariants(&m);
    geo_csc_free(&L);
    fx_free(&m);
}

static void laplacian_is_symmetric_negative_semidefinite_with_zero_row_sums(void) {
    double c[3] = {50, 60, 70};
    fx_mesh s = fx_icosphere(2, 30, c);
    check_invariants(&s);
    fx_free(&s);
    fx_mesh t = fx_torus(12, 9, 3, 1, c);
    check_invariants(&t);
    fx_free(&t);
    const char *names[] = {"blobby.off", "knot.off", "sphere966.off", "handle.off"};
    for (int k = 0; k < 4; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/data/meshes/%s", uf_test_shared_dir(), names[k]);
        fx_mesh m;
        if (fx_read_off(path, &m)) {
            uf_test_skip(path);
            continue;
        }
        check_invariants(&m);
        fx_free(&m);
    }
}

static void degenerate_face_makes_the_cotangent_laplacian_non_finite(void) {
    static const double V[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0};
    static const int32_t F[] = {0, 1, 2, 0, 3, 1};
    geo_csc L = {0};
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_cotmatrix(V, 4, F, 2, &L, &err), &err);
    CHECK(!geo_csc_finite(&L));
    geo_csc_free(&L);
    static const int32_t Fbad[] = {0, 1, 7};
    CHECK(geo_cotmatrix(V, 4, Fbad, 1, &L, &err) == UF_EINVAL);
    geo_csc_free(&L);
}

static void kahan_heron_area_matches_the_cross_product(void) {
    CHECK_NEAR(geo_doublearea_heron(3, 4, 5), 12.0, 1e-14);
    CHECK_NEAR(geo_doublearea_heron(1, 1, 2), 0.0, 0.0);      /* flat */
    CHECK_NEAR(geo_doublearea_heron(1, 1, 2.0000001), 0.0, 0.0); /* rounding → NaN → 0 */
}

int main(void) {
    UF_RUN(tetrahedron_laplacian_equals_hand_computed_cotangents);
    UF_RUN(cube_laplacian_has_unit_edge_weights_and_zero_on_diagonals);
    UF_RUN(laplacian_is_symmetric_negative_semidefinite_with_zero_row_sums);
    UF_RUN(degenerate_face_makes_the_cotangent_laplacian_non_finite);
    UF_RUN(kahan_heron_area_matches_the_cross_product);
    return uf_test_done();
}
