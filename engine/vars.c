/* engine/vars.c: var resolution (depth-first with a path, for cycle messages) and
 * `${name}` substitution. */
#include "engine/vars.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/spell.h"
#include "engine/strmap.h"

typedef struct var {
    const char *name;
    uf_ynode *value;
    const uf_ynode *key; /* NULL for a var new in an override */
    int state;           /* 0 unresolved, 1 resolving, 2 resolved */
} var;

struct uf_vars {
    var *v;
    size_t n;
    uf_strmap index;
    size_t *path, depth; /* the chain being resolved */
};

/* A growable text buffer on malloc. */
typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

static int put(buf *b, const char *s, size_t n) {
    if (b->n + n + 1 > b->cap) {
        size_t c = b->cap ? b->cap : 64;
        while (c < b->n + n + 1) c *= 2;
        char *np = realloc(b->p, c);
        if (!np) return -1;
        b->p = np, b->cap = c;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
    return 0;
}

static int valid_name(const char *s) {
    if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || *s == '_')) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '_'))
            return 0;
    return 1;
}

static int resolve(uf_vars *vs, size_t i, uf_arena *arena, uf_error *err);
static cJSON *var_json(const uf_ynode *n);

static int unknown_var(const uf_vars *vs, const uf_ynode *n, size_t at, const char *name, uf_error *err) {
    uf_ynode_fail_at(err, n, at, "unknown var '%s'", name);
    const char **names = malloc((vs->n + 1) * sizeof *names);
    if (names) {
        for (size_t i = 0; i < vs->n; i++) names[i] = vs->v[i].name;
        const char *best = uf_spell_closest(name, names, vs->n);
        if (best) uf_error_hint(err, "did you mean '%s'?", best);
        free(names);
    }
    return UF_EINVAL;
}

/* Substitutes one scalar.  `vs_mut` is non-NULL while resolving vars (referenced vars are
 * resolved on demand); afterwards every var is resolved and lookups are read-only. */
static int expand(const uf_vars *vs, uf_vars *vs_mut, uf_ynode *n, uf_arena *arena, uf_error *err) {
    if (n->substituted) return 0;
    n->substituted = 1;
    if (!memchr(n->text, '$', n->len)) return 0;
    buf out = {0};
    const char *s = n->text;
    int rc = 0;
    for (size_t i = 0; i < n->len && !rc;) {
        const char *d = memchr(s + i, '$', n->len - i);
        size_t stop = d ? (size_t)(d - s) : n->len;
        if (put(&out, s + i, stop - i) != 0) { rc = UF_ENOMEM; break; }
        i = stop;
        if (i >= n->len) break;
        if (s[i + 1] == '$' && s[i + 2] == '{') { /* $${ → ${ */
            if (put(&out, "${", 2) != 0) rc = UF_ENOMEM;
            i += 3;
            continue;
        }
        if (s[i + 1] != '{') {
            if (put(&out, "$", 1) != 0) rc = UF_ENOMEM;
            i++;
            continue;
        }
        const char *close = memchr(s + i, '}', n->len - i);
        if (!close) { rc = uf_ynode_fail_at(err, n, i, "unterminated '${' in '%s'", s); break; }
        size_t nlen = (size_t)(close - (s + i + 2));
        char name[128];
        if (nlen == 0 || nlen >= sizeof name) {
            rc = uf_ynode_fail_at(err, n, i, nlen ? "var name too long in '%s'" : "empty var name in '%s'", s);
            break;
        }
        memcpy(name, s + i + 2, nlen);
        name[nlen] = '\0';
        char *mod = strchr(name, ':'); /* ${name:stem} / ${name:basename} / ${name:min} / ${name:max} */
        if (mod) *mod++ = '\0';
        const int extreme = mod && (!strcmp(mod, "min") || !strcmp(mod, "max"));
        if (mod && strcmp(mod, "stem") != 0 && strcmp(mod, "basename") != 0 && !extreme) {
            rc = uf_ynode_fail_at(err, n, i, "unknown var modifier ':%s' in '%s'", mod, s);
            uf_error_hint(err, "the modifiers are ':stem' (file name without folder and extension), ':basename', "
                          "':min' and ':max' (the smallest or largest number of a list)");
            break;
        }
        size_t k;
        if (!uf_strmap_get(&vs->index, name, &k)) { rc = unknown_var(vs, n, i, name, err); break; }
        if (vs_mut && (rc = resolve(vs_mut, k, arena, err)) != 0) break;
        const uf_ynode *val = vs->v[k].value;
        const int whole = i == 0 && nlen + 3 == n->len;
        if (extreme) { /* the smallest (largest) number of a list, or the scalar itself */
            const uf_ynode *pick = val;
            for (unsigned q = 0; val->kind == UF_YSEQ && q < val->n; q++) {
                const uf_ynode *e = val->items[q];
                uf_scalar_type t = uf_ynode_type(e);
                if (t != UF_SINT && t != UF_SFLOAT) {
                    rc = uf_ynode_fail_at(err, n, i, "':%s' of var '%s' needs a list of numbers", mod, name);
                    break;
                }
                double x = uf_scalar_number(e->text), y = q ? uf_scalar_number(pick->text) : 0;
                if (q == 0 || (!strcmp(mod, "min") ? x < y : x > y)) pick = e;
            }
            if (rc) break;
            if (val->kind == UF_YSEQ && val->n == 0) {
                rc = uf_ynode_fail_at(err, n, i, "':%s' of var '%s': the list is empty", mod, name);
                break;
            }
            val = pick;
            mod = NULL; /* from here on, as ${name} of that number */
        }
        if (val->kind == UF_YSEQ) {
            if (mod || !whole) {
                rc = uf_ynode_fail_at(err, n, i, "var '%s' is a list: use it as a whole value (\"${%s}\") or "
                                      "as ${%s:min} or ${%s:max}", name, name, name, name);
                break;
            }
            n->kind = UF_YSEQ, n->items = val->items, n->n = val->n; /* the list itself */
            n->text = val->text, n->len = val->len, n->exact_cols = 0;
            free(out.p);
            return 0;
        }
        if (mod) { /* a string derived from the value's last path component */
            const char *t = val->text, *e = val->text + val->len, *base = t;
            for (const char *q = t; q < e; q++)
                if (*q == '/') base = q + 1;
            const char *end = e;
            if (strcmp(mod, "stem") == 0)
                for (const char *q = e; q > base + 1; q--)
                    if (q[-1] == '.') { end = q - 1; break; }
            if (put(&out, base, (size_t)(end - base)) != 0) rc = UF_ENOMEM;
            i += nlen + 3;
            if (i == nlen + 3 && i == n->len) n->plain = 0; /* the whole scalar: a string */
            continue;
        }
        if (whole) { /* the whole scalar: take value and type */
            n->text = val->text, n->len = val->len, n->plain = val->plain;
            n->tagged = val->tagged, n->tag_type = val->tag_type, n->exact_cols = 0;
            free(out.p);
            return 0;
        }
        if (put(&out, val->text, val->len) != 0) rc = UF_ENOMEM;
        i += nlen + 3;
    }
    if (!rc) {
        char *t = uf_arena_strndup(arena, out.p ? out.p : "", out.n);
        if (!t) rc = UF_ENOMEM;
        else n->text = t, n->len = out.n, n->exact_cols = 0;
    }
    free(out.p);
    if (rc == UF_ENOMEM) UF_ERR(err, UF_ENOMEM, NULL, "out of memory while substituting vars");
    return rc;
}

static int resolve(uf_vars *vs, size_t i, uf_arena *arena, uf_error *err) {
    var *v = &vs->v[i];
    if (v->state == 2) return 0;
    if (v->state == 1) { /* the chain from i's first appearance back to i is the cycle */
        char msg[400] = "var cycle: ";
        size_t start = 0;
        while (vs->path[start] != i) start++;
        for (size_t k = start; k < vs->depth; k++) {
            strncat(msg, vs->v[vs->path[k]].name, sizeof msg - strlen(msg) - 1);
            strncat(msg, " -> ", sizeof msg - strlen(msg) - 1);
        }
        strncat(msg, v->name, sizeof msg - strlen(msg) - 1);
        return uf_ynode_fail(err, v->key ? v->key : v->value, "%s", msg);
    }
    v->state = 1;
    vs->path[vs->depth++] = i;
    int rc = 0;
    if (v->value->kind == UF_YSEQ)
        for (unsigned q = 0; !rc && q < v->value->n; q++) {
            rc = expand(vs, vs, v->value->items[q], arena, err);
            if (!rc && v->value->items[q]->kind != UF_YSCALAR)
                rc = uf_ynode_fail(err, v->value->items[q], "var '%s' is a list: its items cannot be lists", v->name);
        }
    else
        rc = expand(vs, vs, v->value, arena, err);
    vs->depth--;
    v->state = 2;
    return rc;
}

static int add_var(uf_vars *vs, const char *name, const uf_ynode *key, uf_ynode *value, uf_error *err) {
    int flat = value->kind == UF_YSEQ;
    for (unsigned q = 0; flat && q < value->n; q++) flat = value->items[q]->kind == UF_YSCALAR;
    if (value->kind != UF_YSCALAR && !flat)
        return uf_ynode_fail(err, value, "expected a scalar or a list of scalars for var '%s', got %s", name,
                             uf_ynode_describe(value));
    size_t old;
    int put_rc = uf_strmap_put(&vs->index, name, vs->n, &old);
    if (put_rc < 0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (put_rc == 0) { /* an override replaces the file's value */
        vs->v[old].value = value;
        return 0;
    }
    vs->v[vs->n++] = (var){name, value, key, 0};
    return 0;
}

static int add_override(uf_vars *vs, const char *spec, uf_arena *arena, uf_error *err) {
    char *origin = uf_arena_alloc(arena, strlen(spec) + 7);
    if (!origin) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    strcpy(origin, "--var "), strcat(origin, spec);
    const char *eq = strchr(spec, '=');
    char *name = eq ? uf_arena_strndup(arena, spec, (size_t)(eq - spec)) : NULL;
    if (!eq || !valid_name(name)) {
        UF_ERR(err, UF_EINVAL, NULL, "expected NAME=VALUE with NAME of letters, digits and '_'");
        uf_error_context(err, "in override '%s'", origin);
        return UF_EINVAL;
    }
    uf_ynode *value = uf_ydoc_parse(eq + 1, strlen(eq + 1), NULL, origin, arena, err);
    if (!value) return err->code;
    return add_var(vs, name, NULL, value, err);
}

uf_vars *uf_vars_new(uf_ynode *map, const char *const *overrides, size_t n_overrides,
                     uf_arena *arena, uf_error *err) {
    uf_vars *vs = calloc(1, sizeof *vs);
    size_t cap = (map ? map->n : 0) + n_overrides + 1;
    if (!vs || !(vs->v = calloc(cap, sizeof *vs->v)) || !(vs->path = calloc(cap, sizeof *vs->path)) ||
        uf_strmap_init(&vs->index, cap) != 0) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        uf_vars_free(vs);
        return NULL;
    }
    int rc = 0;
    if (map && map->kind != UF_YMAP && !(map->kind == UF_YSCALAR && uf_ynode_type(map) == UF_SNULL))
        rc = uf_ynode_fail(err, map, "expected a mapping for 'vars', got %s", uf_ynode_describe(map));
    for (size_t i = 0; !rc && map && map->kind == UF_YMAP && i < map->n; i++) {
        const uf_ynode *key = map->pairs[i].key;
        if (!valid_name(key->text))
            rc = uf_ynode_fail(err, key, "invalid var name '%s': expected letters, digits and '_'", key->text);
        else
            rc = add_var(vs, key->text, key, map->pairs[i].value, err);
    }
    for (size_t i = 0; !rc && i < n_overrides; i++) rc = add_override(vs, overrides[i], arena, err);
    for (size_t i = 0; !rc && i < vs->n; i++) rc = resolve(vs, i, arena, err);
    if (rc) {
        uf_vars_free(vs);
        return NULL;
    }
    return vs;
}

void uf_vars_free(uf_vars *v) {
    if (!v) return;
    uf_strmap_free(&v->index);
    free(v->v);
    free(v->path);
    free(v);
}

int uf_vars_substitute(const uf_vars *v, uf_ynode *node, uf_arena *arena, uf_error *err) {
    if (!node) return 0;
    switch (node->kind) {
    case UF_YSCALAR: return expand(v, NULL, node, arena, err);
    case UF_YMAP:
        for (size_t i = 0; i < node->n; i++) {
            int rc = uf_vars_substitute(v, node->pairs[i].value, arena, err);
            if (rc) return rc;
        }
        return 0;
    case UF_YSEQ:
        for (size_t i = 0; i < node->n; i++) {
            int rc = uf_vars_substitute(v, node->items[i], arena, err);
            if (rc) return rc;
        }
        return 0;
    }
    return 0;
}

cJSON *uf_vars_json(const uf_vars *v) {
    cJSON *o = cJSON_CreateObject();
    for (size_t i = 0; o && i < v->n; i++) {
        cJSON *x = var_json(v->v[i].value);
        if (!x || !cJSON_AddItemToObject(o, v->v[i].name, x)) {
            cJSON_Delete(x);
            cJSON_Delete(o);
            return NULL;
        }
    }
    return o;
}

static cJSON *scalar_json(const uf_ynode *n) {
    cJSON *x = NULL;
    switch (uf_ynode_type(n)) {
    case UF_SNULL: x = cJSON_CreateNull(); break;
    case UF_SBOOL: x = cJSON_CreateBool(n->text[0] == 't' || n->text[0] == 'T'); break;
    case UF_SINT:
    case UF_SFLOAT: {
        double d = uf_scalar_number(n->text);
        x = isfinite(d) ? cJSON_CreateNumber(d) : cJSON_CreateString(n->text);
        break;
    }
    case UF_SSTR: x = cJSON_CreateString(n->text); break;
    }
    return x;
}

/* A var's value as JSON: a scalar typed, a list as an array of them. */
static cJSON *var_json(const uf_ynode *n) {
    if (n->kind != UF_YSEQ) return scalar_json(n);
    cJSON *a = cJSON_CreateArray();
    for (unsigned q = 0; a && q < n->n; q++) {
        cJSON *x = scalar_json(n->items[q]);
        if (!x || !cJSON_AddItemToArray(a, x)) {
            cJSON_Delete(x);
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}
