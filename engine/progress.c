/* engine/progress.c: per-stage lines and the live bar (see progress.h).
 *
 * The bar line is "  [#########.........]  45%  cmcf  |  [###......]  12%  uv", drawn
 * with a carriage return and an erase-to-end-of-line, so it never scrolls. */
#include "engine/progress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/error.h"
#include "engine/clock.h"

void uf_progress_init(uf_progress_sink *p, FILE *f, int tty) {
    memset(p, 0, sizeof *p);
    p->f = f;
    p->tty = f && (tty < 0 ? isatty(fileno(f)) : tty);
}

int uf_progress_plan(uf_progress_sink *p, size_t n, const char *const *ids, const double *prev_wall, int jobs) {
    uf_progress_free(p);
    if (!p->f || !n) return 0;
    if (!(p->prev = malloc(n * sizeof *p->prev)) || uf_strmap_init(&p->ids, n) != 0) {
        free(p->prev);
        p->prev = NULL;
        return UF_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        p->prev[i] = prev_wall ? prev_wall[i] : -1;
        if (uf_strmap_put(&p->ids, ids[i], i, NULL) < 0) { uf_progress_free(p); return UF_ENOMEM; }
    }
    p->n_total = n, p->n_done = 0, p->jobs = jobs > 0 ? jobs : 1, p->planned = 1;
    p->t0 = uf_mono_now();
    return 0;
}

void uf_progress_free(uf_progress_sink *p) {
    if (!p->planned) return;
    uf_strmap_free(&p->ids);
    free(p->prev);
    p->prev = NULL;
    p->planned = 0, p->n_total = 0;
}

/* A planned stage is done: counted once. */
static void mark_done(uf_progress_sink *p, const char *id) {
    size_t i;
    if (!p->planned || !uf_strmap_get(&p->ids, id, &i) || isnan(p->prev[i])) return;
    p->prev[i] = NAN;
    p->n_done++;
}

static void clock_text(double s, char *out, size_t n) {
    long t = (long)(s + 0.5);
    if (t >= 3600) snprintf(out, n, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else snprintf(out, n, "%ld:%02ld", t / 60, t % 60);
}

void uf_progress_where(uf_progress_sink *p, char *out, size_t n, int short_form) {
    out[0] = '\0';
    if (!p->planned) return;
    double now = uf_mono_now(), left = 0;
    int known = 0, unknown = 0;
    for (size_t i = 0; i < p->n_total; i++) { /* the stages not done, less what the running ones spent */
        if (isnan(p->prev[i])) continue;
        if (p->prev[i] < 0) { unknown = 1; continue; }
        double spent = 0;
        for (int b = 0; b < p->n_bars; b++) {
            size_t k;
            if (uf_strmap_get(&p->ids, p->bars[b].id, &k) && k == i && p->bars[b].started > 0) spent = now - p->bars[b].started;
        }
        left += p->prev[i] > spent ? p->prev[i] - spent : 0;
        known = 1;
    }
    char el[32], eta[40] = "";
    clock_text(now - p->t0, el, sizeof el);
    if (known) {
        char t[32];
        clock_text(left / p->jobs, t, sizeof t);
        snprintf(eta, sizeof eta, ", ETA %s%s", t, unknown ? "+" : "");
    }
    size_t k = p->n_done < p->n_total ? p->n_done + (p->n_bars > 0) : p->n_total;
    snprintf(out, n, "[%zu/%zu, %s%s%s]", k ? k : 1, p->n_total, el, short_form ? "" : " elapsed", eta);
}

static void erase_bar(uf_progress_sink *p) {
    if (p->bar_drawn) {
        fputs("\r\033[K", p->f);
        p->bar_drawn = 0;
    }
}


static void draw_bars(uf_progress_sink *p) {
    if (!p->tty || (p->n_bars == 0 && !p->summary)) return;
    if (p->len) {
        erase_bar(p);
        uf_progress_flush(p);
    }
    fputs("\r", p->f);
    if (p->summary) { /* a batch: its datasets' line (engine/batch.h) */
        char sum[256] = "";
        p->summary(p->summary_ctx, sum, sizeof sum);
        fprintf(p->f, "  %s", sum);
    } else if (p->planned) {
        char w[96];
        uf_progress_where(p, w, sizeof w, 1);
        fprintf(p->f, "  %s", w);
    }
    for (int i = 0; i < p->n_bars; i++) {
        int width = p->n_bars > 2 ? 10 : 24, fill = (int)(p->bars[i].fraction * width + 0.5);
        fprintf(p->f, "%s  [", i ? "  |" : "");
        for (int k = 0; k < width; k++) fputc(k < fill ? '#' : '.', p->f);
        fprintf(p->f, "] %3.0f%%  %s", 100.0 * p->bars[i].fraction, p->bars[i].id);
        if (p->bars[i].n_iter > 0) fprintf(p->f, " %ld/%ld", p->bars[i].iter, p->bars[i].n_iter);
        if (p->bars[i].phase[0]) fprintf(p->f, " %s", p->bars[i].phase);
    }
    fputs("\033[K", p->f);
    fflush(p->f);
    p->bar_drawn = 1;
    p->last_draw = uf_mono_now();
}

static void remove_bar(uf_progress_sink *p, const char *id) {
    for (int i = 0; i < p->n_bars; i++)
        if (strcmp(p->bars[i].id, id) == 0) {
            memmove(&p->bars[i], &p->bars[i + 1], (size_t)(p->n_bars - i - 1) * sizeof p->bars[0]);
            p->n_bars--;
            return;
        }
}

void uf_progress_flush(uf_progress_sink *p) {
    if (!p->f || !p->len) return;
    fwrite(p->buf, 1, p->len, p->f);
    fflush(p->f);
    p->len = 0;
}

/* Appends a line; `now` writes at once (with the bar redrawn), else when the buffer fills. */
static void line(uf_progress_sink *p, const char *id, const char *text, int now) {
    if (!p->f) return;
    size_t n = strlen(text);
    if (p->len + n > sizeof p->buf) uf_progress_flush(p);
    if (n <= sizeof p->buf) {
        memcpy(p->buf + p->len, text, n);
        p->len += n;
    }
    remove_bar(p, id);
    if (!now && !p->tty) return;
    erase_bar(p);
    uf_progress_flush(p);
    draw_bars(p);
}

/* Appends n bytes of s at t[*at], keeping room for the NUL in cap (cut, as snprintf would). */
static void cat(char *t, size_t cap, size_t *at, const char *s, size_t n) {
    if (n > cap - 1 - *at) n = cap - 1 - *at;
    memcpy(t + *at, s, n);
    *at += n;
    t[*at] = '\0';
}

void uf_progress_cached(uf_progress_sink *p, const char *id, const char *stage) {
    mark_done(p, id);
    char t[512]; /* "  cached  <id> (<stage>)\n", one per hit: no snprintf (1 us each) */
    size_t at = 0;
    cat(t, sizeof t, &at, "  cached  ", 10);
    cat(t, sizeof t, &at, id, strlen(id));
    cat(t, sizeof t, &at, " (", 2);
    cat(t, sizeof t, &at, stage, strlen(stage));
    cat(t, sizeof t, &at, ")\n", 2);
    line(p, id, t, 0);
}

/* "  [5/34, 0:14 elapsed, ETA 1:02]" after a stage finished ("" without a plan) */
static void where_tail(uf_progress_sink *p, const char *id, char *out, size_t n) {
    out[0] = '\0';
    if (!p->planned) return;
    remove_bar(p, id); /* done: its time no longer counts as running */
    char w[96];
    uf_progress_where(p, w, sizeof w, 0);
    snprintf(out, n, "  %s", w);
}

void uf_progress_ran(uf_progress_sink *p, const char *id, const char *stage, double seconds) {
    char t[700], w[128];
    mark_done(p, id);
    where_tail(p, id, w, sizeof w);
    snprintf(t, sizeof t, "  ran     %s (%s) in %.2f s%s\n", id, stage, seconds, w);
    line(p, id, t, 1);
}

void uf_progress_failed(uf_progress_sink *p, const char *id, const char *reason) {
    char t[1200];
    mark_done(p, id); /* its line stays the reason alone */
    snprintf(t, sizeof t, "  FAILED  %s: %s\n", id, reason);
    line(p, id, t, 1);
}

void uf_progress_skipped(uf_progress_sink *p, const char *id, const char *reason) {
    mark_done(p, id);
    char t[1024];
    snprintf(t, sizeof t, "  skipped %s: %s\n", id, reason);
    line(p, id, t, 1);
}

void uf_progress_explain(uf_progress_sink *p, const char *id, const char *reason) {
    char t[1024];
    snprintf(t, sizeof t, "  explain %s: %s\n", id, reason);
    line(p, id, t, 1);
}

void uf_progress_warning(uf_progress_sink *p, const char *id, const char *text) {
    char t[1200];
    snprintf(t, sizeof t, "  warning %s: %s\n", id, text);
    line(p, id, t, 1);
}

void uf_progress_started(uf_progress_sink *p, const char *id) {
    uf_progress_flush(p); /* a stage that takes a while: show what came before it */
    if (p->planned && p->tty) uf_progress_step(p, id, 0, 0, 0, NULL); /* its bar, from its start */
    else if (p->summary && p->f) draw_bars(p);
}

void uf_progress_update(uf_progress_sink *p, const char *id, double fraction) {
    uf_progress_step(p, id, fraction, 0, 0, NULL);
}

void uf_progress_step(uf_progress_sink *p, const char *id, double fraction, long iter, long n_iter, const char *phase) {
    if (!p->f || !p->tty) return;
    int i = 0;
    for (; i < p->n_bars; i++)
        if (strcmp(p->bars[i].id, id) == 0) break;
    if (i == p->n_bars) {
        if (p->n_bars == UF_PROGRESS_MAX_BARS) return;
        snprintf(p->bars[i].id, sizeof p->bars[i].id, "%s", id);
        p->bars[i].started = uf_mono_now();
        p->bars[i].n_iter = 0, p->bars[i].phase[0] = '\0';
        p->n_bars++;
    }
    p->bars[i].fraction = fraction < 0 ? 0 : fraction > 1 ? 1 : fraction;
    if (n_iter > 0) p->bars[i].iter = iter, p->bars[i].n_iter = n_iter;
    if (phase) snprintf(p->bars[i].phase, sizeof p->bars[i].phase, "%s", phase);
    if (uf_mono_now() - p->last_draw >= 0.1 || fraction >= 1.0) draw_bars(p);
}

void uf_progress_end(uf_progress_sink *p) {
    uf_progress_free(p);
    if (!p->f) return;
    erase_bar(p);
    uf_progress_flush(p);
    p->n_bars = 0;
    fflush(p->f);
}
