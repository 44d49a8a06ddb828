/* engine/cache.h: the content-addressed store and the action cache.
 *
 * Layout (under the cache folder, `.unwrapflow/` next to the workflow by default):
 *     objects/sha256/ab/cdef...   immutable blobs, read-only (0444), named by their SHA-256
 *     actions/<key>.json          stage key -> output hashes, metrics, timings (a cJSON object)
 *     locks/<key>.lock            flock(2)ed while a key computes
 *     state/...                   small JSON files the planner keeps (last run of a workflow)
 *     memo                        (dev, inode, size, mtime_ns) -> SHA-256 of input files
 *     tmp/                        files being written; never referenced by name elsewhere
 *
 * Crash safety: every file is written under tmp/ and rename(2)d into place after fsync, so
 * a SIGKILL at any instant leaves either the old state or the new one, never a partial
 * object or action.  An object is always in place before the action that names it.
 * Concurrency: two processes computing the same key serialise on its lock; the second
 * re-reads the action after taking the lock and finds a hit.  Readers never lock.
 * Disk full (ENOSPC/EDQUOT) is reported as UF_ENOSPC with the path; the temporary file is
 * removed and nothing half-written becomes visible.
 */
#ifndef UF_ENGINE_CACHE_H
#define UF_ENGINE_CACHE_H

#include <stddef.h>

#include "engine/error.h"
#include "engine/hash.h"

struct cJSON;

typedef struct uf_cache uf_cache;

/* Opens (creating the layout if needed) the cache at `dir`; caller frees with
 * uf_cache_close.  A cache of an unknown layout version is an error naming the folder. */
uf_cache *uf_cache_open(const char *dir, uf_error *err);
void uf_cache_close(uf_cache *c);
const char *uf_cache_dir(const uf_cache *c);

/* ---- objects ---- */
/* Path of the object with hash h (it may not exist); writes at most n bytes. */
void uf_cache_object_path(const uf_cache *c, const uf_hash *h, char *out, size_t n);
int uf_cache_has_object(const uf_cache *c, const uf_hash *h);
/* A fresh unique path under tmp/ ending in `suffix` (e.g. ".ply"); caller frees. */
char *uf_cache_tmp_path(uf_cache *c, const char *suffix, uf_error *err);
/* Hashes the file at `path` (normally a tmp path) and moves it into the store (rename,
 * or unlink when the object already exists); fills *out. */
int uf_cache_put_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err);

/* ---- actions ---- */
/* The action recorded for `key`, or NULL when there is none or it is unreadable (a corrupt
 * action is treated as absent; err is set only for I/O errors other than ENOENT).
 * Caller frees with cJSON_Delete. */
struct cJSON *uf_cache_get_action(uf_cache *c, const uf_hash *key, uf_error *err);
int uf_cache_put_action(uf_cache *c, const uf_hash *key, const struct cJSON *action, uf_error *err);

/* ---- locks ---- */
/* Blocks until this process holds the lock of `key`; *fd receives the lock handle. */
int uf_cache_lock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err);
/* Non-blocking variant: returns 1 when taken, 0 when another process holds it. */
int uf_cache_trylock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err);
void uf_cache_unlock(uf_cache *c, int fd);

/* ---- small state files (relative names under state/, e.g. "runs/<id>.json") ---- */
struct cJSON *uf_cache_read_state(uf_cache *c, const char *name, uf_error *err); /* NULL if absent */
int uf_cache_write_state(uf_cache *c, const char *name, const struct cJSON *v, uf_error *err);

/* ---- input files: content hash memoised by (dev, inode, size, mtime_ns) ---- */
int uf_cache_hash_input_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err);
/* Writes the memo back (call once at the end of a run). */
int uf_cache_flush_memo(uf_cache *c, uf_error *err);

/* ---- use and gc ---- */
/* Marks `key`'s action and the objects it names as used now (for gc). */
int uf_cache_touch_action(uf_cache *c, const uf_hash *key, uf_error *err);
/* Records the keys the newest run of workflow `wf_id` used; gc never removes them or the
 * objects their actions name. */
int uf_cache_record_run(uf_cache *c, const char *wf_id, const uf_hash *keys, size_t n, uf_error *err);
typedef struct uf_gc_stats {
    size_t actions_removed, objects_removed, actions_kept, objects_kept;
    unsigned long long bytes_freed;
} uf_gc_stats;
/* Removes actions not used in the last keep_days days and objects no remaining action
 * names (and stale tmp/ files), except what any recorded newest run used. */
int uf_cache_gc(uf_cache *c, double keep_days, uf_gc_stats *stats, uf_error *err);

#endif
