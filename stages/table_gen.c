/* stages/table_gen.c: a build tool.  Writes the built-in stage table from the schemas.
 *
 * Each schemas/<name>.json describes its stage once: besides the parameters, its "version"
 * (part of the cache key), its one-line "summary" (`unwrapflow stages`) and its ports, in
 * the order the stage's ports are numbered:
 *     "inputs":  [{"name": "mesh", "type": "mesh", "summary": "..."}, ...],
 *     "outputs": [{"name": "sdf", "type": "volume", "optional": true, "summary": "..."}, ...]
 * From them this tool writes
 *     OUT.h  stages/stages.h: for every stage the declarations of the port arrays
 *            <name>_inputs and <name>_outputs and of int <name>_run(uf_stage_ctx *,
 *            uf_error *), which stages/<name>.c defines; and of the table
 *     OUT.c  the port arrays and the table uf_builtin_stages, sorted by name, one row
 *            {name, version, summary, <name>_inputs, <name>_outputs, <name>_run} per schema
 * stages/registry.c hands the table to the engine.  A schema that does not say all this
 * fails the build naming the file and the key.  Port types are checked against the
 * artifact formats by tests/stages/registry_test.c, which knows them.  Each output is
 * written to a temporary file and renamed into place.
 *
 * Usage: uf_table_gen OUT.h OUT.c SCHEMA.json...
 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/error.h"
#include "stages/c_literal.h"

typedef struct stage {
    char name[128];        /* the schema file's stem */
    const char *path;      /* the schema file, as given */
    cJSON *root;
    int version;
    const char *summary;   /* borrowed from root */
    const cJSON *ports[2]; /* the "inputs" and "outputs" lists */
} stage;

static const char *const kKind[2] = {"inputs", "outputs"};

/* Whether s is a C identifier; with lower, of lower-case letters, digits and '_' only. */
static int is_ident(const char *s, int lower) {
    if (!s[0] || (s[0] >= '0' && s[0] <= '9')) return 0;
    for (; *s; s++) {
        int ok = (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_' ||
                 (!lower && *s >= 'A' && *s <= 'Z');
        if (!ok) return 0;
    }
    return 1;
}

/* Whether v is a non-empty string of one line. */
static int is_line(const cJSON *v) {
    return cJSON_IsString(v) && v->valuestring[0] && !strpbrk(v->valuestring, "\r\n");
}

static char *read_text(const char *path, uf_error *err) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        UF_ERR(err, UF_EIO, NULL, "cannot read '%s': %s", path, strerror(errno));
        return NULL;
    }
    char *text = NULL;
    size_t n = 0, cap = 0, k;
    char buf[8192];
    while ((k = fread(buf, 1, sizeof buf, f)) > 0) {
        if (n + k + 1 > cap) {
            cap = 2 * (n + k + 1);
            char *t = realloc(text, cap);
            if (!t) { free(text), fclose(f); UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); return NULL; }
            text = t;
        }
        memcpy(text + n, buf, k);
        n += k;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) { free(text); UF_ERR(err, UF_EIO, NULL, "cannot read '%s'", path); return NULL; }
    if (!text && !(text = malloc(1))) { UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); return NULL; }
    text[n] = '\0';
    return text;
}

static int check_ports(const stage *s, int kind, uf_error *err) {
    static const char *const kKeys[] = {"name", "type", "optional", "summary", NULL};
    uf_loc at = {s->path, 0, 0};
    const cJSON *list = s->ports[kind];
    if (!cJSON_IsArray(list))
        return UF_ERR(err, UF_EINVAL, &at, "'%s' must be a list of ports (may be empty)", kKind[kind]);
    int i = 0;
    for (const cJSON *p = list->child; p; p = p->next, i++) {
        if (!cJSON_IsObject(p)) return UF_ERR(err, UF_EINVAL, &at, "%s[%d] is not an object", kKind[kind], i);
        for (const cJSON *k = p->child; k; k = k->next) {
            size_t j = 0;
            while (kKeys[j] && strcmp(kKeys[j], k->string) != 0) j++;
            if (!kKeys[j]) {
                UF_ERR(err, UF_EINVAL, &at, "%s[%d] has an unknown key '%s'", kKind[kind], i, k->string);
                uf_error_hint(err, "a port has name, type, optional (true or false) and summary");
                return UF_EINVAL;
            }
        }
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(p, "name");
        const cJSON *type = cJSON_GetObjectItemCaseSensitive(p, "type");
        const cJSON *opt = cJSON_GetObjectItemCaseSensitive(p, "optional");
        if (!cJSON_IsString(name) || !is_ident(name->valuestring, 0))
            return UF_ERR(err, UF_EINVAL, &at, "%s[%d] needs a 'name' of letters, digits and '_'", kKind[kind], i);
        const char *pn = name->valuestring;
        if (!cJSON_IsString(type) || !is_ident(type->valuestring, 1))
            return UF_ERR(err, UF_EINVAL, &at, "port '%s' needs a 'type' (mesh, volume, record, image or plot)", pn);
        if (opt && !cJSON_IsBool(opt))
            return UF_ERR(err, UF_EINVAL, &at, "'optional' of port '%s' must be true or false", pn);
        if (!is_line(cJSON_GetObjectItemCaseSensitive(p, "summary")))
            return UF_ERR(err, UF_EINVAL, &at, "port '%s' needs a one-line 'summary'", pn);
        for (const cJSON *q = list->child; q != p; q = q->next)
            if (strcmp(cJSON_GetObjectItemCaseSensitive(q, "name")->valuestring, pn) == 0)
                return UF_ERR(err, UF_EINVAL, &at, "two %s are named '%s'", kKind[kind], pn);
    }
    return 0;
}

/* Reads and checks the schema at path into s (s->root to be freed by the caller). */
static int load_stage(const char *path, stage *s, uf_error *err) {
    uf_loc at = {path, 0, 0};
    s->path = path;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t n = strlen(base);
    if (n <= 5 || strcmp(base + n - 5, ".json") != 0 || n - 5 >= sizeof s->name)
        return UF_ERR(err, UF_EINVAL, &at, "expected a file schemas/<name>.json");
    memcpy(s->name, base, n - 5);
    s->name[n - 5] = '\0';
    if (!is_ident(s->name, 0)) /* a C identifier; capitals as the u-Unwrap3D function has them (..._from_Suv) */
        return UF_ERR(err, UF_EINVAL, &at, "the stage name '%s' is not of letters, digits and '_'", s->name);
    char *text = read_text(path, err);
    if (!text) return err->code;
    s->root = cJSON_Parse(text);
    free(text);
    if (!cJSON_IsObject(s->root)) return UF_ERR(err, UF_EINVAL, &at, "not a json object");
    const cJSON *title = cJSON_GetObjectItemCaseSensitive(s->root, "title");
    if (title && !(cJSON_IsString(title) && strcmp(title->valuestring, s->name) == 0))
        return UF_ERR(err, UF_EINVAL, &at, "'title' must be the stage name '%s'", s->name);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(s->root, "version");
    if (!cJSON_IsNumber(v) || !(v->valuedouble >= 1 && v->valuedouble <= INT_MAX) ||
        v->valuedouble != (double)(int)v->valuedouble)
        return UF_ERR(err, UF_EINVAL, &at, "'version' must be an integer of at least 1 (it is part of the cache key)");
    s->version = (int)v->valuedouble;
    const cJSON *summary = cJSON_GetObjectItemCaseSensitive(s->root, "summary");
    if (!is_line(summary))
        return UF_ERR(err, UF_EINVAL, &at, "'summary' must be one line of text (shown by 'unwrapflow stages')");
    s->summary = summary->valuestring;
    for (int k = 0; k < 2; k++) {
        s->ports[k] = cJSON_GetObjectItemCaseSensitive(s->root, kKind[k]);
        int rc = check_ports(s, k, err);
        if (rc) return rc;
    }
    return 0;
}

static int by_name(const void *a, const void *b) {
    return strcmp(((const stage *)a)->name, ((const stage *)b)->name);
}

static void write_header(FILE *f, const stage *s, size_t n) {
    fputs("/* stages/stages.h: generated by uf_table_gen (stages/table_gen.c) from schemas/<name>.json;\n"
          " * do not edit.  The ports and run function of every built-in stage: <name>_inputs and\n"
          " * <name>_outputs hold the schema's ports, <name>_run is defined in stages/<name>.c. */\n"
          "#ifndef UF_STAGES_STAGES_H\n#define UF_STAGES_STAGES_H\n\n"
          "#include <stddef.h>\n\n#include \"engine/stage.h\"\n\n"
          "/* The stages sorted by name, then a {NULL} row; stages/registry.c hands them on. */\n"
          "extern const uf_stage uf_builtin_stages[];\nextern const size_t uf_builtin_n_stages;\n", f);
    for (size_t i = 0; i < n; i++)
        fprintf(f, "\nextern const uf_port %s_inputs[];\nextern const uf_port %s_outputs[];\n"
                   "int %s_run(uf_stage_ctx *sc, uf_error *err);\n", s[i].name, s[i].name, s[i].name);
    fputs("\n#endif\n", f);
}

static void write_ports(FILE *f, const stage *s, int kind) {
    fprintf(f, "\nconst uf_port %s_%s[] = {\n", s->name, kKind[kind]);
    for (const cJSON *p = s->ports[kind]->child; p; p = p->next) {
        fputs("    {", f);
        c_literal(f, cJSON_GetObjectItemCaseSensitive(p, "name")->valuestring);
        fputs(", ", f);
        c_literal(f, cJSON_GetObjectItemCaseSensitive(p, "type")->valuestring);
        fputs(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(p, "optional")) ? ", UF_PORT_OPTIONAL, " : ", 0, ", f);
        c_literal(f, cJSON_GetObjectItemCaseSensitive(p, "summary")->valuestring);
        fputs("},\n", f);
    }
    fputs("    {NULL, NULL, 0, NULL},\n};\n", f);
}

static void write_table(FILE *f, const stage *s, size_t n) {
    fputs("/* stage_table.c: generated by uf_table_gen (stages/table_gen.c) from schemas/<name>.json;\n"
          " * do not edit.  The built-in stages' ports and table (stages/stages.h). */\n"
          "#include \"stages/stages.h\"\n", f);
    for (size_t i = 0; i < n; i++) {
        write_ports(f, &s[i], 0);
        write_ports(f, &s[i], 1);
    }
    fputs("\nconst uf_stage uf_builtin_stages[] = {\n", f);
    for (size_t i = 0; i < n; i++) {
        fputs("    {", f);
        c_literal(f, s[i].name);
        fprintf(f, ", %d,\n     ", s[i].version);
        c_literal(f, s[i].summary);
        fprintf(f, ",\n     %s_inputs, %s_outputs, %s_run},\n", s[i].name, s[i].name, s[i].name);
    }
    fprintf(f, "    {NULL, 0, NULL, NULL, NULL, NULL},\n};\nconst size_t uf_builtin_n_stages = %zu;\n", n);
}

static int write_atomic(const char *path, void (*write)(FILE *, const stage *, size_t), const stage *s, size_t n,
                        uf_error *err) {
    char tmp[4200];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
        return UF_ERR(err, UF_EINVAL, NULL, "the path '%s' is too long", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", tmp, strerror(errno));
    write(f, s, n);
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (bad || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, strerror(e));
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: uf_table_gen OUT.h OUT.c SCHEMA.json...\n");
        return 2;
    }
    size_t n = (size_t)argc - 3;
    stage *s = calloc(n + 1, sizeof *s);
    uf_error err;
    uf_error_clear(&err);
    int rc = s ? 0 : UF_ERR(&err, UF_ENOMEM, NULL, "out of memory");
    for (size_t i = 0; !rc && i < n; i++) rc = load_stage(argv[3 + i], &s[i], &err);
    if (!rc) qsort(s, n, sizeof *s, by_name);
    for (size_t i = 1; !rc && i < n; i++)
        if (strcmp(s[i - 1].name, s[i].name) == 0)
            rc = UF_ERR(&err, UF_EINVAL, NULL, "two schemas for the stage '%s'", s[i].name);
    if (!rc) rc = write_atomic(argv[1], write_header, s, n, &err);
    if (!rc) rc = write_atomic(argv[2], write_table, s, n, &err);
    for (size_t i = 0; s && i < n; i++) cJSON_Delete(s[i].root);
    free(s);
    if (rc) {
        char buf[2048];
        fprintf(stderr, "uf_table_gen: %s", uf_error_format(&err, buf, sizeof buf));
        return 1;
    }
    return 0;
}
