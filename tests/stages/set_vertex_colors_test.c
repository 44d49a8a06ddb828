/* tests/stages/set_vertex_colors_test.c: the set_vertex_colors stage on the stage harness —
 * an uncoloured mesh joined to get_colors' colour record gives get_colors' coloured mesh
 * byte for byte (so moving the colours out of the geometry path changes no published byte);
 * an n x 3 record; and the clear errors for a record that does not fit the mesh. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_dir[4096], g_mesh[4200], g_rec[4200];

/* Five vertices, three faces, with a vertex scalar H of varied sign (one NaN). */
static int write_mesh(const char *path) {
    geo_mesh m;
    uf_error err = {0};
    geo_mesh_init(&m);
    int rc = geo_mesh_alloc(&m, 5, 3, &err);
    for (int i = 0; !rc && i < 5; i++) {
        m.V[3 * i] = 0.5 * i;
        m.V[3 * i + 1] = (i * 7) % 3;
        m.V[3 * i + 2] = -1.25 * (i % 2);
    }
    const int32_t F[9] = {0, 1, 2, 1, 3, 2, 2, 3, 4};
    if (!rc) memcpy(m.F, F, sizeof F);
    const double H[5] = {-0.3, 0.02, 0.16, NAN, 0.9};
    if (!rc) rc = geo_mesh_set_scalar(&m, "H", H, &err);
    if (!rc) rc = geo_mesh_write_ply(path, &m, &err);
    CHECK_OK(rc, &err);
    geo_mesh_free(&m);
    return rc;
}

/* A record with one double field `name` of rows × cols, column-major values v. */
static void write_record(const char *path, const char *name, size_t rows, size_t cols, const double *v) {
    geo_record *r = geo_record_new();
    uf_error err = {0};
    const size_t dims[2] = {rows, cols};
    int rc = r ? geo_record_add(r, name, GEO_CLASS_DOUBLE, 2, dims, v, &err) : UF_ENOMEM;
    if (!rc) rc = geo_record_write_mat(path, r, &err);
    CHECK_OK(rc, &err);
    geo_record_free(r);
}

static void get_colors_record_should_give_get_colors_mesh_byte_for_byte(void) {
    uf_harness g, s;
    uf_harness_run(&g, "get_colors", "{\"scale\": 0.16, \"vmin\": -1, \"vmax\": 1}",
                   (const char *const[]){"mesh", g_mesh, NULL});
    CHECK_OK(g.rc, &g.err);
    const char *rec = uf_harness_output(&g, "colors");
    CHECK(rec != NULL);
    uf_harness_run(&s, "set_vertex_colors", NULL, (const char *const[]){"mesh", g_mesh, "colors", rec, NULL});
    CHECK_OK(s.rc, &s.err);
    CHECK(uf_harness_same_bytes(&g, &s, "mesh"));
    geo_mesh m;
    uf_harness_read_mesh(&s, "mesh", &m);
    CHECK(m.rgba != NULL && geo_mesh_scalar(&m, "H") != NULL);
    if (m.rgba) CHECK_INT(m.rgba[4 * 3 + 3], 255); /* the NaN vertex: alpha 255, as get_colors' mesh */
    geo_mesh_free(&m);
    uf_harness_free(&s);
    uf_harness_free(&g);
}

static void an_rgb_record_should_colour_by_truncation(void) {
    /* column-major 5 x 3: r, then g, then b */
    const double c[15] = {0, 1, 0.5, 0.999, 0.2, 1, 0, 0.25, 0.004, 0.6, 0.1, 0.1, 1, 0, 0.3};
    char p[4300];
    snprintf(p, sizeof p, "%s/rgb.mat", g_dir);
    write_record(p, "rgb", 5, 3, c);
    uf_harness h;
    uf_harness_run(&h, "set_vertex_colors", "{\"field\": \"rgb\"}",
                   (const char *const[]){"mesh", g_mesh, "colors", p, NULL});
    CHECK_OK(h.rc, &h.err);
    geo_mesh m, in;
    uf_harness_read_mesh(&h, "mesh", &m);
    geo_mesh_init(&in);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(g_mesh, &in, &err), &err);
    CHECK(m.rgba != NULL && m.nv == 5 && m.nf == in.nf);
    for (int i = 0; m.rgba && i < 5; i++) {
        for (int ch = 0; ch < 3; ch++) CHECK_INT(m.rgba[4 * i + ch], (int)(255.0 * c[ch * 5 + i]));
        CHECK_INT(m.rgba[4 * i + 3], 255);
    }
    CHECK(m.rgba && m.rgba[4 * 0 + 2] == 25 && m.rgba[4 * 3 + 0] == 254); /* 25.5 → 25, 254.745 → 254 */
    for (int i = 0; i < 15 && m.nv == 5; i++) CHECK(m.V[i] == in.V[i]);
    for (int i = 0; i < 9 && m.nf == 3; i++) CHECK_INT(m.F[i], in.F[i]);
    geo_mesh_free(&in);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void a_record_that_does_not_fit_should_fail_clearly(void) {
    double c[24] = {0};
    char p[4300];
    uf_harness h;
    snprintf(p, sizeof p, "%s/short.mat", g_dir); /* 6 rows for 5 vertices */
    write_record(p, "colors", 6, 4, c);
    uf_harness_run(&h, "set_vertex_colors", NULL, (const char *const[]){"mesh", g_mesh, "colors", p, NULL});
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "6 rows") && strstr(h.err.msg, "5 vertices"));
    uf_harness_free(&h);
    c[7] = 1.5; /* vertex 2's red */
    snprintf(p, sizeof p, "%s/range.mat", g_dir);
    write_record(p, "colors", 5, 4, c);
    uf_harness_run(&h, "set_vertex_colors", NULL, (const char *const[]){"mesh", g_mesh, "colors", p, NULL});
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "vertex 2") && strstr(h.err.msg, "outside [0, 1]"));
    uf_harness_free(&h);
    uf_harness_run(&h, "set_vertex_colors", "{\"field\": \"surf_H_colors\"}",
                   (const char *const[]){"mesh", g_mesh, "colors", p, NULL});
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "'surf_H_colors'") && strstr(h.err.hint, "'colors'"));
    uf_harness_free(&h);
    snprintf(p, sizeof p, "%s/two.mat", g_dir); /* 5 x 2: not colours */
    write_record(p, "colors", 5, 2, c);
    uf_harness_run(&h, "set_vertex_colors", NULL, (const char *const[]){"mesh", g_mesh, "colors", p, NULL});
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "n x 3 or n x 4") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_dir, sizeof g_dir, "%s", dir);
    free(dir);
    snprintf(g_mesh, sizeof g_mesh, "%s/in.ply", g_dir);
    snprintf(g_rec, sizeof g_rec, "%s/colors.mat", g_dir);
    if (write_mesh(g_mesh)) return uf_test_done();
    UF_RUN(get_colors_record_should_give_get_colors_mesh_byte_for_byte);
    UF_RUN(an_rgb_record_should_colour_by_truncation);
    UF_RUN(a_record_that_does_not_fit_should_fail_clearly);
    return uf_test_done();
}
