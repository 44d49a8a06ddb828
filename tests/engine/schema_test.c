/* tests/engine/schema_test.c: params against schemas — YAML typing, integer/number rules,
 * ranges, enums, nulls, lists, defaults, and malformed schemas. */
#include "engine/schema.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/fs.h"
#include "engine/yaml_doc.h"
#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

/* A cMCF stage whose params block holds `line` (line 9 of the file). */
static void expect_param_error_(int at, const char *line, int col, const char *msg, const char *note) {
    char yaml[1024], want[2048];
    snprintf(yaml, sizeof yaml,
             "stages:\n"
             "  s:\n"
             "    run: read_mesh\n"
             "    params: {meshfile: cell.obj}\n"
             "  c:\n"
             "    run: conformalized_mean_curvature_flow\n"
             "    inputs: {mesh: s.mesh}\n"
             "    params:\n"
             "%s\n", line);
    int n = snprintf(want, sizeof want, "{F}:9:%d: %s\n  %s\n  %*s^\n", col, msg, line, col - 1, "");
    if (note) snprintf(want + n, sizeof want - (size_t)n, "  note: %s\n", note);
    wf_expect_error_(__FILE__, at, yaml, NULL, want);
}
#define EXPECT_PARAM_ERROR(line, col, msg, note) expect_param_error_(__LINE__, line, col, msg, note)

/* The params of stage 'c' after loading `line` into its params block (caller frees). */
static char *params_of(const char *line) {
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "stages:\n  s:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
             "  c:\n    run: conformalized_mean_curvature_flow\n    inputs: {mesh: s.mesh}\n"
             "    params:\n%s\n", line);
    uf_error err;
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
    if (!wf) {
        uf_test_fail_(__FILE__, __LINE__, "load failed: %s", err.msg);
        return strdup("");
    }
    char *s = cJSON_PrintUnformatted(wf->stages[1].params);
    uf_workflow_free(wf);
    return s;
}

static void core_schema_should_type_plain_scalars(void) {
    static const struct { const char *text; uf_scalar_type t; } kCases[] = {
        {"", UF_SNULL},      {"~", UF_SNULL},       {"null", UF_SNULL},   {"NULL", UF_SNULL},
        {"true", UF_SBOOL},  {"False", UF_SBOOL},   {"yes", UF_SSTR},     {"on", UF_SSTR},
        {"12", UF_SINT},     {"-3", UF_SINT},       {"+7", UF_SINT},      {"0x1F", UF_SINT},
        {"0o17", UF_SINT},   {"1e-4", UF_SFLOAT},   {"1.0e-4", UF_SFLOAT}, {"5e-4", UF_SFLOAT},
        {".5", UF_SFLOAT},   {"5.", UF_SFLOAT},     {"-.inf", UF_SFLOAT}, {".NaN", UF_SFLOAT},
        {"1e", UF_SSTR},     {"1_000", UF_SSTR},    {"e5", UF_SSTR},      {"0x", UF_SSTR},
        {"1.2.3", UF_SSTR},  {"pardiso", UF_SSTR},  {".", UF_SSTR},       {"-", UF_SSTR},
    };
    for (size_t i = 0; i < sizeof kCases / sizeof kCases[0]; i++) {
        uf_scalar_type t = uf_scalar_resolve(kCases[i].text, strlen(kCases[i].text));
        if (t != kCases[i].t) uf_test_fail_(__FILE__, __LINE__, "'%s': type %d, expected %d", kCases[i].text, t, kCases[i].t);
    }
    CHECK_NEAR(uf_scalar_number("0x1F"), 31, 0);
    CHECK_NEAR(uf_scalar_number("0o17"), 15, 0);
    CHECK_NEAR(uf_scalar_number("1.0e-4"), 1e-4, 0);
    CHECK(isinf(uf_scalar_number("-.inf")) && uf_scalar_number("-.inf") < 0);
}

static void integers_should_reject_fractions_and_numbers_accept_integers(void) {
    EXPECT_PARAM_ERROR("      max_iter: 1e-4", 17, "expected an integer for 'max_iter', got '1e-4'", NULL);
    EXPECT_PARAM_ERROR("      max_iter: 12.0", 17, "expected an integer for 'max_iter', got '12.0'", NULL);
    EXPECT_PARAM_ERROR("      max_iter: \"12\"", 17, "expected an integer for 'max_iter', got the string '12'", NULL);
    EXPECT_PARAM_ERROR("      delta: abc", 14, "expected a number for 'delta', got 'abc'", NULL);
    EXPECT_PARAM_ERROR("      delta: .inf", 14, "expected a finite number for 'delta', got '.inf'", NULL);
    EXPECT_PARAM_ERROR("      conformalize: yes", 21, "expected a boolean for 'conformalize', got 'yes'", NULL);
    EXPECT_PARAM_ERROR("      solver: 12", 15, "expected a string for 'solver', got '12'",
                       "quote it to pass it as a string: \"12\"");
    EXPECT_PARAM_ERROR("      delta: {a: 1}", 14, "expected a number for 'delta', got a mapping", NULL);
    char *p = params_of("      delta: 50\n      max_iter: 0x10\n      sigma: !!float 2");
    CHECK_STR(p, "{\"max_iter\":16,\"delta\":50,\"conformalize\":true,\"solver\":\"cholmod\",\"sigma\":2,\"shape\":[1,2,3]}");
    free(p);
}

static void ranges_and_enums_should_each_have_their_own_message(void) {
    EXPECT_PARAM_ERROR("      max_iter: 0", 17, "'max_iter' must be at least 1, got '0'", NULL);
    EXPECT_PARAM_ERROR("      max_iter: 1001", 17, "'max_iter' must be at most 1000, got '1001'", NULL);
    EXPECT_PARAM_ERROR("      delta: 0", 14, "'delta' must be greater than 0, got '0'", NULL);
    EXPECT_PARAM_ERROR("      delta: -1.5e-3", 14, "'delta' must be greater than 0, got '-1.5e-3'", NULL);
    EXPECT_PARAM_ERROR("      solver: pardso", 15, "expected one of 'pardiso', 'cholmod' for 'solver', got 'pardso'",
                       "did you mean 'pardiso'?");
    EXPECT_PARAM_ERROR("      solver: !!str 12", 15, "expected one of 'pardiso', 'cholmod' for 'solver', got '12'", NULL);
}

static void nulls_and_lists_should_follow_their_declared_types(void) {
    EXPECT_PARAM_ERROR("      sigma: \"x\"", 14, "expected a number or null for 'sigma', got the string 'x'", NULL);
    EXPECT_PARAM_ERROR("      shape: 3", 14, "expected a list for 'shape', got '3'", NULL);
    EXPECT_PARAM_ERROR("      shape: [1, -2]", 18, "'shape[1]' must be at least 0, got '-2'", NULL);
    EXPECT_PARAM_ERROR("      shape: [1, 2.5]", 18, "expected an integer for 'shape[1]', got '2.5'", NULL);
    EXPECT_PARAM_ERROR("      max_iter: ~", 17, "expected an integer for 'max_iter', got '~'", NULL);
    EXPECT_PARAM_ERROR("      solver:", 14, "expected a string for 'solver', got an empty value", NULL);
    char *p = params_of("      sigma: ~\n      shape: []");
    CHECK_STR(p, "{\"max_iter\":50,\"delta\":0.0001,\"conformalize\":true,\"solver\":\"cholmod\",\"sigma\":null,\"shape\":[]}");
    free(p);
    p = params_of("      shape:\n        - 4\n        - 0");
    CHECK(strstr(p, "\"shape\":[4,0]") != NULL);
    free(p);
}

static void unknown_params_should_suggest_or_list_the_valid_ones(void) {
    EXPECT_PARAM_ERROR("      dleta: 1", 7, "'conformalized_mean_curvature_flow' has no parameter 'dleta'",
                       "did you mean 'delta'?");
    EXPECT_PARAM_ERROR("      zzzzzz: 1", 7, "'conformalized_mean_curvature_flow' has no parameter 'zzzzzz'",
                       "its parameters are 'max_iter', 'delta', 'conformalize', 'solver', 'sigma', 'shape'");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "  m:\n"
                    "    run: measure_props_trimesh\n"
                    "    inputs: {mesh: s.mesh}\n"
                    "    params: {clean: true}\n", NULL,
                    "{F}:8:14: 'measure_props_trimesh' takes no parameters, got 'clean'\n"
                    "      params: {clean: true}\n"
                    "               ^\n");
}

static void schemas_outside_the_subset_should_be_internal_errors(void) {
    static const struct { const char *json, *msg; } kCases[] = {
        {"{\"properties\":{\"a\":{\"type\":\"integer\",\"minimun\":1}}}",
         "schema of 'x' is invalid: unsupported keyword 'minimun' in 'a'"},
        {"{\"properties\":{\"a\":{\"type\":\"float\"}}}", "schema of 'x' is invalid: missing or unknown type of 'a'"},
        {"{\"properties\":{\"a\":{\"type\":\"integer\",\"default\":1.5}}}",
         "schema of 'x' is invalid: the default of 'a' does not match its type"},
        {"{\"properties\":{\"a\":{\"type\":\"integer\"}},\"required\":[\"b\"]}",
         "schema of 'x' is invalid: 'required' names an unknown property"},
        {"{\"properties\":{}, \"additionalProperties\": true}", "schema of 'x' is invalid: additionalProperties must be false"},
        {"{\"properties\":", "schema of 'x' is invalid: not a json object"},
    };
    for (size_t i = 0; i < sizeof kCases / sizeof kCases[0]; i++) {
        uf_error err;
        uf_error_clear(&err);
        uf_schema *s = uf_schema_compile("x", kCases[i].json, &err);
        CHECK(s == NULL);
        CHECK_INT(err.code, UF_EINTERNAL);
        CHECK_STR(err.msg, kCases[i].msg);
        uf_schema_free(s);
    }
}

static void apply_should_order_by_schema_and_fill_defaults(void) {
    uf_error err;
    uf_error_clear(&err);
    uf_schema *s = uf_schema_compile("x",
                                     "{\"type\":\"object\",\"properties\":{"
                                     "\"b\":{\"type\":\"integer\",\"default\":3},"
                                     "\"a\":{\"type\":\"string\"},"
                                     "\"c\":{\"type\":[\"boolean\",\"null\"],\"default\":false}},"
                                     "\"required\":[\"a\"]}",
                                     &err);
    CHECK_OK(s ? 0 : -1, &err);
    if (!s) return;
    CHECK_INT(uf_schema_count(s), 3);
    CHECK_STR(uf_schema_name(s, 1), "a");
    CHECK_INT(uf_schema_find(s, "c"), 2);
    uf_arena *a = uf_arena_new();
    const char text[] = "{c: null, a: hello}";
    uf_ynode *n = uf_ydoc_parse(text, strlen(text), "mem.yaml", NULL, a, &err);
    CHECK_OK(n ? 0 : -1, &err);
    cJSON *p = n ? uf_schema_apply(s, n, n, "/", &err) : NULL;
    CHECK_OK(p ? 0 : -1, &err);
    char *out = p ? cJSON_PrintUnformatted(p) : NULL;
    CHECK_STR(out, "{\"b\":3,\"a\":\"hello\",\"c\":null}");
    free(out);
    cJSON_Delete(p);
    uf_error_clear(&err);
    const char none[] = "{b: 1}";
    n = uf_ydoc_parse(none, strlen(none), "mem.yaml", NULL, a, &err);
    CHECK(n && uf_schema_apply(s, n, n, "/", &err) == NULL);
    CHECK_STR(err.msg, "missing required parameter 'a' of 'x'");
    CHECK_INT(err.where.line, 1);
    uf_arena_free(a);
    uf_schema_free(s);
}

static void every_schema_in_the_schemas_folder_should_compile(void) {
    char path[4096];
    snprintf(path, sizeof path, "%s/schemas", uf_test_source_dir());
    DIR *d = opendir(path);
    if (!d) {
        uf_test_skip("no schemas folder");
        return;
    }
    int n = 0;
    for (struct dirent *e; (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".json") != 0) continue;
        char file[8192], name[256];
        snprintf(file, sizeof file, "%s/%s", path, e->d_name);
        snprintf(name, sizeof name, "%.*s", (int)(len - 5), e->d_name);
        uf_error err;
        uf_error_clear(&err);
        char *text = uf_fs_read_all(file, NULL, NULL, &err);
        uf_schema *s = text ? uf_schema_compile(name, text, &err) : NULL;
        if (!s) uf_test_fail_(__FILE__, __LINE__, "%s: %s", e->d_name, err.msg);
        uf_schema_free(s);
        free(text);
        n++;
    }
    closedir(d);
    fprintf(stderr, "  %d schemas compiled\n", n);
}

int main(void) {
    UF_RUN(core_schema_should_type_plain_scalars);
    UF_RUN(integers_should_reject_fractions_and_numbers_accept_integers);
    UF_RUN(ranges_and_enums_should_each_have_their_own_message);
    UF_RUN(nulls_and_lists_should_follow_their_declared_types);
    UF_RUN(unknown_params_should_suggest_or_list_the_valid_ones);
    UF_RUN(schemas_outside_the_subset_should_be_internal_errors);
    UF_RUN(apply_should_order_by_schema_and_fill_defaults);
    UF_RUN(every_schema_in_the_schemas_folder_should_compile);
    wf_cleanup();
    return uf_test_done();
}
