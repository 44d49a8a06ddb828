/* tests/stages/registry_test.c: the stage table is what the conventions say it is
 * (docs/adding-a-stage.md).
 *
 * The table is generated from schemas/<name>.json, one row per schema, and the build
 * entries come with it: cmake/stages.cmake compiles stages/<name>.c for every schema (the
 * table links its run function) and registers every tests/stages/<name>_test.c.  So this
 * test checks the rest: names sorted and unique; every stage has stages/<name>.c and
 * tests/stages/<name>_test.c; every schema belongs to a stage, and every stage file that
 * defines a run function has a schema; every port has a known artifact type. */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/fs.h"
#include "engine/registry.h"
#include "tests/test.h"

static int file_exists(const char *rel) {
    char path[4096];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", uf_test_source_dir(), rel);
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The file at dir/rel, NUL-terminated (caller frees), or NULL. */
static char *slurp(const char *dir, const char *rel) {
    char path[4096];
    size_t n = 0;
    uf_error err;
    uf_error_clear(&err);
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, rel) >= sizeof path) return NULL;
    return uf_fs_read_all(path, &n, NULL, &err);
}

static void stages_should_be_sorted_and_unique(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    CHECK(reg.n_stages > 0);
    for (size_t i = 1; i < reg.n_stages; i++)
        if (strcmp(reg.stages[i - 1].name, reg.stages[i].name) >= 0)
            uf_test_fail_(__FILE__, __LINE__, "stage '%s' is not sorted before '%s'",
                          reg.stages[i - 1].name, reg.stages[i].name);
}

static void every_stage_should_have_schema_stage_file_and_test(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    for (size_t i = 0; i < reg.n_stages; i++) {
        const uf_stage *s = &reg.stages[i];
        char rel[512];
        CHECK(s->version >= 1);
        CHECK(s->summary && s->summary[0]);
        CHECK(s->run != NULL);
        CHECK(s->inputs != NULL && s->outputs != NULL);
        const char *schema = uf_registry_schema(&reg, s->name);
        if (!schema) { uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no schemas/%s.json", s->name, s->name); continue; }
        cJSON *j = cJSON_Parse(schema);
        if (!j || !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(j, "properties")))
            uf_test_fail_(__FILE__, __LINE__, "schema of '%s' is not an object with properties", s->name);
        cJSON_Delete(j);
        snprintf(rel, sizeof rel, "stages/%s.c", s->name);
        if (!file_exists(rel)) uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no %s", s->name, rel);
        snprintf(rel, sizeof rel, "tests/stages/%s_test.c", s->name);
        if (!file_exists(rel)) uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no %s", s->name, rel);
        for (int io = 0; io < 2; io++)
            for (const uf_port *p = io ? s->outputs : s->inputs; p && p->name; p++)
                if (!uf_registry_format(&reg, p->type))
                    uf_test_fail_(__FILE__, __LINE__, "stage '%s' port '%s' has unknown type '%s'",
                                  s->name, p->name, p->type);
    }
}

static void every_schema_should_belong_to_a_stage(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    CHECK_INT(reg.n_schemas, reg.n_stages);
    for (size_t i = 0; i < reg.n_schemas; i++)
        if (!uf_registry_stage(&reg, reg.schemas[i].name))
            uf_test_fail_(__FILE__, __LINE__, "schemas/%s.json has no registered stage", reg.schemas[i].name);
}

/* A stage file written without its schema is never compiled; nothing else would notice. */
static void every_stage_file_should_have_a_schema(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/stages", uf_test_source_dir());
    DIR *d = opendir(dir);
    CHECK(d != NULL);
    for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
        size_t k = strlen(e->d_name);
        if (k < 3 || k > 200 || strcmp(e->d_name + k - 2, ".c") != 0) continue;
        char stem[256], run[300];
        memcpy(stem, e->d_name, k - 2);
        stem[k - 2] = '\0';
        char *text = slurp(dir, e->d_name);
        CHECK(text != NULL);
        snprintf(run, sizeof run, "int %s_run(uf_stage_ctx *", stem);
        int defines = text && strstr(text, run), registered = uf_registry_stage(&reg, stem) != NULL;
        if (defines && !registered)
            uf_test_fail_(__FILE__, __LINE__, "stages/%s defines %s_run but there is no schemas/%s.json "
                          "(docs/adding-a-stage.md)", e->d_name, stem, stem);
        if (registered && !defines)
            uf_test_fail_(__FILE__, __LINE__, "stages/%s does not define 'int %s_run(uf_stage_ctx *sc, "
                          "uf_error *err)'", e->d_name, stem);
        free(text);
    }
    if (d) closedir(d);
}

int main(void) {
    UF_RUN(stages_should_be_sorted_and_unique);
    UF_RUN(every_stage_should_have_schema_stage_file_and_test);
    UF_RUN(every_schema_should_belong_to_a_stage);
    UF_RUN(every_stage_file_should_have_a_schema);
    return uf_test_done();
}
