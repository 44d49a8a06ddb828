/* engine/publish.c: the results folder (see publish.h).
 *
 * The walk from the results folder to a file's folder goes one component at a time with
 * openat(O_DIRECTORY|O_NOFOLLOW), creating what is missing; a component that is a symlink
 * is resolved and followed only when it stays inside the results folder.  The final write
 * is to a fresh temporary name in that folder (O_EXCL|O_NOFOLLOW), then renameat.
 *
 * Replacing an existing file swaps the two names with renameat2(RENAME_EXCHANGE) and then
 * removes the temporary name, which by then holds the old bytes: readers see the old file
 * or the new one, never neither, as with a plain rename.  The reason is ext4: a rename over
 * an existing file makes the kernel start writing the new file's data back at once
 * (auto_da_alloc), which costs 1.5-4 ms here for a small provenance.json, a third of a
 * no-op rerun; the exchange does not.  A kill -9 between the two calls leaves the old copy
 * under its hidden temporary name (".<name>.uf-XXXXXXXX"), like one during the write.  File
 * systems without RENAME_EXCHANGE get the plain rename.
 *
 * Leftovers.  The temporary name is flock()ed by its writer from its creation until it is
 * renamed (the kernel drops the lock when the writer dies), so a hidden ".<name>.uf-XXXXXXXX"
 * that can be locked and is older than this run's start was left by a run that is gone
 * (kill -9 during the write, or between the exchange and the unlink).  After publishing,
 * the results folder itself and every folder this run wrote a file into are swept of such
 * leftovers: a run killed while publishing left its new outputs unrecorded, so the next run
 * writes them again and passes through the same folders; a no-op rerun reads one folder. */
#define _GNU_SOURCE /* renameat2 */
#include "engine/publish.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <linux/fs.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/plan.h"
#include "engine/planstate.h"
#include "engine/owners.h"
#include "engine/prefetch.h"
#include "engine/published.h"
#include "engine/stagectx.h"

typedef struct dest {
    char root[PATH_MAX]; /* realpath of the results folder */
    char dir[PATH_MAX];  /* the file's folder (real path) */
    int dirfd;
    const char *base;    /* last component of rel (borrowed) */
} dest;

static int inside(const char *root, const char *p) {
    size_t n = strlen(root);
    return strncmp(root, p, n) == 0 && (p[n] == '\0' || p[n] == '/' || (n == 1 && root[0] == '/'));
}

static int refuse(const char *rel, const char *what, uf_error *err) {
    char a[128], b[128];
    return UF_ERR(err, UF_EINVAL, NULL, "refusing to publish '%s': '%s' is a symlink that points out of the results folder",
                  uf_text_short(rel, a, sizeof a), uf_text_short(what, b, sizeof b));
}

/* Opens the folder rel's file goes into (creating folders), with every check. */
static int open_dest(const char *results_dir, const char *rel, dest *d, uf_error *err) {
    d->dirfd = -1;
    char sr[128], sp[128]; /* the path and a folder, shortened for messages (issue 16) */
    const char *srel = uf_text_short(rel, sr, sizeof sr);
    if (!rel[0] || rel[0] == '/')
        return UF_ERR(err, UF_EINVAL, NULL, "refusing to publish '%s': not a path inside the results folder", srel);
    int rc = uf_fs_mkdir_p(results_dir, 0777, err);
    if (rc) return rc;
    if (!realpath(results_dir, d->root))
        return UF_ERR(err, UF_EIO, NULL, "cannot resolve '%s': %s", uf_text_short(results_dir, sp, sizeof sp), strerror(errno));
    snprintf(d->dir, sizeof d->dir, "%s", d->root);
    int fd = open(d->root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", uf_text_short(d->root, sp, sizeof sp), strerror(errno));
    const char *s = rel;
    for (;;) {
        const char *slash = strchr(s, '/');
        if (!slash) break;
        char comp[NAME_MAX + 1];
        size_t len = (size_t)(slash - s);
        if (len > NAME_MAX) { close(fd); return UF_ERR(err, UF_EINVAL, NULL, "publish path '%s' has a name too long", srel); }
        memcpy(comp, s, len);
        comp[len] = '\0';
        s = slash + 1;
        if (len == 0 || strcmp(comp, ".") == 0) continue;
        if (strcmp(comp, "..") == 0) {
            close(fd);
            return UF_ERR(err, UF_EINVAL, NULL, "refusing to publish '%s': '..' would leave the results folder", srel);
        }
        int next = openat(fd, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (next < 0 && errno == ENOENT) {
            if (mkdirat(fd, comp, 0777) != 0 && errno != EEXIST) {
                int e = errno;
                close(fd);
                return UF_ERR(err, uf_fs_status_of_errno(e), NULL, "cannot create '%s/%s': %s", uf_text_short(d->dir, sp, sizeof sp), comp, strerror(e));
            }
            next = openat(fd, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        }
        char path[PATH_MAX];
        if (snprintf(path, sizeof path, "%s/%s", d->dir, comp) >= (int)sizeof path) {
            close(fd);
            return UF_ERR(err, UF_EINVAL, NULL, "publish path '%s' is too long", srel);
        }
        if (next < 0 && (errno == ELOOP || errno == ENOTDIR)) {
            struct stat sb;
            char real[PATH_MAX];
            if (fstatat(fd, comp, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(sb.st_mode)) {
                if (!realpath(path, real) || !inside(d->root, real)) { close(fd); return refuse(rel, path, err); }
                next = open(real, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
                snprintf(path, sizeof path, "%s", real);
            } else {
                close(fd);
                return UF_ERR(err, UF_EINVAL, NULL, "cannot publish '%s': '%s' is not a folder", srel, uf_text_short(path, sp, sizeof sp));
            }
        }
        if (next < 0) {
            int e = errno;
            close(fd);
            return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", uf_text_short(path, sp, sizeof sp), strerror(e));
        }
        close(fd);
        fd = next;
        snprintf(d->dir, sizeof d->dir, "%s", path);
    }
    if (!s[0] || strcmp(s, ".") == 0 || strcmp(s, "..") == 0) {
        close(fd);
        return UF_ERR(err, UF_EINVAL, NULL, "refusing to publish '%s': not a file name", srel);
    }
    struct stat sb;
    if (fstatat(fd, s, &sb, AT_SYMLINK_NOFOLLOW) == 0) {
        char path[PATH_MAX], real[PATH_MAX];
        if (snprintf(path, sizeof path, "%s/%s", d->dir, s) >= (int)sizeof path) {
            close(fd);
            return UF_ERR(err, UF_EINVAL, NULL, "publish path '%s' is too long", srel);
        }
        if (S_ISLNK(sb.st_mode) && (!realpath(path, real) || !inside(d->root, real))) {
            close(fd);
            return refuse(rel, path, err);
        }
        if (S_ISDIR(sb.st_mode)) {
            close(fd);
            return UF_ERR(err, UF_EINVAL, NULL, "cannot publish '%s': '%s' is a folder", srel, uf_text_short(path, sp, sizeof sp));
        }
    }
    d->dirfd = fd;
    d->base = s;
    return 0;
}

static int open_tmp(dest *d, char *name, size_t n, uf_error *err) {
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    unsigned long x = (unsigned long)ts.tv_nsec ^ ((unsigned long)getpid() << 16);
    for (int attempt = 0; attempt < 100; attempt++) {
        x = x * 6364136223846793005ul + 1442695040888963407ul;
        snprintf(name, n, ".%.200s.uf-%08lx", d->base, (x >> 20) & 0xfffffffful);
        int fd = openat(d->dirfd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd >= 0) return fd;
        if (errno != EEXIST)
            return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot create a file in '%s': %s", d->dir,
                          strerror(errno));
    }
    return UF_ERR(err, UF_EIO, NULL, "cannot create a temporary file in '%s'", d->dir);
}

static int copy_fd(const char *src, int out, const char *dst_name, uf_error *err) {
    int in = open(src, O_RDONLY | O_CLOEXEC);
    if (in < 0) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", src, strerror(errno));
    int rc = 0;
#ifdef FICLONE
    if (ioctl(out, FICLONE, in) == 0) {
        close(in);
        return 0;
    }
#endif
    char buf[1 << 16];
    for (;;) {
        ssize_t k = read(in, buf, sizeof buf);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) { rc = UF_ERR(err, UF_EIO, NULL, "cannot read '%s': %s", src, strerror(errno)); break; }
        if (k == 0) break;
        if ((rc = uf_fs_write_all(out, buf, (size_t)k, dst_name, err)) != 0) break;
    }
    close(in);
    return rc;
}

static const char *ext_of(const char *base) {
    const char *dot = strrchr(base, '.');
    return dot && dot != base ? dot + 1 : "";
}

/* Puts the finished temporary file `tmp` in place of `base` (see the top of the file). */
static int replace_at(int dirfd, const char *tmp, const char *base, const char *dir, uf_error *err) {
#ifdef RENAME_EXCHANGE
    if (renameat2(dirfd, tmp, dirfd, base, RENAME_EXCHANGE) == 0) {
        (void)unlinkat(dirfd, tmp, 0); /* the old bytes */
        return 0;
    }
#endif
    if (renameat(dirfd, tmp, dirfd, base) != 0) /* no file yet, or no exchange here */
        return UF_ERR(err, UF_EIO, NULL, "cannot publish '%s/%s': %s", dir, base, strerror(errno));
    return 0;
}

/* A write that failed on a full disk without saying so (a converter's "cannot write 'x.obj'"):
 * the reason goes first, before the message, and the status becomes UF_ENOSPC. */
static void say_if_full(int dirfd, const char *dir, uf_error *err) {
    struct statvfs v;
    if (err->code == UF_OK || strstr(err->msg, "No space left") || fstatvfs(dirfd, &v) != 0) return;
    if (v.f_bavail > 0 && v.f_favail > 0) return;
    char msg[sizeof err->msg + 200], shown[128];
    int n = snprintf(msg, sizeof msg, "no space left on device in '%s': %s", uf_text_short(dir, shown, sizeof shown),
                     err->msg);
    if (n >= (int)sizeof err->msg) n = (int)sizeof err->msg - 1;
    memcpy(err->msg, msg, (size_t)n);
    err->msg[n] = '\0';
    err->code = UF_ENOSPC;
}

/* Writes either a copy/conversion of src or the bytes (src NULL) to rel. */
/* ... or what fill(ctx, fd) writes (src and data NULL). */
static int publish(const char *results_dir, const char *rel, const char *src, const uf_format *fmt,
                   const void *data, size_t n, uf_publish_fill fill, void *ctx, uf_error *err) {
    dest d;
    int rc = open_dest(results_dir, rel, &d, err);
    if (rc) return rc;
    const char *ext = ext_of(d.base);
    int convert = 0;
    if (src && fmt && (strcmp(ext, fmt->canonical_ext) != 0 || (fmt->convert_canonical && fmt->convert))) {
        int known = 0;
        for (const char *const *e = fmt->publish_exts; e && *e; e++) known |= strcmp(*e, ext) == 0;
        if (!known || !fmt->convert) {
            char list[256] = "";
            size_t k = 0;
            for (const char *const *e = fmt->publish_exts; e && *e && k < sizeof list; e++)
                k += (size_t)snprintf(list + k, sizeof list - k, "%s.%s", k ? ", " : "", *e);
            close(d.dirfd);
            return UF_ERR(err, UF_EINVAL, NULL, "cannot publish a %s as '%s': known extensions are %s", fmt->type, rel,
                          list[0] ? list : "none");
        }
        convert = 1;
    }
    char tmp[300], tmp_path[PATH_MAX + 310];
    int fd = open_tmp(&d, tmp, sizeof tmp, err);
    if (fd < 0) { close(d.dirfd); return fd; }
    /* held until the name is gone (a fresh file: never contended), so a sweep can tell a
     * live writer's temporary from a dead one's; the duplicate keeps it past close(fd) */
    int lk = flock(fd, LOCK_EX) == 0 ? dup(fd) : -1;
    snprintf(tmp_path, sizeof tmp_path, "%s/%s", d.dir, tmp);
    if (fill) rc = fill(ctx, fd, tmp_path, err);
    else if (!src) rc = uf_fs_write_all(fd, data, n, tmp_path, err);
    else if (!convert) rc = copy_fd(src, fd, tmp_path, err);
    char sp[128];
    if (close(fd) != 0 && !rc)
        rc = UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot write '%s': %s", uf_text_short(tmp_path, sp, sizeof sp),
                    strerror(errno));
    if (!rc && convert) rc = fmt->convert(src, tmp_path, ext, err);
    if (!rc) rc = replace_at(d.dirfd, tmp, d.base, d.dir, err);
    if (rc) {
        unlinkat(d.dirfd, tmp, 0);
        say_if_full(d.dirfd, d.dir, err);
        rc = err->code;
    }
    if (lk >= 0) close(lk);
    close(d.dirfd);
    if (rc) uf_error_context(err, "while publishing '%s'", rel);
    return rc;
}

int uf_publish_file(const char *results_dir, const char *rel, const char *src, const uf_format *fmt,
                    uf_error *err) {
    return publish(results_dir, rel, src, fmt, NULL, 0, NULL, NULL, err);
}

int uf_publish_bytes(const char *results_dir, const char *rel, const void *data, size_t n, uf_error *err) {
    return publish(results_dir, rel, NULL, NULL, data, n, NULL, NULL, err);
}

int uf_publish_stream(const char *results_dir, const char *rel, uf_publish_fill fill, void *ctx, uf_error *err) {
    return publish(results_dir, rel, NULL, NULL, NULL, 0, fill, ctx, err);
}

/* ---- every output ---- */

/* Appends the strings (NULL-terminated list) to out[*k..n), always NUL-terminated; a
 * plain join for the per-output paths and stamps, which snprintf made a tenth of a no-op
 * rerun. */
static void join(char *out, size_t n, size_t *k, const char *const *parts) {
    for (; *parts; parts++) {
        size_t l = strlen(*parts);
        if (*k + l >= n) l = *k + 1 < n ? n - *k - 1 : 0;
        memcpy(out + *k, *parts, l);
        *k += l;
    }
    out[*k] = '\0';
}

/* The note list's words for a path (shortened for the console). */
static void note(cJSON *notes, const char *fmt, const char *rel, const char *extra) {
    if (!notes) return;
    char line[1400], shown[300];
    snprintf(line, sizeof line, fmt, uf_text_short(rel, shown, sizeof shown), extra ? extra : "");
    cJSON_AddItemToArray(notes, cJSON_CreateString(line));
}

/* Publishes one path (see published.h for the states).  Returns 0 (file_hex: the sha256 of
 * the file as published), 1 when a hand-edited file was kept over new contents, 2 when it
 * was kept and the artifact is the one it was published from (file_hex ""), or an error.
 * rfd: the results folder, open (or -1), so the unchanged-copy check is a short fstatat. */
static int publish_one(const uf_workflow *wf, const uf_format *fmt, uf_cache *c, int rfd, const char *rel,
                       const uf_hash *h, const uf_pstate *memo_prev, cJSON *memo_new, uf_prefetch *pf,
                       const uf_publish_ctl *ctl, char file_hex[65], uf_error *err) {
    char hex[65], full[PATH_MAX + 512], st_now[UF_PUB_STAMP_MAX], cur[65];
    uf_hash_hex(h, hex);
    size_t k = 0;
    join(full, sizeof full, &k, (const char *const[]){wf->results_dir, "/", rel, NULL});
    struct stat sb;
    uf_span old = uf_pstate_published(memo_prev, rel);
    uf_pub_stamp ps;
    int recorded = uf_pub_stamp_parse(old, &ps) == 0;
    int known = recorded ? uf_prefetch_stat(pf, rel, &sb) : 0; /* 1, -1 (no such file), 0: not known */
    if (!known) known = (rfd >= 0 ? fstatat(rfd, rel, &sb, AT_SYMLINK_NOFOLLOW) : lstat(full, &sb)) == 0 ? 1 : -1;
    /* the common case first: the copy this artifact was published as, untouched */
    if (recorded && known == 1 && S_ISREG(sb.st_mode) && !strcmp(ps.obj, hex) && ps.file[0] && uf_pub_stamp_stat_is(&ps, &sb)) {
        memcpy(file_hex, ps.file, 65);
        return 0; /* unchanged: not re-listed */
    }
    const char *ext = strrchr(rel, '.');
    int plain = !fmt || (ext && !strcmp(ext + 1, fmt->canonical_ext)); /* a copy: the file's bytes are the object's */
    /* a symlink in its place is publish()'s to judge (refused when it points out) */
    uf_pub_state state = known == 1 && S_ISLNK(sb.st_mode) ? UF_PUB_NEW : uf_pub_check(full, old, &sb, known, cur);
    if (state == UF_PUB_SAME && !strcmp(ps.obj, hex)) { /* touched, or a legacy stamp: re-stamped */
        if (!cur[0]) {
            uf_hash fh;
            if (plain) memcpy(cur, hex, 65);
            else if (uf_hash_file(full, &fh, err) == 0) uf_hash_hex(&fh, cur);
            else return err->code;
        }
        uf_pub_stamp_make(&sb, hex, cur, st_now, sizeof st_now);
        cJSON_AddStringToObject(memo_new, rel, st_now);
        memcpy(file_hex, cur, 65);
        return 0;
    }
    if (state == UF_PUB_FOREIGN && plain && !strcmp(cur, hex)) { /* already the bytes this run writes */
        uf_pub_stamp_make(&sb, hex, cur, st_now, sizeof st_now);
        cJSON_AddStringToObject(memo_new, rel, st_now);
        memcpy(file_hex, cur, 65);
        return 0;
    }
    if (state == UF_PUB_MODIFIED && !ctl->overwrite) {
        file_hex[0] = '\0';
        if (!strcmp(ps.obj, hex)) { /* nothing new for it: the edit stays, and is not an error */
            note(ctl->notes, "kept '%s': it was changed by hand since it was published (this run's result for it is "
                             "the same as then; run --overwrite to publish it again)%s", rel, NULL);
            return 2;
        }
        return 1; /* new contents for it: the run's error lists it */
    }
    char backup[PATH_MAX] = "";
    if (state == UF_PUB_MODIFIED || state == UF_PUB_FOREIGN) {
        int rc = uf_pub_backup(wf->results_dir, rel, ctl->run_stamp, backup, sizeof backup, err);
        if (rc) { uf_error_context(err, "while publishing '%s'", rel); return rc; }
    }
    char src[PATH_MAX];
    uf_cache_object_path(c, h, src, sizeof src);
    int rc = uf_cache_verify_object(c, h, err); /* a hand-edited object is not handed out */
    if (!rc) rc = uf_publish_file(wf->results_dir, rel, src, fmt, err);
    if (rc) {
        if (backup[0]) { /* put it back: nothing is lost to a failed write */
            char b[PATH_MAX];
            if (uf_fs_join_buf(b, sizeof b, wf->results_dir, backup) == 0) rename(b, full);
        }
        if (err->code && !strstr(err->msg, "while publishing")) uf_error_context(err, "while publishing '%s'", rel);
        return rc;
    }
    if (lstat(full, &sb) != 0 || !S_ISREG(sb.st_mode)) return UF_ERR(err, UF_EIO, NULL, "'%s' vanished as it was published", rel);
    if (plain) memcpy(file_hex, hex, 65);
    else {
        uf_hash fh;
        if (uf_hash_file(full, &fh, err) != 0) return err->code;
        uf_hash_hex(&fh, file_hex);
    }
    if (backup[0] && cur[0] && !strcmp(cur, file_hex)) { /* the same bytes after all: no backup needed */
        uf_pub_backup_undo(wf->results_dir, backup);
        backup[0] = '\0';
    }
    if (state == UF_PUB_MISSING) note(ctl->notes, "restored '%s' (it had been removed)%s", rel, NULL);
    if (backup[0] && state == UF_PUB_MODIFIED) note(ctl->notes, "replaced '%s' (--overwrite); your version is now '%s'", rel, backup);
    else if (backup[0]) note(ctl->notes, "replaced '%s', which this workflow had not published; it is now '%s'", rel, backup);
    uf_pub_stamp_make(&sb, hex, file_hex, st_now, sizeof st_now);
    cJSON_AddStringToObject(memo_new, rel, st_now);
    return 0;
}

/* 1 for ".<name>.uf-XXXXXXXX" (8 hex digits), the temporary names of open_tmp. */
static int is_leftover_name(const char *s) {
    size_t n = strlen(s);
    if (n < 14 || s[0] != '.' || memcmp(s + n - 12, ".uf-", 4) != 0) return 0;
    for (size_t i = n - 8; i < n; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return 0;
    return 1;
}

/* Removes the dead runs' temporaries in the folder `rel` of the results (see the top). */
static void sweep_leftovers(int rfd, const char *rel, const struct timespec *before) {
    int fd = rel[0] ? openat(rfd, rel, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC) : dup(rfd);
    DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
    if (!d) {
        if (fd >= 0) close(fd);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        struct stat sb;
        if (!is_leftover_name(e->d_name) || fstatat(fd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(sb.st_mode))
            continue;
        if (sb.st_mtim.tv_sec >= before->tv_sec - 1) /* a second's margin: file times are coarse */
            continue; /* made since this run started: maybe a live run's, not yet locked */
        int f = openat(fd, e->d_name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (f < 0) continue;
        if (flock(f, LOCK_EX | LOCK_NB) == 0) unlinkat(fd, e->d_name, 0); /* no writer holds it */
        close(f);
    }
    closedir(d);
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The results folder and each folder a file was written into this run (memo_new's paths). */
static void sweep_written(const char *results_dir, const cJSON *memo_new, const struct timespec *before) {
    int rfd = open(results_dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (rfd < 0) return;
    sweep_leftovers(rfd, "", before);
    size_t n = 0, k = 0;
    for (const cJSON *m = memo_new ? memo_new->child : NULL; m; m = m->next) n++;
    char **dirs = n ? calloc(n, sizeof *dirs) : NULL;
    for (const cJSON *m = memo_new ? memo_new->child : NULL; dirs && m; m = m->next) {
        const char *slash = strrchr(m->string, '/');
        if (slash && (dirs[k] = strndup(m->string, (size_t)(slash - m->string)))) k++;
    }
    if (dirs) qsort(dirs, k, sizeof *dirs, cmp_str);
    for (size_t i = 0; i < k; i++)
        if (i == 0 || strcmp(dirs[i], dirs[i - 1]) != 0) sweep_leftovers(rfd, dirs[i], before);
    for (size_t i = 0; i < k; i++) free(dirs[i]);
    free(dirs);
    close(rfd);
}

static void note_leftover(void *ctx, uf_pub_state state, const char *rel) {
    (void)state;
    cJSON *list = ctx;
    cJSON_AddItemToArray(list, cJSON_CreateString(rel));
}

/* "left in place: ..." for the recorded paths the workflow no longer publishes. */
static int note_leftovers(const uf_workflow *wf, const uf_registry *reg, const uf_pstate *prev, const uf_publish_ctl *ctl,
                          uf_error *err) {
    cJSON *list = ctl->notes ? cJSON_CreateArray() : NULL;
    if (!list) return 0;
    int rc = uf_pub_review(wf, reg, prev, ctl->publish_all, 1, note_leftover, list, err);
    int n = cJSON_GetArraySize(list);
    if (!rc && n) {
        char line[1400];
        size_t k = (size_t)snprintf(line, sizeof line, "left in place: %d file%s an earlier run published and this workflow "
                                    "no longer does (remove them, or publish them again):", n, n == 1 ? "" : "s");
        int shown = 0;
        for (const cJSON *e = list->child; e && k < sizeof line; e = e->next, shown++) {
            if (shown == 8) { k += (size_t)snprintf(line + k, sizeof line - k, " and %d more", n - shown); break; }
            k += (size_t)snprintf(line + k, sizeof line - k, "%s %s", shown ? "," : "", e->valuestring);
        }
        cJSON_AddItemToArray(ctl->notes, cJSON_CreateString(line));
    }
    cJSON_Delete(list);
    return rc;
}

int uf_publish_all(const uf_workflow *wf, const uf_registry *reg, uf_cache *c, uf_stage_result *res,
                   const uf_pstate *memo_prev, cJSON *memo_new, uf_prefetch *pf, const struct timespec *started,
                   const uf_publish_ctl *ctl, uf_error *err) {
    int first = 0, rfd = open(wf->results_dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC); /* may not exist yet */
    size_t n_kept = 0;
    char kept[512] = "";
    for (size_t i = 0; i < wf->n_stages; i++) {
        const uf_wf_stage *st = &wf->stages[i];
        uf_stage_result *r = &res[i];
        if (!r->needed || (r->outcome != UF_OUT_CACHED && r->outcome != UF_OUT_RAN)) continue;
        for (size_t k = 0; k < r->n_outputs; k++) {
            if (!r->out_present[k]) continue;
            const uf_port *port = &st->def->outputs[k];
            const uf_format *fmt = uf_registry_format(reg, port->type);
            /* every publish entry of this port (one output may be written in several
             * formats), or with --publish-all debug/<stage id>/<port>.<ext> */
            size_t n_paths = 0;
            free(r->published[k]);
            r->published[k] = NULL;
            for (size_t p = 0; p <= st->n_publish; p++) {
                char rel[PATH_MAX];
                if (p < st->n_publish) {
                    if (strcmp(st->publish[p].port, port->name) != 0) continue;
                    size_t rk = 0;
                    join(rel, sizeof rel, &rk, (const char *const[]){st->publish[p].path, NULL});
                } else if (n_paths == 0 && ctl->publish_all) {
                    uf_default_publish_path(st, k, reg, rel, sizeof rel);
                } else {
                    break;
                }
                n_paths++;
                uf_error e;
                uf_error_clear(&e);
                char file_hex[65];
                int rc = publish_one(wf, fmt, c, rfd, rel, &r->out_hashes[k], memo_prev, memo_new, pf, ctl, file_hex, &e);
                if (rc == 2) continue; /* a hand edit kept, with nothing new for it */
                if (rc == 1) { /* a hand edit kept, where the run has new contents */
                    size_t kl = strlen(kept);
                    const char *parts[] = {n_kept ? ", '" : "'", rel, "'", NULL};
                    join(kept, sizeof kept, &kl, parts);
                    n_kept++;
                    continue;
                }
                if (rc) {
                    if (!first) {
                        *err = e;
                        if (e.where.file) err->where.file = err->file;
                        first = rc;
                    }
                    continue;
                }
                /* published[k]: "<path>\t<file sha256>" lines (provenance lists them) */
                size_t old = r->published[k] ? strlen(r->published[k]) : 0;
                char *joined = realloc(r->published[k], old + strlen(rel) + 67);
                if (!joined) {
                    if (rfd >= 0) close(rfd);
                    return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
                }
                if (old) joined[old++] = '\n';
                sprintf(joined + old, "%s\t%s", rel, file_hex);
                r->published[k] = joined;
            }
        }
    }
    if (rfd >= 0) close(rfd);
    sweep_written(wf->results_dir, memo_new, started);
    uf_error le;
    uf_error_clear(&le);
    note_leftovers(wf, reg, memo_prev, ctl, &le); /* only words: never fails the run */
    if (n_kept && !first) {
        first = UF_ERR(err, UF_EINVAL, NULL,
                       "%zu published file%s changed by hand since the last run and not overwritten: %s%s", n_kept,
                       n_kept == 1 ? " was" : "s were", kept, strlen(kept) >= sizeof kept - 1 ? "..." : "");
        uf_error_hint(err, "the other results were published; to replace the edited file%s with this run's, rerun with "
                           "--overwrite (the edited file%s then moved to %s/<time of the run>/ in the results folder)",
                      n_kept == 1 ? "" : "s", n_kept == 1 ? " is" : "s are", UF_BACKUP_FOLDER);
    }
    return first;
}
