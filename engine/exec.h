/* engine/exec.h: the local executor — plans and runs a loaded workflow on a cache.
 *
 * Stages are taken in the workflow's topological order.  A stage is decided as soon as
 * every stage it reads from has its outputs: its key is computed (plan.h) and looked up;
 * a hit restores outputs and metrics without running anything; a miss takes the key's
 * lock (another process computing the same key makes this one wait, then hit), runs the
 * stage in a fork()ed child, hashes the outputs into the store and records the action
 * before the lock is released.  Up to `jobs` children run at once.
 *
 * A child that exits non-zero, is killed by a signal (segfault, abort, OOM kill), exceeds
 * its stage's `timeout` (then SIGKILL) or does not write a required output fails that
 * stage only: stages downstream of it are skipped, independent ones go on, finished ones
 * stay cached.  SIGINT/SIGTERM to the engine cancels: children get SIGTERM (then SIGKILL
 * after a grace period), nothing new starts, and what finished stays cached.
 */
#ifndef UF_ENGINE_EXEC_H
#define UF_ENGINE_EXEC_H

#include <stddef.h>

#include "engine/cache.h"
#include "base/error.h"
#include "engine/hash.h"
#include "engine/progress.h"
#include "engine/registry.h"
#include "engine/workflow.h"

struct cJSON;

typedef enum uf_outcome {
    UF_OUT_PENDING = 0,   /* not decided (not needed by the targets, or not reached) */
    UF_OUT_CACHED,        /* hit: outputs restored */
    UF_OUT_RAN,           /* executed and recorded */
    UF_OUT_FAILED,        /* executed and failed (failure says why) */
    UF_OUT_SKIPPED,       /* an upstream stage failed or the run was cancelled */
    UF_OUT_WOULD_RUN,     /* dry run: a miss whose key is known (reason says why) */
    UF_OUT_WOULD_MAYBE    /* dry run: downstream of a would-run stage; key not known yet */
} uf_outcome;

/* The text buffers of a result live in blocks apart from the results, touched (so paged
 * in) only for the stages that miss or fail: 1.3 KB a stage would otherwise cost a 5000-
 * stage no-op rerun 1600 page faults, and a fault costs 25-45 us on this VM. */
enum { UF_REASON_MAX = 512, UF_FAILURE_MAX = 768 };

/* What happened to one stage; parallel to wf->stages.  Owned by uf_exec_results_free. */
typedef struct uf_stage_result {
    uf_outcome outcome;
    int needed;               /* in the targets' closure (all stages without --target) */
    int forced;               /* --force / --force-all */
    int key_known;
    uf_hash key;
    uf_hash *in_hashes;       /* st->n_inputs */
    uf_hash *file_hashes;     /* st->n_file_params */
    size_t n_outputs;         /* of the stage definition */
    uf_hash *out_hashes;      /* n_outputs */
    unsigned char *out_present;
    char **published;         /* n_outputs: path relative to the results folder, or NULL */
    char *reason;             /* why it ran or would run (UF_REASON_MAX bytes, in a block of its own) */
    char *failure;            /* why it failed or was skipped (UF_FAILURE_MAX bytes, likewise) */
    int bad_input;            /* failed with UF_EBADINPUT: an input file to change (exit 2) */
    struct cJSON *metrics;    /* object, owned; NULL on a hit restored from the plan state, */
    struct cJSON *warnings;   /* array, owned;  which leaves them as text instead: */
    const char *metrics_json, *warnings_json; /* compact JSON (not NUL-terminated), borrowed from
                                 the plan state; parsed one stage at a time when the provenance
                                 is written, so 5000 hits grow the heap by nothing */
    size_t metrics_len, warnings_len;
    char start[32];           /* UTC ISO 8601 of the computation (from the action on hits) */
    double wall_s, cpu_s;     /* of the computation */
    long peak_rss_kb;         /* ru_maxrss of the child */
    char *agent;              /* the person who ran the computation, as compact JSON (the `metadata:`
                                 block's agent of the run that computed it; from the action or the
                                 plan state on hits); owned, NULL when not known */
    struct cJSON *executor;   /* where it ran when not here (a Slurm job: {"job_id", "node", ...});
                                 owned, NULL for the local executor */
} uf_stage_result;

typedef struct uf_exec_opts {
    int jobs;                       /* ≥ 1 */
    int dry_run;                    /* decide what would run; run nothing */
    int explain;                    /* print each miss's reason */
    const struct uf_pstate *prev_state; /* the previous run's plan state (planstate.h); may be NULL */
    const uf_registry *reg;         /* for output formats (canonical extensions) */
    uf_progress_sink *progress;          /* may be NULL */
    double cancel_grace;            /* seconds between SIGTERM and SIGKILL on cancel (0: 2 s) */
    void (*before_fork)(void *ctx); /* called before each stage's fork (may be NULL): the run */
    void *before_fork_ctx;          /* stops its other thread there (prefetch.h) */
    int heap_tuned;                 /* children call uf_heap_restore (heap.h) */
    /* scheduling (engine/batch.h sets them; NULL/0: file order, no memory limit) */
    const double *priority;         /* per stage: among stages waiting for a slot, the highest starts first */
    const double *mem_mb;           /* per stage: its memory need in MB (0: not counted) */
    double mem_budget_mb;           /* > 0: a stage starts only while the needs of the running ones and
                                       its own fit in it (one that alone exceeds it runs alone) */
} uf_exec_opts;

/* Allocates the results for wf (all PENDING, needed = 1); NULL when out of memory. */
uf_stage_result *uf_exec_results_new(const uf_workflow *wf);
void uf_exec_results_free(uf_stage_result *res, size_t n);

/* Marks `needed` from targets (stage ids; all stages when n == 0) and `forced`;
 * an unknown id is UF_EINVAL with a hint. */
int uf_exec_select(const uf_workflow *wf, uf_stage_result *res, const char *const *targets,
                   size_t n_targets, const char *const *forces, size_t n_forces, int force_all,
                   uf_error *err);

/* Decides and runs every needed stage.  Returns 0 when all succeeded, UF_ESTAGE when one
 * or more stages failed (each result says why), UF_ECANCEL when cancelled, or another
 * negative status for an engine error (cache unreadable, out of memory). */
int uf_exec_run(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, const uf_exec_opts *o,
                uf_error *err);

/* Prints each of r's warnings (its cJSON array, or the plan state's text) as a line of
 * o->progress after the stage's own line; nothing on a dry run. */
void uf_exec_say_warnings(const uf_exec_opts *o, const char *id, const uf_stage_result *r);

/* "SIGSEGV" for 11, "signal 42" style fallback written into buf otherwise. */
const char *uf_signal_name(int sig, char *buf, size_t n);

#endif
