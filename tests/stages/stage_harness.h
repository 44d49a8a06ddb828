/* tests/stages/stage_harness.h: run one built-in stage in-process, for stage tests.
 *
 * The stage is looked up in the built-in registry, its params are the given JSON with the
 * schema's defaults filled in (as the engine does after validation), inputs are canonical
 * artifact files the test wrote, and outputs go to a fresh temporary folder as
 * <port>.<canonical ext>.  The engine's own path (child process, cache) is tested in
 * tests/engine; this tests what a stage computes. */
#ifndef UF_TESTS_STAGES_STAGE_HARNESS_H
#define UF_TESTS_STAGES_STAGE_HARNESS_H

#include "engine/stagectx.h"

typedef struct uf_harness {
    char *dir;              /* temporary folder (owned) */
    char *outputs[16];      /* output paths by port index (owned) */
    const uf_stage *def;
    struct cJSON *params;   /* owned */
    uf_stage_ctx sc;
    int have_ctx;
    uf_error err;           /* the stage's error when rc != 0 */
    int rc;
} uf_harness;

/* Runs `stage` with `params_json` (an object, may be "{}"), `inputs` = NULL-terminated list of
 * port, path pairs.  Returns the stage's status (also in h->rc); free with uf_harness_free. */
int uf_harness_run(uf_harness *h, const char *stage, const char *params_json, const char *const *inputs);
/* Path of output `port` if the stage wrote it, else NULL. */
const char *uf_harness_output(const uf_harness *h, const char *port);
/* A numeric metric the stage reported (a boolean one as 1 or 0), or NAN. */
double uf_harness_metric(const uf_harness *h, const char *name);
/* A path in the harness's temporary folder (static buffer per call site is the caller's). */
void uf_harness_path(const uf_harness *h, const char *name, char *out, size_t n);
void uf_harness_free(uf_harness *h);

#endif
