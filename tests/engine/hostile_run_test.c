/* tests/engine/hostile_run_test.c: the engine under hostile conditions, as a process (the CLI
 * on the test registry, uf_test_cli): a closed terminal or pipe, warnings, a hand-edited
 * cache, a full disk, what a killed run leaves (issue 16). */
#define _GNU_SOURCE /* pipe2 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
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

static void exec_cli(const char *const *args) {
    char *argv[32];
    int n = 0;
    argv[n++] = g_cli;
    for (; args[n - 1] && n < 31; n++) argv[n] = (char *)args[n - 1];
    argv[n] = NULL;
    execv(g_cli, argv);
    _exit(127);
}

/* Starts the CLI with args (NULL-terminated), stdout/stderr into files in dir; err_fd >= 0:
 * stderr goes there instead. */
static void spawn_to(proc *p, const char *dir, const char *name, const char *const *args, int err_fd) {
    snprintf(p->out, sizeof p->out, "%s/%s.out", dir, name);
    snprintf(p->err, sizeof p->err, "%s/%s.err", dir, name);
    p->pid = fork();
    if (p->pid == 0) {
        int o = open(p->out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = err_fd >= 0 ? err_fd : open(p->err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(o, 1);
        dup2(e, 2);
        exec_cli(args);
    }
}

static void spawn(proc *p, const char *dir, const char *name, const char *const *args) { spawn_to(p, dir, name, args, -1); }

/* The exit status, or 128 + the signal. */
static int finish(proc *p) {
    int status;
    if (waitpid(p->pid, &status, 0) != p->pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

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

static int wait_for_tag(const char *counter, const char *tag, double timeout) {
    double t0 = now_s();
    while (now_s() - t0 < timeout) {
        if (th_count(counter, tag) > 0) return 1;
        sleep_s(0.005);
    }
    return 0;
}

/* The provenance's "status", or NULL (caller frees). */
static char *prov_status(const char *dir) {
    char path[4400];
    snprintf(path, sizeof path, "%s/res/provenance.json", dir);
    char *text = th_read(path);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(j, "status");
    char *r = cJSON_IsString(s) ? strdup(s->valuestring) : NULL;
    cJSON_Delete(j);
    free(text);
    return r;
}

/* ---- signals ---- */

static const char kLong[] =
    "name: long\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n"
    "  s:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: s, seconds: 30}\n";

static void sighup_cancels_like_sigint_and_writes_the_provenance(void) {
    char wf[4200], counter[4300];
    char *dir = fixture(kLong, wf, sizeof wf), *err = NULL;
    th_path(counter, sizeof counter, dir, "count");
    proc p;
    spawn(&p, dir, "hup", (const char *[]){"run", wf, NULL});
    CHECK(wait_for_tag(counter, "s", 10));
    double t0 = now_s();
    kill(p.pid, SIGHUP);
    CHECK_INT(finish(&p), 1);
    CHECK(now_s() - t0 < 5.0);
    err = th_read(p.err);
    CHECK(has(err, "cancelled"));
    free(err);
    char *st = prov_status(dir);
    CHECK(st && !strcmp(st, "cancelled"));
    free(st);
    /* and the next run resumes from what finished */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "s.seconds=0", NULL}, NULL, &err), 0);
    CHECK(has(err, "  cached  a (t_count)\n"));
    free(err);
    th_remove_dir(dir);
}

static const char kSteps[] =
    "name: steps\nresults: res\nstages:\n"
    "  a:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: a, seconds: 0.2}\n"
    "  b:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: b, seconds: 0.4}\n"
    "  c:\n    run: t_sleep\n    params: {counter: %1$s/count, tag: c, seconds: 30}\n";

/* `run ... 2>&1 | head -1`: the reader goes after one line; the next line the engine writes
 * raises SIGPIPE. */
static void a_closed_pipe_cancels_like_sigint_and_writes_the_provenance(void) {
    char wf[4200];
    char *dir = fixture(kSteps, wf, sizeof wf);
    int fds[2];
    CHECK(pipe2(fds, O_CLOEXEC) == 0); /* the CLI must not hold the reading end */
    proc p;
    spawn_to(&p, dir, "pipe", (const char *[]){"run", wf, NULL}, fds[1]);
    close(fds[1]);
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') {} /* head -1 */
    close(fds[0]);
    double t0 = now_s();
    int rc = finish(&p);
    CHECK_INT(rc, 1); /* not 128 + SIGPIPE */
    CHECK(now_s() - t0 < 10.0);
    char *st = prov_status(dir);
    CHECK(st && !strcmp(st, "cancelled"));
    free(st);
    th_remove_dir(dir);
}

/* ---- warnings ---- */

static const char kWarn[] =
    "name: warn\nresults: res\nstages:\n"
    "  neg:\n    run: t_count\n    params: {counter: %1$s/count, tag: neg, value: -2}\n";

static void warnings_print_on_the_console_with_the_stage(void) {
    char wf[4200];
    char *dir = fixture(kWarn, wf, sizeof wf), *err = NULL;
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  warning neg: value -2 is negative\n"));
    free(err);
    /* a hit says it again: the result still carries it */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  cached  neg (t_count)\n  warning neg: value -2 is negative\n"));
    free(err);
    th_remove_dir(dir);
}

/* ---- a full disk ---- */

/* Mounts a small tmpfs at path (root only); 1 when mounted. */
static int mount_small(const char *path) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "mount -t tmpfs -o size=256k tmpfs '%s' 2>/dev/null", path);
    return system(cmd) == 0;
}

static void unmount(const char *path) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "umount '%s'", path);
    if (system(cmd) != 0) fprintf(stderr, "could not unmount %s\n", path);
}

/* Fills the file system of folder dir to the last byte. */
static void fill(const char *dir) {
    char path[4400], block[4096];
    memset(block, 'x', sizeof block);
    snprintf(path, sizeof path, "%s/fill", dir);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    while (fd >= 0 && write(fd, block, sizeof block) > 0) {}
    while (fd >= 0 && write(fd, block, 1) > 0) {}
    if (fd >= 0) close(fd);
}

static const char kFull[] =
    "name: full\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a.up}\n";

static void a_full_disk_says_no_space_left_and_where(void) {
    char wf[4200], res[4300], cache[4300];
    char *dir = fixture(kFull, wf, sizeof wf), *err = NULL;
    th_path(res, sizeof res, dir, "res");
    th_path(cache, sizeof cache, dir, ".unwrapflow");
    mkdir(res, 0755);
    mkdir(cache, 0755);
    if (!mount_small(res)) {
        /* no tmpfs: a file-size limit (EFBIG) stands in for the cache disk; the results
         * disk's check needs a full file system */
        CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
        proc p;
        snprintf(p.err, sizeof p.err, "%s/fsize.err", dir);
        if ((p.pid = fork()) == 0) {
            int e = open(p.err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(e, 2);
            struct rlimit lim = {1, 1};
            signal(SIGXFSZ, SIG_IGN);
            setrlimit(RLIMIT_FSIZE, &lim);
            exec_cli((const char *[]){"run", wf, "--force-all", NULL});
        }
        CHECK_INT(finish(&p), 1);
        err = th_read(p.err);
        CHECK(has(err, "/result.json': File too large"));
        free(err);
        uf_test_skip("a full results disk needs a small tmpfs (mount as root): checked the cache with a file-size "
                     "limit only");
        th_remove_dir(dir);
        return;
    }
    /* the results disk: the converter says only "cannot write", the engine adds why */
    fill(res);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 1);
    CHECK(has(err, "while publishing 'a.up': no space left on device in '"));
    CHECK(has(err, "/res': cannot write '"));
    free(err);
    unmount(res);
    /* the cache disk: the stage's result cannot be written */
    CHECK(mount_small(cache));
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    fill(cache);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--force-all", NULL}, NULL, &err), 1);
    CHECK(has(err, "  FAILED  a: cannot write '"));
    CHECK(has(err, "/result.json': No space left on device"));
    free(err);
    unmount(cache);
    th_remove_dir(dir);
}

/* ---- what a killed run leaves ---- */

static void age(const char *path, double seconds) {
    struct timespec t[2];
    clock_gettime(CLOCK_REALTIME, &t[0]);
    t[0].tv_sec -= (time_t)seconds;
    t[1] = t[0];
    utimensat(AT_FDCWD, path, t, 0);
}

/* Files in the cache's tmp/, in any folder (the handles' locks not counted). */
static int tmp_files(const char *dir) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "find '%s/.unwrapflow/tmp' -mindepth 1 ! -name 'run-*.lock' 2>/dev/null | wc -l", dir);
    FILE *f = popen(cmd, "r");
    int n = -1;
    if (f && fscanf(f, "%d", &n) != 1) n = -1;
    if (f) pclose(f);
    return n;
}

static const char kPub[] =
    "name: pub\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n";

static void the_next_run_removes_the_temporaries_a_dead_run_left_in_the_results(void) {
    char wf[4200], dead[4400], live[4400], young[4400], prov[4400];
    char *dir = fixture(kPub, wf, sizeof wf);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    snprintf(dead, sizeof dead, "%s/res/a/.out.txt.uf-deadbeef", dir);
    snprintf(live, sizeof live, "%s/res/a/.out.txt.uf-cafe0001", dir);
    snprintf(young, sizeof young, "%s/res/a/.out.txt.uf-cafe0002", dir);
    snprintf(prov, sizeof prov, "%s/res/.provenance.json.uf-0badf00d", dir);
    th_write(dead, "half");
    th_write(live, "being written");
    th_write(young, "just made");
    th_write(prov, "{");
    age(dead, 60), age(live, 60), age(prov, 60);
    int lfd = open(live, O_RDONLY); /* a live run writing it holds its lock */
    CHECK(lfd >= 0 && flock(lfd, LOCK_EX) == 0);
    /* a no-op rerun sweeps the results folder itself (it writes the provenance there) */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    CHECK(access(prov, F_OK) != 0);
    CHECK(access(dead, F_OK) == 0); /* a/ was not written */
    /* a run that writes into a/ sweeps it: the dead one goes, the live and the young stay */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "a.value=2", NULL}, NULL, NULL), 0);
    CHECK(access(dead, F_OK) != 0);
    CHECK(access(live, F_OK) == 0);
    CHECK(access(young, F_OK) == 0);
    close(lfd);
    th_remove_dir(dir);
}

static void the_next_run_or_gc_removes_what_a_killed_run_left_in_the_cache(void) {
    char wf[4200], counter[4300], cache[4300];
    char *dir = fixture(kLong, wf, sizeof wf);
    th_path(counter, sizeof counter, dir, "count");
    th_path(cache, sizeof cache, dir, ".unwrapflow");
    for (int round = 0; round < 2; round++) {
        proc p;
        spawn(&p, dir, "killed", (const char *[]){"run", wf, NULL});
        CHECK(wait_for_tag(counter, "s", 10));
        kill(p.pid, SIGKILL);
        finish(&p);
        sleep_s(0.2); /* the stage's child dies of PDEATHSIG */
        CHECK(tmp_files(dir) > 0); /* the stage's folder */
        if (round == 0) /* the next run that needs tmp/ */
            CHECK_INT(cli(dir, (const char *[]){"run", wf, "--set", "s.seconds=0", NULL}, NULL, NULL), 0);
        else
            CHECK_INT(cli(dir, (const char *[]){"gc", "--cache", cache, NULL}, NULL, NULL), 0);
        CHECK_INT(tmp_files(dir), 0);
        unlink(counter);
    }
    th_remove_dir(dir);
}

/* ---- a signal while the results folder is written ---- */

/* Regular files under root whose name holds ".uf-" (a publisher's temporary), or -1. */
static int temporaries_in(const char *root) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "find '%s' -name '*.uf-*' 2>/dev/null | wc -l", root);
    FILE *f = popen(cmd, "r");
    int n = -1;
    if (f && fscanf(f, "%d", &n) != 1) n = -1;
    if (f) pclose(f);
    return n;
}

enum { kPubStages = 100, kPubRounds = 12 };

/* SIGTERM or SIGINT at moments spread over a run that only publishes (every stage a cache
 * hit, a fresh results folder each round): whenever the run ends, every published file is
 * whole (the same bytes as a complete run's), no temporary is left, and a folder holding
 * any result holds the provenance that lists them, complete JSON.  Before, a signal while
 * publishing ended the process there: temporaries left, and no provenance.json. */
static void a_signal_while_publishing_leaves_every_file_whole_and_the_provenance(void) {
    char *dir = uf_test_tmpdir(), wf[4200], counter[4300], ref[4300], res[4300];
    size_t cap = 200 + (size_t)kPubStages * 200;
    char *text = malloc(cap);
    size_t n = (size_t)snprintf(text, cap, "name: pubsig\nstages:\n");
    th_path(counter, sizeof counter, dir, "count");
    for (int i = 0; i < kPubStages; i++)
        n += (size_t)snprintf(text + n, cap - n, "  s%03d:\n    run: t_count\n    params: {counter: %s, tag: s%03d, value: %d}\n"
                              "    publish: {out: s%03d/out.txt}\n",
                              i, counter, i, i, i);
    th_path(wf, sizeof wf, dir, "wf.yaml");
    th_write(wf, text);
    free(text);
    th_path(ref, sizeof ref, dir, "ref");
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--results", ref, NULL}, NULL, NULL), 0);
    th_path(res, sizeof res, dir, "timed");
    double t0 = now_s();
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--results", res, NULL}, NULL, NULL), 0);
    double span = now_s() - t0;
    int hit = 0; /* rounds the signal reached while the folder was being written */
    for (int k = 0; k < kPubRounds; k++) {
        char name[32];
        snprintf(name, sizeof name, "r%02d", k);
        th_path(res, sizeof res, dir, name);
        int sig = k % 2 ? SIGINT : SIGTERM;
        proc p;
        spawn(&p, dir, name, (const char *[]){"run", wf, "--results", res, NULL});
        sleep_s(span * (0.15 + 0.85 * k / (kPubRounds - 1)));
        kill(p.pid, sig);
        int code = finish(&p);
        int present = 0, whole = 0;
        for (int i = 0; i < kPubStages; i++) {
            char a[4500], b[4500];
            snprintf(a, sizeof a, "%s/s%03d/out.txt", res, i);
            snprintf(b, sizeof b, "%s/s%03d/out.txt", ref, i);
            char *ta = th_read(a), *tb = th_read(b);
            present += ta != NULL;
            whole += ta && tb && !strcmp(ta, tb);
            free(ta), free(tb);
        }
        char prov[4500];
        snprintf(prov, sizeof prov, "%s/provenance.json", res);
        char *pt = th_read(prov);
        cJSON *j = pt ? cJSON_Parse(pt) : NULL;
        int listed = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(j, "stages"));
        CHECK_INT(whole, present);
        CHECK_INT(temporaries_in(res), 0);
        if (present) CHECK(j && listed == kPubStages);
        if (present && code == 128 + sig) hit++;
        fprintf(stderr, "  round %d: signal %d, exit %d, %d files, provenance %s\n", k, sig, code, present,
                j ? "whole" : pt ? "broken" : "absent");
        cJSON_Delete(j);
        free(pt);
    }
    CHECK(hit >= 1); /* the signal did land while publishing, in some round */
    th_remove_dir(dir);
}

/* ---- the cache verifies what it trusts ---- */

static const char kRead[] =
    "name: read\nresults: res\nstages:\n"
    "  r:\n    run: t_read\n    params: {counter: %1$s/count, tag: r, file: %1$s/in.txt}\n    publish: {out: r/out.txt}\n";

static void an_input_edited_in_place_with_its_size_and_mtime_restored_is_hashed_again(void) {
    char wf[4200], in[4300], out[4400];
    char *dir = fixture(kRead, wf, sizeof wf), *err = NULL;
    th_path(in, sizeof in, dir, "in.txt");
    th_write(in, "first\n");
    age(in, 60); /* past the memo's 2 s racy window, so the first run memoises it */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    struct stat before;
    CHECK(stat(in, &before) == 0);
    th_write(in, "FIRST\n"); /* same size */
    struct timespec t[2] = {before.st_atim, before.st_mtim};
    CHECK(utimensat(AT_FDCWD, in, t, 0) == 0); /* touch -r: the mtime put back */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  ran     r (t_read)"));
    free(err);
    snprintf(out, sizeof out, "%s/res/r/out.txt", dir);
    char *text = th_read(out);
    CHECK(text && !strcmp(text, "FIRST\n"));
    free(text);
    th_remove_dir(dir);
}

static const char kAB[] =
    "name: ab\nresults: res\nstages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n"
    "  b:\n    run: t_count\n    inputs: {in: a.out}\n    params: {counter: %1$s/count, tag: b}\n    publish: {out: b/out.txt}\n";

/* The cache path of the object holding the bytes of the results file rel. */
static void object_of(const char *dir, const char *rel, char *out, size_t n) {
    char path[4400], hex[65];
    snprintf(path, sizeof path, "%s/res/%s", dir, rel);
    uf_hash h;
    uf_error e;
    uf_error_clear(&e);
    CHECK(uf_hash_file(path, &h, &e) == 0);
    uf_hash_hex(&h, hex);
    snprintf(out, n, "%s/.unwrapflow/objects/sha256/%.2s/%s", dir, hex, hex + 2);
}

/* Same length, other bytes, as a hand edit would. */
static void tamper(const char *path) {
    chmod(path, 0644);
    char *text = th_read(path);
    CHECK(text && text[0]);
    if (text && text[0]) text[0] = text[0] == 'X' ? 'Y' : 'X';
    if (text) th_write(path, text);
    free(text);
}

static void a_hand_edited_object_is_never_published_or_computed_on(void) {
    char wf[4200], obj[4400], out[4400], cache[4300];
    char *dir = fixture(kAB, wf, sizeof wf), *err = NULL, *text = NULL;
    th_path(cache, sizeof cache, dir, ".unwrapflow");
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    object_of(dir, "a/out.txt", obj, sizeof obj);
    tamper(obj);
    /* published anew (the copy was removed): refused, naming the object */
    snprintf(out, sizeof out, "%s/res/a/out.txt", dir);
    unlink(out);
    CHECK(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err) != 0);
    CHECK(has(err, "while publishing 'a/out.txt'"));
    CHECK(has(err, "is corrupt: its bytes hash to '"));
    CHECK(access(out, F_OK) != 0);
    free(err);
    /* read by a stage (--force b): b fails rather than caching a result made from it */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--force", "b", NULL}, NULL, &err), 1);
    CHECK(has(err, "  FAILED  b: "));
    CHECK(has(err, "is corrupt"));
    free(err);
    /* fsck finds it; --repair removes it and the action that names it; the next run
     * computes it again and everything is whole */
    CHECK_INT(cli(dir, (const char *[]){"fsck", "--cache", cache, NULL}, &text, NULL), 1);
    CHECK(has(text, "is corrupt"));
    CHECK(has(text, "3 problems")); /* the object, the action naming it, the plan state naming it */
    free(text);
    CHECK_INT(cli(dir, (const char *[]){"fsck", "--cache", cache, "--repair", NULL}, &text, NULL), 0);
    CHECK(has(text, "(removed)"));
    free(text);
    CHECK(access(obj, F_OK) != 0);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, &err), 0);
    CHECK(has(err, "  ran     a (t_count)"));
    free(err);
    CHECK_INT(cli(dir, (const char *[]){"fsck", "--cache", cache, NULL}, &text, NULL), 0);
    CHECK(has(text, "no problems"));
    free(text);
    /* a stage that is forced and makes the bytes of a corrupt object replaces it */
    tamper(obj);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, "--force", "a", NULL}, NULL, NULL), 0);
    CHECK_INT(cli(dir, (const char *[]){"fsck", "--cache", cache, NULL}, &text, NULL), 0);
    free(text);
    th_remove_dir(dir);
}

/* The plan state file of the workflow (one in this cache). */
static void plan_state(const char *dir, char *out, size_t n) {
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "ls '%s'/.unwrapflow/state/plan/*.tsv", dir);
    FILE *f = popen(cmd, "r");
    out[0] = '\0';
    if (f && fgets(out, (int)n, f)) out[strcspn(out, "\n")] = '\0';
    if (f) pclose(f);
}

static void a_hand_edited_plan_state_is_not_trusted_over_the_actions(void) {
    char wf[4200], plan[4400], out[4400];
    char *dir = fixture(kAB, wf, sizeof wf);
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    plan_state(dir, plan, sizeof plan);
    char *text = th_read(plan);
    /* a's output hash made b's, in a's line */
    char *la = text ? strstr(text, "\nS\ta\t") : NULL, *lb = text ? strstr(text, "\nS\tb\t") : NULL;
    char *ha = la ? strstr(la, "out=") : NULL, *hb = lb ? strstr(lb, "out=") : NULL;
    CHECK(ha && hb);
    if (ha && hb) memcpy(ha + 4, hb + 4, 64);
    if (text) th_write(plan, text);
    free(text);
    snprintf(out, sizeof out, "%s/res/a/out.txt", dir);
    unlink(out); /* so that it is published again, from whichever object the run believes */
    CHECK_INT(cli(dir, (const char *[]){"run", wf, NULL}, NULL, NULL), 0);
    text = th_read(out);
    CHECK(text && strstr(text, "tag=a") && !strstr(text, "tag=b"));
    free(text);
    th_remove_dir(dir);
}

int main(void) {
    const char *bin = getenv("UF_BINARY_DIR");
    snprintf(g_cli, sizeof g_cli, "%s/uf_test_cli", bin ? bin : ".");
    if (access(g_cli, X_OK) != 0) {
        uf_test_skip("uf_test_cli not built");
        return uf_test_done();
    }
    UF_RUN(sighup_cancels_like_sigint_and_writes_the_provenance);
    UF_RUN(a_closed_pipe_cancels_like_sigint_and_writes_the_provenance);
    UF_RUN(warnings_print_on_the_console_with_the_stage);
    UF_RUN(a_full_disk_says_no_space_left_and_where);
    UF_RUN(the_next_run_removes_the_temporaries_a_dead_run_left_in_the_results);
    UF_RUN(a_signal_while_publishing_leaves_every_file_whole_and_the_provenance);
    UF_RUN(the_next_run_or_gc_removes_what_a_killed_run_left_in_the_cache);
    UF_RUN(an_input_edited_in_place_with_its_size_and_mtime_restored_is_hashed_again);
    UF_RUN(a_hand_edited_object_is_never_published_or_computed_on);
    UF_RUN(a_hand_edited_plan_state_is_not_trusted_over_the_actions);
    return uf_test_done();
}
