/* tests/core/volume/gradient_test.c: numpy.gradient semantics on polynomials, and against numpy. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/gradient.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* f(x) = 1 + 2x0 − x1 + 0.5x2 + 0.25x0² − 0.75x1² + 1.5x2² + x0x1 − 0.5x1x2 + 0.3x0x2 */
static double quad(const double x[3]) {
    return 1 + 2 * x[0] - x[1] + 0.5 * x[2] + 0.25 * x[0] * x[0] - 0.75 * x[1] * x[1] + 1.5 * x[2] * x[2] +
           x[0] * x[1] - 0.5 * x[1] * x[2] + 0.3 * x[0] * x[2];
}

static void dquad(const double x[3], double g[3]) {
    g[0] = 2 + 0.5 * x[0] + x[1] + 0.3 * x[2];
    g[1] = -1 - 1.5 * x[1] + x[0] - 0.5 * x[2];
    g[2] = 0.5 + 3.0 * x[2] - 0.5 * x[1] + 0.3 * x[0];
}

static void gradient_should_be_exact_for_quadratics_inside_and_at_midpoints_on_edges(void) {
    const size_t dims[3] = {6, 5, 7}, n = 210;
    const double h[3] = {0.5, 1.0, 2.0};
    double *f = malloc(n * sizeof *f), *g[3];
    for (int d = 0; d < 3; d++) g[d] = malloc(n * sizeof(double));
    for (size_t i0 = 0; i0 < 6; i0++)
        for (size_t i1 = 0; i1 < 5; i1++)
            for (size_t i2 = 0; i2 < 7; i2++)
                f[(i0 * 5 + i1) * 7 + i2] = quad((const double[3]){h[0] * (double)i0, h[1] * (double)i1, h[2] * (double)i2});
    uf_error err = {0};
    CHECK_OK(geo_gradient(f, dims, h, g[0], g[1], g[2], &err), &err);
    for (size_t i0 = 0; i0 < 6; i0++)
        for (size_t i1 = 0; i1 < 5; i1++)
            for (size_t i2 = 0; i2 < 7; i2++) {
                const size_t idx[3] = {i0, i1, i2};
                for (int d = 0; d < 3; d++) {
                    /* one-sided differences are the derivative half a step inside */
                    double x[3] = {h[0] * (double)i0, h[1] * (double)i1, h[2] * (double)i2}, e[3];
                    if (idx[d] == 0) x[d] += 0.5 * h[d];
                    if (idx[d] == dims[d] - 1) x[d] -= 0.5 * h[d];
                    dquad(x, e);
                    CHECK_NEAR(g[d][(i0 * 5 + i1) * 7 + i2], e[d], 1e-12);
                }
            }
    free(f);
    for (int d = 0; d < 3; d++) free(g[d]);
}

static void divergence_should_equal_the_sum_of_the_three_axis_gradients(void) {
    const size_t dims[3] = {4, 6, 5}, n = 120;
    pyc_rng r = {3};
    double *v[3], *g = malloc(n * sizeof *g), *div = malloc(n * sizeof *div), *sum = calloc(n, sizeof *sum);
    for (int d = 0; d < 3; d++) {
        v[d] = malloc(n * sizeof(double));
        for (size_t i = 0; i < n; i++) v[d][i] = pyc_uniform(&r);
    }
    uf_error err = {0};
    const double h[3] = {1.0, 0.3, 2.0};
    CHECK_OK(geo_divergence(v[0], v[1], v[2], dims, h, div, &err), &err);
    for (int d = 0; d < 3; d++) {
        CHECK_OK(geo_gradient_axis(v[d], dims, d, h[d], g, &err), &err);
        for (size_t i = 0; i < n; i++) sum[i] += g[i];
    }
    for (size_t i = 0; i < n; i++) CHECK(div[i] == sum[i]);
    /* div of (x0², x1², x2²) = 2(x0 + x1 + x2) inside (unit spacing) */
    for (size_t i0 = 0; i0 < 4; i0++)
        for (size_t i1 = 0; i1 < 6; i1++)
            for (size_t i2 = 0; i2 < 5; i2++) {
                size_t e = (i0 * 6 + i1) * 5 + i2;
                v[0][e] = (double)(i0 * i0);
                v[1][e] = (double)(i1 * i1);
                v[2][e] = (double)(i2 * i2);
            }
    CHECK_OK(geo_divergence(v[0], v[1], v[2], dims, NULL, div, &err), &err);
    CHECK(div[(2 * 6 + 3) * 5 + 1] == 2.0 * (2 + 3 + 1));
    free(g);
    free(div);
    free(sum);
    for (int d = 0; d < 3; d++) free(v[d]);
}

static void gradient_should_reject_axes_with_fewer_than_two_samples(void) {
    double f[4] = {0}, g[4];
    uf_error err = {0};
    CHECK_INT(geo_gradient_axis(f, (const size_t[3]){4, 1, 1}, 1, 1.0, g, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "at least 2") != NULL);
    uf_error_clear(&err);
    CHECK_OK(geo_gradient_axis(f, (const size_t[3]){4, 1, 1}, 0, 1.0, g, &err), &err);
    CHECK_INT(geo_gradient_axis(f, (const size_t[3]){4, 1, 1}, 3, 1.0, g, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_gradient_axis(f, (const size_t[3]){4, 1, 1}, 0, 0.0, g, &err), UF_EINVAL);
}

static void gradient_should_equal_numpy_gradient_bit_for_bit(void) {
    if (!pycheck_available("gradient")) return;
    const size_t dims[3] = {13, 2, 17}, n = 13 * 2 * 17;
    const double h[3] = {0.16, 1.0, 3.0};
    pyc_rng r = {8};
    double *f = malloc(n * sizeof *f), *g = malloc(n * sizeof *g), *ref = malloc(3 * n * sizeof *ref);
    for (size_t i = 0; i < n; i++) f[i] = pyc_uniform(&r) * 10 - 5;
    char *dir = pycheck_dir(), script[512];
    CHECK_INT(pycheck_write(dir, "f.f8", f, n * sizeof *f), 0);
    snprintf(script, sizeof script,
             "f = np.fromfile('f.f8', '<f8').reshape(%zu, %zu, %zu)\n"
             "np.stack(np.gradient(f, %.17g, %.17g, %.17g)).astype('<f8').tofile('g.f8')\n",
             dims[0], dims[1], dims[2], h[0], h[1], h[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "g.f8", ref, 3 * n * sizeof *ref), 0);
    uf_error err = {0};
    for (int d = 0; d < 3; d++) {
        CHECK_OK(geo_gradient_axis(f, dims, d, h[d], g, &err), &err);
        CHECK(memcmp(g, ref + (size_t)d * n, n * sizeof *g) == 0);
    }
    pycheck_done(dir);
    free(f);
    free(g);
    free(ref);
}

int main(void) {
    UF_RUN(gradient_should_be_exact_for_quadratics_inside_and_at_midpoints_on_edges);
    UF_RUN(divergence_should_equal_the_sum_of_the_three_axis_gradients);
    UF_RUN(gradient_should_reject_axes_with_fewer_than_two_samples);
    UF_RUN(gradient_should_equal_numpy_gradient_bit_for_bit);
    return uf_test_done();
}
