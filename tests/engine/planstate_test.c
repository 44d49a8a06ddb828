/* tests/engine/planstate_test.c: the per-workflow plan state (engine/planstate.c) and what a
 * no-op rerun writes: nothing but the provenance; a damaged, foreign or old-format state
 * costs look-ups, never a recomputation or a wrong hit. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "engine/planstate.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static const char kWf[] =
    "name: st\n"
    "results: res\n"
    "stages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a, value: 0.25}\n"
    "  b:\n    run: t_count\n    inputs: {in: a.out}\n    params: {counter: %1$s/count, tag: b}\n"
    "  c:\n    run: t_count\n    inputs: {in: b.out}\n    params: {counter: %1$s/count, tag: c}\n";

typedef struct fx { char *dir; char wf[4096], counter[4096]; } fx;

static void fx_init(fx *f) {
    f->dir = uf_test_tmpdir();
    th_path(f->wf, sizeof f->wf, f->dir, "wf.yaml");
    th_path(f->counter, sizeof f->counter, f->dir, "count");
    char text[4096];
    th_fill(text, sizeof text, kWf, f->dir);
    th_write(f->wf, text);
}

static void fx_free(fx *f) { th_remove_dir(f->dir); }

static int runs(const fx *f) { return th_count(f->counter, "a") + th_count(f->counter, "b") + th_count(f->counter, "c"); }

static int run(fx *f, int explain, char *log, size_t n) {
    uf_run_opts o = {0};
    o.explain = explain;
    th_run r;
    th_run_wf(f->wf, 1, &o, &r);
    int rc = r.rc;
    if (log) snprintf(log, n, "%s", r.log ? r.log : "");
    th_run_free(&r);
    return rc;
}

/* The one file in dir whose name ends in `suffix`, into out; 0 when found. */
static int find_file(const char *dir, const char *suffix, char *out, size_t n) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    struct dirent *e;
    int found = -1;
    while ((e = readdir(d)) != NULL) {
        size_t l = strlen(e->d_name), s = strlen(suffix);
        if (l > s && strcmp(e->d_name + l - s, suffix) == 0) {
            snprintf(out, n, "%s/%s", dir, e->d_name);
            found = 0;
        }
    }
    closedir(d);
    return found;
}

typedef struct ident { long long ino, mtime_ns; } ident;

static ident ident_of(const char *path) {
    struct stat sb;
    ident id = {-1, -1};
    if (stat(path, &sb) == 0) id = (ident){(long long)sb.st_ino, (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec};
    return id;
}

static int same(ident a, ident b) { return a.ino == b.ino && a.mtime_ns == b.mtime_ns && a.ino >= 0; }

static void a_noop_rerun_writes_only_the_provenance(void) {
    fx f;
    fx_init(&f);
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    CHECK_INT(run(&f, 0, NULL, 0), 0); /* the second run writes the parsed-YAML memo */
    char plan_dir[4200], plan[4400], runs_dir[4200], rec[4400], ymemo_dir[4200], ymemo[4400], prov[4400], res[4200];
    snprintf(plan_dir, sizeof plan_dir, "%s/.unwrapflow/state/plan", f.dir);
    snprintf(runs_dir, sizeof runs_dir, "%s/.unwrapflow/state/runs", f.dir);
    snprintf(ymemo_dir, sizeof ymemo_dir, "%s/.unwrapflow/state/yaml", f.dir);
    snprintf(res, sizeof res, "%s/res", f.dir);
    snprintf(prov, sizeof prov, "%s/provenance.json", res);
    CHECK_INT(find_file(plan_dir, ".tsv", plan, sizeof plan), 0);
    CHECK_INT(find_file(runs_dir, ".json", rec, sizeof rec), 0);
    CHECK_INT(find_file(ymemo_dir, ".ydoc", ymemo, sizeof ymemo), 0);
    ident p0 = ident_of(plan), r0 = ident_of(rec), y0 = ident_of(ymemo), v0 = ident_of(prov);
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    CHECK(same(ident_of(plan), p0));
    CHECK(same(ident_of(rec), r0));
    CHECK(same(ident_of(ymemo), y0));
    CHECK(!same(ident_of(prov), v0)); /* a new provenance, put in place atomically */
    char leftover[4400];
    CHECK(find_file(res, ".tmp", leftover, sizeof leftover) != 0);
    DIR *d = opendir(res);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) CHECK(strstr(e->d_name, ".uf-") == NULL);
    if (d) closedir(d);
    CHECK_INT(runs(&f), 3);
    fx_free(&f);
}

static void a_damaged_or_foreign_plan_state_costs_look_ups_not_recomputation(void) {
    static const char *const kDamage[] = {
        "unwrapflow plan v9\nS\ta\tzz\n",                 /* another version */
        "unwrapflow plan v3\nD\t1\t3\nS\ta\tnot-a-key\t-\t-\t0\t0\t0\t{}\t[]\t{}\n", /* bad key */
        "unwrapflow plan v3\nD\t1\t3\nS\ta\t",            /* truncated mid-line */
        "",
    };
    for (size_t k = 0; k < sizeof kDamage / sizeof kDamage[0]; k++) {
        fx f;
        fx_init(&f);
        CHECK_INT(run(&f, 0, NULL, 0), 0);
        char plan_dir[4200], plan[4400];
        snprintf(plan_dir, sizeof plan_dir, "%s/.unwrapflow/state/plan", f.dir);
        CHECK_INT(find_file(plan_dir, ".tsv", plan, sizeof plan), 0);
        th_write(plan, kDamage[k]);
        char log[8192];
        CHECK_INT(run(&f, 1, log, sizeof log), 0);
        CHECK(strstr(log, "  cached  a (t_count)\n") && strstr(log, "  cached  c (t_count)\n"));
        CHECK_INT(runs(&f), 3);
        char *text = th_read(plan); /* rebuilt whole */
        CHECK(text && strncmp(text, "unwrapflow plan v3\nD\t", 21) == 0 && strstr(text, "\nS\tc\t"));
        free(text);
        fx_free(&f);
    }
}

static void a_param_change_is_explained_from_the_plan_state(void) {
    fx f;
    fx_init(&f);
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    char text[4096];
    th_fill(text, sizeof text, kWf, f.dir);
    char *v = strstr(text, "value: 0.25");
    memcpy(v, "value: 0.75", 11);
    th_write(f.wf, text);
    char log[8192];
    CHECK_INT(run(&f, 1, log, sizeof log), 0);
    CHECK(strstr(log, "  explain a: param 'value' changed 0.25 → 0.75\n") != NULL);
    if (!strstr(log, "changed 0.25")) fprintf(stderr, "%s\n", log);
    CHECK_INT(th_count(f.counter, "a"), 2);
    fx_free(&f);
}

static void the_json_state_of_the_previous_version_is_ignored_and_removed(void) {
    fx f;
    fx_init(&f);
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    char plan_dir[4200], plan[4400], old[4400];
    snprintf(plan_dir, sizeof plan_dir, "%s/.unwrapflow/state/plan", f.dir);
    CHECK_INT(find_file(plan_dir, ".tsv", plan, sizeof plan), 0);
    snprintf(old, sizeof old, "%.*s.json", (int)(strlen(plan) - 4), plan);
    th_write(old, "{\"stages\": {\"a\": {\"key\": \"0000\"}}, \"touched_day\": 1}");
    remove(plan); /* as a cache written by the JSON version has it */
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    CHECK_INT(runs(&f), 3);
    CHECK(ident_of(old).ino < 0);
    CHECK(ident_of(plan).ino >= 0);
    fx_free(&f);
}

/* A plan state written before agents were kept (S lines of 12 fields, no agent before the
 * check) still reads: with the action files gone, every stage is still a hit (a hit without
 * the plan state would need its action). */
static void a_plan_state_without_agents_still_reads(void) {
    fx f;
    fx_init(&f);
    CHECK_INT(run(&f, 0, NULL, 0), 0);
    char plan_dir[4200], plan[4400], cmd[8600];
    snprintf(plan_dir, sizeof plan_dir, "%s/.unwrapflow/state/plan", f.dir);
    CHECK_INT(find_file(plan_dir, ".tsv", plan, sizeof plan), 0);
    char *text = th_read(plan), *old = text ? calloc(strlen(text) + 1, 1) : NULL;
    size_t k = 0, lines = 0;
    for (char *line = text; old && line && *line;) {
        char *nl = strchr(line, '\n');
        size_t n = nl ? (size_t)(nl - line) : strlen(line);
        char *agent = n > 19 ? line + n - 19 : NULL; /* "\t-\t<16 hex>": an S line's empty agent */
        if (!strncmp(line, "S\t", 2) && agent && !strncmp(agent, "\t-\t", 3)) {
            char check[17];
            memcpy(old + k, line, (size_t)(agent - line)), k += (size_t)(agent - line);
            uf_pstate_line_check(line, (size_t)(agent - line), check);
            k += (size_t)sprintf(old + k, "\t%s\n", check);
            lines++;
        } else {
            memcpy(old + k, line, n), k += n;
            old[k++] = '\n';
        }
        line = nl ? nl + 1 : NULL;
    }
    CHECK_INT((int)lines, 3);
    if (old) th_write(plan, old);
    free(text), free(old);
    snprintf(cmd, sizeof cmd, "rm -rf '%s/.unwrapflow/actions'", f.dir);
    CHECK_INT(system(cmd), 0);
    char log[8192];
    CHECK_INT(run(&f, 1, log, sizeof log), 0);
    CHECK(strstr(log, "  cached  a (t_count)\n") && strstr(log, "  cached  c (t_count)\n"));
    CHECK_INT(runs(&f), 3);
    fx_free(&f);
}

int main(void) {
    UF_RUN(a_plan_state_without_agents_still_reads);
    UF_RUN(a_noop_rerun_writes_only_the_provenance);
    UF_RUN(a_damaged_or_foreign_plan_state_costs_look_ups_not_recomputation);
    UF_RUN(a_param_change_is_explained_from_the_plan_state);
    UF_RUN(the_json_state_of_the_previous_version_is_ignored_and_removed);
    return uf_test_done();
}
