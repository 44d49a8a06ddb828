/* engine/batch_internal.h: what batch.c, batch_plan.c, batch_table.c and slurm*.c share. */
#ifndef UF_ENGINE_BATCH_INTERNAL_H
#define UF_ENGINE_BATCH_INTERNAL_H

#include <stddef.h>

#include "engine/batch.h"
#include "engine/cache.h"
#include "engine/exec.h"
#include "engine/progress.h"
#include "engine/workflow.h"

struct cJSON;

typedef struct uf_dataset {
    char *name;                /* shown, and the results subfolder when needed */
    char *workflow;            /* the file loaded for it (the base, or its own file) */
    const char **vars;         /* the batch's --var, then its own "NAME=file" (n_vars) */
    size_t n_vars;
    char *var_item;            /* its own "NAME=file" (owned), or NULL */
    char *results;             /* --results for its run, or NULL */
    uf_workflow *wf;           /* loaded */
    size_t first;              /* its first stage in the merged workflow */
    /* after the batch */
    const char *status;        /* "ok", "failed", "cancelled" */
    char error[UF_FAILURE_MAX];
    double wall_s, cpu_s;
    size_t n_ran, n_cached, n_failed, n_skipped;
} uf_dataset;

typedef struct uf_batch_run {
    const uf_batch_opts *o;
    const uf_registry *reg;
    uf_dataset *ds;
    size_t n;
    char *cache_dir;
    uf_cache *c;
    uf_workflow merged;        /* stages of all datasets (see batch_plan.c); not a loaded workflow */
    uf_stage_result *res;      /* parallel to merged.stages */
    double *expect_s, *priority, *mem_mb;
    int jobs;
    double mem_budget_mb;
    double t0;                 /* monotonic start */
} uf_batch_run;

/* batch_plan.c: the merged workflow, expected times, priorities, memory needs. */
int uf_batch_merge(uf_batch_run *b, uf_error *err);
void uf_batch_merge_free(uf_batch_run *b);
int uf_batch_schedule(uf_batch_run *b, uf_error *err);
/* Records what the stages that ran took (for the next batch's priorities). */
void uf_batch_record_times(uf_batch_run *b);
/* The dataset a merged stage belongs to. */
size_t uf_batch_dataset_of(const uf_batch_run *b, size_t merged_index);
/* The progress line's summary: "datasets 3 done, 2 running, 1 failed, 14 left; ETA 1m20s". */
void uf_batch_summary(void *ctx, char *buf, size_t n);

/* batch_table.c */
void uf_batch_tally(uf_batch_run *b);
int uf_batch_write_table(uf_batch_run *b, uf_error *err);

/* slurm.c: runs the merged workflow's stages as Slurm jobs (the executor of uf_batch with
 * --executor slurm); the contract of uf_exec_run. */
int uf_slurm_run(uf_batch_run *b, const uf_exec_opts *eo, uf_error *err);

#endif
