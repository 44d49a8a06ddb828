/* engine/cache_fsck.c: uf_cache_fsck — the whole cache checked against what it promises.
 *
 * Objects must hash to their names; actions must parse and name objects that are there and
 * intact; each plan state's lines must read back (a line that fails its check was edited or
 * torn) and agree with the action of their key.  With repair, what is corrupt is removed:
 * a corrupt object, an action that is unreadable or names a missing or corrupt object, a plan
 * state with a bad line (it only saves work).  Then the next run recomputes what it needs,
 * the engine's ordinary way of filling a gap.  Repair holds the cache exclusively, as gc
 * does; a check alone shares it with running runs (which only ever add whole files). */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/cache_internal.h"
#include "engine/fs.h"
#include "engine/planstate.h"
#include "engine/strmap.h"

typedef struct fsck {
    uf_cache *c;
    int repair;
    uf_fsck_report_fn report;
    void *ctx;
    uf_fsck_stats *st;
    uf_strmap bad;    /* hex of objects found corrupt (keys in `names`) */
    char **names;
    size_t n_names, cap_names;
} fsck;

/* Reports one problem; with repair, removes `path` first (repaired when that worked). */
static void problem(fsck *f, const char *path, const char *fmt, const char *what) {
    char msg[600];
    snprintf(msg, sizeof msg, fmt, what);
    int fixed = f->repair && path && unlink(path) == 0;
    f->st->problems++;
    f->st->repaired += (size_t)fixed;
    if (f->report) f->report(f->ctx, msg, fixed);
}

static int remember_bad(fsck *f, const char *hex) {
    if (f->n_names == f->cap_names) {
        size_t c = f->cap_names ? 2 * f->cap_names : 16;
        char **n = realloc(f->names, c * sizeof *n);
        if (!n) return -1;
        f->names = n, f->cap_names = c;
    }
    char *copy = strdup(hex);
    if (!copy || uf_strmap_put(&f->bad, copy, 0, NULL) < 0) { free(copy); return -1; }
    f->names[f->n_names++] = copy;
    return 0;
}

static int is_hex(const char *s, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return 0;
    return s[n] == '\0' || s[n] == '.';
}

/* objects/sha256/<2 hex>/<62 hex> */
static int check_objects(fsck *f) {
    char top[UF_CACHE_PATH], sub[UF_CACHE_PATH + 264], path[UF_CACHE_PATH + 528], hex[65], rel[100];
    snprintf(top, sizeof top, "%s/objects/sha256", f->c->dir);
    DIR *d = opendir(top);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (strlen(e->d_name) != 2 || !is_hex(e->d_name, 2)) continue;
        snprintf(sub, sizeof sub, "%s/%.2s", top, e->d_name);
        DIR *s = opendir(sub);
        struct dirent *o;
        while (s && (o = readdir(s)) != NULL) {
            if (o->d_name[0] == '.') continue;
            snprintf(path, sizeof path, "%s/%s", sub, o->d_name);
            snprintf(rel, sizeof rel, "objects/sha256/%.2s/%.70s", e->d_name, o->d_name);
            if (strlen(o->d_name) != 62 || !is_hex(o->d_name, 62)) {
                problem(f, NULL, "'%s' is not an object name (left alone)", rel);
                continue;
            }
            snprintf(hex, sizeof hex, "%.2s%.62s", e->d_name, o->d_name);
            uf_hash h;
            uf_error ve;
            uf_error_clear(&ve);
            f->st->objects++;
            if (uf_hash_from_hex(hex, &h) != 0 || uf_cache_verify_object(f->c, &h, &ve) == 0) continue;
            problem(f, path, "%s", ve.msg);
            if (remember_bad(f, hex) != 0) { closedir(s); closedir(d); return UF_ENOMEM; }
        }
        if (s) closedir(s);
    }
    if (d) closedir(d);
    return 0;
}

/* "missing" or "corrupt" for the object of hex, or NULL when it is there and intact. */
static const char *object_state(fsck *f, const char *hex) {
    uf_hash h;
    char path[UF_CACHE_PATH];
    if (uf_hash_from_hex(hex, &h) != 0) return "malformed";
    if (uf_strmap_get(&f->bad, hex, NULL)) return f->repair ? "removed corrupt" : "corrupt";
    uf_cache_object_path(f->c, &h, path, sizeof path);
    return access(path, F_OK) == 0 ? NULL : "missing";
}

static int check_actions(fsck *f) {
    char dir[UF_CACHE_PATH], path[UF_CACHE_PATH + 300], rel[100], msg[600];
    snprintf(dir, sizeof dir, "%s/actions", f->c->dir);
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n != 69 || strcmp(e->d_name + 64, ".json") != 0 || !is_hex(e->d_name, 64)) continue;
        f->st->actions++;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        snprintf(rel, sizeof rel, "actions/%.12s....json", e->d_name);
        size_t len = 0;
        uf_error re;
        uf_error_clear(&re);
        char *text = uf_fs_read_all(path, &len, NULL, &re);
        cJSON *a = text ? cJSON_ParseWithLength(text, len) : NULL;
        free(text);
        const cJSON *outs = cJSON_GetObjectItemCaseSensitive(a, "outputs");
        if (!cJSON_IsObject(a) || !cJSON_IsObject(outs)) {
            problem(f, path, "action '%s' is unreadable", rel);
        } else {
            for (const cJSON *o = outs->child; o; o = o->next) {
                const char *why = cJSON_IsString(o) ? object_state(f, o->valuestring) : "malformed";
                if (!why) continue;
                snprintf(msg, sizeof msg, "action '%s' names a %s object for output '%.80s'", rel, why, o->string);
                problem(f, path, "%s", msg);
                break;
            }
        }
        cJSON_Delete(a);
    }
    if (d) closedir(d);
    return 0;
}

/* Lines of a state file that say S or P: what a sound file would give. */
static size_t count_lines(const char *path) {
    size_t len = 0, n = 0;
    uf_error ignored;
    uf_error_clear(&ignored);
    char *text = uf_fs_read_all(path, &len, NULL, &ignored);
    for (size_t i = 0; text && i + 1 < len; i++)
        if (text[i] == '\n' && (text[i + 1] == 'S' || text[i + 1] == 'P') && i + 2 < len && text[i + 2] == '\t') n++;
    free(text);
    return n;
}

/* The first disagreement of plan state s with the store and actions, into why (or ""). */
static void state_disagrees(fsck *f, const uf_pstate *s, char *why, size_t n) {
    why[0] = '\0';
    for (size_t i = 0; i < uf_pstate_count(s) && !why[0]; i++) {
        const uf_pstate_entry *e = uf_pstate_at(s, i);
        uf_hash outs[64];
        size_t no = uf_pstate_output_hashes(e, outs, 64);
        for (size_t k = 0; k < no && !why[0]; k++) {
            char hex[65];
            uf_hash_hex(&outs[k], hex);
            const char *st = object_state(f, hex);
            if (st) snprintf(why, n, "stage '%.100s' names a %s object", e->id, st);
        }
        uf_error ignored;
        uf_error_clear(&ignored);
        cJSON *a = why[0] ? NULL : uf_cache_get_action(f->c, &e->key, &ignored);
        const cJSON *ao = cJSON_GetObjectItemCaseSensitive(a, "outputs");
        size_t na = 0;
        for (const cJSON *o = cJSON_IsObject(ao) ? ao->child : NULL; o; o = o->next, na++) {
            uf_hash h;
            int found = 0;
            for (size_t k = 0; k < no && cJSON_IsString(o) && uf_hash_from_hex(o->valuestring, &h) == 0; k++)
                found |= uf_hash_equal(&h, &outs[k]);
            if (!found) snprintf(why, n, "stage '%.100s' disagrees with the action of its key", e->id);
        }
        if (a && na != no && !why[0]) snprintf(why, n, "stage '%.100s' disagrees with the action of its key", e->id);
        cJSON_Delete(a);
    }
}

static int check_states(fsck *f, uf_error *err) {
    char dir[UF_CACHE_PATH], path[UF_CACHE_PATH + 300], name[300], why[300], msg[600];
    snprintf(dir, sizeof dir, "%s/state/plan", f->c->dir);
    DIR *d = opendir(dir);
    struct dirent *e;
    int rc = 0;
    while (!rc && d && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (e->d_name[0] == '.' || n < 5 || strcmp(e->d_name + n - 4, ".tsv") != 0 || n > 250) continue;
        f->st->states++;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        snprintf(name, sizeof name, "plan/%s", e->d_name);
        uf_pstate *s = uf_pstate_load(f->c->dir, name, err);
        if (!s) { rc = err->code; break; }
        size_t want = count_lines(path), got = uf_pstate_count(s) + uf_pstate_n_published(s);
        if (!uf_pstate_loaded(s) || got < want) snprintf(why, sizeof why, "%zu of its %zu lines are damaged", want - got, want);
        else state_disagrees(f, s, why, sizeof why);
        uf_pstate_free(s);
        if (!why[0]) continue;
        snprintf(msg, sizeof msg, "plan state 'state/%.200s': %s", name, why);
        problem(f, path, "%s", msg);
    }
    if (d) closedir(d);
    return rc;
}

int uf_cache_fsck(uf_cache *c, int repair, uf_fsck_report_fn report, void *ctx, uf_fsck_stats *stats, uf_error *err) {
    memset(stats, 0, sizeof *stats);
    if (repair && flock(c->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        while (flock(c->lock_fd, LOCK_SH) != 0 && errno == EINTR) {}
        UF_ERR(err, UF_EIO, NULL, "cache '%s' is in use by another unwrapflow process", c->dir);
        uf_error_hint(err, "run fsck --repair again when it has finished");
        return UF_EIO;
    }
    fsck f = {.c = c, .repair = repair, .report = report, .ctx = ctx, .st = stats};
    int rc = uf_strmap_init(&f.bad, 16) ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory") : 0;
    if (!rc && (rc = check_objects(&f)) == UF_ENOMEM) UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc) rc = check_actions(&f);
    if (!rc) rc = check_states(&f, err);
    uf_strmap_free(&f.bad);
    for (size_t i = 0; i < f.n_names; i++) free(f.names[i]);
    free(f.names);
    if (repair) while (flock(c->lock_fd, LOCK_SH) != 0 && errno == EINTR) {}
    return rc;
}
