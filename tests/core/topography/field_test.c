/* tests/core/topography/field_test.c: the unit vector fields of Step 5 — against numpy/scipy,
 * zero where the gradient vanishes, unit length elsewhere, radial on a ball. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/field.h"
#include "stages/core/volume/signed_distance.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void ball_sdf(const size_t d[3], double R, double *phi) {
    size_t n = d[0] * d[1] * d[2];
    uint8_t *b = malloc(n);
    for (size_t i = 0; i < d[0]; i++)
        for (size_t j = 0; j < d[1]; j++)
            for (size_t k = 0; k < d[2]; k++) {
                double x = i - 0.5 * (d[0] - 1), y = j - 0.5 * (d[1] - 1), z = k - 0.5 * (d[2] - 1);
                b[(i * d[1] + j) * d[2] + k] = x * x + y * y + z * z <= R * R;
            }
    uf_error err = {0};
    CHECK_OK(geo_signed_distance(b, d, phi, &err), &err);
    free(b);
}

static void field_should_be_unit_and_point_into_a_ball(void) {
    const size_t d[3] = {31, 29, 33}, n = 31 * 29 * 33;
    double *phi = malloc(n * sizeof *phi);
    ball_sdf(d, 9.0, phi);
    geo_topo_vfield v = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_unit_field(phi, d, 1.0, NULL, NULL, &v, &err), &err);
    double worst_len = 0, worst_dot = 1;
    for (size_t i = 0; i < d[0]; i++)
        for (size_t j = 0; j < d[1]; j++)
            for (size_t k = 0; k < d[2]; k++) {
                size_t e = (i * d[1] + j) * d[2] + k;
                double x = i - 15.0, y = j - 14.0, z = k - 16.0, r = sqrt(x * x + y * y + z * z);
                double g[3] = {v.c[0][e], v.c[1][e], v.c[2][e]};
                double len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                if (len != 0) worst_len = fmax(worst_len, fabs(len - 1)); /* 0 at the symmetric centre */
                if (r > 4 && r < 12) worst_dot = fmin(worst_dot, -(g[0] * x + g[1] * y + g[2] * z) / r);
            }
    CHECK(worst_len < 1e-12);
    CHECK(worst_dot > 0.97); /* inward, up to the staircase of the digital ball */
    geo_topo_vfield_free(&v);
    /* a constant volume has no gradient: zero vectors, not NaN */
    for (size_t e = 0; e < n; e++) phi[e] = 2.5;
    CHECK_OK(geo_topo_unit_field(phi, d, 3.0, NULL, NULL, &v, &err), &err);
    int nonzero = 0;
    for (size_t e = 0; e < n; e++) nonzero += v.c[0][e] != 0 || v.c[1][e] != 0 || v.c[2][e] != 0;
    CHECK_INT(nonzero, 0);
    geo_topo_vfield_free(&v);
    geo_topo_vfield_free(NULL);
    free(phi);
}

static int cancel_now(void *u) { return ++*(int *)u > 1; }

static void field_should_stop_when_cancelled(void) {
    const size_t d[3] = {8, 8, 8};
    double phi[512];
    for (int e = 0; e < 512; e++) phi[e] = e;
    geo_topo_vfield v = {0};
    uf_error err = {0};
    int calls = 0;
    CHECK(geo_topo_unit_field(phi, d, 1.0, cancel_now, &calls, &v, &err) == UF_ECANCEL);
    CHECK(v.c[0] == NULL);
}

static void field_should_equal_numpy_and_scipy(void) {
    if (!pycheck_available("the Step 5 field")) return;
    const size_t d[3] = {24, 21, 26}, n = 24 * 21 * 26;
    double *phi = malloc(n * sizeof *phi), *ref = malloc(3 * n * sizeof *ref);
    ball_sdf(d, 7.5, phi);
    pyc_rng r = {5};
    for (size_t e = 0; e < n; e++) phi[e] += 0.3 * pyc_uniform(&r); /* break the symmetries */
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "f.f8", phi, n * sizeof *phi), 0);
    const char *script =
        "f = np.fromfile('f.f8').reshape(24, 21, 26)\n"
        "g = np.array(np.gradient(f))\n"
        "g = g/(np.linalg.norm(g, axis=0)[None,...] + 1e-20).astype(np.float32)\n"
        "g = np.array([ndi.gaussian_filter(c, sigma=3) for c in g])\n"
        "g = g/(np.linalg.norm(g, axis=0)[None,...] + 1e-20)\n"
        "g.tofile('g.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "g.f8", ref, 3 * n * sizeof *ref), 0);
    geo_topo_vfield v = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_unit_field(phi, d, 3.0, NULL, NULL, &v, &err), &err);
    double worst = 0;
    for (int k = 0; k < 3; k++)
        for (size_t e = 0; e < n; e++) worst = fmax(worst, fabs(v.c[k][e] - ref[k * n + e]));
    CHECK(worst < 1e-14);
    geo_topo_vfield_free(&v);
    pycheck_done(dir);
    free(phi), free(ref);
}

int main(void) {
    UF_RUN(field_should_be_unit_and_point_into_a_ball);
    UF_RUN(field_should_stop_when_cancelled);
    UF_RUN(field_should_equal_numpy_and_scipy);
    return uf_test_done();
}
