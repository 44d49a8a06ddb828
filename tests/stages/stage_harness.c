/* tests/stages/stage_harness.c: in-process stage runs for tests (see stage_harness.h). */
#include "tests/stages/stage_harness.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/registry.h"
#include "tests/test.h"

static void fill_defaults(cJSON *params, const char *schema) {
    cJSON *s = cJSON_Parse(schema);
    const cJSON *props = cJSON_GetObjectItemCaseSensitive(s, "properties"), *p;
    cJSON_ArrayForEach(p, props) {
        const cJSON *d = cJSON_GetObjectItemCaseSensitive(p, "default");
        if (d && !cJSON_GetObjectItemCaseSensitive(params, p->string))
            cJSON_AddItemToObject(params, p->string, cJSON_Duplicate(d, 1));
    }
    cJSON_Delete(s);
}

int uf_harness_run(uf_harness *h, const char *stage, const char *params_json, const char *const *inputs) {
    memset(h, 0, sizeof *h);
    uf_registry reg;
    uf_builtin_registry(&reg);
    h->def = uf_registry_stage(&reg, stage);
    if (!h->def) return h->rc = UF_ERR(&h->err, UF_EINVAL, NULL, "no stage '%s' in the registry", stage);
    h->dir = uf_test_tmpdir();
    h->params = cJSON_Parse(params_json);
    if (!h->params) return h->rc = UF_ERR(&h->err, UF_EINVAL, NULL, "bad params JSON in the test");
    fill_defaults(h->params, uf_registry_schema(&reg, stage));

    const char *in[16] = {0};
    for (size_t i = 0; inputs && inputs[i]; i += 2) {
        long k = uf_port_index(h->def->inputs, inputs[i]);
        if (k < 0) return h->rc = UF_ERR(&h->err, UF_EINVAL, NULL, "no input port '%s'", inputs[i]);
        in[k] = inputs[i + 1];
    }
    size_t nout = uf_port_count(h->def->outputs);
    for (size_t i = 0; i < nout && i < 16; i++) {
        const uf_format *fmt = uf_registry_format(&reg, h->def->outputs[i].type);
        char p[4096];
        snprintf(p, sizeof p, "%s/%s.%s", h->dir, h->def->outputs[i].name, fmt ? fmt->canonical_ext : "bin");
        h->outputs[i] = strdup(p);
    }
    if (uf_stage_ctx_init(&h->sc, h->def, h->params, in, h->outputs, h->dir, -1, &h->err))
        return h->rc = h->err.code;
    h->have_ctx = 1;
    return h->rc = h->def->run(&h->sc, &h->err);
}

const char *uf_harness_output(const uf_harness *h, const char *port) {
    long k = h->def ? uf_port_index(h->def->outputs, port) : -1;
    struct stat st;
    if (k < 0 || !h->outputs[k] || stat(h->outputs[k], &st) != 0) return NULL;
    return h->outputs[k];
}

double uf_harness_metric(const uf_harness *h, const char *name) {
    const cJSON *v = h->have_ctx ? cJSON_GetObjectItemCaseSensitive(h->sc.metrics, name) : NULL;
    if (cJSON_IsBool(v)) return cJSON_IsTrue(v) ? 1.0 : 0.0;
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

void uf_harness_path(const uf_harness *h, const char *name, char *out, size_t n) {
    snprintf(out, n, "%s/%s", h->dir ? h->dir : "/tmp", name);
}

void uf_harness_free(uf_harness *h) {
    if (h->have_ctx) uf_stage_ctx_free(&h->sc);
    for (int i = 0; i < 16; i++) {
        if (h->outputs[i]) remove(h->outputs[i]);
        free(h->outputs[i]);
    }
    cJSON_Delete(h->params);
    if (h->dir) {
        char cmd[4200];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", h->dir);
        if (system(cmd) != 0) { /* best effort */ }
    }
    free(h->dir);
    memset(h, 0, sizeof *h);
}
