/* tests/engine/crate_test.c: the RO-Crate of a run (engine/crate.c) on the test-only stages:
 * a run with misses, cache hits (across runs and within one, two steps with one key), a
 * failed stage and a stage skipped after it.  The crate, in place and packed, is loaded as
 * JSON-LD with the contexts kept in tests/data/ro-crate and checked against every MUST and
 * SHOULD of the profiles by tests/tools/check_crate.py (Debian's python3-pyld and
 * python3-rdflib); this file checks what the profiles leave to the engine: which steps say
 * they were reused, what points where, that nothing is invented, that the bytes are the
 * same for the same run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "engine/crate.h"
#include "engine/fs.h"
#include "engine/run.h"
#include "tests/engine/run_helpers.h"
#include "tests/engine/test_stages.h"
#include "tests/test.h"

static const char kWorkflow[] =
    "name: crate_demo\n"
    "description: hits, misses and a failure\n"
    "metadata:\n"
    "  license: CC-BY-4.0\n"
    "  version: '1.0'\n"
    "  url: https://example.org/crate_demo\n"
    "  keywords: [test]\n"
    "  authors: [{name: Ada Lovelace, orcid: 0000-0002-1825-0097, affiliation: Analytical Engines}]\n"
    "  agent: {name: Grace Hopper, email: grace@example.org}\n"
    "  date_created: 2026-12-01\n"
    "  publisher: {name: Hedy Lamarr, orcid: 0000-0002-1825-0097}\n"
    "vars: {v: 2, tag: hello}\n"
    "results: res\n"
    "stages:\n"
    "  read: {run: t_read, params: {counter: %1$s/count, file: in.txt}}\n"
    "  a:\n"
    "    run: t_count\n"
    "    inputs: {in: read.out}\n"
    "    params: {counter: %1$s/count, tag: \"${tag}\", value: \"${v}\"}\n"
    "    publish: {out: [a/out.txt, a/copy.up]}\n"
    "  b: {run: t_count, inputs: {in: a.out}, params: {counter: %1$s/count, value: -1}}\n"
    "  c1: {run: t_const, inputs: {in: a.out}, params: {counter: %1$s/count}, publish: {out: c1/out.txt}}\n"
    "  c2: {run: t_const, inputs: {in: a.out}, params: {counter: %1$s/count}, publish: {out: c2/out.txt}}\n"
    "  pair: {run: t_pair, inputs: {a: b.out, b: c1.out}, params: {counter: %1$s/count}}\n"
    "  bad: {run: t_fail, params: {counter: %1$s/count, tag: boom}}\n"
    "  after_bad: {run: t_count, inputs: {in: bad.out}, params: {counter: %1$s/count}}\n";

static const cJSON *entity(const cJSON *doc, const char *id) {
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(doc, "@graph")) {
        const cJSON *i = cJSON_GetObjectItemCaseSensitive(e, "@id");
        if (cJSON_IsString(i) && !strcmp(i->valuestring, id)) return e;
    }
    return NULL;
}

static const char *ref(const cJSON *e, const char *key) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(e, key);
    if (cJSON_IsArray(v)) v = v->child;
    const cJSON *id = cJSON_GetObjectItemCaseSensitive(v, "@id");
    return cJSON_IsString(id) ? id->valuestring : NULL;
}

static const char *str(const cJSON *e, const char *key) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(e, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* Runs the profile checker on a crate folder; its exit status (its output goes to the log). */
static int check_profiles(const char *crate_dir, int packed) {
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 -c 'import pyld, rdflib' 2>/dev/null");
    if (system(cmd) != 0) {
        fprintf(stderr, "python3-pyld or python3-rdflib is missing: run scripts/install-deps.sh\n");
        return -1; /* a failure, not a skip: the crate would go unchecked */
    }
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s/tests/tools/check_crate.py' '%s' '%s/tests/data/ro-crate'%s >&2",
             uf_test_source_dir(), crate_dir, uf_test_source_dir(), packed ? " --packed" : "");
    return system(cmd);
}

static void run(const char *dir, const char *const *sets, size_t n_sets, int report, th_run *r) {
    char wf[4200];
    th_path(wf, sizeof wf, dir, "wf.yaml");
    uf_run_opts o = {0};
    o.sets = sets, o.n_sets = n_sets, o.report = report;
    th_run_wf(wf, 1, &o, r);
}

static void a_run_with_hits_misses_and_a_failure_should_meet_the_profiles(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[4096], res[4200];
    th_fill(text, sizeof text, kWorkflow, dir);
    th_path(path, sizeof path, dir, "wf.yaml");
    th_write(path, text);
    th_path(path, sizeof path, dir, "in.txt");
    th_write(path, "an input\n");
    th_path(res, sizeof res, dir, "res");
    th_run r;
    run(dir, NULL, 0, 0, &r);
    CHECK_INT(r.rc, UF_ESTAGE);
    th_run_free(&r);
    const char *set[] = {"b.value=3"};
    run(dir, set, 1, 1, &r); /* read, a, c1, c2 hit; b and pair run; bad fails again */
    CHECK_INT(r.rc, UF_ESTAGE);
    th_run_free(&r);
    th_path(path, sizeof path, res, "ro-crate-metadata.json");
    char *json = th_read(path);
    cJSON *doc = json ? cJSON_Parse(json) : NULL;
    CHECK(doc != NULL);
    /* the steps: reused, ran, failed; none for the skipped one, whose step is still listed */
    static const char *const kReused[] = {"read", "a", "c1", "c2"}, *const kRan[] = {"b", "pair"};
    char id[256];
    for (size_t i = 0; i < 4; i++) {
        snprintf(id, sizeof id, "#control/%s", kReused[i]);
        const cJSON *c = entity(doc, id);
        CHECK(c && strstr(str(c, "name"), "reused from the cache") && strstr(str(c, "description"), "not executed in this run"));
    }
    for (size_t i = 0; i < 2; i++) {
        snprintf(id, sizeof id, "#control/%s", kRan[i]);
        CHECK(entity(doc, id) && !strstr(str(entity(doc, id), "name"), "reused"));
    }
    CHECK(entity(doc, "#control/after_bad") == NULL && entity(doc, "#step/after_bad") != NULL);
    /* c1 and c2 have one key: one execution, two steps pointing to it, both results listed */
    const char *x1 = ref(entity(doc, "#control/c1"), "object"), *x2 = ref(entity(doc, "#control/c2"), "object");
    CHECK(x1 && x2 && !strcmp(x1, x2));
    const cJSON *act = x1 ? entity(doc, x1) : NULL, *rs, *f;
    int n_results = 0;
    cJSON_ArrayForEach(rs, cJSON_GetObjectItemCaseSensitive(act, "result")) {
        const cJSON *i = cJSON_GetObjectItemCaseSensitive(rs, "@id");
        n_results += cJSON_IsString(i) && (!strcmp(i->valuestring, "c1/out.txt") || !strcmp(i->valuestring, "c2/out.txt"));
    }
    CHECK_INT(n_results, 2);
    /* the failure, with its text */
    const cJSON *bad = entity(doc, ref(entity(doc, "#control/bad"), "object") ? ref(entity(doc, "#control/bad"), "object") : "");
    CHECK(bad && !strcmp(ref(bad, "actionStatus"), "http://schema.org/FailedActionStatus") &&
          strstr(str(bad, "error"), "deliberate failure of 'boom'"));
    /* a converted copy says so; report.html made from this provenance is listed */
    f = entity(doc, "a/copy.up");
    CHECK(f && strstr(str(f, "description"), "converted"));
    /* ... and records both hashes: its bytes' (sha256) and the artifact's it was converted from */
    const cJSON *art = f ? entity(doc, ref(f, "isBasedOn") ? ref(f, "isBasedOn") : "") : NULL;
    const cJSON *plain = entity(doc, "a/out.txt");
    CHECK(art && plain && str(art, "sha256") && str(plain, "sha256") && !strcmp(str(art, "sha256"), str(plain, "sha256")));
    CHECK(f && str(f, "sha256") && art && strcmp(str(f, "sha256"), str(art, "sha256")) != 0);
    /* an output nobody published is its cache artifact, the result of its stage */
    const cJSON *b_act = entity(doc, ref(entity(doc, "#control/b"), "object") ? ref(entity(doc, "#control/b"), "object") : "");
    const char *b_res = b_act ? ref(b_act, "result") : NULL;
    CHECK(b_res && !strncmp(b_res, "#artifact/", 10) && entity(doc, b_res) && str(entity(doc, b_res), "sha256"));
    CHECK(entity(doc, "report.html") != NULL);
    cJSON_Delete(doc);
    CHECK_INT(check_profiles(res, 0), 0);
    /* the same provenance and files give the same bytes, hashed through the memo or not */
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(res, &err);
    uf_crate_opts o = {.results_dir = res};
    uf_registry reg;
    uf_test_registry(&reg, 1);
    o.reg = &reg;
    uf_crate c1, c2;
    CHECK_OK(uf_crate_build(prov, &o, &c1, &err), &err);
    CHECK_OK(uf_crate_build(prov, &o, &c2, &err), &err);
    CHECK_STR(c1.json, c2.json);
    CHECK_STR(c1.json, json);
    uf_crate_free(&c1), uf_crate_free(&c2);
    /* packed: the workflow and the input inside, README.md listed; unpacked here and checked */
    o.packed = 1, o.readme = "# crate_demo\n";
    CHECK_OK(uf_crate_build(prov, &o, &c1, &err), &err);
    char out[4200];
    th_path(out, sizeof out, dir, "packed");
    int seen = 0;
    for (size_t i = 0; i < c1.n_members; i++) {
        char dst[8400], *slash;
        snprintf(dst, sizeof dst, "%s/%s", out, c1.members[i].rel);
        slash = strrchr(dst, '/');
        *slash = '\0';
        uf_fs_mkdir_p(dst, 0777, &err);
        *slash = '/';
        if (c1.members[i].src) CHECK_OK(uf_fs_copy_file(c1.members[i].src, dst, 0644, &err), &err);
        else CHECK_OK(uf_fs_write_atomic(dst, NULL, c1.members[i].data, c1.members[i].n, 0644, 0, &err), &err);
        seen += !strcmp(c1.members[i].rel, "workflow/wf.yaml") || !strcmp(c1.members[i].rel, "inputs/in.txt") ||
                !strcmp(c1.members[i].rel, "README.md");
    }
    CHECK_INT(seen, 3);
    th_path(path, sizeof path, out, "ro-crate-metadata.json");
    CHECK_OK(uf_fs_write_atomic(path, NULL, c1.json, strlen(c1.json), 0644, 0, &err), &err);
    CHECK_INT(check_profiles(out, 1), 0);
    uf_crate_free(&c1);
    /* a third run without --report: the page left over is of another run, so not listed */
    run(dir, set, 1, 0, &r);
    th_run_free(&r);
    free(json);
    th_path(path, sizeof path, res, "ro-crate-metadata.json");
    json = th_read(path);
    CHECK(json && !strstr(json, "\"report.html\""));
    free(json);
    cJSON_Delete(prov);
    th_remove_dir(dir);
}

static void nothing_should_be_invented_without_metadata(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[2048];
    th_fill(text, sizeof text, "results: res\nstages:\n  a: {run: t_count, params: {counter: %1$s/count}}\n", dir);
    th_path(path, sizeof path, dir, "wf.yaml");
    th_write(path, text);
    th_run r;
    run(dir, NULL, 0, 0, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    th_path(path, sizeof path, dir, "res/ro-crate-metadata.json");
    char *json = th_read(path);
    CHECK(json != NULL);
    static const char *const kUnknown[] = {
        "\"license\"",  "\"author\"",      "\"creator\"",     "\"agent\"",
        "\"keywords\"", "\"dateCreated\"", "\"sdPublisher\"", "bioschemas.org/profiles"};
    for (size_t i = 0; json && i < sizeof kUnknown / sizeof kUnknown[0]; i++)
        if (strstr(json, kUnknown[i])) uf_test_fail_(__FILE__, __LINE__, "crate has %s without metadata", kUnknown[i]);
    /* a url only for the libraries (their home pages, which the engine knows) */
    cJSON *doc = json ? cJSON_Parse(json) : NULL;
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(doc, "@graph")) {
        const char *id = str(e, "@id");
        if (!cJSON_GetObjectItemCaseSensitive(e, "url")) continue;
        if (!id || strncmp(id, "#library/", 9))
            uf_test_fail_(__FILE__, __LINE__, "crate gives %s a url without metadata", id ? id : "?");
    }
    cJSON_Delete(doc);
    free(json);
    th_remove_dir(dir);
}

static void a_changed_input_should_stop_a_packed_crate_but_not_the_run(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[2048], res[4200];
    th_fill(text, sizeof text, "results: res\nstages:\n  r: {run: t_read, params: {counter: %1$s/count, file: in.txt}}\n", dir);
    th_path(path, sizeof path, dir, "wf.yaml");
    th_write(path, text);
    th_path(path, sizeof path, dir, "in.txt");
    th_write(path, "first\n");
    th_run r;
    run(dir, NULL, 0, 0, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    th_write(path, "second, longer\n");
    th_path(res, sizeof res, dir, "res");
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(res, &err);
    uf_crate_opts o = {.results_dir = res, .packed = 1};
    uf_crate c;
    CHECK_INT(uf_crate_build(prov, &o, &c, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "in.txt' has changed since the run") != NULL);
    /* in place: the crate says what the run read (its sha256), and no size */
    uf_error_clear(&err);
    o.packed = 0;
    CHECK_OK(uf_crate_build(prov, &o, &c, &err), &err);
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(prov, "stages"), 0),
                                                      "input_files");
    const char *hex = str(cJSON_GetObjectItemCaseSensitive(p, "file"), "sha256");
    cJSON *doc = c.json ? cJSON_Parse(c.json) : NULL;
    char uri[4300];
    snprintf(uri, sizeof uri, "file://%s/in.txt", dir);
    const cJSON *e = entity(doc, uri);
    CHECK(e && hex && !strcmp(str(e, "sha256"), hex) && !cJSON_GetObjectItemCaseSensitive(e, "contentSize"));
    cJSON_Delete(doc);
    uf_crate_free(&c);
    cJSON_Delete(prov);
    th_remove_dir(dir);
}

/* The crate of the run in `res` built afresh from its provenance, or NULL. */
static char *full_build_of(const char *res) {
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(res, &err);
    uf_registry reg;
    uf_test_registry(&reg, 1);
    uf_crate_opts o = {.results_dir = res, .reg = &reg};
    uf_crate c;
    char *json = NULL;
    if (prov && !uf_crate_build(prov, &o, &c, &err)) json = strdup(c.json), uf_crate_free(&c);
    cJSON_Delete(prov);
    return json;
}

/* Issue 18: a no-op rerun splices its start, end, run id and provenance.json's hash into the
 * crate written last (engine/crate_memo.c) instead of building it again: the same bytes as a
 * full build; and anything else (here a changed parameter) builds in full. */
static void a_no_op_rerun_should_splice_the_bytes_of_a_full_build(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[2048], res[4200];
    th_fill(text, sizeof text,
            "name: splice_demo\nvars: {v: 1}\nresults: res\nstages:\n"
            "  a: {run: t_count, params: {counter: %1$s/count, value: \"${v}\"}}\n"
            "  b: {run: t_count, inputs: {in: a.out}, params: {counter: %1$s/count}, publish: {out: b/b.txt}}\n",
            dir);
    th_path(path, sizeof path, dir, "wf.yaml");
    th_write(path, text);
    th_path(res, sizeof res, dir, "res");
    th_path(path, sizeof path, res, "ro-crate-metadata.json");
    th_run r;
    char *last = NULL;
    for (int i = 0; i < 3; i++) { /* all misses; all hits (in full: the hits are new); hits again (spliced) */
        run(dir, NULL, 0, 0, &r);
        CHECK_INT(r.rc, 0);
        th_run_free(&r);
        char *now = th_read(path), *full = full_build_of(res);
        CHECK(now && full && !strcmp(now, full));
        if (i == 2) CHECK(last && now && strcmp(last, now) != 0); /* its own start and end */
        free(last), free(full);
        last = now;
    }
    /* the splice is what ran: a same-size edit of the crate, its mtime put back, carries over */
    struct stat st;
    CHECK(stat(path, &st) == 0);
    char *at = last ? strstr(last, "splice_demo") : NULL;
    CHECK(at != NULL);
    if (at) memcpy(at, "SPLICE_demo", 11);
    FILE *f = fopen(path, "r+b");
    CHECK(f && last && fwrite(last, 1, strlen(last), f) == strlen(last));
    if (f) fclose(f);
    const struct timespec times[2] = {st.st_atim, st.st_mtim};
    CHECK(utimensat(AT_FDCWD, path, times, 0) == 0);
    run(dir, NULL, 0, 0, &r);
    th_run_free(&r);
    char *now = th_read(path);
    CHECK(now && strstr(now, "SPLICE_demo"));
    free(now);
    /* a change of parameter: built in full again (the edit is gone) */
    const char *set[] = {"a.value=2"};
    run(dir, set, 1, 0, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    now = th_read(path);
    char *full = full_build_of(res);
    CHECK(now && full && !strcmp(now, full) && !strstr(now, "SPLICE_demo"));
    free(now), free(full), free(last);
    th_remove_dir(dir);
}

/* The agent of the workflow file's metadata as a Person's name, through an action's agent. */
static const char *agent_name(const cJSON *doc, const cJSON *action) {
    const char *pid = ref(action, "agent");
    return pid ? str(entity(doc, pid), "name") : NULL;
}

static cJSON *crate_of(const char *res) {
    char path[4200];
    th_path(path, sizeof path, res, "ro-crate-metadata.json");
    char *json = th_read(path);
    cJSON *doc = json ? cJSON_Parse(json) : NULL;
    free(json);
    return doc;
}

/* Stage a reused from the cache: its CreateAction (the earlier run's) names who ran that
 * run, whatever the metadata says now; the ControlAction and the run name this run's agent.
 * Through the plan state (second run) and through the action file (third, state removed). */
static void a_reused_action_should_name_who_ran_it(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[2048], res[4200], cmd[8400];
    static const char kAgentWf[] = "metadata:\n  agent: {name: %s}\nresults: res\nstages:\n"
                                   "  a: {run: t_count, params: {counter: %s/count}}\n";
    th_path(path, sizeof path, dir, "wf.yaml");
    th_path(res, sizeof res, dir, "res");
    const char *who[] = {"Grace Hopper", "Ada Lovelace", "Ada Lovelace"};
    for (int k = 0; k < 3; k++) {
        snprintf(text, sizeof text, kAgentWf, who[k], dir);
        th_write(path, text);
        if (k == 2) { /* hits from the action files alone */
            snprintf(cmd, sizeof cmd, "rm -rf '%s/.unwrapflow/state/plan'", dir);
            CHECK_INT(system(cmd), 0);
        }
        th_run r;
        run(dir, NULL, 0, 0, &r);
        CHECK_INT(r.rc, 0);
        th_run_free(&r);
        cJSON *doc = crate_of(res);
        const cJSON *ctl = entity(doc, "#control/a");
        const cJSON *act = ctl ? entity(doc, ref(ctl, "object")) : NULL;
        CHECK(act != NULL);
        const char *made_by = act ? agent_name(doc, act) : NULL, *now = ctl ? agent_name(doc, ctl) : NULL;
        if (!made_by || strcmp(made_by, "Grace Hopper"))
            uf_test_fail_(__FILE__, __LINE__, "run %d: the action's agent is %s, not Grace Hopper", k + 1, made_by ? made_by : "(none)");
        if (!now || strcmp(now, who[k]))
            uf_test_fail_(__FILE__, __LINE__, "run %d: the control action's agent is %s, not %s", k + 1, now ? now : "(none)", who[k]);
        cJSON_Delete(doc);
    }
    th_remove_dir(dir); /* the profiles' "a reused action has an agent": the first test's checker */
}

/* A build configured with -DUF_HOME_PAGE records the url in provenance.json's engine; the
 * crate then gives it to unwrapflow and to every stage's tool, and without it to neither
 * (nothing_should_be_invented_without_metadata).  The provenance is edited here as such a
 * build would write it. */
static void a_home_page_in_the_provenance_should_be_the_tools_url(void) {
    char *dir = uf_test_tmpdir(), path[4200], text[2048], res[4200];
    th_fill(text, sizeof text, "results: res\nstages:\n  a: {run: t_count, params: {counter: %1$s/count}}\n", dir);
    th_path(path, sizeof path, dir, "wf.yaml");
    th_write(path, text);
    th_path(res, sizeof res, dir, "res");
    th_run r;
    run(dir, NULL, 0, 0, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    uf_error err;
    uf_error_clear(&err);
    cJSON *prov = uf_crate_read_provenance(res, &err);
    cJSON *engine = cJSON_GetObjectItemCaseSensitive(prov, "engine");
    CHECK(engine != NULL && !cJSON_GetObjectItemCaseSensitive(engine, "url"));
    if (engine) cJSON_AddStringToObject(engine, "url", "https://example.org/unwrapflow");
    char *t = prov ? cJSON_Print(prov) : NULL;
    th_path(path, sizeof path, res, "provenance.json");
    if (t) CHECK_OK(uf_fs_write_atomic(path, NULL, t, strlen(t), 0644, 0, &err), &err);
    free(t);
    cJSON_Delete(prov);
    char *json = full_build_of(res);
    cJSON *doc = json ? cJSON_Parse(json) : NULL;
    const char *u = str(entity(doc, "#unwrapflow"), "url"), *tu = str(entity(doc, "#tool/t_count"), "url");
    CHECK(u && !strcmp(u, "https://example.org/unwrapflow"));
    CHECK(tu && !strcmp(tu, "https://example.org/unwrapflow"));
    cJSON_Delete(doc);
    free(json);
    th_remove_dir(dir);
}

int main(void) {
    UF_RUN(a_run_with_hits_misses_and_a_failure_should_meet_the_profiles);
    UF_RUN(nothing_should_be_invented_without_metadata);
    UF_RUN(a_reused_action_should_name_who_ran_it);
    UF_RUN(a_home_page_in_the_provenance_should_be_the_tools_url);
    UF_RUN(a_changed_input_should_stop_a_packed_crate_but_not_the_run);
    UF_RUN(a_no_op_rerun_should_splice_the_bytes_of_a_full_build);
    return uf_test_done();
}
