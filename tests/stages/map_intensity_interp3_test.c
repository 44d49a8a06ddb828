/* tests/stages/map_intensity_interp3_test.c: the look-up stage — values at a mesh's vertices and
 * at three of its scalars, reversed points, fill outside, the grid_shape check. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_vol[4096], g_mesh[4096];

static double f(double a, double b, double c) { return 1 + 2 * a - 3 * b + 0.5 * c; }

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_vol, sizeof g_vol, "%s/v.tif", dir);
    snprintf(g_mesh, sizeof g_mesh, "%s/m.ply", dir);
    free(dir);
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc(&v, 5, 6, 7, GEO_F64, &err), &err);
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 6; b++)
            for (int c = 0; c < 7; c++) ((double *)v.data)[(a * 6 + b) * 7 + c] = f(a, b, c);
    CHECK_OK(geo_volume_write_tiff(g_vol, &v, &err), &err);
    geo_volume_free(&v);
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, 4, 2, &err), &err);
    const double V[12] = {1.5, 2.25, 3.0, 0, 0, 0, 3.5, 4.0, 5.5, 9, 1, 1}; /* the last is outside */
    memcpy(m.V, V, sizeof V);
    const int32_t F[6] = {0, 1, 2, 1, 2, 3};
    memcpy(m.F, F, sizeof F);
    const double z[4] = {1.5, 0, 3.5, 1}, y[4] = {2.25, 0, 4, 1}, x[4] = {3, 0, 5.5, 9};
    CHECK_OK(geo_mesh_set_scalar(&m, "x", x, &err), &err);
    CHECK_OK(geo_mesh_set_scalar(&m, "y", y, &err), &err);
    CHECK_OK(geo_mesh_set_scalar(&m, "z", z, &err), &err);
    CHECK_OK(geo_mesh_write_ply(g_mesh, &m, &err), &err);
    geo_mesh_free(&m);
}

static void values_should_be_the_trilinear_interpolant(void) {
    const char *in[] = {"query", g_mesh, "I_ref", g_vol, NULL};
    uf_harness h;
    uf_harness_run(&h, "map_intensity_interp3", "{\"fill_value\": -1, \"scalar\": \"H\"}", in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_read_ply(uf_harness_output(&h, "mesh"), &m, &err), &err);
    const double *H = geo_mesh_scalar(&m, "H");
    CHECK(H != NULL);
    if (H) {
        CHECK_NEAR(H[0], f(1.5, 2.25, 3.0), 1e-12);
        CHECK_NEAR(H[2], f(3.5, 4.0, 5.5), 1e-12);
        CHECK(H[3] == -1);
    }
    CHECK_NEAR(uf_harness_metric(&h, "n_outside"), 1, 0);
    geo_record *r = geo_record_read_mat(uf_harness_output(&h, "values"), &err);
    CHECK(r && geo_record_get(r, "I_query") && geo_record_get(r, "I_query")->dims[1] == 4);
    geo_record_free(r);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    /* the same points from the scalars x, y, z reversed to (z, y, x), as the seed does */
    uf_harness_run(&h, "map_intensity_interp3", "{\"points\": [\"x\", \"y\", \"z\"], \"reverse_points\": true, \"fill_value\": -1}", in);
    CHECK_OK(h.rc, &h.err);
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_read_ply(uf_harness_output(&h, "mesh"), &m, &err), &err);
    const double *I = geo_mesh_scalar(&m, "I_query");
    CHECK(I && fabs(I[0] - f(1.5, 2.25, 3.0)) < 1e-12 && I[3] == -1);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void a_wrong_grid_shape_or_method_should_be_an_error(void) {
    const char *in[] = {"query", g_mesh, "I_ref", g_vol, NULL};
    uf_harness h;
    uf_harness_run(&h, "map_intensity_interp3", "{\"grid_shape\": [5, 6, 8]}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "'grid_shape' must equal I_ref's shape [5, 6, 7]");
    uf_harness_free(&h);
    uf_harness_run(&h, "map_intensity_interp3", "{\"points\": [\"x\", \"w\", \"z\"]}", in);
    CHECK_STR(h.err.msg, "the query mesh has no vertex scalar 'w'");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(values_should_be_the_trilinear_interpolant);
    UF_RUN(a_wrong_grid_shape_or_method_should_be_an_error);
    return uf_test_done();
}
