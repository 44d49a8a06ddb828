/* engine/show.c: `unwrapflow show` (see show.h). */
#include "engine/show.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/lexpath.h"
#include "engine/publish.h"
#include "engine/spell.h"
#include "engine/stagectx.h"

static void size_text(long long n, char *out, size_t cap) {
    if (n < 1000) snprintf(out, cap, "%lld B", n);
    else if (n < 1000000) snprintf(out, cap, "%.1f kB", (double)n / 1e3);
    else if (n < 1000000000) snprintf(out, cap, "%.1f MB", (double)n / 1e6);
    else snprintf(out, cap, "%.2f GB", (double)n / 1e9);
}

static int unknown_stage(const uf_workflow *wf, const char *stage, uf_error *err) {
    const char **ids = calloc(wf->n_stages + 1, sizeof *ids);
    for (size_t i = 0; ids && i < wf->n_stages; i++) ids[i] = wf->stages[i].id;
    const char *close = ids && wf->n_stages ? uf_spell_closest(stage, ids, wf->n_stages) : NULL;
    char shown[128];
    UF_ERR(err, UF_EINVAL, NULL, "the workflow has no stage '%s'", uf_text_short(stage, shown, sizeof shown));
    if (close) uf_error_hint(err, "did you mean '%s'?", close);
    free(ids);
    return UF_EINVAL;
}

static int unknown_port(const uf_wf_stage *st, const char *port, uf_error *err) {
    char list[512] = "", shown[128];
    size_t k = 0;
    for (size_t i = 0; st->def->outputs && st->def->outputs[i].name && k < sizeof list; i++)
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? ", " : "", st->def->outputs[i].name);
    UF_ERR(err, UF_EINVAL, NULL, "stage '%s' (%s) has no output '%s'", st->id, st->def->name,
           uf_text_short(port, shown, sizeof shown));
    uf_error_hint(err, "its outputs are %s", list[0] ? list : "none");
    return UF_EINVAL;
}

/* The stage's publish entries of port, ", "-separated, into out. */
static void published_as(const uf_wf_stage *st, const char *port, char *out, size_t n) {
    size_t k = 0;
    out[0] = '\0';
    for (size_t p = 0; p < st->n_publish && k < n; p++)
        if (!strcmp(st->publish[p].port, port)) k += (size_t)snprintf(out + k, n - k, "%s%s", k ? ", " : "", st->publish[p].path);
}

int uf_show(const uf_workflow *wf, const uf_registry *reg, uf_cache *c, const uf_stage_result *res, const char *stage,
            const char *port, const char *dir, FILE *out, uf_error *err) {
    long i = uf_workflow_find(wf, stage);
    if (i < 0) return unknown_stage(wf, stage, err);
    const uf_wf_stage *st = &wf->stages[i];
    const uf_stage_result *r = &res[i];
    if (port && uf_port_index(st->def->outputs, port) < 0) return unknown_port(st, port, err);
    if (r->outcome != UF_OUT_CACHED) {
        UF_ERR(err, UF_EINVAL, NULL, "stage '%s' has no cached result for the workflow as it is now (%s)", st->id,
               r->outcome == UF_OUT_WOULD_RUN || r->outcome == UF_OUT_WOULD_MAYBE ? r->reason : r->failure);
        uf_error_hint(err, "compute it first: unwrapflow run %s --target %s", wf->path, st->id);
        return UF_EINVAL;
    }
    char key[65];
    uf_hash_hex(&r->key, key);
    fprintf(out, "%s (%s), key %.12s:\n", st->id, st->def->name, key);
    int rc = 0;
    for (size_t k = 0; k < r->n_outputs && !rc; k++) {
        const uf_port *p = &st->def->outputs[k];
        if (port && strcmp(port, p->name) != 0) continue;
        if (!r->out_present[k]) {
            fprintf(out, "  %-14s %-8s (not written by this run of the stage)\n", p->name, p->type);
            continue;
        }
        char obj[PATH_MAX], size[32] = "?", pubs[1024];
        uf_cache_object_path(c, &r->out_hashes[k], obj, sizeof obj);
        struct stat sb;
        if (stat(obj, &sb) == 0) size_text((long long)sb.st_size, size, sizeof size);
        published_as(st, p->name, pubs, sizeof pubs);
        const uf_format *fmt = uf_registry_format(reg, p->type);
        char what[160] = "";
        uf_error ignore;
        uf_error_clear(&ignore);
        if (fmt && fmt->describe && fmt->describe(obj, what + 2, sizeof what - 2, &ignore) == 0) what[0] = ' ', what[1] = ' ';
        else what[0] = '\0';
        fprintf(out, "  %-14s %-8s %9s%s  %s  %s%s\n", p->name, p->type, size, what, obj, pubs[0] ? "published: " : "",
                pubs[0] ? pubs : "(not published; run --publish-all puts it in debug/)");
        if (!dir) continue;
        char rel[300];
        snprintf(rel, sizeof rel, "%s.%s", p->name, fmt ? fmt->canonical_ext : "bin");
        if (!(rc = uf_cache_verify_object(c, &r->out_hashes[k], err)) && !(rc = uf_publish_file(dir, rel, obj, fmt, err)))
            fprintf(out, "  wrote %s/%s\n", dir, rel);
    }
    return rc;
}
