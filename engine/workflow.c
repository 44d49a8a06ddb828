/* engine/workflow.c: a workflow file → uf_workflow (the loader's top level).
 *
 * Steps, each failing before anything runs:
 *   1. read the file and each file it `extends:` (each read once, hashed, parsed into one
 *      arena), checking every file's top-level keys;
 *   2. deep-merge the chain, base first, so the extending file wins;
 *   3. resolve vars (with --var), apply --set to stage params, substitute ${vars};
 *   4. build each stage (engine/wf_stage.c) and the graph (engine/graph.c).
 * Every relative path in any of the files resolves against the folder of the file the user
 * named (wf->dir); only `extends:` paths resolve against the file that writes them.
 */
#include "engine/workflow.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/graph.h"
#include "engine/hash.h"
#include "engine/lexpath.h"
#include "engine/owners.h"
#include "engine/strmap.h"
#include "engine/vars.h"
#include "engine/wf_metadata.h"
#include "engine/wf_stage.h"
#include "engine/yaml_doc.h"
#include "engine/yaml_memo.h"

static const char *const kTopKeys[] = {"name", "description", "vars", "results", "extends", "stages", "metadata", "resources"};
enum { kNumTopKeys = sizeof kTopKeys / sizeof kTopKeys[0] };

typedef struct loader {
    uf_workflow *wf;
    const uf_registry *reg;
    uf_arena *a;
    const char *memo; /* folder of parsed-file memos (yaml_memo.h), or NULL */
    uf_ynode **roots; /* one per wf->files entry */
    size_t cap;
} loader;

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

static char *adup(loader *ld, const char *s) { return uf_arena_strdup(ld->a, s); }

/* Moves a malloc'd string into the arena. */
static char *adopt(loader *ld, char *s) {
    char *t = s ? adup(ld, s) : NULL;
    free(s);
    return t;
}

/* ---- 1. files ------------------------------------------------------------------------------ */
/* The file's bytes: mapped (page-cache pages, no copy, no per-page faults) when it is a
 * regular file, else read.  *mapped tells release() which. */
static int read_all(const char *path, char **data, size_t *len, int *mapped) {
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    struct stat st;
    *mapped = 0;
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
#ifdef MAP_POPULATE
        void *p = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) {
            close(fd);
            *data = p, *len = (size_t)st.st_size, *mapped = 1;
            return 0;
        }
#endif
    }
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        ssize_t k = read(fd, buf + n, cap - n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) {
            if (k < 0) free(buf), buf = NULL;
            break;
        }
        n += (size_t)k;
        if (n == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) free(buf);
            buf = nb;
        }
    }
    int saved = errno;
    close(fd);
    if (!buf) {
        errno = saved ? saved : ENOMEM;
        return -1;
    }
    *data = buf, *len = n;
    return 0;
}

static void release(char *data, size_t len, int mapped) {
    if (mapped) munmap(data, len);
    else free(data);
}

/* The shown path of `target` written in the file shown as `from`. */
static char *shown_join(const char *from, const char *target) {
    const char *slash = strrchr(from, '/');
    if (target[0] == '/' || !slash) return strdup(target);
    size_t nd = (size_t)(slash - from) + 1, nt = strlen(target);
    char *joined = malloc(nd + nt + 1);
    if (!joined) return NULL;
    memcpy(joined, from, nd);
    memcpy(joined + nd, target, nt + 1);
    char *norm = NULL;
    if (from[0] == '/') norm = uf_path_absolute("/", joined);
    else if (uf_path_relative(joined, &norm) != 0) norm = NULL;
    if (norm) free(joined);
    return norm ? norm : joined;
}

static int check_top(const uf_ynode *root, uf_error *err) {
    if (root->kind != UF_YMAP)
        return uf_ynode_fail(err, root, "expected a mapping of workflow keys, got %s", uf_ynode_describe(root));
    for (size_t i = 0; i < root->n; i++) {
        const uf_ynode *k = root->pairs[i].key;
        size_t j = 0;
        while (j < kNumTopKeys && strcmp(kTopKeys[j], k->text) != 0) j++;
        if (j == kNumTopKeys) {
            uf_ynode_fail(err, k, "unknown top-level key '%s'", k->text);
            return uf_hint_closest(err, k->text, kTopKeys, kNumTopKeys, 1);
        }
    }
    return 0;
}

/* Reads file `abs` (shown as `shown`), appends it to wf->files and its tree to ld->roots. */
static int load_file(loader *ld, char *abs, char *shown, const uf_ynode *from, uf_error *err) {
    uf_workflow *wf = ld->wf;
    if (wf->n_files == ld->cap) {
        size_t c = ld->cap ? 2 * ld->cap : 4;
        uf_wf_file *nf = realloc(wf->files, c * sizeof *nf);
        if (nf) wf->files = nf;
        uf_ynode **nr = nf ? realloc(ld->roots, c * sizeof *nr) : NULL;
        if (!nr) return oom(err);
        ld->roots = nr, ld->cap = c;
    }
    uf_wf_file *f = &wf->files[wf->n_files];
    memset(f, 0, sizeof *f);
    f->path = abs, f->shown = shown;
    char *data;
    size_t len;
    int mapped;
    if (read_all(abs, &data, &len, &mapped) != 0) {
        if (from) return uf_ynode_fail(err, from, "cannot read '%s': %s", shown, strerror(errno));
        return UF_ERR(err, UF_EIO, NULL, "cannot read workflow '%s': %s", shown, strerror(errno));
    }
    uf_hash fh;
    uf_hash_bytes(data, len, &fh);
    memcpy(f->sha256, fh.b, sizeof fh.b);
    wf->n_files++;
    uf_ynode *root = ld->memo ? uf_ymemo_get(ld->memo, abs, f->sha256, f->shown, ld->a) : NULL;
    if (!root) {
        root = uf_ydoc_parse(data, len, f->shown, NULL, ld->a, err);
        if (root && ld->memo) (void)uf_ymemo_put(ld->memo, abs, f->sha256, root); /* best effort */
    }
    ld->roots[wf->n_files - 1] = root;
    release(data, len, mapped);
    if (!root) return err->code;
    return check_top(ld->roots[wf->n_files - 1], err);
}

static int load_chain(loader *ld, const char *path, uf_error *err) {
    uf_workflow *wf = ld->wf;
    char *cwd = uf_path_cwd();
    wf->path = adopt(ld, cwd ? uf_path_absolute(cwd, path) : NULL);
    free(cwd);
    if (!wf->path || !(wf->dir = adopt(ld, uf_path_dirname(wf->path)))) return oom(err);
    int rc = load_file(ld, wf->path, adup(ld, path), NULL, err);
    while (!rc) {
        const uf_ynode *ext = uf_ynode_get(ld->roots[wf->n_files - 1], "extends");
        if (!ext || (ext->kind == UF_YSCALAR && uf_ynode_type(ext) == UF_SNULL)) break;
        if (ext->kind != UF_YSCALAR)
            return uf_ynode_fail(err, ext, "expected a file path for 'extends', got %s", uf_ynode_describe(ext));
        const uf_wf_file *cur = &wf->files[wf->n_files - 1];
        char *dir = uf_path_dirname(cur->path);
        char *abs = adopt(ld, dir ? uf_path_absolute(dir, ext->text) : NULL);
        free(dir);
        char *shown = adopt(ld, shown_join(cur->shown, ext->text));
        if (!abs || !shown) return oom(err);
        for (size_t i = 0; i < wf->n_files; i++) {
            if (strcmp(wf->files[i].path, abs) != 0) continue;
            char msg[480] = "extends cycle: ";
            for (size_t k = i; k < wf->n_files; k++) {
                strncat(msg, wf->files[k].shown, sizeof msg - strlen(msg) - 1);
                strncat(msg, " -> ", sizeof msg - strlen(msg) - 1);
            }
            strncat(msg, shown, sizeof msg - strlen(msg) - 1);
            return uf_ynode_fail(err, ext, "%s", msg);
        }
        rc = load_file(ld, abs, shown, ext, err);
    }
    return rc;
}

/* ---- 3. overrides -------------------------------------------------------------------------- */
static char *origin_of(loader *ld, const char *flag, const char *spec) {
    char *o = uf_arena_alloc(ld->a, strlen(flag) + strlen(spec) + 2);
    if (o) sprintf(o, "%s %s", flag, spec);
    return o;
}

static int override_fail(uf_error *err, const char *origin, const char *msg, const char *arg) {
    UF_ERR(err, UF_EINVAL, NULL, msg, arg);
    uf_error_context(err, "in override '%s'", origin);
    return UF_EINVAL;
}

/* Copies a mapping node with room for one more pair. */
static uf_ynode *map_copy(loader *ld, const uf_ynode *m) {
    uf_ynode *c = uf_arena_alloc(ld->a, sizeof *c);
    size_t n = m && m->kind == UF_YMAP ? m->n : 0;
    uf_ypair *pairs = uf_arena_alloc(ld->a, (n + 1) * sizeof *pairs);
    if (!c || !pairs) return NULL;
    if (m) *c = *m;
    c->kind = UF_YMAP, c->pairs = pairs, c->n = n;
    if (n) memcpy(pairs, m->pairs, n * sizeof *pairs);
    return c;
}

/* Sets pair key → value in mapping m (which must have room), replacing an equal key. */
static void map_set(uf_ynode *m, uf_ynode *key, uf_ynode *value) {
    for (size_t i = 0; i < m->n; i++)
        if (strcmp(m->pairs[i].key->text, key->text) == 0) {
            m->pairs[i].value = value;
            return;
        }
    m->pairs[m->n++] = (uf_ypair){key, value};
}

static int apply_set(loader *ld, uf_ynode *stages, const uf_strmap *ids, const char *spec, uf_error *err) {
    const char *origin = origin_of(ld, "--set", spec);
    if (!origin) return oom(err);
    const char *eq = strchr(spec, '='), *dot = strchr(spec, '.');
    if (!eq || !dot || dot > eq || dot == spec || dot + 1 == eq)
        return override_fail(err, origin, "expected STAGE.PARAM=VALUE%s", "");
    char *id = uf_arena_strndup(ld->a, spec, (size_t)(dot - spec));
    uf_ynode *key = uf_arena_alloc(ld->a, sizeof *key);
    if (!id || !key || !(key->text = uf_arena_strndup(ld->a, dot + 1, (size_t)(eq - dot - 1)))) return oom(err);
    key->kind = UF_YSCALAR, key->len = strlen(key->text), key->plain = 1, key->origin = origin;
    key->substituted = 1;
    size_t i;
    if (!stages || stages->kind != UF_YMAP || !uf_strmap_get(ids, id, &i)) {
        override_fail(err, origin, "unknown stage '%s'", id);
        const char **names = malloc(((stages && stages->kind == UF_YMAP) ? stages->n : 0) * sizeof *names + 1);
        size_t n = stages && stages->kind == UF_YMAP ? stages->n : 0;
        for (size_t k = 0; names && k < n; k++) names[k] = stages->pairs[k].key->text;
        if (names) uf_hint_closest(err, id, names, n, 0);
        free(names);
        return UF_EINVAL;
    }
    uf_ynode *value = uf_ydoc_parse(eq + 1, strlen(eq + 1), NULL, origin, ld->a, err);
    if (!value) return err->code;
    uf_ynode *stage = stages->pairs[i].value;
    if (stage->kind != UF_YMAP) return 0; /* reported when the stage is built */
    uf_ynode *params = uf_ynode_get(stage, "params");
    if (params && params->kind != UF_YMAP && !(params->kind == UF_YSCALAR && uf_ynode_type(params) == UF_SNULL))
        return 0; /* likewise */
    /* copy both levels: YAML aliases may share these mappings with other stages */
    uf_ynode *np = map_copy(ld, params), *ns = map_copy(ld, stage), *pk = uf_arena_alloc(ld->a, sizeof *pk);
    if (!np || !ns || !pk) return oom(err);
    *pk = (uf_ynode){.kind = UF_YSCALAR, .text = "params", .len = 6, .plain = 1, .origin = origin};
    map_set(np, key, value);
    map_set(ns, pk, np);
    stages->pairs[i].value = ns;
    return 0;
}

static int record_overrides(loader *ld, const uf_load_opts *o, uf_error *err) {
    uf_workflow *wf = ld->wf;
    wf->overrides = uf_arena_alloc(ld->a, (o->n_sets + o->n_vars + 1) * sizeof *wf->overrides);
    if (!wf->overrides) return oom(err);
    for (size_t i = 0; i < o->n_sets; i++)
        if (!(wf->overrides[wf->n_overrides++] = origin_of(ld, "--set", o->sets[i]))) return oom(err);
    for (size_t i = 0; i < o->n_vars; i++)
        if (!(wf->overrides[wf->n_overrides++] = origin_of(ld, "--var", o->vars[i]))) return oom(err);
    return 0;
}

/* ---- 4. top-level values and stages ---------------------------------------------------- */
static int scalar_text(const uf_ynode *n, const char *what, const char **out, uf_error *err) {
    if (n->kind != UF_YSCALAR)
        return uf_ynode_fail(err, n, "expected a string for '%s', got %s", what, uf_ynode_describe(n));
    *out = n->text;
    return 0;
}

/* A name is one folder name: the default results folder is results/<name>, so a '/', a
 * leading '.' ("..", hidden) or a control character would put it elsewhere or hide it. */
static int plain_name(const char *s) {
    size_t n = strlen(s);
    if (n == 0 || n > 255 || s[0] == '.') return 0;
    for (; *s; s++)
        if (*s == '/' || *s == '\\' || (unsigned char)*s < 0x20 || *s == 0x7f) return 0;
    return 1;
}

static int build_top(loader *ld, const uf_ynode *root, const uf_load_opts *o, uf_error *err) {
    uf_workflow *wf = ld->wf;
    const uf_ynode *n;
    const char *text = NULL;
    int rc = 0;
    if ((n = uf_ynode_get(root, "name")) && (rc = scalar_text(n, "name", &text, err))) return rc;
    if (n && uf_ynode_type(n) != UF_SNULL) {
        if (!plain_name(text)) {
            char shown[128];
            uf_ynode_fail(err, n, "workflow name '%s' is not a plain name: it would put the results outside 'results/'",
                          uf_text_short(text, shown, sizeof shown));
            uf_error_hint(err, "a name is one folder name (no '/', not starting with '.'), e.g. 'bleb_cell'");
            return UF_EINVAL;
        }
        wf->name = adup(ld, text);
    } else { /* the file name without its extension */
        const char *base = strrchr(wf->path, '/') + 1, *dot = strrchr(base, '.');
        wf->name = uf_arena_strndup(ld->a, base, dot && dot != base ? (size_t)(dot - base) : strlen(base));
    }
    if ((n = uf_ynode_get(root, "description")) && (rc = scalar_text(n, "description", &text, err))) return rc;
    wf->description = adup(ld, n ? text : "");
    if (o->results_dir) {
        char *cwd = uf_path_cwd();
        wf->results_dir = adopt(ld, cwd ? uf_path_absolute(cwd, o->results_dir) : NULL);
        free(cwd);
    } else if ((n = uf_ynode_get(root, "results")) && uf_ynode_type(n) != UF_SNULL) {
        if ((rc = scalar_text(n, "results", &text, err))) return rc;
        wf->results_dir = adopt(ld, uf_path_absolute(wf->dir, text));
    } else {
        char *rel = malloc(strlen(wf->name) + 9);
        if (rel) sprintf(rel, "results/%s", wf->name);
        wf->results_dir = adopt(ld, rel ? uf_path_absolute(wf->dir, rel) : NULL);
        free(rel);
    }
    return wf->name && wf->description && wf->results_dir ? 0 : oom(err);
}

static int build_stages(loader *ld, const uf_ynode *stages, uf_error *err) {
    uf_workflow *wf = ld->wf;
    size_t n = stages ? stages->n : 0;
    wf->stages = uf_arena_alloc(ld->a, (n + 1) * sizeof *wf->stages);
    if (!wf->stages) return oom(err);
    uf_stage_builder b;
    int rc = uf_stage_builder_init(&b, ld->reg, ld->a, wf->dir, wf, n, err);
    for (size_t i = 0; !rc && i < n; i++) {
        wf->n_stages = i + 1;
        rc = uf_wf_stage_build(&b, &wf->stages[i], i, stages->pairs[i].key, stages->pairs[i].value, err);
    }
    uf_stage_builder_free(&b);
    return rc;
}

static int load(loader *ld, const char *path, const uf_load_opts *o, uf_error *err) {
    uf_workflow *wf = ld->wf;
    int rc = load_chain(ld, path, err);
    if (rc) return rc;
    uf_ynode *root = ld->roots[wf->n_files - 1];
    for (size_t i = wf->n_files - 1; i-- > 0;)
        if (!(root = uf_ynode_merge(root, ld->roots[i], ld->a))) return oom(err);
    uf_ynode *stages = uf_ynode_get(root, "stages");
    if (!stages) {
        uf_loc top = {wf->files[0].shown, 1, 1};
        return UF_ERR(err, UF_EINVAL, &top, "missing 'stages': a workflow needs at least one stage");
    }
    if (stages->kind != UF_YMAP)
        return uf_ynode_fail(err, stages, "expected a mapping of stages, got %s", uf_ynode_describe(stages));
    if ((rc = record_overrides(ld, o, err))) return rc;
    uf_vars *vars = uf_vars_new(uf_ynode_get(root, "vars"), o->vars, o->n_vars, ld->a, err);
    if (!vars) return err->code;
    wf->index_ = calloc(1, sizeof *wf->index_);
    if (!wf->index_ || uf_strmap_init(wf->index_, stages->n) != 0) rc = oom(err);
    for (size_t i = 0; !rc && i < stages->n; i++)
        if (uf_strmap_put(wf->index_, stages->pairs[i].key->text, i, NULL) < 0) rc = oom(err);
    for (size_t i = 0; !rc && i < o->n_sets; i++) rc = apply_set(ld, stages, wf->index_, o->sets[i], err);
    static const char *const kSubst[] = {"name", "description", "results"};
    for (size_t i = 0; !rc && i < 3; i++) rc = uf_vars_substitute(vars, uf_ynode_get(root, kSubst[i]), ld->a, err);
    if (!rc) rc = uf_vars_substitute(vars, stages, ld->a, err);
    if (!rc) rc = uf_vars_substitute(vars, uf_ynode_get(root, "metadata"), ld->a, err);
    if (!rc) rc = uf_vars_substitute(vars, uf_ynode_get(root, "resources"), ld->a, err);
    if (!rc && !(wf->vars = uf_vars_json(vars))) rc = oom(err);
    uf_vars_free(vars);
    if (!rc) rc = build_top(ld, root, o, err);
    if (!rc) rc = uf_wf_metadata_build(uf_ynode_get(root, "metadata"), &wf->metadata, err);
    if (!rc) rc = uf_resources_build(uf_ynode_get(root, "resources"), "the workflow", ld->a, &wf->resources, err);
    if (!rc) rc = build_stages(ld, stages, err);
    if (!rc) rc = uf_owners_check(wf, ld->reg, err);
    if (!rc) rc = uf_graph_build(wf, err);
    return rc;
}

uf_workflow *uf_workflow_load(const char *path, const uf_load_opts *opts, const uf_registry *reg, uf_error *err) {
    static const uf_load_opts kNone = {0};
    loader ld = {.reg = reg, .memo = opts ? opts->parse_memo : NULL};
    if (!(ld.wf = calloc(1, sizeof *ld.wf)) || !(ld.a = ld.wf->arena_ = uf_arena_new())) {
        free(ld.wf);
        oom(err);
        return NULL;
    }
    int rc = load(&ld, path, opts ? opts : &kNone, err);
    free(ld.roots);
    if (rc) {
        uf_workflow_free(ld.wf);
        return NULL;
    }
    return ld.wf;
}

void uf_workflow_free(uf_workflow *wf) {
    if (!wf) return;
    for (size_t i = 0; wf->stages && i < wf->n_stages; i++) cJSON_Delete(wf->stages[i].params);
    cJSON_Delete(wf->vars);
    cJSON_Delete(wf->metadata);
    free(wf->files);
    if (wf->index_) uf_strmap_free(wf->index_);
    free(wf->index_);
    uf_arena_free(wf->arena_);
    free(wf);
}

long uf_workflow_find(const uf_workflow *wf, const char *id) {
    size_t i;
    if (!wf || !wf->index_ || !uf_strmap_get(wf->index_, id, &i)) return -1;
    return (long)i;
}
