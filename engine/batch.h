/* engine/batch.h: `unwrapflow batch` — one workflow over many datasets on the engine that
 * exists (same cache, keys and provenance), locally or on Slurm (engine/slurm.h).
 *
 * A dataset is a workflow file that `extends:` the base (its own vars and params), or a file
 * given to a var of the base (--var-from NAME=GLOB, or DATASET arguments with --var-from
 * NAME).  Every dataset is loaded as its own workflow with its own results folder (named by
 * the workflow's `results:`; when two datasets would share one, each gets a subfolder named
 * after the dataset) and its own provenance.json.
 *
 * The stages of all datasets are scheduled together: one workflow whose stage ids are
 * "<dataset>/<stage>" runs on N workers, a waiting stage with the longest expected path to
 * the end first (expected times: what earlier batches and runs of the same stage took, kept
 * in the cache), and never more at once than the memory budget holds (resources.h).  Stages
 * whose keys coincide across datasets run once: the second waits on the key's lock and hits.
 * A failing stage skips what depends on it in its dataset only.  Then each dataset is
 * published and its provenance written as by `unwrapflow run` (run.h, through its executor
 * hook), and the table (dataset, status, wall, key metrics) is printed and written as
 * batch.csv and batch.json.
 */
#ifndef UF_ENGINE_BATCH_H
#define UF_ENGINE_BATCH_H

#include <stddef.h>
#include <stdio.h>

#include "base/error.h"
#include "engine/registry.h"
#include "engine/versions.h"

struct uf_report_kit;

typedef struct uf_slurm_opts {
    int max_jobs;              /* ≤ 0: no cap; else at most this many of our tasks queued or running */
    double poll_s;             /* seconds between squeue polls (0: 1 s) */
    const char *self;          /* the unwrapflow executable the jobs run (absolute) */
    const char *const *sbatch; size_t n_sbatch; /* extra arguments for every job (--slurm-arg) */
} uf_slurm_opts;

typedef struct uf_batch_opts {
    const char *workflow;                               /* the base workflow */
    const char *const *datasets; size_t n_datasets;     /* DATASET arguments */
    const char *var_from;                               /* "NAME=GLOB" or "NAME"; NULL */
    const char *const *sets;    size_t n_sets;          /* for every dataset */
    const char *const *vars;    size_t n_vars;
    const char *const *targets; size_t n_targets;
    const char *const *forces;  size_t n_forces;
    int force_all;
    int jobs;                   /* ≤ 0: the number of cores */
    double mem_budget_mb;       /* ≤ 0: the machine's memory */
    const char *cache_dir;      /* NULL: $UNWRAPFLOW_CACHE, else .unwrapflow next to the base */
    const char *results_dir;    /* only with one dataset: its results folder */
    const char *summary_dir;    /* where batch.csv/json go; NULL: the datasets' common results folder */
    int single;                 /* `run --executor slurm`: one dataset, no table */
    int slurm;                  /* run the stages as Slurm jobs */
    uf_slurm_opts slurm_opts;
    int argc; char **argv;      /* borrowed, for the provenance */
    FILE *out, *log;            /* table; progress lines (may be NULL) */
    int log_tty;                /* -1: ask isatty */
    const uf_lib_versions *libs;
    const struct uf_report_kit *kit;
    int report;
    int publish_all;            /* as uf_run_opts's, in each dataset's results folder */
    int overwrite;
    double cancel_grace;
} uf_batch_opts;

/* Runs the batch.  *n_failed: datasets that failed (or were cancelled).  Returns 0 when the
 * batch ran to its end (datasets may have failed: see *n_failed), UF_ECANCEL on SIGINT /
 * SIGTERM (what finished is published and cached; the next batch resumes), or another
 * negative status for a usage, workflow or engine error (err filled). */
int uf_batch(const uf_batch_opts *o, const uf_registry *reg, size_t *n_failed, uf_error *err);

#endif
