/* engine/cache.h: the content-addressed store and the action cache.
 *
 * Layout (under the cache folder, `.unwrapflow/` next to the workflow by default):
 *     version                     "unwrapflow cache v1"
 *     objects/sha256/ab/cdef...   immutable blobs, read-only (0444), named by their SHA-256
 *     actions/<key>.json          stage key -> output hashes, metrics, timings (a cJSON object)
 *     locks/<key>.lock            flock(2)ed while a key computes (cache.lock: see open/gc)
 *     state/runs/<wf_id>.json     the keys of a workflow's newest run (gc's roots)
 *     state/plan/<name>-<id>.tsv  what the newest run of a workflow file decided, one line per
 *                                 stage: a hit on the same key needs no action file; named by
 *                                 the file's path only (uf_pstate_name: its base name and 12
 *                                 hex digits of SHA-256(path)), so it can be read before the
 *                                 YAML is parsed (planstate.h, prefetch.h)
 *     state/yaml/<path id>.ydoc   each workflow file's parsed tree, by content (yaml_memo.h)
 *     state/libraries.tsv         the linked libraries' versions, with the identity of every
 *                                 file loaded when they were asked (stages/lazy.c)
 *     memo                        (dev, inode, size, mtime_ns, ctime_ns) -> SHA-256 of input files
 *     tmp/run-XXXXXX/             files being written by one open handle (and its stages'
 *                                 folders); never referenced by name elsewhere
 *     tmp/run-XXXXXX.lock         flock()ed by that handle while open: one that can be taken
 *                                 marks the folder of a handle that is gone (cache_tmp.c),
 *                                 removed by the next handle that needs tmp/ and by gc
 *
 * Crash safety: every file is written under tmp/ and rename(2)d into place after fsync, so
 * a SIGKILL at any instant leaves either the old state or the new one, never a partial
 * object or action.  An object is always in place before the action that names it.
 * Concurrency: two processes computing the same key serialise on its lock; the second
 * re-reads the action after taking the lock and finds a hit.  Readers never lock.
 * Disk full (ENOSPC/EDQUOT) is reported as UF_ENOSPC with the path; the temporary file is
 * removed and nothing half-written becomes visible.
 *
 * Why this shape.  One file per object and per action, rather than one index file (ninja's
 * log), because several processes write at once and rename(2) is the one atomic,
 * lock-free publication POSIX offers: a reader needs no lock and no recovery pass, and a
 * crash can only leave unreferenced files in tmp/, which gc sweeps.  Names are hashes, so
 * two writers of the same object or action write the same bytes and either rename wins.
 * Locks are flock(2), which the kernel releases when a process dies: no stale lock files
 * to break by hand.  Four files are read once per run and rewritten whole only when they
 * change, as ninja's logs are: the memo, a workflow's plan state, its parsed-YAML memo and the
 * library versions.  Each only saves work: its loss costs a re-hash, one action read per
 * stage, one parse or one loading of the stage module, never a wrong result, because every
 * decision still rests on the key and actions/.  gc is mark and sweep from the newest run
 * of each workflow plus everything used within keep_days (cache_gc.c).  Measured here (ext4
 * on virtio): a durable object + action write costs about 1.4 ms, 0.3 ms without the syncs;
 * a memo hit about 3 us per file; uf_hash_file about 1.4 GB/s.
 */
#ifndef UF_ENGINE_CACHE_H
#define UF_ENGINE_CACHE_H

#include <stddef.h>

#include "base/error.h"
#include "engine/hash.h"

struct cJSON;

typedef struct uf_cache uf_cache;

/* Opens (creating the layout if needed) the cache at `dir`; caller frees with
 * uf_cache_close.  The root holds a file `version` with "unwrapflow cache v1": another
 * version, or a non-empty folder without that file, is UF_EINVAL naming the folder and what
 * to do.  The handle holds locks/cache.lock shared until closed (gc needs it exclusively;
 * open waits while a gc runs).  Writes are durable by default (see uf_cache_set_durable). */
uf_cache *uf_cache_open(const char *dir, uf_error *err);
/* 0 when `dir` holds a cache (its version file), else UF_EINVAL saying what is there: for
 * the commands that look at a cache and must not make one (gc, fsck). */
int uf_cache_expect(const char *dir, uf_error *err);
/* Closes the handle and releases its lock; does not write the memo (uf_cache_flush_memo). */
void uf_cache_close(uf_cache *c);
const char *uf_cache_dir(const uf_cache *c);
/* on = 1 (default): every write is fdatasync()ed and its folder fsync()ed after the rename,
 * so a power cut keeps what finished; 0: skip the syncs (still atomic and kill -9 safe:
 * crash consistency against process death needs no sync).  For tests and scratch caches. */
void uf_cache_set_durable(uf_cache *c, int on);

/* The shared lock a run holds, on an existing cache at dir, taken without waiting and
 * without creating anything: the descriptor (close it to release), or -1 when there is no
 * cache there or gc holds it.  For a look-up made before uf_cache_open (prefetch.h). */
int uf_cache_share_lock(const char *dir);

/* ---- objects ---- */
/* Path of the object with hash h (it may not exist); writes at most n bytes. */
void uf_cache_object_path(const uf_cache *c, const uf_hash *h, char *out, size_t n);
int uf_cache_has_object(const uf_cache *c, const uf_hash *h);
/* Answers looked up ahead of time (prefetch.h): known(ctx, h) returns 1 when object h was
 * seen in the store moments ago under this run's shared lock (so gc cannot have removed it
 * since), else 0, and has_object then looks at the store itself.  fn NULL removes it; ctx
 * is borrowed and must outlive its use here. */
typedef int (*uf_cache_known_fn)(void *ctx, const uf_hash *h);
void uf_cache_set_known(uf_cache *c, uf_cache_known_fn fn, void *ctx);
/* A fresh unique path in this handle's folder under tmp/ ending in `suffix` (e.g. ".ply");
 * the file exists, empty, so the name is reserved (open it with O_TRUNC, or replace it);
 * caller frees the string and, if it never puts the file, unlinks it (the folder goes when
 * the handle closes, or after a crash when the next handle needs tmp/, or at gc). */
char *uf_cache_tmp_path(uf_cache *c, const char *suffix, uf_error *err);
/* Hashes the file at `path` (normally a tmp path) and moves it into the store (rename,
 * or unlink when the object already exists and is intact, which costs a hash of it: a
 * corrupt one is replaced; a file on another file system is copied in and then removed);
 * the object is made read-only (0444).  Fills *out.  On failure a file
 * under tmp/ is removed, any other is left; UF_ENOSPC says the cache is unchanged. */
int uf_cache_put_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err);

/* Hashes object h's bytes: 0 when they hash to its name; UF_EIO naming the object
 * ("cache object 'objects/sha256/ab/cdef...' is corrupt: its bytes hash to '...'") when they
 * do not or it cannot be read (a hand edit, a bad disk), with a hint to run fsck --repair.
 * Costs a read of the object (uf_hash_file, about 1.4 GB/s here): done when a stage reads its
 * inputs and when an output is published anew, never on a hit that publishes nothing. */
int uf_cache_verify_object(uf_cache *c, const uf_hash *h, uf_error *err);

/* ---- actions ---- */
/* The action recorded for `key`, or NULL when there is none or it is unreadable (a corrupt
 * action is treated as absent; err is set only for I/O errors other than ENOENT).
 * Caller frees with cJSON_Delete. */
struct cJSON *uf_cache_get_action(uf_cache *c, const uf_hash *key, uf_error *err);
/* Writes the action as canonical JSON (uf_json_canonical, plus "\n"); replaces an older one. */
int uf_cache_put_action(uf_cache *c, const uf_hash *key, const struct cJSON *action, uf_error *err);

/* ---- locks ---- */
/* Blocks until this process holds the lock of `key`; *fd receives the lock handle (an
 * flock on locks/<key>.lock, O_CLOEXEC; released by uf_cache_unlock or when the process
 * dies, so a killed run never leaves a stale lock).  Locks conflict between handles even
 * in one process. */
int uf_cache_lock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err);
/* Non-blocking variant: returns 1 when taken, 0 when another process holds it. */
int uf_cache_trylock(uf_cache *c, const uf_hash *key, int *fd, uf_error *err);
void uf_cache_unlock(uf_cache *c, int fd); /* fd < 0 is ignored */

/* ---- small state files (relative names under state/, e.g. "runs/<id>.json") ---- */
/* Names are relative paths of plain components (no "..", no leading '.'), else UF_EINVAL.
 * Read gives NULL when absent or corrupt (err set only for other I/O errors); caller frees
 * with cJSON_Delete.  Write is atomic, creating the folders it needs. */
struct cJSON *uf_cache_read_state(uf_cache *c, const char *name, uf_error *err);
int uf_cache_write_state(uf_cache *c, const char *name, const struct cJSON *v, uf_error *err);
/* The same for text (the reader maps state files itself, see planstate.c). */
int uf_cache_write_state_text(uf_cache *c, const char *name, const char *text, size_t n, uf_error *err);
/* Removes a state file if it exists (err only for errors other than ENOENT). */
int uf_cache_remove_state(uf_cache *c, const char *name, uf_error *err);

/* ---- input files: content hash memoised by (dev, inode, size, mtime_ns, ctime_ns) ---- */
/* SHA-256 of the file's content (symlinks followed), from the memo when the file's identity,
 * size, mtime and ctime are unchanged since it was hashed.  A file modified less than 2 s before it
 * is hashed is not memoised (its mtime could repeat; see file_hashes.c), so it is hashed
 * again next time.  The memo is read from disk on the first call. */
int uf_cache_hash_input_file(uf_cache *c, const char *path, uf_hash *out, uf_error *err);
/* Writes the memo back if it changed (call once at the end of a run): atomic, merged with
 * entries other processes wrote meanwhile. */
int uf_cache_flush_memo(uf_cache *c, uf_error *err);
/* How many files uf_cache_hash_input_file actually read (memo misses) through this handle. */
size_t uf_cache_files_hashed(const uf_cache *c);

/* ---- use and gc ---- */
/* Marks `key`'s action and the objects it names as used now (for gc): sets the action
 * file's mtime to now.  An absent action is UF_EIO. */
int uf_cache_touch_action(uf_cache *c, const uf_hash *key, uf_error *err);
/* Records the keys the newest run of workflow `wf_id` used, in state/runs/<wf_id>.json
 * (replacing the previous record); gc never removes them or the objects their actions name.
 * wf_id becomes a file name: not empty, no '/', no leading '.', at most 200 bytes. */
int uf_cache_record_run(uf_cache *c, const char *wf_id, const uf_hash *keys, size_t n, uf_error *err);
typedef struct uf_gc_stats {
    size_t actions_removed, objects_removed, actions_kept, objects_kept;
    size_t state_removed; /* plan states and parsed-YAML memos (state/plan, state/yaml) */
    unsigned long long bytes_freed;
} uf_gc_stats;
/* Removes actions not used in the last keep_days days and objects no remaining action
 * names (and stale tmp/ files), except what any recorded newest run used.  An object is
 * "named" by an action when its hex hash is a string anywhere in the action's JSON.  Also
 * keeps objects younger than an hour (put, action not yet written), removes tmp/ entries
 * older than an hour, unheld lock files and memo entries unused for keep_days, and plan
 * states and parsed-YAML memos whose last day of use ended more than keep_days ago (see
 * cache_gc.c; the mtime's day of such a file is its last day of use).  Needs the
 * cache to itself: another open handle (any process) makes it UF_EIO "in use", removing
 * nothing; an unreadable run record also stops it before anything is removed. */
int uf_cache_gc(uf_cache *c, double keep_days, uf_gc_stats *stats, uf_error *err);

/* ---- fsck ---- */
typedef struct uf_fsck_stats {
    size_t objects, actions, states; /* checked */
    size_t problems, repaired;
} uf_fsck_stats;
/* One problem found ("cache object '...' is corrupt: ..."); repaired: it was removed. */
typedef void (*uf_fsck_report_fn)(void *ctx, const char *problem, int repaired);
/* Checks every object (it hashes to its name), action (it parses and names objects that are
 * there and intact) and plan state (every line reads back and agrees with its key's action),
 * reporting each problem through report (may be NULL).  repair: removes what is corrupt so
 * the next run recomputes it (needs the cache to itself, as gc: else UF_EIO "in use").
 * Returns 0 (problems or not: see stats) or an error that stopped the check (cache_fsck.c). */
int uf_cache_fsck(uf_cache *c, int repair, uf_fsck_report_fn report, void *ctx, uf_fsck_stats *stats,
                  uf_error *err);

#endif
