/* tests/core/volume/interp3_test.c: trilinear sampling, exactness, bounds, and RegularGridInterpolator. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/interp3.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* A trilinear function: every product of at most one power of each coordinate. */
static double tri(const double x[3]) {
    return 0.5 + 1.25 * x[0] - 0.75 * x[1] + 2.0 * x[2] + 0.3 * x[0] * x[1] - 0.2 * x[1] * x[2] + 0.1 * x[0] * x[2] +
           0.05 * x[0] * x[1] * x[2];
}

static double *tri_volume(const size_t d[3]) {
    double *v = malloc(d[0] * d[1] * d[2] * sizeof *v);
    for (size_t a = 0; a < d[0]; a++)
        for (size_t b = 0; b < d[1]; b++)
            for (size_t c = 0; c < d[2]; c++) v[(a * d[1] + b) * d[2] + c] = tri((const double[3]){(double)a, (double)b, (double)c});
    return v;
}

static void interpolation_should_be_exact_on_trilinear_functions(void) {
    const size_t d[3] = {5, 7, 4};
    double *v = tri_volume(d), pts[3 * 200], out[200];
    pyc_rng r = {13};
    for (int k = 0; k < 200; k++)
        for (int a = 0; a < 3; a++) pts[3 * k + a] = pyc_uniform(&r) * (double)(d[a] - 1);
    pts[0] = 4.0, pts[1] = 6.0, pts[2] = 3.0; /* the far corner is inside */
    pts[3] = 0.0, pts[4] = 0.0, pts[5] = 0.0;
    uf_error err = {0};
    CHECK_OK(geo_interp3_linear(v, d, pts, 200, 0, &(double){0.0}, out, &err), &err);
    for (int k = 0; k < 200; k++) CHECK_NEAR(out[k], tri(pts + 3 * k), 1e-12);
    CHECK(out[0] == v[(4 * 7 + 6) * 4 + 3]);
    CHECK(out[1] == v[0]);
    free(v);
}

static void points_outside_should_get_the_fill_value_or_an_error_or_extrapolate(void) {
    const size_t d[3] = {3, 4, 5};
    double *v = tri_volume(d), out[4];
    const double pts[12] = {-1e-9, 1, 1, 1, 3.0000001, 1, 1, 1, 2, 2.5, -3, 6.5};
    uf_error err = {0};
    CHECK_OK(geo_interp3_linear(v, d, pts, 4, 0, &(double){0.0}, out, &err), &err);
    CHECK(out[0] == 0.0 && out[1] == 0.0 && out[3] == 0.0);
    CHECK_NEAR(out[2], tri(pts + 6), 1e-12);
    CHECK_OK(geo_interp3_linear(v, d, pts, 4, 0, &(double){NAN}, out, &err), &err);
    CHECK(isnan(out[0]) && !isnan(out[2]));
    CHECK_OK(geo_interp3_linear(v, d, pts, 4, 0, NULL, out, &err), &err); /* fill None: extrapolate */
    for (int k = 0; k < 4; k++) CHECK_NEAR(out[k], tri(pts + 3 * k), 1e-9);
    CHECK_INT(geo_interp3_linear(v, d, pts, 4, 1, NULL, out, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "point 0") && strstr(err.msg, "dimension 0"));
    uf_error_clear(&err);
    CHECK_OK(geo_interp3_linear(v, d, pts + 6, 1, 1, NULL, out, &err), &err);
    free(v);
}

static void nan_points_should_give_nan_and_flat_axes_their_single_sample(void) {
    const size_t d[3] = {1, 2, 1};
    const double v[2] = {3.0, 5.0}, pts[9] = {0, 0.25, 0, NAN, 0, 0, 0, 1, 0};
    double out[3];
    uf_error err = {0};
    CHECK_OK(geo_interp3_linear(v, d, pts, 3, 0, &(double){0.0}, out, &err), &err);
    CHECK(out[0] == 3.5 && isnan(out[1]) && out[2] == 5.0);
}

static void interpolation_should_equal_scipy_regular_grid_interpolator(void) {
    if (!pycheck_available("interp3")) return;
    const size_t d[3] = {9, 6, 11}, n = 9 * 6 * 11, m = 500;
    pyc_rng r = {21};
    double *v = malloc(n * sizeof *v), *pts = malloc(3 * m * sizeof *pts), *out = malloc(m * sizeof *out),
           *ref = malloc(2 * m * sizeof *ref);
    for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(&r) * 4 - 2;
    for (size_t k = 0; k < m; k++)
        for (int a = 0; a < 3; a++) pts[3 * k + a] = pyc_uniform(&r) * ((double)d[a] + 1.0) - 1.0; /* some outside */
    for (int a = 0; a < 3; a++) pts[a] = (double)(d[a] - 1), pts[3 + a] = 2.0; /* grid points */
    char *dir = pycheck_dir(), script[1024];
    CHECK_INT(pycheck_write(dir, "v.f8", v, n * sizeof *v), 0);
    CHECK_INT(pycheck_write(dir, "p.f8", pts, 3 * m * sizeof *pts), 0);
    snprintf(script, sizeof script,
             "v = np.fromfile('v.f8', '<f8').reshape(%zu, %zu, %zu)\n"
             "p = np.fromfile('p.f8', '<f8').reshape(-1, 3)\n"
             "g = tuple(np.arange(s) for s in v.shape)\n"
             "a = interp.RegularGridInterpolator(g, v, method='linear', bounds_error=False, fill_value=0)(p)\n"
             "b = interp.RegularGridInterpolator(g, v, method='linear', bounds_error=False, fill_value=None)(p)\n"
             "np.concatenate([a, b]).astype('<f8').tofile('o.f8')\n",
             d[0], d[1], d[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "o.f8", ref, 2 * m * sizeof *ref), 0);
    uf_error err = {0};
    size_t outside = 0;
    CHECK_OK(geo_interp3_linear(v, d, pts, m, 0, &(double){0.0}, out, &err), &err);
    for (size_t k = 0; k < m; k++) {
        CHECK_NEAR(out[k], ref[k], 1e-12);
        outside += ref[k] == 0.0;
    }
    CHECK(outside > 50);
    CHECK_OK(geo_interp3_linear(v, d, pts, m, 0, NULL, out, &err), &err);
    for (size_t k = 0; k < m; k++) CHECK_NEAR(out[k], ref[m + k], 1e-12);
    pycheck_done(dir);
    free(v);
    free(pts);
    free(out);
    free(ref);
}

int main(void) {
    UF_RUN(interpolation_should_be_exact_on_trilinear_functions);
    UF_RUN(points_outside_should_get_the_fill_value_or_an_error_or_extrapolate);
    UF_RUN(nan_points_should_give_nan_and_flat_axes_their_single_sample);
    UF_RUN(interpolation_should_equal_scipy_regular_grid_interpolator);
    return uf_test_done();
}
