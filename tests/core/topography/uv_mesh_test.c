/* tests/core/topography/uv_mesh_test.c: the closed mesh of a spherical uv grid — counts, a closed
 * consistently oriented genus-0 surface, the reference's face order, and the way back to the
 * grid with and without the pole-row bug. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/uv_mesh.h"
#include "tests/test.h"

static int cmp_edge(const void *a, const void *b) {
    const long *x = a, *y = b;
    return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : (x[1] > y[1]) - (x[1] < y[1]);
}

static void the_mesh_should_be_closed_oriented_and_genus_zero(void) {
    const int M = 9, N = 12;
    int32_t *F = NULL;
    int nf, nv;
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_mesh_faces(M, N, &F, &nf, &nv, &err), &err);
    CHECK_INT(nv, (M - 2) * (N - 1) + 2);
    CHECK_INT(nf, 2 * (M - 2) * (N - 1));
    /* every directed edge once, its reverse once: closed and consistently oriented */
    long *E = malloc(sizeof *E * 2 * 3 * nf);
    for (int f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) E[2 * (3 * f + k)] = F[3 * f + k], E[2 * (3 * f + k) + 1] = F[3 * f + (k + 1) % 3];
    qsort(E, 3 * nf, 2 * sizeof *E, cmp_edge);
    int dup = 0, unmatched = 0;
    for (int e = 0; e < 3 * nf; e++) {
        if (e && E[2 * e] == E[2 * e - 2] && E[2 * e + 1] == E[2 * e - 1]) dup++;
        long key[2] = {E[2 * e + 1], E[2 * e]};
        if (!bsearch(key, E, 3 * nf, 2 * sizeof *E, cmp_edge)) unmatched++;
    }
    CHECK_INT(dup, 0);
    CHECK_INT(unmatched, 0);
    CHECK_INT(nv - 3 * nf / 2 + nf, 2); /* Euler characteristic */
    /* the reference's order: (C, b, a) of the first quad, then (a, d, C), then the fans */
    const int W = N - 1;
    CHECK(F[0] == W + 1 && F[1] == W && F[2] == 0);
    const int nq = (M - 3) * W;
    CHECK(F[3 * nq] == 0 && F[3 * nq + 1] == 1 && F[3 * nq + 2] == W + 1);
    CHECK(F[6 * nq] == nv - 2 && F[6 * nq + 1] == 1 && F[6 * nq + 2] == 0);
    CHECK(F[3 * (nf - 1) + 2] == nv - 1);
    free(E);
    free(F);
    CHECK(geo_topo_uv_mesh_faces(2, 5, &F, &nf, &nv, &err) == UF_EINVAL);
}

static void the_grid_should_come_back_with_the_reference_pole_rows_or_the_poles(void) {
    const int M = 7, N = 6, nv = (M - 2) * (N - 1) + 2;
    double X[7 * 6 * 3], V[32 * 3], Y[7 * 6 * 3];
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++)
            for (int k = 0; k < 3; k++) X[3 * (r * N + c) + k] = 100.0 * r + (c % (N - 1)) + 0.25 * k;
    geo_topo_uv_mesh_vertices(X, M, N, V);
    CHECK(V[3 * (nv - 2)] == X[3 * (N / 2)] && V[3 * (nv - 1)] == X[3 * ((M - 1) * N + N / 2)]);
    geo_topo_uv_mesh_to_grid(V, M, N, 0, Y);
    int bad = 0;
    for (int r = 1; r < M - 1; r++) bad += memcmp(Y + 3 * r * N, X + 3 * r * N, sizeof(double) * 3 * N) != 0;
    CHECK_INT(bad, 0);
    CHECK(!memcmp(Y, Y + 3 * (M - 3) * N, sizeof(double) * 3 * N));             /* row 0 = row M−3 */
    CHECK(!memcmp(Y + 3 * (M - 1) * N, Y + 3 * (M - 2) * N, sizeof(double) * 3 * N)); /* row M−1 = row M−2 */
    geo_topo_uv_mesh_to_grid(V, M, N, 1, Y);
    for (int c = 0; c < N; c++) {
        bad += memcmp(Y + 3 * c, V + 3 * (nv - 2), sizeof(double) * 3) != 0;
        bad += memcmp(Y + 3 * ((M - 1) * N + c), V + 3 * (nv - 1), sizeof(double) * 3) != 0;
    }
    for (int r = 0; r < M; r++) bad += memcmp(Y + 3 * (r * N + N - 1), Y + 3 * r * N, sizeof(double) * 3) != 0;
    CHECK_INT(bad, 0);
}

int main(void) {
    UF_RUN(the_mesh_should_be_closed_oriented_and_genus_zero);
    UF_RUN(the_grid_should_come_back_with_the_reference_pole_rows_or_the_poles);
    return uf_test_done();
}
