/* tests/engine/prefetch_test.c: the look-ahead thread (engine/prefetch.c): what it answers
 * about objects and published copies after a real run, that it answers nothing about
 * objects while gc holds the cache, that a missing cache is no error, and that the thread
 * blocks the signals the run reads through its signalfd. */
#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/cache.h"
#include "engine/prefetch.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static const char kWf[] =
    "name: pf\n"
    "results: res\n"
    "stages:\n"
    "  a:\n    run: t_count\n    params: {counter: %1$s/count, tag: a}\n    publish: {out: a/out.txt}\n"
    "  b:\n    run: t_count\n    inputs: {in: a.out}\n    params: {counter: %1$s/count, tag: b}\n    publish: {out: b/out.txt}\n"
    "  c:\n    run: t_count\n    inputs: {in: b.out}\n    params: {counter: %1$s/count, tag: c}\n    publish: {out: c/out.txt}\n";

typedef struct fx { char *dir; char wf[4096], cache[4096], res[4096], name[160]; } fx;

static void fx_init(fx *f) {
    f->dir = uf_test_tmpdir();
    th_path(f->wf, sizeof f->wf, f->dir, "wf.yaml");
    th_path(f->cache, sizeof f->cache, f->dir, ".unwrapflow");
    th_path(f->res, sizeof f->res, f->dir, "res");
    char text[4096];
    th_fill(text, sizeof text, kWf, f->dir);
    th_write(f->wf, text);
    uf_run_opts o = {0};
    th_run r;
    th_run_wf(f->wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    uf_pstate_name(f->wf, NULL, f->name, sizeof f->name);
}

static void fx_free(fx *f) { th_remove_dir(f->dir); }

/* The output hash of stage `id` in the state. */
static uf_hash output_of(const uf_pstate *s, const char *id) {
    uf_hash h = {{0}};
    CHECK_INT(uf_pstate_output_hashes(uf_pstate_find(s, id), &h, 1), 1);
    return h;
}

static void object_path(const fx *f, const uf_hash *h, char *out, size_t n) {
    char hex[65];
    uf_hash_hex(h, hex);
    snprintf(out, n, "%s/objects/sha256/%.2s/%s", f->cache, hex, hex + 2);
}

static void prefetch_answers_what_the_store_and_results_hold(void) {
    fx f;
    fx_init(&f);
    /* the hashes, from a first look */
    uf_prefetch *p = uf_prefetch_start(f.cache, f.name);
    CHECK(p != NULL);
    const uf_pstate *s = uf_prefetch_state(p);
    CHECK(s && uf_pstate_loaded(s));
    CHECK_INT(uf_pstate_count(s), 3);
    CHECK_INT(uf_pstate_n_published(s), 3);
    uf_hash ha = output_of(s, "a"), hb = output_of(s, "b");
    uf_prefetch_stop(p);
    /* remove b's object and c's published copy, then look again */
    char path[4300];
    object_path(&f, &hb, path, sizeof path);
    CHECK_INT(chmod(path, 0644), 0);
    CHECK_INT(unlink(path), 0);
    th_path(path, sizeof path, f.res, "c/out.txt");
    CHECK_INT(unlink(path), 0);
    p = uf_prefetch_start(f.cache, f.name);
    CHECK(uf_prefetch_state(p) != NULL);
    uf_prefetch_results_dir(p, f.res);
    uf_prefetch_finish(p);
    CHECK_INT(uf_prefetch_known(p, &ha), 1);
    CHECK_INT(uf_prefetch_known(p, &hb), 0); /* absent: the asker looks itself */
    uf_hash other = ha;
    other.b[31] ^= 1;
    CHECK_INT(uf_prefetch_known(p, &other), 0); /* not in the state */
    struct stat sb, want;
    th_path(path, sizeof path, f.res, "a/out.txt");
    CHECK_INT(lstat(path, &want), 0);
    CHECK_INT(uf_prefetch_stat(p, "a/out.txt", &sb), 1);
    CHECK(sb.st_ino == want.st_ino && sb.st_dev == want.st_dev && sb.st_size == want.st_size);
    CHECK(sb.st_mtim.tv_sec == want.st_mtim.tv_sec && sb.st_mtim.tv_nsec == want.st_mtim.tv_nsec);
    CHECK(S_ISREG(sb.st_mode));
    CHECK_INT(uf_prefetch_stat(p, "c/out.txt", &sb), -1);
    CHECK_INT(uf_prefetch_stat(p, "nowhere.txt", &sb), 0);
    uf_prefetch_stop(p);
    fx_free(&f);
}

static void prefetch_trusts_no_object_while_gc_holds_the_cache(void) {
    fx f;
    fx_init(&f);
    char lock[4300];
    th_path(lock, sizeof lock, f.cache, "locks/cache.lock");
    int fd = open(lock, O_RDWR);
    CHECK(fd >= 0);
    CHECK_INT(flock(fd, LOCK_EX), 0); /* as gc holds it */
    uf_prefetch *p = uf_prefetch_start(f.cache, f.name);
    const uf_pstate *s = uf_prefetch_state(p);
    CHECK(s != NULL);
    uf_hash ha = output_of(s, "a");
    uf_prefetch_results_dir(p, f.res);
    uf_prefetch_finish(p);
    CHECK_INT(uf_prefetch_known(p, &ha), 0);
    struct stat sb;
    CHECK_INT(uf_prefetch_stat(p, "a/out.txt", &sb), 1); /* published copies need no lock */
    uf_prefetch_stop(p);
    close(fd);
    fx_free(&f);
}

static void prefetch_of_a_missing_cache_answers_nothing(void) {
    char *dir = uf_test_tmpdir(), cache[4096];
    th_path(cache, sizeof cache, dir, "no/cache/here");
    uf_prefetch *p = uf_prefetch_start(cache, "plan/x-000000000000.tsv");
    CHECK(p != NULL);
    const uf_pstate *s = uf_prefetch_state(p);
    CHECK(s != NULL && !uf_pstate_loaded(s) && uf_pstate_count(s) == 0);
    uf_prefetch_results_dir(p, cache);
    uf_prefetch_finish(p);
    uf_hash h = {{1}};
    struct stat sb;
    CHECK_INT(uf_prefetch_known(p, &h), 0);
    CHECK_INT(uf_prefetch_stat(p, "x", &sb), 0);
    uf_prefetch_stop(p);
    uf_prefetch_stop(NULL);
    uf_prefetch_quiesce(NULL);
    CHECK(uf_prefetch_state(NULL) == NULL);
    CHECK_INT(th_remove_dir(dir), 0);
}

/* SigBlk of the process's one thread that is not the main one, from /proc. */
static unsigned long long other_thread_sigblk(void) {
    DIR *d = opendir("/proc/self/task");
    if (!d) return 0;
    struct dirent *e;
    unsigned long long mask = 0;
    char me[32];
    snprintf(me, sizeof me, "%ld", (long)getpid());
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, me) == 0) continue;
        char path[300], line[256];
        snprintf(path, sizeof path, "/proc/self/task/%s/status", e->d_name);
        FILE *fp = fopen(path, "r");
        while (fp && fgets(line, sizeof line, fp))
            if (strncmp(line, "SigBlk:", 7) == 0) mask = strtoull(line + 7, NULL, 16);
        if (fp) fclose(fp);
    }
    closedir(d);
    return mask;
}

static void prefetch_thread_blocks_the_signals_the_run_reads(void) {
    fx f;
    fx_init(&f);
    uf_prefetch *p = uf_prefetch_start(f.cache, f.name);
    CHECK(uf_prefetch_state(p) != NULL); /* the thread now waits for a results folder */
    unsigned long long m = other_thread_sigblk();
    for (int sig = 1; sig < 32; sig++)
        if (sig != SIGKILL && sig != SIGSTOP) CHECK(m & (1ull << (sig - 1)));
    sigset_t cur;
    CHECK_INT(pthread_sigmask(SIG_SETMASK, NULL, &cur), 0);
    CHECK(!sigismember(&cur, SIGINT)); /* the caller's mask is left as it was */
    uf_prefetch_stop(p); /* wakes it from its wait */
    fx_free(&f);
}

/* A workflow big enough for the run to start the thread (a plan state of 64 KiB and more):
 * a no-op rerun hits everything; a removed object and a removed published copy are both
 * noticed on the next rerun, through the thread's answers. */
static void a_big_rerun_through_the_thread_notices_what_went_missing(void) {
    char *dir = uf_test_tmpdir(), wf[4300], counter[4300], path[4400];
    th_path(wf, sizeof wf, dir, "big.yaml");
    th_path(counter, sizeof counter, dir, "count");
    enum { N = 300 };
    size_t cap = N * 160 + 256, k = 0;
    char *text = malloc(cap);
    CHECK(text != NULL);
    k += (size_t)snprintf(text + k, cap - k, "name: big\nresults: res\nstages:\n");
    for (int i = 0; i < N; i++)
        k += (size_t)snprintf(text + k, cap - k, "  s%d:\n    run: t_count\n    params: {counter: %s, tag: s%d}\n    publish: {out: s%d/out.txt}\n", i, counter, i, i);
    th_write(wf, text);
    free(text);
    uf_run_opts o = {0};
    th_run r;
    th_run_wf(wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    th_run_free(&r);
    char name[160], state[4400];
    uf_pstate_name(wf, NULL, name, sizeof name);
    snprintf(state, sizeof state, "%s/.unwrapflow/state/%s", dir, name);
    struct stat sb;
    CHECK(stat(state, &sb) == 0 && sb.st_size >= (64 << 10)); /* so the run starts the thread */
    o = (uf_run_opts){0};
    th_run_wf(wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK_INT(th_count(counter, "s7") + th_count(counter, "s250"), 2); /* nothing ran again */
    th_run_free(&r);
    /* remove s7's object and s250's published copy */
    fx f = {.dir = dir};
    th_path(f.cache, sizeof f.cache, dir, ".unwrapflow");
    uf_prefetch *p = uf_prefetch_start(f.cache, name);
    uf_hash h = output_of(uf_prefetch_state(p), "s7");
    uf_prefetch_stop(p);
    object_path(&f, &h, path, sizeof path);
    CHECK_INT(unlink(path), 0);
    snprintf(path, sizeof path, "%s/res/s250/out.txt", dir);
    CHECK_INT(unlink(path), 0);
    o = (uf_run_opts){0};
    o.explain = 1;
    th_run_wf(wf, 1, &o, &r);
    CHECK_INT(r.rc, 0);
    CHECK(r.log && strstr(r.log, "  explain s7: output object missing from cache\n"));
    th_run_free(&r);
    CHECK_INT(th_count(counter, "s7"), 2);
    CHECK_INT(th_count(counter, "s250"), 1); /* its copy is published again, not recomputed */
    CHECK_INT(access(path, F_OK), 0);
    CHECK_INT(th_remove_dir(dir), 0);
}

int main(void) {
    UF_RUN(prefetch_answers_what_the_store_and_results_hold);
    UF_RUN(prefetch_trusts_no_object_while_gc_holds_the_cache);
    UF_RUN(prefetch_of_a_missing_cache_answers_nothing);
    UF_RUN(prefetch_thread_blocks_the_signals_the_run_reads);
    UF_RUN(a_big_rerun_through_the_thread_notices_what_went_missing);
    return uf_test_done();
}
