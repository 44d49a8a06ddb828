/* engine/exec_child.h: a stage running in a child process (internal to the executor).
 *
 * uf_child_start makes a private folder under the cache's tmp/ holding the output names
 * (absent until the stage writes them), the result file and a scratch folder, opens the progress pipe and
 * forks.  The child keeps SIGINT/SIGTERM blocked (uf_cancelled reads them as pending),
 * dies with the engine (PR_SET_PDEATHSIG), closes every inherited descriptor but the
 * pipe, runs the stage and writes its result file.  uf_child_finish turns the wait status,
 * the rusage and the result file into the stage's outcome: outputs moved into the store and
 * the action recorded before the key's lock (ch->lock_fd, taken by the caller) is released. */
#ifndef UF_ENGINE_EXEC_CHILD_H
#define UF_ENGINE_EXEC_CHILD_H

#include <signal.h>
#include <stddef.h>
#include <sys/resource.h>
#include <sys/types.h>

#include "engine/exec.h"

typedef struct uf_child {
    pid_t pid;           /* 0: free slot */
    size_t stage;
    int pipe_fd, lock_fd;
    double start, deadline; /* monotonic seconds; deadline 0 = none */
    int timed_out;
    char *dir;           /* private folder under the cache's tmp/, removed afterwards */
    char *result_path, *scratch;
    char **out_tmp;      /* per output of the stage definition */
    char pbuf[1024];     /* the pipe's unfinished line: progress ("0.25") or "!<why>" */
    size_t plen;
    char why[UF_FAILURE_MAX]; /* what the child said before exiting 124 (no result file) */
} uf_child;

int uf_child_start(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, size_t i,
                   const uf_exec_opts *o, uf_child *ch, int sfd, const sigset_t *blocked, uf_error *err);
/* Records a reaped child (status and ru from wait4) and frees the slot; returns 0, or
 * UF_ENOSPC when the store is full (the stage is failed either way). */
int uf_child_finish(uf_cache *c, const uf_workflow *wf, uf_stage_result *res, uf_child *ch, int status,
                    const struct rusage *ru, int cancelling, const uf_exec_opts *o, uf_error *err);
void uf_child_free(uf_child *ch, size_t n_outputs);
void uf_child_read_progress(const uf_workflow *wf, uf_child *ch, const uf_exec_opts *o);
/* The first line of uf_error_format, with the hint in parentheses. */
void uf_error_one_line(const uf_error *e, char *out, size_t n);

#endif
