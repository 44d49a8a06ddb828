/* tests/stages/conformalized_mean_curvature_flow_topography_test.c: the Step 7 flow stage on the
 * spec's height-field sheet — the tutorial's records, a flat last iterate at the length-weighted
 * boundary level with the border's (u, v) unchanged and the colours carried; a closed mesh is an
 * error. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

enum { GM = 41, GN = 61 };
static char g_sheet[4096], g_tet[4096];

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_sheet, sizeof g_sheet, "%s/sheet.ply", dir);
    snprintf(g_tet, sizeof g_tet, "%s/tet.ply", dir);
    free(dir);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_alloc(&m, GM * GN, 2 * (GM - 1) * (GN - 1), &err), &err);
    m.rgba = malloc(4 * GM * GN);
    for (int u = 0; u < GM; u++)
        for (int v = 0; v < GN; v++) {
            double *p = m.V + 3 * (u * GN + v);
            p[0] = 20 + 3 * sin(u / 4.0) * cos(v / 5.0), p[1] = u, p[2] = v;
            uint8_t *c = m.rgba + 4 * (u * GN + v);
            c[0] = (uint8_t)(4 * u), c[1] = (uint8_t)(4 * v), c[2] = 7, c[3] = 255;
        }
    int f = 0;
    for (int u = 0; u + 1 < GM; u++)
        for (int v = 0; v + 1 < GN; v++) {
            const int32_t a = u * GN + v, b = (u + 1) * GN + v, c = b + 1, d = a + 1;
            const int32_t t[6] = {a, b, c, c, d, a};
            memcpy(m.F + 6 * f++, t, sizeof t);
        }
    CHECK_OK(geo_mesh_write_ply(g_sheet, &m, &err), &err);
    geo_mesh_free(&m);
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, 4, 4, &err), &err);
    const double P[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int32_t T[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    memcpy(m.V, P, sizeof P), memcpy(m.F, T, sizeof T);
    CHECK_OK(geo_mesh_write_ply(g_tet, &m, &err), &err);
    geo_mesh_free(&m);
}

/* The tutorial's measures keys, in the reference's order. */
static int r_ok(const geo_record *r) {
    static const char *const keys[] = {"mean_curvature_iter", "max_curvature_iter", "gauss_curvature_iter",
                                       "canonical_c_all", "canonical_area_all", "flow_d_all", "V0_max"};
    if (r->n != 7) return 0;
    for (int k = 0; k < 7; k++)
        if (strcmp(r->fields[k].name, keys[k])) return 0;
    return r->fields[5].dims[1] == 3;
}

static void the_sheet_should_flatten_and_keep_its_border(void) {
    const char *in[] = {"mesh", g_sheet, NULL};
    uf_harness h;
    uf_harness_run(&h, "conformalized_mean_curvature_flow_topography", "{\"max_iter\": 3, \"delta\": 1.0e4}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_metric(&h, "iterations") == 3 && uf_harness_metric(&h, "loop_vertices") == 2 * (GM + GN) - 4);
    CHECK(uf_harness_metric(&h, "flat_d_std") < 5e-5);
    CHECK_NEAR(uf_harness_metric(&h, "flat_level"), 20.2253, 1e-3);
    uf_error err = {0};
    geo_record *it = geo_record_read_mat(uf_harness_output(&h, "iterations"), &err);
    geo_record *ms = geo_record_read_mat(uf_harness_output(&h, "measures"), &err);
    const geo_field *v = it ? geo_record_get(it, "v") : NULL, *f = it ? geo_record_get(it, "f") : NULL;
    CHECK(v && v->rank == 3 && v->dims[0] == GM * GN && v->dims[1] == 3 && v->dims[2] == 4);
    CHECK(f && f->cls == GEO_CLASS_INT64 && f->dims[0] == 2 * (GM - 1) * (GN - 1));
    CHECK(ms && r_ok(ms));
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_read_ply(uf_harness_output(&h, "mesh"), &m, &err), &err);
    int moved = 0;
    for (int i = 0; i < m.nv; i++) {
        const int u = i / GN, c = i % GN;
        if (!(u && c && u < GM - 1 && c < GN - 1)) moved += m.V[3 * i + 1] != u || m.V[3 * i + 2] != c;
    }
    CHECK_INT(moved, 0);
    CHECK(m.rgba && m.rgba[4 * (5 * GN + 7)] == 20 && m.rgba[4 * (5 * GN + 7) + 1] == 28);
    geo_mesh_free(&m);
    geo_record_free(it), geo_record_free(ms);
    uf_harness_free(&h);
    const char *in2[] = {"mesh", g_tet, NULL};
    uf_harness_run(&h, "conformalized_mean_curvature_flow_topography", "{}", in2);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "the mesh has no boundary loop of 3 or more vertices (found 0)");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(the_sheet_should_flatten_and_keep_its_border);
    return uf_test_done();
}
