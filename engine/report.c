/* engine/report.c: report.html of one run (see report.h); the comparison of two runs is
 * engine/report_compare.c. */
#include "engine/report.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/publish.h"
#include "engine/report_internal.h"

#define J(o, k) cJSON_GetObjectItemCaseSensitive((o), (k))

/* provenance.json of dir, parsed, and the SHA-256 of its bytes */
static cJSON *read_prov(const char *dir, char hex[65], uf_error *err) {
    cJSON *doc = uf_crate_read_provenance(dir, err); /* checks the format */
    if (!doc) return NULL;
    char path[PATH_MAX];
    uf_hash h;
    if (uf_fs_join_buf(path, sizeof path, dir, "provenance.json") != 0 || uf_hash_file(path, &h, err) != 0) {
        cJSON_Delete(doc);
        return NULL;
    }
    uf_hash_hex(&h, hex);
    return doc;
}

static void header(rb *b, const cJSON *prov) {
    const cJSON *wf = J(prov, "workflow"), *eng = J(prov, "engine"), *s;
    int counts[5] = {0};
    static const char *const kStates[] = {"ran", "cached", "failed", "skipped", "not run"};
    cJSON_ArrayForEach(s, J(prov, "stages"))
        for (int k = 0; k < 5; k++) counts[k] += !strcmp(rp_state(s), kStates[k]);
    rb_put(b, "<header>\n<h1>");
    rb_esc(b, rp_s(wf, "name"));
    rb_put(b, "</h1>\n");
    if (rp_s(wf, "description") && rp_s(wf, "description")[0]) {
        rb_put(b, "<p>");
        rb_esc(b, rp_s(wf, "description"));
        rb_put(b, "</p>\n");
    }
    const char *st = rp_s(prov, "status") ? rp_s(prov, "status") : "";
    rb_put(b, "<p><span class=\"badge ");
    rb_esc(b, st);
    rb_put(b, "\">");
    rb_esc(b, st);
    rb_printf(b, "</span> %d stage%s:", cJSON_GetArraySize(J(prov, "stages")), cJSON_GetArraySize(J(prov, "stages")) == 1 ? "" : "s");
    for (int k = 0, first = 1; k < 5; k++)
        if (counts[k]) rb_printf(b, "%s %d %s", first ? "" : ",", counts[k], kStates[k]), first = 0;
    long long t0 = rp_iso_ms(rp_s(prov, "started")), t1 = rp_iso_ms(rp_s(prov, "finished"));
    rb_put(b, " &middot; started ");
    rb_esc(b, rp_s(prov, "started"));
    if (t0 >= 0 && t1 >= t0) {
        rb_put(b, ", took ");
        rb_seconds(b, (double)(t1 - t0) / 1e3);
    }
    rb_put(b, " &middot; unwrapflow ");
    rb_esc(b, rp_s(eng, "version"));
    rb_put(b, " (commit ");
    rb_esc(b, rp_s(eng, "commit"));
    rb_put(b, ")</p>\n<nav><a href=\"#stages\">stages</a><a href=\"#figures\">figures</a><a href=\"#quality\">quality</a>"
              "<a href=\"#details\">stage details</a><a href=\"#environment\">environment</a></nav>\n</header>\n");
}

static void badge(rb *b, const char *state) {
    rb_put(b, "<span class=\"badge ");
    rb_put(b, !strcmp(state, "not run") ? "not-run" : state);
    rb_put(b, "\">");
    rb_esc(b, state);
    rb_put(b, "</span>");
}

static void stage_table(rb *b, const cJSON *prov) {
    rb_put(b, "<table>\n<tr><th>#</th><th>stage</th><th>function</th><th>state</th><th>wall</th><th>cpu</th>"
              "<th>peak memory</th><th>cache key</th></tr>\n");
    const cJSON *s;
    int i = 0;
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        const char *state = rp_state(s), *key = rp_s(s, "key");
        int computed = strcmp(state, "skipped") && strcmp(state, "not run");
        rb_printf(b, "<tr><td class=\"num\">%d</td><td><a href=\"#stage-", ++i);
        rb_esc(b, rp_s(s, "id"));
        rb_put(b, "\">");
        rb_esc(b, rp_s(s, "id"));
        rb_put(b, "</a></td><td>");
        rb_esc(b, rp_s(s, "stage"));
        rb_printf(b, " v%d</td><td>", (int)rp_n(s, "version", 0));
        badge(b, state);
        rb_put(b, "</td><td class=\"num\">");
        if (computed) rb_seconds(b, rp_n(s, "wall_s", 0));
        rb_put(b, "</td><td class=\"num\">");
        if (computed) rb_seconds(b, rp_n(s, "cpu_s", 0));
        rb_put(b, "</td><td class=\"num\">");
        if (computed) rb_size(b, (long long)(rp_n(s, "peak_rss_kb", 0) * 1024));
        rb_printf(b, "</td><td class=\"hash\">%.16s</td></tr>\n", key ? key : "");
    }
    rb_put(b, "</table>\n");
}

static void params_table(rb *b, const cJSON *s, const uf_registry *reg) {
    const cJSON *p;
    rb_put(b, "<h3>parameters</h3>\n<table>\n<tr><th>name</th><th>value</th><th>default</th></tr>\n");
    cJSON_ArrayForEach(p, J(s, "params")) {
        cJSON *d = rp_default(reg, rp_s(s, "stage"), p->string);
        int changed = d && !rp_same(d, p);
        rb_put(b, changed ? "<tr class=\"changed\"><td>" : "<tr><td>");
        rb_esc(b, p->string);
        rb_put(b, "</td><td>");
        rb_value(b, p);
        if (changed) rb_put(b, " <span class=\"mark\" title=\"differs from the stage's default\">&#9679; not the default</span>");
        rb_put(b, "</td><td>");
        if (d) rb_value(b, d);
        else rb_put(b, "<span class=\"muted\">unknown</span>");
        rb_put(b, "</td></tr>\n");
        cJSON_Delete(d);
    }
    rb_put(b, "</table>\n");
}

/* One row: name, where it came from, its sha256 (escaped). */
static void hash_row(rb *b, const char *name, const char *from, const char *sha) {
    rb_put(b, "<tr><td>");
    rb_esc(b, name);
    rb_put(b, "</td><td>");
    rb_esc(b, from);
    rb_put(b, "</td><td class=\"hash\">");
    rb_esc(b, sha);
    rb_put(b, "</td></tr>\n");
}

static void inputs_list(rb *b, const cJSON *s) {
    const cJSON *in = J(s, "inputs"), *files = J(s, "input_files"), *x;
    if (!(in && in->child) && !(files && files->child)) return;
    rb_put(b, "<h3>inputs</h3>\n<table>\n<tr><th>port / parameter</th><th>from</th><th>sha256</th></tr>\n");
    cJSON_ArrayForEach(x, in) hash_row(b, x->string, rp_s(x, "from"), rp_s(x, "sha256"));
    cJSON_ArrayForEach(x, files) hash_row(b, x->string, rp_s(x, "path"), rp_s(x, "sha256"));
    rb_put(b, "</table>\n");
}

static int outputs_table(rb *b, const cJSON *prov, const cJSON *s, const uf_report_opts *o, const char *dir,
                         const char *out_dir, uf_error *err) {
    const cJSON *out = J(s, "outputs"), *x, *p;
    if (!out || !out->child) return 0;
    rb_put(b, "<h3>output files</h3>\n<table>\n<tr><th>port</th><th>file</th><th>size</th><th>sha256</th></tr>\n");
    cJSON_ArrayForEach(x, out) {
        cJSON_ArrayForEach(p, J(x, "published")) {
            if (!cJSON_IsString(p)) continue;
            const char *rel = rp_rel(prov, p->valuestring);
            char path[PATH_MAX];
            struct stat sb;
            uf_hash h;
            int have = uf_fs_join_buf(path, sizeof path, dir, rel) == 0 && stat(path, &sb) == 0;
            if (have) {
                uf_error e;
                uf_error_clear(&e);
                int rc = o->hash ? o->hash(o->hash_ctx, path, &h, &e) : uf_hash_file(path, &h, &e);
                if (rc) { *err = e; return rc; }
            }
            rb_put(b, "<tr><td>");
            rb_esc(b, x->string);
            rb_put(b, "</td><td><a href=\"");
            rp_href(b, dir, rel, out_dir);
            rb_put(b, "\">");
            rb_esc(b, rel);
            rb_put(b, "</a></td><td class=\"num\">");
            if (have) rb_size(b, (long long)sb.st_size);
            else rb_put(b, "missing");
            rb_put(b, "</td><td class=\"hash\">");
            char hex[65];
            if (have) uf_hash_hex(&h, hex), rb_put(b, hex);
            rb_put(b, "</td></tr>\n");
        }
    }
    rb_put(b, "</table>\n");
    return 0;
}

static void metrics_and_warnings(rb *b, const cJSON *s) {
    const cJSON *m = J(s, "metrics"), *w = J(s, "warnings"), *x;
    if (m && m->child) {
        rb_put(b, "<h3>metrics</h3>\n<table>\n");
        cJSON_ArrayForEach(x, m) {
            rb_put(b, "<tr><td>");
            rb_esc(b, x->string);
            rb_put(b, "</td><td class=\"num\">");
            rb_value(b, x);
            rb_put(b, "</td></tr>\n");
        }
        rb_put(b, "</table>\n");
    }
    if (w && w->child) {
        rb_put(b, "<h3>warnings</h3>\n<ul>\n");
        cJSON_ArrayForEach(x, w) {
            rb_put(b, "<li>");
            rb_value(b, x);
            rb_put(b, "</li>\n");
        }
        rb_put(b, "</ul>\n");
    }
}

static int details(rb *b, const cJSON *prov, const uf_report_opts *o, const char *dir, const char *out_dir, uf_error *err) {
    const cJSON *s;
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        const char *state = rp_state(s), *reason = rp_s(s, "reason"), *failure = rp_s(s, "failure");
        rb_put(b, "<details id=\"stage-");
        rb_esc(b, rp_s(s, "id"));
        rb_put(b, strcmp(state, "failed") ? "\">" : "\" open>");
        rb_put(b, "<summary><b>");
        rb_esc(b, rp_s(s, "id"));
        rb_put(b, "</b> ");
        rb_esc(b, rp_s(s, "stage"));
        rb_put(b, " ");
        badge(b, state);
        rb_put(b, "</summary>\n");
        if (!strcmp(state, "ran") && reason && reason[0]) { rb_put(b, "<p>ran because: "); rb_esc(b, reason); rb_put(b, "</p>\n"); }
        if (!strcmp(state, "cached")) {
            rb_put(b, "<p>restored from the cache: computed ");
            rb_esc(b, rp_s(s, "start") ? rp_s(s, "start") : "earlier");
            rb_put(b, " by an earlier run with the same stage version, parameters and inputs</p>\n");
        }
        if (failure && failure[0]) { rb_put(b, "<p><b>"); rb_esc(b, state); rb_put(b, ":</b> "); rb_esc(b, failure); rb_put(b, "</p>\n"); }
        params_table(b, s, o->reg);
        inputs_list(b, s);
        metrics_and_warnings(b, s);
        int rc = outputs_table(b, prov, s, o, dir, out_dir, err);
        if (rc) return rc;
        rb_put(b, "</details>\n");
    }
    return 0;
}

static void kv_table(rb *b, const cJSON *obj) {
    const cJSON *x;
    rb_put(b, "<table>\n");
    cJSON_ArrayForEach(x, obj) {
        rb_put(b, "<tr><td>");
        rb_esc(b, x->string);
        rb_put(b, "</td><td>");
        rb_value(b, x);
        rb_put(b, "</td></tr>\n");
    }
    rb_put(b, "</table>\n");
}

static void environment(rb *b, const cJSON *prov) {
    const cJSON *wf = J(prov, "workflow"), *x;
    rb_put(b, "<h2 id=\"environment\">Environment</h2>\n<h3>libraries</h3>\n");
    kv_table(b, J(prov, "libraries"));
    rb_put(b, "<h3>host</h3>\n");
    kv_table(b, J(prov, "host"));
    rb_put(b, "<h3>command line</h3>\n<pre>");
    cJSON_ArrayForEach(x, J(prov, "command_line")) { rb_value(b, x); if (x->next) rb_put(b, " "); }
    rb_put(b, "</pre>\n<p>in ");
    rb_esc(b, rp_s(prov, "cwd"));
    rb_put(b, "; cache ");
    rb_esc(b, rp_s(wf, "cache"));
    rb_put(b, "</p>\n<h3>workflow files</h3>\n<table>\n<tr><th>path</th><th>sha256</th></tr>\n");
    cJSON_ArrayForEach(x, J(wf, "files")) {
        rb_put(b, "<tr><td>");
        rb_esc(b, rp_s(x, "path"));
        rb_put(b, "</td><td class=\"hash\">");
        rb_esc(b, rp_s(x, "sha256"));
        rb_put(b, "</td></tr>\n");
    }
    rb_put(b, "</table>\n");
    if (J(wf, "vars") && J(wf, "vars")->child) { rb_put(b, "<h3>vars</h3>\n"); kv_table(b, J(wf, "vars")); }
    if (J(wf, "overrides") && J(wf, "overrides")->child) {
        rb_put(b, "<h3>overrides</h3>\n<ul>\n");
        cJSON_ArrayForEach(x, J(wf, "overrides")) { rb_put(b, "<li><code>"); rb_value(b, x); rb_put(b, "</code></li>\n"); }
        rb_put(b, "</ul>\n");
    }
    if (J(wf, "metadata") && J(wf, "metadata")->child) { rb_put(b, "<h3>metadata</h3>\n"); kv_table(b, J(wf, "metadata")); }
}

static int one_run(rb *b, const uf_report_opts *o, const cJSON *prov, const char *hex, const char *out_dir, uf_error *err) {
    const cJSON *wf = J(prov, "workflow");
    uf_figures figs;
    int rc = rp_kit_figures(o, prov, o->results_a, &figs, err);
    if (rc) return rc;
    char title[600];
    snprintf(title, sizeof title, "%s: unwrapflow report", rp_s(wf, "name") ? rp_s(wf, "name") : "");
    rp_head(b, title, hex);
    header(b, prov);
    rb_put(b, "<h2 id=\"stages\">Stages</h2>\n");
    if (!rp_figures(b, &figs, "graph"))
        rb_put(b, "<p class=\"muted\">(this program draws no stage graph)</p>\n");
    stage_table(b, prov);
    rb_put(b, "<h2 id=\"figures\">Figures</h2>\n");
    if (!rp_figures(b, &figs, "run")) rb_put(b, "<p class=\"muted\">no figure: the run has none of the stages the figures come from</p>\n");
    rb_put(b, "<h2 id=\"quality\">Quality</h2>\n");
    if (!rp_figures(b, &figs, "quality")) rb_put(b, "<p class=\"muted\">no quality measure in this run</p>\n");
    rb_put(b, "<h2 id=\"details\">Stage details</h2>\n");
    rc = details(b, prov, o, o->results_a, out_dir, err);
    uf_figures_free(&figs);
    if (rc) return rc;
    environment(b, prov);
    char foot[400];
    snprintf(foot, sizeof foot, "made by unwrapflow report from provenance.json (sha256 %s) and the files of the results folder", hex);
    rp_tail(b, foot);
    return 0;
}

/* The folder the page will be in. */
static char *out_folder(const uf_report_opts *o) {
    if (!o->out_path) return strdup(o->results_a);
    char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, o->out_path) : NULL, *dir = abs ? uf_path_dirname(abs) : NULL;
    free(cwd), free(abs);
    return dir;
}

char *uf_report_text(const uf_report_opts *o, uf_error *err) {
    char ha[65], hb[65];
    cJSON *pa = read_prov(o->results_a, ha, err), *pb = pa && o->results_b ? read_prov(o->results_b, hb, err) : NULL;
    char *out_dir = out_folder(o);
    rb b = {0};
    int rc = !pa || (o->results_b && !pb) ? err->code : !out_dir ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory") : 0;
    if (!rc) rc = pb ? rp_compare(&b, o, pa, pb, out_dir, err) : one_run(&b, o, pa, ha, out_dir, err);
    if (!rc && (b.oom || !b.p)) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the report");
    cJSON_Delete(pa), cJSON_Delete(pb);
    free(out_dir);
    if (rc) { free(b.p); return NULL; }
    return b.p;
}

int uf_report_write(const uf_report_opts *o, uf_error *err) {
    char *text = uf_report_text(o, err);
    if (!text) return err->code;
    int rc = o->out_path ? uf_fs_write_atomic(o->out_path, NULL, text, strlen(text), 0644, 0, err)
                         : uf_publish_bytes(o->results_a, "report.html", text, strlen(text), err);
    free(text);
    return rc;
}
