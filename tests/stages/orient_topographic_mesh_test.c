/* tests/stages/orient_topographic_mesh_test.c: a sheet pointing into the cell (−d) is turned to +d;
 * one already pointing out is left alone. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_down[4096];

/* A 3×3 vertex sheet at d = 4, faces wound so that (v1−v0)×(v2−v0) points to −d. */
static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_down, sizeof g_down, "%s/down.ply", dir);
    free(dir);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_alloc(&m, 9, 8, &err), &err);
    for (int i = 0; i < 9; i++) m.V[3 * i] = 4, m.V[3 * i + 1] = i / 3, m.V[3 * i + 2] = i % 3;
    int f = 0;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            const int32_t p = a * 3 + b, q = p + 3, r = q + 1, s = p + 1;
            const int32_t t[6] = {p, s, r, r, q, p}; /* (u,v) clockwise: normal −d */
            memcpy(m.F + 6 * f++, t, sizeof t);
        }
    CHECK_OK(geo_mesh_write_ply(g_down, &m, &err), &err);
    geo_mesh_free(&m);
}

static void a_sheet_into_the_cell_should_be_turned_out(void) {
    const char *in[] = {"mesh", g_down, NULL};
    uf_harness h;
    uf_harness_run(&h, "orient_topographic_mesh", "{}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "signed_volume"), -4 * 2 * 2, 1e-12);
    CHECK(uf_harness_metric(&h, "faces_reversed") == 1);
    char again[4400];
    snprintf(again, sizeof again, "%s", uf_harness_output(&h, "mesh"));
    char copy[4500];
    snprintf(copy, sizeof copy, "%s.up.ply", g_down);
    char cmd[9100];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", again, copy);
    CHECK_INT(system(cmd), 0);
    uf_harness_free(&h);
    const char *in2[] = {"mesh", copy, NULL};
    uf_harness_run(&h, "orient_topographic_mesh", "{}", in2);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "signed_volume"), 16, 1e-12);
    CHECK(uf_harness_metric(&h, "faces_reversed") == 0);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(a_sheet_into_the_cell_should_be_turned_out);
    return uf_test_done();
}
