/* engine/report_compare.c: two runs side by side (`unwrapflow report A B`): the workflow
 * files, vars and library versions that differ, per stage the parameters that differ and
 * the metrics and output hashes that changed, stages only in one run, and the figures of
 * both, pair by pair (see report.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/report_internal.h"

#define J(o, k) cJSON_GetObjectItemCaseSensitive((o), (k))

static const cJSON *stage_of(const cJSON *prov, const char *id) {
    const cJSON *s;
    cJSON_ArrayForEach(s, J(prov, "stages")) if (rp_s(s, "id") && id && !strcmp(rp_s(s, "id"), id)) return s;
    return NULL;
}

/* Rows "name | A | B" of two objects (keys of A, then those only in B), differing rows
 * marked; `only_diff` leaves out the equal ones.  Returns how many rows differ. */
static int pair_rows(rb *b, const cJSON *a, const cJSON *bo, int only_diff) {
    int diff = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cJSON *x;
        cJSON_ArrayForEach(x, (pass ? bo : a)) {
            if (pass && J(a, x->string)) continue;
            const cJSON *va = pass ? NULL : x, *vb = pass ? x : J(bo, x->string);
            int same = rp_same(va, vb);
            diff += !same;
            if (same && only_diff) continue;
            rb_put(b, same ? "<tr><td>" : "<tr class=\"changed\"><td>");
            rb_esc(b, x->string);
            rb_put(b, "</td><td>");
            if (va) rb_value(b, va);
            else rb_put(b, "<span class=\"muted\">(none)</span>");
            rb_put(b, "</td><td>");
            if (vb) rb_value(b, vb);
            else rb_put(b, "<span class=\"muted\">(none)</span>");
            rb_put(b, "</td></tr>\n");
        }
    }
    return diff;
}

static void run_row(rb *b, const char *what, const char *a, const char *bb) {
    int same = a && bb && !strcmp(a, bb);
    rb_put(b, same ? "<tr><td>" : "<tr class=\"changed\"><td>");
    rb_esc(b, what);
    rb_put(b, "</td><td>");
    rb_esc(b, a ? a : "");
    rb_put(b, "</td><td>");
    rb_esc(b, bb ? bb : "");
    rb_put(b, "</td></tr>\n");
}

static void runs_table(rb *b, const cJSON *pa, const cJSON *pb, const char *da, const char *db) {
    const cJSON *wa = J(pa, "workflow"), *wb = J(pb, "workflow");
    const cJSON *fa = cJSON_GetArrayItem(J(wa, "files"), 0), *fb = cJSON_GetArrayItem(J(wb, "files"), 0);
    rb_put(b, "<table>\n<tr><th></th><th>A</th><th>B</th></tr>\n");
    run_row(b, "results folder", da, db);
    run_row(b, "workflow", rp_s(wa, "name"), rp_s(wb, "name"));
    run_row(b, "workflow file", rp_s(fa, "path"), rp_s(fb, "path"));
    run_row(b, "workflow file sha256", rp_s(fa, "sha256"), rp_s(fb, "sha256"));
    run_row(b, "status", rp_s(pa, "status"), rp_s(pb, "status"));
    run_row(b, "started", rp_s(pa, "started"), rp_s(pb, "started"));
    run_row(b, "unwrapflow", rp_s(J(pa, "engine"), "version"), rp_s(J(pb, "engine"), "version"));
    run_row(b, "commit", rp_s(J(pa, "engine"), "commit"), rp_s(J(pb, "engine"), "commit"));
    run_row(b, "host", rp_s(J(pa, "host"), "hostname"), rp_s(J(pb, "host"), "hostname"));
    rb_put(b, "</table>\n");
}

/* "name: a → b" items of the entries of two objects that differ, into b; returns how many */
static int diff_list(rb *b, const cJSON *a, const cJSON *bo) {
    int n = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cJSON *x;
        cJSON_ArrayForEach(x, (pass ? bo : a)) {
            if (pass && J(a, x->string)) continue;
            const cJSON *va = pass ? NULL : x, *vb = pass ? x : J(bo, x->string);
            if (rp_same(va, vb)) continue;
            rb_put(b, n++ ? "<br>" : "");
            rb_esc(b, x->string);
            rb_put(b, ": ");
            if (va) rb_value(b, va); else rb_put(b, "(none)");
            rb_put(b, " &rarr; ");
            if (vb) rb_value(b, vb); else rb_put(b, "(none)");
        }
    }
    return n;
}

/* The output ports whose object hash changed (or that exist in one run only). */
static int outputs_changed(rb *b, const cJSON *a, const cJSON *bo) {
    int n = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cJSON *x;
        cJSON_ArrayForEach(x, (pass ? bo : a)) {
            if (pass && J(a, x->string)) continue;
            const char *ha = pass ? NULL : rp_s(x, "sha256");
            const char *hb = pass ? rp_s(x, "sha256") : rp_s(J(bo, x->string), "sha256");
            if (ha && hb && !strcmp(ha, hb)) continue;
            rb_put(b, n++ ? ", " : "");
            rb_esc(b, x->string);
            if (!ha || !hb) rb_put(b, ha ? " (only A)" : " (only B)");
        }
    }
    return n;
}

typedef struct totals { int params, metrics, outputs, only_a, only_b; } totals;

static void stage_row(rb *b, const cJSON *sa, const cJSON *sb, totals *t) {
    const cJSON *s = sa ? sa : sb;
    rb_put(b, "<tr><td>");
    rb_esc(b, rp_s(s, "id"));
    rb_put(b, "</td><td>");
    rb_esc(b, rp_s(s, "stage"));
    const cJSON *both[2] = {sa, sb};
    for (int k = 0; k < 2; k++) {
        rb_put(b, "</td><td>");
        if (!both[k]) { rb_put(b, "<span class=\"muted\">not in this run</span>"); continue; }
        const char *st = rp_state(both[k]);
        rb_printf(b, "<span class=\"badge %s\">", !strcmp(st, "not run") ? "not-run" : st);
        rb_esc(b, st);
        rb_put(b, "</span> ");
        if (strcmp(st, "skipped") && strcmp(st, "not run")) rb_seconds(b, rp_n(both[k], "wall_s", 0));
    }
    rb_put(b, "</td>");
    if (!sa || !sb) {
        rb_put(b, "<td></td><td></td><td></td></tr>\n");
        t->only_a += !sb, t->only_b += !sa;
        return;
    }
    rb_put(b, "<td>");
    int np = diff_list(b, J(sa, "params"), J(sb, "params"));
    rb_put(b, "</td><td>");
    int nm = diff_list(b, J(sa, "metrics"), J(sb, "metrics"));
    rb_put(b, "</td><td>");
    int no = outputs_changed(b, J(sa, "outputs"), J(sb, "outputs"));
    rb_put(b, "</td></tr>\n");
    t->params += np > 0, t->metrics += nm > 0, t->outputs += no > 0;
}

static void figures_pairs(rb *b, const uf_figures *fa, const uf_figures *fb) {
    int any = 0;
    for (int pass = 0; pass < 2; pass++) {
        const uf_figures *mine = pass ? fb : fa, *other = pass ? fa : fb;
        for (size_t i = 0; i < mine->n; i++) {
            const uf_figure *f = &mine->v[i], *g = NULL;
            for (size_t j = 0; j < other->n && !g; j++)
                if (other->v[j].id && f->id && !strcmp(other->v[j].id, f->id)) g = &other->v[j];
            if (pass && g) continue; /* shown in the first pass */
            if (!any++) rb_put(b, "<div class=\"pair\"><h3>A</h3><h3>B</h3></div>\n");
            rb_put(b, "<div class=\"pair\">\n");
            const uf_figure *left = pass ? g : f, *right = pass ? f : g;
            for (int k = 0; k < 2; k++) {
                const uf_figure *x = k ? right : left;
                if (x) rp_figure(b, x);
                else rb_put(b, "<div class=\"note\">not in this run</div>\n");
            }
            rb_put(b, "</div>\n");
        }
    }
    if (!any) rb_put(b, "<p class=\"muted\">no figures</p>\n");
}

int rp_compare(rb *b, const uf_report_opts *o, const cJSON *pa, const cJSON *pb, const char *out_dir, uf_error *err) {
    (void)out_dir;
    uf_figures fa, fb;
    int rc = rp_kit_figures(o, pa, o->results_a, &fa, err);
    if (rc) return rc;
    if ((rc = rp_kit_figures(o, pb, o->results_b, &fb, err))) { uf_figures_free(&fa); return rc; }
    rp_head(b, "unwrapflow report: two runs compared", NULL);
    rb_put(b, "<header>\n<h1>Two runs compared</h1>\n<p>A: ");
    rb_esc(b, o->results_a);
    rb_put(b, "<br>B: ");
    rb_esc(b, o->results_b);
    rb_put(b, "</p>\n<nav><a href=\"#differences\">differences</a><a href=\"#stages\">stages</a>"
              "<a href=\"#figures\">figures</a></nav>\n</header>\n");
    rb_put(b, "<h2 id=\"differences\">Runs</h2>\n");
    runs_table(b, pa, pb, o->results_a, o->results_b);
    rb_put(b, "<h3>vars</h3>\n<table>\n<tr><th>var</th><th>A</th><th>B</th></tr>\n");
    const cJSON *wa = J(pa, "workflow"), *wb = J(pb, "workflow");
    int nv = pair_rows(b, J(wa, "vars"), J(wb, "vars"), 0);
    rb_printf(b, "</table>\n<p>%d var%s differ%s</p>\n", nv, nv == 1 ? "" : "s", nv == 1 ? "s" : "");
    rb_put(b, "<h3>overrides</h3>\n<table>\n<tr><th></th><th>A</th><th>B</th></tr>\n<tr><td>--set / --var</td><td>");
    const cJSON *x;
    cJSON_ArrayForEach(x, J(wa, "overrides")) { rb_value(b, x); rb_put(b, "<br>"); }
    rb_put(b, "</td><td>");
    cJSON_ArrayForEach(x, J(wb, "overrides")) { rb_value(b, x); rb_put(b, "<br>"); }
    rb_put(b, "</td></tr>\n</table>\n<h3>libraries that differ</h3>\n");
    rb libs = {0};
    int nl = pair_rows(&libs, J(pa, "libraries"), J(pb, "libraries"), 1);
    if (nl) {
        rb_put(b, "<table>\n<tr><th>library</th><th>A</th><th>B</th></tr>\n");
        rb_put(b, libs.p);
        rb_put(b, "</table>\n");
    } else rb_put(b, "<p class=\"muted\">the same library versions</p>\n");
    b->oom |= libs.oom;
    free(libs.p);
    rb_put(b, "<h2 id=\"stages\">Stages</h2>\n<table>\n<tr><th>stage</th><th>function</th><th>A</th><th>B</th>"
              "<th>parameters that differ (A &rarr; B)</th><th>metrics that changed</th><th>outputs whose hash changed</th></tr>\n");
    totals t = {0};
    const cJSON *s;
    cJSON_ArrayForEach(s, J(pa, "stages")) stage_row(b, s, stage_of(pb, rp_s(s, "id")), &t);
    cJSON_ArrayForEach(s, J(pb, "stages")) if (!stage_of(pa, rp_s(s, "id"))) stage_row(b, NULL, s, &t);
    rb_put(b, "</table>\n");
    rb_printf(b, "<p>%d stage%s with parameters that differ, %d with metrics that changed, %d with outputs that changed; "
                 "%d only in A, %d only in B</p>\n",
              t.params, t.params == 1 ? "" : "s", t.metrics, t.outputs, t.only_a, t.only_b);
    rb_put(b, "<h2 id=\"figures\">Figures</h2>\n");
    figures_pairs(b, &fa, &fb);
    rp_tail(b, "made by unwrapflow report from the two runs' provenance.json and result files");
    uf_figures_free(&fa);
    uf_figures_free(&fb);
    return 0;
}
