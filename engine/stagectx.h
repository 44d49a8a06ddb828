/* engine/stagectx.h: the uf_stage_ctx behind stage.h, and the result file a stage's child
 * process leaves for the engine.
 *
 * The executor builds one context per executed stage in the child process: borrowed
 * params (the workflow's validated cJSON object), the input paths (canonical objects in
 * the cache) and output paths (fresh names under the cache's tmp/), a scratch folder and
 * the write end of a progress pipe.  The stage fills metrics and warnings; when run
 * returns, the child writes them with its status to a small JSON result file, which the
 * parent reads after the child exits (a child that crashes leaves none).
 *
 * Result file:  {"ok": true|false, "error": {"code": -1, "msg": "...", "hint": "..."},
 *                "metrics": {...}, "warnings": ["..."]}
 */
#ifndef UF_ENGINE_STAGECTX_H
#define UF_ENGINE_STAGECTX_H

#include <stddef.h>

#include "base/error.h"
#include "engine/stage.h"

struct cJSON;

struct uf_stage_ctx {
    const uf_stage *def;              /* borrowed */
    const struct cJSON *params;       /* borrowed object */
    const char *const *input_paths;   /* borrowed; parallel to def->inputs; NULL = unconnected */
    char *const *output_paths;        /* borrowed; parallel to def->outputs */
    const char *scratch;              /* borrowed; may be NULL (then created lazily is not done) */
    struct cJSON *metrics;            /* owned object */
    struct cJSON *warnings;           /* owned array of strings */
    int progress_fd;                  /* write end of the progress pipe, or -1 */
    double last_progress;             /* last fraction sent */
    long n_iter;                      /* uf_progress_iterations: fractions are iterations of n_iter */
    char phase[32];                   /* ... of this phase ("" none) */
};

/* Sets up sc over the borrowed arrays; returns 0 or UF_ENOMEM.  Free with
 * uf_stage_ctx_free (which frees only what the context owns). */
int uf_stage_ctx_init(uf_stage_ctx *sc, const uf_stage *def, const struct cJSON *params,
                      const char *const *input_paths, char *const *output_paths,
                      const char *scratch, int progress_fd, uf_error *err);
void uf_stage_ctx_free(uf_stage_ctx *sc);

/* Writes the result file for a run that returned `rc` with `stage_err` (may be NULL when
 * rc == 0) to `path` (created with O_EXCL|O_NOFOLLOW). */
int uf_stage_ctx_write_result(const uf_stage_ctx *sc, int rc, const uf_error *stage_err,
                              const char *path, uf_error *err);

/* Reads a result file: *ok, the stage's error (when !ok) into stage_err, and *metrics /
 * *warnings (caller frees with cJSON_Delete; empty object / array when absent).  A missing
 * or unreadable file returns UF_EIO. */
int uf_stage_result_read(const char *path, int *ok, uf_error *stage_err,
                         struct cJSON **metrics, struct cJSON **warnings, uf_error *err);

/* Index of port `name` in a {NULL}-terminated port table, or -1. */
long uf_port_index(const uf_port *ports, const char *name);
size_t uf_port_count(const uf_port *ports);

#endif
