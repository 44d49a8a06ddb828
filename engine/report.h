/* engine/report.h: report.html — one self-contained page (no script, no network: figures
 * inline as base64 data URIs) that shows a run at a glance, built from its provenance.json
 * and its result files:
 *   - the stage graph coloured ran / cached / failed / skipped, with times;
 *   - the run's figures and its quality panel (drawn by the kit, engine/report_kit.h, from
 *     the result files; none without a kit);
 *   - per stage: why it ran, its parameters (those differing from the stage's default
 *     marked), inputs, metrics, warnings, and its output files with sizes and SHA-256;
 *   - the environment: engine, libraries, host, command line, workflow files, vars.
 * Or two runs compared (`report A B`): which parameters and vars differ, which metrics and
 * output hashes changed, stages only in one, and the figures side by side.
 * The text depends only on the provenance and the files (deterministic); a single-run page
 * names the SHA-256 of its provenance.json in <meta name="unwrapflow-provenance-sha256">
 * (the crate lists report.html only when it matches). */
#ifndef UF_ENGINE_REPORT_H
#define UF_ENGINE_REPORT_H

#include "base/error.h"
#include "engine/crate.h"
#include "engine/registry.h"
#include "engine/report_kit.h"

typedef struct uf_report_opts {
    const char *results_a;     /* the run (or the first of two) */
    const char *results_b;     /* NULL: one run */
    const char *out_path;      /* NULL: <results_a>/report.html (one run) */
    const uf_registry *reg;    /* for the stages' defaults; may be NULL */
    const uf_report_kit *kit;  /* may be NULL */
    uf_crate_hash_fn hash;     /* NULL: uf_hash_file */
    void *hash_ctx;
} uf_report_opts;

/* The page (caller frees); NULL with err set (no provenance.json, a figure that failed). */
char *uf_report_text(const uf_report_opts *o, uf_error *err);
/* Builds it and writes it: into the results folder through publish's checks when out_path
 * is NULL, else atomically at out_path. */
int uf_report_write(const uf_report_opts *o, uf_error *err);

#endif
