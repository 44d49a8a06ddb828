/* engine/prefetch.h: a helper thread that asks the file system, ahead of time, what a run
 * is about to ask it.
 *
 * A no-op rerun of a big workflow is mostly two system calls per stage: is each cached
 * output object still in the store (faccessat), and is each published copy still the one
 * the engine wrote (fstatat).  Neither question depends on the workflow model, only on the
 * previous run's plan state, and that state's name depends only on the workflow file's
 * path (planstate.h).  So while the main thread parses the workflow, this thread reads the
 * plan state, looks up every object it lists, and then, once the main thread has said where
 * the results folder is, stats every published copy it lists.  On a machine with a second
 * core that takes those calls off the critical path (bench/engine_bench.c measures it).
 *
 * What an answer is worth:
 * - an object seen present is trusted: the thread looks only while it holds the cache's
 *   shared lock, which it keeps until uf_prefetch_stop, so gc (which takes the lock
 *   exclusively) cannot have removed it, and nothing else removes objects;
 * - an object seen absent, or not reached yet, is "not known": the asker looks itself;
 * - a stat of a published copy is a snapshot of the moment it was taken: the caller uses it
 *   only when no stage ran in between (run.c), i.e. when the run took a moment.
 * A question the thread has not reached, or is answering at that instant, the asker answers
 * itself: nobody ever waits for the thread.  The thread asks from the last question back,
 * so the two meet once, in the middle.
 *
 * Threads: the helper blocks every signal (the run takes SIGINT, SIGTERM and SIGCHLD
 * through a signalfd in the main thread), and uf_prefetch_quiesce must be called before the
 * process forks (a child of a two-threaded process inherits one thread and whatever lock
 * the other held).  All functions are called from one thread, the main one.
 * Ownership: uf_prefetch_start returns a handle that uf_prefetch_stop ends (NULL accepted);
 * the plan state belongs to the handle and is borrowed through uf_prefetch_state.
 */
#ifndef UF_ENGINE_PREFETCH_H
#define UF_ENGINE_PREFETCH_H

#include <sys/stat.h>

#include "engine/hash.h"
#include "engine/planstate.h"

typedef struct uf_prefetch uf_prefetch;

/* 1 when the plan state is big enough (64 KiB: some hundred stages) for a thread to pay:
 * a thread and its malloc arena cost about 0.7 ms, a small workflow's whole rerun 8 ms. */
int uf_prefetch_worth(const char *cache_dir, const char *state_name);
/* Starts the thread on the cache folder cache_dir (which may not exist yet: then there is
 * nothing to look up) and the plan state name (uf_pstate_name).  NULL when no thread could
 * be started; the run then does everything itself. */
uf_prefetch *uf_prefetch_start(const char *cache_dir, const char *state_name);
/* The plan state, once the thread has read it (waits for that); NULL when it ran out of
 * memory (then load it yourself) or p is NULL. */
const uf_pstate *uf_prefetch_state(uf_prefetch *p);
/* Lets the thread stat the published copies, relative to results_dir (copied). */
void uf_prefetch_results_dir(uf_prefetch *p, const char *results_dir);
/* For uf_cache_set_known: 1 when object h was seen present, else 0.  Only after
 * uf_prefetch_state has returned. */
int uf_prefetch_known(void *p, const uf_hash *h);
/* The published copy rel (relative to the results folder): 1 with *sb's st_dev, st_ino,
 * st_size, st_mtim and st_mode filled, -1 when lstat-like lookup failed (no such file),
 * 0 when not known (stat it yourself).  Only after uf_prefetch_state has returned. */
int uf_prefetch_stat(uf_prefetch *p, const char *rel, struct stat *sb);
/* Waits for the thread to ask everything it can (a results folder must have been given,
 * or it waits for one forever), then joins it.  For tests; idempotent. */
void uf_prefetch_finish(uf_prefetch *p);
/* Stops and joins the thread; the answers it found stay available.  Idempotent. */
void uf_prefetch_quiesce(uf_prefetch *p);
/* Quiesces, releases the lock and frees everything, the plan state included. */
void uf_prefetch_stop(uf_prefetch *p);

#endif
