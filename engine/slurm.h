/* engine/slurm.h: the Slurm executor (`--executor slurm` for run and batch).
 *
 * Every stage that must run is a Slurm job.  The engine first decides what is cached (as a
 * dry run would); then each stage id of the workflow that must run somewhere becomes one
 * submission: a job array whose task i is dataset i (a plain job for a single dataset),
 * chained to the arrays of the stages it reads from with --dependency=aftercorr:<id> (a
 * task starts when the same dataset's upstream task succeeded; afterok:<id> for plain jobs)
 * and --kill-on-invalid-dep=yes, so a failed task cancels what depends on it in its dataset
 * only and a 100-cell batch is one submission per stage.  A job runs
 *     unwrapflow _job <cache>/slurm/<run>/desc/<stage>.<task>.json
 * which loads the dataset's workflow exactly as the engine did, checks the cache (a hit
 * exits at once), computes the stage under the key's lock (and any ancestor the cache lost),
 * writes outputs and action into the cache and its status file (slurm_job.c).
 *
 * The engine polls the states of all its jobs with one squeue call every --slurm-poll
 * seconds; a task gone from the queue is looked up in its status file, then in sacct, then
 * in `scontrol show job` (accounting may be off); a failed task's log tail is shown.
 * SIGINT/SIGTERM cancels exactly the job ids this engine submitted (scancel), waits for them
 * to leave the queue, and publishes what finished.  Afterwards every stage is decided again
 * from the cache, so publishing and the provenance are those of a local run (the same
 * bytes and hashes), with "executor": {"name": "slurm", "job_id", "node"} per stage that ran.
 *
 * The cache must be on a file system every node sees, with working flock(2) across hosts
 * (docs/batch-and-slurm.md: NFSv3 with lockd and NFSv4, Lustre with -o flock, GPFS, CephFS,
 * BeeGFS with global file locks).
 */
#ifndef UF_ENGINE_SLURM_H
#define UF_ENGINE_SLURM_H

#include <stddef.h>

#include "base/error.h"
#include "engine/registry.h"
#include "engine/versions.h"

/* The job's side: runs the stage that DESCRIPTION names; returns the process exit status
 * (0: the stage ran or hit; 1: it failed or was cancelled; 2: a bad description). */
int uf_slurm_job_main(const char *desc_path, const uf_registry *reg, const uf_lib_versions *libs);

/* ---- commands (slurm_cmd.c) ---- */
/* Runs argv[0] (looked up on PATH) with stdin from /dev/null and every signal unblocked;
 * its stdout into *out and stderr into *errout (NUL-terminated, caller frees; either may be
 * NULL to drop it).  Returns the exit status, 128+signal, or -1 when it cannot start. */
int uf_slurm_cmd(const char *const *argv, char **out, char **errout);
/* 1 when `name` is an executable on PATH. */
int uf_slurm_have(const char *name);

#endif
