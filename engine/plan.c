/* engine/plan.c: cache keys, look-ups and explanations (see plan.h).
 *
 * Planning is linear in the number of stages: one key document per stage, one stat per
 * output object, and an action read only for a key the previous run did not record
 * (planstate.h); explanations are computed only for misses. */
#include "engine/plan.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/stagectx.h"

static int is_file_param(const uf_wf_stage *st, const char *name, size_t *index) {
    for (size_t i = 0; i < st->n_file_params; i++)
        if (strcmp(st->file_params[i], name) == 0) {
            if (index) *index = i;
            return 1;
        }
    return 0;
}

static int zero_hash(const uf_hash *h) {
    for (size_t i = 0; i < sizeof h->b; i++)
        if (h->b[i]) return 0;
    return 1;
}

int uf_plan_key(uf_cache *c, const uf_wf_stage *st, const uf_hash *in_hashes,
                uf_hash *file_hashes, uf_hash *key, uf_error *err) {
    /* the params enter the document by reference; only a stage with input-file params
     * gets a copy, to put the content hashes in place of the paths */
    cJSON *params = st->n_file_params ? cJSON_Duplicate(st->params, 1) : NULL;
    cJSON *doc = cJSON_CreateObject();
    cJSON *inputs = cJSON_CreateObject();
    int rc = 0;
    if ((st->n_file_params && !params) || !doc || !inputs) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    for (size_t i = 0; i < st->n_file_params; i++) {
        memset(&file_hashes[i], 0, sizeof file_hashes[i]);
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(st->params, st->file_params[i]);
        if (!cJSON_IsString(p)) continue;
        rc = uf_cache_hash_input_file(c, p->valuestring, &file_hashes[i], err);
        if (rc) {
            uf_error_context(err, "while hashing input file '%s' of stage '%s'", st->file_params[i], st->id);
            goto done;
        }
        char hex[65], tagged[72];
        uf_hash_hex(&file_hashes[i], hex);
        snprintf(tagged, sizeof tagged, "sha256:%s", hex);
        cJSON_ReplaceItemInObjectCaseSensitive(params, st->file_params[i], cJSON_CreateString(tagged));
    }
    for (size_t i = 0; i < st->n_inputs; i++) {
        char hex[65];
        uf_hash_hex(&in_hashes[i], hex);
        cJSON_AddStringToObject(inputs, st->inputs[i].port, hex);
    }
    cJSON_AddNumberToObject(doc, "cache_format", UF_CACHE_FORMAT);
    cJSON_AddItemToObject(doc, "inputs", inputs);
    inputs = NULL;
    if (params || st->params) cJSON_AddItemReferenceToObject(doc, "params", params ? params : st->params);
    else cJSON_AddNullToObject(doc, "params");
    cJSON_AddStringToObject(doc, "stage", st->def->name);
    cJSON_AddNumberToObject(doc, "version", st->def->version);
    rc = uf_hash_json(doc, key, err);
done:
    cJSON_Delete(params);
    cJSON_Delete(inputs);
    cJSON_Delete(doc);
    return rc;
}

int uf_plan_action_output(const cJSON *action, const char *port, uf_hash *out) {
    const cJSON *outs = cJSON_GetObjectItemCaseSensitive(action, "outputs");
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(outs, port);
    if (!cJSON_IsString(h) || uf_hash_from_hex(h->valuestring, out) != 0) return -1;
    return 0;
}

int uf_plan_lookup(uf_cache *c, const uf_stage *def, const uf_hash *key, cJSON **action,
                   int *objects_missing, uf_error *err) {
    *action = NULL;
    *objects_missing = 0;
    uf_error e;
    uf_error_clear(&e);
    cJSON *a = uf_cache_get_action(c, key, &e);
    if (!a) {
        if (e.code != UF_OK) {
            *err = e;
            return e.code;
        }
        return 0;
    }
    for (size_t i = 0; def->outputs && def->outputs[i].name; i++) {
        uf_hash h;
        if (uf_plan_action_output(a, def->outputs[i].name, &h) != 0) {
            if (def->outputs[i].flags & UF_PORT_OPTIONAL) continue;
            *objects_missing = 1;
            break;
        }
        if (!uf_cache_has_object(c, &h)) {
            *objects_missing = 1;
            break;
        }
    }
    if (*objects_missing) {
        cJSON_Delete(a);
        return 0;
    }
    *action = a;
    return 1;
}

/* ---- values as the user writes them ---- */

static void format_number(double v, char *buf, size_t n) {
    if (!isfinite(v)) {
        snprintf(buf, n, "%s", isnan(v) ? ".nan" : v > 0 ? ".inf" : "-.inf");
        return;
    }
    if (v == floor(v) && fabs(v) < 1e15) {
        snprintf(buf, n, "%.0f", v);
        return;
    }
    /* Shortest digits that read back to v, then the shorter of fixed and scientific
     * notation (fixed on a tie): 0.0001 → 1e-4, 0.5 → 0.5, 1.25e-7 → 1.25e-7. */
    char sci[40];
    int p = 1;
    for (; p <= 17; p++) {
        snprintf(sci, sizeof sci, "%.*e", p - 1, v);
        if (strtod(sci, NULL) == v) break;
    }
    const char *s = sci;
    int neg = *s == '-';
    if (neg) s++;
    char digits[24];
    size_t nd = 0;
    for (; *s && *s != 'e'; s++)
        if (*s != '.' && nd + 1 < sizeof digits) digits[nd++] = *s;
    digits[nd] = '\0';
    int ex = *s == 'e' ? atoi(s + 1) : 0;
    while (nd > 1 && digits[nd - 1] == '0') digits[--nd] = '\0';
    char a[64], b[64];
    size_t k = 0;
    if (neg) a[k++] = '-';
    a[k++] = digits[0];
    if (nd > 1) {
        a[k++] = '.';
        for (size_t i = 1; i < nd; i++) a[k++] = digits[i];
    }
    snprintf(a + k, sizeof a - k, "e%d", ex);
    k = 0;
    if (neg) b[k++] = '-';
    if (ex < 0) {
        b[k++] = '0';
        b[k++] = '.';
        for (int i = 0; i < -ex - 1 && k < 50; i++) b[k++] = '0';
        for (size_t i = 0; i < nd && k < 62; i++) b[k++] = digits[i];
    } else {
        for (size_t i = 0; i < nd || (int)i <= ex; i++) {
            if ((int)i == ex + 1) b[k++] = '.';
            b[k++] = i < nd ? digits[i] : '0';
            if (k > 60) break;
        }
    }
    b[k] = '\0';
    snprintf(buf, n, "%s", strlen(a) < strlen(b) ? a : b);
}

void uf_plan_format_value(const cJSON *v, char *buf, size_t n) {
    if (n == 0) return;
    buf[0] = '\0';
    if (!v) snprintf(buf, n, "(unset)");
    else if (cJSON_IsNull(v)) snprintf(buf, n, "null");
    else if (cJSON_IsBool(v)) snprintf(buf, n, "%s", cJSON_IsTrue(v) ? "true" : "false");
    else if (cJSON_IsNumber(v)) format_number(v->valuedouble, buf, n);
    else if (cJSON_IsString(v)) snprintf(buf, n, "%s", v->valuestring);
    else {
        const char *open = cJSON_IsArray(v) ? "[" : "{", *close = cJSON_IsArray(v) ? "]" : "}";
        size_t k = (size_t)snprintf(buf, n, "%s", open);
        for (const cJSON *e = v->child; e && k < n; e = e->next) {
            char item[128];
            uf_plan_format_value(e, item, sizeof item);
            if (cJSON_IsObject(v))
                k += (size_t)snprintf(buf + k, n - k, "%s%s: %s", e == v->child ? "" : ", ", e->string, item);
            else
                k += (size_t)snprintf(buf + k, n - k, "%s%s", e == v->child ? "" : ", ", item);
        }
        if (k < n) snprintf(buf + k, n - k, "%s", close);
    }
}

/* ---- reasons ---- */

typedef struct reasons {
    char *buf;
    size_t n, len;
} reasons;

static void add_reason(reasons *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add_reason(reasons *r, const char *fmt, ...) {
    if (r->len + 1 >= r->n) return;
    if (r->len) r->len += (size_t)snprintf(r->buf + r->len, r->n - r->len, "; ");
    if (r->len >= r->n) { r->len = r->n - 1; return; }
    va_list ap;
    va_start(ap, fmt);
    r->len += (size_t)vsnprintf(r->buf + r->len, r->n - r->len, fmt, ap);
    va_end(ap);
    if (r->len >= r->n) r->len = r->n - 1;
}

static int same_json(const cJSON *a, const cJSON *b) {
    if (!a || !b) return a == b;
    char *sa = uf_json_canonical(a), *sb = uf_json_canonical(b);
    int same = sa && sb && strcmp(sa, sb) == 0;
    free(sa);
    free(sb);
    return same;
}

static int hash_differs(const cJSON *prev_obj, const char *name, const uf_hash *h) {
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(prev_obj, name);
    uf_hash ph;
    if (!cJSON_IsString(p) || uf_hash_from_hex(p->valuestring, &ph) != 0) return 1;
    return !uf_hash_equal(&ph, h);
}

void uf_plan_reason(const uf_wf_stage *st, const cJSON *prev, const uf_hash *file_hashes,
                    const uf_hash *in_hashes, int forced, int objects_missing, char *buf,
                    size_t n) {
    reasons r = {buf, n, 0};
    if (n) buf[0] = '\0';
    if (forced) { add_reason(&r, "forced"); return; }
    if (objects_missing) { add_reason(&r, "output object missing from cache"); return; }
    const cJSON *run = cJSON_GetObjectItemCaseSensitive(prev, "run");
    if (!prev || !cJSON_IsString(run)) { add_reason(&r, "no cached result"); return; }
    if (strcmp(run->valuestring, st->def->name) != 0)
        add_reason(&r, "stage '%s' replaced by '%s'", run->valuestring, st->def->name);
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(prev, "version");
    if (cJSON_IsNumber(ver) && ver->valueint != st->def->version)
        add_reason(&r, "stage version %d → %d", ver->valueint, st->def->version);
    const cJSON *pp = cJSON_GetObjectItemCaseSensitive(prev, "params");
    for (const cJSON *p = st->params ? st->params->child : NULL; p; p = p->next) {
        if (is_file_param(st, p->string, NULL)) continue;
        const cJSON *old = cJSON_GetObjectItemCaseSensitive(pp, p->string);
        if (same_json(old, p)) continue;
        char a[160], b[160];
        uf_plan_format_value(old, a, sizeof a);
        uf_plan_format_value(p, b, sizeof b);
        add_reason(&r, "param '%s' changed %s → %s", p->string, a, b);
    }
    const cJSON *pf = cJSON_GetObjectItemCaseSensitive(prev, "files");
    for (size_t i = 0; i < st->n_file_params; i++) {
        if (zero_hash(&file_hashes[i]) && !cJSON_GetObjectItemCaseSensitive(pf, st->file_params[i])) continue;
        if (hash_differs(pf, st->file_params[i], &file_hashes[i]))
            add_reason(&r, "input file '%s' changed", st->file_params[i]);
    }
    const cJSON *pi = cJSON_GetObjectItemCaseSensitive(prev, "inputs");
    for (size_t i = 0; i < st->n_inputs; i++)
        if (hash_differs(pi, st->inputs[i].port, &in_hashes[i]))
            add_reason(&r, "input '%s' changed (from stage '%s')", st->inputs[i].port, st->inputs[i].from_stage);
    if (!r.len) add_reason(&r, "no cached result");
}

cJSON *uf_plan_state_entry(const uf_wf_stage *st, const uf_hash *key, const uf_hash *file_hashes,
                           const uf_hash *in_hashes) {
    cJSON *e = cJSON_CreateObject();
    if (!e) return NULL;
    char hex[65];
    cJSON_AddStringToObject(e, "run", st->def->name);
    cJSON_AddNumberToObject(e, "version", st->def->version);
    uf_hash_hex(key, hex);
    cJSON_AddStringToObject(e, "key", hex);
    cJSON_AddItemToObject(e, "params", cJSON_Duplicate(st->params, 1));
    cJSON *files = cJSON_AddObjectToObject(e, "files");
    for (size_t i = 0; i < st->n_file_params; i++) {
        if (zero_hash(&file_hashes[i])) continue;
        uf_hash_hex(&file_hashes[i], hex);
        cJSON_AddStringToObject(files, st->file_params[i], hex);
    }
    cJSON *inputs = cJSON_AddObjectToObject(e, "inputs");
    for (size_t i = 0; i < st->n_inputs; i++) {
        uf_hash_hex(&in_hashes[i], hex);
        cJSON_AddStringToObject(inputs, st->inputs[i].port, hex);
    }
    return e;
}

void uf_plan_workflow_id(const uf_workflow *wf, char *out, size_t n) {
    uf_hash h;
    char hex[65], name[64];
    uf_hash_bytes(wf->path, strlen(wf->path), &h);
    uf_hash_hex(&h, hex);
    size_t k = 0;
    for (const char *s = wf->name && wf->name[0] ? wf->name : "workflow"; *s && k + 1 < sizeof name; s++)
        name[k++] = (char)((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
                                   *s == '-' || *s == '_' ? *s : '_');
    name[k] = '\0';
    snprintf(out, n, "%s-%.12s", name, hex);
}
