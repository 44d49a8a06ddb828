/* engine/file_hashes.c: input-file content hashes memoised by (dev, inode, size, mtime_ns,
 * ctime_ns) (the cache's "memo" file; declared in cache.h and cache_internal.h).
 *
 * A workflow's input files (a mesh, a TIFF stack of gigabytes) enter cache keys by content,
 * so every run would hash them again; the memo remembers the hash of each file identity and
 * trusts it while the size and the nanosecond mtime and ctime are unchanged, as git's index
 * does.  Touching a file changes its mtime, so it is hashed again (and, unchanged, gives the
 * same hash and the same keys); a file edited in place with its size and mtime put back
 * (touch -r, utimensat) still has a new ctime, which no user call can set.  The memo is one
 * text file at the cache root (a v1 memo, without ctimes, reads as empty):
 *     unwrapflow memo v2
 *     <dev> <ino> <size> <mtime_ns> <ctime_ns> <last used, Unix s> <sha256 hex>
 * read once on first use into an open-addressing table keyed by (dev, ino), and written back
 * whole by uf_cache_flush_memo (atomically, merged with entries other processes added since,
 * under locks/memo.lock).  An unreadable line is skipped; an unknown first line means an
 * empty memo: the memo only saves time, it never decides a result.
 *
 * Racy files: a file modified within the file system's timestamp granularity after we
 * hashed it could keep its size and mtime.  So a file whose mtime is less than two seconds
 * older than the moment of hashing is hashed but not memoised (git calls these "racily
 * clean"); the next run memoises it.  The ctime needs no such rule: it only has to catch an
 * edit whose mtime was put back by hand, and that edit would have to land in the same clock
 * tick as the ctime recorded.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "engine/cache_internal.h"
#include "engine/fs.h"

#define MEMO_HEADER "unwrapflow memo v2"
static const int64_t kRacyNs = 2000000000;      /* 2 s */
static const int64_t kUsedRefreshS = 86400;     /* re-stamp "last used" at most daily */

/* ------------------------------------------------------------ the table ---- */

static size_t slot_of(uint64_t dev, uint64_t ino, size_t cap) {
    uint64_t x = dev * 0x9E3779B97F4A7C15ull ^ ino;
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    return (size_t)x & (cap - 1);
}

static uf_memo_entry *find(uf_cache *c, uint64_t dev, uint64_t ino) {
    if (!c->memo_cap) return NULL;
    for (size_t i = slot_of(dev, ino, c->memo_cap);; i = (i + 1) & (c->memo_cap - 1)) {
        uf_memo_entry *e = &c->memo[i];
        if (!e->live) return NULL;
        if (e->dev == dev && e->ino == ino) return e;
    }
}

/* Inserts or replaces the entry of (e->dev, e->ino); keeps the load factor at most 1/2. */
static int insert(uf_cache *c, const uf_memo_entry *e) {
    uf_memo_entry *old = find(c, e->dev, e->ino);
    if (old) { *old = *e; old->live = 1; return 0; }
    if (2 * (c->memo_n + 1) > c->memo_cap) {
        size_t cap = c->memo_cap ? 2 * c->memo_cap : 256;
        uf_memo_entry *t = calloc(cap, sizeof *t);
        if (!t) return UF_ENOMEM;
        for (size_t i = 0; i < c->memo_cap; i++) {
            if (!c->memo[i].live) continue;
            size_t j = slot_of(c->memo[i].dev, c->memo[i].ino, cap);
            while (t[j].live) j = (j + 1) & (cap - 1);
            t[j] = c->memo[i];
        }
        free(c->memo);
        c->memo = t;
        c->memo_cap = cap;
    }
    size_t j = slot_of(e->dev, e->ino, c->memo_cap);
    while (c->memo[j].live) j = (j + 1) & (c->memo_cap - 1);
    c->memo[j] = *e;
    c->memo[j].live = 1;
    c->memo_n++;
    return 0;
}

/* ------------------------------------------------------------ the file ---- */

/* Parses memo text; with only_new, keeps existing entries (a merge of another process's). */
static int parse(uf_cache *c, char *text, int only_new) {
    char *line = text, *next;
    if (strncmp(text, MEMO_HEADER "\n", sizeof MEMO_HEADER) != 0) return 0;
    for (line = text + sizeof MEMO_HEADER; *line; line = next) {
        next = strchr(line, '\n');
        if (!next) break; /* an unterminated last line is incomplete */
        *next++ = '\0';
        uf_memo_entry e = {0};
        char hex[65];
        unsigned long long dev, ino, size;
        long long mtime, ctime, used;
        if (sscanf(line, "%llu %llu %llu %lld %lld %lld %64s", &dev, &ino, &size, &mtime, &ctime, &used, hex) != 7)
            continue;
        if (uf_hash_from_hex(hex, &e.h) != 0) continue;
        e.dev = dev, e.ino = ino, e.size = size, e.mtime_ns = mtime, e.ctime_ns = ctime, e.used = used;
        if (only_new && find(c, e.dev, e.ino)) continue;
        if (insert(c, &e)) return UF_ENOMEM;
    }
    return 0;
}

static void memo_path(const uf_cache *c, char *out, size_t n) { snprintf(out, n, "%s/memo", c->dir); }

static int load_file(uf_cache *c, int only_new, uf_error *err) {
    char path[UF_CACHE_PATH];
    memo_path(c, path, sizeof path);
    uf_error ignored = {0};
    char *text = uf_fs_read_all(path, NULL, NULL, &ignored);
    if (!text) return 0; /* absent or unreadable: an empty memo */
    int rc = parse(c, text, only_new);
    free(text);
    if (rc) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", path);
    return 0;
}

int uf_memo_load_(uf_cache *c, uf_error *err) {
    if (c->memo_loaded) return 0;
    int rc = load_file(c, 0, err);
    if (!rc) c->memo_loaded = 1;
    return rc;
}

size_t uf_memo_prune_(uf_cache *c, int64_t cutoff) {
    size_t dropped = 0, n = 0;
    uf_memo_entry *keep = c->memo_n ? malloc(c->memo_n * sizeof *keep) : NULL;
    if (c->memo_n && !keep) return 0; /* pruning is optional */
    for (size_t i = 0; i < c->memo_cap; i++) {
        if (!c->memo[i].live) continue;
        if (c->memo[i].used < cutoff) dropped++;
        else keep[n++] = c->memo[i];
    }
    if (c->memo_cap) memset(c->memo, 0, c->memo_cap * sizeof *c->memo);
    c->memo_n = 0;
    for (size_t i = 0; i < n; i++) insert(c, &keep[i]); /* fits: capacity unchanged */
    free(keep);
    if (dropped) c->memo_dirty = 1;
    return dropped;
}

int uf_cache_flush_memo(uf_cache *c, uf_error *err) { return uf_memo_write_(c, 1, err); }

int uf_memo_write_(uf_cache *c, int merge, uf_error *err) {
    if (!c->memo_dirty) return 0;
    char path[UF_CACHE_PATH], lock[UF_CACHE_PATH], tmpdir[UF_CACHE_PATH];
    memo_path(c, path, sizeof path);
    snprintf(lock, sizeof lock, "%s/locks/memo.lock", c->dir);
    int fd = -1;
    int rc = uf_cache_tmp_dir_(c, tmpdir, err);
    if (rc) return rc;
    rc = uf_cache_flock_path_(lock, LOCK_EX, &fd, err);
    if (rc < 0) return rc;
    rc = merge ? load_file(c, 1, err) : 0; /* what other runs added since we loaded */
    size_t cap = 64 + c->memo_n * 180, n = 0;
    char *buf = rc ? NULL : malloc(cap);
    if (!rc && !buf) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path);
    if (!rc) {
        n += (size_t)snprintf(buf, cap, "%s\n", MEMO_HEADER);
        for (size_t i = 0; i < c->memo_cap; i++) {
            const uf_memo_entry *e = &c->memo[i];
            if (!e->live) continue;
            char hex[65];
            uf_hash_hex(&e->h, hex);
            n += (size_t)snprintf(buf + n, cap - n,
                                  "%" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRId64 " %" PRId64 " %" PRId64 " %s\n", e->dev,
                                  e->ino, e->size, e->mtime_ns, e->ctime_ns, e->used, hex);
        }
        /* no fsync: a memo lost to a power cut only costs one re-hash */
        rc = uf_fs_write_atomic(path, tmpdir, buf, n, 0644, 0, err);
    }
    free(buf);
    close(fd);
    if (!rc) c->memo_dirty = 0;
    return rc;
}

/* ---------------------------------------------------------- the lookup ---- */

static int64_t mtime_ns(const struct stat *st) {
    return (int64_t)st->st_mtim.tv_sec * 1000000000 + st->st_mtim.tv_nsec;
}

static int64_t ctime_ns(const struct stat *st) {
    return (int64_t)st->st_ctim.tv_sec * 1000000000 + st->st_ctim.tv_nsec;
}

int uf_cache_hash_input_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err) {
    struct stat st;
    if (stat(path, &st) != 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot read input file '%s': %s", path, strerror(errno));
    if (!S_ISREG(st.st_mode)) return UF_ERR(err, UF_EIO, NULL, "input file '%s' is not a regular file", path);
    int rc = uf_memo_load_(c, err);
    if (rc) return rc;
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    uf_memo_entry *e = find(c, (uint64_t)st.st_dev, (uint64_t)st.st_ino);
    if (e && e->size == (uint64_t)st.st_size && e->mtime_ns == mtime_ns(&st) && e->ctime_ns == ctime_ns(&st)) {
        *out = e->h;
        if (now.tv_sec - e->used > kUsedRefreshS) { e->used = now.tv_sec; c->memo_dirty = 1; }
        return 0;
    }
    /* miss: hash, then memoise only when the file held still and is not racily recent */
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot open input file '%s': %s", path, strerror(errno));
    struct stat before, after;
    rc = fstat(fd, &before) != 0 ? UF_ERR(err, UF_EIO, NULL, "cannot stat '%s': %s", path, strerror(errno)) : 0;
    if (!rc) rc = uf_hash_fd(fd, path, out, err);
    if (!rc && fstat(fd, &after) != 0) rc = UF_ERR(err, UF_EIO, NULL, "cannot stat '%s': %s", path, strerror(errno));
    close(fd);
    if (rc) return rc;
    c->files_hashed++;
    int64_t now_ns = (int64_t)now.tv_sec * 1000000000 + now.tv_nsec;
    if (before.st_size != after.st_size || mtime_ns(&before) != mtime_ns(&after) ||
        ctime_ns(&before) != ctime_ns(&after) || mtime_ns(&after) > now_ns - kRacyNs)
        return 0;
    uf_memo_entry ne = {(uint64_t)after.st_dev, (uint64_t)after.st_ino, (uint64_t)after.st_size,
                        mtime_ns(&after), ctime_ns(&after), (int64_t)now.tv_sec, *out, 1};
    if (insert(c, &ne)) return 0; /* out of memory: just not memoised */
    c->memo_dirty = 1;
    return 0;
}

size_t uf_cache_files_hashed(const uf_cache *c) { return c->files_hashed; }
