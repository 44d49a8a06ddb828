/* engine/fs.h: small POSIX file-system helpers shared by the cache and the publisher.
 *
 * Everything here reports failures as uf_error values naming the path and the errno text.
 * ENOSPC and EDQUOT map to UF_ENOSPC (so a full disk reads the same everywhere), ENOMEM to
 * UF_ENOMEM, anything else to UF_EIO.  "Durable" below means: the data is on disk (fdatasync)
 * and the rename that made it visible is on disk (fsync of the containing folder), so a
 * power cut leaves the old file or the new one.  Atomic (a reader, or a process killed at
 * any instant, sees the old file or the new one, never a prefix) holds with or without it.
 */
#ifndef UF_ENGINE_FS_H
#define UF_ENGINE_FS_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

#include "base/error.h"

/* The uf_status for an errno value: UF_ENOSPC for ENOSPC/EDQUOT, UF_ENOMEM for ENOMEM,
 * UF_EIO otherwise. */
int uf_fs_status_of_errno(int e);

/* "a/b" from a and b (a trailing '/' of a is not doubled; b absolute or a empty gives b);
 * caller frees with free(); NULL only when out of memory. */
char *uf_fs_join(const char *a, const char *b);
/* The same into a caller buffer; returns 0, or -1 when it does not fit (out is then "" ). */
int uf_fs_join_buf(char *out, size_t n, const char *a, const char *b);

/* mkdir -p: creates `path` and its missing parents with `mode` (e.g. 0777 & ~umask);
 * an existing folder is fine, an existing non-folder is an error. */
int uf_fs_mkdir_p(const char *path, mode_t mode, uf_error *err);

/* fsync(2) of a folder, making the renames and creations inside it durable. */
int uf_fs_fsync_dir(const char *dir, uf_error *err);

/* Writes all n bytes to fd (retrying short writes and EINTR); `path` names it in errors. */
int uf_fs_write_all(int fd, const void *data, size_t n, const char *path, uf_error *err);

/* Reads the whole file into a NUL-terminated buffer (caller frees); *n gets the size
 * without the NUL.  A missing file gives NULL with err->code UF_EIO and *enoent = 1 when
 * enoent is not NULL (so a caller can treat absence as a normal outcome). */
char *uf_fs_read_all(const char *path, size_t *n, int *enoent, uf_error *err);

/* Creates and opens (O_RDWR|O_CLOEXEC, mode 0600) a fresh file "<dir>/<prefix>XXXXXX<suffix>";
 * returns the fd (>= 0) and *path_out (caller frees), or a negative uf_status. */
int uf_fs_open_tmp(const char *dir, const char *prefix, const char *suffix, char **path_out,
                   uf_error *err);

/* Flags of uf_fs_write_atomic and uf_fs_copy_file_atomic. */
enum { UF_FS_DURABLE = 1 }; /* fdatasync the file before the rename, fsync the folder after */

/* Atomically replaces `path` with the n bytes of data, mode `mode`: writes a temporary file in
 * `tmpdir` (NULL: path's own folder; it must be on the same file system as path), then
 * rename(2)s it over path.  On any failure the temporary file is removed and path is
 * unchanged (a full disk says so: "... 'path' is unchanged"). */
int uf_fs_write_atomic(const char *path, const char *tmpdir, const void *data, size_t n,
                       mode_t mode, int flags, uf_error *err);

/* Copies the regular file src to dst (created or truncated, mode `mode`): first a reflink
 * (ioctl FICLONE, instant and space-sharing on btrfs/XFS), else copy_file_range(2) (in-kernel),
 * else read/write.  The copy never shares an inode with src, so editing dst never changes
 * src.  On failure dst is removed (it was partial) and the error names the path. */
int uf_fs_copy_file(const char *src, const char *dst, mode_t mode, uf_error *err);

/* Like uf_fs_copy_file, but copies to a temporary name in dst's folder and renames it over
 * dst, so dst is either the old file or the complete copy. */
int uf_fs_copy_file_atomic(const char *src, const char *dst, mode_t mode, int flags,
                           uf_error *err);

/* The cancelling signals (SIGINT, SIGTERM, SIGHUP, SIGPIPE) held while a run writes its
 * results folder: one that comes meanwhile waits until every file of the batch, and the
 * provenance that lists them, are complete and renamed into place, then takes its default
 * action (the process ends with it).  Without this a Ctrl-C during publishing ended the
 * process between a temporary file and its rename, and before provenance.json. */
typedef struct uf_fs_held {
    sigset_t old;
    int held;
} uf_fs_held;
void uf_fs_hold_signals(uf_fs_held *h);
/* Restores the mask uf_fs_hold_signals saved; a signal pending since is delivered now. */
void uf_fs_release_signals(const uf_fs_held *h);

/* Removes `path` and, when it is a folder, everything below it (symlinks are removed, never
 * followed).  A missing path is fine. */
int uf_fs_remove_tree(const char *path, uf_error *err);

#endif
