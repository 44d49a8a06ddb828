/* tests/engine/run_test.c: uf_run in-process on the test registry — hits and misses, early
 * cutoff, the run cache, --force/--target/--dry-run, every explanation's exact text, stage
 * crashes and timeouts, publishing and the provenance record. */
#include <fcntl.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/hash.h"
#include "engine/plan.h"
#include "engine/progress.h"
#include "engine/provenance.h"
#include "engine/stagectx.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

typedef struct fx {
    char *dir;
    char wf[4096], counter[4096], results[4096];
} fx;

/* A chain a → b → c (constant output) → d, every stage counting into dir/count. */
static const char kChain[] =
    "name: chain\n"
    "results: res\n"
    "stages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n"
    "  b:\n    run: t_count\n    inputs: {in: a.out}\n    params: {counter: %1$s/count, tag: b}\n"
    "    publish: {out: named/b.up}\n"
    "  c:\n    run: t_const\n    inputs: {in: b.out}\n    params: {counter: %1$s/count, tag: c}\n    publish: {out: c/out.txt}\n"
    "  d:\n    run: t_count\n    inputs: {in: c.out}\n    params: {counter: %1$s/count, tag: d}\n    publish: {out: d/out.txt}\n";

static void fx_init(fx *f, const char *yaml_fmt) {
    f->dir = uf_test_tmpdir();
    th_path(f->wf, sizeof f->wf, f->dir, "wf.yaml");
    th_path(f->counter, sizeof f->counter, f->dir, "count");
    th_path(f->results, sizeof f->results, f->dir, "res");
    char text[8192];
    th_fill(text, sizeof text, yaml_fmt, f->dir);
    th_write(f->wf, text);
}

static void fx_free(fx *f) { th_remove_dir(f->dir); }

/* Runs the fixture's workflow with up to four --set overrides (NULL-terminated). */
static void run_set(fx *f, th_run *r, const char *s0, const char *s1, int explain) {
    const char *sets[2] = {s0, s1};
    uf_run_opts o = {0};
    o.sets = sets;
    o.n_sets = s1 ? 2 : s0 ? 1 : 0;
    o.explain = explain;
    th_run_wf(f->wf, 1, &o, r);
}

static int contains(const char *hay, const char *needle) {
    int ok = hay && strstr(hay, needle) != NULL;
    if (!ok) fprintf(stderr, "--- expected to find: %s\n--- in:\n%s\n", needle, hay ? hay : "(null)");
    return ok;
}

static void first_run_misses_and_rerun_hits_without_running_anything(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "  ran     a (t_count) in "));
    CHECK_INT(th_count(f.counter, "a") + th_count(f.counter, "b") + th_count(f.counter, "c") + th_count(f.counter, "d"), 4);
    th_run_free(&r);
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "  cached  a (t_count)\n"));
    CHECK(contains(r.log, "  cached  d (t_count)\n"));
    CHECK(!strstr(r.log, "ran"));
    CHECK_INT(th_count(f.counter, "a") + th_count(f.counter, "b") + th_count(f.counter, "c") + th_count(f.counter, "d"), 4);
    th_run_free(&r);
    fx_free(&f);
}

static void param_change_reruns_the_stage_and_explains_it_with_the_values_as_written(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    th_run_free(&r);
    run_set(&f, &r, "b.delta=5e-4", NULL, 1);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "  explain b: param 'delta' changed 1e-4 → 5e-4\n"));
    CHECK(contains(r.log, "  explain c: input 'in' changed (from stage 'b')\n"));
    CHECK_INT(th_count(f.counter, "a"), 1);
    CHECK_INT(th_count(f.counter, "b"), 2);
    th_run_free(&r);
    fx_free(&f);
}

static void identical_upstream_bytes_give_a_hit_downstream_early_cutoff(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    th_run_free(&r);
    run_set(&f, &r, "a.value=7", NULL, 0);
    CHECK_INT(r.rc, 0);
    /* a and b change, c reruns on the new input but writes the same bytes: d hits */
    CHECK_INT(th_count(f.counter, "a"), 2);
    CHECK_INT(th_count(f.counter, "b"), 2);
    CHECK_INT(th_count(f.counter, "c"), 2);
    CHECK_INT(th_count(f.counter, "d"), 1);
    CHECK(contains(r.log, "  cached  d (t_count)\n"));
    th_run_free(&r);
    fx_free(&f);
}

static void putting_a_param_back_restores_the_earlier_outputs_run_cache(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    th_run_free(&r);
    char path[4200];
    th_path(path, sizeof path, f.results, "named/b.up");
    char *first = th_read(path);
    run_set(&f, &r, "b.delta=5e-4", NULL, 0);
    th_run_free(&r);
    char *second = th_read(path);
    run_set(&f, &r, "b.delta=1e-4", NULL, 0);
    CHECK_INT(r.rc, 0);
    CHECK_INT(th_count(f.counter, "b"), 2); /* not a third time */
    CHECK(contains(r.log, "  cached  b (t_count)\n"));
    char *third = th_read(path);
    CHECK(first && second && third && strcmp(first, second) != 0);
    CHECK_STR(third, first);
    free(first);
    free(second);
    free(third);
    th_run_free(&r);
    fx_free(&f);
}

static void force_recomputes_one_stage_and_force_all_every_stage(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    th_run_free(&r);
    const char *force[] = {"b"};
    uf_run_opts o = {0};
    o.forces = force;
    o.n_forces = 1;
    o.explain = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "  explain b: forced\n"));
    CHECK_INT(th_count(f.counter, "a"), 1);
    CHECK_INT(th_count(f.counter, "b"), 2);
    CHECK_INT(th_count(f.counter, "c"), 1); /* same bytes from b: c hits */
    th_run_free(&r);
    uf_run_opts all = {0};
    all.force_all = 1;
    th_run_wf(f.wf, 1, &all, &r);
    CHECK_INT(r.rc, 0);
    CHECK_INT(th_count(f.counter, "a") + th_count(f.counter, "b") + th_count(f.counter, "c") + th_count(f.counter, "d"), 9);
    th_run_free(&r);
    fx_free(&f);
}

static void target_runs_only_the_stage_and_its_ancestors(void) {
    fx f;
    fx_init(&f, kChain);
    const char *target[] = {"b"};
    uf_run_opts o = {0};
    o.targets = target;
    o.n_targets = 1;
    th_run r;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK_INT(th_count(f.counter, "a"), 1);
    CHECK_INT(th_count(f.counter, "b"), 1);
    CHECK_INT(th_count(f.counter, "c") + th_count(f.counter, "d"), 0);
    char path[4200];
    struct stat sb;
    th_path(path, sizeof path, f.results, "d/out.txt");
    CHECK(stat(path, &sb) != 0);
    th_run_free(&r);
    const char *bad[] = {"bb"};
    o.targets = bad;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, UF_EINVAL);
    CHECK(contains(r.err, "unknown stage id 'bb' for --target"));
    th_run_free(&r);
    fx_free(&f);
}

static void dry_run_prints_the_plan_and_runs_nothing(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    th_run_free(&r);
    uf_run_opts o = {0};
    const char *sets[] = {"b.delta=5e-4"};
    o.sets = sets;
    o.n_sets = 1;
    o.dry_run = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.out, "  up to date  a (t_count)\n"));
    CHECK(contains(r.out, "  would run   b (t_count): param 'delta' changed 1e-4 → 5e-4\n"));
    CHECK(contains(r.out, "  may run     c (t_const): after 'b' runs (its key needs that stage's outputs; it may then be a hit)\n"));
    CHECK(contains(r.out, "1 up to date, 1 would run, 2 may run once upstream outputs exist\n"));
    CHECK_INT(th_count(f.counter, "b"), 1);
    th_run_free(&r);
    /* status says the same in the same words, and after the real run: all up to date */
    o.dry_run = 0;
    o.status = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK(contains(r.out, "  would run   b (t_count): param 'delta' changed 1e-4 → 5e-4\n"));
    th_run_free(&r);
    o.status = 0;
    th_run_wf(f.wf, 1, &o, &r);
    th_run_free(&r);
    o.status = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK(contains(r.out, "4 up to date, 0 would run, 0 may run once upstream outputs exist\n"));
    th_run_free(&r);
    fx_free(&f);
}

static const char kRead[] =
    "name: reader\n"
    "results: res\n"
    "vars: {file: data.txt}\n"
    "stages:\n"
    "  r:\n    run: t_read\n    params: {counter: %1$s/count, tag: r, file: \"${file}\"}\n"
    "  n:\n    run: t_count\n    inputs: {in: r.out}\n    params: {counter: %1$s/count, tag: n}\n";

static void every_explanation_has_its_exact_text(void) {
    fx f;
    fx_init(&f, kRead);
    char data[4200], moved[4200];
    th_path(data, sizeof data, f.dir, "data.txt");
    th_path(moved, sizeof moved, f.dir, "moved.txt");
    th_write(data, "one\n");
    th_run r;
    run_set(&f, &r, NULL, NULL, 1);
    CHECK(contains(r.log, "  explain r: no cached result\n"));
    th_run_free(&r);
    /* touching the file, or moving it, reruns nothing */
    struct timespec ts[2] = {{0, UTIME_NOW}, {0, UTIME_NOW}};
    utimensat(AT_FDCWD, data, ts, 0);
    CHECK_INT(rename(data, moved), 0);
    uf_run_opts o = {0};
    const char *vars[] = {"file=moved.txt"};
    o.vars = vars;
    o.n_vars = 1;
    o.explain = 1;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK_INT(th_count(f.counter, "r"), 1);
    th_run_free(&r);
    /* editing it does */
    th_write(moved, "two\n");
    th_run_wf(f.wf, 1, &o, &r);
    CHECK(contains(r.log, "  explain r: input file 'file' changed\n"));
    CHECK(contains(r.log, "  explain n: input 'in' changed (from stage 'r')\n"));
    CHECK_INT(th_count(f.counter, "r"), 2);
    th_run_free(&r);
    /* a new stage version */
    o.explain = 1;
    th_run_wf(f.wf, 2, &o, &r);
    CHECK(contains(r.log, "  explain n: stage version 1 → 2\n"));
    th_run_free(&r);
    /* an object removed from the store behind the engine's back */
    char cmd[8400];
    snprintf(cmd, sizeof cmd, "find '%s/.unwrapflow/objects' -type f -exec rm -f {} +", f.dir);
    CHECK_INT(system(cmd), 0);
    th_run_wf(f.wf, 2, &o, &r);
    CHECK(contains(r.log, "  explain r: output object missing from cache\n"));
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    fx_free(&f);
}

static const char kCrash[] =
    "name: crash\n"
    "results: res\n"
    "stages:\n"
    "  up:\n    run: t_count\n    params: {counter: %1$s/count, tag: up}\n"
    "  seg:\n    run: t_segv\n    params: {counter: %1$s/count, tag: seg}\n"
    "  after:\n    run: t_pair\n    inputs: {a: up.out, b: seg.out}\n    params: {counter: %1$s/count, tag: after}\n"
    "  fail:\n    run: t_fail\n    params: {counter: %1$s/count, tag: fail}\n"
    "  other:\n    run: t_count\n    inputs: {in: up.out}\n    params: {counter: %1$s/count, tag: other}\n"
    "  slow:\n    run: t_sleep\n    timeout: 0.3\n    params: {counter: %1$s/count, tag: slow, seconds: 20}\n"
    "  abrt:\n    run: t_signal\n    params: {counter: %1$s/count, tag: abrt, signal: 6}\n"
    "  oom:\n    run: t_signal\n    params: {counter: %1$s/count, tag: oom, signal: 9}\n";

static void crashing_failing_and_timed_out_stages_fail_alone(void) {
    fx f;
    fx_init(&f, kCrash);
    th_run r;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    run_set(&f, &r, NULL, NULL, 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    CHECK_INT(r.rc, UF_ESTAGE);
    CHECK(contains(r.log, "  FAILED  seg: killed by signal 11 (SIGSEGV)\n"));
    CHECK(contains(r.log, "  FAILED  fail: deliberate failure of 'fail'\n"));
    CHECK(contains(r.log, "  FAILED  slow: timed out after 0.3 s (killed)\n"));
    CHECK(contains(r.log, "  skipped after: upstream 'seg' failed\n"));
    CHECK(contains(r.log, "  ran     other (t_count) in "));
    CHECK(contains(r.log, "  FAILED  abrt: killed by signal 6 (SIGABRT)\n"));
    CHECK(contains(r.log, "  FAILED  oom: killed by signal 9 (SIGKILL); out of memory?\n"));
    CHECK(contains(r.err, "5 stages failed: 'seg', 'fail', 'slow', 'abrt', 'oom'"));
    CHECK(t1.tv_sec - t0.tv_sec < 5);
    CHECK_INT(th_count(f.counter, "after"), 0);
    th_run_free(&r);
    /* finished stages stay cached */
    run_set(&f, &r, NULL, NULL, 0);
    CHECK(contains(r.log, "  cached  up (t_count)\n"));
    CHECK(contains(r.log, "  cached  other (t_count)\n"));
    CHECK_INT(th_count(f.counter, "up"), 1);
    CHECK_INT(th_count(f.counter, "seg"), 2);
    th_run_free(&r);
    fx_free(&f);
}

static void published_files_are_copies_in_the_results_folder(void) {
    fx f;
    fx_init(&f, kChain);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    char named[4200], unnamed[4200];
    th_path(named, sizeof named, f.results, "named/b.up");
    th_path(unnamed, sizeof unnamed, f.results, "a/out.txt");
    char *up = th_read(named), *plain = th_read(unnamed);
    CHECK(plain && strcmp(plain, "tag=a value=1 delta=0.0001\n") == 0);
    CHECK(up && strstr(up, "TAG=A VALUE=1 DELTA=0.0001\nTAG=B") == up); /* converted by extension */
    /* editing the published file does not change the cache; the next run restores it */
    uf_hash before, after, obj;
    uf_error e;
    uf_error_clear(&e);
    CHECK_OK(uf_hash_file(unnamed, &before, &e), &e);
    th_write(unnamed, "edited\n");
    run_set(&f, &r, NULL, NULL, 0); /* a hand edit is kept (published.h), and said so */
    CHECK_INT(r.rc, 0);
    CHECK(!strstr(r.log, "ran"));
    CHECK(contains(r.log, "note: kept 'a/out.txt': it was changed by hand since it was published"));
    th_run_free(&r);
    char *kept = th_read(unnamed);
    CHECK_STR(kept, "edited\n");
    free(kept);
    unlink(unnamed); /* a removed one is restored */
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "note: restored 'a/out.txt' (it had been removed)"));
    th_run_free(&r);
    CHECK_OK(uf_hash_file(unnamed, &after, &e), &e);
    CHECK(uf_hash_equal(&before, &after));
    char hex[65], objpath[4400];
    uf_hash_hex(&before, hex);
    snprintf(objpath, sizeof objpath, "%s/.unwrapflow/objects/sha256/%.2s/%s", f.dir, hex, hex + 2);
    CHECK_OK(uf_hash_file(objpath, &obj, &e), &e);
    CHECK(uf_hash_equal(&before, &obj));
    struct stat so, sp;
    CHECK(stat(objpath, &so) == 0 && stat(unnamed, &sp) == 0 && so.st_ino != sp.st_ino);
    free(up);
    free(plain);
    fx_free(&f);
}

static void publish_refuses_a_symlink_pointing_out_of_the_results_folder(void) {
    fx f;
    fx_init(&f, kChain);
    char outside[4200], link[4200], escaped[4300];
    th_path(outside, sizeof outside, f.dir, "outside");
    th_path(link, sizeof link, f.results, "named");
    CHECK_INT(mkdir(outside, 0777), 0);
    CHECK_INT(mkdir(f.results, 0777), 0);
    CHECK_INT(symlink(outside, link), 0);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    CHECK(r.rc != 0);
    CHECK(contains(r.err, "refusing to publish 'named/b.up'"));
    CHECK(contains(r.err, "is a symlink that points out of the results folder"));
    snprintf(escaped, sizeof escaped, "%s/b.up", outside);
    struct stat sb;
    CHECK(stat(escaped, &sb) != 0);
    th_run_free(&r);
    /* a symlink as the file itself, pointing out, is refused too (nothing written through it) */
    unlink(link);
    char target[4300], a_dir[4200], a_file[4300];
    snprintf(target, sizeof target, "%s/victim.txt", outside);
    th_write(target, "keep\n");
    th_path(a_dir, sizeof a_dir, f.results, "a");
    mkdir(a_dir, 0777);
    snprintf(a_file, sizeof a_file, "%s/out.txt", a_dir);
    unlink(a_file);
    CHECK_INT(symlink(target, a_file), 0);
    run_set(&f, &r, NULL, NULL, 0);
    CHECK(contains(r.err, "refusing to publish 'a/out.txt'"));
    char *v = th_read(target);
    CHECK_STR(v, "keep\n");
    free(v);
    th_run_free(&r);
    fx_free(&f);
}

static int is_hex64(const cJSON *s) {
    if (!cJSON_IsString(s) || strlen(s->valuestring) != 64) return 0;
    for (const char *p = s->valuestring; *p; p++)
        if (!((*p >= '0' && *p <= '9') || (*p >= 'a' && *p <= 'f'))) return 0;
    return 1;
}

static int is_iso_utc(const cJSON *s) {
    regex_t re;
    regcomp(&re, "^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\\.[0-9]{3}Z$", REG_EXTENDED | REG_NOSUB);
    int ok = cJSON_IsString(s) && regexec(&re, s->valuestring, 0, NULL, 0) == 0;
    regfree(&re);
    return ok;
}

static void fake_version(char *buf, size_t n) { snprintf(buf, n, "9.9.9-fake"); }

#define GET(o, k) cJSON_GetObjectItemCaseSensitive((o), (k))

static void provenance_records_every_field(void) {
    fx f;
    fx_init(&f, kChain);
    static const uf_lib_version kFake[] = {{"FakeLib", fake_version}};
    uf_lib_versions libs = {kFake, 1, NULL};
    char *argv[] = {"unwrapflow", "run", f.wf};
    uf_run_opts o = {0};
    o.libs = &libs;
    o.argc = 3;
    o.argv = argv;
    const char *sets[] = {"a.value=-2"};
    o.sets = sets;
    o.n_sets = 1;
    th_run r;
    th_run_wf(f.wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    th_run_wf(f.wf, 1, &o, &r); /* second run: hits carry the computing run's figures */
    th_run_free(&r);
    char path[4200];
    th_path(path, sizeof path, f.results, "provenance.json");
    char *text = th_read(path);
    cJSON *p = text ? cJSON_Parse(text) : NULL;
    CHECK(p != NULL);
    CHECK_STR(GET(GET(p, "engine"), "version")->valuestring, UF_VERSION);
    CHECK(cJSON_IsString(GET(GET(p, "engine"), "commit")));
    const cJSON *libsj = GET(p, "libraries");
    CHECK(cJSON_IsString(GET(libsj, "libyaml")) && cJSON_IsString(GET(libsj, "cJSON")) &&
          cJSON_IsString(GET(libsj, "OpenSSL")));
    CHECK_STR(cJSON_GetStringValue(GET(libsj, "FakeLib")), "9.9.9-fake");
    CHECK(strstr(cJSON_GetStringValue(GET(libsj, "OpenSSL")), "OpenSSL") != NULL);
    CHECK(cJSON_IsString(GET(GET(p, "host"), "hostname")) && cJSON_IsString(GET(GET(p, "host"), "cpu")));
    /* what a methods section needs: the memory, the compiler, the u-Unwrap3D followed */
    CHECK(cJSON_IsNumber(GET(GET(p, "host"), "memory_bytes")) && GET(GET(p, "host"), "memory_bytes")->valuedouble > 1e8);
    CHECK(strncmp(cJSON_GetStringValue(GET(libsj, "compiler")) ? cJSON_GetStringValue(GET(libsj, "compiler")) : "", "GCC ", 4) == 0);
    const cJSON *follows = GET(GET(p, "engine"), "follows");
    CHECK_STR(cJSON_GetStringValue(GET(follows, "name")), "u-Unwrap3D");
    CHECK_STR(cJSON_GetStringValue(GET(follows, "commit")), "496a468dcd47e76ea4d0873a3de12caa6d4b6f9c");
    CHECK_INT(cJSON_GetArraySize(GET(p, "command_line")), 3);
    CHECK_STR(cJSON_GetStringValue(cJSON_GetArrayItem(GET(p, "command_line"), 2)), f.wf);
    CHECK(is_iso_utc(GET(p, "started")) && is_iso_utc(GET(p, "finished")));
    CHECK_STR(cJSON_GetStringValue(GET(p, "status")), "ok");
    const cJSON *w = GET(p, "workflow");
    CHECK_STR(cJSON_GetStringValue(GET(w, "name")), "chain");
    const cJSON *file0 = cJSON_GetArrayItem(GET(w, "files"), 0);
    uf_hash wh;
    char whex[65];
    uf_error e;
    uf_error_clear(&e);
    CHECK_OK(uf_hash_file(f.wf, &wh, &e), &e);
    uf_hash_hex(&wh, whex);
    CHECK_STR(cJSON_GetStringValue(GET(file0, "sha256")), whex);
    CHECK_STR(cJSON_GetStringValue(cJSON_GetArrayItem(GET(w, "overrides"), 0)), "--set a.value=-2");
    const cJSON *stages = GET(p, "stages");
    CHECK_INT(cJSON_GetArraySize(stages), 4);
    const cJSON *a = cJSON_GetArrayItem(stages, 0), *b = cJSON_GetArrayItem(stages, 1);
    CHECK_STR(cJSON_GetStringValue(GET(a, "id")), "a");
    CHECK_STR(cJSON_GetStringValue(GET(a, "stage")), "t_count");
    CHECK_INT(GET(a, "version")->valueint, 1);
    CHECK(is_hex64(GET(a, "key")));
    CHECK_STR(cJSON_GetStringValue(GET(a, "cache")), "hit");
    CHECK(GET(GET(a, "params"), "value")->valuedouble == -2);
    CHECK(is_iso_utc(GET(a, "start")));
    CHECK(GET(a, "wall_s")->valuedouble > 0 && GET(a, "cpu_s")->valuedouble >= 0);
    CHECK(GET(a, "peak_rss_kb")->valuedouble > 0);
    CHECK(GET(GET(a, "metrics"), "value")->valuedouble == -2);
    CHECK(strstr(cJSON_GetStringValue(cJSON_GetArrayItem(GET(a, "warnings"), 0)), "negative") != NULL);
    /* the output hash is the published file's, and b's input hash is a's output hash */
    const cJSON *aout = GET(GET(a, "outputs"), "out");
    uf_hash ph;
    char phex[65];
    CHECK_OK(uf_hash_file(cJSON_GetStringValue(cJSON_GetArrayItem(GET(aout, "published"), 0)), &ph, &e), &e);
    uf_hash_hex(&ph, phex);
    CHECK_STR(cJSON_GetStringValue(GET(aout, "sha256")), phex);
    CHECK_STR(cJSON_GetStringValue(GET(GET(GET(b, "inputs"), "in"), "sha256")), phex);
    CHECK_STR(cJSON_GetStringValue(GET(GET(GET(b, "inputs"), "in"), "from")), "a.out");
    cJSON_Delete(p);
    free(text);
    fx_free(&f);
}

/* A hit writes metrics and warnings from the text the plan state kept, a miss from the
 * stage's tree: the two provenances must agree byte for byte in those members, for numbers
 * of every shape and for strings that need escaping (quote, backslash, tab, UTF-8). */
static const char kMetrics[] =
    "name: metrics\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: plain, value: 0.1}\n"
    "  b:\n    run: t_count\n    params: {counter: %1$s/count, tag: \"q\\\"b\\\\t\\tz\", value: -2}\n"
    "  c:\n    run: t_count\n    params: {counter: %1$s/count, tag: \"h\\u00e9llo {[,:]}\", value: 1e-300}\n"
    "  d:\n    run: t_count\n    params: {counter: %1$s/count, tag: d, value: 9007199254740993.5}\n"
    "  e:\n    run: t_count\n    params: {counter: %1$s/count, tag: e, value: 1.7976931348623157e308}\n"
    "  f:\n    run: t_count\n    params: {counter: %1$s/count, tag: '', value: -0.0}\n";

/* The "metrics" and "warnings" members of every stage of the provenance in dir, joined. */
static char *metrics_text(const char *results) {
    char path[4200];
    snprintf(path, sizeof path, "%s/provenance.json", results);
    char *t = th_read(path), *out = calloc(1, t ? strlen(t) + 1 : 1);
    size_t n = 0;
    for (const char *p = t ? strstr(t, "\"metrics\": ") : NULL; p && out; p = strstr(p, "\"metrics\": ")) {
        const char *e = strstr(p, "\n\t\t}");
        if (!e) break;
        memcpy(out + n, p, (size_t)(e - p));
        n += (size_t)(e - p);
        p = e;
    }
    free(t);
    return out;
}

static void a_hit_writes_metrics_and_warnings_exactly_as_the_run_that_made_them(void) {
    fx f;
    fx_init(&f, kMetrics);
    th_run r;
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    if (r.rc) fprintf(stderr, "--- %s\n%s\n", r.err, r.log ? r.log : "");
    th_run_free(&r);
    char *miss = metrics_text(f.results);
    run_set(&f, &r, NULL, NULL, 0);
    CHECK_INT(r.rc, 0);
    CHECK(contains(r.log, "cached  f (t_count)"));
    th_run_free(&r);
    char *hit = metrics_text(f.results);
    CHECK(miss && strstr(miss, "\"tag\": \"q\\\"b\\\\t\\tz\"") && strstr(miss, "negative"));
    CHECK(miss && strstr(miss, "1e-300") && strstr(miss, "h\xc3\xa9llo {[,:]}"));
    CHECK(miss && hit && strlen(miss) > 6 * 40); /* six stages, metrics and warnings each */
    CHECK_STR(hit, miss);
    free(miss);
    free(hit);
    fx_free(&f);
}

static void values_print_as_the_user_writes_them(void) {
    static const struct { const char *json, *text; } kCases[] = {
        {"1e-4", "1e-4"}, {"5e-4", "5e-4"}, {"0.5", "0.5"}, {"50", "50"}, {"-2.5", "-2.5"},
        {"1.25e-7", "1.25e-7"}, {"0.01", "0.01"}, {"123.456", "123.456"}, {"true", "true"},
        {"null", "null"}, {"\"pardiso\"", "pardiso"}, {"[1, 2.5]", "[1, 2.5]"}, {"1e300", "1e300"},
    };
    for (size_t i = 0; i < sizeof kCases / sizeof kCases[0]; i++) {
        cJSON *v = cJSON_Parse(kCases[i].json);
        char buf[128];
        uf_plan_format_value(v, buf, sizeof buf);
        CHECK_STR(buf, kCases[i].text);
        /* and it reads back to the same value */
        cJSON *back = cJSON_Parse(buf);
        if (cJSON_IsNumber(v)) CHECK(back && back->valuedouble == v->valuedouble);
        cJSON_Delete(back);
        cJSON_Delete(v);
    }
}

static void progress_draws_a_live_bar_on_a_terminal_and_plain_lines_otherwise(void) {
    char *tty = NULL, *plain = NULL;
    size_t n1 = 0, n2 = 0;
    FILE *f = open_memstream(&tty, &n1);
    uf_progress_sink p;
    uf_progress_init(&p, f, 1);
    uf_progress_update(&p, "cmcf", 0.5);
    uf_progress_cached(&p, "surface", "read_mesh");
    uf_progress_ran(&p, "cmcf", "conformalized_mean_curvature_flow", 1.25);
    uf_progress_end(&p);
    fclose(f);
    CHECK(tty && strstr(tty, "\r  [############............]  50%  cmcf\033[K") != NULL);
    /* the bar is erased before each line, and redrawn after the cached line (cmcf still runs) */
    CHECK(tty && strstr(tty, "\r\033[K  cached  surface (read_mesh)\n\r  [####") != NULL);
    CHECK(tty && strstr(tty, "\r\033[K  ran     cmcf (conformalized_mean_curvature_flow) in 1.25 s\n") != NULL);
    f = open_memstream(&plain, &n2);
    uf_progress_init(&p, f, 0);
    uf_progress_update(&p, "cmcf", 0.5);
    uf_progress_cached(&p, "surface", "read_mesh");
    uf_progress_failed(&p, "cmcf", "killed by signal 11 (SIGSEGV)");
    uf_progress_end(&p);
    fclose(f);
    CHECK_STR(plain, "  cached  surface (read_mesh)\n  FAILED  cmcf: killed by signal 11 (SIGSEGV)\n");
    free(tty);
    free(plain);
}

/* 1 when the extended regular expression re matches somewhere in text (said when not). */
static int ere(const char *text, const char *re) {
    regex_t rx;
    if (regcomp(&rx, re, REG_EXTENDED | REG_NOSUB) != 0) { fprintf(stderr, "bad regex %s\n", re); return 0; }
    int ok = text && regexec(&rx, text, 0, NULL, 0) == 0;
    regfree(&rx);
    if (!ok) fprintf(stderr, "--- expected to match: %s\n--- in:\n%s\n", re, text ? text : "(null)");
    return ok;
}

/* With the plan: k of N, the elapsed time and the ETA from the previous wall times on the
 * lines and the bar, and a stage's iterations and phase on its bar. */
static void progress_shows_stage_k_of_n_elapsed_eta_and_iterations(void) {
    char *tty = NULL;
    size_t n1 = 0;
    FILE *f = open_memstream(&tty, &n1);
    uf_progress_sink p;
    uf_progress_init(&p, f, 1);
    const char *ids[] = {"surface", "cmcf", "uv"};
    const double prev[] = {0.5, 125.0, -1};
    CHECK_INT(uf_progress_plan(&p, 3, ids, prev, 1), 0);
    uf_progress_cached(&p, "surface", "read_mesh");
    uf_progress_step(&p, "cmcf", 0.24, 12, 50, "cMCF"); /* its first report: drawn at once */
    char where[96];
    uf_progress_where(&p, where, sizeof where, 0);
    /* cmcf's 125 s still to come, less what it spent (a loaded machine may take a second); uv unknown */
    CHECK(ere(where, "^\\[2/3, 0:0[01] elapsed, ETA 2:0[345]\\+\\]$"));
    uf_progress_ran(&p, "cmcf", "conformalized_mean_curvature_flow", 1.25);
    uf_progress_end(&p);
    fclose(f);
    CHECK(ere(tty, "  \\[2/3, 0:0[01], ETA 2:0[345]\\+\\]  \\[######\\.{18}\\]  24%  cmcf 12/50 cMCF\033\\[K"));
    CHECK(ere(tty, "  ran     cmcf \\(conformalized_mean_curvature_flow\\) in 1\\.25 s  \\[2/3, 0:0[01] elapsed\\]\n"));
    free(tty);
    /* a stage's context sends its iterations through the pipe */
    int fds[2];
    CHECK_INT(pipe(fds), 0);
    uf_stage_ctx sc;
    memset(&sc, 0, sizeof sc);
    sc.progress_fd = fds[1], sc.last_progress = -1;
    uf_progress_iterations(&sc, 50, "cMCF");
    uf_progress(&sc, 0.5);
    char buf[64] = "";
    ssize_t k = read(fds[0], buf, sizeof buf - 1);
    CHECK(k > 0);
    CHECK_STR(buf, "0.5000 25 50 cMCF\n");
    close(fds[0]), close(fds[1]);
    /* a real run: the counter on each line, and the ETA once the cache knows the times */
    fx fx1;
    fx_init(&fx1, kChain);
    th_run r;
    run_set(&fx1, &r, NULL, NULL, 0);
    CHECK(ere(r.log, "  ran     a \\(t_count\\) in [0-9.]+ s  \\[1/4, [0-9]+:[0-9]{2} elapsed\\]\n"));
    CHECK(ere(r.log, "  \\[4/4, [0-9]+:[0-9]{2} elapsed\\]\n"));
    th_run_free(&r);
    run_set(&fx1, &r, "a.delta=1e-3", NULL, 0);
    CHECK(ere(r.log, "  \\[1/4, [0-9]+:[0-9]{2} elapsed, ETA [0-9]+:[0-9]{2}\\]\n")); /* every stage has a time now */
    th_run_free(&r);
    fx_free(&fx1);
}

int main(void) {
    UF_RUN(first_run_misses_and_rerun_hits_without_running_anything);
    UF_RUN(param_change_reruns_the_stage_and_explains_it_with_the_values_as_written);
    UF_RUN(identical_upstream_bytes_give_a_hit_downstream_early_cutoff);
    UF_RUN(putting_a_param_back_restores_the_earlier_outputs_run_cache);
    UF_RUN(force_recomputes_one_stage_and_force_all_every_stage);
    UF_RUN(target_runs_only_the_stage_and_its_ancestors);
    UF_RUN(dry_run_prints_the_plan_and_runs_nothing);
    UF_RUN(every_explanation_has_its_exact_text);
    UF_RUN(crashing_failing_and_timed_out_stages_fail_alone);
    UF_RUN(published_files_are_copies_in_the_results_folder);
    UF_RUN(publish_refuses_a_symlink_pointing_out_of_the_results_folder);
    UF_RUN(provenance_records_every_field);
    UF_RUN(a_hit_writes_metrics_and_warnings_exactly_as_the_run_that_made_them);
    UF_RUN(values_print_as_the_user_writes_them);
    UF_RUN(progress_draws_a_live_bar_on_a_terminal_and_plain_lines_otherwise);
    UF_RUN(progress_shows_stage_k_of_n_elapsed_eta_and_iterations);
    return uf_test_done();
}
