/* tests/core/topography/flat_resample_test.c: the 2-D resampling of a flattened sheet — affine
 * vertex data come back exactly on a flat sheet coarser than the grid, the level is the mean d,
 * colours of a sheet not quite flat. */
#include <stdlib.h>

#include "stages/core/topography/flat_resample.h"
#include "tests/test.h"

static void check_sheet(double wiggle, double tol) {
    enum { GU = 9, GV = 12, M = 33, N = 45 }; /* a 9×12 vertex sheet spanning the 33×45 pixels */
    double V[GU * GV * 3], S[GU * GV * 2];
    int32_t F[(GU - 1) * (GV - 1) * 6];
    for (int a = 0; a < GU; a++)
        for (int b = 0; b < GV; b++) {
            double *p = V + 3 * (a * GV + b), u = a * (M - 1) / (double)(GU - 1), v = b * (N - 1) / (double)(GV - 1);
            p[0] = 7.0 + wiggle * ((a + b) % 2), p[1] = u, p[2] = v;
            S[2 * (a * GV + b)] = 3 + 2 * u - v, S[2 * (a * GV + b) + 1] = 0.5 * v;
        }
    int f = 0; /* quads */
    for (int a = 0; a + 1 < GU; a++)
        for (int b = 0; b + 1 < GV; b++) {
            const int32_t p = a * GV + b, q = p + GV, r = q + 1, s = p + 1;
            int32_t *t = F + 6 * f++;
            t[0] = p, t[1] = q, t[2] = r, t[3] = r, t[4] = s, t[5] = p;
        }
    double *out = malloc(sizeof *out * M * N * 2), level;
    uf_error err = {0};
    CHECK_OK(geo_topo_flat_resample(V, GU * GV, F, 2 * f, S, 2, M, N, out, &level, &err), &err);
    double mean = 0;
    for (int i = 0; i < GU * GV; i++) mean += V[3 * i] / (GU * GV);
    CHECK_NEAR(level, mean, 1e-12);
    double worst = 0;
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++) {
            worst = fmax(worst, fabs(out[2 * (r * N + c)] - (3 + 2.0 * r - c)));
            worst = fmax(worst, fabs(out[2 * (r * N + c) + 1] - 0.5 * c));
        }
    CHECK(worst < tol);
    CHECK(geo_topo_flat_resample(V, GU * GV, F, 0, S, 2, M, N, out, &level, &err) == UF_EINVAL);
    free(out);
}

/* exact on a flat sheet; within the projection's shift on one that is not quite flat */
static void affine_data_should_come_back_on_the_grid(void) {
    check_sheet(0.0, 1e-12);
    check_sheet(0.01, 1e-3);
}

int main(void) {
    UF_RUN(affine_data_should_come_back_on_the_grid);
    return uf_test_done();
}
