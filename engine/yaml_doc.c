/* engine/yaml_doc.c: libyaml events → a node tree with 1-based line:col marks.
 *
 * One pass over the event stream with a stack of open containers; children collect in
 * growable scratch vectors and are copied into the arena when their container closes, so
 * the tree itself is one allocation region.  Duplicate keys are found when a mapping
 * closes: pairwise for small mappings, by sorting for large ones (a `stages:` mapping of
 * thousands of entries must stay O(n log n)).
 */
#include "engine/yaml_doc.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <yaml.h>

#include "engine/strmap.h"

/* ---- arena ----------------------------------------------------------------------------- */
/* Blocks double from 64 KiB up to 1 MiB and are mapped with MAP_POPULATE where available:
 * a large workflow touches megabytes of nodes once, and faulting them in one page at a time
 * costs more than building them (on a virtual machine, several times more).  Populating is
 * not free either (about 14 us a page here, against 25 us for a fault), so the blocks stop
 * growing at 1 MiB: the last block's unused tail stays small. */
typedef struct block {
    struct block *next;
    size_t used, cap, mapped; /* mapped: bytes from mmap, 0 when from malloc */
    _Alignas(16) unsigned char data[];
} block;

struct uf_arena {
    block *head;
    size_t next_cap;
};

uf_arena *uf_arena_new(void) { return calloc(1, sizeof(uf_arena)); }

void uf_arena_free(uf_arena *a) {
    if (!a) return;
    for (block *b = a->head, *next; b; b = next) {
        next = b->next;
        if (b->mapped) munmap(b, b->mapped);
        else free(b);
    }
    free(a);
}

static block *new_block(size_t cap) {
    size_t bytes = sizeof(block) + cap;
#if defined(MAP_POPULATE) && defined(MAP_ANONYMOUS)
    {
        void *p = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
        if (p != MAP_FAILED) {
            block *b = p;
            b->used = 0, b->cap = cap, b->mapped = bytes;
            return b;
        }
    }
#endif
    block *b = calloc(1, bytes); /* zeroed like mapped pages: the arena never reuses memory */
    if (b) b->used = 0, b->cap = cap, b->mapped = 0;
    return b;
}

/* n bytes aligned to `align` (a power of two ≤ 16), not zeroed. */
static void *arena_raw(uf_arena *a, size_t n, size_t align) {
    block *h = a->head;
    size_t at = h ? (h->used + align - 1) & ~(align - 1) : 0;
    if (!h || at > h->cap || h->cap - at < n) {
        size_t cap = a->next_cap ? a->next_cap : 65536;
        if (cap < 1u << 20) a->next_cap = 2 * cap;
        if (cap < n) cap = n;
        block *b = new_block(cap);
        if (!b) return NULL;
        b->next = h;
        a->head = h = b;
        at = 0;
    }
    h->used = at + n;
    return h->data + at;
}

void *uf_arena_alloc(uf_arena *a, size_t n) { /* fresh memory is zero already */
    return arena_raw(a, n ? n : 1, n >= 16 ? 16 : 8);
}

char *uf_arena_strndup(uf_arena *a, const char *s, size_t n) {
    char *p = arena_raw(a, n + 1, 1);
    if (p) memcpy(p, s, n), p[n] = '\0';
    return p;
}

char *uf_arena_strdup(uf_arena *a, const char *s) { return uf_arena_strndup(a, s, strlen(s)); }

/* ---- scalars: YAML 1.2 core schema -------------------------------------------------------- */
static int all_in(const char *s, size_t n, const char *set) {
    if (n == 0) return 0;
    for (size_t i = 0; i < n; i++)
        if (!strchr(set, s[i])) return 0;
    return 1;
}

static int is_float(const char *s, size_t n) {
    /* [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? */
    size_t i = 0, digits = 0;
    if (i < n && (s[i] == '-' || s[i] == '+')) i++;
    while (i < n && s[i] >= '0' && s[i] <= '9') i++, digits++;
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && s[i] >= '0' && s[i] <= '9') i++, digits++;
    }
    if (!digits) return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < n && (s[i] == '-' || s[i] == '+')) i++;
        size_t e = 0;
        while (i < n && s[i] >= '0' && s[i] <= '9') i++, e++;
        if (!e) return 0;
    }
    return i == n;
}

static int one_of(const char *s, size_t n, const char *const *words) {
    for (; *words; words++)
        if (strlen(*words) == n && memcmp(*words, s, n) == 0) return 1;
    return 0;
}

uf_scalar_type uf_scalar_resolve(const char *s, size_t n) {
    static const char *const nulls[] = {"~", "null", "Null", "NULL", NULL};
    static const char *const bools[] = {"true", "True", "TRUE", "false", "False", "FALSE", NULL};
    static const char *const specials[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                           "-.inf", "-.Inf", "-.INF", ".nan", ".NaN", ".NAN", NULL};
    if (n == 0) return UF_SNULL;
    /* most scalars are names and paths: a first byte that starts no null, bool or number
     * (nor the NUL that all_in's strchr would take for a digit) makes a string at once */
    switch (s[0]) {
    case '~': case 'n': case 'N': case 't': case 'T': case 'f': case 'F': case '+': case '-': case '.':
    case '0': case '1': case '2': case '3': case '4': case '5': case '6': case '7': case '8': case '9':
    case '\0': break;
    default: return UF_SSTR;
    }
    if (one_of(s, n, nulls)) return UF_SNULL;
    if (one_of(s, n, bools)) return UF_SBOOL;
    size_t sign = (s[0] == '-' || s[0] == '+');
    if (all_in(s + sign, n - sign, "0123456789")) return UF_SINT;
    if (n > 2 && s[0] == '0' && s[1] == 'o' && all_in(s + 2, n - 2, "01234567")) return UF_SINT;
    if (n > 2 && s[0] == '0' && s[1] == 'x' && all_in(s + 2, n - 2, "0123456789abcdefABCDEF"))
        return UF_SINT;
    if (is_float(s, n) || one_of(s, n, specials)) return UF_SFLOAT;
    return UF_SSTR;
}

double uf_scalar_number(const char *s) {
    const char *t = s + (s[0] == '-' || s[0] == '+');
    double sign = s[0] == '-' ? -1.0 : 1.0;
    if (t[0] == '.' && (t[1] == 'i' || t[1] == 'I')) return sign * INFINITY;
    if (t[0] == '.' && (t[1] == 'n' || t[1] == 'N')) return NAN;
    if (s[0] == '0' && s[1] == 'o') return (double)strtoull(s + 2, NULL, 8);
    if (s[0] == '0' && s[1] == 'x') return (double)strtoull(s + 2, NULL, 16);
    return strtod(s, NULL);
}

uf_scalar_type uf_ynode_type(const uf_ynode *n) {
    if (n->tagged) return n->tag_type;
    return n->plain ? uf_scalar_resolve(n->text, n->len) : UF_SSTR;
}

uf_ynode *uf_ynode_get(const uf_ynode *map, const char *key) {
    if (!map || map->kind != UF_YMAP) return NULL;
    for (size_t i = 0; i < map->n; i++)
        if (strcmp(map->pairs[i].key->text, key) == 0) return map->pairs[i].value;
    return NULL;
}

const char *uf_ynode_describe(const uf_ynode *n) {
    if (n->kind == UF_YMAP) return "a mapping";
    if (n->kind == UF_YSEQ) return "a sequence";
    switch (uf_ynode_type(n)) {
    case UF_SNULL: return "null";
    case UF_SBOOL: return "a boolean";
    case UF_SINT: return "an integer";
    case UF_SFLOAT: return "a number";
    case UF_SSTR: break;
    }
    return "a string";
}

/* ---- errors ---------------------------------------------------------------------------- */
static int fail_v(uf_error *err, const uf_ynode *n, long offset, const char *fmt, va_list ap) {
    if (!err || err->code != UF_OK) return UF_EINVAL;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (n->origin) {
        UF_ERR(err, UF_EINVAL, NULL, "%s", msg);
        uf_error_context(err, "in override '%s'", n->origin);
        return UF_EINVAL;
    }
    uf_loc loc = n->loc;
    if (offset >= 0 && n->kind == UF_YSCALAR && n->exact_cols)
        loc.col += (n->plain ? 0 : 1) + (int)offset;
    return UF_ERR(err, UF_EINVAL, &loc, "%s", msg);
}

int uf_ynode_fail(uf_error *err, const uf_ynode *n, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int rc = fail_v(err, n, -1, fmt, ap);
    va_end(ap);
    return rc;
}

int uf_ynode_fail_at(uf_error *err, const uf_ynode *n, size_t offset, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int rc = fail_v(err, n, (long)offset, fmt, ap);
    va_end(ap);
    return rc;
}

/* ---- parser ---------------------------------------------------------------------------- */
typedef struct frame {
    uf_ynode *node;    /* the open container */
    size_t first;      /* its children start at builder.kids[first] */
    char *anchor;      /* anchor of the container, registered when it closes */
    size_t size;       /* nodes in it so far, aliases expanded (1 for itself) */
} frame;

typedef struct anchor_def {
    char *name;
    uf_ynode *node;
    size_t size;       /* nodes in the anchored value, aliases expanded */
} anchor_def;

/* How many nodes aliases may add, all together: a tree walked as a tree (var substitution,
 * the params' JSON) costs its expanded size, and nine aliases of nine aliases of ... make a
 * 561-byte file expand to 9^11 nodes.  A million is far beyond any workflow's needs. */
enum { MAX_ALIAS_NODES = 1000000 };

typedef struct builder {
    uf_arena *arena;
    const char *file, *origin;
    uf_error *err;
    frame *stack;
    size_t depth, cap;
    /* children of all open containers, innermost last: for a mapping key, value, key,
       value...; for a sequence its items (one array for the whole parse, no churn) */
    void **kids;
    size_t n_kids, cap_kids;
    anchor_def *anchors;
    size_t n_anchors, cap_anchors;
    uf_strmap anchor_index; /* name → the latest anchors[] entry of that name (cap 0: none yet) */
    size_t alias_nodes; /* nodes added by aliases so far */
    uf_ynode *root;
} builder;

static uf_ynode *new_node(builder *b, uf_ynode_kind kind, yaml_mark_t mark) {
    uf_ynode *n = uf_arena_alloc(b->arena, sizeof *n);
    if (!n) return NULL;
    n->kind = kind;
    n->origin = b->origin;
    if (!b->origin) n->loc = (uf_loc){b->file, (int)mark.line + 1, (int)mark.column + 1};
    return n;
}

static int oom(builder *b) { return UF_ERR(b->err, UF_ENOMEM, NULL, "out of memory while reading yaml"); }

static int push_ptr(void ***v, size_t *n, size_t *cap, void *p) {
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 1024;
        void **nv = realloc(*v, c * sizeof *nv);
        if (!nv) return -1;
        *v = nv, *cap = c;
    }
    (*v)[(*n)++] = p;
    return 0;
}

static int add_anchor(builder *b, char *name, uf_ynode *node, size_t size) {
    if (!name) return 0;
    if (b->n_anchors == b->cap_anchors) {
        size_t c = b->cap_anchors ? 2 * b->cap_anchors : 8;
        anchor_def *na = realloc(b->anchors, c * sizeof *na);
        if (!na) return oom(b);
        b->anchors = na, b->cap_anchors = c;
    }
    char *copy = uf_arena_strdup(b->arena, name);
    if (!copy || (!b->anchor_index.cap && uf_strmap_init(&b->anchor_index, 16) != 0) ||
        uf_strmap_set(&b->anchor_index, copy, b->n_anchors) != 0)
        return oom(b);
    b->anchors[b->n_anchors++] = (anchor_def){copy, node, size};
    return 0;
}

/* Hands a finished node (of `size` nodes, aliases expanded) to its parent (or makes it the
 * root). */
static int attach(builder *b, uf_ynode *node, size_t size) {
    if (b->depth == 0) {
        b->root = node;
        return 0;
    }
    frame *f = &b->stack[b->depth - 1];
    f->size = f->size + size < f->size ? SIZE_MAX : f->size + size;
    if (f->node->kind == UF_YMAP && (b->n_kids - f->first) % 2 == 0 && node->kind != UF_YSCALAR)
        return uf_ynode_fail(b->err, node, "expected a scalar key, got %s", uf_ynode_describe(node));
    if (push_ptr(&b->kids, &b->n_kids, &b->cap_kids, node) != 0) return oom(b);
    return 0;
}

static int cmp_pair_key(const void *a, const void *b) {
    const uf_ypair *const *pa = a, *const *pb = b;
    int c = strcmp((*pa)->key->text, (*pb)->key->text);
    return c ? c : ((*pa) < (*pb) ? -1 : (*pa) > (*pb));
}

/* The duplicate key that comes first in the file (its second occurrence), or NULL. */
static const uf_ynode *first_duplicate(uf_ypair *pairs, size_t n) {
    const uf_ypair *best = NULL;
    if (n <= 16) {
        for (size_t j = 1; j < n && !best; j++)
            for (size_t i = 0; i < j; i++)
                if (strcmp(pairs[i].key->text, pairs[j].key->text) == 0) {
                    best = &pairs[j];
                    break;
                }
        return best ? best->key : NULL;
    }
    uf_ypair **sorted = malloc(n * sizeof *sorted);
    if (!sorted) return NULL; /* cannot check; the loader still works on the first value */
    for (size_t i = 0; i < n; i++) sorted[i] = &pairs[i];
    qsort(sorted, n, sizeof *sorted, cmp_pair_key);
    for (size_t i = 1; i < n; i++)
        if (strcmp(sorted[i - 1]->key->text, sorted[i]->key->text) == 0 && (!best || sorted[i] < best))
            best = sorted[i];
    free(sorted);
    return best ? best->key : NULL;
}

static int close_container(builder *b) {
    frame *f = &b->stack[--b->depth];
    uf_ynode *node = f->node;
    void **kids = b->kids ? b->kids + f->first : NULL; /* none yet: no offset on NULL */
    size_t n_kids = b->n_kids - f->first;
    b->n_kids = f->first;
    int rc = 0;
    if (node->kind == UF_YMAP) {
        node->n = (unsigned)(n_kids / 2);
        node->pairs = uf_arena_alloc(b->arena, (node->n ? node->n : 1) * sizeof *node->pairs);
        if (!node->pairs) rc = oom(b);
        for (size_t i = 0; !rc && i < node->n; i++)
            node->pairs[i] = (uf_ypair){kids[2 * i], kids[2 * i + 1]};
        const uf_ynode *dup = rc ? NULL : first_duplicate(node->pairs, node->n);
        if (dup) rc = uf_ynode_fail(b->err, dup, "duplicate key '%s'", dup->text);
    } else {
        node->n = (unsigned)n_kids;
        node->items = uf_arena_alloc(b->arena, (node->n ? node->n : 1) * sizeof *node->items);
        if (!node->items) rc = oom(b);
        else if (node->n) memcpy(node->items, kids, node->n * sizeof *node->items);
    }
    size_t size = f->size;
    if (!rc) rc = add_anchor(b, f->anchor, node, size);
    free(f->anchor);
    return rc ? rc : attach(b, node, size);
}

static int tag_type(const char *tag, uf_scalar_type *out) {
    static const struct { const char *tag; uf_scalar_type t; } kTags[] = {
        {"tag:yaml.org,2002:str", UF_SSTR},     {"tag:yaml.org,2002:int", UF_SINT},
        {"tag:yaml.org,2002:float", UF_SFLOAT}, {"tag:yaml.org,2002:bool", UF_SBOOL},
        {"tag:yaml.org,2002:null", UF_SNULL},
    };
    for (size_t i = 0; i < sizeof kTags / sizeof kTags[0]; i++)
        if (strcmp(tag, kTags[i].tag) == 0) return *out = kTags[i].t, 0;
    return -1;
}

static int on_scalar(builder *b, const yaml_event_t *ev) {
    uf_ynode *n = new_node(b, UF_YSCALAR, ev->start_mark);
    if (!n) return oom(b);
    n->len = ev->data.scalar.length;
    n->text = uf_arena_strndup(b->arena, (const char *)ev->data.scalar.value, n->len);
    if (!n->text) return oom(b);
    n->plain = ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    size_t width = n->len + (n->plain ? 0 : 2);
    n->exact_cols = ev->start_mark.line == ev->end_mark.line &&
                    ev->end_mark.column - ev->start_mark.column == width &&
                    (n->plain || ev->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
                     ev->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE);
    const char *tag = (const char *)ev->data.scalar.tag;
    if (tag && strcmp(tag, "!") != 0) {
        uf_scalar_type t;
        if (tag_type(tag, &t) != 0)
            return uf_ynode_fail(b->err, n, "unsupported tag '%s'", tag);
        n->tagged = 1, n->tag_type = (unsigned char)t;
        if (n->tag_type != UF_SSTR && uf_scalar_resolve(n->text, n->len) != n->tag_type &&
            !(n->tag_type == UF_SFLOAT && uf_scalar_resolve(n->text, n->len) == UF_SINT))
            return uf_ynode_fail(b->err, n, "'%s' is not a valid value for tag '%s'", n->text, tag);
    }
    int rc = add_anchor(b, (char *)ev->data.scalar.anchor, n, 1);
    return rc ? rc : attach(b, n, 1);
}

static int on_open(builder *b, const yaml_event_t *ev, uf_ynode_kind kind) {
    const char *tag = (const char *)(kind == UF_YMAP ? ev->data.mapping_start.tag : ev->data.sequence_start.tag);
    const char *anchor = (const char *)(kind == UF_YMAP ? ev->data.mapping_start.anchor : ev->data.sequence_start.anchor);
    uf_ynode *n = new_node(b, kind, ev->start_mark);
    if (!n) return oom(b);
    if (tag && strcmp(tag, kind == UF_YMAP ? "tag:yaml.org,2002:map" : "tag:yaml.org,2002:seq") != 0)
        return uf_ynode_fail(b->err, n, "unsupported tag '%s'", tag);
    if (b->depth >= 256) /* the tree is walked recursively (merge, substitution) */
        return uf_ynode_fail(b->err, n, "yaml nested more than 256 levels deep");
    if (b->depth == b->cap) {
        size_t c = b->cap ? 2 * b->cap : 16;
        frame *ns = realloc(b->stack, c * sizeof *ns);
        if (!ns) return oom(b);
        b->stack = ns, b->cap = c;
    }
    b->stack[b->depth++] = (frame){n, b->n_kids, anchor ? strdup(anchor) : NULL, 1};
    return 0;
}

static int on_alias(builder *b, const yaml_event_t *ev) {
    const char *name = (const char *)ev->data.alias.anchor;
    uf_loc loc = {b->file, (int)ev->start_mark.line + 1, (int)ev->start_mark.column + 1};
    size_t i;
    if (b->anchor_index.cap && uf_strmap_get(&b->anchor_index, name, &i)) { /* a map: 10^5 aliases stay fast */
        size_t size = b->anchors[i].size;
        b->alias_nodes = b->alias_nodes + size < b->alias_nodes ? SIZE_MAX : b->alias_nodes + size;
        if (b->alias_nodes > MAX_ALIAS_NODES) {
            UF_ERR(b->err, UF_EINVAL, b->origin ? NULL : &loc,
                   "yaml aliases expand to more than %d values here ('*%.100s' adds %zu%s): an alias bomb?",
                   MAX_ALIAS_NODES, name, size, size == SIZE_MAX ? " or more" : "");
            uf_error_hint(b->err, "write the repeated values out, or alias fewer levels of aliases");
            if (b->origin) uf_error_context(b->err, "in override '%s'", b->origin);
            return UF_EINVAL;
        }
        return attach(b, b->anchors[i].node, size);
    }
    UF_ERR(b->err, UF_EINVAL, b->origin ? NULL : &loc, "unknown anchor '%s'", name);
    if (b->origin) uf_error_context(b->err, "in override '%s'", b->origin);
    return UF_EINVAL;
}

/* When libyaml failed on a key longer than its limit of 1024 characters for a simple key:
 * the key's length, with *at its start; else 0.  libyaml then says "could not find expected
 * ':'" (at the key) or "mapping values are not allowed in this context" (at its ':'). */
static size_t long_key(const yaml_parser_t *p, const char *data, size_t len, yaml_mark_t *at) {
    if (!p->problem) return 0;
    size_t start, colon;
    if (p->context && !strcmp(p->context, "while scanning a simple key") &&
        !strcmp(p->problem, "could not find expected ':'")) {
        *at = p->context_mark;
        start = colon = at->index;
        while (colon < len && data[colon] != '\n' &&
               !(data[colon] == ':' && (colon + 1 == len || data[colon + 1] == ' ' || data[colon + 1] == '\n')))
            colon++;
        if (colon >= len || data[colon] != ':') return 0;
    } else if (!strcmp(p->problem, "mapping values are not allowed in this context") ||
               !strcmp(p->problem, "did not find expected ',' or '}'")) { /* block or flow: at the ':' */
        colon = p->problem_mark.index;
        if (colon >= len || data[colon] != ':') return 0;
        size_t line = colon - p->problem_mark.column;
        start = colon; /* back to the line's start or the flow's '{', ',' or '[' */
        while (start > line && !strchr("{,[", data[start - 1])) start--;
        while (start < colon && (data[start] == ' ' || ((data[start] == '-' || data[start] == '?') &&
                                                       start + 1 < colon && data[start + 1] == ' ')))
            start++;
        *at = p->problem_mark;
        at->column -= colon - start;
    } else {
        return 0;
    }
    return colon - start > 1024 ? colon - start : 0;
}

static int syntax_error(builder *b, const yaml_parser_t *p, const char *data, size_t len) {
    yaml_mark_t m = p->problem_mark;
    if (p->error == YAML_READER_ERROR) { /* only an offset: count lines up to it */
        m.line = m.column = 0;
        for (size_t i = 0; i < p->problem_offset && i < len; i++)
            data[i] == '\n' ? (m.line++, m.column = 0) : m.column++;
    }
    uf_loc loc = {b->file, (int)m.line + 1, (int)m.column + 1};
    const uf_loc *where = b->origin ? NULL : &loc;
    const char *problem = p->problem ? p->problem : "unreadable input";
    yaml_mark_t key_at;
    size_t key_len = p->error == YAML_READER_ERROR ? 0 : long_key(p, data, len, &key_at);
    if (key_len) { /* libyaml's words would not say why */
        loc = (uf_loc){b->file, (int)key_at.line + 1, (int)key_at.column + 1};
        UF_ERR(b->err, UF_EINVAL, where, "key of %zu characters is too long: yaml allows at most 1024 in a key", key_len);
        uf_error_hint(b->err, "shorten it (stage ids, params and vars are short names, e.g. 'cmcf')");
    } else if (p->context)
        UF_ERR(b->err, UF_EINVAL, where, "invalid yaml: %s (%s at line %d)", problem, p->context,
               (int)p->context_mark.line + 1);
    else
        UF_ERR(b->err, UF_EINVAL, where, "invalid yaml: %s", problem);
    if (b->origin) uf_error_context(b->err, "in override '%s'", b->origin);
    return UF_EINVAL;
}

uf_ynode *uf_ydoc_parse(const char *data, size_t len, const char *file, const char *origin,
                        uf_arena *arena, uf_error *err) {
    builder b = {.arena = arena, .file = file, .origin = origin, .err = err};
    if (len >= UINT32_MAX) { /* lengths and counts in nodes are 32-bit */
        UF_ERR(err, UF_EINVAL, NULL, "yaml input of %zu bytes is too large", len);
        return NULL;
    }
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        oom(&b);
        return NULL;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)data, len);
    int rc = 0, docs = 0, done = 0;
    while (!rc && !done) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            rc = syntax_error(&b, &p, data, len);
            break;
        }
        switch (ev.type) {
        case YAML_STREAM_END_EVENT: done = 1; break;
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1) {
                uf_loc loc = {file, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1};
                rc = UF_ERR(err, UF_EINVAL, origin ? NULL : &loc, "expected a single yaml document");
            }
            break;
        case YAML_SCALAR_EVENT: rc = on_scalar(&b, &ev); break;
        case YAML_MAPPING_START_EVENT: rc = on_open(&b, &ev, UF_YMAP); break;
        case YAML_SEQUENCE_START_EVENT: rc = on_open(&b, &ev, UF_YSEQ); break;
        case YAML_MAPPING_END_EVENT:
        case YAML_SEQUENCE_END_EVENT: rc = close_container(&b); break;
        case YAML_ALIAS_EVENT: rc = on_alias(&b, &ev); break;
        default: break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    while (b.depth > 0) { /* only after an error */
        free(b.stack[b.depth - 1].anchor);
        b.depth--;
    }
    free(b.stack);
    free(b.kids);
    free(b.anchors);
    uf_strmap_free(&b.anchor_index);
    if (rc) return NULL;
    if (!b.root) { /* empty document */
        yaml_mark_t start = {0, 0, 0};
        b.root = new_node(&b, UF_YSCALAR, start);
        if (!b.root || !(b.root->text = uf_arena_strdup(arena, ""))) {
            oom(&b);
            return NULL;
        }
        b.root->plain = 1;
    }
    return b.root;
}

/* ---- merge ----------------------------------------------------------------------------- */
uf_ynode *uf_ynode_merge(const uf_ynode *base, const uf_ynode *overlay, uf_arena *arena) {
    if (base->kind != UF_YMAP || overlay->kind != UF_YMAP) return (uf_ynode *)overlay;
    size_t cap = base->n + overlay->n;
    uf_ynode *m = uf_arena_alloc(arena, sizeof *m);
    uf_ypair *pairs = uf_arena_alloc(arena, (cap ? cap : 1) * sizeof *pairs);
    if (!m || !pairs) return NULL;
    *m = (uf_ynode){.kind = UF_YMAP, .loc = base->loc, .origin = base->origin, .pairs = pairs};
    memcpy(m->pairs, base->pairs, base->n * sizeof *m->pairs);
    m->n = base->n;
    uf_strmap keys;
    if (uf_strmap_init(&keys, base->n) != 0) return NULL;
    for (size_t i = 0; i < base->n; i++)
        if (uf_strmap_put(&keys, base->pairs[i].key->text, i, NULL) < 0) goto fail;
    for (size_t j = 0; j < overlay->n; j++) {
        const uf_ypair *op = &overlay->pairs[j];
        size_t i;
        if (uf_strmap_get(&keys, op->key->text, &i)) {
            m->pairs[i].value = uf_ynode_merge(base->pairs[i].value, op->value, arena);
            if (!m->pairs[i].value) goto fail;
        } else {
            m->pairs[m->n++] = *op;
        }
    }
    uf_strmap_free(&keys);
    return m;
fail:
    uf_strmap_free(&keys);
    return NULL;
}
