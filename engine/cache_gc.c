/* engine/cache_gc.c: use marks, run records and garbage collection of the cache.
 *
 * "Last used" of an action is its file's mtime: written when the action is put, refreshed
 * by uf_cache_touch_action on every cache hit.  Objects have no use mark of their own: an
 * object lives while a kept action names it, where "names" means that its hash appears as a
 * 64-hex-digit string anywhere in the action's JSON (outputs, and inputs too, which only
 * keeps more).  So gc is a mark and sweep:
 *   1. roots: the keys in every state/runs/<wf_id>.json (the newest run of each workflow);
 *   2. actions: keep roots and those used within keep_days, remove the rest; collect the
 *      object hashes the kept ones name;
 *   3. objects: remove those not collected, unless younger than an hour (a put whose
 *      action is not written yet);
 *   4. tmp/ entries older than an hour, lock files nobody holds, memo entries unused for
 *      keep_days;
 *   5. the per-workflow speed-ups under state/: plan states (state/plan/<wf_id>.tsv, and
 *      the .json of earlier versions) and parsed-YAML memos (state/yaml/<path hash>.ydoc)
 *      whose last day of use ended more than keep_days ago, and their writers' leftover
 *      ".uf-*" temporaries older than an hour.  Both are rewritten or touched on the first
 *      run of each day that uses them (planstate.h's D line, yaml_memo.h), so the day of a
 *      file's mtime is its last day of use; a workflow file that was deleted or renamed, or
 *      a workflow id no longer run, leaves files nobody touches, and they go once that day
 *      is past keep_days.  Only speed is lost with them: the run records stay (step 1).
 * gc holds locks/cache.lock exclusively, which every open handle holds shared, so it never
 * runs while a run is using the cache.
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

#include "engine/cache_internal.h"
#include "engine/fs.h"

static const double kGraceS = 3600.0; /* tmp files and unnamed objects younger than this stay */

/* --------------------------------------------------------- touch, record ---- */

int uf_cache_touch_action(uf_cache *c, const uf_hash *key, uf_error *err) {
    char path[UF_CACHE_PATH];
    uf_cache_action_path_(c, key, path, sizeof path);
    if (utimensat(AT_FDCWD, path, NULL, 0) != 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot mark action '%s' as used: %s", path,
                      strerror(errno));
    return 0;
}

/* A workflow id becomes a file name: no '/', no leading '.', no control bytes, not empty. */
static int check_wf_id(const char *id, uf_error *err) {
    size_t n = id ? strlen(id) : 0;
    int ok = n > 0 && n <= 200 && id[0] != '.';
    for (size_t i = 0; ok && i < n; i++) ok = id[i] != '/' && (unsigned char)id[i] >= 0x20;
    return ok ? 0 : UF_ERR(err, UF_EINVAL, NULL, "invalid workflow id '%s' for a run record", id ? id : "");
}

int uf_cache_record_run(uf_cache *c, const char *wf_id, const uf_hash *keys, size_t n, uf_error *err) {
    int rc = check_wf_id(wf_id, err);
    if (rc) return rc;
    cJSON *rec = cJSON_CreateObject(), *arr = cJSON_CreateArray();
    if (!rec || !arr) { cJSON_Delete(rec); cJSON_Delete(arr); goto oom_nofree; }
    cJSON_AddItemToObject(rec, "keys", arr); /* rec owns arr from here */
    for (size_t i = 0; i < n; i++) {
        char hex[65];
        uf_hash_hex(&keys[i], hex);
        cJSON *s = cJSON_CreateString(hex);
        if (!s) goto oom;
        cJSON_AddItemToArray(arr, s);
    }
    if (!cJSON_AddNumberToObject(rec, "time", (double)time(NULL)) ||
        !cJSON_AddStringToObject(rec, "workflow", wf_id))
        goto oom;
    char name[256];
    snprintf(name, sizeof name, "runs/%s.json", wf_id);
    rc = uf_cache_write_state(c, name, rec, err);
    cJSON_Delete(rec);
    return rc;
oom:
    cJSON_Delete(rec);
oom_nofree:
    return UF_ERR(err, UF_ENOMEM, NULL, "out of memory recording a run of '%s'", wf_id);
}

/* ------------------------------------------------------------ hash sets ---- */

typedef struct hset {
    uf_hash *h;
    size_t n, cap;
    int oom;
} hset;

static void hset_add(hset *s, const uf_hash *h) {
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 256;
        uf_hash *nh = realloc(s->h, cap * sizeof *nh);
        if (!nh) { s->oom = 1; return; }
        s->h = nh;
        s->cap = cap;
    }
    s->h[s->n++] = *h;
}

static int hash_cmp(const void *a, const void *b) { return memcmp(a, b, sizeof(uf_hash)); }

static void hset_sort(hset *s) {
    if (s->n) qsort(s->h, s->n, sizeof *s->h, hash_cmp);
}

static int hset_has(const hset *s, const uf_hash *h) {
    return s->n && bsearch(h, s->h, s->n, sizeof *s->h, hash_cmp) != NULL;
}

/* Adds every 64-hex string value found in v (recursively) to s. */
static void collect_hashes(const cJSON *v, hset *s) {
    uf_hash h;
    if (cJSON_IsString(v) && v->valuestring && uf_hash_from_hex(v->valuestring, &h) == 0) hset_add(s, &h);
    for (const cJSON *c = v->child; c; c = c->next) collect_hashes(c, s);
}

/* ---------------------------------------------------------------- sweep ---- */

typedef struct gc_ctx {
    uf_cache *c;
    double now, cutoff;
    hset roots, named;
    uf_gc_stats *st;
    uf_error *err;
} gc_ctx;

static double mtime_s(const struct stat *st) { return (double)st->st_mtim.tv_sec + st->st_mtim.tv_nsec * 1e-9; }

static int fail_errno(uf_error *err, const char *what, const char *path) {
    return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot %s '%s': %s", what, path, strerror(errno));
}

/* Step 1: the keys of every run record. */
static int load_roots(gc_ctx *g) {
    char dir[UF_CACHE_PATH];
    snprintf(dir, sizeof dir, "%s/state/runs", g->c->dir);
    DIR *d = opendir(dir);
    if (!d) return errno == ENOENT ? 0 : fail_errno(g->err, "read folder", dir);
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (e->d_name[0] == '.' || n < 6 || strcmp(e->d_name + n - 5, ".json")) continue;
        char name[300];
        snprintf(name, sizeof name, "runs/%s", e->d_name);
        cJSON *rec = uf_cache_read_state(g->c, name, g->err);
        const cJSON *keys = cJSON_GetObjectItemCaseSensitive(rec, "keys");
        if (!cJSON_IsArray(keys)) {
            /* cannot tell what this run needs: refuse rather than guess */
            if (!g->err || !g->err->code)
                rc = UF_ERR(g->err, UF_EIO, NULL, "run record '%s/%s' is unreadable; gc stopped without "
                            "removing anything", dir, e->d_name);
            else rc = g->err->code;
            uf_error_hint(g->err, "remove the file if that workflow's newest run need not be kept");
        }
        for (const cJSON *k = keys ? keys->child : NULL; !rc && k; k = k->next) {
            uf_hash h;
            if (cJSON_IsString(k) && uf_hash_from_hex(k->valuestring, &h) == 0) hset_add(&g->roots, &h);
        }
        cJSON_Delete(rec);
    }
    closedir(d);
    hset_sort(&g->roots);
    return rc;
}

/* Step 2: actions. */
static int sweep_actions(gc_ctx *g) {
    char dir[UF_CACHE_PATH], path[UF_CACHE_PATH + 300];
    snprintf(dir, sizeof dir, "%s/actions", g->c->dir);
    DIR *d = opendir(dir);
    if (!d) return fail_errno(g->err, "read folder", dir);
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)) != NULL) {
        char hex[65];
        uf_hash key;
        if (strlen(e->d_name) != 69 || strcmp(e->d_name + 64, ".json")) continue;
        memcpy(hex, e->d_name, 64);
        hex[64] = '\0';
        if (uf_hash_from_hex(hex, &key) != 0) continue;
        struct stat st;
        if (fstatat(dirfd(d), e->d_name, &st, 0) != 0) continue;
        int keep = hset_has(&g->roots, &key) || mtime_s(&st) >= g->cutoff;
        cJSON *a = keep ? uf_cache_get_action(g->c, &key, g->err) : NULL;
        if (keep && !a && g->err && g->err->code) { rc = g->err->code; break; }
        if (a) {
            collect_hashes(a, &g->named);
            cJSON_Delete(a);
            g->st->actions_kept++;
            continue;
        }
        /* unused for too long, or corrupt (which reads as absent anyway) */
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (unlink(path) != 0 && errno != ENOENT) { rc = fail_errno(g->err, "remove", path); break; }
        g->st->actions_removed++;
        g->st->bytes_freed += (unsigned long long)st.st_size;
    }
    closedir(d);
    hset_sort(&g->named);
    if (!rc && (g->named.oom || g->roots.oom)) rc = UF_ERR(g->err, UF_ENOMEM, NULL, "out of memory in gc");
    return rc;
}

/* Step 3: objects, one 2-hex-digit folder at a time. */
static int sweep_objects(gc_ctx *g) {
    char top[UF_CACHE_PATH], sub[UF_CACHE_PATH + 4];
    snprintf(top, sizeof top, "%s/objects/sha256", g->c->dir);
    DIR *d = opendir(top);
    if (!d) return fail_errno(g->err, "read folder", top);
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)) != NULL) {
        if (strlen(e->d_name) != 2 || e->d_name[0] == '.') continue;
        snprintf(sub, sizeof sub, "%s/%.2s", top, e->d_name);
        DIR *s = opendir(sub);
        if (!s) continue;
        struct dirent *o;
        while (!rc && (o = readdir(s)) != NULL) {
            char hex[65];
            uf_hash h;
            if (strlen(o->d_name) != 62) continue;
            memcpy(hex, e->d_name, 2);
            memcpy(hex + 2, o->d_name, 63);
            if (uf_hash_from_hex(hex, &h) != 0) continue;
            struct stat st;
            if (fstatat(dirfd(s), o->d_name, &st, 0) != 0) continue;
            if (hset_has(&g->named, &h) || mtime_s(&st) >= g->now - kGraceS) {
                g->st->objects_kept++;
                continue;
            }
            if (unlinkat(dirfd(s), o->d_name, 0) != 0 && errno != ENOENT) {
                rc = fail_errno(g->err, "remove object in", sub);
                break;
            }
            g->st->objects_removed++;
            g->st->bytes_freed += (unsigned long long)st.st_size;
        }
        closedir(s);
    }
    closedir(d);
    return rc;
}

/* Step 4: stale temporaries and unheld lock files. */
static int sweep_tmp_and_locks(gc_ctx *g) {
    char dir[UF_CACHE_PATH], path[UF_CACHE_PATH + 300];
    int rc = uf_cache_sweep_dead_tmp_(g->c, g->err); /* what closed or killed handles left */
    if (rc < 0) return rc;
    rc = 0;
    snprintf(dir, sizeof dir, "%s/tmp", g->c->dir);
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && !rc && (e = readdir(d)) != NULL) {
        struct stat st;
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || mtime_s(&st) >= g->now - kGraceS) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        rc = uf_fs_remove_tree(path, g->err);
    }
    if (d) closedir(d);
    snprintf(dir, sizeof dir, "%s/locks", g->c->dir);
    d = opendir(dir);
    while (d && !rc && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n < 6 || strcmp(e->d_name + n - 5, ".lock") || !strcmp(e->d_name, "cache.lock")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        int fd = open(path, O_RDWR | O_CLOEXEC);
        if (fd < 0) continue;
        /* held by nobody: remove it while holding it, so a waiter that then gets it sees
         * the inode changed and retries on a fresh file (uf_cache_flock_path_) */
        if (flock(fd, LOCK_EX | LOCK_NB) == 0) unlink(path);
        close(fd);
    }
    if (d) closedir(d);
    return rc;
}

/* Step 5: in state/<sub>, files named *<ext1> or *<ext2> whose mtime's day ended before
 * the cutoff, and ".uf-" temporaries past the grace period. */
static int sweep_state_dir(gc_ctx *g, const char *sub, const char *ext1, const char *ext2) {
    char dir[UF_CACHE_PATH], path[UF_CACHE_PATH + 300];
    snprintf(dir, sizeof dir, "%s/state/%s", g->c->dir, sub);
    DIR *d = opendir(dir);
    if (!d) return errno == ENOENT ? 0 : fail_errno(g->err, "read folder", dir);
    struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name), n1 = strlen(ext1), n2 = ext2 ? strlen(ext2) : 0;
        int tmp = strncmp(e->d_name, ".uf-", 4) == 0;
        int ours = e->d_name[0] != '.' && ((n > n1 && !strcmp(e->d_name + n - n1, ext1)) ||
                                           (ext2 && n > n2 && !strcmp(e->d_name + n - n2, ext2)));
        struct stat st;
        if ((!tmp && !ours) || fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        double used_until = tmp ? mtime_s(&st) + kGraceS : ((double)(st.st_mtim.tv_sec / 86400) + 1.0) * 86400.0;
        if (used_until >= (tmp ? g->now : g->cutoff)) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (unlink(path) != 0 && errno != ENOENT) { rc = fail_errno(g->err, "remove", path); break; }
        g->st->state_removed++;
        g->st->bytes_freed += (unsigned long long)st.st_size;
    }
    closedir(d);
    return rc;
}

int uf_cache_gc(uf_cache *c, double keep_days, uf_gc_stats *stats, uf_error *err) {
    uf_gc_stats local_stats;
    if (!stats) stats = &local_stats;
    memset(stats, 0, sizeof *stats);
    if (!(keep_days >= 0)) return UF_ERR(err, UF_EINVAL, NULL, "keep_days must be >= 0, not %g", keep_days);
    if (flock(c->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        /* a failed conversion may have dropped our shared lock: take it back */
        while (flock(c->lock_fd, LOCK_SH) != 0 && errno == EINTR) {}
        if (e == EWOULDBLOCK) {
            UF_ERR(err, UF_EIO, NULL, "cache '%s' is in use by another unwrapflow process", c->dir);
            uf_error_hint(err, "run gc again when it has finished");
            return UF_EIO;
        }
        errno = e;
        return fail_errno(err, "lock", c->dir);
    }
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    gc_ctx g = {.c = c, .st = stats, .err = err};
    g.now = (double)now.tv_sec + now.tv_nsec * 1e-9;
    g.cutoff = g.now - keep_days * 86400.0;
    int rc = load_roots(&g);
    if (!rc) rc = sweep_actions(&g);
    if (!rc) rc = sweep_objects(&g);
    if (!rc) rc = sweep_tmp_and_locks(&g);
    if (!rc) rc = sweep_state_dir(&g, "plan", ".tsv", ".json");
    if (!rc) rc = sweep_state_dir(&g, "yaml", ".ydoc", NULL);
    if (!rc && !(rc = uf_memo_load_(c, err))) {
        uf_memo_prune_(c, (int64_t)g.cutoff);
        rc = uf_memo_write_(c, 0, err);
    }
    free(g.roots.h);
    free(g.named.h);
    while (flock(c->lock_fd, LOCK_SH) != 0 && errno == EINTR) {}
    return rc;
}
