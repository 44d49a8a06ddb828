/* engine/stage.h: what a stage is, and the only interface a stage sees of the engine.
 *
 * A stage is a row in a static const table (the built-in one is generated from
 * schemas/<name>.json, see docs/adding-a-stage.md; a test may have its own): its u-Unwrap3D
 * name, a version that is part of the cache key, typed input and output ports, and a run
 * function.  The engine calls `run` in a child process with a
 * uf_stage_ctx that hands out validated parameters (defaults filled from the stage's
 * schema), the paths of the input artifacts (canonical files in the cache, read-only) and
 * the paths to write each output to.  A stage never sees YAML, the cache or the results
 * folder; it reads and writes artifacts through stages/glue/artifact.h.
 *
 * Artifact types (the `type` of a port) and their canonical bytes:
 *     "mesh"   PLY binary little-endian     "volume" TIFF, one page per first index (and
 *     "record" MAT v5, fixed header                per component: ImageJ channels)
 *     "image"  TIFF                         "plot"   SVG
 */
#ifndef UF_ENGINE_STAGE_H
#define UF_ENGINE_STAGE_H

#include <stddef.h>

#include "base/error.h"

typedef struct uf_stage_ctx uf_stage_ctx; /* opaque; owned by the engine */

enum { UF_PORT_OPTIONAL = 1u << 0 };

typedef struct uf_port {
    const char *name;   /* "mesh"; unique within the stage's inputs (or outputs) */
    const char *type;   /* "mesh", "volume", "record", "image" or "plot" */
    unsigned flags;     /* UF_PORT_OPTIONAL: an input that may be left unconnected, or an
                           output the stage may not write (then it is absent downstream) */
    const char *summary;/* one line, shown by `unwrapflow schema STAGE` */
} uf_port;

typedef struct uf_stage {
    const char *name;      /* u-Unwrap3D function name == stages/<name>.c == schemas/<name>.json */
    int version;           /* bump when outputs change for the same inputs; in the cache key */
    const char *summary;   /* one line, shown by `unwrapflow stages` */
    const uf_port *inputs; /* terminated by a {NULL} row; may be NULL for none */
    const uf_port *outputs;/* terminated by a {NULL} row */
    /* Runs the stage; returns 0 or a negative uf_status with err filled. */
    int (*run)(uf_stage_ctx *sc, uf_error *err);
} uf_stage;

/* ---- parameters (validated against the schema, defaults filled) -------------------------
 * Asking for a name the schema does not declare, or with the wrong type, is a programmer
 * error (assert).  A parameter declared with "format": "input-file" arrives as an absolute
 * path to the file; the engine has already hashed its content into the cache key. */
int uf_param_bool(const uf_stage_ctx *sc, const char *name);
long long uf_param_int(const uf_stage_ctx *sc, const char *name);
double uf_param_number(const uf_stage_ctx *sc, const char *name);   /* integers widen */
const char *uf_param_string(const uf_stage_ctx *sc, const char *name); /* NULL when null */
int uf_param_is_null(const uf_stage_ctx *sc, const char *name);
/* Arrays of numbers: length (0 when null), and element i. */
size_t uf_param_array_len(const uf_stage_ctx *sc, const char *name);
double uf_param_array_number(const uf_stage_ctx *sc, const char *name, size_t i);
/* The parameter as a cJSON node (const cJSON *), for nested values; borrowed. */
const void *uf_param_json(const uf_stage_ctx *sc, const char *name);

/* ---- artifacts ---------------------------------------------------------------------------
 * uf_input_path: the canonical file of the artifact connected to input `port` (read-only,
 * borrowed), or NULL when an optional input is not connected.
 * uf_output_path: where to write output `port` (borrowed); the engine hashes and stores
 * the file after run returns 0.  A required output that is not written fails the stage. */
const char *uf_input_path(const uf_stage_ctx *sc, const char *port);
const char *uf_output_path(uf_stage_ctx *sc, const char *port);
/* A scratch directory private to this run, removed afterwards (borrowed). */
const char *uf_scratch_dir(uf_stage_ctx *sc);

/* ---- reporting -----------------------------------------------------------------------------
 * Metrics are numbers or strings a user wants in the provenance (chosen iteration, Euler
 * number, final distortion); they are stored with the action and restored on cache hits.
 * Warnings likewise.  Progress is shown as a live bar when stderr is a terminal. */
void uf_metric_number(uf_stage_ctx *sc, const char *name, double value);
void uf_metric_bool(uf_stage_ctx *sc, const char *name, int value);
void uf_metric_string(uf_stage_ctx *sc, const char *name, const char *value);
void uf_warn(uf_stage_ctx *sc, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void uf_progress(uf_stage_ctx *sc, double fraction); /* 0..1 */
/* From now on the fractions uf_progress gets are iterations: fraction·n_iter of n_iter, in
 * the phase named (a word, e.g. "cMCF"; may be NULL); the bar shows "12/50 cMCF" (as the
 * seed's tqdm bars do).  n_iter 0 goes back to plain fractions.  Nothing is printed here. */
void uf_progress_iterations(uf_stage_ctx *sc, long n_iter, const char *phase);
/* Non-zero once the run has been cancelled (SIGINT/SIGTERM); long loops should check it. */
int uf_cancelled(const uf_stage_ctx *sc);
/* The two above with the kernels' hook signatures (`void (*progress)(void *user, double)`,
 * `int (*cancelled)(void *user)`), user = the stage's uf_stage_ctx. */
void uf_progress_hook(void *sc, double fraction);
int uf_cancelled_hook(void *sc);

#endif
