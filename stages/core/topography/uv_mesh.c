/* stages/core/topography/uv_mesh.c: uv grid ↔ closed mesh (see uv_mesh.h). */
#include "stages/core/topography/uv_mesh.h"

#include <stdlib.h>
#include <string.h>

int geo_topo_uv_mesh_faces(int M, int N, int32_t **F, int *nf, int *nv, uf_error *err) {
    *F = NULL;
    if (M < 3 || N < 3) return UF_ERR(err, UF_EINVAL, NULL, "a uv grid needs at least 3x3 points, got %dx%d", M, N);
    const long W = N - 1, nvl = (long)(M - 2) * W + 2, nfl = 2L * (M - 2) * W;
    if (nfl > 0x3fffffffL) return UF_ERR(err, UF_ENOMEM, NULL, "a %dx%d uv grid is too large for a mesh", M, N);
    int32_t *f = malloc(sizeof *f * 3 * (size_t)nfl);
    if (!f) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the uv mesh of a %dx%d grid", M, N);
    const long nq = (long)(M - 3) * W;
    for (int r = 0; r < M - 3; r++) /* interior rows r+1, r+2 of the grid */
        for (long c = 0; c < W; c++) {
            const long cp = (c + 1) % W, q = r * W + c;
            const int32_t a = (int32_t)(r * W + c), b = (int32_t)((r + 1) * W + c);
            const int32_t C = (int32_t)((r + 1) * W + cp), d = (int32_t)(r * W + cp);
            int32_t *t1 = f + 3 * q, *t2 = f + 3 * (nq + q);
            t1[0] = C, t1[1] = b, t1[2] = a;
            t2[0] = a, t2[1] = d, t2[2] = C;
        }
    int32_t *north = f + 6 * nq, *south = north + 3 * W;
    const int32_t p0 = (int32_t)(nvl - 2), p1 = (int32_t)(nvl - 1), last = (int32_t)((M - 3) * W);
    for (long c = 0; c < W; c++) {
        const long cp = (c + 1) % W;
        north[3 * c] = p0, north[3 * c + 1] = (int32_t)cp, north[3 * c + 2] = (int32_t)c;
        south[3 * c] = (int32_t)(last + c), south[3 * c + 1] = (int32_t)(last + cp), south[3 * c + 2] = p1;
    }
    *F = f, *nf = (int)nfl, *nv = (int)nvl;
    return 0;
}

void geo_topo_uv_mesh_vertices(const double *X, int M, int N, double *V) {
    const size_t W = (size_t)N - 1;
    for (int r = 1; r < M - 1; r++) memcpy(V + 3 * (r - 1) * W, X + 3 * (size_t)r * N, sizeof *V * 3 * W);
    const size_t nv = (size_t)(M - 2) * W + 2;
    memcpy(V + 3 * (nv - 2), X + 3 * (size_t)(N / 2), sizeof *V * 3);
    memcpy(V + 3 * (nv - 1), X + 3 * ((size_t)(M - 1) * N + (size_t)(N / 2)), sizeof *V * 3);
}

void geo_topo_uv_mesh_to_grid(const double *U, int M, int N, int fix_pole_rows, double *X) {
    const size_t W = (size_t)N - 1, nv = (size_t)(M - 2) * W + 2, row = 3 * (size_t)N;
    for (int r = 1; r < M - 1; r++) {
        double *x = X + (size_t)r * row;
        memcpy(x, U + 3 * (r - 1) * W, sizeof *x * 3 * W);
        memcpy(x + 3 * W, x, sizeof *x * 3);
    }
    if (fix_pole_rows) {
        for (int c = 0; c < N; c++) {
            memcpy(X + 3 * (size_t)c, U + 3 * (nv - 2), sizeof *X * 3);
            memcpy(X + (size_t)(M - 1) * row + 3 * (size_t)c, U + 3 * (nv - 1), sizeof *X * 3);
        }
        return;
    }
    memcpy(X, X + (size_t)(M - 3) * row, sizeof *X * row);
    memcpy(X + (size_t)(M - 1) * row, X + (size_t)(M - 2) * row, sizeof *X * row);
}
