/* tests/engine/workflow_test.c: loading workflow files — vars, extends, overrides, paths,
 * defaults, and the exact text and place of every file-level error. */
#include "engine/workflow.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

static const cJSON *param(const uf_workflow *wf, const char *stage, const char *name) {
    long i = uf_workflow_find(wf, stage);
    return i < 0 ? NULL : cJSON_GetObjectItemCaseSensitive(wf->stages[i].params, name);
}

static char *dir_of(const char *path) {
    char *d = strdup(path);
    *strrchr(d, '/') = '\0';
    return d;
}

static char *join(const char *a, const char *b) {
    char *s = malloc(strlen(a) + strlen(b) + 2);
    sprintf(s, "%s/%s", a, b);
    return s;
}

static void load_should_fill_defaults_in_schema_order_and_resolve_files(void) {
    uf_error err;
    char *path;
    uf_workflow *wf = wf_load_text("name: cell\n"
                                   "description: a test\n"
                                   "stages:\n"
                                   "  surface:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: ./sub/../cell.obj}\n"
                                   "  cmcf:\n"
                                   "    run: conformalized_mean_curvature_flow\n"
                                   "    inputs: {mesh: surface.mesh}\n"
                                   "    params: {solver: pardiso, delta: 50, max_iter: 7}\n"
                                   "    timeout: 2.5\n",
                                   NULL, &err, &path);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) {
        free(path);
        return;
    }
    char *dir = dir_of(path), *mesh = join(dir, "cell.obj"), *results = join(dir, "results/cell");
    CHECK_STR(wf->name, "cell");
    CHECK_STR(wf->description, "a test");
    CHECK_STR(wf->path, path);
    CHECK_STR(wf->dir, dir);
    CHECK_STR(wf->results_dir, results);
    CHECK_INT(wf->n_stages, 2);
    CHECK_STR(param(wf, "surface", "meshfile")->valuestring, mesh);
    CHECK(cJSON_IsTrue(param(wf, "surface", "keep_largest_only")));
    CHECK_INT(wf->stages[0].n_file_params, 1);
    CHECK_STR(wf->stages[0].file_params[0], "meshfile");
    char *text = cJSON_PrintUnformatted(wf->stages[1].params);
    CHECK_STR(text, "{\"max_iter\":7,\"delta\":50,\"conformalize\":true,\"solver\":\"pardiso\","
                    "\"sigma\":null,\"shape\":[1,2,3]}");
    free(text);
    CHECK_NEAR(wf->stages[1].timeout, 2.5, 0);
    CHECK_STR(wf->stages[1].run, "conformalized_mean_curvature_flow");
    CHECK_INT(wf->stages[1].n_inputs, 1);
    CHECK_INT(wf->stages[1].inputs[0].from_index, 0);
    CHECK_STR(wf->stages[1].inputs[0].from_port, "mesh");
    CHECK_INT(wf->stages[1].loc.line, 7);
    CHECK_INT(wf->stages[1].loc.col, 3);
    CHECK_INT(uf_workflow_find(wf, "cmcf"), 1);
    CHECK_INT(uf_workflow_find(wf, "nope"), -1);
    uf_workflow_free(wf);
    free(dir), free(mesh), free(results), free(path);
}

static void vars_should_nest_keep_types_and_reach_paths(void) {
    uf_error err;
    char *path;
    uf_workflow *wf = wf_load_text("vars:\n"
                                   "  stem: cell\n"
                                   "  meshfile: ${stem}.obj\n"
                                   "  pad: 7\n"
                                   "  out: out/${stem}\n"
                                   "results: ${out}\n"
                                   "name: run-${stem}\n"
                                   "stages:\n"
                                   "  surface:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: \"${meshfile}\"}\n"
                                   "  vox:\n"
                                   "    run: voxelize_image_mesh_pts\n"
                                   "    inputs: {mesh: surface.mesh}\n"
                                   "    params: {pad: \"${pad}\"}\n"
                                   "    publish: {binary: \"$${x}/${stem}.tif\"}\n",
                                   NULL, &err, &path);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) {
        free(path);
        return;
    }
    char *dir = dir_of(path), *mesh = join(dir, "cell.obj"), *results = join(dir, "out/cell");
    CHECK_STR(param(wf, "surface", "meshfile")->valuestring, mesh);
    CHECK_INT(param(wf, "vox", "pad")->valuedouble, 7);
    CHECK_STR(wf->results_dir, results);
    CHECK_STR(wf->name, "run-cell");
    CHECK_STR(wf->stages[1].publish[0].path, "${x}/cell.tif");
    char *vars = cJSON_PrintUnformatted(wf->vars);
    CHECK_STR(vars, "{\"stem\":\"cell\",\"meshfile\":\"cell.obj\",\"pad\":7,\"out\":\"out/cell\"}");
    free(vars);
    uf_workflow_free(wf);
    free(dir), free(mesh), free(results), free(path);
}

static void var_modifiers_should_give_the_file_name_and_stem(void) {
    uf_error err;
    char *path;
    uf_workflow *wf = wf_load_text("vars:\n"
                                   "  meshfile: ../data/bleb.cell.obj\n"
                                   "  name: \"${meshfile:stem}\"\n"
                                   "results: out/${meshfile:stem}\n"
                                   "stages:\n"
                                   "  surface:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: \"${meshfile}\"}\n"
                                   "    publish: {mesh: \"${name}/${meshfile:basename}.ply\"}\n",
                                   NULL, &err, &path);
    CHECK(wf == NULL); /* ../data/bleb.cell.obj does not exist: the input file is checked */
    CHECK(strstr(err.msg, "bleb.cell.obj") != NULL);
    free(path);
    wf = wf_load_text("vars:\n"
                      "  meshfile: 12.5\n"
                      "  n: ${meshfile:stem}\n"
                      "results: r/${meshfile:basename}\n"
                      "stages: {}\n",
                      NULL, &err, &path);
    CHECK_OK(wf ? 0 : -1, &err);
    if (wf) {
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(wf->vars, "n");
        CHECK(cJSON_IsString(n) && strcmp(n->valuestring, "12") == 0); /* a string, not the number 12 */
        CHECK(strstr(wf->results_dir, "/r/12.5") != NULL);
        uf_workflow_free(wf);
    }
    free(path);
    wf = wf_load_text("vars:\n  m: a.obj\nresults: ${m:ext}\nstages: {}\n", NULL, &err, &path);
    CHECK(wf == NULL);
    CHECK(strstr(err.msg, "unknown var modifier ':ext'") != NULL);
    free(path);
}

static void publish_should_take_a_list_of_paths(void) {
    uf_error err;
    char *path;
    uf_workflow *wf = wf_load_text("stages:\n"
                                   "  surface:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n"
                                   "    publish: {mesh: [out/a.obj, out/a.ply]}\n",
                                   NULL, &err, &path);
    CHECK_OK(wf ? 0 : -1, &err);
    if (wf) {
        CHECK_INT(wf->stages[0].n_publish, 2);
        CHECK_STR(wf->stages[0].publish[0].path, "out/a.obj");
        CHECK_STR(wf->stages[0].publish[1].path, "out/a.ply");
        CHECK_STR(wf->stages[0].publish[1].port, "mesh");
        uf_workflow_free(wf);
    }
    free(path);
    wf = wf_load_text("stages:\n  surface:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
                      "    publish: {mesh: [a.obj, a.tif]}\n", NULL, &err, &path);
    CHECK(wf == NULL);
    CHECK(strstr(err.msg, "expected a path ending in") != NULL);
    free(path);
}

static const char kTwoStages[] = "vars:\n"
                                 "  meshfile: cell.obj\n"
                                 "stages:\n"
                                 "  surface:\n"
                                 "    run: read_mesh\n"
                                 "    params: {meshfile: \"${meshfile}\"}\n"
                                 "  cmcf:\n"
                                 "    run: conformalized_mean_curvature_flow\n"
                                 "    inputs: {mesh: surface.mesh}\n"
                                 "    params: {max_iter: 3}\n";

static void overrides_should_replace_params_and_vars_and_be_recorded(void) {
    const char *sets[] = {"cmcf.delta=5e-4", "cmcf.max_iter=12", "cmcf.conformalize=false",
                          "cmcf.solver=pardiso", "cmcf.shape=[4, 5]", "cmcf.max_iter=13"};
    const char *vars[] = {"meshfile=sub/other.obj", "extra=${meshfile}!"};
    uf_load_opts o = {sets, 6, vars, 2, NULL, NULL};
    uf_error err;
    char *dir = wf_tmpdir();
    free(wf_write(dir, "sub/other.obj", "v 0 0 0\n"));
    char *p = wf_write(dir, "wf.yaml", kTwoStages);
    uf_registry reg;
    wf_test_registry(&reg);
    uf_error_clear(&err);
    uf_workflow *wf = uf_workflow_load(p, &o, &reg, &err);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) {
        free(p), free(dir);
        return;
    }
    char *text = cJSON_PrintUnformatted(wf->stages[1].params);
    CHECK_STR(text, "{\"max_iter\":13,\"delta\":0.0005,\"conformalize\":false,\"solver\":\"pardiso\","
                    "\"sigma\":null,\"shape\":[4,5]}");
    free(text);
    char *other = join(dir, "sub/other.obj");
    CHECK_STR(param(wf, "surface", "meshfile")->valuestring, other);
    CHECK_STR(cJSON_GetObjectItem(wf->vars, "extra")->valuestring, "sub/other.obj!");
    CHECK_INT(wf->n_overrides, 8);
    CHECK_STR(wf->overrides[0], "--set cmcf.delta=5e-4");
    CHECK_STR(wf->overrides[6], "--var meshfile=sub/other.obj");
    uf_workflow_free(wf);
    free(other), free(p), free(dir);
}

static void override_errors_should_name_the_override(void) {
    const char *s1[] = {"cmcf.max_iter=1e-4"};
    uf_load_opts o1 = {s1, 1, NULL, 0, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o1, "in override '--set cmcf.max_iter=1e-4': expected an integer for 'max_iter', got '1e-4'\n");
    const char *s2[] = {"cmfc.delta=1"};
    uf_load_opts o2 = {s2, 1, NULL, 0, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o2, "in override '--set cmfc.delta=1': unknown stage 'cmfc'\n"
                                     "  note: did you mean 'cmcf'?\n");
    const char *s3[] = {"cmcf.dleta=1"};
    uf_load_opts o3 = {s3, 1, NULL, 0, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o3, "in override '--set cmcf.dleta=1': 'conformalized_mean_curvature_flow' has no parameter 'dleta'\n"
                                     "  note: did you mean 'delta'?\n");
    const char *s4[] = {"cmcf=1"};
    uf_load_opts o4 = {s4, 1, NULL, 0, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o4, "in override '--set cmcf=1': expected STAGE.PARAM=VALUE\n");
    const char *v5[] = {"meshfile"};
    uf_load_opts o5 = {NULL, 0, v5, 1, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o5, "in override '--var meshfile': expected NAME=VALUE with NAME of letters, digits and '_'\n");
    const char *v6[] = {"meshfile=nothere.obj"};
    uf_load_opts o6 = {NULL, 0, v6, 1, NULL, NULL};
    {
        uf_error err;
        char *path;
        uf_workflow *wf = wf_load_text(kTwoStages, &o6, &err, &path);
        CHECK(wf == NULL);
        char *dir = dir_of(path), buf[1024], want[1024];
        snprintf(want, sizeof want, "%s:6:24: file '%s/nothere.obj' for 'meshfile' not found\n"
                                    "      params: {meshfile: \"${meshfile}\"}\n"
                                    "                         ^\n", path, dir);
        CHECK_STR(uf_error_format(&err, buf, sizeof buf), want);
        free(dir), free(path);
    }
    const char *s7[] = {"cmcf.solver=[a"};
    uf_load_opts o7 = {s7, 1, NULL, 0, NULL, NULL};
    WF_EXPECT_ERROR(kTwoStages, &o7, "in override '--set cmcf.solver=[a': invalid yaml: did not find expected ',' or ']' (while parsing a flow sequence at line 1)\n");
}

static void vars_errors_should_point_into_the_string(void) {
    WF_EXPECT_ERROR("vars:\n"
                    "  meshfile: cell.obj\n"
                    "stages:\n"
                    "  surface:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: \"a/${mehsfile}\"}\n", NULL,
                    "{F}:6:27: unknown var 'mehsfile'\n"
                    "      params: {meshfile: \"a/${mehsfile}\"}\n"
                    "                            ^\n"
                    "  note: did you mean 'meshfile'?\n");
    WF_EXPECT_ERROR("vars:\n"
                    "  a: x${b}\n"
                    "  b: ${c}\n"
                    "  c: ${a}\n"
                    "stages: {}\n", NULL,
                    "{F}:2:3: var cycle: a -> b -> c -> a\n"
                    "    a: x${b}\n"
                    "    ^\n");
    WF_EXPECT_ERROR("vars:\n"
                    "  a: ok\n"
                    "results: out/${a\n"
                    "stages: {}\n", NULL,
                    "{F}:3:14: unterminated '${' in 'out/${a'\n"
                    "  results: out/${a\n"
                    "               ^\n");
    WF_EXPECT_ERROR("vars:\n"
                    "  a: [1, 2]\n"
                    "stages: {}\n", NULL,
                    "{F}:2:6: expected a scalar for var 'a', got a sequence\n"
                    "    a: [1, 2]\n"
                    "       ^\n");
}

static void aliases_should_share_values_but_not_overrides(void) {
    const char *sets[] = {"b.max_iter=9"};
    uf_load_opts o = {sets, 1, NULL, 0, NULL, NULL};
    uf_error err;
    uf_workflow *wf = wf_load_text("stages:\n"
                                   "  s:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n"
                                   "  a:\n"
                                   "    run: conformalized_mean_curvature_flow\n"
                                   "    inputs: {mesh: s.mesh}\n"
                                   "    params: &common {max_iter: 4, delta: !!float 1}\n"
                                   "  b:\n"
                                   "    run: conformalized_mean_curvature_flow\n"
                                   "    inputs: {mesh: s.mesh}\n"
                                   "    params: *common\n",
                                   &o, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) return;
    CHECK_INT(param(wf, "a", "max_iter")->valuedouble, 4);
    CHECK_INT(param(wf, "b", "max_iter")->valuedouble, 9);
    CHECK_NEAR(param(wf, "b", "delta")->valuedouble, 1, 0);
    uf_workflow_free(wf);
}

static void yaml_structure_errors_should_be_located(void) {
    WF_EXPECT_ERROR("stages:\n"
                    "  ? [a, b]\n"
                    "  : 1\n", NULL,
                    "{F}:2:5: expected a scalar key, got a sequence\n"
                    "    ? [a, b]\n"
                    "      ^\n");
    WF_EXPECT_ERROR("name: !!binary aGk=\n"
                    "stages: {}\n", NULL,
                    "{F}:1:7: unsupported tag 'tag:yaml.org,2002:binary'\n"
                    "  name: !!binary aGk=\n"
                    "        ^\n");
    WF_EXPECT_ERROR("stages: {}\n"
                    "---\n"
                    "stages: {}\n", NULL,
                    "{F}:2:1: expected a single yaml document\n"
                    "  ---\n"
                    "  ^\n");
    WF_EXPECT_ERROR("name: *nope\n"
                    "stages: {}\n", NULL,
                    "{F}:1:7: unknown anchor 'nope'\n"
                    "  name: *nope\n"
                    "        ^\n");
    WF_EXPECT_ERROR("name: {a: 1}\n"
                    "stages: {}\n", NULL,
                    "{F}:1:7: expected a string for 'name', got a mapping\n"
                    "  name: {a: 1}\n"
                    "        ^\n");
    WF_EXPECT_ERROR("extends: [a.yaml]\n"
                    "stages: {}\n", NULL,
                    "{F}:1:10: expected a file path for 'extends', got a sequence\n"
                    "  extends: [a.yaml]\n"
                    "           ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "    timeout: soon\n", NULL,
                    "{F}:5:14: expected a number of seconds for 'timeout', got 'soon'\n"
                    "      timeout: soon\n"
                    "               ^\n");
    WF_EXPECT_ERROR("vars: {x: 1}\n"
                    "name: a${}b\n"
                    "stages: {}\n", NULL,
                    "{F}:2:8: empty var name in 'a${}b'\n"
                    "  name: a${}b\n"
                    "         ^\n");
    WF_EXPECT_ERROR("name: ok\n"
                    "description: caf\xff\n"
                    "stages: {}\n", NULL,
                    "{F}:2:17: invalid yaml: invalid leading UTF-8 octet\n"
                    "  description: caf\xff\n"
                    "                  ^\n");
    char deep[1024], want[2048];
    int k = snprintf(deep, sizeof deep, "name: ");
    for (int i = 0; i < 300; i++) deep[k++] = '[';
    deep[k++] = '\n', deep[k] = '\0';
    snprintf(want, sizeof want, "{F}:1:262: yaml nested more than 256 levels deep\n  %.*s\n  %*s^\n", k - 1, deep, 261, ""); /* the mapping is level 1 */
    WF_EXPECT_ERROR(deep, NULL, want);
    WF_EXPECT_ERROR("stages:\n"
                    "  s: 12\n", NULL,
                    "{F}:2:6: expected a mapping for stage 's', got an integer\n"
                    "    s: 12\n"
                    "       ^\n");
}

static void extends_should_deep_merge_chains_and_record_every_hash(void) {
    char *dir = wf_tmpdir();
    free(wf_write(dir, "data/cell.obj", "v 0 0 0\n"));
    free(wf_write(dir, "shared/base.yaml",
                  "name: base\n"
                  "description: shared\n"
                  "vars: {mesh: data/cell.obj, iters: 5}\n"
                  "stages:\n"
                  "  surface:\n"
                  "    run: read_mesh\n"
                  "    params: {meshfile: \"${mesh}\", keep_largest_only: false}\n"
                  "  cmcf:\n"
                  "    run: conformalized_mean_curvature_flow\n"
                  "    inputs: {mesh: surface.mesh}\n"
                  "    params: {max_iter: \"${iters}\", solver: pardiso}\n"));
    free(wf_write(dir, "shared/mid.yaml",
                  "extends: base.yaml\n"
                  "vars: {iters: 9}\n"
                  "stages:\n"
                  "  cmcf:\n"
                  "    params: {delta: 0.5}\n"));
    char *top = wf_write(dir, "cell1.yaml",
                         "extends: shared/mid.yaml\n"
                         "name: cell1\n"
                         "stages:\n"
                         "  cmcf:\n"
                         "    params: {solver: cholmod}\n"
                         "  props:\n"
                         "    run: measure_props_trimesh\n"
                         "    inputs: {mesh: cmcf.mesh}\n");
    uf_registry reg;
    wf_test_registry(&reg);
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = uf_workflow_load(top, NULL, &reg, &err);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) {
        free(top), free(dir);
        return;
    }
    CHECK_STR(wf->name, "cell1");
    CHECK_STR(wf->description, "shared");
    CHECK_INT(wf->n_stages, 3);
    CHECK_STR(wf->stages[2].id, "props");
    char *text = cJSON_PrintUnformatted(wf->stages[1].params);
    CHECK_STR(text, "{\"max_iter\":9,\"delta\":0.5,\"conformalize\":true,\"solver\":\"cholmod\","
                    "\"sigma\":null,\"shape\":[1,2,3]}");
    free(text);
    CHECK(cJSON_IsFalse(param(wf, "surface", "keep_largest_only")));
    char *mesh = join(dir, "data/cell.obj"); /* relative to the top file's folder */
    CHECK_STR(param(wf, "surface", "meshfile")->valuestring, mesh);
    CHECK_INT(wf->n_files, 3);
    const char *names[] = {"cell1.yaml", "shared/mid.yaml", "shared/base.yaml"};
    for (size_t i = 0; i < 3 && i < wf->n_files; i++) {
        char *want = join(dir, names[i]), cmd[4200], hex[65] = "", mine[65];
        CHECK_STR(wf->files[i].path, want);
        CHECK_STR(wf->files[i].shown, i == 0 ? top : want);
        snprintf(cmd, sizeof cmd, "sha256sum '%s'", want);
        FILE *pipe = popen(cmd, "r");
        if (!pipe || fscanf(pipe, "%64s", hex) != 1) uf_test_skip("sha256sum not available");
        if (pipe) pclose(pipe);
        for (int k = 0; k < 32; k++) sprintf(mine + 2 * k, "%02x", wf->files[i].sha256[k]);
        if (hex[0]) CHECK_STR(mine, hex);
        free(want);
    }
    CHECK_INT(wf->stages[1].loc.line, 8); /* the stage's key where it is first defined */
    CHECK_STR(wf->stages[1].loc.file, wf->files[2].shown);
    uf_workflow_free(wf);
    /* given relative to the current folder, messages show paths relative to it too */
    char cwd[4096];
    if (getcwd(cwd, sizeof cwd) && chdir(dir) == 0) {
        uf_error_clear(&err);
        wf = uf_workflow_load("cell1.yaml", NULL, &reg, &err);
        CHECK_OK(wf ? 0 : -1, &err);
        if (wf && wf->n_files == 3) {
            CHECK_STR(wf->files[0].shown, "cell1.yaml");
            CHECK_STR(wf->files[1].shown, "shared/mid.yaml");
            CHECK_STR(wf->files[2].shown, "shared/base.yaml");
            CHECK(wf->files[2].path[0] == '/');
        }
        uf_workflow_free(wf);
        CHECK(chdir(cwd) == 0);
    }
    free(mesh), free(top), free(dir);
}

static void extends_cycles_and_missing_bases_should_fail(void) {
    char *dir = wf_tmpdir();
    char *a = wf_write(dir, "a.yaml", "extends: b.yaml\nstages: {}\n");
    char *b = wf_write(dir, "b.yaml", "stages: {}\nextends: ./a.yaml\n");
    char *c = wf_write(dir, "c.yaml", "extends: none.yaml\nstages: {}\n");
    uf_registry reg;
    wf_test_registry(&reg);
    uf_error err;
    char buf[2048], want[2048];
    uf_error_clear(&err);
    CHECK(uf_workflow_load(a, NULL, &reg, &err) == NULL);
    snprintf(want, sizeof want, "%s:2:10: extends cycle: %s -> %s -> %s\n"
                                "  extends: ./a.yaml\n"
                                "           ^\n", b, a, b, a);
    CHECK_STR(uf_error_format(&err, buf, sizeof buf), want);
    uf_error_clear(&err);
    CHECK(uf_workflow_load(c, NULL, &reg, &err) == NULL);
    snprintf(want, sizeof want, "%s:1:10: cannot read '%s/none.yaml': No such file or directory\n"
                                "  extends: none.yaml\n"
                                "           ^\n", c, dir);
    CHECK_STR(uf_error_format(&err, buf, sizeof buf), want);
    uf_error_clear(&err);
    CHECK(uf_workflow_load("/nonexistent/wf.yaml", NULL, &reg, &err) == NULL);
    CHECK_STR(uf_error_format(&err, buf, sizeof buf),
              "cannot read workflow '/nonexistent/wf.yaml': No such file or directory\n");
    free(a), free(b), free(c), free(dir);
}

static void file_errors_should_quote_the_line_with_a_caret(void) {
    WF_EXPECT_ERROR("name: x\n"
                    "stages:\n"
                    "  a:\n"
                    "    run: read_mesh\n"
                    "  a:\n"
                    "    run: read_mesh\n", NULL,
                    "{F}:5:3: duplicate key 'a'\n"
                    "    a:\n"
                    "    ^\n");
    WF_EXPECT_ERROR("name: x\n"
                    "stages:\n"
                    "  a: [1\n"
                    "  b: 2\n", NULL,
                    "{F}:4:4: invalid yaml: did not find expected ',' or ']' (while parsing a flow sequence at line 3)\n"
                    "    b: 2\n"
                    "     ^\n");
    WF_EXPECT_ERROR("name: x\n"
                    "stagse: {}\n", NULL,
                    "{F}:2:1: unknown top-level key 'stagse'\n"
                    "  stagse: {}\n"
                    "  ^\n"
                    "  note: did you mean 'stages'?\n");
    WF_EXPECT_ERROR("colour: x\n", NULL,
                    "{F}:1:1: unknown top-level key 'colour'\n"
                    "  colour: x\n"
                    "  ^\n"
                    "  note: expected one of 'name', 'description', 'vars', 'results', 'extends', 'stages', 'metadata', 'resources'\n");
    WF_EXPECT_ERROR("name: x\n", NULL,
                    "{F}:1:1: missing 'stages': a workflow needs at least one stage\n"
                    "  name: x\n"
                    "  ^\n");
    WF_EXPECT_ERROR("- a\n- b\n", NULL,
                    "{F}:1:1: expected a mapping of workflow keys, got a sequence\n"
                    "  - a\n"
                    "  ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mseh\n", NULL,
                    "{F}:3:10: unknown stage type 'read_mseh'\n"
                    "      run: read_mseh\n"
                    "           ^\n"
                    "  note: did you mean 'read_mesh'?\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    parms: {}\n", NULL,
                    "{F}:4:5: unknown key 'parms' in stage 's'\n"
                    "      parms: {}\n"
                    "      ^\n"
                    "  note: did you mean 'params'?\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    params: {}\n", NULL,
                    "{F}:2:3: stage 's' has no 'run' (the stage type)\n"
                    "    s:\n"
                    "    ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  a.b:\n"
                    "    run: read_mesh\n", NULL,
                    "{F}:2:3: invalid stage id 'a.b': expected letters, digits, '_' and '-'\n"
                    "    a.b:\n"
                    "    ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "    timeout: -1\n", NULL,
                    "{F}:5:14: 'timeout' must be at least 0, got '-1'\n"
                    "      timeout: -1\n"
                    "               ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: [meshfile]\n", NULL,
                    "{F}:4:13: expected a mapping for 'params', got a sequence\n"
                    "      params: [meshfile]\n"
                    "              ^\n");
}

static void input_files_should_exist_and_be_regular(void) {
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params:\n"
                    "      meshfile: .\n", NULL,
                    "{F}:5:17: '{D}' for 'meshfile' is not a regular file\n"
                    "        meshfile: .\n"
                    "                  ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n", NULL,
                    "{F}:2:3: missing required parameter 'meshfile' of 'read_mesh'\n"
                    "    s:\n"
                    "    ^\n");
}

static void publish_paths_should_stay_inside_results_with_a_known_extension(void) {
    static const char head[] = "stages:\n"
                               "  s:\n"
                               "    run: read_mesh\n"
                               "    params: {meshfile: cell.obj}\n";
    char yaml[1024];
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: a/../../x.obj}\n", head);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:5:21: publish path 'a/../../x.obj' for 'mesh' leaves the results folder\n"
                                "      publish: {mesh: a/../../x.obj}\n"
                                "                      ^\n");
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: /tmp/x.obj}\n", head);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:5:21: publish path '/tmp/x.obj' for 'mesh' must be relative to the results folder\n"
                                "      publish: {mesh: /tmp/x.obj}\n"
                                "                      ^\n");
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: x.stl}\n", head);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:5:21: expected a path ending in '.ply', '.obj' or '.off' for output 'mesh' (a mesh), got 'x.stl'\n"
                                "      publish: {mesh: x.stl}\n"
                                "                      ^\n");
    snprintf(yaml, sizeof yaml, "%s    publish: {msh: x.obj}\n", head);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:5:15: 'read_mesh' has no output 'msh'\n"
                                "      publish: {msh: x.obj}\n"
                                "                ^\n"
                                "  note: did you mean 'mesh'?\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "    publish: {mesh: out/s.obj}\n"
                    "  t:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "    publish: {mesh: out/./s.obj}\n", NULL,
                    "{F}:9:21: publish path 'out/s.obj' is already used by stage 's'\n"
                    "      publish: {mesh: out/./s.obj}\n"
                    "                      ^\n");
    uf_error err;
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: ./a//b/../c.obj}\n", head);
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (wf) CHECK_STR(wf->stages[0].publish[0].path, "a/c.obj");
    uf_workflow_free(wf);
}

static void results_option_should_win_over_the_file(void) {
    uf_load_opts o = {NULL, 0, NULL, 0, "elsewhere/r", NULL};
    uf_error err;
    uf_workflow *wf = wf_load_text("results: mine\nstages: {}\n", &o, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    char cwd[4096];
    if (wf && getcwd(cwd, sizeof cwd)) {
        char *want = join(cwd, "elsewhere/r");
        CHECK_STR(wf->results_dir, want);
        free(want);
    }
    uf_workflow_free(wf);
}

/* A chain of n stages, each a cMCF of the previous one. */
static char *chain_yaml(size_t n) {
    size_t cap = 200 + n * 140, len = 0;
    char *s = malloc(cap);
    len += (size_t)snprintf(s + len, cap - len, "stages:\n  s0:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n");
    for (size_t i = 1; i < n; i++)
        len += (size_t)snprintf(s + len, cap - len,
                                "  s%zu:\n    run: conformalized_mean_curvature_flow\n    inputs: {mesh: s%zu.mesh}\n"
                                "    params: {max_iter: %zu, delta: 1.0e-4}\n", i, i - 1, i % 900 + 1);
    return s;
}

/* Best of 3 wall times of uf_workflow_load alone (the file is written beforehand). */
static double load_seconds(size_t n) {
    char *yaml = chain_yaml(n), *dir = wf_tmpdir();
    free(wf_write(dir, "cell.obj", "v 0 0 0\n"));
    char *path = wf_write(dir, "wf.yaml", yaml);
    uf_registry reg;
    wf_test_registry(&reg);
    double best = 1e9;
    for (int rep = 0; rep < 3; rep++) {
        uf_error err;
        uf_error_clear(&err);
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        uf_workflow *wf = uf_workflow_load(path, NULL, &reg, &err);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        CHECK(wf && wf->n_stages == n);
        uf_workflow_free(wf);
        double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        if (dt < best) best = dt;
    }
    free(yaml), free(dir), free(path);
    return best;
}

static void loading_should_scale_linearly_with_the_number_of_stages(void) {
    double t1 = load_seconds(1000), t5 = load_seconds(5000);
    fprintf(stderr, "  load: 1000 stages %.2f ms, 5000 stages %.2f ms\n", 1e3 * t1, 1e3 * t5);
#if defined(__SANITIZE_ADDRESS__)
    uf_test_skip("timings under sanitizers are not checked");
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    uf_test_skip("timings under sanitizers are not checked");
#else
    CHECK(t5 < 12 * t1); /* linear: 5x; quadratic would be 25x */
#endif
#else
    CHECK(t5 < 12 * t1); /* linear: 5x; quadratic would be 25x */
#endif
}

int main(void) {
    UF_RUN(load_should_fill_defaults_in_schema_order_and_resolve_files);
    UF_RUN(vars_should_nest_keep_types_and_reach_paths);
    UF_RUN(var_modifiers_should_give_the_file_name_and_stem);
    UF_RUN(publish_should_take_a_list_of_paths);
    UF_RUN(overrides_should_replace_params_and_vars_and_be_recorded);
    UF_RUN(override_errors_should_name_the_override);
    UF_RUN(vars_errors_should_point_into_the_string);
    UF_RUN(aliases_should_share_values_but_not_overrides);
    UF_RUN(yaml_structure_errors_should_be_located);
    UF_RUN(extends_should_deep_merge_chains_and_record_every_hash);
    UF_RUN(extends_cycles_and_missing_bases_should_fail);
    UF_RUN(file_errors_should_quote_the_line_with_a_caret);
    UF_RUN(input_files_should_exist_and_be_regular);
    UF_RUN(publish_paths_should_stay_inside_results_with_a_known_extension);
    UF_RUN(results_option_should_win_over_the_file);
    UF_RUN(loading_should_scale_linearly_with_the_number_of_stages);
    wf_cleanup();
    return uf_test_done();
}
