/* tests/stages/stage_harness.h: run one built-in stage in-process, for stage tests.
 *
 * The one way a stage test runs a stage.  The stage is looked up by name in the built-in
 * registry (stages/registry.c), never through its own port tables or run function.  Its
 * params are what the engine hands a stage after validation: every property of its schema,
 * in schema order, with the value given in the test's JSON, else the schema's default, else
 * null (the harness checks its defaults against the engine's own where it can).  The given
 * values are not checked against the schema's types and ranges, so that a test can reach the
 * stage's own checks; a name the schema does not have is a mistake in the test.  Inputs are
 * artifact files the test wrote, by port; outputs go to a fresh temporary folder as
 * <port>.<canonical ext>, with a private scratch folder beside them.
 *
 *     uf_harness h;
 *     uf_harness_run(&h, "compute_mean_curvature", "{\"radius\": 5}",
 *                    (const char *const[]){"mesh", path, NULL});
 *     CHECK_OK(h.rc, &h.err);
 *     geo_mesh m;
 *     uf_harness_read_mesh(&h, "mesh", &m);
 *     CHECK_NEAR(uf_harness_metric(&h, "nan_vertices"), 0, 0);
 *     geo_mesh_free(&m);
 *     uf_harness_free(&h);
 *
 * A mistake in the test's call (no such stage, port or parameter, params that are not a
 * JSON object) fails the running test and sets rc to UF_EINTERNAL, so a test that expects
 * the stage to fail cannot pass on it.  The engine's own path (child process, cache) is
 * tested in tests/engine; this tests what a stage computes. */
#ifndef UF_TESTS_STAGES_STAGE_HARNESS_H
#define UF_TESTS_STAGES_STAGE_HARNESS_H

#include <stddef.h>

#include "engine/stagectx.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"

struct cJSON;

enum { UF_HARNESS_MAX_PORTS = 16 };

/* One run.  It points into itself (the context's output paths, the error's file): keep it
 * where uf_harness_run put it, and pass it by pointer. */
typedef struct uf_harness {
    char *dir;                              /* temporary folder (owned) */
    char *scratch;                          /* <dir>/scratch, the stage's scratch folder */
    char *outputs[UF_HARNESS_MAX_PORTS];    /* output paths by port index (owned) */
    const uf_stage *def;                    /* the registry's row */
    struct cJSON *params;                   /* the params the stage saw (owned) */
    uf_stage_ctx sc;                        /* holds the metrics and warnings */
    int have_ctx;
    uf_error err;                           /* the stage's error when rc != 0 */
    int rc;                                 /* the stage's status */
} uf_harness;

/* Runs `stage` with the params in `params_json` (a JSON object; NULL is "{}") over `inputs`,
 * a NULL-terminated list of port, path pairs (NULL for none; a NULL path leaves the port
 * unconnected).  Returns the stage's status, also in h->rc with its error in h->err.  Free
 * with uf_harness_free, whatever it returned. */
int uf_harness_run(uf_harness *h, const char *stage, const char *params_json, const char *const *inputs);
void uf_harness_free(uf_harness *h);

/* ---- outputs ---------------------------------------------------------------------------
 * uf_harness_output: the path of output `port` if the stage wrote it, else NULL.
 * The readers below fail the running test, naming the stage and port, when the output is
 * absent or unreadable.  uf_harness_read_mesh and _volume initialise *out first (so it can
 * always be freed) and return 0 or the reader's status; _record returns NULL on failure;
 * _bytes returns the file NUL-terminated (caller frees) with its size in *n (may be NULL). */
const char *uf_harness_output(const uf_harness *h, const char *port);
int uf_harness_read_mesh(const uf_harness *h, const char *port, geo_mesh *out);
int uf_harness_read_volume(const uf_harness *h, const char *port, geo_volume *out);
geo_record *uf_harness_read_record(const uf_harness *h, const char *port);
char *uf_harness_read_bytes(const uf_harness *h, const char *port, size_t *n);
/* 1 when both runs wrote output `port` with the same bytes, else 0. */
int uf_harness_same_bytes(const uf_harness *a, const uf_harness *b, const char *port);

/* ---- metrics and warnings --------------------------------------------------------------
 * uf_harness_metric: a numeric metric (a boolean one as 1 or 0, a non-finite one, which the
 * context records as "nan"/"inf"/"-inf", as that number), or NAN when absent.
 * uf_harness_metric_string: a string metric, or NULL.
 * uf_harness_metrics: the metrics object itself (cJSON, borrowed), for types and counts.
 * uf_harness_warned: how many warnings contain `needle` (all of them when NULL). */
double uf_harness_metric(const uf_harness *h, const char *name);
const char *uf_harness_metric_string(const uf_harness *h, const char *name);
const struct cJSON *uf_harness_metrics(const uf_harness *h);
int uf_harness_warned(const uf_harness *h, const char *needle);

/* ---- files -------------------------------------------------------------------------------
 * uf_harness_path: a path `name` in the run's temporary folder (removed with it).
 * uf_harness_schema: the schema text of a built-in stage (static), or NULL. */
void uf_harness_path(const uf_harness *h, const char *name, char *out, size_t n);
const char *uf_harness_schema(const char *stage);

#endif
