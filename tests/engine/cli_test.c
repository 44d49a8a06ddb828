/* tests/engine/cli_test.c: the CLI as a process (uf_test_cli, the CLI on the test registry):
 * exit statuses and messages, kill -9 of the engine then resume, two concurrent runs on one
 * cache, -j 2 byte-identical to -j 1, SIGINT, help/stages/schema/version, gc. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/hash.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static char g_cli[4096];

typedef struct proc {
    pid_t pid;
    char out[4200], err[4200]; /* files */
} proc;

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_s(double s) {
    struct timespec d = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&d, NULL);
}

/* Starts the CLI with args (NULL-terminated), stdout/stderr into files in dir. */
static void spawn(proc *p, const char *dir, const char *name, const char *const *args) {
    snprintf(p->out, sizeof p->out, "%s/%s.out", dir, name);
    snprintf(p->err, sizeof p->err, "%s/%s.err", dir, name);
    p->pid = fork();
    if (p->pid == 0) {
        int o = open(p->out, O_WRONLY | O_CREAT | O_TRUNC, 0644), e = open(p->err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(o, 1);
        dup2(e, 2);
        char *argv[32];
        int n = 0;
        argv[n++] = g_cli;
        for (; args[n - 1] && n < 31; n++) argv[n] = (char *)args[n - 1];
        argv[n] = NULL;
        execv(g_cli, argv);
        _exit(127);
    }
}

static int finish(proc *p) {
    int status;
    if (waitpid(p->pid, &status, 0) != p->pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* Runs to completion; returns the exit status; *out / *err (caller frees) when non-NULL. */
static int cli(const char *dir, const char *const *args, char **out, char **err) {
    proc p;
    spawn(&p, dir, "cli", args);
    int rc = finish(&p);
    if (out) *out = th_read(p.out);
    if (err) *err = th_read(p.err);
    return rc;
}

static int has(const char *hay, const char *needle) {
    int ok = hay && strstr(hay, needle);
    if (!ok) fprintf(stderr, "--- expected: %s\n--- in:\n%s\n", needle, hay ? hay : "(null)");
    return ok;
}

static char *fixture(const char *fmt, char *wf, size_t n) {
    char *dir = uf_test_tmpdir();
    char text[8192];
    snprintf(text, sizeof text, fmt, dir);
    th_path(wf, n, dir, "wf.yaml");
    th_write(wf, text);
    return dir;
}

static void cleanup(char *dir) { th_remove_dir(dir); }

/* Every object's content hashes to its name; every action is JSON whose outputs exist. */
static int cache_consistent(const char *dir) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "find '%s/.unwrapflow/objects' '%s/.unwrapflow/actions' -type f 2>/dev/null", dir, dir);
    FILE *f = popen(cmd, "r");
    char line[4200];
    int ok = 1, n = 0;
    while (f && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        n++;
        uf_hash h;
        uf_error e;
        uf_error_clear(&e);
        char hex[65];
        if (strstr(line, "/objects/")) {
            const char *tail = strstr(line, "/sha256/") + 8; /* ab/cdef... */
            char name[65];
            snprintf(name, sizeof name, "%.2s%s", tail, tail + 3);
            if (uf_hash_file(line, &h, &e) != 0) { ok = 0; continue; }
            uf_hash_hex(&h, hex);
            if (strcmp(hex, name) != 0) { fprintf(stderr, "object %s hashes to %s\n", line, hex); ok = 0; }
        } else if (strstr(line, ".json")) {
            char *t = th_read(line);
            cJSON *a = t ? cJSON_Parse(t) : NULL;
            if (!a) { fprintf(stderr, "action %s is not JSON\n", line); ok = 0; }
            const cJSON *outs = cJSON_GetObjectItemCaseSensitive(a, "outputs");
            for (const cJSON *o = outs ? outs->child : NULL; o; o = o->next) {
                char op[4400];
                snprintf(op, sizeof op, "%s/.unwrapflow/objects/sha256/%.2s/%s", dir, o->valuestring, o->valuestring + 2);
                if (access(op, F_OK) != 0) { fprintf(stderr, "action %s names missing %s\n", line, op); ok = 0; }
            }
            cJSON_Delete(a);
            free(t);
        }
    }
    if (f) pclose(f);
    return ok;
}

static const char kChain[] =
    "name: chain\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n"
    "  b:\n    run: t_count\n    inputs: {in: a.out}\n    params: {counter: %1$s/count, tag: b}\n    publish: {out: b/out.txt}\n"
    "  c:\n    run: t_const\n    inputs: {in: b.out}\n    params: {counter: %1$s/count, tag: c}\n    publish: {out: c/out.txt}\n"
    "  d:\n    run: t_count\n    inputs: {in: c.out}\n    params: {counter: %1$s/count, tag: d}\n    publish: {out: d/out.txt}\n";

static const char kCrash[] =
    "name: crash\nresults: res\nstages:\n"
    "  up:\n    run: t_count\n    params: {counter: %1$s/count, tag: up}\n"
    "  seg:\n    run: t_segv\n    params: {counter: %1$s/count, tag: seg}\n"
    "  down:\n    run: t_pair\n    inputs: {a: up.out, b: seg.out}\n    params: {counter: %1$s/count, tag: down}\n";

static void exit_status_is_0_on_success_1_on_a_failed_stage_2_on_usage_or_workflow_errors(void) {
    char wf[4200];
    char *dir = fixture(kChain, wf, sizeof wf), *out = NULL, *err = NULL;
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  ran     a (t_count) in "));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--bogus", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: unknown option '--bogus'"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: missing WORKFLOW"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "b.nope=3", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: "));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"frobnicate", NULL}, NULL, &err), 2);
    CHECK(has(err, "unknown command 'frobnicate'"));
    free(err);
    char bad[4300];
    th_path(bad, sizeof bad, dir, "bad.yaml");
    th_write(bad, "name: bad\nresults: res\nstages:\n  a:\n    run: t_cuont\n    params: {counter: x}\n");
    CHECK_INT(cli(dir, (const char *[]){"run", bad, NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: "));
    CHECK(has(err, "bad.yaml:5:"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"validate", bad, NULL}, NULL, NULL), 2);
    CHECK_INT(cli(dir, (const char *[]){"validate", wf, NULL}, &out, NULL), 0);
    CHECK(has(out, "ok (4 stages)"));
    free(out);
    cleanup(dir);
    /* a crashing stage: exit 1, the reason on stderr, the upstream stage stays cached */
    dir = fixture(kCrash, wf, sizeof wf);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 1);
    CHECK(has(err, "  FAILED  seg: killed by signal 11 (SIGSEGV)\n"));
    CHECK(has(err, "  skipped down: upstream 'seg' failed\n"));
    CHECK(has(err, "unwrapflow: error: 1 stage failed: 'seg'"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 1);
    CHECK(has(err, "  cached  up (t_count)\n"));
    free(err);
    char counter[4300];
    th_path(counter, sizeof counter, dir, "count");
    CHECK_INT(th_count(counter, "up"), 1);
    cleanup(dir);
}

static void help_stages_schema_version_and_dag_print_what_they_should(void) {
    char wf[4200];
    char *dir = fixture(kChain, wf, sizeof wf), *out = NULL, *err = NULL;
    CHECK_INT(cli(dir, (const char *[]){"--help", NULL}, &out, NULL), 0);
    CHECK(has(out, "usage: unwrapflow COMMAND"));
    CHECK(has(out, "unwrapflow gc [--cache DIR] [--keep-days N]"));
    free(out);
    static const char *const kCmds[] = {"run", "status", "dag", "validate", "stages", "schema", "gc"};
    for (size_t i = 0; i < sizeof kCmds / sizeof kCmds[0]; i++) {
        CHECK_INT(cli(dir, (const char *[]){kCmds[i], "--help", NULL}, &out, NULL), 0);
        char want[64];
        snprintf(want, sizeof want, "usage: unwrapflow %s", kCmds[i]);
        CHECK(has(out, want));
        free(out);
    }
    CHECK_INT(cli(dir, (const char *[]){"stages", NULL}, &out, NULL), 0);
    CHECK(has(out, "t_count") && has(out, "t_segv") && has(out, "counts its runs"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"schema", "t_count", NULL}, &out, NULL), 0);
    CHECK(has(out, "t_count (version 1): counts its runs"));
    CHECK(has(out, "delta"));
    CHECK(has(out, "exclusiveMinimum 0"));
    CHECK(has(out, "counter"));
    CHECK(has(out, "required"));
    CHECK(has(out, "outputs:\n  out"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"schema", "t_cuont", NULL}, NULL, &err), 2);
    CHECK(has(err, "did you mean 't_count'?"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"--version", NULL}, &out, NULL), 0);
    CHECK(has(out, "unwrapflow " UF_VERSION) && has(out, "libyaml") && has(out, "cJSON") && has(out, "OpenSSL"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"dag", wf, NULL}, &out, NULL), 0);
    CHECK(has(out, "digraph"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"dag", wf, "--format", "mermaid", NULL}, &out, NULL), 0);
    CHECK(has(out, "flowchart") || has(out, "graph"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"dag", wf, "--format", "png", NULL}, NULL, NULL), 2);
    cleanup(dir);
}

static const char kSlow[] =
    "name: slow\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n"
    "  s:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: s, seconds: 0.6}\n    publish: {out: s/out.txt}\n"
    "  d:\n    run: t_pair\n    inputs: {a: a.out, b: s.out}\n    params: {counter: %1$s/count, tag: d}\n    publish: {out: d/out.txt}\n";

static int wait_for_tag(const char *counter, const char *tag, double timeout) {
    double t0 = now_s();
    while (now_s() - t0 < timeout) {
        if (th_count(counter, tag) > 0) return 1;
        sleep_s(0.005);
    }
    return 0;
}

static void kill_9_of_the_engine_leaves_a_consistent_cache_and_the_next_run_resumes(void) {
    char wf[4200], counter[4300];
    char *dir = fixture(kSlow, wf, sizeof wf), *err = NULL;
    th_path(counter, sizeof counter, dir, "count");
    proc p;
    spawn(&p, dir, "killed", (const char *[]){"run", wf, "-j", "1", NULL}); /* a, then s: killed during s */
    CHECK(wait_for_tag(counter, "s", 10));
    sleep_s(0.05);
    kill(p.pid, SIGKILL);
    finish(&p);
    sleep_s(0.7); /* an orphaned stage would append "d" by now; PDEATHSIG kills it */
    CHECK_INT(th_count(counter, "d"), 0);
    CHECK(cache_consistent(dir));
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  cached  a (t_count)\n"));
    CHECK(has(err, "  ran     s (t_sleep)"));
    CHECK_INT(th_count(counter, "a"), 1);
    CHECK_INT(th_count(counter, "s"), 2);
    CHECK_INT(th_count(counter, "d"), 1);
    free(err);
    cleanup(dir);
    /* kills at assorted instants of a run of small stages: always consistent, and the final
     * run gives the same results as an undisturbed one */
    dir = fixture(kChain, wf, sizeof wf);
    for (int k = 0; k < 8; k++) {
        spawn(&p, dir, "killed", (const char *[]){"run", wf, "--force-all", NULL});
        sleep_s(0.004 * k);
        kill(p.pid, SIGKILL);
        finish(&p);
        CHECK(cache_consistent(dir));
    }
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    char path[4300];
    th_path(path, sizeof path, dir, "res/d/out.txt");
    char *got = th_read(path);
    CHECK_STR(got, "constant\ntag=d value=1 delta=0.0001\n");
    free(got);
    cleanup(dir);
}

static const char kShared[] =
    "name: shared\nresults: res\nstages:\n"
    "  s:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: s, seconds: 0.5}\n"
    "  d:\n    run: t_count\n    inputs: {in: s.out}\n    params: {counter: %1$s/count, tag: d}\n";

static void two_concurrent_runs_on_one_cache_compute_each_key_once(void) {
    char wf[4200], counter[4300];
    char *dir = fixture(kShared, wf, sizeof wf);
    th_path(counter, sizeof counter, dir, "count");
    proc p1, p2;
    spawn(&p1, dir, "first", (const char *[]){"run", wf, NULL});
    spawn(&p2, dir, "second", (const char *[]){"run", wf, NULL});
    CHECK_INT(finish(&p1), 0);
    CHECK_INT(finish(&p2), 0);
    CHECK_INT(th_count(counter, "s"), 1);
    CHECK_INT(th_count(counter, "d"), 1);
    char *e1 = th_read(p1.err), *e2 = th_read(p2.err);
    CHECK((strstr(e1, "cached  s") != NULL) != (strstr(e2, "cached  s") != NULL));
    free(e1);
    free(e2);
    CHECK(cache_consistent(dir));
    cleanup(dir);
}

static const char kDiamond[] =
    "name: diamond\nresults: res\nstages:\n"
    "  z1:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: z1, seconds: 1.0}\n    publish: {out: z1/out.txt}\n"
    "  z2:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: z2, seconds: 1.0}\n    publish: {out: z2/out.txt}\n"
    "  src:\n    run: t_count\n    params: {counter: %1$s/count, tag: src}\n    publish: {out: src/out.txt}\n"
    "  l:\n    run: t_count\n    inputs: {in: src.out}\n    params: {counter: %1$s/count, tag: l, value: 2}\n    publish: {out: l/out.txt}\n"
    "  r:\n    run: t_count\n    inputs: {in: src.out}\n    params: {counter: %1$s/count, tag: r, value: 3}\n    publish: {out: r/out.txt}\n"
    "  p:\n    run: t_pair\n    inputs: {a: l.out, b: r.out}\n    params: {counter: %1$s/count, tag: p}\n    publish: {out: p/out.txt}\n";

/* When stage `id` ran, from the provenance in `results`: [*t0, *t1] in seconds since 1970
 * (start is to the millisecond); 0 when it is not there. */
static int ran_between(const char *results, const char *id, double *t0, double *t1) {
    char path[4400];
    snprintf(path, sizeof path, "%s/provenance.json", results);
    char *text = th_read(path);
    cJSON *prov = text ? cJSON_Parse(text) : NULL;
    free(text);
    int ok = 0;
    const cJSON *st = NULL;
    cJSON_ArrayForEach(st, cJSON_GetObjectItemCaseSensitive(prov, "stages")) {
        const cJSON *sid = cJSON_GetObjectItemCaseSensitive(st, "id");
        const cJSON *start = cJSON_GetObjectItemCaseSensitive(st, "start");
        const cJSON *wall = cJSON_GetObjectItemCaseSensitive(st, "wall_s");
        if (!cJSON_IsString(sid) || strcmp(sid->valuestring, id) || !cJSON_IsString(start) || !cJSON_IsNumber(wall))
            continue;
        struct tm tm = {0};
        double sec = 0;
        if (sscanf(start->valuestring, "%d-%d-%dT%d:%d:%lfZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                   &tm.tm_min, &sec) != 6)
            break;
        tm.tm_year -= 1900;
        tm.tm_mon -= 1;
        *t0 = (double)timegm(&tm) + sec;
        *t1 = *t0 + wall->valuedouble;
        ok = 1;
    }
    cJSON_Delete(prov);
    if (!ok) fprintf(stderr, "--- no start and wall_s for '%s' in %s\n", id, path);
    return ok;
}

/* Whether the two sleeps overlapped is read from the provenance (when each started, how long
 * it took), not from the runs' wall times, which a loaded machine stretches at random: -j 2
 * starts src (its chain is the longest) and z1, then z2 once src, l and r are done (a few
 * hundredths of a second each), so z1 and z2 share most of their 1 s; -j 1 runs them one
 * after the other (1 ms: the start's rounding). */
static void j2_gives_byte_identical_results_to_j1_and_runs_independent_stages_at_once(void) {
    char wf[4200];
    char *dir = fixture(kDiamond, wf, sizeof wf);
    char c1[4300], c2[4300], r1[4300], r2[4300];
    th_path(c1, sizeof c1, dir, "cache1");
    th_path(c2, sizeof c2, dir, "cache2");
    th_path(r1, sizeof r1, dir, "res1");
    th_path(r2, sizeof r2, dir, "res2");
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", "1", "--cache", c1, "--results", r1, NULL}, NULL, NULL), 0);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j2", "--cache", c2, "--results", r2, NULL}, NULL, NULL), 0);
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    CHECK(ran_between(r1, "z1", &a0, &a1) && ran_between(r1, "z2", &b0, &b1));
    CHECK(a1 - a0 >= 1.0 && b1 - b0 >= 1.0);
    CHECK(a1 <= b0 + 0.001 || b1 <= a0 + 0.001); /* -j 1: one after the other */
    CHECK(ran_between(r2, "z1", &a0, &a1) && ran_between(r2, "z2", &b0, &b1));
    CHECK(a1 - a0 >= 1.0 && b1 - b0 >= 1.0);
    CHECK(b0 < a1 - 0.2 && a0 < b1 - 0.2); /* -j 2: at once, for 0.2 s at least */
    static const char *const kFiles[] = {"src/out.txt", "l/out.txt", "r/out.txt", "p/out.txt", "z1/out.txt", "z2/out.txt"};
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++) {
        char a[4400], b[4400];
        snprintf(a, sizeof a, "%s/%s", r1, kFiles[i]);
        snprintf(b, sizeof b, "%s/%s", r2, kFiles[i]);
        char *x = th_read(a), *y = th_read(b);
        CHECK(x && y && strcmp(x, y) == 0);
        free(x);
        free(y);
    }
    cleanup(dir);
}

/* x is listed first, then long, then head, which heads a chain of three stages.  A cold run
 * knows no times (1 s each): head's chain is the longest, so with -j 2 head and x (the first
 * of the equal rest) start at once and long waits for a slot.  Rerun (--force-all) with the
 * first run's times: long (1.5 s) outweighs head's chain (0.4 s and more), which outweighs x
 * (0.05 s and its overheads), so long and head start and x waits.  In each run the stage that
 * waits starts only once a slot is free, 0.05 s after the others at least. */
static const char kPriorities[] =
    "name: prio\nresults: res\nstages:\n"
    "  x:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: x, seconds: 0.05}\n"
    "  long:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: long, seconds: 1.5}\n"
    "  head:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: head, seconds: 0.4}\n"
    "  c1:\n    run: t_count\n    inputs: {in: head.out}\n    params: {counter: %1$s/count, tag: c1}\n"
    "  c2:\n    run: t_count\n    inputs: {in: c1.out}\n    params: {counter: %1$s/count, tag: c2}\n";

static void j2_starts_the_longest_remaining_chain_first_by_the_last_runs_times(void) {
    char wf[4200], res[4300];
    char *dir = fixture(kPriorities, wf, sizeof wf);
    th_path(res, sizeof res, dir, "res");
    double x0 = 0, x1 = 0, l0 = 0, l1 = 0, h0 = 0, h1 = 0;
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", "2", NULL}, NULL, NULL), 0);
    CHECK(ran_between(res, "x", &x0, &x1) && ran_between(res, "long", &l0, &l1) && ran_between(res, "head", &h0, &h1));
    CHECK(h0 < l0 && x0 < l0); /* cold: by the chains' lengths in stages */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", "2", "--force-all", NULL}, NULL, NULL), 0);
    CHECK(ran_between(res, "x", &x0, &x1) && ran_between(res, "long", &l0, &l1) && ran_between(res, "head", &h0, &h1));
    CHECK(l0 < x0 && h0 < x0); /* warm: by the last run's times */
    cleanup(dir);
}

/* z1 and z2 need 700 MB each: under --mem-limit 1G they run one after the other even with
 * -j 2; without a limit (the machine's memory) they run at once, also with -j left to its
 * default (the number of cores) when the machine has two or more. */
static const char kMemory[] =
    "name: mem\nresults: res\nresources: {mem: 700M}\nstages:\n"
    "  z1:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: z1, seconds: 0.4}\n"
    "  z2:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: z2, seconds: 0.4}\n";

static void j2_keeps_the_running_stages_memory_needs_within_mem_limit(void) {
    char wf[4200], res[4300];
    char *dir = fixture(kMemory, wf, sizeof wf), *err = NULL;
    th_path(res, sizeof res, dir, "res");
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", "2", "--mem-limit", "1G", NULL}, NULL, NULL), 0);
    CHECK(ran_between(res, "z1", &a0, &a1) && ran_between(res, "z2", &b0, &b1));
    CHECK(a1 <= b0 + 0.001 || b1 <= a0 + 0.001); /* one after the other */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", "2", "--force-all", NULL}, NULL, NULL), 0);
    CHECK(ran_between(res, "z1", &a0, &a1) && ran_between(res, "z2", &b0, &b1));
    CHECK(b0 < a1 - 0.2 && a0 < b1 - 0.2); /* at once */
    if (sysconf(_SC_NPROCESSORS_ONLN) >= 2) {
        CHECK_INT(cli(dir, (const char *[]){"run", wf, "--force-all", NULL}, NULL, NULL), 0);
        CHECK(ran_between(res, "z1", &a0, &a1) && ran_between(res, "z2", &b0, &b1));
        CHECK(b0 < a1 - 0.2 && a0 < b1 - 0.2); /* the default -j: the cores */
    }
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--mem-limit", "lots", NULL}, NULL, &err), 2);
    CHECK(has(err, "--mem-limit needs a size such as 8G or 512M, not 'lots'"));
    free(err);
    cleanup(dir);
}

static const char kLong[] =
    "name: long\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n"
    "  s:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: s, seconds: 30}\n";

static void sigint_cancels_the_run_cleanly_and_keeps_what_finished(void) {
    char wf[4200], counter[4300];
    char *dir = fixture(kLong, wf, sizeof wf), *err = NULL;
    th_path(counter, sizeof counter, dir, "count");
    proc p;
    spawn(&p, dir, "cancelled", (const char *[]){"run", wf, NULL});
    CHECK(wait_for_tag(counter, "s", 10));
    double t0 = now_s();
    kill(p.pid, SIGINT);
    CHECK_INT(finish(&p), 1);
    CHECK(now_s() - t0 < 3.0);
    err = th_read(p.err);
    CHECK(has(err, "cancelled"));
    free(err);
    CHECK(cache_consistent(dir));
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "s.seconds=0", NULL}, NULL, &err), 0);
    CHECK(has(err, "  cached  a (t_count)\n"));
    free(err);
    cleanup(dir);
}

static void gc_removes_what_no_recent_run_used_and_keeps_the_newest_run(void) {
    char wf[4200], counter[4300], cache[4300];
    char *dir = fixture(kChain, wf, sizeof wf), *out = NULL, *err = NULL;
    th_path(counter, sizeof counter, dir, "count");
    th_path(cache, sizeof cache, dir, ".unwrapflow");
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "b.delta=5e-4", NULL}, NULL, NULL), 0);
    CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", cache, "--keep-days", "0", NULL}, &out, NULL), 0);
    CHECK(has(out, "removed"));
    free(out);
    CHECK(cache_consistent(dir));
    /* the newest run's actions survive: all hits */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "b.delta=5e-4", NULL}, NULL, &err), 0);
    CHECK(!strstr(err, "ran "));
    free(err);
    /* the older one was collected: b runs again */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  ran     b (t_count)"));
    free(err);
    CHECK_INT(th_count(counter, "b"), 3);
    CHECK_INT(cli(dir, (const char *[]){"gc", "--keep-days", "-1", NULL}, NULL, NULL), 2);
    /* a mistyped --cache is an error, and no folder is made for it */
    char typo[4300];
    th_path(typo, sizeof typo, dir, ".unwrapflwo");
    CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", typo, NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: no cache at '") && has(err, ".unwrapflwo': No such file or directory"));
    free(err);
    CHECK(access(typo, F_OK) != 0);
    CHECK_INT(cli(dir, (const char *[]){"fsck", "--cache", typo, NULL}, NULL, NULL), 2);
    CHECK(access(typo, F_OK) != 0);
    /* a folder that is not a cache (no version file) is not made one */
    CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", dir, NULL}, NULL, &err), 2);
    CHECK(has(err, "is not an unwrapflow cache: it has no 'version' file"));
    free(err);
    th_path(typo, sizeof typo, dir, "empty");
    CHECK_INT(mkdir(typo, 0777), 0);
    CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", typo, NULL}, NULL, NULL), 2);
    th_path(counter, sizeof counter, typo, "version");
    CHECK(access(counter, F_OK) != 0);
    cleanup(dir);
}

/* getopt_long's conventions: --opt=value and -jN, "--" before operands, a prefix of one
 * option, and clear words for an ambiguous prefix, a value given to a flag, a near miss. */
static void options_follow_getopt_long_conventions(void) {
    char wf[4200];
    char *dir = fixture(kChain, wf, sizeof wf), *out = NULL, *err = NULL;
    CHECK_INT(cli(dir, (const char *[]){"run", "--jobs=2", "--explain", "--", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  ran     a (t_count) in "));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"status", wf, "--targ=b", NULL}, &out, NULL), 0);
    CHECK(has(out, "up to date  b (t_count)") && !strstr(out, " d (t_count)"));
    free(out);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--forc", "a", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: option '--forc' is ambiguous: --force, --force-all"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--dry-run=yes", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: option '--dry-run' takes no value"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--targt", "a", NULL}, NULL, &err), 2);
    CHECK(has(err, "unknown option '--targt'") && has(err, "did you mean '--target'?"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: option '-j' needs a value"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "-j0", NULL}, NULL, &err), 2);
    CHECK(has(err, "-j needs a number of jobs from 1 to 1024, not '0'"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"run", "--", wf, "extra", NULL}, NULL, &err), 2);
    CHECK(has(err, "unwrapflow: error: unexpected argument 'extra'"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"status", wf, "--force", "a", NULL}, NULL, &err), 2);
    CHECK(has(err, "unknown option '--force'") && has(err, "see 'unwrapflow status --help'"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", NULL}, NULL, &err), 2);
    CHECK(has(err, "option '--cache' needs a value"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"cite", "res", "--markdown=1", NULL}, NULL, &err), 2);
    CHECK(has(err, "option '--markdown' takes no value"));
    free(err);
    cleanup(dir);
}

int main(void) {
    const char *bin = getenv("UF_BINARY_DIR");
    snprintf(g_cli, sizeof g_cli, "%s/uf_test_cli", bin ? bin : ".");
    if (access(g_cli, X_OK) != 0) {
        uf_test_skip("uf_test_cli not built");
        return uf_test_done();
    }
    UF_RUN(exit_status_is_0_on_success_1_on_a_failed_stage_2_on_usage_or_workflow_errors);
    UF_RUN(help_stages_schema_version_and_dag_print_what_they_should);
    UF_RUN(options_follow_getopt_long_conventions);
    UF_RUN(kill_9_of_the_engine_leaves_a_consistent_cache_and_the_next_run_resumes);
    UF_RUN(two_concurrent_runs_on_one_cache_compute_each_key_once);
    UF_RUN(j2_gives_byte_identical_results_to_j1_and_runs_independent_stages_at_once);
    UF_RUN(j2_starts_the_longest_remaining_chain_first_by_the_last_runs_times);
    UF_RUN(j2_keeps_the_running_stages_memory_needs_within_mem_limit);
    UF_RUN(sigint_cancels_the_run_cleanly_and_keeps_what_finished);
    UF_RUN(gc_removes_what_no_recent_run_used_and_keeps_the_newest_run);
    return uf_test_done();
}
