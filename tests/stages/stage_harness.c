/* tests/stages/stage_harness.c: in-process stage runs for tests (see stage_harness.h). */
#include "tests/stages/stage_harness.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/fs.h"
#include "engine/registry.h"
#include "engine/schema.h"
#include "tests/test.h"

/* A mistake in the test's call: fails the running test, and the run with UF_EINTERNAL. */
static int misuse(uf_harness *h, const char *stage, const char *what, const char *name) {
    uf_test_fail_(__FILE__, __LINE__, "stage harness, '%s': %s '%s'", stage, what, name);
    return h->rc = UF_ERR(&h->err, UF_EINTERNAL, NULL, "stage harness, '%s': %s '%s'", stage, what, name);
}

/* The params as the engine makes them: every property in schema order, the given value,
 * else the default, else null.  NULL after misuse() when `given` has a name the schema
 * lacks. */
static cJSON *make_params(uf_harness *h, const cJSON *props, const cJSON *given) {
    const cJSON *p = NULL;
    cJSON_ArrayForEach(p, given) if (!cJSON_GetObjectItemCaseSensitive(props, p->string)) break;
    if (p) {
        misuse(h, h->def->name, "the schema has no parameter", p->string);
        return NULL;
    }
    cJSON *out = cJSON_CreateObject();
    cJSON_ArrayForEach(p, props) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(given, p->string);
        if (!v) v = cJSON_GetObjectItemCaseSensitive(p, "default");
        cJSON_AddItemToObject(out, p->string, v ? cJSON_Duplicate(v, 1) : cJSON_CreateNull());
    }
    return out;
}

/* The engine compiles the schema and, when it has no required parameters, fills the
 * defaults itself: a test fails where those differ from what make_params took. */
static void check_with_engine(uf_harness *h, const char *text, const cJSON *schema, const cJSON *given) {
    uf_error err = {0};
    uf_schema *s = uf_schema_compile(h->def->name, text, &err);
    if (!s) {
        misuse(h, h->def->name, "the engine cannot compile the schema:", err.msg);
        return;
    }
    int required = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(schema, "required")) > 0;
    cJSON *d = required ? NULL : uf_schema_apply(s, NULL, NULL, "/", &err);
    const cJSON *p;
    cJSON_ArrayForEach(p, d) {
        const cJSON *mine = cJSON_GetObjectItemCaseSensitive(h->params, p->string);
        if (!cJSON_GetObjectItemCaseSensitive(given, p->string) && !cJSON_Compare(p, mine, 1))
            misuse(h, h->def->name, "the harness's default differs from the engine's for", p->string);
    }
    cJSON_Delete(d);
    uf_schema_free(s);
}

/* h->params from the test's JSON; 0 or the misuse status. */
static int set_params(uf_harness *h, const char *text, const char *json) {
    cJSON *given = cJSON_Parse(json ? json : "{}"), *schema = cJSON_Parse(text);
    if (!cJSON_IsObject(given)) misuse(h, h->def->name, "params are not a JSON object:", json);
    if (!h->rc) h->params = make_params(h, cJSON_GetObjectItemCaseSensitive(schema, "properties"), given);
    if (!h->rc) check_with_engine(h, text, schema, given);
    cJSON_Delete(given);
    cJSON_Delete(schema);
    return h->rc;
}

/* The temporary folder, its scratch folder and the output paths <dir>/<port>.<ext>. */
static int set_outputs(uf_harness *h, const uf_registry *reg) {
    h->dir = uf_test_tmpdir();
    h->scratch = h->dir ? uf_fs_join(h->dir, "scratch") : NULL;
    if (!h->scratch || uf_fs_mkdir_p(h->scratch, 0700, &h->err))
        return misuse(h, h->def->name, "cannot make", "a temporary folder");
    for (size_t i = 0; h->def->outputs[i].name; i++) {
        const uf_format *fmt = uf_registry_format(reg, h->def->outputs[i].type);
        char name[256];
        snprintf(name, sizeof name, "%s.%s", h->def->outputs[i].name, fmt ? fmt->canonical_ext : "bin");
        h->outputs[i] = uf_fs_join(h->dir, name);
    }
    return 0;
}

int uf_harness_run(uf_harness *h, const char *stage, const char *params_json, const char *const *inputs) {
    memset(h, 0, sizeof *h);
    uf_registry reg;
    uf_builtin_registry(&reg);
    h->def = uf_registry_stage(&reg, stage);
    if (!h->def) return misuse(h, stage, "no such stage in the registry:", stage);
    if (uf_port_count(h->def->inputs) > UF_HARNESS_MAX_PORTS || uf_port_count(h->def->outputs) > UF_HARNESS_MAX_PORTS)
        return misuse(h, stage, "more ports than the harness holds, raise", "UF_HARNESS_MAX_PORTS");
    if (set_params(h, uf_registry_schema(&reg, stage), params_json)) return h->rc;
    const char *in[UF_HARNESS_MAX_PORTS] = {0};
    for (size_t i = 0; inputs && inputs[i]; i += 2) {
        long k = uf_port_index(h->def->inputs, inputs[i]);
        if (k < 0) return misuse(h, stage, "no input port", inputs[i]);
        in[k] = inputs[i + 1];
    }
    if (set_outputs(h, &reg)) return h->rc;
    if (uf_stage_ctx_init(&h->sc, h->def, h->params, in, h->outputs, h->scratch, -1, &h->err))
        return h->rc = h->err.code;
    h->have_ctx = 1;
    return h->rc = h->def->run(&h->sc, &h->err);
}

void uf_harness_free(uf_harness *h) {
    if (h->have_ctx) uf_stage_ctx_free(&h->sc);
    for (int i = 0; i < UF_HARNESS_MAX_PORTS; i++) free(h->outputs[i]);
    cJSON_Delete(h->params);
    uf_error err = {0};
    if (h->dir && uf_fs_remove_tree(h->dir, &err)) fprintf(stderr, "stage harness: %s\n", err.msg);
    free(h->scratch);
    free(h->dir);
    memset(h, 0, sizeof *h);
}

/* ---- outputs ---- */

const char *uf_harness_output(const uf_harness *h, const char *port) {
    long k = h->def ? uf_port_index(h->def->outputs, port) : -1;
    struct stat st;
    if (k < 0 || !h->outputs[k] || stat(h->outputs[k], &st) != 0) return NULL;
    return h->outputs[k];
}

/* The output's path, or NULL after failing the test for its absence. */
static const char *need_output(const uf_harness *h, const char *port) {
    const char *p = uf_harness_output(h, port);
    if (!p)
        uf_test_fail_(__FILE__, __LINE__, "stage '%s' wrote no output '%s' (status %d: %s)",
                      h->def ? h->def->name : "?", port, h->rc, h->err.msg);
    return p;
}

/* rc, after failing the test when it is the error of reading output `port`. */
static int reading(const uf_harness *h, const char *port, int rc, const uf_error *err) {
    if (rc) uf_test_fail_(__FILE__, __LINE__, "stage '%s', output '%s': %s", h->def->name, port, err->msg);
    return rc;
}

int uf_harness_read_mesh(const uf_harness *h, const char *port, geo_mesh *out) {
    geo_mesh_init(out);
    const char *p = need_output(h, port);
    uf_error err = {0};
    return p ? reading(h, port, geo_mesh_read_ply(p, out, &err), &err) : UF_EIO;
}

int uf_harness_read_volume(const uf_harness *h, const char *port, geo_volume *out) {
    geo_volume_init(out);
    const char *p = need_output(h, port);
    uf_error err = {0};
    return p ? reading(h, port, geo_volume_read_tiff(p, out, &err), &err) : UF_EIO;
}

geo_record *uf_harness_read_record(const uf_harness *h, const char *port) {
    const char *p = need_output(h, port);
    uf_error err = {0};
    geo_record *r = p ? geo_record_read_mat(p, &err) : NULL;
    if (p && !r) reading(h, port, UF_EIO, &err);
    return r;
}

char *uf_harness_read_bytes(const uf_harness *h, const char *port, size_t *n) {
    const char *p = need_output(h, port);
    uf_error err = {0};
    size_t len = 0;
    char *b = p ? uf_fs_read_all(p, &len, NULL, &err) : NULL;
    if (p && !b) reading(h, port, UF_EIO, &err);
    if (n) *n = len;
    return b;
}

int uf_harness_same_bytes(const uf_harness *a, const uf_harness *b, const char *port) {
    const char *pa = uf_harness_output(a, port), *pb = uf_harness_output(b, port);
    uf_error err = {0};
    size_t na = 0, nb = 0;
    char *x = pa ? uf_fs_read_all(pa, &na, NULL, &err) : NULL, *y = pb ? uf_fs_read_all(pb, &nb, NULL, &err) : NULL;
    int same = x && y && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

/* ---- metrics and warnings ---- */

const cJSON *uf_harness_metrics(const uf_harness *h) { return h->have_ctx ? h->sc.metrics : NULL; }

double uf_harness_metric(const uf_harness *h, const char *name) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(uf_harness_metrics(h), name);
    if (cJSON_IsBool(v)) return cJSON_IsTrue(v) ? 1.0 : 0.0;
    if (cJSON_IsString(v) && !strcmp(v->valuestring, "inf")) return INFINITY;
    if (cJSON_IsString(v) && !strcmp(v->valuestring, "-inf")) return -INFINITY;
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

const char *uf_harness_metric_string(const uf_harness *h, const char *name) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(uf_harness_metrics(h), name);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

int uf_harness_warned(const uf_harness *h, const char *needle) {
    int n = 0;
    const cJSON *w;
    if (h->have_ctx)
        cJSON_ArrayForEach(w, h->sc.warnings) n += cJSON_IsString(w) && (!needle || strstr(w->valuestring, needle));
    return n;
}

/* ---- files ---- */

void uf_harness_path(const uf_harness *h, const char *name, char *out, size_t n) {
    if (uf_fs_join_buf(out, n, h->dir ? h->dir : "/tmp", name))
        uf_test_fail_(__FILE__, __LINE__, "stage harness: path '%s' does not fit in %zu bytes", name, n);
}

const char *uf_harness_schema(const char *stage) {
    uf_registry reg;
    uf_builtin_registry(&reg);
    return uf_registry_schema(&reg, stage);
}
