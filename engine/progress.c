/* engine/progress.c: per-stage lines and the live bar (see progress.h).
 *
 * The bar line is "  [#########.........]  45%  cmcf  |  [###......]  12%  uv", drawn
 * with a carriage return and an erase-to-end-of-line, so it never scrolls. */
#include "engine/progress.h"

#include <string.h>
#include <unistd.h>

#include "engine/clock.h"

void uf_progress_init(uf_progress_sink *p, FILE *f, int tty) {
    memset(p, 0, sizeof *p);
    p->f = f;
    p->tty = f && (tty < 0 ? isatty(fileno(f)) : tty);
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
    if (p->summary) {
        char sum[256] = "";
        p->summary(p->summary_ctx, sum, sizeof sum);
        fprintf(p->f, "  %s", sum);
    }
    for (int i = 0; i < p->n_bars; i++) {
        int width = p->n_bars > 2 ? 10 : 24, fill = (int)(p->bars[i].fraction * width + 0.5);
        fprintf(p->f, "%s  [", i ? "  |" : "");
        for (int k = 0; k < width; k++) fputc(k < fill ? '#' : '.', p->f);
        fprintf(p->f, "] %3.0f%%  %s", 100.0 * p->bars[i].fraction, p->bars[i].id);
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
    char t[512]; /* "  cached  <id> (<stage>)\n", one per hit: no snprintf (1 us each) */
    size_t at = 0;
    cat(t, sizeof t, &at, "  cached  ", 10);
    cat(t, sizeof t, &at, id, strlen(id));
    cat(t, sizeof t, &at, " (", 2);
    cat(t, sizeof t, &at, stage, strlen(stage));
    cat(t, sizeof t, &at, ")\n", 2);
    line(p, id, t, 0);
}

void uf_progress_ran(uf_progress_sink *p, const char *id, const char *stage, double seconds) {
    char t[512];
    snprintf(t, sizeof t, "  ran     %s (%s) in %.2f s\n", id, stage, seconds);
    line(p, id, t, 1);
}

void uf_progress_failed(uf_progress_sink *p, const char *id, const char *reason) {
    char t[1024];
    snprintf(t, sizeof t, "  FAILED  %s: %s\n", id, reason);
    line(p, id, t, 1);
}

void uf_progress_skipped(uf_progress_sink *p, const char *id, const char *reason) {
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
    (void)id;
    uf_progress_flush(p); /* a stage that takes a while: show what came before it */
    if (p->summary && p->f) draw_bars(p);
}

void uf_progress_update(uf_progress_sink *p, const char *id, double fraction) {
    if (!p->f || !p->tty) return;
    int i = 0;
    for (; i < p->n_bars; i++)
        if (strcmp(p->bars[i].id, id) == 0) break;
    if (i == p->n_bars) {
        if (p->n_bars == UF_PROGRESS_MAX_BARS) return;
        snprintf(p->bars[i].id, sizeof p->bars[i].id, "%s", id);
        p->n_bars++;
    }
    p->bars[i].fraction = fraction < 0 ? 0 : fraction > 1 ? 1 : fraction;
    if (uf_mono_now() - p->last_draw >= 0.1 || fraction >= 1.0) draw_bars(p);
}

void uf_progress_end(uf_progress_sink *p) {
    if (!p->f) return;
    erase_bar(p);
    uf_progress_flush(p);
    p->n_bars = 0;
    fflush(p->f);
}
