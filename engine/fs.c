/* engine/fs.c: POSIX file-system helpers (mkdir -p, atomic writes, copies, removal).
 *
 * Atomic replacement is the classic write-temp / fsync / rename / fsync-folder sequence.
 * Copies try the cheapest mechanism first: a reflink (FICLONE) shares extents copy-on-write,
 * so a published result costs no space and editing it never touches the cache's copy; then
 * copy_file_range, which stays in the kernel; then a plain read/write loop with 1 MiB
 * buffers, which works everywhere.  Linux-specific calls fall back silently when the file
 * system or kernel does not offer them.
 */
#define _GNU_SOURCE /* copy_file_range */

#include "engine/fs.h"

#include "engine/lexpath.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef __linux__
#include <linux/fs.h> /* FICLONE */
#endif

void uf_fs_hold_signals(uf_fs_held *h) {
    sigset_t m;
    sigemptyset(&m);
    sigaddset(&m, SIGINT), sigaddset(&m, SIGTERM), sigaddset(&m, SIGHUP), sigaddset(&m, SIGPIPE);
    h->held = sigprocmask(SIG_BLOCK, &m, &h->old) == 0;
}

void uf_fs_release_signals(const uf_fs_held *h) {
    if (h->held) sigprocmask(SIG_SETMASK, &h->old, NULL);
}

int uf_fs_status_of_errno(int e) {
    if (e == ENOSPC
#ifdef EDQUOT
        || e == EDQUOT
#endif
    )
        return UF_ENOSPC;
    if (e == ENOMEM) return UF_ENOMEM;
    return UF_EIO;
}

/* Reports errno `e` for an operation on path: "cannot <what> 'path': <strerror>". */
static int fs_fail(uf_error *err, int e, const char *what, const char *path) {
    char shown[128]; /* a long path would push the reason out of the message */
    return UF_ERR(err, uf_fs_status_of_errno(e), NULL, "cannot %s '%s': %s", what, uf_text_short(path, shown, sizeof shown),
                  strerror(e));
}

/* ------------------------------------------------------------------ paths ---- */

int uf_fs_join_buf(char *out, size_t n, const char *a, const char *b) {
    if (!out || n == 0) return -1;
    int k;
    if (!a || !a[0] || (b && b[0] == '/')) k = snprintf(out, n, "%s", b ? b : "");
    else if (!b || !b[0]) k = snprintf(out, n, "%s", a);
    else {
        size_t la = strlen(a);
        k = snprintf(out, n, "%s%s%s", a, a[la - 1] == '/' ? "" : "/", b);
    }
    if (k < 0 || (size_t)k >= n) { out[0] = '\0'; return -1; }
    return 0;
}

char *uf_fs_join(const char *a, const char *b) {
    size_t n = (a ? strlen(a) : 0) + (b ? strlen(b) : 0) + 2;
    char *r = malloc(n);
    if (r && uf_fs_join_buf(r, n, a, b) != 0) { free(r); r = NULL; }
    return r;
}

int uf_fs_mkdir_p(const char *path, mode_t mode, uf_error *err) {
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) return 0; /* the common case: one call */
    size_t n = strlen(path);
    char *p = malloc(n + 1);
    if (!p) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory creating '%s'", path);
    memcpy(p, path, n + 1);
    while (n > 1 && p[n - 1] == '/') p[--n] = '\0';
    /* Create each prefix ending before a '/', then the whole path; EEXIST is checked to be a
     * folder only at the end (an intermediate non-folder makes the next mkdir fail ENOTDIR). */
    for (size_t i = 1; i <= n; i++) {
        if (i < n && p[i] != '/') continue;
        char saved = p[i];
        p[i] = '\0';
        if (mkdir(p, mode) != 0 && errno != EEXIST) {
            int e = errno;
            p[i] = saved;
            fs_fail(err, e, "create folder", p);
            free(p);
            return uf_fs_status_of_errno(e);
        }
        p[i] = saved;
    }
    int rc = 0;
    if (stat(p, &st) != 0) rc = fs_fail(err, errno, "create folder", p);
    else if (!S_ISDIR(st.st_mode))
        rc = UF_ERR(err, UF_EIO, NULL, "cannot create folder '%s': a file of that name exists", p);
    free(p);
    return rc;
}

int uf_fs_fsync_dir(const char *dir, uf_error *err) {
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return fs_fail(err, errno, "open folder", dir);
    int rc = 0;
    if (fsync(fd) != 0 && errno != EINVAL) rc = fs_fail(err, errno, "sync folder", dir);
    close(fd);
    return rc;
}

/* ------------------------------------------------------------ read, write ---- */

int uf_fs_write_all(int fd, const void *data, size_t n, const char *path, uf_error *err) {
    const char *p = data;
    while (n > 0) {
        ssize_t k = write(fd, p, n);
        if (k < 0) {
            if (errno == EINTR) continue;
            return fs_fail(err, errno, "write", path);
        }
        if (k == 0) return fs_fail(err, ENOSPC, "write", path);
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

char *uf_fs_read_all(const char *path, size_t *n, int *enoent, uf_error *err) {
    if (enoent) *enoent = 0;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT && enoent) *enoent = 1;
        fs_fail(err, errno, "open", path);
        return NULL;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) { fs_fail(err, errno, "stat", path); close(fd); return NULL; }
    size_t cap = st.st_size > 0 ? (size_t)st.st_size + 1 : 4096, len = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf) { UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", path); break; }
        if (len + 1 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) { free(buf); buf = NULL; continue; }
            buf = nb;
            cap *= 2;
        }
        ssize_t k = read(fd, buf + len, cap - 1 - len);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) { fs_fail(err, errno, "read", path); free(buf); buf = NULL; break; }
        if (k == 0) { buf[len] = '\0'; if (n) *n = len; break; }
        len += (size_t)k;
    }
    close(fd);
    return buf;
}

int uf_fs_open_tmp(const char *dir, const char *prefix, const char *suffix, char **path_out,
                   uf_error *err) {
    *path_out = NULL;
    if (!suffix) suffix = "";
    if (!prefix) prefix = "";
    size_t n = strlen(dir) + strlen(prefix) + strlen(suffix) + 9;
    char *p = malloc(n);
    if (!p) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory naming a file in '%s'", dir);
    snprintf(p, n, "%s/%sXXXXXX%s", dir, prefix, suffix);
    int fd = mkostemps(p, (int)strlen(suffix), O_CLOEXEC);
    if (fd < 0) {
        int rc = fs_fail(err, errno, "create a temporary file in", dir);
        free(p);
        return rc;
    }
    *path_out = p;
    return fd;
}

/* The folder part of path ("." when there is none); caller frees. */
static char *dir_of(const char *path) {
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    return strndup(path, (size_t)(slash - path));
}

/* Finishes a temporary file: optional fdatasync, fchmod, close, rename over dst, optional
 * fsync of dst's folder.  Closes fd and removes tmp on failure. */
static int commit_tmp(int fd, const char *tmp, const char *dst, mode_t mode, int flags, uf_error *err) {
    int rc = 0;
    if ((flags & UF_FS_DURABLE) && fdatasync(fd) != 0) rc = fs_fail(err, errno, "sync", tmp);
    if (!rc && fchmod(fd, mode) != 0) rc = fs_fail(err, errno, "set the mode of", tmp);
    if (close(fd) != 0 && !rc) rc = fs_fail(err, errno, "close", tmp);
    if (!rc && rename(tmp, dst) != 0) rc = fs_fail(err, errno, "rename into", dst);
    if (rc) { unlink(tmp); return rc; }
    if (flags & UF_FS_DURABLE) {
        char *d = dir_of(dst);
        if (!d) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory syncing '%s'", dst);
        rc = uf_fs_fsync_dir(d, err);
        free(d);
    }
    return rc;
}

/* Appends "; 'path' is unchanged" to a disk-full message, the promise the caller keeps. */
static void note_unchanged(uf_error *err, int rc, const char *path) {
    if (rc == UF_ENOSPC && err) uf_error_hint(err, "'%s' is unchanged; free some space and run again", path);
}

int uf_fs_write_atomic(const char *path, const char *tmpdir, const void *data, size_t n,
                       mode_t mode, int flags, uf_error *err) {
    char *own = NULL, *tmp = NULL;
    if (!tmpdir) {
        if (!(own = dir_of(path))) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path);
        tmpdir = own;
    }
    int fd = uf_fs_open_tmp(tmpdir, ".uf-", ".tmp", &tmp, err);
    free(own);
    if (fd < 0) { note_unchanged(err, fd, path); return fd; }
    int rc = uf_fs_write_all(fd, data, n, tmp, err);
    if (rc) { close(fd); unlink(tmp); }
    else rc = commit_tmp(fd, tmp, path, mode, flags, err);
    note_unchanged(err, rc, path);
    free(tmp);
    return rc;
}

/* ------------------------------------------------------------------ copy ---- */

/* Copies the contents of fd `in` to fd `out` (both at offset 0, out empty). */
static int copy_fd(int in, int out, const char *src, const char *dst, uf_error *err) {
#ifdef FICLONE
    if (ioctl(out, FICLONE, in) == 0) return 0;
#endif
    /* copy_file_range: EXDEV (older kernels across file systems), ENOSYS, EINVAL,
     * EOPNOTSUPP mean "not here"; fall back to read/write, which then reports real errors. */
    for (;;) {
        ssize_t k = copy_file_range(in, NULL, out, NULL, (size_t)1 << 30, 0);
        if (k == 0) return 0;
        if (k > 0) continue;
        if (errno == EINTR) continue;
        if (errno == ENOSPC
#ifdef EDQUOT
            || errno == EDQUOT
#endif
            || errno == EIO)
            return fs_fail(err, errno, "write", dst);
        break;
    }
    if (lseek(in, 0, SEEK_SET) < 0 || lseek(out, 0, SEEK_SET) < 0 || ftruncate(out, 0) != 0)
        return fs_fail(err, errno, "copy to", dst);
    size_t cap = (size_t)1 << 20;
    char *buf = malloc(cap);
    if (!buf) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory copying '%s'", src);
    int rc = 0;
    for (;;) {
        ssize_t k = read(in, buf, cap);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) { rc = fs_fail(err, errno, "read", src); break; }
        if (k == 0) break;
        if ((rc = uf_fs_write_all(out, buf, (size_t)k, dst, err))) break;
    }
    free(buf);
    return rc;
}

static int open_src(const char *src, uf_error *err) {
    int in = open(src, O_RDONLY | O_CLOEXEC);
    if (in < 0) return fs_fail(err, errno, "open", src);
    struct stat st;
    if (fstat(in, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(in);
        return UF_ERR(err, UF_EIO, NULL, "cannot copy '%s': not a regular file", src);
    }
    return in;
}

int uf_fs_copy_file(const char *src, const char *dst, mode_t mode, uf_error *err) {
    int in = open_src(src, err);
    if (in < 0) return in;
    /* unlink first: dst may be a read-only file or share an inode (hard link) with
     * something we must not write through */
    if (unlink(dst) != 0 && errno != ENOENT) { close(in); return fs_fail(err, errno, "replace", dst); }
    int out = open(dst, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (out < 0) { close(in); return fs_fail(err, errno, "create", dst); }
    int rc = copy_fd(in, out, src, dst, err);
    if (!rc && fchmod(out, mode) != 0) rc = fs_fail(err, errno, "set the mode of", dst);
    if (close(out) != 0 && !rc) rc = fs_fail(err, errno, "close", dst);
    close(in);
    if (rc) unlink(dst);
    return rc;
}

int uf_fs_copy_file_atomic(const char *src, const char *dst, mode_t mode, int flags, uf_error *err) {
    int in = open_src(src, err);
    if (in < 0) return in;
    char *d = dir_of(dst), *tmp = NULL;
    if (!d) { close(in); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory copying to '%s'", dst); }
    int out = uf_fs_open_tmp(d, ".uf-", ".tmp", &tmp, err);
    free(d);
    if (out < 0) { close(in); note_unchanged(err, out, dst); return out; }
    int rc = copy_fd(in, out, src, tmp, err);
    close(in);
    if (rc) { close(out); unlink(tmp); }
    else rc = commit_tmp(out, tmp, dst, mode, flags, err);
    note_unchanged(err, rc, dst);
    free(tmp);
    return rc;
}

/* ---------------------------------------------------------------- remove ---- */

/* Removes entry `name` of folder dfd (recursively if it is a folder, never following links). */
static int remove_at(int dfd, const char *name, const char *top, uf_error *err) {
    if (unlinkat(dfd, name, 0) == 0 || errno == ENOENT) return 0;
    if (errno != EISDIR && errno != EPERM) return fs_fail(err, errno, "remove", top);
    int fd = openat(dfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return fs_fail(err, errno, "open folder", top);
    DIR *d = fdopendir(fd);
    if (!d) { close(fd); return fs_fail(err, errno, "read folder", top); }
    int rc = 0;
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        rc = remove_at(dirfd(d), e->d_name, top, err);
    }
    closedir(d);
    if (!rc && unlinkat(dfd, name, AT_REMOVEDIR) != 0 && errno != ENOENT)
        rc = fs_fail(err, errno, "remove folder", top);
    return rc;
}

int uf_fs_remove_tree(const char *path, uf_error *err) {
    return remove_at(AT_FDCWD, path, path, err);
}
