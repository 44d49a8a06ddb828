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
 */
#ifndef UF_ENGINE_PROGRESS_H
#define UF_ENGINE_PROGRESS_H

#include <stdio.h>

enum { UF_PROGRESS_MAX_BARS = 8 };

typedef struct uf_progress_sink {
    FILE *f;          /* borrowed; NULL = silent */
    int tty;          /* draw live bars */
    int bar_drawn;    /* a bar line is on screen */
    double last_draw; /* monotonic seconds */
    struct { char id[64]; double fraction; } bars[UF_PROGRESS_MAX_BARS];
    int n_bars;
    char buf[8192];   /* lines not yet written: cached lines batch into few writes */
    size_t len;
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
/* A stage's progress (0..1); shown only on a terminal. */
void uf_progress_update(uf_progress_sink *p, const char *id, double fraction);
/* Writes the batched lines (done by every function but _cached; call before anything else
 * writes to the stream). */
void uf_progress_flush(uf_progress_sink *p);
/* Erases the bar and flushes (call before anything else writes to the stream). */
void uf_progress_end(uf_progress_sink *p);

#endif
