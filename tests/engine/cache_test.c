/* tests/engine/cache_test.c: the content store, actions, locks, state and crash safety.
 *
 * Integrity is checked the strong way: every visible object is re-hashed and must match
 * its name, every visible action must parse.  Crashes are real (children killed with
 * SIGKILL while writing), concurrency is real (forked writers), the full disk is a real
 * 64 KiB tmpfs (root only; skipped with a message otherwise), and gc ages files by
 * backdating their mtimes.
 */
#include <cjson/cJSON.h>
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

#include "engine/cache.h"
#include "engine/fs.h"
#include "tests/engine/cache_fixture.h"
#include "tests/test.h"

/* ----------------------------------------------------------- open, layout ---- */

static void open_should_create_the_layout_and_a_version_file(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    const char *parts[] = {"objects/sha256", "actions", "locks", "state", "tmp"};
    char path[4300];
    for (size_t i = 0; i < 5; i++) {
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", uf_cache_dir(c), parts[i]);
        CHECK(stat(path, &st) == 0 && S_ISDIR(st.st_mode));
    }
    snprintf(path, sizeof path, "%s/version", uf_cache_dir(c));
    uf_error err = {0};
    char *v = uf_fs_read_all(path, NULL, NULL, &err);
    CHECK_STR(v, "unwrapflow cache v1\n");
    free(v);
    uf_cache *again = uf_cache_open(uf_cache_dir(c), &err);
    CHECK(again != NULL);
    uf_cache_close(again);
    cleanup(c, dir);
}

static void an_unknown_version_should_be_an_error_saying_what_to_do(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char path[4600], cdir[4200];
    snprintf(cdir, sizeof cdir, "%s", uf_cache_dir(c));
    snprintf(path, sizeof path, "%s/version", cdir);
    uf_error err = {0};
    CHECK_OK(uf_fs_write_atomic(path, NULL, "unwrapflow cache v7\n", 20, 0644, 0, &err), &err);
    uf_cache *bad = uf_cache_open(cdir, &err);
    CHECK(bad == NULL);
    CHECK_INT(err.code, UF_EINVAL);
    CHECK(strstr(err.msg, cdir) != NULL);
    CHECK(strstr(err.msg, "unwrapflow cache v7") != NULL);
    CHECK(strstr(err.hint, "remove the folder") != NULL && strstr(err.hint, "--cache") != NULL);
    /* a non-empty folder that is not a cache is refused too (gc must never run there) */
    char other[4300];
    snprintf(other, sizeof other, "%s/notacache", dir);
    mkdir(other, 0777);
    snprintf(path, sizeof path, "%s/thesis.tex", other);
    FILE *f = fopen(path, "w");
    fputs("precious", f);
    fclose(f);
    uf_error_clear(&err);
    CHECK(uf_cache_open(other, &err) == NULL);
    CHECK(strstr(err.msg, "is not an unwrapflow cache") != NULL);
    CHECK_INT(count_entries(other), 1);
    cleanup(c, dir);
}

/* --------------------------------------------------------------- objects ---- */

static void put_file_should_store_a_read_only_object_named_by_its_hash(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_error err = {0};
    uf_hash h, h2, expect;
    uf_hash_bytes("abc", 3, &expect);
    CHECK(!uf_cache_has_object(c, &expect));
    CHECK_OK(put_bytes(c, "abc", 3, &h, &err), &err);
    CHECK(uf_hash_equal(&h, &expect));
    CHECK(uf_cache_has_object(c, &h));
    char path[4300], want[4300];
    uf_cache_object_path(c, &h, path, sizeof path);
    snprintf(want, sizeof want, "%s/objects/sha256/ba/7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad",
             uf_cache_dir(c));
    CHECK_STR(path, want);
    struct stat st;
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0444);
    char *text = uf_fs_read_all(path, NULL, NULL, &err);
    CHECK_STR(text, "abc");
    free(text);
    /* the same bytes again: deduplicated, the tmp file gone */
    CHECK_OK(put_bytes(c, "abc", 3, &h2, &err), &err);
    CHECK(uf_hash_equal(&h, &h2));
    snprintf(path, sizeof path, "%s/tmp", uf_cache_dir(c));
    CHECK_INT(count_tmp_files(path), 0);
    /* a file from outside the cache, and from another file system */
    char out[4300];
    snprintf(out, sizeof out, "%s/outside.txt", dir);
    FILE *f = fopen(out, "w");
    fputs("outside", f);
    fclose(f);
    CHECK_OK(uf_cache_put_file(c, out, &h, &err), &err);
    CHECK(uf_cache_has_object(c, &h) && access(out, F_OK) != 0);
    if (access("/dev/shm", W_OK) == 0) {
        snprintf(out, sizeof out, "/dev/shm/uf-cache-test-%d", (int)getpid());
        f = fopen(out, "w");
        fputs("from another file system", f);
        fclose(f);
        CHECK_OK(uf_cache_put_file(c, out, &h, &err), &err);
        CHECK(uf_cache_has_object(c, &h) && access(out, F_OK) != 0);
    }
    int no, na;
    check_integrity(c, &no, &na);
    CHECK_INT(no, access("/dev/shm", W_OK) == 0 ? 3 : 2);
    cleanup(c, dir);
}

/* --------------------------------------------------------------- actions ---- */

static void actions_should_round_trip_and_corrupt_ones_read_as_absent(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_error err = {0};
    uf_hash key;
    key_of("stage key 1", &key);
    CHECK(uf_cache_get_action(c, &key, &err) == NULL);
    CHECK_INT(err.code, UF_OK);
    cJSON *a = cJSON_Parse("{\"outputs\":{\"mesh\":\"ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad\"},"
                           "\"metrics\":{\"volume\":1.5},\"wall\":0.25}");
    CHECK_OK(uf_cache_put_action(c, &key, a, &err), &err);
    cJSON *b = uf_cache_get_action(c, &key, &err);
    CHECK(b && cJSON_Compare(a, b, 1));
    cJSON_Delete(b);
    /* corrupt content: truncated JSON, not an object, binary junk */
    char path[4300], hex[65];
    uf_hash_hex(&key, hex);
    snprintf(path, sizeof path, "%s/actions/%s.json", uf_cache_dir(c), hex);
    const char *junk[] = {"{\"outputs\":{\"mesh\":\"ba78", "[1,2]", "\x01\x02\xff"};
    for (int i = 0; i < 3; i++) {
        CHECK_OK(uf_fs_write_atomic(path, NULL, junk[i], strlen(junk[i]), 0644, 0, &err), &err);
        CHECK(uf_cache_get_action(c, &key, &err) == NULL);
        CHECK_INT(err.code, UF_OK);
    }
    cJSON_Delete(a);
    cleanup(c, dir);
}

/* ------------------------------------------------------------- atomicity ---- */

static void a_crash_leftover_in_tmp_should_be_invisible_and_collected(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_error err = {0};
    /* what a process killed mid-write leaves: a partial file in its private folder under
     * tmp/, whose lock nobody holds any more, and nothing else */
    char dead[4300], dead_lock[4400], partial[4400], loose_old[4300], loose_new[4300];
    snprintf(dead, sizeof dead, "%s/tmp/run-dead00", uf_cache_dir(c));
    snprintf(dead_lock, sizeof dead_lock, "%s.lock", dead);
    snprintf(partial, sizeof partial, "%s/out-0.ply", dead);
    CHECK(mkdir(dead, 0700) == 0);
    write_text(dead_lock, "", 0);
    write_text(partial, "ply\nformat binary_little_endian 1.0\nelement vert", 0);
    /* earlier versions' temporaries in tmp/ itself: only the one-hour rule removes those */
    snprintf(loose_old, sizeof loose_old, "%s/tmp/old.ply", uf_cache_dir(c));
    snprintf(loose_new, sizeof loose_new, "%s/tmp/new.ply", uf_cache_dir(c));
    write_text(loose_old, "ply", 2 * 3600);
    write_text(loose_new, "ply", 0);
    char *fresh = uf_cache_tmp_path(c, ".json", &err); /* this handle's own */
    int no, na;
    check_integrity(c, &no, &na);
    CHECK_INT(no, 0);
    CHECK_INT(na, 0);
    uf_gc_stats st;
    CHECK_OK(uf_cache_gc(c, 30, &st, &err), &err);
    CHECK(access(dead, F_OK) != 0 && access(dead_lock, F_OK) != 0); /* dead: removed, young as it is */
    CHECK(access(loose_old, F_OK) != 0);                           /* stale: removed */
    CHECK(access(loose_new, F_OK) == 0);                           /* under an hour: maybe still being written */
    CHECK(access(fresh, F_OK) == 0);                               /* a live handle's */
    free(fresh);
    cleanup(c, dir);
}

/* A child writes objects and actions in a loop and is SIGKILLed at a random moment;
 * whatever is visible afterwards must be complete. */
static void a_writer_killed_at_any_instant_should_leave_only_complete_files(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    srand(7);
    for (int round = 0; round < 10; round++) {
        int ready[2];
        CHECK(pipe(ready) == 0);
        pid_t pid = fork();
        if (pid == 0) {
            uf_error err = {0};
            uf_cache *cc = uf_cache_open(uf_cache_dir(c), &err);
            size_t n = 1u << 20;
            char *buf = malloc(n), *pad = malloc(200001);
            for (unsigned i = 0;; i++) {
                /* objects up to 1 MiB; actions of 200 kB, rewritten under one key in odd
                 * rounds, so a kill often lands inside a write: a non-atomic write would
                 * leave a truncated file for check_integrity to find */
                memset(buf, (int)(i + 1 + round * 1000), n);
                size_t len = (size_t)(i * 7919u + 1) % n;
                uf_hash h, key;
                if (round % 2 == 0 && put_bytes(cc, buf, len, &h, &err)) _exit(2);
                if (round % 2 == 1) uf_hash_bytes(&i, sizeof i, &h);
                char name[64], hex[65];
                snprintf(name, sizeof name, "key %d %u", round, round % 2 ? 0 : i);
                key_of(name, &key);
                uf_hash_hex(&h, hex);
                cJSON *a = cJSON_CreateObject();
                cJSON_AddStringToObject(a, "out", hex);
                memset(pad, 'a' + (int)(i % 26), 200000);
                pad[200000] = '\0';
                cJSON_AddStringToObject(a, "pad", pad);
                if (uf_cache_put_action(cc, &key, a, &err)) _exit(3);
                cJSON_Delete(a);
                if (i == 0 && write(ready[1], "R", 1) != 1) _exit(4);
            }
        }
        char x;
        CHECK(read(ready[0], &x, 1) == 1); /* kill after the first put, at a random instant */
        close(ready[0]);
        close(ready[1]);
        struct timespec t = {0, (long)(rand() % 30) * 1000000L};
        nanosleep(&t, NULL);
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    }
    int no, na;
    check_integrity(c, &no, &na);
    CHECK(no > 0);
    fprintf(stderr, "  after 10 kills: %d objects, %d actions, all complete\n", no, na);
    cleanup(c, dir);
}

/* ----------------------------------------------------------- concurrency ---- */

static void concurrent_writers_should_never_corrupt_the_cache(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    enum { N = 4, PER = 25 };
    pid_t pids[N];
    for (int k = 0; k < N; k++) {
        if ((pids[k] = fork()) == 0) {
            uf_error err = {0};
            uf_cache *cc = uf_cache_open(uf_cache_dir(c), &err);
            if (!cc) _exit(1);
            uf_cache_set_durable(cc, 0); /* atomicity does not rest on the syncs; faster */
            char buf[70000];
            for (int i = 0; i < PER; i++) {
                /* shared content (every child writes it) and own content */
                for (int own = 0; own < 2; own++) {
                    int tag = own ? 1000 * (k + 1) + i : i;
                    size_t len = 1000 + (size_t)tag * 37 % 60000;
                    memset(buf, tag & 0xff, len);
                    snprintf(buf, 32, "object %d", tag);
                    uf_hash h, key;
                    if (put_bytes(cc, buf, len, &h, &err)) _exit(2);
                    char name[64], hex[65];
                    snprintf(name, sizeof name, "key %d", tag);
                    key_of(name, &key);
                    uf_hash_hex(&h, hex);
                    cJSON *a = cJSON_CreateObject();
                    cJSON_AddStringToObject(a, "out", hex);
                    cJSON_AddNumberToObject(a, "tag", tag);
                    if (uf_cache_put_action(cc, &key, a, &err)) _exit(3);
                    cJSON_Delete(a);
                }
            }
            uf_cache_close(cc);
            _exit(0);
        }
    }
    for (int k = 0; k < N; k++) {
        int status = 0;
        waitpid(pids[k], &status, 0);
        CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    int no, na;
    check_integrity(c, &no, &na);
    CHECK_INT(no, PER + N * PER);
    CHECK_INT(na, PER + N * PER);
    /* every action names the object its tag describes */
    for (int tag = 0; tag < PER; tag++) {
        char name[64];
        uf_hash key, h;
        uf_error err = {0};
        snprintf(name, sizeof name, "key %d", tag);
        key_of(name, &key);
        cJSON *a = uf_cache_get_action(c, &key, &err);
        CHECK(a && uf_hash_from_hex(cJSON_GetObjectItem(a, "out")->valuestring, &h) == 0 && uf_cache_has_object(c, &h));
        cJSON_Delete(a);
    }
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s/tmp", uf_cache_dir(c));
    CHECK_INT(count_entries(tmp), 0);
    cleanup(c, dir);
}

/* ----------------------------------------------------------------- locks ---- */

/* Two runs started together on a new cache both create it: the one that finds no version
 * file, then (a moment later) the other's layout, must see that the folder has just become a
 * cache rather than call it "not an unwrapflow cache".  Openers start together on a barrier
 * (a pipe closed by the parent); 20 rounds of 6 caught the race in most rounds. */
static void openers_racing_to_create_one_cache_should_all_succeed(void) {
    enum { ROUNDS = 20, N = 6 };
    int failed = 0;
    for (int round = 0; round < ROUNDS; round++) {
        char *base = uf_test_tmpdir(), dir[4200];
        snprintf(dir, sizeof dir, "%s/cache", base);
        int go[2];
        if (pipe(go) != 0) { CHECK(0); free(base); return; }
        pid_t pids[N];
        for (int k = 0; k < N; k++) {
            if ((pids[k] = fork()) == 0) {
                close(go[1]);
                char b;
                (void)read(go[0], &b, 1); /* returns 0 when the parent closes its end */
                uf_error err = {0};
                uf_cache *cc = uf_cache_open(dir, &err);
                if (!cc) fprintf(stderr, "  opener %d: %s\n", k, err.msg);
                uf_cache_close(cc);
                _exit(cc ? 0 : 1);
            }
        }
        close(go[0]);
        close(go[1]);
        for (int k = 0; k < N; k++) {
            int status = 0;
            waitpid(pids[k], &status, 0);
            failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        }
        uf_error err = {0};
        uf_cache *c = uf_cache_open(dir, &err);
        CHECK(c != NULL);
        cleanup(c, base);
    }
    CHECK_INT(failed, 0);
}

static void a_held_lock_should_make_trylock_fail_until_released(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash key;
    key_of("the key", &key);
    int to_child[2], to_parent[2];
    CHECK(pipe(to_child) == 0 && pipe(to_parent) == 0);
    pid_t pid = fork();
    if (pid == 0) {
        uf_error err = {0};
        uf_cache *cc = uf_cache_open(uf_cache_dir(c), &err);
        int fd = -1;
        char x = 0;
        if (!cc || uf_cache_lock(cc, &key, &fd, &err)) _exit(1);
        if (write(to_parent[1], "L", 1) != 1 || read(to_child[0], &x, 1) != 1) _exit(2);
        uf_cache_unlock(cc, fd);
        uf_cache_close(cc);
        _exit(0);
    }
    char x = 0;
    CHECK(read(to_parent[0], &x, 1) == 1 && x == 'L');
    uf_error err = {0};
    int fd = -1;
    CHECK_INT(uf_cache_trylock(c, &key, &fd, &err), 0);
    /* a different key is free */
    uf_hash other;
    key_of("another key", &other);
    int fd2 = -1;
    CHECK_INT(uf_cache_trylock(c, &other, &fd2, &err), 1);
    uf_cache_unlock(c, fd2);
    CHECK(write(to_child[1], "U", 1) == 1);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    CHECK_INT(uf_cache_trylock(c, &key, &fd, &err), 1);
    /* and a second handle in this process conflicts too */
    uf_cache *c2 = uf_cache_open(uf_cache_dir(c), &err);
    int fd3 = -1;
    CHECK_INT(uf_cache_trylock(c2, &key, &fd3, &err), 0);
    uf_cache_close(c2);
    uf_cache_unlock(c, fd);
    cleanup(c, dir);
}

static void lock_should_wait_for_the_holder(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash key;
    key_of("slow key", &key);
    int to_parent[2];
    CHECK(pipe(to_parent) == 0);
    pid_t pid = fork();
    if (pid == 0) {
        uf_error err = {0};
        int fd = -1;
        if (uf_cache_lock(c, &key, &fd, &err)) _exit(1);
        if (write(to_parent[1], "L", 1) != 1) _exit(2);
        struct timespec t = {0, 300000000L};
        nanosleep(&t, NULL);
        _exit(0); /* dying releases the lock: no stale lock after a kill */
    }
    char x;
    CHECK(read(to_parent[0], &x, 1) == 1);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    uf_error err = {0};
    int fd = -1;
    CHECK_OK(uf_cache_lock(c, &key, &fd, &err), &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double waited = (double)(t1.tv_sec - t0.tv_sec) + (t1.tv_nsec - t0.tv_nsec) * 1e-9;
    CHECK(waited > 0.2);
    uf_cache_unlock(c, fd);
    waitpid(pid, NULL, 0);
    cleanup(c, dir);
}

/* The executor forks stage children while it holds locks; unlocking in the parent must
 * release the lock even though a child still has the descriptor. */
static void unlock_should_release_even_when_a_forked_child_holds_the_descriptor(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash key;
    key_of("forked", &key);
    uf_error err = {0};
    int fd = -1;
    CHECK_OK(uf_cache_lock(c, &key, &fd, &err), &err);
    int gate[2];
    CHECK(pipe(gate) == 0);
    pid_t pid = fork();
    if (pid == 0) {
        char x;
        close(gate[1]);
        if (read(gate[0], &x, 1) < 0) _exit(1); /* returns when the parent closes its end */
        _exit(0);
    }
    close(gate[0]);
    uf_cache_unlock(c, fd);
    uf_cache *c2 = uf_cache_open(uf_cache_dir(c), &err);
    int fd2 = -1;
    CHECK_INT(uf_cache_trylock(c2, &key, &fd2, &err), 1);
    uf_cache_unlock(c2, fd2);
    uf_cache_close(c2);
    close(gate[1]);
    waitpid(pid, NULL, 0);
    cleanup(c, dir);
}

/* ----------------------------------------------------------------- state ---- */

static void state_files_should_round_trip_and_refuse_escaping_names(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_error err = {0};
    CHECK(uf_cache_read_state(c, "runs/none.json", &err) == NULL);
    CHECK_INT(err.code, UF_OK);
    cJSON *v = cJSON_Parse("{\"b\":[1,2],\"a\":\"x\"}");
    CHECK_OK(uf_cache_write_state(c, "deep/er/s.json", v, &err), &err);
    cJSON *w = uf_cache_read_state(c, "deep/er/s.json", &err);
    CHECK(w && cJSON_Compare(v, w, 1));
    cJSON_Delete(w);
    const char *bad[] = {"../x.json", "/etc/x", "a//b", ".hidden", "a/", "a/../../b", ""};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        uf_error_clear(&err);
        CHECK_INT(uf_cache_write_state(c, bad[i], v, &err), UF_EINVAL);
    }
    cJSON_Delete(v);
    cleanup(c, dir);
}

/* ------------------------------------------------------------- full disk ---- */

static void a_full_disk_should_give_enospc_and_leave_the_cache_unchanged(void) {
    char *dir = uf_test_tmpdir(), mnt[4200], cmd[8600];
    snprintf(mnt, sizeof mnt, "%s/mnt", dir);
    mkdir(mnt, 0777);
    snprintf(cmd, sizeof cmd, "mount -t tmpfs -o size=64k tmpfs '%s' >/dev/null 2>&1", mnt);
    if (system(cmd) != 0) {
        uf_test_skip("cannot mount a tmpfs (not root?): full-disk test skipped");
        rmdir(mnt), rmdir(dir), free(dir);
        return;
    }
    uf_error err = {0};
    uf_cache *c = uf_cache_open(mnt, &err);
    CHECK(c != NULL);
    uf_hash key, h;
    key_of("k", &key);
    cJSON *small = cJSON_Parse("{\"out\":\"small\"}");
    CHECK_OK(uf_cache_put_action(c, &key, small, &err), &err);
    /* an action too large for the disk */
    size_t n = 200000;
    char *big = malloc(n + 1);
    memset(big, 'x', n);
    big[n] = '\0';
    cJSON *huge = cJSON_CreateObject();
    cJSON_AddStringToObject(huge, "out", big);
    CHECK_INT(uf_cache_put_action(c, &key, huge, &err), UF_ENOSPC);
    CHECK(strstr(err.msg, mnt) != NULL);
    CHECK(strstr(err.hint, "unchanged") != NULL);
    cJSON *back = uf_cache_get_action(c, &key, &err);
    CHECK(back && cJSON_Compare(back, small, 1));
    cJSON_Delete(back);
    /* an object copied in from another file system that does not fit */
    char src[4300];
    snprintf(src, sizeof src, "%s/big.bin", dir);
    FILE *f = fopen(src, "wb");
    fwrite(big, 1, n, f);
    fclose(f);
    uf_error_clear(&err);
    CHECK_INT(uf_cache_put_file(c, src, &h, &err), UF_ENOSPC);
    CHECK(!uf_cache_has_object(c, &h));
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s/tmp", mnt);
    CHECK_INT(count_tmp_files(tmp), 0);
    int no, na;
    check_integrity(c, &no, &na);
    CHECK_INT(no, 0);
    CHECK_INT(na, 1);
    uf_cache_close(c);
    cJSON_Delete(small);
    cJSON_Delete(huge);
    free(big);
    snprintf(cmd, sizeof cmd, "umount '%s'", mnt);
    CHECK(system(cmd) == 0);
    uf_fs_remove_tree(dir, &err);
    free(dir);
}

int main(void) {
    UF_RUN(open_should_create_the_layout_and_a_version_file);
    UF_RUN(an_unknown_version_should_be_an_error_saying_what_to_do);
    UF_RUN(put_file_should_store_a_read_only_object_named_by_its_hash);
    UF_RUN(actions_should_round_trip_and_corrupt_ones_read_as_absent);
    UF_RUN(a_crash_leftover_in_tmp_should_be_invisible_and_collected);
    UF_RUN(a_writer_killed_at_any_instant_should_leave_only_complete_files);
    UF_RUN(concurrent_writers_should_never_corrupt_the_cache);
    UF_RUN(openers_racing_to_create_one_cache_should_all_succeed);
    UF_RUN(a_held_lock_should_make_trylock_fail_until_released);
    UF_RUN(lock_should_wait_for_the_holder);
    UF_RUN(unlock_should_release_even_when_a_forked_child_holds_the_descriptor);
    UF_RUN(state_files_should_round_trip_and_refuse_escaping_names);
    UF_RUN(a_full_disk_should_give_enospc_and_leave_the_cache_unchanged);
    return uf_test_done();
}
