/* engine/slurm_internal.h: the Slurm executor's state, shared by slurm.c (plan, decide) and
 * slurm_loop.c (submit, poll, cancel). */
#ifndef UF_ENGINE_SLURM_INTERNAL_H
#define UF_ENGINE_SLURM_INTERNAL_H

#include <stddef.h>

#include "engine/batch_internal.h"
#include "engine/resources.h"

enum { T_WAIT = 0, T_QUEUED, T_OK, T_FAILED, T_DROPPED, T_CANCELLED };

struct sl_group;

typedef struct sl_task {
    size_t ds, m;             /* dataset, merged stage */
    struct sl_group *group;
    int state;                /* T_* */
    int running, ran;         /* seen RUNNING; the job computed it (not a hit) */
    char job[48];             /* "12_3" or "12" */
    char node[64];
    char reason[256];
    char failure[UF_FAILURE_MAX];
} sl_task;

typedef struct sl_group {
    const char *id, *stage;   /* stage id (the same in every dataset), stage name */
    sl_task *tasks;
    size_t n_tasks;
    size_t *ups, n_ups;       /* groups it reads from */
    uf_resources res;
    long job_id;              /* 0: not submitted */
    int submitted, finished;
} sl_group;

typedef struct sl_run {
    uf_batch_run *b;
    const uf_exec_opts *eo;
    sl_group *groups;
    size_t n_groups;
    sl_task **task_of;        /* per merged stage: its task, or NULL */
    char *dir, *cache_abs, *cwd;
    int sfd;
    int cancelled, cancel_sig, any_failed;
    int sacct_off;            /* sacct answered "accounting disabled": not asked again */
    size_t submissions, tasks_submitted;
} sl_run;

/* slurm_loop.c: submits the groups as their upstream groups are submitted (within
 * --slurm-max-jobs), polls until every task ended, cancels on SIGINT/SIGTERM/SIGHUP. */
int sl_loop(sl_run *S, uf_error *err);

#endif
