/* tests/engine/report_test.c: `unwrapflow cite` (engine/cite.c) and report.html
 * (engine/report.c, engine/report_compare.c) on a run of the test-only stages with misses,
 * hits and a failure: the methods paragraph names what ran in order with exactly the
 * parameters that differ from the schemas' defaults, and every number in it is one of the
 * provenance's; the page marks non-default parameters, lists each output file with its size
 * and SHA-256, and is the same for the same run; two runs compared show what differs. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "engine/cite.h"
#include "engine/crate.h"
#include "engine/hash.h"
#include "engine/report.h"
#include "engine/run.h"
#include "tests/engine/run_helpers.h"
#include "tests/engine/test_stages.h"
#include "tests/test.h"

static const char kWorkflow[] =
    "name: report_demo\n"
    "vars: {v: 2.5}\n"
    "results: res\n"
    "stages:\n"
    "  read: {run: t_read, params: {counter: %1$s/count, file: in.txt}}\n"
    "  a:\n"
    "    run: t_count\n"
    "    inputs: {in: read.out}\n"
    "    params: {counter: %1$s/count, tag: t1, value: \"${v}\", delta: 1.0e-4}\n"
    "    publish: {out: [a/out.txt, a/copy.up]}\n"
    "  b: {run: t_count, inputs: {in: a.out}, params: {counter: %1$s/count, value: -1}}\n"
    "  bad: {run: t_fail, params: {counter: %1$s/count, tag: boom}}\n"
    "  after: {run: t_count, inputs: {in: bad.out}, params: {counter: %1$s/count}}\n";

typedef struct fx { char *dir; char res[4200], res2[4200]; } fx;
static fx g_fx; /* the runs every check reads (made once in main) */

static void run_in(fx *f, const char *results, const char *set) {
    char wf[4200];
    th_path(wf, sizeof wf, f->dir, "wf.yaml");
    uf_run_opts o = {0};
    const char *sets[1] = {set};
    o.sets = sets, o.n_sets = set ? 1 : 0, o.results_dir = results;
    th_run r;
    th_run_wf(wf, 1, &o, &r);
    CHECK_INT(r.rc, UF_ESTAGE);
    th_run_free(&r);
}

static void setup(fx *f) {
    char path[4200], text[4096];
    f->dir = uf_test_tmpdir();
    th_fill(text, sizeof text, kWorkflow, f->dir);
    th_path(path, sizeof path, f->dir, "wf.yaml");
    th_write(path, text);
    th_path(path, sizeof path, f->dir, "in.txt");
    th_write(path, "input\n");
    th_path(f->res, sizeof f->res, f->dir, "res");
    th_path(f->res2, sizeof f->res2, f->dir, "res2");
    run_in(f, NULL, NULL);
    run_in(f, NULL, "b.value=3"); /* read and a hit, b runs, bad fails, after is skipped */
    run_in(f, f->res2, "b.value=7");
}

/* every scalar of the provenance, as text (numbers in canonical form), into a list */
static void scalars(const cJSON *v, char ***list, size_t *n) {
    if (cJSON_IsObject(v) || cJSON_IsArray(v)) {
        for (const cJSON *c = v->child; c; c = c->next) scalars(c, list, n);
        return;
    }
    char *t = cJSON_IsString(v) ? strdup(v->valuestring) : uf_json_canonical(v);
    *list = realloc(*list, (*n + 1) * sizeof **list);
    (*list)[(*n)++] = t;
}

static void cite_should_say_what_ran_with_the_provenance_numbers(void) {
    fx *f = &g_fx;
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(f->res, &err);
    uf_registry reg;
    uf_test_registry(&reg, 1);
    char ppath[4300], phex[65];
    uf_hash ph;
    th_path(ppath, sizeof ppath, f->res, "provenance.json");
    CHECK_OK(uf_hash_file(ppath, &ph, &err), &err);
    uf_hash_hex(&ph, phex);
    char *text = prov ? uf_cite_text(prov, phex, &reg, 0) : NULL, *md = prov ? uf_cite_text(prov, NULL, &reg, 1) : NULL;
    CHECK(text && md);
    if (!text || !md) return;
    /* the stages that computed, in order, with exactly their non-default parameters */
    char want[4096];
    snprintf(want, sizeof want, "(1) read, t_read version 1: counter = %s/count, file = in.txt; (2) a, t_count version 1: "
             "counter = %s/count, tag = t1, value = 2.5; (3) b, t_count version 1: counter = %s/count, value = 3.",
             f->dir, f->dir, f->dir);
    CHECK(strstr(text, want) != NULL);
    if (!strstr(text, want)) fprintf(stderr, "got: %s\nwant: %s\n", text, want);
    CHECK(strstr(text, "delta") == NULL); /* 1.0e-4 is t_count's default */
    CHECK(strstr(text, "2 of these stages were restored from unwrapflow's cache") != NULL);
    CHECK(strstr(text, "stage bad failed (deliberate failure of 'boom')") != NULL);
    CHECK(strstr(text, "stage after was skipped") != NULL);
    CHECK(strstr(md, "`read`, `t_read` version 1: `counter` = `") != NULL);
    CHECK(strstr(text, uf_cite_reference) && strstr(text, "2023.04.12.536640") && strstr(text, uf_cite_doi));
    /* the engine, its commit, the libraries, the workflow's and the input's SHA-256 */
    const cJSON *eng = cJSON_GetObjectItemCaseSensitive(prov, "engine"), *l, *s, *x;
    CHECK(strstr(text, cJSON_GetObjectItemCaseSensitive(eng, "commit")->valuestring) != NULL);
    cJSON_ArrayForEach(l, cJSON_GetObjectItemCaseSensitive(prov, "libraries")) {
        char lib[300];
        snprintf(lib, sizeof lib, "%s %s", l->string, l->valuestring);
        if (!strncmp(l->valuestring, l->string, strlen(l->string))) snprintf(lib, sizeof lib, "%s", l->valuestring);
        if (!strstr(text, lib)) uf_test_fail_(__FILE__, __LINE__, "cite lacks '%s'", lib);
    }
    cJSON_ArrayForEach(s, cJSON_GetObjectItemCaseSensitive(prov, "stages"))
        cJSON_ArrayForEach(x, cJSON_GetObjectItemCaseSensitive(s, "input_files"))
            CHECK(strstr(text, cJSON_GetObjectItemCaseSensitive(x, "sha256")->valuestring) != NULL);
    /* every number of the paragraph (not the reference, not the step ordinals "(k)" and the
     * count of cached stages) is a value of the provenance */
    char **vals = NULL;
    size_t nv = 0;
    scalars(prov, &vals, &nv);
    vals = realloc(vals, (nv + 1) * sizeof *vals);
    vals[nv++] = strdup(phex); /* the provenance file's own hash */
    char *para = strdup(text);
    *strstr(para, "\n\n") = '\0';
    for (char *p = para; *p;) {
        size_t k = strcspn(p, " ,;:()`'");
        if (k && isdigit((unsigned char)p[0]) && !(p > para && p[-1] == '(') && strncmp(p, "2 of", 4) != 0) {
            char tok[256];
            snprintf(tok, sizeof tok, "%.*s", (int)(k && p[k - 1] == '.' ? k - 1 : k), p);
            int found = 0; /* a value, or a word of a text value ("OpenSSL 3.0.19 27 Jan 2026") */
            for (size_t i = 0; i < nv && !found; i++) {
                const char *v = vals[i], *at = v ? strstr(v, tok) : NULL;
                size_t n = strlen(tok);
                found = at && (at == v || at[-1] == ' ') && (at[n] == '\0' || at[n] == ' ');
            }
            if (!found) uf_test_fail_(__FILE__, __LINE__, "cite has '%s', which the provenance does not", tok);
        }
        p += k ? k : 1;
    }
    for (size_t i = 0; i < nv; i++) free(vals[i]);
    free(vals), free(para), free(text), free(md);
    cJSON_Delete(prov);
}

static void report_should_show_each_stage_and_be_deterministic(void) {
    fx *f = &g_fx;
    uf_registry reg;
    uf_test_registry(&reg, 1);
    uf_report_opts o = {.results_a = f->res, .reg = &reg};
    uf_error err;
    uf_error_clear(&err);
    char *a = uf_report_text(&o, &err), *b = uf_report_text(&o, &err);
    CHECK(a && b);
    if (!a || !b) { free(a), free(b); return; }
    CHECK_STR(a, b);
    /* the marker the crate looks for: the provenance's sha256 */
    char path[4300], marker[200];
    uf_hash h;
    th_path(path, sizeof path, f->res, "provenance.json");
    CHECK_OK(uf_hash_file(path, &h, &err), &err);
    char hex[65];
    uf_hash_hex(&h, hex);
    snprintf(marker, sizeof marker, "<meta name=\"unwrapflow-provenance-sha256\" content=\"%s\">", hex);
    CHECK(strstr(a, marker) != NULL);
    static const char *const kWant[] = {
        "<span class=\"badge cached\">cached</span>", "<span class=\"badge ran\">ran</span>",
        "<span class=\"badge failed\">failed</span>", "<span class=\"badge skipped\">skipped</span>",
        "<details id=\"stage-bad\" open>", "deliberate failure of 'boom'",
        /* a non-default value marked, a default one not */
        "<tr class=\"changed\"><td>tag</td><td>t1 <span class=\"mark\"", "<tr><td>delta</td><td>0.0001</td><td>0.0001</td></tr>",
        "<a href=\"a/copy.up\">a/copy.up</a>", "<tr><td>value</td><td class=\"num\">2.5</td></tr>",
        "(this program draws no stage graph)",
    };
    for (size_t i = 0; i < sizeof kWant / sizeof kWant[0]; i++)
        if (!strstr(a, kWant[i])) uf_test_fail_(__FILE__, __LINE__, "report lacks '%s'", kWant[i]);
    /* the copy's own size and sha256 (it is converted: not the object's hash) */
    char *up = NULL;
    th_path(path, sizeof path, f->res, "a/copy.up");
    up = th_read(path);
    uf_hash_bytes(up, strlen(up), &h);
    uf_hash_hex(&h, hex);
    char row[400];
    snprintf(row, sizeof row, "<td class=\"num\">%zu B</td><td class=\"hash\">%s</td>", strlen(up), hex);
    CHECK(strstr(a, row) != NULL);
    free(up), free(a), free(b);
}

static void two_runs_compared_should_show_what_differs(void) {
    fx *f = &g_fx;
    uf_registry reg;
    uf_test_registry(&reg, 1);
    uf_report_opts o = {.results_a = f->res, .results_b = f->res2, .reg = &reg};
    uf_error err;
    uf_error_clear(&err);
    char *t = uf_report_text(&o, &err);
    CHECK(t != NULL);
    if (!t) return;
    static const char *const kWant[] = {
        "<td>b</td><td>t_count</td>",  "value: 3 &rarr; 7",           /* the parameter */
        "the same library versions",   "1 stage with parameters that differ, 1 with metrics that changed, 1 with outputs "
                                       "that changed; 0 only in A, 0 only in B",
    };
    for (size_t i = 0; i < sizeof kWant / sizeof kWant[0]; i++)
        if (!strstr(t, kWant[i])) uf_test_fail_(__FILE__, __LINE__, "comparison lacks '%s'", kWant[i]);
    free(t);
}

/* the CLI's words for the three commands (the test CLI has no report kit) */
static int cli(const char *args, char **out) {
    char cmd[32768], path[4300];
    th_path(path, sizeof path, g_fx.dir, "cli.out");
    snprintf(cmd, sizeof cmd, "'%s/uf_test_cli' %s >'%s' 2>&1", getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".",
             args, path);
    int rc = system(cmd);
    *out = th_read(path);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void the_commands_should_answer_on_the_command_line(void) {
    fx *f = &g_fx;
    char args[12800], *out = NULL;
    snprintf(args, sizeof args, "cite '%s' --markdown", f->res);
    CHECK_INT(cli(args, &out), 0);
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(f->res, &err);
    char path[4300], hex[65];
    uf_hash h;
    th_path(path, sizeof path, f->res, "provenance.json");
    CHECK_OK(uf_hash_file(path, &h, &err), &err);
    uf_hash_hex(&h, hex);
    uf_registry reg;
    uf_test_registry(&reg, 1);
    char *md = uf_cite_text(prov, hex, &reg, 1);
    CHECK_STR(out, md);
    free(md), free(out);
    cJSON_Delete(prov);
    CHECK_INT(cli("cite", &out), 2);
    CHECK(out && strstr(out, "unwrapflow: error: missing RESULTS\nsee 'unwrapflow cite --help'"));
    free(out);
    snprintf(args, sizeof args, "cite '%s/nowhere'", f->dir);
    CHECK_INT(cli(args, &out), 2);
    CHECK(out && strstr(out, "/nowhere' has no provenance.json: not a results folder of unwrapflow"));
    free(out);
    snprintf(args, sizeof args, "export-crate '%s'", f->res);
    CHECK_INT(cli(args, &out), 2);
    CHECK(out && strstr(out, "this program cannot write zip files"));
    free(out);
    snprintf(args, sizeof args, "report '%s' -o '%s/page.html'", f->res, f->dir);
    CHECK_INT(cli(args, &out), 0);
    CHECK(out && strstr(out, "wrote '") && strstr(out, "/page.html'"));
    free(out);
    snprintf(path, sizeof path, "%s/page.html", f->dir);
    char *page = th_read(path);
    CHECK(page && strstr(page, "<title>report_demo: unwrapflow report</title>"));
    free(page);
    CHECK_INT(cli("report --bogus x", &out), 2);
    CHECK(out && strstr(out, "unknown option '--bogus'"));
    free(out);
    CHECK_INT(cli("help export-crate", &out), 0);
    CHECK(out && strstr(out, "usage: unwrapflow export-crate RESULTS [--zip FILE]"));
    free(out);
}

int main(void) {
    setup(&g_fx);
    UF_RUN(cite_should_say_what_ran_with_the_provenance_numbers);
    UF_RUN(report_should_show_each_stage_and_be_deterministic);
    UF_RUN(two_runs_compared_should_show_what_differs);
    UF_RUN(the_commands_should_answer_on_the_command_line);
    th_remove_dir(g_fx.dir);
    return uf_test_done();
}
