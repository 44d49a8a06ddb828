/* engine/wf_stage.c: one `stages:` entry → uf_wf_stage.
 *
 * The stage's keys are checked first, then run, inputs, params (in the order written),
 * publish, timeout and resources; the first problem wins.  Strings are copied into the
 * workflow's arena; the params object is the stage's own cJSON tree.
 */
#include "engine/wf_stage.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/lexpath.h"
#include "engine/schema.h"
#include "engine/spell.h"

static const char *const kStageKeys[] = {"run", "inputs", "params", "publish", "timeout", "resources"};
enum { kNumStageKeys = sizeof kStageKeys / sizeof kStageKeys[0] };

int uf_hint_closest(uf_error *err, const char *word, const char *const *cands, size_t n, int list) {
    const char *best = uf_spell_closest(word, cands, n);
    char buf[256];
    if (best) uf_error_hint(err, "did you mean '%s'?", best);
    else if (list && n > 0 && n <= 12) uf_error_hint(err, "expected one of %s", uf_spell_list(cands, n, buf, sizeof buf));
    return UF_EINVAL;
}

int uf_stage_builder_init(uf_stage_builder *b, const uf_registry *reg, uf_arena *arena,
                          const char *dir, const uf_workflow *wf, size_t n_stages, uf_error *err) {
    memset(b, 0, sizeof *b);
    b->reg = reg, b->arena = arena, b->dir = dir, b->wf = wf;
    b->schemas = calloc(reg->n_stages + 1, sizeof *b->schemas);
    if (!b->schemas || uf_strmap_init(&b->published, n_stages) != 0) {
        free(b->schemas);
        b->schemas = NULL;
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    }
    return 0;
}

void uf_stage_builder_free(uf_stage_builder *b) {
    if (!b) return;
    for (size_t i = 0; b->schemas && i < b->reg->n_stages; i++) uf_schema_free(b->schemas[i]);
    free(b->schemas);
    uf_strmap_free(&b->published);
}

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

static int is_null(const uf_ynode *n) { return n->kind == UF_YSCALAR && uf_ynode_type(n) == UF_SNULL; }

/* A mapping (or null/absent = empty): returns 0 and sets *out (NULL for empty). */
static int mapping_of(const uf_ynode *n, const char *what, const uf_ynode **out, uf_error *err) {
    *out = NULL;
    if (!n || is_null(n)) return 0;
    if (n->kind != UF_YMAP)
        return uf_ynode_fail(err, n, "expected a mapping for '%s', got %s", what, uf_ynode_describe(n));
    *out = n;
    return 0;
}

static int string_of(const uf_ynode *n, const char *what, uf_error *err) {
    if (n->kind == UF_YSCALAR && uf_ynode_type(n) != UF_SNULL) return 0;
    return uf_ynode_fail(err, n, "expected a string for '%s', got %s", what, uf_ynode_describe(n));
}

static size_t count_ports(const uf_port *p) {
    size_t n = 0;
    while (p && p[n].name) n++;
    return n;
}

static const uf_port *find_port(const uf_port *p, const char *name) {
    for (; p && p->name; p++)
        if (strcmp(p->name, name) == 0) return p;
    return NULL;
}

/* "'read_mesh' has no output 'mseh'" with a hint among the stage's ports. */
static int no_port(uf_error *err, const uf_ynode *n, size_t offset, const uf_stage *def, const char *kind,
                   const uf_port *ports, const char *name) {
    uf_ynode_fail_at(err, n, offset, "'%s' has no %s '%s'", def->name, kind, name);
    size_t np = count_ports(ports);
    const char **names = malloc((np + 1) * sizeof *names);
    if (!names) return UF_EINVAL;
    for (size_t i = 0; i < np; i++) names[i] = ports[i].name;
    if (np == 0) uf_error_hint(err, "it has no %ss", kind);
    else uf_hint_closest(err, name, names, np, 1);
    free(names);
    return UF_EINVAL;
}

static int build_run(uf_stage_builder *b, uf_wf_stage *st, const uf_ynode *key, const uf_ynode *run, uf_error *err) {
    if (!run) return uf_ynode_fail(err, key, "stage '%s' has no 'run' (the stage type)", st->id);
    int rc = string_of(run, "run", err);
    if (rc) return rc;
    st->def = uf_registry_stage(b->reg, run->text);
    if (!st->def) {
        uf_ynode_fail(err, run, "unknown stage type '%s'", run->text);
        const char **names = malloc((b->reg->n_stages + 1) * sizeof *names);
        if (!names) return UF_EINVAL;
        for (size_t i = 0; i < b->reg->n_stages; i++) names[i] = b->reg->stages[i].name;
        uf_hint_closest(err, run->text, names, b->reg->n_stages, 0);
        free(names);
        return UF_EINVAL;
    }
    st->run = uf_arena_strdup(b->arena, st->def->name);
    return st->run ? 0 : oom(err);
}

static int build_params(uf_stage_builder *b, uf_wf_stage *st, const uf_ynode *key, const uf_ynode *node, uf_error *err) {
    const uf_ynode *params;
    int rc = mapping_of(node, "params", &params, err);
    if (rc) return rc;
    size_t slot = (size_t)(st->def - b->reg->stages);
    if (!b->schemas[slot]) {
        const char *text = uf_registry_schema(b->reg, st->def->name);
        b->schemas[slot] = uf_schema_compile(st->def->name, text ? text : "{}", err);
        if (!b->schemas[slot]) return err->code;
    }
    const uf_schema *s = b->schemas[slot];
    st->params = uf_schema_apply(s, params, key, b->dir, err);
    if (!st->params) return err->code;
    for (size_t i = 0; i < uf_schema_count(s); i++) st->n_file_params += (size_t)uf_schema_is_input_file(s, i);
    if (!st->n_file_params) return 0;
    st->file_params = uf_arena_alloc(b->arena, st->n_file_params * sizeof *st->file_params);
    if (!st->file_params) return oom(err);
    for (size_t i = 0, k = 0; i < uf_schema_count(s); i++)
        if (uf_schema_is_input_file(s, i) && !(st->file_params[k++] = uf_arena_strdup(b->arena, uf_schema_name(s, i))))
            return oom(err);
    return 0;
}

static uf_loc loc_at(const uf_ynode *n, size_t offset) {
    uf_loc loc = n->loc;
    if (n->exact_cols) loc.col += (n->plain ? 0 : 1) + (int)offset;
    return loc;
}

static int build_inputs(uf_stage_builder *b, uf_wf_stage *st, const uf_ynode *node, uf_error *err) {
    const uf_ynode *inputs;
    int rc = mapping_of(node, "inputs", &inputs, err);
    if (rc || !inputs) return rc;
    st->inputs = uf_arena_alloc(b->arena, inputs->n * sizeof *st->inputs);
    if (!st->inputs) return oom(err);
    for (size_t i = 0; i < inputs->n; i++) {
        const uf_ynode *k = inputs->pairs[i].key, *v = inputs->pairs[i].value;
        if (!find_port(st->def->inputs, k->text)) return no_port(err, k, 0, st->def, "input", st->def->inputs, k->text);
        if ((rc = string_of(v, k->text, err))) return rc;
        const char *dot = strchr(v->text, '.');
        if (!dot || dot == v->text || !dot[1] || strchr(dot + 1, '.'))
            return uf_ynode_fail(err, v, "expected 'stage.port' for input '%s', got '%s'", k->text, v->text);
        uf_wf_input *in = &st->inputs[st->n_inputs++];
        size_t ns = (size_t)(dot - v->text);
        in->port = uf_arena_strdup(b->arena, k->text);
        in->from_stage = uf_arena_strndup(b->arena, v->text, ns);
        in->from_port = uf_arena_strdup(b->arena, dot + 1);
        if (!in->port || !in->from_stage || !in->from_port) return oom(err);
        in->from_index = -1;
        in->loc = v->loc, in->port_loc = k->loc, in->from_port_loc = loc_at(v, ns + 1);
    }
    return 0;
}

/* "'.obj', '.ply' or '.off'" */
static void ext_list(const char *const *exts, char *buf, size_t size) {
    buf[0] = '\0';
    for (size_t i = 0; exts && exts[i]; i++) {
        const char *sep = i == 0 ? "" : exts[i + 1] ? ", " : " or ";
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "%s'.%s'", sep, exts[i]);
    }
}

static int check_publish_path(uf_stage_builder *b, const uf_port *port, const uf_ynode *v, char *norm, uf_error *err) {
    const uf_format *fmt = uf_registry_format(b->reg, port->type);
    if (!fmt) return UF_ERR(err, UF_EINTERNAL, NULL, "no format for artifact type '%s'", port->type);
    const char *base = strrchr(norm, '/');
    const char *ext = strrchr(base ? base + 1 : norm, '.');
    for (size_t i = 0; ext && fmt->publish_exts && fmt->publish_exts[i]; i++)
        if (strcmp(ext + 1, fmt->publish_exts[i]) == 0) return 0;
    char list[200], shown[128];
    ext_list(fmt->publish_exts, list, sizeof list);
    return uf_ynode_fail(err, v, "expected a path ending in %s for output '%s' (a %s), got '%s'", list, port->name,
                         port->type, uf_text_short(v->text, shown, sizeof shown));
}

/* A path the file system can take: every name at most NAME_MAX bytes, and the whole, under
 * the results folder, shorter than PATH_MAX. */
static int check_publish_length(uf_stage_builder *b, const uf_ynode *k, const uf_ynode *v, const char *norm,
                                 uf_error *err) {
    char shown[128], name[128];
    for (const char *c = norm; *c;) {
        size_t len = strcspn(c, "/");
        if (len > NAME_MAX) {
            char *comp = strndup(c, len);
            uf_ynode_fail(err, v, "publish path for '%s' is too long: its name '%s' has %zu bytes, at most %d", k->text,
                          comp ? uf_text_short(comp, name, sizeof name) : "?", len, NAME_MAX);
            free(comp);
            return UF_EINVAL;
        }
        c += len + (c[len] == '/');
    }
    size_t total = strlen(b->wf->results_dir) + 1 + strlen(norm);
    if (total >= PATH_MAX)
        return uf_ynode_fail(err, v, "publish path for '%s' is too long: %zu bytes with the results folder, at most %d "
                                     "('%s')", k->text, total, PATH_MAX - 1, uf_text_short(norm, shown, sizeof shown));
    return 0;
}

/* One publish entry: output `k` to the path in scalar `v`. */
static int add_publish(uf_stage_builder *b, uf_wf_stage *st, size_t index, const uf_ynode *k, const uf_port *port,
                       const uf_ynode *v, uf_error *err) {
    int rc = string_of(v, k->text, err);
    if (rc) return rc;
    char *norm = NULL;
    int r = uf_path_relative(v->text, &norm);
    if (r < 0) return oom(err);
    if (r > 0) {
        char shown[128];
        if (v->text[0] == '/')
            return uf_ynode_fail(err, v, "publish path '%s' for '%s' must be relative to the results folder",
                                 uf_text_short(v->text, shown, sizeof shown), k->text);
        return uf_ynode_fail(err, v, "publish path '%s' for '%s' leaves the results folder",
                             uf_text_short(v->text, shown, sizeof shown), k->text);
    }
    rc = check_publish_length(b, k, v, norm, err);
    if (!rc) rc = check_publish_path(b, port, v, norm, err);
    uf_wf_publish *p = &st->publish[st->n_publish++];
    p->port = uf_arena_strdup(b->arena, k->text);
    p->path = rc ? NULL : uf_arena_strdup(b->arena, norm);
    p->loc = v->loc;
    free(norm);
    if (rc) return rc;
    if (!p->port || !p->path) return oom(err);
    size_t other;
    int put = uf_strmap_put(&b->published, p->path, index, &other);
    if (put < 0) return oom(err);
    char shown[128];
    if (put == 0)
        return uf_ynode_fail(err, v, "publish path '%s' is already used by stage '%s'",
                             uf_text_short(p->path, shown, sizeof shown), b->wf->stages[other].id);
    return 0;
}

/* publish: {port: path} or {port: [path, path, ...]} (one output in several formats). */
static int build_publish(uf_stage_builder *b, uf_wf_stage *st, size_t index, const uf_ynode *node, uf_error *err) {
    const uf_ynode *pub;
    int rc = mapping_of(node, "publish", &pub, err);
    if (rc || !pub) return rc;
    size_t total = 0;
    for (size_t i = 0; i < pub->n; i++) {
        const uf_ynode *v = pub->pairs[i].value;
        total += v->kind == UF_YSEQ ? v->n : 1;
    }
    st->publish = uf_arena_alloc(b->arena, (total ? total : 1) * sizeof *st->publish);
    if (!st->publish) return oom(err);
    for (size_t i = 0; i < pub->n; i++) {
        const uf_ynode *k = pub->pairs[i].key, *v = pub->pairs[i].value;
        const uf_port *port = find_port(st->def->outputs, k->text);
        if (!port) return no_port(err, k, 0, st->def, "output", st->def->outputs, k->text);
        if (v->kind == UF_YSEQ) {
            if (v->n == 0) return uf_ynode_fail(err, v, "publish list for '%s' is empty", k->text);
            for (size_t j = 0; j < v->n; j++)
                if ((rc = add_publish(b, st, index, k, port, v->items[j], err))) return rc;
        } else if ((rc = add_publish(b, st, index, k, port, v, err))) {
            return rc;
        }
    }
    return 0;
}

static int build_timeout(uf_wf_stage *st, const uf_ynode *n, uf_error *err) {
    if (!n || is_null(n)) return 0;
    uf_scalar_type t = n->kind == UF_YSCALAR ? uf_ynode_type(n) : UF_SSTR;
    double d = t == UF_SINT || t == UF_SFLOAT ? uf_scalar_number(n->text) : NAN;
    if (n->kind != UF_YSCALAR)
        return uf_ynode_fail(err, n, "expected a number of seconds for 'timeout', got %s", uf_ynode_describe(n));
    if (!isfinite(d))
        return uf_ynode_fail(err, n, "expected a number of seconds for 'timeout', got '%s'", n->text);
    if (d < 0) return uf_ynode_fail(err, n, "'timeout' must be at least 0, got '%s'", n->text);
    st->timeout = d;
    return 0;
}

static int valid_id(const char *s) {
    if (!*s || *s == '-') return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

int uf_wf_stage_build(uf_stage_builder *b, uf_wf_stage *st, size_t index, const uf_ynode *key,
                      const uf_ynode *value, uf_error *err) {
    st->id = key->text; /* arena-owned */
    st->loc = key->loc;
    if (!valid_id(key->text))
        return uf_ynode_fail(err, key, "invalid stage id '%s': expected letters, digits, '_' and '-'", key->text);
    if (value->kind != UF_YMAP)
        return uf_ynode_fail(err, value, "expected a mapping for stage '%s', got %s", key->text, uf_ynode_describe(value));
    const uf_ynode *slots[kNumStageKeys] = {0};
    for (size_t i = 0; i < value->n; i++) {
        const uf_ynode *k = value->pairs[i].key;
        size_t j = 0;
        while (j < kNumStageKeys && strcmp(kStageKeys[j], k->text) != 0) j++;
        if (j == kNumStageKeys) {
            uf_ynode_fail(err, k, "unknown key '%s' in stage '%s'", k->text, key->text);
            return uf_hint_closest(err, k->text, kStageKeys, kNumStageKeys, 1);
        }
        slots[j] = value->pairs[i].value;
    }
    int rc = build_run(b, st, key, slots[0], err);
    if (!rc) rc = build_inputs(b, st, slots[1], err);
    if (!rc) rc = build_params(b, st, key, slots[2], err);
    if (!rc) rc = build_publish(b, st, index, slots[3], err);
    if (!rc) rc = build_timeout(st, slots[4], err);
    if (!rc && slots[5]) { /* engine/resources.h */
        char where[160];
        snprintf(where, sizeof where, "stage '%s'", key->text);
        rc = uf_resources_build(slots[5], where, b->arena, &st->resources, err);
    }
    return rc;
}
