/* engine/cache.c: the content-addressed object store, the action cache, locks and state.
 *
 * Every file enters the cache the same way: it is written under tmp/ (on the cache's file
 * system), fdatasync()ed, rename()d to its final name and the folder is fsync()ed, so any
 * name a reader can open holds complete content (see the design notes in cache.h).  Objects
 * are named by their SHA-256 and made read-only; an object that already exists is not
 * written again (its mtime is refreshed, which gc reads as "recently produced").  Locks are
 * flock(2) on files in locks/: the kernel drops them when a process dies, so a kill -9 never
 * leaves a stale lock behind.  The memo (file_hashes.c) and gc (cache_gc.c) live in their own
 * files.
 */
#include "engine/cache.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/cache_internal.h"
#include "engine/fs.h"

static const char *const kLayout[] = {"objects", "objects/sha256", "actions", "locks", "state", "tmp"};

/* ------------------------------------------------------------- helpers ---- */

int uf_cache_path_(const uf_cache *c, char *out, const char *rel, uf_error *err) {
    if (uf_fs_join_buf(out, UF_CACHE_PATH, c->dir, rel) != 0)
        return UF_ERR(err, UF_EINVAL, NULL, "path in cache '%s' is too long", c->dir);
    return 0;
}

void uf_cache_action_path_(const uf_cache *c, const uf_hash *key, char *out, size_t n) {
    char hex[65];
    uf_hash_hex(key, hex);
    snprintf(out, n, "%s/actions/%s.json", c->dir, hex);
}

static void lock_path(const uf_cache *c, const uf_hash *key, char *out, size_t n) {
    char hex[65];
    uf_hash_hex(key, hex);
    snprintf(out, n, "%s/locks/%s.lock", c->dir, hex);
}

static int io_fail(uf_error *err, const char *what, const char *path) {
    int e = errno;
    return UF_ERR(err, uf_fs_status_of_errno(e), NULL, "cannot %s '%s': %s", what, path, strerror(e));
}

/* uf_cache_flock_path_, with the file created (create = 1) or only opened if it exists. */
static int flock_path(const char *path, int how, int create, int *fd, uf_error *err) {
    for (;;) {
        int f = open(path, O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
        if (f < 0) return io_fail(err, "open lock", path);
        int r;
        while ((r = flock(f, how)) != 0 && errno == EINTR) {}
        if (r != 0) {
            int e = errno;
            close(f);
            if (e == EWOULDBLOCK) return 0;
            errno = e;
            return io_fail(err, "lock", path);
        }
        struct stat a, b;
        if (fstat(f, &a) == 0 && stat(path, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
            *fd = f;
            return 1;
        }
        close(f); /* gc removed the file between our open and flock: lock the new one */
    }
}

int uf_cache_flock_path_(const char *path, int how, int *fd, uf_error *err) { return flock_path(path, how, 1, fd, err); }

int uf_cache_share_lock(const char *dir) {
    char path[UF_CACHE_PATH];
    int fd = -1;
    uf_error ignored = {0};
    if (uf_fs_join_buf(path, sizeof path, dir, "locks/cache.lock") != 0) return -1;
    return flock_path(path, LOCK_SH | LOCK_NB, 0, &fd, &ignored) == 1 ? fd : -1;
}

/* ---------------------------------------------------------- open, close ---- */

/* 1 when dir has entries other than ".", ".." and other openers' ".uf-*" temporaries. */
static int dir_has_entries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    int found = 0;
    while (!found && (e = readdir(d)) != NULL)
        found = strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strncmp(e->d_name, ".uf-", 4);
    closedir(d);
    return found;
}

/* Reads the version file: its text (caller frees), or NULL with *enoent set when there is none. */
static char *read_version(const char *path, int *enoent, uf_error *err) {
    size_t n = 0;
    *enoent = 0;
    char *text = uf_fs_read_all(path, &n, enoent, err);
    while (text && n > 0 && (text[n - 1] == '\n' || text[n - 1] == '\r' || text[n - 1] == ' ')) text[--n] = '\0';
    return text;
}

/* Checks the version file, or writes it into an empty folder.  An opener creating the cache
 * renames the version file in before it makes any other entry, so entries without a version
 * file are either a foreign folder or another opener that created the cache between our
 * read and our look at the folder: the file is then read once more before calling the
 * folder foreign. */
static int check_version(uf_cache *c, uf_error *err) {
    char path[UF_CACHE_PATH];
    int rc, enoent = 0;
    if ((rc = uf_cache_path_(c, path, "version", err))) return rc;
    uf_error local = {0};
    char *text = read_version(path, &enoent, &local);
    if (!text && enoent && dir_has_entries(c->dir)) text = read_version(path, &enoent, &local);
    else if (!text && enoent) {
        static const char kText[] = UF_CACHE_VERSION "\n";
        return uf_fs_write_atomic(path, NULL, kText, sizeof kText - 1, 0644, c->flags, err);
    }
    if (!text && !enoent) return UF_ERR(err, local.code, NULL, "%s", local.msg);
    if (!text) {
        UF_ERR(err, UF_EINVAL, NULL, "folder '%s' is not an unwrapflow cache: it is not empty and has no "
               "'version' file", c->dir);
        uf_error_hint(err, "choose a new or empty folder with --cache DIR (or UNWRAPFLOW_CACHE)");
        return UF_EINVAL;
    }
    rc = 0;
    if (strcmp(text, UF_CACHE_VERSION) != 0) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "cache folder '%s' has layout '%.64s', but this unwrapflow reads '%s'",
                    c->dir, text, UF_CACHE_VERSION);
        uf_error_hint(err, "remove the folder (everything in it can be recomputed) or choose "
                           "another one with --cache DIR");
    }
    free(text);
    return rc;
}

int uf_cache_expect(const char *dir, uf_error *err) {
    struct stat sb;
    char path[UF_CACHE_PATH];
    if (!dir || !dir[0]) return UF_ERR(err, UF_EINVAL, NULL, "empty cache folder name");
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        UF_ERR(err, UF_EINVAL, NULL, "no cache at '%s': %s", dir, stat(dir, &sb) != 0 ? strerror(errno) : "not a folder");
        uf_error_hint(err, "give the cache with --cache DIR (a run's default is .unwrapflow next to its workflow, "
                           "or $UNWRAPFLOW_CACHE)");
        return UF_EINVAL;
    }
    snprintf(path, sizeof path, "%s/version", dir);
    int enoent = 0;
    uf_error local = {0};
    char *text = read_version(path, &enoent, &local);
    int ok = text && !strncmp(text, "unwrapflow cache ", 17);
    free(text);
    if (ok) return 0;
    UF_ERR(err, UF_EINVAL, NULL, "folder '%s' is not an unwrapflow cache: it has no 'version' file saying "
           "'" UF_CACHE_VERSION "'", dir);
    uf_error_hint(err, "give the cache with --cache DIR (a run's default is .unwrapflow next to its workflow, "
                       "or $UNWRAPFLOW_CACHE)");
    return UF_EINVAL;
}

uf_cache *uf_cache_open(const char *dir, uf_error *err) {
    if (!dir || !dir[0]) { UF_ERR(err, UF_EINVAL, NULL, "empty cache folder name"); return NULL; }
    uf_cache *c = calloc(1, sizeof *c);
    if (!c || !(c->dir = strdup(dir))) {
        free(c);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory opening cache '%s'", dir);
        return NULL;
    }
    c->lock_fd = c->objects_fd = c->tmp_lock = -1;
    c->flags = UF_FS_DURABLE;
    size_t n = strlen(c->dir);
    while (n > 1 && c->dir[n - 1] == '/') c->dir[--n] = '\0';
    char path[UF_CACHE_PATH];
    int rc = uf_fs_mkdir_p(c->dir, 0777, err);
    if (!rc) rc = check_version(c, err);
    for (size_t i = 0; !rc && i < sizeof kLayout / sizeof *kLayout; i++) {
        if ((rc = uf_cache_path_(c, path, kLayout[i], err))) break;
        if (mkdir(path, 0777) != 0 && errno != EEXIST) rc = io_fail(err, "create folder", path);
    }
    /* held shared for the handle's life: gc takes it exclusively, so it never runs under
     * a live run (whose actions and objects it could otherwise remove mid-use) */
    if (!rc && !(rc = uf_cache_path_(c, path, "locks/cache.lock", err))) {
        int r = uf_cache_flock_path_(path, LOCK_SH, &c->lock_fd, err);
        rc = r < 0 ? r : 0;
    }
    if (rc) { uf_cache_close(c); return NULL; }
    if (!uf_cache_path_(c, path, "objects/sha256", NULL)) /* optional: look-ups fall back to full paths */
        c->objects_fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    return c;
}

void uf_cache_close(uf_cache *c) {
    if (!c) return;
    uf_cache_tmp_close_(c); /* before the shared lock goes: gc may run once it has */
    if (c->lock_fd >= 0) close(c->lock_fd);
    if (c->objects_fd >= 0) close(c->objects_fd);
    free(c->memo);
    free(c->dir);
    free(c);
}

const char *uf_cache_dir(const uf_cache *c) { return c->dir; }

void uf_cache_set_durable(uf_cache *c, int on) { c->flags = on ? UF_FS_DURABLE : 0; }

/* -------------------------------------------------------------- objects ---- */

void uf_cache_object_path(const uf_cache *c, const uf_hash *h, char *out, size_t n) {
    char hex[65];
    uf_hash_hex(h, hex);
    snprintf(out, n, "%s/objects/sha256/%.2s/%s", c->dir, hex, hex + 2);
}

void uf_cache_set_known(uf_cache *c, uf_cache_known_fn fn, void *ctx) { c->known = fn, c->known_ctx = ctx; }

int uf_cache_has_object(const uf_cache *c, const uf_hash *h) {
    char path[UF_CACHE_PATH];
    if (c->known && c->known(c->known_ctx, h)) return 1;
    if (c->objects_fd >= 0) { /* "ab/cdef...": two path components instead of the full walk */
        char hex[66];
        uf_hash_hex(h, hex);
        memmove(hex + 3, hex + 2, 63); /* with its NUL */
        hex[2] = '/';
        return faccessat(c->objects_fd, hex, F_OK, 0) == 0;
    }
    uf_cache_object_path(c, h, path, sizeof path);
    return access(path, F_OK) == 0;
}

/* 1 when path lies under c's tmp/ folder (so a failed put may remove it). */
static int in_tmp(const uf_cache *c, const char *path) {
    size_t n = strlen(c->dir);
    return strncmp(path, c->dir, n) == 0 && strncmp(path + n, "/tmp/", 5) == 0;
}

int uf_cache_verify_object(uf_cache *c, const uf_hash *h, uf_error *err) {
    char path[UF_CACHE_PATH], hex[65], got_hex[65];
    uf_cache_object_path(c, h, path, sizeof path);
    uf_hash_hex(h, hex);
    uf_hash got;
    uf_error he;
    uf_error_clear(&he);
    if (uf_hash_file(path, &got, &he) != 0) {
        UF_ERR(err, UF_EIO, NULL, "cache object 'objects/sha256/%.2s/%.12s...' cannot be read: %s", hex, hex + 2, he.msg);
    } else if (!uf_hash_equal(&got, h)) {
        uf_hash_hex(&got, got_hex);
        UF_ERR(err, UF_EIO, NULL, "cache object 'objects/sha256/%.2s/%.12s...' is corrupt: its bytes hash to '%.12s...'",
               hex, hex + 2, got_hex);
    } else {
        return 0;
    }
    uf_error_hint(err, "'unwrapflow fsck --repair --cache %s' removes it; the next run computes it again", c->dir);
    return UF_EIO;
}

int uf_cache_put_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err) {
    char dst[UF_CACHE_PATH];
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return io_fail(err, "open", path);
    int rc = uf_hash_fd(fd, path, out, err);
    if (rc) goto fail;
    uf_cache_object_path(c, out, dst, sizeof dst);
    uf_error ve;
    uf_error_clear(&ve);
    if (access(dst, F_OK) == 0 && uf_cache_verify_object(c, out, &ve) == 0) {
        /* already stored and intact (a corrupt one is replaced below); refresh its mtime
         * for gc's grace */
        (void)utimensat(AT_FDCWD, dst, NULL, 0);
        close(fd);
        if (unlink(path) != 0 && errno != ENOENT) return io_fail(err, "remove", path);
        return 0;
    }
    if ((c->flags & UF_FS_DURABLE) && fdatasync(fd) != 0) { rc = io_fail(err, "sync", path); goto fail; }
    if (fchmod(fd, 0444) != 0) { rc = io_fail(err, "set the mode of", path); goto fail; }
    close(fd);
    fd = -1;
    int r = rename(path, dst);
    if (r != 0 && errno == ENOENT) { /* first object under this 2-hex-digit prefix */
        char *slash = strrchr(dst, '/');
        *slash = '\0';
        if (mkdir(dst, 0777) != 0 && errno != EEXIST) { rc = io_fail(err, "create folder", dst); goto fail; }
        *slash = '/';
        r = rename(path, dst);
    }
    if (r != 0 && errno == EXDEV) { /* handed a file from another file system: copy it in */
        rc = uf_fs_copy_file_atomic(path, dst, 0444, c->flags, err);
        if (rc) goto fail;
        if (unlink(path) != 0) return io_fail(err, "remove", path);
        return 0;
    }
    if (r != 0) { rc = io_fail(err, "move an object into", dst); goto fail; }
    if (c->flags & UF_FS_DURABLE) {
        *strrchr(dst, '/') = '\0';
        rc = uf_fs_fsync_dir(dst, err);
    }
    return rc;
fail:
    if (fd >= 0) close(fd);
    if (in_tmp(c, path)) unlink(path);
    if (rc == UF_ENOSPC) uf_error_hint(err, "the cache '%s' is unchanged; free some space and run again", c->dir);
    return rc;
}

/* -------------------------------------------------------------- actions ---- */

/* Parses a cache JSON file; NULL with no error when absent or corrupt. */
static cJSON *read_json(const char *path, uf_error *err) {
    uf_error local = {0};
    int enoent = 0;
    size_t n = 0;
    char *text = uf_fs_read_all(path, &n, &enoent, &local);
    if (!text) {
        if (!enoent) UF_ERR(err, local.code, NULL, "%s", local.msg);
        return NULL;
    }
    cJSON *v = cJSON_ParseWithLength(text, n);
    free(text);
    if (v && !cJSON_IsObject(v)) { cJSON_Delete(v); v = NULL; }
    return v;
}

/* Writes v as canonical JSON plus a newline to path, atomically through tmp/. */
static int write_json(uf_cache *c, const char *path, const cJSON *v, uf_error *err) {
    char tmpdir[UF_CACHE_PATH];
    int rc = uf_cache_tmp_dir_(c, tmpdir, err);
    if (rc) return rc;
    char *text = uf_json_canonical(v);
    if (!text) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path);
    size_t n = strlen(text);
    char *nl = realloc(text, n + 2);
    if (!nl) { free(text); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path); }
    nl[n] = '\n';
    nl[n + 1] = '\0';
    rc = uf_fs_write_atomic(path, tmpdir, nl, n + 1, 0644, c->flags, err);
    free(nl);
    if (rc == UF_ENOSPC && err) {
        err->hint[0] = '\0';
        uf_error_hint(err, "the cache '%s' is unchanged; free some space and run again", c->dir);
    }
    return rc;
}

cJSON *uf_cache_get_action(uf_cache *c, const uf_hash *key, uf_error *err) {
    char path[UF_CACHE_PATH];
    uf_cache_action_path_(c, key, path, sizeof path);
    return read_json(path, err);
}

int uf_cache_put_action(uf_cache *c, const uf_hash *key, const cJSON *action, uf_error *err) {
    char path[UF_CACHE_PATH];
    uf_cache_action_path_(c, key, path, sizeof path);
    return write_json(c, path, action, err);
}

/* ---------------------------------------------------------------- locks ---- */

int uf_cache_lock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err) {
    char path[UF_CACHE_PATH];
    lock_path(c, key, path, sizeof path);
    int r = uf_cache_flock_path_(path, LOCK_EX, fd, err);
    return r < 0 ? r : 0;
}

int uf_cache_trylock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err) {
    char path[UF_CACHE_PATH];
    lock_path(c, key, path, sizeof path);
    return uf_cache_flock_path_(path, LOCK_EX | LOCK_NB, fd, err);
}

void uf_cache_unlock(uf_cache *c, int fd) {
    (void)c;
    if (fd < 0) return;
    /* LOCK_UN first: a child forked meanwhile shares this open file description, and a
     * plain close would leave the lock held until that child exits too */
    (void)flock(fd, LOCK_UN);
    close(fd);
}

/* ---------------------------------------------------------------- state ---- */

/* A state name is a relative path of plain components: no "", ".", ".." or hidden parts. */
static int check_state_name(const char *name, uf_error *err) {
    const char *p = name;
    if (!name || !*name || *name == '/') goto bad;
    while (*p) {
        const char *e = strchr(p, '/');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == 0 || p[0] == '.') goto bad;
        for (size_t i = 0; i < len; i++)
            if ((unsigned char)p[i] < 0x20) goto bad;
        p += len + (e ? 1 : 0);
        if (e && !*p) goto bad;
    }
    return 0;
bad:
    return UF_ERR(err, UF_EINVAL, NULL, "invalid cache state name '%s'", name ? name : "");
}

cJSON *uf_cache_read_state(uf_cache *c, const char *name, uf_error *err) {
    char rel[UF_CACHE_PATH], path[UF_CACHE_PATH];
    if (check_state_name(name, err)) return NULL;
    snprintf(rel, sizeof rel, "state/%s", name);
    if (uf_cache_path_(c, path, rel, err)) return NULL;
    return read_json(path, err);
}

int uf_cache_write_state(uf_cache *c, const char *name, const cJSON *v, uf_error *err) {
    char rel[UF_CACHE_PATH], path[UF_CACHE_PATH];
    int rc = check_state_name(name, err);
    if (rc) return rc;
    snprintf(rel, sizeof rel, "state/%s", name);
    if ((rc = uf_cache_path_(c, path, rel, err))) return rc;
    char *slash = strrchr(path, '/');
    *slash = '\0';
    rc = uf_fs_mkdir_p(path, 0777, err);
    *slash = '/';
    if (rc) return rc;
    return write_json(c, path, v, err);
}

int uf_cache_write_state_text(uf_cache *c, const char *name, const char *text, size_t n, uf_error *err) {
    char rel[UF_CACHE_PATH], path[UF_CACHE_PATH], tmpdir[UF_CACHE_PATH];
    int rc = check_state_name(name, err);
    if (rc) return rc;
    snprintf(rel, sizeof rel, "state/%s", name);
    if ((rc = uf_cache_path_(c, path, rel, err)) || (rc = uf_cache_tmp_dir_(c, tmpdir, err))) return rc;
    char *slash = strrchr(path, '/');
    *slash = '\0';
    rc = uf_fs_mkdir_p(path, 0777, err);
    *slash = '/';
    if (rc) return rc;
    return uf_fs_write_atomic(path, tmpdir, text, n, 0644, c->flags, err);
}

int uf_cache_remove_state(uf_cache *c, const char *name, uf_error *err) {
    char rel[UF_CACHE_PATH], path[UF_CACHE_PATH];
    int rc = check_state_name(name, err);
    if (rc) return rc;
    snprintf(rel, sizeof rel, "state/%s", name);
    if ((rc = uf_cache_path_(c, path, rel, err))) return rc;
    if (unlink(path) != 0 && errno != ENOENT) return io_fail(err, "remove", path);
    return 0;
}
