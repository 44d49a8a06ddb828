/* tests/stages/get_colors_test.c: the get_colors stage on the stage harness, as the engine's
 * child process runs it: params from the schema's defaults plus overrides, a PLY mesh in, a
 * coloured PLY mesh and a MAT record out. */
#include <cjson/cJSON.h>
#include <stdlib.h>

#include "stages/core/plot/colormap.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_in[4096]; /* test-only: the input mesh, written by main */

/* Six vertices (two triangles) whose H, divided by the voxel size 0.16, is one of the
 * spec's verification values (§4): 0, -1, +1, NaN, +7, and a value whose t·256 is 127.9999. */
static int write_mesh(const char *path) {
    geo_mesh m;
    uf_error err = {0};
    geo_mesh_init(&m);
    int rc = geo_mesh_alloc(&m, 6, 2, &err);
    for (int i = 0; !rc && i < 6; i++) {
        m.V[3 * i] = i;
        m.V[3 * i + 1] = i % 2;
        m.V[3 * i + 2] = i / 3;
    }
    const int32_t F[6] = {0, 1, 2, 3, 4, 5};
    if (!rc) memcpy(m.F, F, sizeof F);
    const double H[6] = {0.0, -0.16, 0.16, NAN, 7 * 0.16, 0.16 * (2.0 * (127.9999 / 256.0) - 1.0)};
    if (!rc) rc = geo_mesh_set_scalar(&m, "H", H, &err);
    if (!rc) rc = geo_mesh_write_ply(path, &m, &err);
    CHECK_OK(rc, &err);
    geo_mesh_free(&m);
    return rc;
}

static void run(uf_harness *h, const char *params) {
    uf_harness_run(h, "get_colors", params, (const char *const[]){"mesh", g_in, NULL});
}

static void the_seeds_call_should_give_the_spec_colours_on_mesh_and_record(void) {
    uf_harness h;
    run(&h, "{\"scale\": 0.16, \"vmin\": -1, \"vmax\": 1}");
    CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(h.params, "colormap")), "Spectral_r");
    CHECK_OK(h.rc, &h.err);
    geo_mesh m;
    uf_harness_read_mesh(&h, "mesh", &m);
    const int want[6][3] = {{254, 254, 189}, {94, 79, 162}, {158, 1, 66},
                            {0, 0, 0},       {158, 1, 66},  {254, 254, 190}};
    CHECK(m.rgba != NULL && m.nv == 6);
    for (int i = 0; m.rgba && i < 6; i++) {
        for (int c = 0; c < 3; c++) CHECK_INT(m.rgba[4 * i + c], want[i][c]);
        CHECK_INT(m.rgba[4 * i + 3], 255);
    }
    CHECK(geo_mesh_scalar(&m, "H") != NULL); /* the scalar travels on */
    geo_record *r = uf_harness_read_record(&h, "colors");
    const geo_field *f = r ? geo_record_get(r, "colors") : NULL;
    CHECK(f && f->cls == GEO_CLASS_DOUBLE && f->rank == 2 && f->dims[0] == 6 && f->dims[1] == 4);
    if (f && m.rgba) {
        const double *c = f->data; /* column-major: c[i + 6·ch] */
        for (int i = 0; i < 6; i++) {
            for (int ch = 0; ch < 3; ch++)
                CHECK_INT((int)(255.0 * c[i + 6 * ch]), m.rgba[4 * i + ch]);
            CHECK(c[i + 18] == (i == 3 ? 0.0 : 1.0)); /* alpha: NaN is transparent */
        }
        CHECK(c[0] == 0.9999231064975009); /* LUT[128] red, the spec's sample double */
    }
    geo_record_free(r);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void defaults_should_autoscale_and_bg_label_should_blank(void) {
    uf_harness h;
    run(&h, "{\"colormap\": \"viridis\", \"bg_label\": 0.0}");
    CHECK_OK(h.rc, &h.err);
    geo_record *r = uf_harness_read_record(&h, "colors");
    const geo_field *f = r ? geo_record_get(r, "colors") : NULL;
    uf_error err = {0};
    geo_colormap vir;
    geo_colormap_get("viridis", &vir, &err);
    if (f) {
        const double *c = f->data;
        /* limits -0.16 .. 1.12 from the data: the minimum vertex gets entry 0, the maximum 255 */
        for (int ch = 0; ch < 4; ch++) {
            CHECK(c[1 + 6 * ch] == vir.lut[0][ch]);
            CHECK(c[4 + 6 * ch] == vir.lut[255][ch]);
            CHECK(c[0 + 6 * ch] == 0.0); /* H == bg_label 0 */
        }
    }
    geo_record_free(r);
    uf_harness_free(&h);
}

static void a_missing_scalar_or_inverted_limits_should_fail_clearly(void) {
    uf_harness h;
    run(&h, "{\"scalar\": \"K\"}");
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "'K'") != NULL);
    CHECK(strstr(h.err.hint, "'H'") != NULL);
    uf_harness_free(&h);
    run(&h, "{\"scalar\": \"H\", \"vmin\": 2, \"vmax\": 1}");
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "vmin") != NULL);
    uf_harness_free(&h);
}

/* The schema's colormap enum lists exactly the names the colormap module knows. */
static void the_schema_enum_should_list_every_supported_colormap(void) {
    const char *text = uf_harness_schema("get_colors");
    CHECK(text != NULL);
    if (!text) return;
    cJSON *j = cJSON_Parse(text);
    const cJSON *e = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "properties"),
                                                             "colormap"), "enum");
    const char *const *names = geo_colormap_names();
    int count = 0;
    for (; names[count]; count++) {
        int found = 0;
        const cJSON *it;
        cJSON_ArrayForEach(it, e) found |= cJSON_IsString(it) && !strcmp(it->valuestring, names[count]);
        if (!found) uf_test_fail_(__FILE__, __LINE__, "'%s' is not in the schema's enum", names[count]);
    }
    CHECK_INT(cJSON_GetArraySize(e), count);
    cJSON_Delete(j);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_in, sizeof g_in, "%s/in.ply", dir);
    free(dir);
    if (write_mesh(g_in)) return uf_test_done();
    UF_RUN(the_seeds_call_should_give_the_spec_colours_on_mesh_and_record);
    UF_RUN(defaults_should_autoscale_and_bg_label_should_blank);
    UF_RUN(a_missing_scalar_or_inverted_limits_should_fail_clearly);
    UF_RUN(the_schema_enum_should_list_every_supported_colormap);
    return uf_test_done();
}
