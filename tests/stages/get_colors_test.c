/* tests/stages/get_colors_test.c: the get_colors stage run through its context, as the
 * engine's child process runs it: params from the schema's defaults plus overrides, a PLY
 * mesh in, a coloured PLY mesh and a MAT record out. */
#include <cjson/cJSON.h>
#include <stdlib.h>

#include "engine/schema.h"
#include "engine/stagectx.h"
#include "stages/core/plot/colormap.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/stages.h"
#include "tests/test.h"

static const uf_stage kStage = {"get_colors", 1, "colour a mesh", get_colors_inputs,
                                get_colors_outputs, get_colors_run};

/* The schema's defaults (params object; caller frees with cJSON_Delete). */
static cJSON *default_params(void) {
    char path[4096];
    snprintf(path, sizeof path, "%s/schemas/get_colors.json", uf_test_source_dir());
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    uf_error err = {0};
    uf_schema *s = uf_schema_compile("get_colors", text, &err);
    CHECK_OK(s ? 0 : err.code, &err);
    cJSON *p = s ? uf_schema_apply(s, NULL, NULL, uf_test_source_dir(), &err) : NULL;
    CHECK_OK(p ? 0 : err.code, &err);
    uf_schema_free(s);
    return p;
}

static void set_number(cJSON *p, const char *name, double v) {
    cJSON_ReplaceItemInObjectCaseSensitive(p, name, cJSON_CreateNumber(v));
}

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

static int run(cJSON *params, const char *in, const char *out_mesh, const char *out_rec, uf_error *err) {
    uf_stage_ctx sc;
    const char *inputs[1] = {in};
    char *outputs[2] = {(char *)out_mesh, (char *)out_rec};
    int rc = uf_stage_ctx_init(&sc, &kStage, params, inputs, outputs, NULL, -1, err);
    if (!rc) rc = get_colors_run(&sc, err);
    uf_stage_ctx_free(&sc);
    return rc;
}

static void the_seeds_call_should_give_the_spec_colours_on_mesh_and_record(void) {
    char *dir = uf_test_tmpdir(), in[1024], om[1024], orr[1024];
    snprintf(in, sizeof in, "%s/in.ply", dir);
    snprintf(om, sizeof om, "%s/out.ply", dir);
    snprintf(orr, sizeof orr, "%s/colors.mat", dir);
    if (write_mesh(in)) return;
    cJSON *p = default_params();
    if (!p) return;
    CHECK_STR(cJSON_GetObjectItem(p, "colormap")->valuestring, "Spectral_r");
    set_number(p, "scale", 0.16);
    set_number(p, "vmin", -1);
    set_number(p, "vmax", 1);
    uf_error err = {0};
    CHECK_OK(run(p, in, om, orr, &err), &err);
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_read_ply(om, &m, &err), &err);
    const int want[6][3] = {{254, 254, 189}, {94, 79, 162}, {158, 1, 66},
                            {0, 0, 0},       {158, 1, 66},  {254, 254, 190}};
    CHECK(m.rgba != NULL && m.nv == 6);
    for (int i = 0; m.rgba && i < 6; i++) {
        for (int c = 0; c < 3; c++) CHECK_INT(m.rgba[4 * i + c], want[i][c]);
        CHECK_INT(m.rgba[4 * i + 3], 255);
    }
    CHECK(geo_mesh_scalar(&m, "H") != NULL); /* the scalar travels on */
    geo_record *r = geo_record_read_mat(orr, &err);
    CHECK_OK(r ? 0 : err.code, &err);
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
    cJSON_Delete(p);
    free(dir);
}

static void defaults_should_autoscale_and_bg_label_should_blank(void) {
    char *dir = uf_test_tmpdir(), in[1024], om[1024], orr[1024];
    snprintf(in, sizeof in, "%s/in.ply", dir);
    snprintf(om, sizeof om, "%s/out.ply", dir);
    snprintf(orr, sizeof orr, "%s/colors.mat", dir);
    if (write_mesh(in)) return;
    cJSON *p = default_params();
    if (!p) return;
    cJSON_ReplaceItemInObjectCaseSensitive(p, "colormap", cJSON_CreateString("viridis"));
    set_number(p, "bg_label", 0.0);
    uf_error err = {0};
    CHECK_OK(run(p, in, om, orr, &err), &err);
    geo_record *r = geo_record_read_mat(orr, &err);
    const geo_field *f = r ? geo_record_get(r, "colors") : NULL;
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
    cJSON_Delete(p);
    free(dir);
}

static void a_missing_scalar_or_inverted_limits_should_fail_clearly(void) {
    char *dir = uf_test_tmpdir(), in[1024], om[1024], orr[1024];
    snprintf(in, sizeof in, "%s/in.ply", dir);
    snprintf(om, sizeof om, "%s/out.ply", dir);
    snprintf(orr, sizeof orr, "%s/colors.mat", dir);
    if (write_mesh(in)) return;
    cJSON *p = default_params();
    if (!p) return;
    cJSON_ReplaceItemInObjectCaseSensitive(p, "scalar", cJSON_CreateString("K"));
    uf_error err = {0};
    CHECK_INT(run(p, in, om, orr, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'K'") != NULL);
    CHECK(strstr(err.hint, "'H'") != NULL);
    cJSON_ReplaceItemInObjectCaseSensitive(p, "scalar", cJSON_CreateString("H"));
    set_number(p, "vmin", 2);
    set_number(p, "vmax", 1);
    uf_error_clear(&err);
    CHECK_INT(run(p, in, om, orr, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "vmin") != NULL);
    cJSON_Delete(p);
    free(dir);
}

/* The schema's colormap enum lists exactly the names the colormap module knows. */
static void the_schema_enum_should_list_every_supported_colormap(void) {
    char path[4096];
    snprintf(path, sizeof path, "%s/schemas/get_colors.json", uf_test_source_dir());
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL);
    if (!f) return;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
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
    UF_RUN(the_seeds_call_should_give_the_spec_colours_on_mesh_and_record);
    UF_RUN(defaults_should_autoscale_and_bg_label_should_blank);
    UF_RUN(a_missing_scalar_or_inverted_limits_should_fail_clearly);
    UF_RUN(the_schema_enum_should_list_every_supported_colormap);
    return uf_test_done();
}
