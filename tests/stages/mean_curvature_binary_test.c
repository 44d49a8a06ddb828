/* tests/stages/mean_curvature_binary_test.c: the H volume, its mask, normals and sdf. */
#include <math.h>
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_binary[4096];
enum { N = 40 };

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_binary, sizeof g_binary, "%s/ball.tif", dir);
    free(dir);
    geo_volume b;
    geo_volume_init(&b);
    uf_error err = {0};
    CHECK_OK(geo_volume_alloc(&b, N, N, N, GEO_U8, &err), &err);
    uint8_t *p = b.data;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++)
            for (int k = 0; k < N; k++) {
                double x = i - 20.2, y = j - 19.7, z = k - 20.1;
                p[(i * N + j) * N + k] = (x * x + y * y + z * z <= 100) ? 255 : 0; /* 0/255 counts as > 0 */
            }
    CHECK_OK(geo_volume_write_tiff(g_binary, &b, &err), &err);
    geo_volume_free(&b);
}

static void defaults_should_mask_off_the_shell_and_give_unit_normals(void) {
    const char *in[] = {"binary", g_binary, NULL};
    uf_harness h;
    uf_harness_run(&h, "mean_curvature_binary", "{}", in);
    CHECK_OK(h.rc, &h.err);
    geo_volume H;
    uf_harness_read_volume(&h, "H", &H);
    const double *v = H.data;
    if (v) {
        CHECK(isnan(v[0]));
        CHECK(isnan(v[(20 * N + 20) * N + 20]));
        double s = v[(30 * N + 20) * N + 20]; /* on the surface, x0 = 30.2 */
        CHECK(s > 0 && fabs(s * 10 - 1) < 0.2);
    }
    geo_record *r = uf_harness_read_record(&h, "normals");
    const geo_field *f = r ? geo_record_get(r, "normals") : NULL;
    CHECK(f && f->rank == 4);
    if (f) {
        /* column-major (c, i0, i1, i2): the normal at (30, 20, 20) points inward along −x0 */
        const double *n = f->data;
        size_t at = 3 * (30 + (size_t)N * (20 + (size_t)N * 20));
        CHECK_NEAR(sqrt(n[at] * n[at] + n[at + 1] * n[at + 1] + n[at + 2] * n[at + 2]), 1, 1e-9);
        CHECK(n[at] < -0.9);
    }
    geo_record_free(r);
    geo_volume_free(&H);
    uf_harness_free(&h);
}

static void no_mask_should_keep_every_value_finite(void) {
    const char *in[] = {"binary", g_binary, NULL};
    uf_harness h;
    uf_harness_run(&h, "mean_curvature_binary", "{\"smooth\": 1, \"mask\": false, \"smooth_gradient\": 2}", in);
    CHECK_OK(h.rc, &h.err);
    geo_volume H;
    uf_harness_read_volume(&h, "H", &H);
    size_t bad = 0;
    for (size_t i = 0; H.data && i < geo_volume_count(&H); i++) bad += !isfinite(((double *)H.data)[i]);
    CHECK_INT(bad, 0);
    uf_harness h2;
    uf_harness_run(&h2, "mean_curvature_binary", "{\"smooth\": 1.5, \"mask\": true}", in);
    CHECK_INT(h2.rc, UF_EINVAL);
    uf_harness_free(&h2);
    geo_volume_free(&H);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(defaults_should_mask_off_the_shell_and_give_unit_normals);
    UF_RUN(no_mask_should_keep_every_value_finite);
    return uf_test_done();
}
