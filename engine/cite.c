/* engine/cite.c: the methods paragraph of a run (see cite.h). */
#include "engine/cite.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/hash.h"
#include "engine/report_internal.h"

#define J(o, k) cJSON_GetObjectItemCaseSensitive((o), (k))

/* As the preprint's own page and u-Unwrap3D's README give it (authors, title, bioRxiv
 * identifier 2023.04.12.536640, DOI 10.1101/2023.04.12.536640). */
const char uf_cite_reference[] =
    "Zhou, F. Y., Weems, A., Gihana, G. M., Chen, B., Chang, B.-J., Driscoll, M. K. & Danuser, G. Surface-guided "
    "computing to analyze subcellular morphology and membrane-associated signals in 3D. bioRxiv 2023.04.12.536640 "
    "(2023).";
const char uf_cite_doi[] = "https://doi.org/10.1101/2023.04.12.536640";

typedef struct cite { rb *b; int md; } cite;

/* a name: `x` in Markdown, as it is in plain text */
static void name(cite *c, const char *s) {
    if (c->md) rb_put(c->b, "`");
    rb_put(c->b, s ? s : "");
    if (c->md) rb_put(c->b, "`");
}

static const char *base(const char *path) {
    const char *s = path ? strrchr(path, '/') : NULL;
    return s ? s + 1 : path ? path : "";
}

/* a value in the provenance's spelling (canonical JSON: shortest round-trip numbers) */
static void value(cite *c, const cJSON *v) {
    if (c->md) rb_put(c->b, "`");
    if (cJSON_IsString(v)) rb_put(c->b, v->valuestring);
    else {
        char *t = uf_json_canonical(v);
        rb_put(c->b, t ? t : "?");
        free(t);
    }
    if (c->md) rb_put(c->b, "`");
}

static int computed(const cJSON *s) {
    const char *k = rp_s(s, "cache");
    return k && (!strcmp(k, "hit") || !strcmp(k, "miss"));
}

/* "(3) cmcf, conformalized_mean_curvature_flow version 1: max_iter = 50, ..." */
static void stage(cite *c, const cJSON *s, int k, const uf_registry *reg) {
    rb_printf(c->b, "(%d) ", k);
    name(c, rp_s(s, "id"));
    rb_put(c->b, ", ");
    name(c, rp_s(s, "stage"));
    rb_printf(c->b, " version %d: ", (int)rp_n(s, "version", 0));
    const cJSON *p, *files = J(s, "input_files");
    int n = 0;
    cJSON_ArrayForEach(p, J(s, "params")) {
        cJSON *d = rp_default(reg, rp_s(s, "stage"), p->string);
        int differs = !d || !rp_same(d, p);
        cJSON_Delete(d);
        if (!differs) continue;
        rb_put(c->b, n++ ? ", " : "");
        name(c, p->string);
        rb_put(c->b, " = ");
        if (J(files, p->string) && cJSON_IsString(p)) name(c, base(p->valuestring));
        else value(c, p);
    }
    if (!n) rb_put(c->b, "defaults");
}

char *uf_cite_text(const cJSON *prov, const char *prov_hex, const uf_registry *reg, int md) {
    rb b = {0};
    cite c = {&b, md};
    const cJSON *wf = J(prov, "workflow"), *eng = J(prov, "engine"), *s, *f;
    const cJSON *wf0 = cJSON_GetArrayItem(J(wf, "files"), 0);
    if (md) rb_put(&b, "**Methods.** ");
    else rb_put(&b, "Methods. ");
    rb_put(&b, "The data were processed with unwrapflow ");
    rb_put(&b, rp_s(eng, "version") ? rp_s(eng, "version") : "?");
    rb_put(&b, " (git commit ");
    name(&c, rp_s(eng, "commit") ? rp_s(eng, "commit") : "unknown");
    rb_put(&b, "), a workflow engine reproducing the u-Unwrap3D pipeline [1], running the workflow ");
    name(&c, rp_s(wf, "name"));
    rb_put(&b, " (file ");
    name(&c, base(rp_s(wf0, "path")));
    rb_put(&b, ", SHA-256 ");
    name(&c, rp_s(wf0, "sha256"));
    rb_put(&b, ")");
    /* the input files, each once */
    int ni = 0;
    const char *seen[64];
    cJSON_ArrayForEach(s, J(prov, "stages")) cJSON_ArrayForEach(f, J(s, "input_files")) {
        const char *path = rp_s(f, "path");
        int dup = !path;
        for (int i = 0; i < ni && i < 64 && !dup; i++) dup = !strcmp(seen[i], path);
        if (dup) continue;
        if (ni < 64) seen[ni] = path;
        rb_put(&b, ni++ ? " and " : " on the input ");
        name(&c, base(path));
        rb_put(&b, " (SHA-256 ");
        name(&c, rp_s(f, "sha256") ? rp_s(f, "sha256") : "unknown");
        rb_put(&b, ")");
    }
    rb_put(&b, ". The stages ran in this order, each with its default parameters except those given: ");
    int k = 0, hits = 0;
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        if (!computed(s)) continue;
        rb_put(&b, k ? "; " : "");
        stage(&c, s, ++k, reg);
        hits += !strcmp(rp_s(s, "cache"), "hit");
    }
    if (!k) rb_put(&b, "none");
    rb_put(&b, ".");
    if (hits)
        rb_printf(&b, " %d of these stage%s restored from unwrapflow's cache, as computed by an earlier run with the "
                      "same stage versions, parameters and inputs.", hits, hits == 1 ? " was" : "s were");
    int nf = 0;
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        const char *st = rp_state(s);
        if (!strcmp(st, "failed") || !strcmp(st, "skipped")) {
            rb_put(&b, nf++ ? "; " : " The run did not complete: ");
            rb_put(&b, "stage ");
            name(&c, rp_s(s, "id"));
            rb_put(&b, !strcmp(st, "failed") ? " failed (" : " was skipped (");
            rb_put(&b, rp_s(s, "failure") ? rp_s(s, "failure") : "");
            rb_put(&b, ")");
        }
    }
    if (nf) rb_put(&b, ".");
    rb_put(&b, " The libraries used were ");
    int nl = 0, total = cJSON_GetArraySize(J(prov, "libraries"));
    cJSON_ArrayForEach(f, J(prov, "libraries")) {
        const char *v = cJSON_IsString(f) ? f->valuestring : "?";
        rb_put(&b, nl++ ? (nl == total ? " and " : ", ") : "");
        if (strncmp(v, f->string, strlen(f->string)) != 0) { /* "OpenSSL 3.0.19 ..." names itself */
            rb_put(&b, f->string);
            rb_put(&b, " ");
        }
        rb_put(&b, v);
    }
    rb_put(&b, ". The run's provenance record (");
    name(&c, "provenance.json");
    if (prov_hex) {
        rb_put(&b, ", SHA-256 ");
        name(&c, prov_hex);
    }
    rb_put(&b, ") lists the SHA-256 of every input and output file and all parameter values.\n\n");
    if (md) rb_printf(&b, "[1] %s [%s](%s)\n", uf_cite_reference, uf_cite_doi, uf_cite_doi);
    else rb_printf(&b, "[1] %s %s\n", uf_cite_reference, uf_cite_doi);
    if (b.oom) { free(b.p); return NULL; }
    return b.p;
}
