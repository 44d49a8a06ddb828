/* tests/engine/cache_gc_test.c: the input-file memo and garbage collection.
 *
 * The memo is checked by counting real hashing (uf_cache_files_hashed) across runs and by
 * falsifying its file (a believed lie proves the memo answered); gc by backdating the
 * mtimes of actions, objects, temporaries, plan states and YAML memos and checking what
 * survives.
 */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "engine/cache.h"
#include "engine/fs.h"
#include "engine/hash.h"
#include "engine/yaml_memo.h"
#include "tests/engine/cache_fixture.h"
#include "tests/test.h"

/* ------------------------------------------------------------------ memo ---- */

static void an_unchanged_input_should_not_be_hashed_again_in_the_next_run(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char in[4300];
    snprintf(in, sizeof in, "%s/mesh.off", dir);
    write_text(in, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 3600);
    uf_error err = {0};
    uf_hash h1, h2, direct;
    CHECK_OK(uf_hash_file(in, &direct, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h1, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h2, &err), &err);
    CHECK(uf_hash_equal(&h1, &direct) && uf_hash_equal(&h2, &direct));
    CHECK_INT(uf_cache_files_hashed(c), 1);
    CHECK_OK(uf_cache_flush_memo(c, &err), &err);
    const char *cdir = uf_cache_dir(c);
    char cpath[4200];
    snprintf(cpath, sizeof cpath, "%s", cdir);
    uf_cache_close(c);

    /* the next run: answered by the memo */
    c = uf_cache_open(cpath, &err);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h1, &err), &err);
    CHECK(uf_hash_equal(&h1, &direct));
    CHECK_INT(uf_cache_files_hashed(c), 0);
    /* touched (new mtime, same bytes): hashed again, same hash */
    set_mtime(in, 1800);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h1, &err), &err);
    CHECK(uf_hash_equal(&h1, &direct));
    CHECK_INT(uf_cache_files_hashed(c), 1);
    /* edited: a different hash */
    write_text(in, "OFF\n3 1 0\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n", 1200);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h1, &err), &err);
    CHECK(!uf_hash_equal(&h1, &direct));
    CHECK_INT(uf_cache_files_hashed(c), 2);
    uf_cache_close(c);
    cleanup(uf_cache_open(cpath, &err), dir);
}

/* The memo really is what answers: a deliberately falsified entry is believed (so a stale
 * memo would be visible), and only for the same (dev, ino, size, mtime). */
static void the_memo_file_should_answer_for_an_identical_stat(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char in[4300], cpath[4200], memo[4300];
    snprintf(in, sizeof in, "%s/in.txt", dir);
    snprintf(cpath, sizeof cpath, "%s", uf_cache_dir(c));
    snprintf(memo, sizeof memo, "%s/memo", cpath);
    write_text(in, "content", 600);
    uf_error err = {0};
    uf_hash h, fake;
    CHECK_OK(uf_cache_hash_input_file(c, in, &h, &err), &err);
    CHECK_OK(uf_cache_flush_memo(c, &err), &err);
    uf_cache_close(c);
    char hex[65], fakehex[65];
    uf_hash_hex(&h, hex);
    key_of("something else", &fake);
    uf_hash_hex(&fake, fakehex);
    size_t n = 0;
    char *text = uf_fs_read_all(memo, &n, NULL, &err);
    char *at = text ? strstr(text, hex) : NULL;
    CHECK(at != NULL);
    if (at) memcpy(at, fakehex, 64);
    CHECK_OK(uf_fs_write_atomic(memo, NULL, text, n, 0644, 0, &err), &err);
    free(text);
    c = uf_cache_open(cpath, &err);
    uf_hash got;
    CHECK_OK(uf_cache_hash_input_file(c, in, &got, &err), &err);
    CHECK(uf_hash_equal(&got, &fake));
    set_mtime(in, 500);
    CHECK_OK(uf_cache_hash_input_file(c, in, &got, &err), &err);
    CHECK(uf_hash_equal(&got, &h));
    cleanup(c, dir);
}

static void a_racily_recent_file_should_be_hashed_but_not_memoised(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char in[4300];
    snprintf(in, sizeof in, "%s/fresh.txt", dir);
    write_text(in, "just written", 0);
    uf_error err = {0};
    uf_hash h;
    CHECK_OK(uf_cache_hash_input_file(c, in, &h, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c, in, &h, &err), &err);
    CHECK_INT(uf_cache_files_hashed(c), 2);
    cleanup(c, dir);
}

static void two_runs_flushing_the_memo_should_keep_both_entries(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char a[4300], b[4300];
    snprintf(a, sizeof a, "%s/a.txt", dir);
    snprintf(b, sizeof b, "%s/b.txt", dir);
    write_text(a, "aaa", 600);
    write_text(b, "bbb", 600);
    uf_error err = {0};
    uf_cache *c2 = uf_cache_open(uf_cache_dir(c), &err);
    uf_hash h;
    CHECK_OK(uf_cache_hash_input_file(c, a, &h, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c2, b, &h, &err), &err);
    CHECK_OK(uf_cache_flush_memo(c, &err), &err);
    CHECK_OK(uf_cache_flush_memo(c2, &err), &err);
    uf_cache_close(c2);
    uf_cache *c3 = uf_cache_open(uf_cache_dir(c), &err);
    CHECK_OK(uf_cache_hash_input_file(c3, a, &h, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c3, b, &h, &err), &err);
    CHECK_INT(uf_cache_files_hashed(c3), 0);
    uf_cache_close(c3);
    cleanup(c, dir);
}

/* -------------------------------------------------------------------- gc ---- */

/* Puts an action naming the given object hashes, aged age_s. */
static void put_aged_action(uf_cache *c, const char *name, const uf_hash *objs, int n, double age_s) {
    uf_hash key;
    key_of(name, &key);
    cJSON *a = cJSON_CreateObject(), *outs = cJSON_AddObjectToObject(a, "outputs");
    for (int i = 0; i < n; i++) {
        char hex[65], port[16];
        uf_hash_hex(&objs[i], hex);
        snprintf(port, sizeof port, "p%d", i);
        cJSON_AddStringToObject(outs, port, hex);
    }
    uf_error err = {0};
    CHECK_OK(uf_cache_put_action(c, &key, a, &err), &err);
    cJSON_Delete(a);
    char path[4300], hex[65];
    uf_hash_hex(&key, hex);
    snprintf(path, sizeof path, "%s/actions/%s.json", uf_cache_dir(c), hex);
    set_mtime(path, age_s);
}

static void put_aged_object(uf_cache *c, const char *content, double age_s, uf_hash *h) {
    uf_error err = {0};
    CHECK_OK(put_bytes(c, content, strlen(content), h, &err), &err);
    char path[4300];
    uf_cache_object_path(c, h, path, sizeof path);
    set_mtime(path, age_s);
}

static int has_action(uf_cache *c, const char *name) {
    uf_hash key;
    uf_error err = {0};
    key_of(name, &key);
    cJSON *a = uf_cache_get_action(c, &key, &err);
    cJSON_Delete(a);
    return a != NULL;
}

static void gc_should_remove_old_unreachable_entries_and_keep_the_newest_runs(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    const double day = 86400;
    uf_hash oA, oB, oC, oShared, oOrphanOld, oOrphanNew, oT;
    put_aged_object(c, "only A", 40 * day, &oA);
    put_aged_object(c, "only B", 40 * day, &oB);
    put_aged_object(c, "only C", 40 * day, &oC);
    put_aged_object(c, "A and B", 40 * day, &oShared);
    put_aged_object(c, "orphan, old", 2 * 3600, &oOrphanOld);
    put_aged_object(c, "orphan, new", 60, &oOrphanNew);
    put_aged_object(c, "only T", 40 * day, &oT);
    uf_hash ab[2] = {oA, oShared}, bb[2] = {oB, oShared};
    put_aged_action(c, "A", ab, 2, 40 * day);    /* unused for 40 days */
    put_aged_action(c, "B", bb, 2, 2 * day);     /* used 2 days ago */
    put_aged_action(c, "C", &oC, 1, 90 * day);   /* old, but the newest run of 'wf' used it */
    put_aged_action(c, "T", &oT, 1, 40 * day);   /* old, touched now */
    uf_error err = {0};
    uf_hash keyC, keyT, keyD;
    key_of("C", &keyC);
    key_of("T", &keyT);
    CHECK_OK(uf_cache_record_run(c, "wf", &keyC, 1, &err), &err);
    CHECK_OK(uf_cache_touch_action(c, &keyT, &err), &err);
    key_of("D", &keyD);
    CHECK_INT(uf_cache_touch_action(c, &keyD, &err), UF_EIO);
    uf_error_clear(&err);
    /* a corrupt action, recently written: absent, so removed */
    char path[4300], hex[65];
    uf_hash_hex(&keyD, hex);
    snprintf(path, sizeof path, "%s/actions/%s.json", uf_cache_dir(c), hex);
    CHECK_OK(uf_fs_write_atomic(path, NULL, "{\"trunc", 7, 0644, 0, &err), &err);

    uf_gc_stats st;
    CHECK_OK(uf_cache_gc(c, 30, &st, &err), &err);
    CHECK(!has_action(c, "A"));
    CHECK(has_action(c, "B") && has_action(c, "C") && has_action(c, "T"));
    CHECK(access(path, F_OK) != 0);
    CHECK(!uf_cache_has_object(c, &oA));
    CHECK(!uf_cache_has_object(c, &oOrphanOld));
    CHECK(uf_cache_has_object(c, &oB) && uf_cache_has_object(c, &oShared));
    CHECK(uf_cache_has_object(c, &oC) && uf_cache_has_object(c, &oT));
    CHECK(uf_cache_has_object(c, &oOrphanNew));
    CHECK_INT(st.actions_removed, 2);
    CHECK_INT(st.actions_kept, 3);
    CHECK_INT(st.objects_removed, 2);
    CHECK_INT(st.objects_kept, 5);
    CHECK(st.bytes_freed >= strlen("only A") + strlen("orphan, old"));

    /* the next run of 'wf' no longer uses C: C goes at the next gc, with its object */
    CHECK_OK(uf_cache_record_run(c, "wf", &keyT, 1, &err), &err);
    CHECK_OK(uf_cache_gc(c, 30, &st, &err), &err);
    CHECK(!has_action(c, "C") && !uf_cache_has_object(c, &oC));
    CHECK(has_action(c, "T"));
    /* keep_days 0: everything not in a newest run goes */
    CHECK_OK(uf_cache_gc(c, 0, &st, &err), &err);
    CHECK(!has_action(c, "B") && has_action(c, "T"));
    int no, na;
    check_integrity(c, &no, &na);
    CHECK_INT(na, 1);
    cleanup(c, dir);
}

static void gc_should_refuse_while_another_handle_is_open(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash o;
    put_aged_object(c, "orphan", 2 * 3600, &o);
    uf_error err = {0};
    uf_cache *other = uf_cache_open(uf_cache_dir(c), &err);
    uf_gc_stats st;
    CHECK_INT(uf_cache_gc(c, 30, &st, &err), UF_EIO);
    CHECK(strstr(err.msg, "in use") != NULL);
    CHECK(uf_cache_has_object(c, &o));
    uf_cache_close(other);
    /* our shared lock survived the failed attempt: a third party cannot lock exclusively */
    char lock[4300];
    snprintf(lock, sizeof lock, "%s/locks/cache.lock", uf_cache_dir(c));
    int fd = open(lock, O_RDWR);
    CHECK(fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) != 0);
    close(fd);
    uf_error_clear(&err);
    CHECK_OK(uf_cache_gc(c, 30, &st, &err), &err);
    CHECK(!uf_cache_has_object(c, &o));
    cleanup(c, dir);
}

static void gc_should_stop_on_an_unreadable_run_record(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash o;
    put_aged_object(c, "orphan", 2 * 3600, &o);
    char path[4300];
    uf_error err = {0};
    snprintf(path, sizeof path, "%s/state/runs", uf_cache_dir(c));
    CHECK_OK(uf_fs_mkdir_p(path, 0777, &err), &err);
    snprintf(path, sizeof path, "%s/state/runs/broken.json", uf_cache_dir(c));
    CHECK_OK(uf_fs_write_atomic(path, NULL, "{\"keys\":[", 9, 0644, 0, &err), &err);
    uf_gc_stats st;
    CHECK(uf_cache_gc(c, 30, &st, &err) != 0);
    CHECK(strstr(err.msg, "broken.json") != NULL);
    CHECK(uf_cache_has_object(c, &o));
    cleanup(c, dir);
}

static void gc_should_remove_unheld_lock_files_only(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    uf_hash held, free_key;
    key_of("held", &held);
    key_of("free", &free_key);
    uf_error err = {0};
    int fd_held = -1, fd_free = -1;
    CHECK_INT(uf_cache_trylock(c, &held, &fd_held, &err), 1);
    CHECK_INT(uf_cache_trylock(c, &free_key, &fd_free, &err), 1);
    uf_cache_unlock(c, fd_free);
    char locks[4300];
    snprintf(locks, sizeof locks, "%s/locks", uf_cache_dir(c));
    int before = count_entries(locks);
    uf_gc_stats st;
    CHECK_OK(uf_cache_gc(c, 30, &st, &err), &err);
    CHECK_INT(count_entries(locks), before - 1);
    /* the held lock still excludes, and the removed one works again */
    uf_cache *c2 = uf_cache_open(uf_cache_dir(c), &err);
    int fd = -1;
    CHECK_INT(uf_cache_trylock(c2, &held, &fd, &err), 0);
    CHECK_INT(uf_cache_trylock(c2, &free_key, &fd, &err), 1);
    uf_cache_unlock(c2, fd);
    uf_cache_close(c2);
    uf_cache_unlock(c, fd_held);
    cleanup(c, dir);
}

static void gc_should_drop_memo_entries_unused_for_keep_days(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char a[4300], b[4300], cpath[4200], memo[4300];
    snprintf(a, sizeof a, "%s/a.txt", dir);
    snprintf(b, sizeof b, "%s/b.txt", dir);
    snprintf(cpath, sizeof cpath, "%s", uf_cache_dir(c));
    snprintf(memo, sizeof memo, "%s/memo", cpath);
    write_text(a, "aaa", 600);
    write_text(b, "bbb", 600);
    uf_error err = {0};
    uf_hash h;
    CHECK_OK(uf_cache_hash_input_file(c, a, &h, &err), &err);
    CHECK_OK(uf_cache_hash_input_file(c, b, &h, &err), &err);
    CHECK_OK(uf_cache_flush_memo(c, &err), &err);
    uf_cache_close(c);
    /* age a's entry: its "last used" field (5th) set 40 days back */
    struct stat st;
    CHECK(stat(a, &st) == 0);
    size_t n = 0;
    char *text = uf_fs_read_all(memo, &n, NULL, &err), out[4096] = "", line_start[64];
    snprintf(line_start, sizeof line_start, "%llu %llu ", (unsigned long long)st.st_dev, (unsigned long long)st.st_ino);
    int aged = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char buf[400];
        unsigned long long f1, f2, f3;
        long long f4, f5;
        char hex[65];
        if (strncmp(line, line_start, strlen(line_start)) == 0 &&
            sscanf(line, "%llu %llu %llu %lld %lld %64s", &f1, &f2, &f3, &f4, &f5, hex) == 6) {
            snprintf(buf, sizeof buf, "%llu %llu %llu %lld %lld %s", f1, f2, f3, f4, f5 - 40 * 86400LL, hex);
            line = buf;
            aged = 1;
        }
        strncat(out, line, sizeof out - strlen(out) - 2);
        strcat(out, "\n");
    }
    free(text);
    CHECK(aged);
    CHECK_OK(uf_fs_write_atomic(memo, NULL, out, strlen(out), 0644, 0, &err), &err);
    c = uf_cache_open(cpath, &err);
    uf_gc_stats gs;
    CHECK_OK(uf_cache_gc(c, 30, &gs, &err), &err);
    uf_cache_close(c);
    c = uf_cache_open(cpath, &err);
    CHECK_OK(uf_cache_hash_input_file(c, b, &h, &err), &err);
    CHECK_INT(uf_cache_files_hashed(c), 0); /* b's entry kept */
    CHECK_OK(uf_cache_hash_input_file(c, a, &h, &err), &err);
    CHECK_INT(uf_cache_files_hashed(c), 1); /* a's entry dropped: hashed again */
    cleanup(c, dir);
}

/* --------------------------------------------------- plan states, YAML memos ---- */

static int exists(const char *dir, const char *rel) {
    char p[4400];
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    return access(p, F_OK) == 0;
}

/* Seconds back to a moment of yesterday (UTC), however late today it is. */
static double age_of_yesterday(void) { return (double)(time(NULL) % 86400) + 60.0; }

static void gc_should_remove_plan_states_and_yaml_memos_whose_last_day_of_use_is_past_keep_days(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    const char *cd = uf_cache_dir(c);
    char p[4400];
    snprintf(p, sizeof p, "%s/state/plan", cd);
    CHECK_INT(mkdir(p, 0777), 0);
    snprintf(p, sizeof p, "%s/state/yaml", cd);
    CHECK_INT(mkdir(p, 0777), 0);
    snprintf(p, sizeof p, "%s/state/runs", cd);
    CHECK_INT(mkdir(p, 0777), 0);
    static const struct { const char *rel; double age_days; int kept_3, kept_0; } kFiles[] = {
        {"state/plan/gone-1a2b.tsv", 10, 0, 0},        /* a workflow not run for 10 days */
        {"state/plan/old-3c4d.json", 10, 0, 0},        /* the JSON state of earlier versions */
        {"state/plan/week-5e6f.tsv", 2.5, 1, 0},       /* used 2.5 days ago: within 3 days */
        {"state/plan/today-7a8b.tsv", 0, 1, 1},        /* used today: its day is not over */
        {"state/plan/notes.txt", 10, 1, 1},            /* not ours: left alone */
        {"state/yaml/0123456789abcdef0123456789abcdef.ydoc", 10, 0, 0},
        {"state/yaml/fedcba9876543210fedcba9876543210.ydoc", 0, 1, 1},
        {"state/runs/gone-1a2b.json", 10, 1, 1},       /* the newest run stays (a gc root) */
    };
    enum { NF = sizeof kFiles / sizeof kFiles[0] };
    for (size_t i = 0; i < NF; i++) {
        snprintf(p, sizeof p, "%s/%s", cd, kFiles[i].rel);
        write_text(p, i + 1 == NF ? "{\"keys\": [], \"time\": 0, \"workflow\": \"gone-1a2b\"}\n" : "x\n",
                   kFiles[i].age_days * 86400.0);
    }
    /* writers' leftovers: an old one goes, a fresh one (a write under way) stays */
    snprintf(p, sizeof p, "%s/state/yaml/.uf-old.tmp", cd);
    write_text(p, "partial", 7200);
    snprintf(p, sizeof p, "%s/state/plan/.uf-new.tmp", cd);
    write_text(p, "partial", 60);
    uf_gc_stats st;
    uf_error err = {0};
    CHECK_OK(uf_cache_gc(c, 3, &st, &err), &err);
    for (size_t i = 0; i < NF; i++) {
        int kept = exists(cd, kFiles[i].rel);
        if (kept != kFiles[i].kept_3) fprintf(stderr, "  keep-days 3: %s %s\n", kFiles[i].rel, kept ? "kept" : "removed");
        CHECK_INT(kept, kFiles[i].kept_3);
    }
    CHECK(!exists(cd, "state/yaml/.uf-old.tmp") && exists(cd, "state/plan/.uf-new.tmp"));
    CHECK_INT(st.state_removed, 4);
    /* keep-days 0 keeps what was used today only; yesterday's last minute is gone */
    snprintf(p, sizeof p, "%s/state/plan/yesterday-9c0d.tsv", cd);
    write_text(p, "x\n", age_of_yesterday());
    CHECK_OK(uf_cache_gc(c, 0, &st, &err), &err);
    for (size_t i = 0; i < NF; i++) CHECK_INT(exists(cd, kFiles[i].rel), kFiles[i].kept_0);
    CHECK(!exists(cd, "state/plan/yesterday-9c0d.tsv"));
    CHECK_INT(st.state_removed, 2);
    cleanup(c, dir);
}

static void a_yaml_memo_hit_should_mark_the_memo_used_today_so_gc_keeps_it(void) {
    char *dir;
    uf_cache *c = open_fresh(&dir);
    char folder[4300];
    snprintf(folder, sizeof folder, "%s/state/yaml", uf_cache_dir(c));
    static const char kYaml[] = "name: used\nstages: {a: {run: t, params: {x: 1}}}\n";
    uf_arena *a = uf_arena_new();
    uf_error err = {0};
    uf_ynode *root = uf_ydoc_parse(kYaml, strlen(kYaml), "wf.yaml", NULL, a, &err);
    CHECK(root != NULL);
    uf_hash h;
    uf_hash_bytes(kYaml, strlen(kYaml), &h);
    CHECK_INT(uf_ymemo_put(folder, "/abs/used.yaml", h.b, root), 0);
    CHECK_INT(uf_ymemo_put(folder, "/abs/unused.yaml", h.b, root), 0);
    CHECK_INT(count_entries(folder), 2);
    /* both last used 5 days ago; then the used one is read once */
    DIR *d = opendir(folder);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char p[4600];
        snprintf(p, sizeof p, "%s/%s", folder, e->d_name);
        set_mtime(p, 5 * 86400.0);
    }
    if (d) closedir(d);
    CHECK(uf_ymemo_get(folder, "/abs/used.yaml", h.b, "wf.yaml", a) != NULL);
    uf_gc_stats st;
    CHECK_OK(uf_cache_gc(c, 1, &st, &err), &err);
    CHECK_INT(st.state_removed, 1);
    CHECK_INT(count_entries(folder), 1);
    CHECK(uf_ymemo_get(folder, "/abs/used.yaml", h.b, "wf.yaml", a) != NULL);
    CHECK(uf_ymemo_get(folder, "/abs/unused.yaml", h.b, "wf.yaml", a) == NULL);
    uf_arena_free(a);
    cleanup(c, dir);
}

int main(void) {
    UF_RUN(an_unchanged_input_should_not_be_hashed_again_in_the_next_run);
    UF_RUN(the_memo_file_should_answer_for_an_identical_stat);
    UF_RUN(a_racily_recent_file_should_be_hashed_but_not_memoised);
    UF_RUN(two_runs_flushing_the_memo_should_keep_both_entries);
    UF_RUN(gc_should_remove_old_unreachable_entries_and_keep_the_newest_runs);
    UF_RUN(gc_should_refuse_while_another_handle_is_open);
    UF_RUN(gc_should_stop_on_an_unreadable_run_record);
    UF_RUN(gc_should_remove_unheld_lock_files_only);
    UF_RUN(gc_should_drop_memo_entries_unused_for_keep_days);
    UF_RUN(gc_should_remove_plan_states_and_yaml_memos_whose_last_day_of_use_is_past_keep_days);
    UF_RUN(a_yaml_memo_hit_should_mark_the_memo_used_today_so_gc_keeps_it);
    return uf_test_done();
}
