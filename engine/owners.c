/* engine/owners.c: one owner per results path (see owners.h).
 *
 * Every path goes into one map, path → owner; a second owner of a path is found on insert,
 * and a path that needs a folder where a file is owned is found by looking up each of its
 * folder prefixes, so the whole check is linear in the paths' length. */
#include "engine/owners.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/lexpath.h"
#include "engine/stagectx.h"
#include "engine/strmap.h"
#include "engine/yaml_doc.h"

const char *const uf_reserved_results_names[] = {"provenance.json", "ro-crate-metadata.json", "report.html",
                                                 "batch.csv",       "batch.json",             "debug/",
                                                 "replaced/",       NULL};

void uf_default_publish_path(const uf_wf_stage *st, size_t port, const uf_registry *reg, char *out, size_t n) {
    const uf_port *p = &st->def->outputs[port];
    const uf_format *fmt = uf_registry_format(reg, p->type);
    snprintf(out, n, "debug/%s/%s.%s", st->id, p->name, fmt ? fmt->canonical_ext : "bin");
}

typedef struct owner {
    char *path;          /* malloc'd */
    size_t stage, port;  /* the output */
    const uf_loc *loc;   /* the publish entry */
} owner;

typedef struct owners {
    owner *o;
    size_t n, cap;
} owners;

static int add(owners *s, char *path, size_t stage, size_t port, const uf_loc *loc) {
    if (!path) return -1;
    if (s->n == s->cap) {
        size_t c = s->cap ? 2 * s->cap : 64;
        owner *no = realloc(s->o, c * sizeof *no);
        if (!no) { free(path); return -1; }
        s->o = no, s->cap = c;
    }
    s->o[s->n++] = (owner){path, stage, port, loc};
    return 0;
}

/* "output 'mesh' of stage 's' (its publish entry)" */
static void describe(const uf_workflow *wf, const owner *o, char *buf, size_t n) {
    const uf_wf_stage *st = &wf->stages[o->stage];
    snprintf(buf, n, "output '%s' of stage '%s' (%s)", st->def->outputs[o->port].name, st->id,
             "its publish entry");
}

/* The location a user would change: a publish entry (the later one), else the later stage. */
static uf_loc where(const uf_workflow *wf, const owner *a, const owner *b) {
    const owner *at = b->loc ? b : a->loc ? a : b;
    return at->loc ? *at->loc : wf->stages[at->stage].loc;
}

/* a came first; b is a second owner of the same path. */
static int two_owners(const uf_workflow *wf, const owner *a, const owner *b, uf_error *err) {
    char da[200], db[200];
    describe(wf, a, da, sizeof da);
    describe(wf, b, db, sizeof db);
    uf_loc loc = where(wf, a, b);
    char shown[128];
    UF_ERR(err, UF_EINVAL, &loc, "results path '%s' has two owners: %s and %s", uf_text_short(b->path, shown, sizeof shown),
           da, db);
    uf_error_hint(err, "publish one of them to another path");
    return UF_EINVAL;
}

/* b's path needs a's path (a folder prefix of it, `prefix`) to be a folder. */
static int not_a_folder(const uf_workflow *wf, const owner *a, const owner *b, const char *prefix, uf_error *err) {
    char da[200], db[200];
    describe(wf, a, da, sizeof da);
    describe(wf, b, db, sizeof db);
    uf_loc loc = where(wf, a, b);
    char shown[128], shown2[128];
    UF_ERR(err, UF_EINVAL, &loc, "results path '%s' of %s needs '%s' to be a folder, but it is the file of %s",
           uf_text_short(b->path, shown, sizeof shown), db, uf_text_short(prefix, shown2, sizeof shown2), da);
    uf_error_hint(err, "publish one of them to another path");
    return UF_EINVAL;
}

static int reserved(const uf_workflow *wf, const owner *o, uf_error *err) {
    for (const char *const *r = uf_reserved_results_names; *r; r++) {
        size_t n = strlen(*r);
        int folder = (*r)[n - 1] == '/';
        size_t stem = folder ? n - 1 : n;
        if (strncmp(o->path, *r, stem) != 0 || (o->path[stem] != '\0' && o->path[stem] != '/')) continue;
        char d[200];
        describe(wf, o, d, sizeof d);
        uf_loc loc = o->loc ? *o->loc : wf->stages[o->stage].loc;
        char shown[128];
        UF_ERR(err, UF_EINVAL, &loc, "results path '%s' of %s is the engine's own: it writes '%s' there",
               uf_text_short(o->path, shown, sizeof shown), d, *r);
        uf_error_hint(err, "the engine keeps provenance.json, ro-crate-metadata.json, report.html, batch.csv, "
                           "batch.json, debug/ and replaced/ at the top of the results folder");
        return UF_EINVAL;
    }
    return 0;
}

static int collect(const uf_workflow *wf, owners *s) {
    for (size_t i = 0; i < wf->n_stages; i++) {
        const uf_wf_stage *st = &wf->stages[i];
        for (size_t p = 0; p < st->n_publish; p++) {
            long k = uf_port_index(st->def->outputs, st->publish[p].port);
            if (k >= 0 && add(s, strdup(st->publish[p].path), i, (size_t)k, &st->publish[p].loc)) return -1;
        }
    }
    return 0;
}

int uf_owners_check(const uf_workflow *wf, const uf_registry *reg, uf_error *err) {
    (void)reg; /* the default paths it named are debug/'s now, which no entry may use */
    owners s = {0};
    uf_strmap map;
    int rc = 0;
    if (uf_strmap_init(&map, 3 * wf->n_stages + 8) != 0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (collect(wf, &s) != 0) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    for (size_t i = 0; !rc && i < s.n; i++) {
        if ((rc = reserved(wf, &s.o[i], err))) break;
        size_t other;
        int put = uf_strmap_put(&map, s.o[i].path, i, &other);
        if (put < 0) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        else if (put == 0) rc = two_owners(wf, &s.o[other], &s.o[i], err);
    }
    /* a file where another path needs a folder: each folder prefix of every path (copied:
     * the paths are the map's keys) */
    for (size_t i = 0; !rc && i < s.n; i++) {
        const char *p = s.o[i].path;
        char prefix[4096];
        for (const char *slash = strchr(p, '/'); slash && !rc; slash = strchr(slash + 1, '/')) {
            size_t len = (size_t)(slash - p), other;
            if (len >= sizeof prefix) break;
            memcpy(prefix, p, len);
            prefix[len] = '\0';
            if (uf_strmap_get(&map, prefix, &other)) rc = not_a_folder(wf, &s.o[other], &s.o[i], prefix, err);
        }
    }
    uf_strmap_free(&map);
    for (size_t i = 0; i < s.n; i++) free(s.o[i].path);
    free(s.o);
    return rc;
}
