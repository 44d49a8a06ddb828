/* engine/cache_tmp.c: the cache's tmp/ folder — one private folder per open handle, and the
 * removal of what closed or killed handles left there.
 *
 *     tmp/run-XXXXXX/       a handle's temporaries: its stages' folders, files being written
 *     tmp/run-XXXXXX.lock   flock()ed (LOCK_EX) by that handle for as long as it is open
 * The folder is made on the first temporary a handle needs, so a run that computes nothing
 * (a no-op rerun) makes none.  A lock that can be taken belongs to a handle that is gone: the
 * kernel drops an flock with the process that held it, kill -9 included, and the lock file
 * only gets its final name once it is held (it is locked under a ".lk" name and renamed), so
 * taking it proves the folder dead.  The handle that makes its folder removes the dead ones
 * (kill -9'd runs leave their stages' folders behind), and so does gc; entries that are not
 * private folders (earlier versions put temporaries in tmp/ itself) are left to gc's
 * one-hour rule, since nothing proves them dead. */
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

/* Removes the private folders of handles that are gone (not c's own); returns how many, or a
 * negative status when one cannot be removed. */
int uf_cache_sweep_dead_tmp_(uf_cache *c, uf_error *err) {
    char dir[UF_CACHE_PATH], lock[UF_CACHE_PATH + 300], folder[UF_CACHE_PATH + 300];
    if (uf_cache_path_(c, dir, "tmp", err)) return err->code;
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0, rc = 0;
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (strncmp(e->d_name, "run-", 4) != 0 || len < 9 || strcmp(e->d_name + len - 5, ".lock") != 0) continue;
        snprintf(lock, sizeof lock, "%s/%s", dir, e->d_name);
        snprintf(folder, sizeof folder, "%s/%.*s", dir, (int)(len - 5), e->d_name);
        if (c->tmp_dir && strcmp(folder, c->tmp_dir) == 0) continue;
        int fd = open(lock, O_RDWR | O_CLOEXEC);
        if (fd < 0) continue;
        if (flock(fd, LOCK_EX | LOCK_NB) == 0) { /* nobody holds it: its handle is gone */
            rc = uf_fs_remove_tree(folder, err);
            if (!rc) unlink(lock), n++;
        }
        close(fd);
    }
    closedir(d);
    return rc ? rc : n;
}

/* Makes tmp/run-XXXXXX and takes its lock, then removes the dead handles' folders. */
static int make_private(uf_cache *c, uf_error *err) {
    char pattern[UF_CACHE_PATH], lk[UF_CACHE_PATH + 8], lock[UF_CACHE_PATH + 8];
    if (uf_cache_path_(c, pattern, "tmp/run-XXXXXX", err)) return err->code;
    if (!mkdtemp(pattern)) {
        int e = errno;
        return UF_ERR(err, uf_fs_status_of_errno(e), NULL, "cannot create a folder in '%s/tmp': %s", c->dir, strerror(e));
    }
    snprintf(lk, sizeof lk, "%s.lk", pattern);
    snprintf(lock, sizeof lock, "%s.lock", pattern);
    int fd = open(lk, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 || flock(fd, LOCK_EX) != 0 || rename(lk, lock) != 0) {
        int e = errno;
        if (fd >= 0) close(fd);
        unlink(lk);
        rmdir(pattern);
        return UF_ERR(err, uf_fs_status_of_errno(e), NULL, "cannot create '%s': %s", lock, strerror(e));
    }
    if (!(c->tmp_dir = strdup(pattern))) {
        close(fd);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    }
    c->tmp_lock = fd;
    uf_error ignored;
    uf_error_clear(&ignored);
    (void)uf_cache_sweep_dead_tmp_(c, &ignored); /* best effort: gc tries again */
    return 0;
}

int uf_cache_tmp_dir_(uf_cache *c, char *out, uf_error *err) {
    if (!c->tmp_dir) {
        int rc = make_private(c, err);
        if (rc) return rc;
    }
    snprintf(out, UF_CACHE_PATH, "%s", c->tmp_dir);
    return 0;
}

void uf_cache_tmp_close_(uf_cache *c) {
    if (!c->tmp_dir) return;
    uf_error ignored;
    uf_error_clear(&ignored);
    if (uf_fs_remove_tree(c->tmp_dir, &ignored) == 0) { /* then its lock, still held */
        char lock[UF_CACHE_PATH + 8];
        snprintf(lock, sizeof lock, "%s.lock", c->tmp_dir);
        unlink(lock);
    }
    close(c->tmp_lock);
    free(c->tmp_dir);
    c->tmp_dir = NULL;
    c->tmp_lock = -1;
}

char *uf_cache_tmp_path(uf_cache *c, const char *suffix, uf_error *err) {
    char dir[UF_CACHE_PATH], *path = NULL;
    if (uf_cache_tmp_dir_(c, dir, err)) return NULL;
    int fd = uf_fs_open_tmp(dir, "", suffix, &path, err);
    if (fd < 0) return NULL;
    close(fd);
    return path;
}
