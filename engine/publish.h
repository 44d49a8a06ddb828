/* engine/publish.h: copies outputs from the store into the results folder.
 *
 * Named outputs go to their `publish` path, every other output of a stage that ran or hit
 * to <stage id>/<port>.<canonical ext>.  A path whose extension differs from the artifact's
 * canonical one is converted through the registry's uf_format.convert.  A published file is
 * a copy (or a reflink): editing or deleting it never changes the cache.
 *
 * Only the results folder is written: a path with '..' or an absolute path is refused, and
 * so is a folder or file on the way that is a symlink pointing out of the results folder
 * (every component is opened with O_NOFOLLOW and checked; a symlink inside the folder is
 * followed).  Files are written under a temporary name opened O_CREAT|O_EXCL|O_NOFOLLOW and
 * renamed into place, so a reader sees the old file or the new one.
 *
 * Rewriting is skipped for a file the previous run published and nobody touched since: the
 * memo maps each published path to "<object hash> <dev>:<ino>:<size>:<mtime ns>".
 */
#ifndef UF_ENGINE_PUBLISH_H
#define UF_ENGINE_PUBLISH_H

#include <stddef.h>

#include "engine/cache.h"
#include "base/error.h"
#include "engine/exec.h"
#include "engine/plan.h"
#include "engine/registry.h"
#include "engine/workflow.h"

struct cJSON;
struct uf_prefetch;

/* Publishes every output of the stages that ran or hit; fills res[i].published.  memo_prev
 * (the previous run's plan state, may be NULL) holds the stamps of the copies it published
 * (a copy whose stamp is unchanged is not written again); memo_new (an empty object)
 * receives the stamps that changed, rel → stamp (so a no-op rerun builds nothing here).  Returns 0 or the first error (later files are still attempted). */
/* pf (may be NULL) answers the stats of unchanged copies ahead of time (prefetch.h); pass
 * it only when no stage ran since it looked.  Afterwards the hidden temporaries that dead
 * runs left (older than `started`, the run's start on CLOCK_REALTIME, and locked by no one)
 * are removed from the results folder and from each folder a file was written into. */
struct timespec;
int uf_publish_all(const uf_workflow *wf, const uf_registry *reg, uf_cache *c, uf_stage_result *res,
                   const struct uf_pstate *memo_prev, struct cJSON *memo_new, struct uf_prefetch *pf,
                   const struct timespec *started, uf_error *err);

/* Publishes the canonical file `src` of an artifact of format `fmt` (may be NULL: a plain
 * copy) to results_dir/rel, converting by rel's extension.  results_dir is created. */
int uf_publish_file(const char *results_dir, const char *rel, const char *src, const uf_format *fmt,
                    uf_error *err);

/* Writes n bytes to results_dir/rel under the same rules (for provenance.json). */
int uf_publish_bytes(const char *results_dir, const char *rel, const void *data, size_t n,
                     uf_error *err);
/* Like uf_publish_bytes, for content written piecewise: fill(ctx, fd, path, err) writes it
 * to fd, a fresh temporary file (`path` names it for messages), and returns 0 or an error
 * (then rel is unchanged). */
typedef int (*uf_publish_fill)(void *ctx, int fd, const char *path, uf_error *err);
int uf_publish_stream(const char *results_dir, const char *rel, uf_publish_fill fill, void *ctx, uf_error *err);

#endif
