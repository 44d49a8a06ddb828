/* tests/stages/registry_test.c: the stage table is what the conventions say it is.
 *
 * Sorted and unique names; every stage has schemas/<name>.json (embedded), a test file
 * tests/stages/<name>_test.c, a stage file stages/<name>.c listed in the CMake sources;
 * every schema belongs to a stage; every port has a known artifact type. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/registry.h"
#include "tests/test.h"

static int file_exists(const char *rel) {
    char path[4096];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", uf_test_source_dir(), rel);
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static char *slurp(const char *rel) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", uf_test_source_dir(), rel);
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) { free(s); s = NULL; }
    if (s) s[n] = '\0';
    fclose(f);
    return s;
}

static void stages_should_be_sorted_and_unique(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    for (size_t i = 1; i < reg.n_stages; i++)
        if (strcmp(reg.stages[i - 1].name, reg.stages[i].name) >= 0)
            uf_test_fail_(__FILE__, __LINE__, "stage '%s' is not sorted before '%s'",
                          reg.stages[i - 1].name, reg.stages[i].name);
}

static void every_stage_should_have_schema_test_and_cmake_entry(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    char *cmake = slurp("cmake/stages.cmake");
    CHECK(cmake != NULL);
    for (size_t i = 0; i < reg.n_stages; i++) {
        const uf_stage *s = &reg.stages[i];
        char rel[512];
        CHECK(s->version >= 1);
        CHECK(s->summary && s->summary[0]);
        CHECK(s->run != NULL);
        const char *schema = uf_registry_schema(&reg, s->name);
        if (!schema) { uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no schemas/%s.json", s->name, s->name); continue; }
        cJSON *j = cJSON_Parse(schema);
        if (!j || !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(j, "properties")))
            uf_test_fail_(__FILE__, __LINE__, "schema of '%s' is not an object with properties", s->name);
        cJSON_Delete(j);
        snprintf(rel, sizeof rel, "tests/stages/%s_test.c", s->name);
        if (!file_exists(rel)) uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no %s", s->name, rel);
        snprintf(rel, sizeof rel, "stages/%s.c", s->name);
        if (!file_exists(rel)) uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no %s", s->name, rel);
        if (cmake && !strstr(cmake, rel)) uf_test_fail_(__FILE__, __LINE__, "%s is not in cmake/stages.cmake", rel);
        for (int io = 0; io < 2; io++) {
            const uf_port *p = io ? s->outputs : s->inputs;
            for (; p && p->name; p++)
                if (!uf_registry_format(&reg, p->type))
                    uf_test_fail_(__FILE__, __LINE__, "stage '%s' port '%s' has unknown type '%s'",
                                  s->name, p->name, p->type);
        }
    }
    free(cmake);
}

static void every_schema_should_belong_to_a_stage(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    for (size_t i = 0; i < reg.n_schemas; i++)
        if (!uf_registry_stage(&reg, reg.schemas[i].name))
            uf_test_fail_(__FILE__, __LINE__, "schemas/%s.json has no registered stage", reg.schemas[i].name);
}

int main(void) {
    UF_RUN(stages_should_be_sorted_and_unique);
    UF_RUN(every_stage_should_have_schema_test_and_cmake_entry);
    UF_RUN(every_schema_should_belong_to_a_stage);
    return uf_test_done();
}
