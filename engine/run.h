/* engine/run.h: one `unwrapflow run` (or `status`) from start to end:
 * load → plan → execute → publish → provenance → state for the next explanation.
 *
 * The registry is handed in (the CLI passes the built-in one, tests their own); nothing
 * here is global.  Lines per stage go to `log` (stderr in the CLI); the plan of a dry run
 * and the answer of `status` go to `out` (stdout):
 *     "  up to date  surface (read_mesh)"
 *     "  would run   cmcf (conformalized_mean_curvature_flow): param 'delta' changed 1e-4 → 5e-4"
 *     "  may run     uv (uv_map): after 'cmcf' runs (its key needs that stage's outputs; ...)"
 * then, from `status`, the published files that are not as published:
 *     "  modified    Step0/input_mesh_S.obj (changed since it was published: run keeps it, ...)"
 *     "  missing     Step0/mesh_S_binary.tif (run publishes it again)"
 *     "  left over   binary/binary.tif (published by an earlier run; the workflow no longer ...)"
 * A run's notes on the published files go to `log` as "note: ..." lines.
 */
#ifndef UF_ENGINE_RUN_H
#define UF_ENGINE_RUN_H

#include <stddef.h>
#include <stdio.h>

#include "base/error.h"
#include "engine/exec.h"
#include "engine/registry.h"
#include "engine/versions.h"

/* Runs the stages in place of the local executor (engine/batch.h, engine/slurm.h): the same
 * contract as uf_exec_run; ctx is uf_run_opts.executor_ctx. */
typedef int (*uf_run_executor)(void *ctx, uf_cache *c, const uf_workflow *wf, uf_stage_result *res,
                               const uf_exec_opts *eo, uf_error *err);

typedef struct uf_run_opts {
    const char *workflow;                               /* path of the workflow file */
    const char *const *sets;    size_t n_sets;          /* "STAGE.PARAM=VALUE" */
    const char *const *vars;    size_t n_vars;          /* "NAME=VALUE" */
    const char *const *targets; size_t n_targets;       /* stage ids; none = all */
    const char *const *forces;  size_t n_forces;        /* stage ids */
    int force_all;
    int jobs;                                           /* ≤ 0: 1 */
    double mem_budget_mb;      /* > 1 job: the running stages' memory needs stay within it
                                  (≤ 0: the machine's memory; engine/schedule.h) */
    int dry_run;                                        /* print the plan, run nothing */
    int status;                                         /* `status`: like dry_run, other words */
    int explain;                                        /* print why each stage runs */
    const char *cache_dir;     /* NULL: $UNWRAPFLOW_CACHE, else .unwrapflow next to the workflow */
    const char *results_dir;   /* NULL: the workflow's `results:` */
    int argc; char **argv;     /* the command line, for the provenance (borrowed) */
    FILE *out;                 /* plan and status lines; may be NULL */
    FILE *log;                 /* per-stage lines; may be NULL */
    int log_tty;               /* live bars on log: 1, 0, or -1 to ask isatty */
    const uf_lib_versions *libs; /* libraries of the stages, for the provenance; may be NULL */
    double cancel_grace;       /* seconds from SIGTERM to SIGKILL of children (0: 2 s) */
    int heap_tuned;            /* the program called uf_heap_prepare: children restore (heap.h) */
    int report;                /* also write <results>/report.html (engine/report.h) */
    const struct uf_report_kit *kit; /* the report's figures (may be NULL: none) */
    int publish_all;           /* also the outputs no publish entry names, into <results>/debug/ */
    int overwrite;             /* replace published files changed by hand (moved to replaced/ first) */
    const char *show_stage;    /* `show`: where STAGE's cached outputs are (run.h's uf_run decides */
    const char *show_port;     /* as `status` does, then lists them, or copies them to show_dir); */
    const char *show_dir;      /* port and dir may be NULL */
    FILE *notes;               /* when log is NULL: where publishing's notes go (may be NULL) */
    const char *notes_prefix;  /* "PREFIX: " before each of them (batch: the dataset); may be NULL */
    uf_run_executor executor;  /* NULL: the local executor (uf_exec_run) */
    void *executor_ctx;
} uf_run_opts;

/* Returns 0 when every stage succeeded (or would be up to date), UF_ESTAGE when a stage
 * failed (err says which), UF_ECANCEL on SIGINT/SIGTERM, another negative status for a
 * workflow or engine error (err filled, with the file location for workflow errors). */
int uf_run(const uf_run_opts *o, const uf_registry *reg, uf_error *err);

#endif
