/* engine/schema.c: compile a stage's JSON-Schema-subset text; check YAML params against it.
 *
 * Compilation turns the schema into an array of properties with their type set as a bit
 * mask and their bounds as plain doubles, so checking a stage's params is a few compares
 * per value.  A workflow of thousands of stages compiles each distinct schema once (the
 * loader caches them per stage type).
 */
#include "engine/schema.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/lexpath.h"
#include "engine/spell.h"

enum { T_NULL = 1, T_BOOL = 2, T_INT = 4, T_NUM = 8, T_STR = 16, T_ARR = 32 };

typedef struct prop {
    const char *name;        /* borrowed from the schema's cJSON */
    unsigned types;
    struct prop *items;      /* element schema of an array, or NULL */
    const cJSON *def, *enumv;
    double min, max, xmin, xmax;
    int has_min, has_max, has_xmin, has_xmax;
    int min_items, max_items; /* -1: unbounded */
    int input_file;
} prop;

struct uf_schema {
    char *stage;
    cJSON *root;
    prop *props;
    size_t n;
    int *required; /* per property */
};

/* ---- compile --------------------------------------------------------------------------- */
static int bad(uf_error *err, const char *stage, const char *what) {
    return UF_ERR(err, UF_EINTERNAL, NULL, "schema of '%s' is invalid: %s", stage, what);
}

static unsigned type_bit(const char *t) {
    static const struct { const char *name; unsigned bit; } kTypes[] = {
        {"null", T_NULL}, {"boolean", T_BOOL}, {"integer", T_INT},
        {"number", T_NUM}, {"string", T_STR}, {"array", T_ARR},
    };
    for (size_t i = 0; i < sizeof kTypes / sizeof kTypes[0]; i++)
        if (strcmp(t, kTypes[i].name) == 0) return kTypes[i].bit;
    return 0;
}

static int json_fits(const prop *p, const cJSON *v) {
    if (cJSON_IsNull(v)) return (p->types & T_NULL) != 0;
    if (cJSON_IsBool(v)) return (p->types & T_BOOL) != 0;
    if (cJSON_IsString(v)) return (p->types & T_STR) != 0;
    if (cJSON_IsNumber(v))
        return (p->types & T_NUM) || ((p->types & T_INT) && v->valuedouble == floor(v->valuedouble));
    if (cJSON_IsArray(v) && (p->types & T_ARR)) {
        for (const cJSON *e = v->child; e; e = e->next)
            if (p->items && !json_fits(p->items, e)) return 0;
        return 1;
    }
    return 0;
}

static int compile_prop(prop *p, const cJSON *j, const char *stage, uf_error *err) {
    static const char *const kKeys[] = {"type", "default", "minimum", "maximum", "exclusiveMinimum",
                                        "exclusiveMaximum", "enum", "items", "minItems", "maxItems",
                                        "description", "format", "title", NULL};
    char what[200];
    if (!cJSON_IsObject(j)) return bad(err, stage, "a property is not an object");
    p->min_items = p->max_items = -1;
    for (const cJSON *k = j->child; k; k = k->next) {
        size_t i = 0;
        while (kKeys[i] && strcmp(kKeys[i], k->string) != 0) i++;
        if (!kKeys[i]) {
            snprintf(what, sizeof what, "unsupported keyword '%s' in '%s'", k->string, p->name);
            return bad(err, stage, what);
        }
    }
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(j, "type");
    if (cJSON_IsString(t)) p->types = type_bit(t->valuestring);
    for (const cJSON *e = cJSON_IsArray(t) ? t->child : NULL; e; e = e->next) {
        unsigned b = cJSON_IsString(e) ? type_bit(e->valuestring) : 0;
        p->types |= b ? b : 1u << 30;
    }
    if (!p->types || (p->types & (1u << 30))) {
        snprintf(what, sizeof what, "missing or unknown type of '%s'", p->name);
        return bad(err, stage, what);
    }
    struct { const char *key; double *v; int *has; } bounds[] = {
        {"minimum", &p->min, &p->has_min}, {"maximum", &p->max, &p->has_max},
        {"exclusiveMinimum", &p->xmin, &p->has_xmin}, {"exclusiveMaximum", &p->xmax, &p->has_xmax},
    };
    for (size_t i = 0; i < 4; i++) {
        const cJSON *b = cJSON_GetObjectItemCaseSensitive(j, bounds[i].key);
        if (!b) continue;
        if (!cJSON_IsNumber(b)) return bad(err, stage, "a bound is not a number");
        *bounds[i].v = b->valuedouble, *bounds[i].has = 1;
    }
    const cJSON *mi = cJSON_GetObjectItemCaseSensitive(j, "minItems");
    const cJSON *ma = cJSON_GetObjectItemCaseSensitive(j, "maxItems");
    if (cJSON_IsNumber(mi)) p->min_items = mi->valueint;
    if (cJSON_IsNumber(ma)) p->max_items = ma->valueint;
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(j, "items");
    if (items) {
        p->items = calloc(1, sizeof *p->items);
        if (!p->items) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        p->items->name = p->name;
        int rc = compile_prop(p->items, items, stage, err);
        if (rc) return rc;
    }
    p->enumv = cJSON_GetObjectItemCaseSensitive(j, "enum");
    if (p->enumv && (!cJSON_IsArray(p->enumv) || !p->enumv->child))
        return bad(err, stage, "an enum is not a non-empty array");
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(j, "format");
    p->input_file = cJSON_IsString(f) && strcmp(f->valuestring, "input-file") == 0;
    if (p->input_file && !(p->types & T_STR)) return bad(err, stage, "an input-file is not a string");
    p->def = cJSON_GetObjectItemCaseSensitive(j, "default");
    if (p->def && !json_fits(p, p->def)) {
        snprintf(what, sizeof what, "the default of '%s' does not match its type", p->name);
        return bad(err, stage, what);
    }
    return 0;
}

uf_schema *uf_schema_compile(const char *stage_name, const char *json, uf_error *err) {
    /* version, summary, inputs and outputs describe the stage, not its params: the stage
     * table is generated from them (stages/table_gen.c checks them); ignored here */
    static const char *const kTop[] = {"$schema", "$id", "title", "description", "type",
                                       "properties", "required", "additionalProperties",
                                       "version", "summary", "inputs", "outputs", "resources", NULL};
    uf_schema *s = calloc(1, sizeof *s);
    if (!s || !(s->stage = strdup(stage_name))) {
        free(s);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        return NULL;
    }
    int rc = 0;
    s->root = cJSON_Parse(json);
    if (!cJSON_IsObject(s->root)) rc = bad(err, stage_name, "not a json object");
    for (const cJSON *k = s->root ? s->root->child : NULL; !rc && k; k = k->next) {
        size_t i = 0;
        while (kTop[i] && strcmp(kTop[i], k->string) != 0) i++;
        if (!kTop[i]) rc = bad(err, stage_name, "unsupported top-level keyword");
    }
    const cJSON *ap = rc ? NULL : cJSON_GetObjectItemCaseSensitive(s->root, "additionalProperties");
    if (ap && !cJSON_IsFalse(ap)) rc = bad(err, stage_name, "additionalProperties must be false");
    const cJSON *props = rc ? NULL : cJSON_GetObjectItemCaseSensitive(s->root, "properties");
    if (props && !cJSON_IsObject(props)) rc = bad(err, stage_name, "properties is not an object");
    size_t n = 0;
    for (const cJSON *p = props ? props->child : NULL; p; p = p->next) n++;
    if (!rc && (!(s->props = calloc(n + 1, sizeof *s->props)) || !(s->required = calloc(n + 1, sizeof(int)))))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (const cJSON *p = props ? props->child : NULL; !rc && p; p = p->next) {
        s->props[s->n].name = p->string;
        rc = compile_prop(&s->props[s->n++], p, stage_name, err);
    }
    const cJSON *req = rc ? NULL : cJSON_GetObjectItemCaseSensitive(s->root, "required");
    for (const cJSON *r = cJSON_IsArray(req) ? req->child : NULL; !rc && r; r = r->next) {
        long i = cJSON_IsString(r) ? uf_schema_find(s, r->valuestring) : -1;
        if (i < 0) rc = bad(err, stage_name, "'required' names an unknown property");
        else s->required[i] = 1;
    }
    if (rc) {
        uf_schema_free(s);
        return NULL;
    }
    return s;
}

static void free_items(prop *p) {
    if (!p) return;
    free_items(p->items);
    free(p->items);
}

void uf_schema_free(uf_schema *s) {
    if (!s) return;
    for (size_t i = 0; s->props && i < s->n; i++) free_items(&s->props[i]);
    free(s->props);
    free(s->required);
    cJSON_Delete(s->root);
    free(s->stage);
    free(s);
}

size_t uf_schema_count(const uf_schema *s) { return s->n; }
const char *uf_schema_name(const uf_schema *s, size_t i) { return s->props[i].name; }
int uf_schema_is_input_file(const uf_schema *s, size_t i) { return s->props[i].input_file; }

long uf_schema_find(const uf_schema *s, const char *name) {
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->props[i].name, name) == 0) return (long)i;
    return -1;
}

/* ---- check ----------------------------------------------------------------------------- */
/* Shortest "%g" text that reads back as v. */
static const char *num_text(double v, char buf[40]) {
    if (v == (double)(long long)v && fabs(v) < 1e15) {
        snprintf(buf, 40, "%lld", (long long)v);
        return buf;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, 40, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) break;
    }
    return buf;
}

static const char *types_text(unsigned t, char *buf, size_t size) {
    static const struct { unsigned bit; const char *text; } kNames[] = {
        {T_INT, "an integer"}, {T_NUM, "a number"}, {T_BOOL, "a boolean"},
        {T_STR, "a string"},   {T_ARR, "a list"},   {T_NULL, "null"},
    };
    buf[0] = '\0';
    if ((t & T_INT) && (t & T_NUM)) t &= ~(unsigned)T_INT;
    for (size_t i = 0; i < sizeof kNames / sizeof kNames[0]; i++)
        if (t & kNames[i].bit) {
            if (buf[0]) strncat(buf, " or ", size - strlen(buf) - 1);
            strncat(buf, kNames[i].text, size - strlen(buf) - 1);
        }
    return buf;
}

static int type_error(const prop *p, const uf_ynode *n, const char *label, uf_error *err) {
    char want[80];
    types_text(p->types, want, sizeof want);
    if (n->kind != UF_YSCALAR)
        return uf_ynode_fail(err, n, "expected %s for '%s', got %s", want, label, uf_ynode_describe(n));
    if (!n->plain && !n->tagged)
        return uf_ynode_fail(err, n, "expected %s for '%s', got the string '%s'", want, label, n->text);
    if (n->len == 0 && uf_ynode_type(n) == UF_SNULL)
        return uf_ynode_fail(err, n, "expected %s for '%s', got an empty value", want, label);
    uf_ynode_fail(err, n, "expected %s for '%s', got '%s'", want, label, n->text);
    if (p->types & T_STR) uf_error_hint(err, "quote it to pass it as a string: \"%s\"", n->text);
    return UF_EINVAL;
}

static int check_enum(const prop *p, const cJSON *v, const uf_ynode *n, const char *label, uf_error *err) {
    for (const cJSON *e = p->enumv->child; e; e = e->next)
        if (cJSON_Compare(v, e, 1)) return 0;
    char list[300] = "", one[80];
    const char *strs[64];
    size_t ns = 0;
    for (const cJSON *e = p->enumv->child; e; e = e->next) {
        char *txt = cJSON_IsString(e) ? NULL : cJSON_PrintUnformatted(e);
        snprintf(one, sizeof one, "%s'%s'", list[0] ? ", " : "", txt ? txt : e->valuestring);
        free(txt);
        strncat(list, one, sizeof list - strlen(list) - 1);
        if (cJSON_IsString(e) && ns < 64) strs[ns++] = e->valuestring;
    }
    uf_ynode_fail(err, n, "expected one of %s for '%s', got '%s'", list, label,
                  n->kind == UF_YSCALAR ? n->text : "...");
    const char *best = cJSON_IsString(v) ? uf_spell_closest(v->valuestring, strs, ns) : NULL;
    if (best) uf_error_hint(err, "did you mean '%s'?", best);
    return UF_EINVAL;
}

static int check_range(const prop *p, double v, const uf_ynode *n, const char *label, uf_error *err) {
    char b[40];
    if (p->has_min && !(v >= p->min))
        return uf_ynode_fail(err, n, "'%s' must be at least %s, got '%s'", label, num_text(p->min, b), n->text);
    if (p->has_max && !(v <= p->max))
        return uf_ynode_fail(err, n, "'%s' must be at most %s, got '%s'", label, num_text(p->max, b), n->text);
    if (p->has_xmin && !(v > p->xmin))
        return uf_ynode_fail(err, n, "'%s' must be greater than %s, got '%s'", label, num_text(p->xmin, b), n->text);
    if (p->has_xmax && !(v < p->xmax))
        return uf_ynode_fail(err, n, "'%s' must be less than %s, got '%s'", label, num_text(p->xmax, b), n->text);
    return 0;
}

/* Converts node n to the JSON value of property p; NULL with err set. */
static cJSON *convert(const prop *p, const uf_ynode *n, const char *label, uf_error *err) {
    cJSON *v = NULL;
    if (n->kind == UF_YSEQ && (p->types & T_ARR)) {
        int lo = p->min_items >= 0 && n->n < (size_t)p->min_items;
        int hi = p->max_items >= 0 && n->n > (size_t)p->max_items;
        if (lo || hi) {
            const char *how = p->min_items == p->max_items ? "" : lo ? "at least " : "at most ";
            uf_ynode_fail(err, n, "expected %s%d items for '%s', got %u", how, lo ? p->min_items : p->max_items,
                          label, n->n);
            return NULL;
        }
        v = cJSON_CreateArray();
        for (size_t i = 0; v && i < n->n; i++) {
            char sub[160];
            snprintf(sub, sizeof sub, "%s[%zu]", label, i);
            cJSON *e = p->items ? convert(p->items, n->items[i], sub, err) : NULL;
            if (!p->items) { /* untyped list: scalars by their own type */
                prop any = {.types = T_NULL | T_BOOL | T_NUM | T_STR | T_ARR};
                e = convert(&any, n->items[i], sub, err);
            }
            if (!e) return cJSON_Delete(v), NULL;
            cJSON_AddItemToArray(v, e);
        }
    } else if (n->kind != UF_YSCALAR) {
        type_error(p, n, label, err);
        return NULL;
    } else {
        switch (uf_ynode_type(n)) {
        case UF_SNULL: if (p->types & T_NULL) v = cJSON_CreateNull(); break;
        case UF_SBOOL: if (p->types & T_BOOL) v = cJSON_CreateBool(n->text[0] == 't' || n->text[0] == 'T'); break;
        case UF_SINT:
            if (p->types & (T_INT | T_NUM)) {
                double d = uf_scalar_number(n->text);
                if (fabs(d) > 9007199254740992.0) {
                    uf_ynode_fail(err, n, "integer '%s' for '%s' is too large", n->text, label);
                    return NULL;
                }
                v = cJSON_CreateNumber(d);
            }
            break;
        case UF_SFLOAT:
            if (p->types & T_NUM) {
                double d = uf_scalar_number(n->text);
                if (!isfinite(d)) {
                    uf_ynode_fail(err, n, "expected a finite number for '%s', got '%s'", label, n->text);
                    return NULL;
                }
                v = cJSON_CreateNumber(d);
            }
            break;
        case UF_SSTR: if (p->types & T_STR) v = cJSON_CreateString(n->text); break;
        }
        if (!v) {
            type_error(p, n, label, err);
            return NULL;
        }
        if (cJSON_IsNumber(v) && check_range(p, v->valuedouble, n, label, err)) return cJSON_Delete(v), NULL;
    }
    if (v && p->enumv && check_enum(p, v, n, label, err)) return cJSON_Delete(v), NULL;
    if (!v) UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    return v;
}

/* Makes the input-file string in v absolute against dir and checks it is a regular file. */
static int resolve_file(cJSON **v, const uf_ynode *n, const char *label, const char *dir, uf_error *err) {
    if (!cJSON_IsString(*v)) return 0;
    char *abs = uf_path_absolute(dir, (*v)->valuestring);
    if (!abs) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    struct stat st;
    int rc = 0;
    if (stat(abs, &st) != 0)
        rc = errno == ENOENT ? uf_ynode_fail(err, n, "file '%s' for '%s' not found", abs, label)
                             : uf_ynode_fail(err, n, "cannot read '%s' for '%s': %s", abs, label, strerror(errno));
    else if (!S_ISREG(st.st_mode))
        rc = uf_ynode_fail(err, n, "'%s' for '%s' is not a regular file", abs, label);
    if (!rc) {
        cJSON_Delete(*v);
        if (!(*v = cJSON_CreateString(abs))) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    }
    free(abs);
    return rc;
}

static int unknown_param(const uf_schema *s, const uf_ynode *key, uf_error *err) {
    if (s->n == 0) return uf_ynode_fail(err, key, "'%s' takes no parameters, got '%s'", s->stage, key->text);
    uf_ynode_fail(err, key, "'%s' has no parameter '%s'", s->stage, key->text);
    const char **names = malloc(s->n * sizeof *names);
    if (!names) return UF_EINVAL;
    for (size_t i = 0; i < s->n; i++) names[i] = s->props[i].name;
    const char *best = uf_spell_closest(key->text, names, s->n);
    char list[256];
    if (best) uf_error_hint(err, "did you mean '%s'?", best);
    else uf_error_hint(err, "its parameters are %s", uf_spell_list(names, s->n, list, sizeof list));
    free(names);
    return UF_EINVAL;
}

cJSON *uf_schema_apply(const uf_schema *s, const uf_ynode *params, const uf_ynode *at,
                       const char *dir, uf_error *err) {
    cJSON **vals = calloc(s->n + 1, sizeof *vals);
    cJSON *out = vals ? cJSON_CreateObject() : NULL;
    int rc = out ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (size_t i = 0; !rc && params && i < params->n; i++) { /* given values, in file order */
        const uf_ypair *pr = &params->pairs[i];
        long k = uf_schema_find(s, pr->key->text);
        if (k < 0) { rc = unknown_param(s, pr->key, err); break; }
        if (!(vals[k] = convert(&s->props[k], pr->value, pr->key->text, err))) { rc = err->code; break; }
        if (s->props[k].input_file) rc = resolve_file(&vals[k], pr->value, pr->key->text, dir, err);
    }
    for (size_t k = 0; !rc && k < s->n; k++) { /* the rest, in schema order */
        const prop *p = &s->props[k];
        if (!vals[k] && s->required[k]) {
            rc = uf_ynode_fail(err, at, "missing required parameter '%s' of '%s'", p->name, s->stage);
            break;
        }
        if (!vals[k]) {
            vals[k] = p->def ? cJSON_Duplicate(p->def, 1) : cJSON_CreateNull();
            if (!vals[k]) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); break; }
            if (p->input_file) rc = resolve_file(&vals[k], at, p->name, dir, err);
        }
    }
    for (size_t k = 0; !rc && k < s->n; k++) {
        cJSON_AddItemToObject(out, s->props[k].name, vals[k]);
        vals[k] = NULL;
    }
    for (size_t k = 0; vals && k < s->n; k++) cJSON_Delete(vals[k]);
    free(vals);
    if (rc) {
        cJSON_Delete(out);
        return NULL;
    }
    return out;
}
