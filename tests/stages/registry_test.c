/* tests/stages/registry_test.c: the stage table is what the conventions say it is
 * (docs/adding-a-stage.md).
 *
 * The table is generated from schemas/<name>.json, one row per schema, and the build
 * entries come with it: cmake/stages.cmake compiles stages/<name>.c for every schema (the
 * table links its run function) and registers every tests/stages/<name>_test.c.  So this
 * test checks the rest: names sorted and unique; every stage has stages/<name>.c and
 * tests/stages/<name>_test.c; every schema belongs to a stage, and every stage file that
 * defines a run function has a schema; every port has a known artifact type; what the CLI
 * prints of a stage is ASCII; README.md's "## Stages" section names exactly the registered
 * stages. */
#include <cjson/cJSON.h>
#include <ctype.h>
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
        if (!schema) {
            uf_test_fail_(__FILE__, __LINE__, "stage '%s' has no schemas/%s.json", s->name, s->name);
            continue;
        }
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

/* Index of the first byte of s outside printable ASCII (tabs and newlines allowed), or -1. */
static long non_ascii(const char *s) {
    for (const unsigned char *c = (const unsigned char *)s; *c; c++)
        if ((*c < 0x20 && *c != '\t' && *c != '\n') || *c > 0x7e) return (long)(c - (const unsigned char *)s);
    return -1;
}

/* What `unwrapflow stages` and `unwrapflow schema` print (summaries, ports, parameter texts). */
static void stage_texts_should_be_ascii(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    for (size_t i = 0; i < reg.n_stages; i++) {
        const uf_stage *s = &reg.stages[i];
        const char *schema = uf_registry_schema(&reg, s->name);
        long at = schema ? non_ascii(schema) : -1;
        if (at >= 0)
            uf_test_fail_(__FILE__, __LINE__, "schemas/%s.json has a byte outside ASCII at offset %ld: "
                          "user-facing text is ASCII", s->name, at);
        if (non_ascii(s->summary) >= 0) uf_test_fail_(__FILE__, __LINE__, "the summary of '%s' is not ASCII", s->name);
        for (int io = 0; io < 2; io++)
            for (const uf_port *p = io ? s->outputs : s->inputs; p && p->name; p++)
                if (non_ascii(p->summary) >= 0)
                    uf_test_fail_(__FILE__, __LINE__, "the summary of port '%s' of '%s' is not ASCII", p->name,
                                  s->name);
    }
}

/* The text of the section `heading` ("## Stages") of text, up to the next "## ", or NULL. */
static const char *section(const char *text, const char *heading, size_t *len) {
    const char *p = text;
    size_t k = strlen(heading);
    while ((p = strstr(p, heading)) != NULL && !((p == text || p[-1] == '\n') && p[k] == '\n')) p += k;
    if (!p) return NULL;
    p += k;
    const char *end = strstr(p, "\n## ");
    *len = end ? (size_t)(end - p) : strlen(p);
    return p;
}

/* Whether word w could be a stage name: a lower-case letter first, then letters, digits and '_'
 * (capitals where the u-Unwrap3D function has them: build_topography_space_from_Suv). */
static int stage_like(const char *w) {
    if (!islower((unsigned char)*w)) return 0;
    for (const char *c = w; *c; c++)
        if (!(isalpha((unsigned char)*c) || isdigit((unsigned char)*c) || *c == '_')) return 0;
    return 1;
}

static void readme_should_name_exactly_the_registered_stages(void) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    char *readme = slurp(uf_test_source_dir(), "README.md");
    CHECK(readme != NULL);
    size_t len = 0;
    const char *sec = readme ? section(readme, "## Stages", &len) : NULL;
    if (readme && !sec) uf_test_fail_(__FILE__, __LINE__, "README.md has no '## Stages' section");
    int *named = calloc(reg.n_stages + 1, sizeof *named);
    CHECK(named != NULL);
    /* words: runs of letters, digits, '_', '.', '/' and '-' (so that a path is one word and
     * names no stage), less a sentence's full stop */
    for (size_t i = 0; sec && named && i < len;) {
        size_t j = i;
        while (j < len && (isalnum((unsigned char)sec[j]) || strchr("_./-", sec[j]))) j++;
        size_t k = j;
        while (k > i && sec[k - 1] == '.') k--;
        char w[128];
        if (k > i && k - i < sizeof w) {
            memcpy(w, sec + i, k - i);
            w[k - i] = '\0';
            const uf_stage *s = stage_like(w) ? uf_registry_stage(&reg, w) : NULL;
            if (s) named[s - reg.stages] = 1;
            else if (stage_like(w) && strchr(w, '_'))
                uf_test_fail_(__FILE__, __LINE__, "README.md's '## Stages' section names '%s', which is not a "
                              "registered stage", w);
        }
        i = j > i ? j : j + 1;
    }
    for (size_t i = 0; sec && named && i < reg.n_stages; i++)
        if (!named[i])
            uf_test_fail_(__FILE__, __LINE__, "README.md's '## Stages' section does not name the stage '%s'",
                          reg.stages[i].name);
    free(named);
    free(readme);
}

int main(void) {
    UF_RUN(stages_should_be_sorted_and_unique);
    UF_RUN(every_stage_should_have_schema_stage_file_and_test);
    UF_RUN(every_schema_should_belong_to_a_stage);
    UF_RUN(every_stage_file_should_have_a_schema);
    UF_RUN(stage_texts_should_be_ascii);
    UF_RUN(readme_should_name_exactly_the_registered_stages);
    return uf_test_done();
}
