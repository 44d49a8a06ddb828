/* tests/stages/sample_flattened_topography_test.c: the 2-D resampling stage — colours and scalars
 * that are affine in (u, v) come back on the grid; the grid from the parameter; errors. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "stages/glue/artifact.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

enum { GU = 9, GV = 11, M = 17, N = 21 };
static char g_flat[4096];

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_flat, sizeof g_flat, "%s/flat.ply", dir);
    free(dir);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_alloc(&m, GU * GV, 2 * (GU - 1) * (GV - 1), &err), &err);
    m.rgba = malloc(4 * GU * GV);
    double *s = malloc(sizeof *s * GU * GV);
    for (int a = 0; a < GU; a++)
        for (int b = 0; b < GV; b++) {
            const int i = a * GV + b;
            const double u = a * (M - 1) / (double)(GU - 1), v = b * (N - 1) / (double)(GV - 1);
            m.V[3 * i] = 12.0, m.V[3 * i + 1] = u, m.V[3 * i + 2] = v;
            m.rgba[4 * i] = (uint8_t)(10 * u), m.rgba[4 * i + 1] = (uint8_t)(10 * v), m.rgba[4 * i + 2] = 200, m.rgba[4 * i + 3] = 255;
            s[i] = 0.25 * u - v;
        }
    int f = 0;
    for (int a = 0; a + 1 < GU; a++)
        for (int b = 0; b + 1 < GV; b++) {
            const int32_t p = a * GV + b, q = p + GV, r = q + 1, t = p + 1;
            const int32_t tri[6] = {p, q, r, r, t, p};
            memcpy(m.F + 6 * f++, tri, sizeof tri);
        }
    CHECK_OK(geo_mesh_set_scalar(&m, "H", s, &err), &err);
    CHECK_OK(geo_mesh_write_ply(g_flat, &m, &err), &err);
    geo_mesh_free(&m);
    free(s);
}

static void affine_colours_and_scalars_should_come_back_on_the_grid(void) {
    const char *in[] = {"mesh", g_flat, NULL};
    uf_harness h;
    uf_harness_run(&h, "sample_flattened_topography", "{\"grid_shape\": [17, 21], \"scalars\": [\"H\"]}", in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_volume img, sc;
    geo_volume_init(&img), geo_volume_init(&sc);
    CHECK_OK(geo_image_read_tiff(uf_harness_output(&h, "image"), &img, &err), &err);
    CHECK_OK(geo_volume_read_tiff(uf_harness_output(&h, "scalars"), &sc, &err), &err);
    CHECK(img.dims[0] == M && img.dims[1] == N && img.dims[2] == 3 && sc.dims[2] == 1);
    int bad = 0;
    double worst = 0;
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++) {
            const uint8_t *p = (const uint8_t *)img.data + 3 * (r * N + c);
            /* the blend of uint8(10u) values is exact for integer pixels on the vertex lines; elsewhere
             * it is within one of truncating 10·r */
            bad += abs((int)p[0] - 10 * r) > 1 || abs((int)p[1] - 10 * c) > 1 || p[2] != 200;
            worst = fmax(worst, fabs(((const double *)sc.data)[r * N + c] - (0.25 * r - c)));
        }
    CHECK_INT(bad, 0);
    CHECK(worst < 1e-9);
    CHECK_NEAR(uf_harness_metric(&h, "level"), 12.0, 1e-12);
    geo_volume_free(&img), geo_volume_free(&sc);
    uf_harness_free(&h);
    /* the grid's M x N from a space volume (D x M x N of float32 triples), read without its pixels */
    char space[4200];
    snprintf(space, sizeof space, "%s.space.tif", g_flat);
    geo_volume sp;
    geo_volume_init(&sp);
    CHECK_OK(geo_volume_alloc_c(&sp, 2, M, N, 3, GEO_F32, &err), &err);
    CHECK_OK(geo_volume_write_tiff(space, &sp, &err), &err);
    geo_volume_free(&sp);
    const char *in2[] = {"mesh", g_flat, "space", space, NULL};
    uf_harness_run(&h, "sample_flattened_topography", "{}", in2);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_metric(&h, "M") == M && uf_harness_metric(&h, "N") == N);
    uf_harness_free(&h);
    uf_harness_run(&h, "sample_flattened_topography", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "give the input 'space' or 'grid_shape'");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(affine_colours_and_scalars_should_come_back_on_the_grid);
    return uf_test_done();
}
