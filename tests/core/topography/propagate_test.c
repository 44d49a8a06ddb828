/* tests/core/topography/propagate_test.c: the outward propagation and its step count — the
 * Hausdorff distance against brute force and on concentric spheres, the step rules, exact
 * steps along a uniform field, clipping at the box. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/propagate.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void hausdorff_should_equal_brute_force_and_be_symmetric(void) {
    enum { NA = 300, NB = 170 };
    double A[3 * NA], B[3 * NB];
    pyc_rng r = {1};
    for (int k = 0; k < 3 * NA; k++) A[k] = pyc_uniform(&r) * 10;
    for (int k = 0; k < 3 * NB; k++) B[k] = pyc_uniform(&r) * 12 - 1;
    double ab = 0, ba = 0;
    for (int i = 0; i < NA; i++) {
        double m = INFINITY;
        for (int j = 0; j < NB; j++)
            m = fmin(m, sqrt(pow(A[3 * i] - B[3 * j], 2) + pow(A[3 * i + 1] - B[3 * j + 1], 2) + pow(A[3 * i + 2] - B[3 * j + 2], 2)));
        ab = fmax(ab, m);
    }
    for (int j = 0; j < NB; j++) {
        double m = INFINITY;
        for (int i = 0; i < NA; i++)
            m = fmin(m, sqrt(pow(A[3 * i] - B[3 * j], 2) + pow(A[3 * i + 1] - B[3 * j + 1], 2) + pow(A[3 * i + 2] - B[3 * j + 2], 2)));
        ba = fmax(ba, m);
    }
    double h1, h2;
    uf_error err = {0};
    CHECK_OK(geo_topo_hausdorff(A, NA, B, NB, &h1, &err), &err);
    CHECK_OK(geo_topo_hausdorff(B, NB, A, NA, &h2, &err), &err);
    CHECK_NEAR(h1, fmax(ab, ba), 1e-12);
    CHECK(h1 == h2);
    CHECK(geo_topo_hausdorff(A, 0, B, NB, &h1, &err) == UF_EINVAL);
}

static void concentric_spheres_should_be_their_gap_apart(void) {
    enum { NA = 2000, NB = 3000 };
    double *A = malloc(sizeof *A * 3 * NA), *B = malloc(sizeof *B * 3 * NB);
    for (int k = 0; k < NA + NB; k++) { /* golden-spiral points */
        const int n = k < NA ? NA : NB, i = k < NA ? k : k - NA;
        const double z = 1 - (2.0 * i + 1) / n, rho = sqrt(1 - z * z), ph = i * 2.399963229728653;
        double *p = k < NA ? A + 3 * i : B + 3 * i, R = k < NA ? 20.0 : 22.5;
        p[0] = R * rho * cos(ph), p[1] = R * rho * sin(ph), p[2] = R * z;
    }
    double h;
    uf_error err = {0};
    CHECK_OK(geo_topo_hausdorff(A, NA, B, NB, &h, &err), &err);
    CHECK(h >= 2.5 && h < 2.5 + 0.8);
    free(A), free(B);
}

static void step_counts_should_follow_the_reference_rules(void) {
    int n;
    uf_error err = {0};
    /* blobby_vox: H = 4.17054, α = 0.440145, pad 10/α = 22.7198 → 10 + 22 */
    CHECK_OK(geo_topo_auto_steps(4.1705419827775785, -0.4401446287719948, 10 / 0.4401446287719948, &n, &err), &err);
    CHECK_INT(n, 32);
    CHECK_OK(geo_topo_given_steps(30 / 0.4728185534477234, &n, &err), &err); /* the docs' 63.45 → 64 */
    CHECK_INT(n, 64);
    CHECK_OK(geo_topo_given_steps(25, &n, &err), &err);
    CHECK_INT(n, 25);
    CHECK_OK(geo_topo_given_steps(-2, &n, &err), &err);
    CHECK_INT(n, 0);
    CHECK(geo_topo_given_steps(NAN, &n, &err) == UF_EINVAL);
}

static void a_uniform_field_should_move_every_point_by_one_step_and_clip(void) {
    enum { M = 10, N = 13, K = 9 };
    const size_t d[3] = {12, 12, 12}, nv = 12 * 12 * 12;
    double *c0 = malloc(sizeof *c0 * nv), *c1 = calloc(nv, sizeof *c1), *c2 = calloc(nv, sizeof *c2);
    for (size_t e = 0; e < nv; e++) c0[e] = 0.6; /* along +x, not unit: normalised per step */
    const geo_topo_field f = geo_topo_field_of(d, c0, c1, c2, 1);
    double X[M * N * 3], *stack = malloc(sizeof *stack * (K + 1) * M * N * 3);
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++) X[3 * (r * N + c)] = 2 + 0.5 * r, X[3 * (r * N + c) + 1] = 3 + 0.3 * c, X[3 * (r * N + c) + 2] = 5;
    geo_topo_prop_opts o = {0.75, K, 2, 0, {(double)d[0], (double)d[1], (double)d[2]}, NULL, NULL, NULL};
    uf_error err = {0};
    CHECK_OK(geo_topo_prop_ref_surface(X, M, N, &f, &o, stack, &err), &err);
    double worst = 0;
    int clipped = 0;
    for (int k = 0; k <= K; k++)
        for (int i = 0; i < M * N; i++) {
            const double *p = stack + 3 * ((size_t)k * M * N + i);
            double want = fmin(X[3 * i] + k * 0.75 * (0.6 / (0.6 + 1e-12)), 11.0);
            /* once clipped the point sits on the face, where the field is still sampled */
            worst = fmax(worst, fabs(p[0] - want));
            clipped += p[0] == 11.0;
            worst = fmax(worst, fabs(p[1] - X[3 * i + 1]) + fabs(p[2] - X[3 * i + 2]));
        }
    CHECK(worst < 1e-12);
    CHECK(clipped > 0);
    free(c0), free(c1), free(c2), free(stack);
}

int main(void) {
    UF_RUN(hausdorff_should_equal_brute_force_and_be_symmetric);
    UF_RUN(concentric_spheres_should_be_their_gap_apart);
    UF_RUN(step_counts_should_follow_the_reference_rules);
    UF_RUN(a_uniform_field_should_move_every_point_by_one_step_and_clip);
    return uf_test_done();
}
