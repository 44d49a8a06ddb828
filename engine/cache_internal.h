/* engine/cache_internal.h: the uf_cache struct and helpers shared by cache.c, file_hashes.c and
 * cache_gc.c.  Not for use outside those files.
 */
#ifndef UF_ENGINE_CACHE_INTERNAL_H
#define UF_ENGINE_CACHE_INTERNAL_H

#include <stdint.h>

#include "engine/cache.h"

enum { UF_CACHE_PATH = 4096 };

#define UF_CACHE_VERSION "unwrapflow cache v1"

/* One memo entry: the file identity (dev, ino), what it looked like when hashed (size,
 * mtime_ns, ctime_ns), its hash and when the entry was last used (Unix seconds, for gc). */
typedef struct uf_memo_entry {
    uint64_t dev, ino, size;
    int64_t mtime_ns, ctime_ns, used;
    uf_hash h;
    int live; /* slot in use */
} uf_memo_entry;

struct uf_cache {
    char *dir;
    int lock_fd;  /* locks/cache.lock: LOCK_SH while open, LOCK_EX during gc */
    int objects_fd; /* objects/sha256, for short look-ups relative to it; -1 if not open */
    int flags;    /* UF_FS_DURABLE or 0 */
    /* memo: open-addressing table keyed by (dev, ino), loaded on first use */
    int memo_loaded, memo_dirty;
    uf_memo_entry *memo;
    size_t memo_cap, memo_n;
    size_t files_hashed;
    char *tmp_dir;  /* tmp/run-XXXXXX, this handle's temporaries (cache_tmp.c); NULL until needed */
    int tmp_lock;   /* its lock file, flock()ed while open; -1 */
    uf_cache_known_fn known; /* answers looked up ahead (uf_cache_set_known); may be NULL */
    void *known_ctx;
};

/* "<dir>/<rel>" into out (UF_CACHE_PATH bytes); UF_EINVAL when too long. */
int uf_cache_path_(const uf_cache *c, char *out, const char *rel, uf_error *err);
/* actions/<hex>.json and locks/<hex>.lock paths of key. */
void uf_cache_action_path_(const uf_cache *c, const uf_hash *key, char *out, size_t n);
/* Opens (creating, mode 0644) and flock()s `path` with `how` (LOCK_EX or LOCK_SH, optionally
 * | LOCK_NB), then makes sure the file locked is still the one at `path` (gc unlinks unused
 * lock files; a waiter that got the lock of an unlinked file retries).  Returns 1 with *fd
 * set when taken, 0 when LOCK_NB and another holder has it, or a negative uf_status. */
int uf_cache_flock_path_(const char *path, int how, int *fd, uf_error *err);
/* This handle's private folder under tmp/ (made on first use; UF_CACHE_PATH bytes into out). */
int uf_cache_tmp_dir_(uf_cache *c, char *out, uf_error *err);
/* Removes it (at close). */
void uf_cache_tmp_close_(uf_cache *c);
/* Removes the private folders of handles that are gone; how many, or a negative status. */
int uf_cache_sweep_dead_tmp_(uf_cache *c, uf_error *err);
/* Loads the memo file once (a missing or unreadable memo is an empty memo). */
int uf_memo_load_(uf_cache *c, uf_error *err);
/* Writes the memo if dirty; merge = 1 first adds entries other processes wrote (flush),
 * merge = 0 writes exactly the table (gc, after pruning, holding the cache exclusively). */
int uf_memo_write_(uf_cache *c, int merge, uf_error *err);
/* Drops memo entries last used before `cutoff` (Unix seconds); returns how many. */
size_t uf_memo_prune_(uf_cache *c, int64_t cutoff);

#endif
