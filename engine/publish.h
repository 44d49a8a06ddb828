/* engine/publish.h: copies outputs from the store into the results folder.
 *
 * Outputs go to their `publish` paths; an output no entry names stays in the cache only
 * (`unwrapflow show`), or with --publish-all goes to debug/<stage id>/<port>.<canonical ext>.  A path whose extension differs from the artifact's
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
 * memo maps each published path to its stamp (published.h), which also holds the sha256 of
 * the file as published.  A file changed by hand since it was published is kept (and the
 * run fails with the list) unless ctl->overwrite; a file replaced, hand-edited or not ours,
 * is first moved to replaced/<time of the run>/; a missing one is published again.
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
typedef struct uf_publish_ctl {
    int publish_all;       /* --publish-all: unlisted outputs into debug/ */
    int overwrite;         /* --overwrite: replace hand-edited files (backed up first) */
    const char *run_stamp; /* "YYYY-MM-DDTHH-MM-SSZ": the backup folder of this run */
    struct cJSON *notes;   /* an array that receives the lines the user should read (restored,
                              kept, replaced, left over); may be NULL */
} uf_publish_ctl;
/* res[i].published[k] becomes "<path>\t<sha256 of the file as published>" lines. */
int uf_publish_all(const uf_workflow *wf, const uf_registry *reg, uf_cache *c, uf_stage_result *res,
                   const struct uf_pstate *memo_prev, struct cJSON *memo_new, struct uf_prefetch *pf,
                   const struct timespec *started, const uf_publish_ctl *ctl, uf_error *err);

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
