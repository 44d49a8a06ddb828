/* tests/core/topography/uv_smooth_test.c: the spherical padding map and the box smoothing of
 * the outward propagation — the padding formula, a brute-force double sum, scipy's
 * convolve1d bit for bit, the antipodal option on an analytic sphere. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/uv_smooth.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void padding_should_follow_the_reference_map(void) {
    enum { M = 12, N = 11, W = 2, P = 3 * W, PM = M + 2 * P, PN = N + 2 * P };
    double x[M * N * 3], ext[PM * PN * 3];
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++)
            for (int k = 0; k < 3; k++) x[3 * (r * N + c) + k] = 1000.0 * r + c + 0.1 * k;
    uf_error err = {0};
    geo_topo_uv_smoother *s = geo_topo_uv_smoother_new(M, N, W, 0, &err);
    CHECK(s != NULL);
    geo_topo_uv_pad(s, x, ext);
    int bad = 0;
    for (int rp = 0; rp < PM; rp++)
        for (int cp = 0; cp < PN; cp++) {
            const int r = rp - P, c = cp - P;
            double want;
            if (r < 0) want = 1000.0 * -r + (((N - 1 - c) % N) + N) % N;          /* ext(−k, c) = x(k, N−1−c) */
            else if (r > M - 1) want = 1000.0 * (2 * (M - 1) - r) + (((N - 1 - c) % N) + N) % N;
            else want = 1000.0 * r + ((c % N) + N) % N;
            bad += ext[3 * (rp * PN + cp)] != want;
        }
    CHECK_INT(bad, 0);
    geo_topo_uv_smoother_free(s);
}

static void smoothing_should_equal_the_double_sum_of_the_padded_grid(void) {
    enum { M = 20, N = 17, W = 3, P = 3 * W, PM = M + 2 * P, PN = N + 2 * P };
    double *x = malloc(sizeof *x * M * N * 3), *y = malloc(sizeof *y * M * N * 3), *ext = malloc(sizeof *ext * PM * PN * 3);
    pyc_rng rng = {3};
    for (int e = 0; e < M * N * 3; e++) x[e] = pyc_uniform(&rng) - 0.5;
    uf_error err = {0};
    geo_topo_uv_smoother *s = geo_topo_uv_smoother_new(M, N, W, 0, &err);
    geo_topo_uv_pad(s, x, ext);
    geo_topo_uv_smooth(s, x, y);
    double worst = 0;
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++)
            for (int k = 0; k < 3; k++) {
                double sum = 0;
                for (int a = -W; a <= W; a++)
                    for (int b = -W; b <= W; b++) sum += ext[3 * ((r + P + a) * PN + c + P + b) + k];
                worst = fmax(worst, fabs(sum / ((2 * W + 1) * (2 * W + 1)) - y[3 * (r * N + c) + k]));
            }
    CHECK(worst < 1e-14);
    geo_topo_uv_smooth(s, x, x); /* in place */
    CHECK(!memcmp(x, y, sizeof *x * M * N * 3));
    geo_topo_uv_smoother_free(s);
    free(x), free(y), free(ext);
}

static void windows_should_be_checked_and_zero_should_be_the_identity(void) {
    uf_error err = {0};
    CHECK(geo_topo_uv_smoother_new(10, 30, 4, 0, &err) == NULL); /* 3·4 + 1 > 10 */
    CHECK_INT(err.code, UF_EINVAL);
    uf_error_clear(&err);
    CHECK(geo_topo_uv_smoother_new(40, 11, 4, 0, &err) == NULL); /* 12 > 11 */
    uf_error_clear(&err);
    geo_topo_uv_smoother *s = geo_topo_uv_smoother_new(4, 5, 0, 0, &err);
    double x[60], y[60];
    for (int e = 0; e < 60; e++) x[e] = e;
    geo_topo_uv_smooth(s, x, y);
    CHECK(!memcmp(x, y, sizeof x));
    geo_topo_uv_smoother_free(s);
    geo_topo_uv_smoother_free(NULL);
}

/* The library's uv sphere: φ = linspace(−π, π, N) along columns, θ = linspace(−π, 0, M). */
static void sphere_point(double th, double ph, double *p) {
    p[0] = sin(th) * cos(ph), p[1] = sin(th) * sin(ph), p[2] = cos(th);
}

static void antipodal_padding_should_continue_a_sphere_through_its_poles(void) {
    enum { M = 31, N = 41, W = 3, P = 3 * W, PM = M + 2 * P, PN = N + 2 * P };
    double x[M * N * 3], ext[PM * PN * 3];
    const double dth = M_PI / (M - 1), dph = 2 * M_PI / (N - 1);
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++) sphere_point(-M_PI + r * dth, -M_PI + c * dph, x + 3 * (r * N + c));
    uf_error err = {0};
    geo_topo_uv_smoother *s = geo_topo_uv_smoother_new(M, N, W, 1, &err);
    geo_topo_uv_pad(s, x, ext);
    double worst = 0;
    for (int rp = 0; rp < PM; rp++)
        for (int cp = 0; cp < PN; cp++) {
            double want[3];
            sphere_point(-M_PI + (rp - P) * dth, -M_PI + (cp - P) * dph, want);
            for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(ext[3 * (rp * PN + cp) + k] - want[k]));
        }
    CHECK(worst < 1e-12);
    /* the reference padding is not this continuation */
    geo_topo_uv_smoother *r = geo_topo_uv_smoother_new(M, N, W, 0, &err);
    geo_topo_uv_pad(r, x, ext);
    double ref_worst = 0;
    for (int cp = 0; cp < PN; cp++) {
        double want[3];
        sphere_point(-M_PI - 2 * dth, -M_PI + (cp - P) * dph, want);
        for (int k = 0; k < 3; k++) ref_worst = fmax(ref_worst, fabs(ext[3 * ((P - 2) * PN + cp) + k] - want[k]));
    }
    CHECK(ref_worst > 0.1);
    geo_topo_uv_smoother_free(s);
    geo_topo_uv_smoother_free(r);
}

static void smoothing_should_equal_the_reference_bit_for_bit(void) {
    if (!pycheck_available("smooth_unwrap_params_3D_spherical")) return;
    enum { M = 40, N = 46, W = 5 };
    double *x = malloc(sizeof *x * M * N * 3), *y = malloc(sizeof *y * M * N * 3), *ref = malloc(sizeof *ref * M * N * 3);
    pyc_rng rng = {11};
    for (int e = 0; e < M * N * 3; e++) x[e] = pyc_uniform(&rng) * 2 - 1;
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "x.f8", x, sizeof *x * M * N * 3), 0);
    const char *script =
        "x = np.fromfile('x.f8').reshape(40, 46, 3); w = 5; p = 3 * w\n"
        "a = np.hstack([x[:, -p:], x, x[:, :p]])\n"
        "a = np.vstack([a[1:p+1][:, ::-1][::-1], a, a[-p-1:-1][:, ::-1][::-1]])\n"
        "f = np.ones(2 * w + 1); f = f / float(np.sum(f))\n"
        "a = ndi.convolve1d(a, weights=f, axis=0); a = ndi.convolve1d(a, weights=f, axis=1)\n"
        "a[p:-p][:, p:-p].copy().tofile('y.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "y.f8", ref, sizeof *ref * M * N * 3), 0);
    uf_error err = {0};
    geo_topo_uv_smoother *s = geo_topo_uv_smoother_new(M, N, W, 0, &err);
    geo_topo_uv_smooth(s, x, y);
    int differ = 0;
    for (int e = 0; e < M * N * 3; e++) differ += memcmp(&y[e], &ref[e], sizeof(double)) != 0;
    CHECK_INT(differ, 0);
    geo_topo_uv_smoother_free(s);
    pycheck_done(dir);
    free(x), free(y), free(ref);
}

int main(void) {
    UF_RUN(padding_should_follow_the_reference_map);
    UF_RUN(smoothing_should_equal_the_double_sum_of_the_padded_grid);
    UF_RUN(windows_should_be_checked_and_zero_should_be_the_identity);
    UF_RUN(antipodal_padding_should_continue_a_sphere_through_its_poles);
    UF_RUN(smoothing_should_equal_the_reference_bit_for_bit);
    return uf_test_done();
}
