/* engine/progress.h: the engine's lines on stderr while a workflow runs.
 *
 *     "  cached  surface (read_mesh)"
 *     "  ran     surface (read_mesh) in 0.12 s"
 *     "  FAILED  cmcf: killed by signal 11 (SIGSEGV)"
 *     "  skipped uv: upstream 'cmcf' failed"
 *     "  warning cmcf: the flow went non-finite at iteration 2"   (each warning of a stage
 *                                                                 that ran or hit)
 *     "  explain cmcf: param 'delta' changed 1e-4 → 5e-4"      (with --explain)
 *
 * When the stream is a terminal, stages that call uf_progress get a live bar on the last
 * line, redrawn at most ten times a second and erased before each line above; otherwise
 * only the plain lines are written.  The stream is borrowed (the CLI passes stderr).
 *
 * Given the plan (uf_progress_plan), the lines of stages that ran end with where the run is,
 * and the bar starts with it:
 *     "  ran     cmcf (conformalized_mean_curvature_flow) in 12.81 s  [5/34, 0:14 elapsed, ETA 1:02]"
 * k of N counts the stages done (hit, ran, failed or skipped) of those the run needs; the
 * ETA is what the previous computations of the stages not yet done took (the plan state's
 * wall times, by stage id), less what the running ones have already spent, over the jobs;
 * "ETA 1:02+" when some stage has no previous time, none when no stage has one.  A stage
 * that reports its iterations (uf_progress_iterations, stage.h) shows them on the bar:
 *     "  [5/34, 0:14, ETA 1:02]  [######......]  23%  cmcf 12/50 cMCF"
 */
#ifndef UF_ENGINE_PROGRESS_H
#define UF_ENGINE_PROGRESS_H

#include <stdio.h>

#include "engine/strmap.h"

enum { UF_PROGRESS_MAX_BARS = 8 };

typedef struct uf_progress_sink {
    FILE *f;          /* borrowed; NULL = silent */
    int tty;          /* draw live bars */
    int bar_drawn;    /* a bar line is on screen */
    double last_draw; /* monotonic seconds */
    struct { char id[64]; double fraction, started; long iter, n_iter; char phase[32]; } bars[UF_PROGRESS_MAX_BARS];
    int n_bars;
    char buf[8192];   /* lines not yet written: cached lines batch into few writes */
    size_t len;
    /* the plan (uf_progress_plan; n_total 0 without one) */
    size_t n_total, n_done;
    int jobs, planned;
    double t0;            /* monotonic seconds at the plan */
    uf_strmap ids;        /* id → index into prev (keys borrowed from the workflow) */
    double *prev;         /* per planned stage: its previous wall time, < 0 unknown, NaN once done */
    /* optional, set after init (engine/batch.h): on a terminal, the live line starts with
     * what summary(summary_ctx, ...) writes ("datasets 3 done, 2 running ...; ETA 1m20s") */
    void (*summary)(void *ctx, char *buf, size_t n);
    void *summary_ctx;
} uf_progress_sink;

/* tty: 1 / 0, or -1 to ask isatty() of the stream. */
void uf_progress_init(uf_progress_sink *p, FILE *f, int tty);
void uf_progress_cached(uf_progress_sink *p, const char *id, const char *stage);
void uf_progress_started(uf_progress_sink *p, const char *id);
void uf_progress_ran(uf_progress_sink *p, const char *id, const char *stage, double seconds);
void uf_progress_failed(uf_progress_sink *p, const char *id, const char *reason);
void uf_progress_skipped(uf_progress_sink *p, const char *id, const char *reason);
void uf_progress_explain(uf_progress_sink *p, const char *id, const char *reason);
void uf_progress_warning(uf_progress_sink *p, const char *id, const char *text);
/* The stages the run needs (ids borrowed until uf_progress_free), with their previous wall
 * times (< 0: unknown), and the jobs at once; 0 or UF_ENOMEM (then no counter is shown). */
int uf_progress_plan(uf_progress_sink *p, size_t n, const char *const *ids, const double *prev_wall, int jobs);
/* Frees the plan (accepts a sink without one). */
void uf_progress_free(uf_progress_sink *p);
/* A stage's progress (0..1); shown only on a terminal.  The _step form carries the
 * iteration (iter of n_iter, n_iter 0 when not known) and the phase (may be NULL). */
void uf_progress_update(uf_progress_sink *p, const char *id, double fraction);
void uf_progress_step(uf_progress_sink *p, const char *id, double fraction, long iter, long n_iter, const char *phase);
/* "[5/34, 0:14 elapsed, ETA 1:02]" into out ("" without a plan). */
void uf_progress_where(uf_progress_sink *p, char *out, size_t n, int short_form);
/* Writes the batched lines (done by every function but _cached; call before anything else
 * writes to the stream). */
void uf_progress_flush(uf_progress_sink *p);
/* Erases the bar and flushes (call before anything else writes to the stream). */
void uf_progress_end(uf_progress_sink *p);

#endif
