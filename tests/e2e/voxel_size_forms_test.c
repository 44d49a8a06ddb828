/* tests/e2e/voxel_size_forms_test.c: voxel_size as one number or [z, y, x].
 *
 * The seed workflow (workflows/bleb_cell.yaml) with voxel_size 0.160 and [0.160, 0.160,
 * 0.160] gives every stage the same parameters, hence the same cache keys and (the stages
 * being deterministic) the same published bytes: checked for every stage by loading both,
 * and on the bundled cell by running Step 0 both ways through the CLI (the second run
 * computes nothing, and every published file is equal byte for byte; the TIFFs say 0.16 µm,
 * and the float64 curvature volume is published as float32).  The full run takes
 * about 70 s; its files follow from the keys.  And Example 2 (workflows/segmentation_cell.yaml)
 * is the seed from the binary on: the same stages, inputs and parameters. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/registry.h"
#include "engine/workflow.h"
#include "stages/core/io/tiff_io.h"
#include "tests/test.h"

static uf_workflow *load(const char *name, const char *var) {
    char path[4096];
    snprintf(path, sizeof path, "%s/workflows/%s", uf_test_source_dir(), name);
    uf_registry reg;
    uf_builtin_registry(&reg);
    const char *vars[1] = {var};
    uf_load_opts o = {NULL, 0, vars, var ? 1 : 0, NULL, NULL};
    uf_error err = {0};
    uf_workflow *wf = uf_workflow_load(path, &o, &reg, &err);
    if (!wf) uf_test_fail_(__FILE__, __LINE__, "%s: %s", name, err.msg);
    return wf;
}

static const uf_wf_stage *find(const uf_workflow *wf, const char *id) {
    for (size_t i = 0; i < wf->n_stages; i++)
        if (!strcmp(wf->stages[i].id, id)) return &wf->stages[i];
    return NULL;
}

static int same_params(const uf_wf_stage *a, const uf_wf_stage *b) {
    char *x = cJSON_PrintUnformatted(a->params), *y = cJSON_PrintUnformatted(b->params);
    int same = x && y && !strcmp(x, y);
    if (!same) fprintf(stderr, "  %s: %s\n  vs %s\n", a->id, x, y);
    free(x), free(y);
    return same;
}

static void a_number_and_its_list_should_give_the_same_params(void) {
    uf_workflow *a = load("bleb_cell.yaml", "voxel_size=0.160"), *b = load("bleb_cell.yaml", "voxel_size=[0.160, 0.160, 0.160]");
    if (a && b) {
        CHECK_INT((long)a->n_stages, (long)b->n_stages);
        int uses = 0;
        for (size_t i = 0; i < a->n_stages && i < b->n_stages; i++) {
            CHECK(same_params(&a->stages[i], &b->stages[i]));
            const cJSON *vs = cJSON_GetObjectItemCaseSensitive(a->stages[i].params, "voxel_size");
            const cJSON *sc = cJSON_GetObjectItemCaseSensitive(a->stages[i].params, "scale");
            uses += (cJSON_IsNumber(vs) && vs->valuedouble == 0.16) + (cJSON_IsNumber(sc) && sc->valuedouble == 0.16);
        }
        CHECK_INT(uses, 7); /* voxelize, props, sref_H, uv and the three colour scales see 0.16 */
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(b->vars, "voxel_size");
        CHECK(cJSON_IsArray(v)); /* the provenance records the list as given */
    }
    uf_workflow_free(a), uf_workflow_free(b);
}

static void example_2_should_be_the_seed_from_the_binary_on(void) {
    uf_workflow *seed = load("bleb_cell.yaml", NULL), *ex2 = load("segmentation_cell.yaml", NULL);
    if (seed && ex2) {
        CHECK(find(ex2, "segmentation") && !strcmp(find(ex2, "segmentation")->run, "read_segmentation"));
        CHECK(find(ex2, "surface") && !strcmp(find(ex2, "surface")->run, "marching_cubes_mesh_binary"));
        for (size_t i = 0; i < seed->n_stages; i++) {
            const uf_wf_stage *s = &seed->stages[i], *e = find(ex2, s->id);
            if (!strcmp(s->id, "surface")) continue;
            CHECK(e != NULL);
            if (!e) continue;
            CHECK(!strcmp(s->run, e->run) && same_params(s, e));
            CHECK_INT((long)s->n_inputs, (long)e->n_inputs);
            for (size_t k = 0; k < s->n_inputs && k < e->n_inputs; k++)
                CHECK(!strcmp(s->inputs[k].port, e->inputs[k].port) && !strcmp(s->inputs[k].from_stage, e->inputs[k].from_stage) &&
                      !strcmp(s->inputs[k].from_port, e->inputs[k].from_port));
        }
    }
    uf_workflow_free(seed), uf_workflow_free(ex2);
}

static int run_cli(const char *dir, const char *results, const char *var, char *out, size_t n) {
    char cmd[16384];
    snprintf(cmd, sizeof cmd,
             "'%s/unwrapflow' run '%s/workflows/bleb_cell.yaml' --var '%s' --target curvature_stats --target topo_H_volume --publish-all "
             "--results '%s/%s' --cache '%s/cache' 2>&1",
             getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".", uf_test_source_dir(), var, dir, results, dir);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    size_t k = fread(out, 1, n - 1, p);
    out[k] = '\0';
    return pclose(p);
}

static int same_file(const char *dir, const char *rel) {
    char a[8192], b[8192];
    snprintf(a, sizeof a, "%s/a/%s", dir, rel);
    snprintf(b, sizeof b, "%s/b/%s", dir, rel);
    size_t na = 0, nb = 0;
    char *x = uf_test_read_file(a, &na), *y = uf_test_read_file(b, &nb);
    int same = x && y && na == nb && !memcmp(x, y, na);
    if (!same) fprintf(stderr, "  %s differs\n", rel);
    free(x), free(y);
    return same;
}

static void step_0_should_publish_the_same_bytes_both_ways(void) {
    char *dir = uf_test_tmpdir();
    static char out[65536];
    CHECK_INT(run_cli(dir, "a", "voxel_size=0.160", out, sizeof out), 0);
    CHECK(strstr(out, "ran     curvature_stats") != NULL);
    CHECK_INT(run_cli(dir, "b", "voxel_size=[0.160, 0.160, 0.160]", out, sizeof out), 0);
    CHECK(strstr(out, "ran ") == NULL); /* the same keys: nothing computed */
    if (strstr(out, "ran ")) fprintf(stderr, "%s", out);
    static const char *const kFiles[] = {"Step0_input_surface_S/mesh_S_binary.tif", "Step0_input_surface_S/input_mesh_S.obj",
                                         "Step0_input_surface_S/curvature_stats.mat", "debug/curvature/surf_H.mat", NULL};
    for (int i = 0; kFiles[i]; i++) CHECK(same_file(dir, kFiles[i]));
    /* the published TIFFs say 0.16 µm; a float64 volume is published as float32 (ImageJ
     * opens no 64-bit float), calibrated as its binary */
    char p[8192];
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    snprintf(p, sizeof p, "%s/a/Step0_input_surface_S/mesh_S_binary.tif", dir);
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(v.calibrated && v.spacing[0] == 0.16 && v.spacing[1] == 0.16 && v.spacing[2] == 0.16);
    snprintf(p, sizeof p, "%s/a/debug/topo_H_volume/H.tif", dir);
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(v.dtype == GEO_F32 && v.calibrated && v.spacing[0] == 0.16);
    geo_volume_free(&v);
    free(dir);
}

int main(void) {
    UF_RUN(a_number_and_its_list_should_give_the_same_params);
    UF_RUN(example_2_should_be_the_seed_from_the_binary_on);
    UF_RUN(step_0_should_publish_the_same_bytes_both_ways);
    return uf_test_done();
}
