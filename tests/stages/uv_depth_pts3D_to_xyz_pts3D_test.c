/* tests/stages/uv_depth_pts3D_to_xyz_pts3D_test.c: (d, u, v) → (x, y, z) through a space volume
 * (float32 (x, y, z) triples) — grid points exactly (to float32), clipping, the three outputs;
 * a one-component volume is an error naming the port. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_space[4096], g_mesh[4096], g_flat[4096];
enum { D = 4, M = 5, N = 6 };

/* An affine map with values exact in float32. */
static double map(int c, double d, double u, double v) { return c == 0 ? 2 * d + u : c == 1 ? 10 + v - d : 0.5 * u + 3; }

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_space, sizeof g_space, "%s/space.tif", dir);
    snprintf(g_flat, sizeof g_flat, "%s/flat.tif", dir);
    snprintf(g_mesh, sizeof g_mesh, "%s/m.ply", dir);
    free(dir);
    uf_error err = {0};
    geo_volume sp;
    geo_volume_init(&sp);
    CHECK_OK(geo_volume_alloc_c(&sp, D, M, N, 3, GEO_F32, &err), &err);
    float *t = sp.data;
    for (int d = 0; d < D; d++)
        for (int u = 0; u < M; u++)
            for (int v = 0; v < N; v++)
                for (int c = 0; c < 3; c++) t[((d * M + u) * N + v) * 3 + c] = (float)map(c, d, u, v);
    CHECK_OK(geo_volume_write_tiff(g_space, &sp, &err), &err);
    sp.components = 1, sp.dims[2] = 3 * N; /* the same values as one component: not a space */
    CHECK_OK(geo_volume_write_tiff(g_flat, &sp, &err), &err);
    geo_volume_free(&sp);
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, 3, 1, &err), &err);
    const double V[9] = {1, 2, 3, 2.5, 0.5, 4.25, -3, 9, 2};
    memcpy(m.V, V, sizeof V);
    m.F[0] = 0, m.F[1] = 1, m.F[2] = 2;
    CHECK_OK(geo_mesh_write_ply(g_mesh, &m, &err), &err);
    geo_mesh_free(&m);
}

static void points_should_map_through_the_space(void) {
    const char *in[] = {"uv_pts3D", g_mesh, "uv_depth_params", g_space, NULL};
    uf_harness h;
    uf_harness_run(&h, "uv_depth_pts3D_to_xyz_pts3D", "{}", in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_mesh a, b;
    geo_mesh_init(&a), geo_mesh_init(&b);
    CHECK_OK(geo_mesh_read_ply(uf_harness_output(&h, "mesh"), &a, &err), &err);
    CHECK_OK(geo_mesh_read_ply(uf_harness_output(&h, "xyz_mesh"), &b, &err), &err);
    const double *x = geo_mesh_scalar(&a, "x"), *y = geo_mesh_scalar(&a, "y"), *z = geo_mesh_scalar(&a, "z");
    CHECK(x && y && z && a.V[3] == 2.5);
    const double q[3][3] = {{1, 2, 3}, {2.5, 0.5, 4.25}, {0, 4, 2}}; /* the last clipped to the space */
    for (int i = 0; x && i < 3; i++)
        for (int c = 0; c < 3; c++) {
            const double want = map(c, q[i][0], q[i][1], q[i][2]);
            CHECK_NEAR((c == 0 ? x : c == 1 ? y : z)[i], want, 1e-12);
            CHECK_NEAR(b.V[3 * i + c], want, 1e-12);
        }
    geo_record *r = geo_record_read_mat(uf_harness_output(&h, "xyz"), &err);
    const geo_field *p = r ? geo_record_get(r, "xyz_pts3D") : NULL;
    CHECK(p && p->dims[0] == 3 && p->dims[1] == 3);
    geo_record_free(r);
    geo_mesh_free(&a), geo_mesh_free(&b);
    uf_harness_free(&h);
}

static void a_one_component_volume_should_be_an_error(void) {
    const char *in[] = {"uv_pts3D", g_mesh, "uv_depth_params", g_flat, NULL};
    uf_harness h;
    uf_harness_run(&h, "uv_depth_pts3D_to_xyz_pts3D", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "input 'uv_depth_params' is a 4x5x18 volume of 1 float32 value per voxel; a topography space "
                         "has 3 (x, y, z) float32 values per voxel");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(points_should_map_through_the_space);
    UF_RUN(a_one_component_volume_should_be_an_error);
    return uf_test_done();
}
