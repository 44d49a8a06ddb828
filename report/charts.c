/* report/charts.c: the line chart, the histogram and the bar chart, and the canvas and
 * axes they share (see charts.h, chart_draw.h). */
#include "report/charts.h"

#include <cairo-svg.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/chart_draw.h"

/* ---- the canvas ---- */

static cairo_status_t mem_write(void *closure, const unsigned char *data, unsigned int len) {
    cd_canvas *c = closure;
    if (c->n + len > c->cap) {
        size_t cap = (c->cap ? 2 * c->cap : 65536) + len;
        unsigned char *p = realloc(c->p, cap);
        if (!p) return c->failed = 1, CAIRO_STATUS_NO_MEMORY;
        c->p = p, c->cap = cap;
    }
    memcpy(c->p + c->n, data, len);
    c->n += len;
    return CAIRO_STATUS_SUCCESS;
}

int cd_begin(cd_canvas *c, int w, int h, uf_error *err) {
    memset(c, 0, sizeof *c);
    c->width = w, c->height = h;
    c->s = cairo_svg_surface_create_for_stream(mem_write, c, w, h);
    c->cr = cairo_create(c->s);
    if (cairo_surface_status(c->s) || cairo_status(c->cr)) {
        cairo_destroy(c->cr);
        cairo_surface_destroy(c->s);
        return UF_ERR(err, UF_ENOMEM, NULL, "cannot make a %d x %d drawing", w, h);
    }
    cairo_set_source_rgb(c->cr, 1, 1, 1);
    cairo_paint(c->cr);
    cairo_select_font_face(c->cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    return 0;
}

int cd_end(cd_canvas *c, ch_svg *out, uf_error *err) {
    cairo_status_t st = cairo_status(c->cr);
    cairo_destroy(c->cr);
    cairo_surface_finish(c->s);
    if (!st) st = cairo_surface_status(c->s);
    cairo_surface_destroy(c->s);
    memset(out, 0, sizeof *out);
    if (st || c->failed) {
        free(c->p);
        return UF_ERR(err, UF_ENOMEM, NULL, "drawing a figure failed: %s", cairo_status_to_string(st));
    }
    /* cairo numbers its surfaces per process ("surface7"): renumber by first appearance */
    unsigned char *o = malloc(c->n + 64);
    if (!o) { free(c->p); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
    static const char key[] = "surface";
    long seen[64];
    int nseen = 0;
    size_t i = 0, k = 0;
    while (i < c->n) {
        if (c->n - i > sizeof key && !memcmp(c->p + i, key, sizeof key - 1) && isdigit(c->p[i + sizeof key - 1])) {
            size_t j = i + sizeof key - 1;
            long id = 0;
            while (j < c->n && isdigit(c->p[j])) id = 10 * id + (c->p[j++] - '0');
            int s = 0;
            while (s < nseen && seen[s] != id) s++;
            if (s == nseen && nseen < 64) seen[nseen++] = id;
            k += (size_t)sprintf((char *)o + k, "%s%d", key, s + 1);
            i = j;
        } else {
            o[k++] = c->p[i++];
        }
    }
    free(c->p);
    out->data = o, out->n = k, out->width = c->width, out->height = c->height;
    return 0;
}

void cd_text(cairo_t *cr, double x, double y, const char *s, double ax, double ay) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
    cairo_show_text(cr, s);
}

double cd_text_width(cairo_t *cr, const char *s) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    return e.x_advance;
}

/* ---- axes ---- */

double cd_nice_step(double span, int target) {
    if (!(span > 0)) return 1;
    double raw = span / target, p = pow(10.0, floor(log10(raw))), f = raw / p;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

double cd_px(const cd_axes *a, double x) { return a->L + (x - a->x0) / (a->x1 - a->x0) * a->W; }

double cd_py(const cd_axes *a, double y) {
    double v = a->logy ? log10(y) : y;
    return a->T + a->H - (v - a->y0) / (a->y1 - a->y0) * a->H;
}

static void tick_label(char *buf, size_t n, double v, double step) {
    if (fabs(v) < 1e-9 * step) v = 0;
    snprintf(buf, n, "%.4g", v);
}

void cd_axes_draw(cairo_t *cr, const cd_axes *a, const char *xlabel, const char *ylabel) {
    char buf[64];
    cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
    cairo_set_line_width(cr, 0.8);
    cairo_set_font_size(cr, 10);
    double sx = cd_nice_step(a->x1 - a->x0, 6);
    for (double v = ceil(a->x0 / sx) * sx; v <= a->x1 + 1e-9 * sx; v += sx) {
        double X = cd_px(a, v);
        cairo_move_to(cr, X, a->T + a->H), cairo_line_to(cr, X, a->T + a->H + 4);
        cairo_stroke(cr);
        tick_label(buf, sizeof buf, v, sx);
        cd_text(cr, X, a->T + a->H + 7, buf, 0.5, 0.0);
    }
    if (a->logy && a->y1 - a->y0 < 1) { /* within a decade: plain values, placed on the log axis */
        double lo = pow(10, a->y0), hi = pow(10, a->y1), sy = cd_nice_step(hi - lo, 4);
        for (double v = ceil(lo / sy) * sy; v <= hi * (1 + 1e-12); v += sy) {
            double Y = a->T + a->H - (log10(v) - a->y0) / (a->y1 - a->y0) * a->H;
            cairo_move_to(cr, a->L, Y), cairo_line_to(cr, a->L - 4, Y);
            cairo_stroke(cr);
            tick_label(buf, sizeof buf, v, sy);
            cd_text(cr, a->L - 7, Y, buf, 1.0, 0.5);
        }
    } else if (a->logy) {
        for (double e = ceil(a->y0 - 1e-9); e <= a->y1 + 1e-9; e += 1) {
            double Y = a->T + a->H - (e - a->y0) / (a->y1 - a->y0) * a->H;
            cairo_move_to(cr, a->L, Y), cairo_line_to(cr, a->L - 4, Y);
            cairo_stroke(cr);
            snprintf(buf, sizeof buf, "1e%g", e);
            cd_text(cr, a->L - 7, Y, buf, 1.0, 0.5);
        }
    } else {
        double sy = cd_nice_step(a->y1 - a->y0, 5);
        for (double v = ceil(a->y0 / sy) * sy; v <= a->y1 + 1e-9 * sy; v += sy) {
            double Y = a->T + a->H - (v - a->y0) / (a->y1 - a->y0) * a->H;
            cairo_move_to(cr, a->L, Y), cairo_line_to(cr, a->L - 4, Y);
            cairo_stroke(cr);
            tick_label(buf, sizeof buf, v, sy);
            cd_text(cr, a->L - 7, Y, buf, 1.0, 0.5);
        }
    }
    cairo_rectangle(cr, a->L, a->T, a->W, a->H);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 11);
    if (xlabel) cd_text(cr, a->L + a->W / 2, a->T + a->H + 24, xlabel, 0.5, 0.0);
    if (ylabel) {
        cairo_save(cr);
        cairo_translate(cr, 14, a->T + a->H / 2);
        cairo_rotate(cr, -M_PI / 2);
        cd_text(cr, 0, 0, ylabel, 0.5, 0.5);
        cairo_restore(cr);
    }
}

static void frame(cd_axes *a, int w, int h) {
    memset(a, 0, sizeof *a);
    a->L = 64, a->T = 26, a->W = w - 64 - 16, a->H = h - 26 - 46;
}

/* a legend entry at (x, y): a short dashed or solid line and its text */
static double legend(cairo_t *cr, double x, double y, double r, double g, double b, int dashed, const char *text) {
    double dash[2] = {5, 3};
    cairo_set_source_rgb(cr, r, g, b);
    cairo_set_line_width(cr, 2);
    cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
    cairo_move_to(cr, x, y), cairo_line_to(cr, x + 18, y);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
    cairo_set_font_size(cr, 10);
    cd_text(cr, x + 22, y, text, 0.0, 0.5);
    return x + 22 + cd_text_width(cr, text) + 14;
}

/* ---- line chart ---- */

int ch_line_svg(const ch_line *c, ch_svg *out, uf_error *err) {
    cd_canvas cv;
    int rc = cd_begin(&cv, c->width, c->height, err);
    if (rc) return rc;
    cairo_t *cr = cv.cr;
    cd_axes a;
    frame(&a, c->width, c->height);
    double ymin = INFINITY, ymax = -INFINITY, xmin = INFINITY, xmax = -INFINITY;
    for (size_t k = 0; k < c->n; k++) {
        double y = c->y[k];
        if (!isfinite(y) || !isfinite(c->x[k]) || (c->logy && y <= 0)) continue;
        y = c->logy ? log10(y) : y;
        ymin = fmin(ymin, y), ymax = fmax(ymax, y), xmin = fmin(xmin, c->x[k]), xmax = fmax(xmax, c->x[k]);
    }
    if (!(ymin <= ymax)) ymin = 0, ymax = 1, xmin = 0, xmax = 1;
    double pad = ymax > ymin ? 0.06 * (ymax - ymin) : 0.5 * (fabs(ymin) + 1);
    a.y0 = ymin - pad, a.y1 = ymax + pad, a.logy = c->logy;
    if (!c->logy && ymin >= 0 && a.y0 < 0) a.y0 = 0; /* counts and sizes: no negative axis */
    a.x0 = xmin, a.x1 = xmax > xmin ? xmax : xmin + 1;
    cd_axes_draw(cr, &a, c->xlabel, c->ylabel);
    cairo_save(cr);
    cairo_rectangle(cr, a.L, a.T, a.W, a.H);
    cairo_clip(cr);
    double dash[2] = {6, 4};
    cairo_set_line_width(cr, 1.6);
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.45, 0.47, 0.5);
    for (size_t k = 0; k < c->n_marks; k++) {
        cairo_move_to(cr, cd_px(&a, c->marks[k]), a.T), cairo_line_to(cr, cd_px(&a, c->marks[k]), a.T + a.H);
        cairo_stroke(cr);
    }
    if (isfinite(c->pick)) {
        cairo_set_line_width(cr, 2.4);
        cairo_set_source_rgb(cr, 0.85, 0.33, 0.1);
        cairo_move_to(cr, cd_px(&a, c->pick), a.T), cairo_line_to(cr, cd_px(&a, c->pick), a.T + a.H);
        cairo_stroke(cr);
    }
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_source_rgb(cr, 0.08, 0.35, 0.65);
    cairo_set_line_width(cr, 1.4);
    int pen = 0;
    for (size_t k = 0; k < c->n; k++) {
        double y = c->y[k];
        if (!isfinite(y) || (c->logy && y <= 0)) { pen = 0; continue; }
        if (pen) cairo_line_to(cr, cd_px(&a, c->x[k]), cd_py(&a, y));
        else cairo_move_to(cr, cd_px(&a, c->x[k]), cd_py(&a, y));
        pen = 1;
    }
    cairo_stroke(cr);
    if (c->n <= 400)
        for (size_t k = 0; k < c->n; k++)
            if (isfinite(c->y[k]) && !(c->logy && c->y[k] <= 0)) {
                cairo_arc(cr, cd_px(&a, c->x[k]), cd_py(&a, c->y[k]), 1.8, 0, 2 * M_PI);
                cairo_fill(cr);
            }
    cairo_restore(cr);
    double lx = a.L;
    if (c->n_marks && c->marks_label) lx = legend(cr, lx, 12, 0.45, 0.47, 0.5, 1, c->marks_label);
    if (isfinite(c->pick) && c->pick_label) legend(cr, lx, 12, 0.85, 0.33, 0.1, 1, c->pick_label);
    return cd_end(&cv, out, err);
}

/* ---- histogram ---- */

int ch_hist_svg(const ch_hist *c, ch_svg *out, uf_error *err) {
    double lo = INFINITY, hi = -INFINITY;
    size_t finite = 0;
    for (size_t k = 0; k < c->n; k++)
        if (isfinite(c->v[k])) lo = fmin(lo, c->v[k]), hi = fmax(hi, c->v[k]), finite++;
    if (!finite) lo = 0, hi = 1;
    if (!(hi > lo)) lo -= 0.5, hi += 0.5;
    int nb = c->bins > 0 ? c->bins : 40;
    size_t *cnt = calloc((size_t)nb, sizeof *cnt), top = 1;
    if (!cnt) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a histogram");
    for (size_t k = 0; k < c->n; k++) {
        if (!isfinite(c->v[k])) continue;
        int b = (int)((c->v[k] - lo) / (hi - lo) * nb);
        cnt[b >= nb ? nb - 1 : b < 0 ? 0 : b]++;
    }
    for (int b = 0; b < nb; b++) top = cnt[b] > top ? cnt[b] : top;
    cd_canvas cv;
    int rc = cd_begin(&cv, c->width, c->height, err);
    if (rc) { free(cnt); return rc; }
    cairo_t *cr = cv.cr;
    cd_axes a;
    frame(&a, c->width, c->height);
    a.x0 = lo, a.x1 = hi, a.y0 = 0, a.y1 = (double)top * 1.08;
    cairo_set_source_rgb(cr, 0.35, 0.55, 0.8);
    for (int b = 0; b < nb; b++) {
        if (!cnt[b]) continue;
        double x0 = cd_px(&a, lo + (hi - lo) * b / nb), x1 = cd_px(&a, lo + (hi - lo) * (b + 1) / nb);
        cairo_rectangle(cr, x0, cd_py(&a, (double)cnt[b]), x1 - x0 - 0.5, a.T + a.H - cd_py(&a, (double)cnt[b]));
        cairo_fill(cr);
    }
    cd_axes_draw(cr, &a, c->xlabel, "faces");
    if (isfinite(c->mark) && c->mark >= lo && c->mark <= hi) {
        double dash[2] = {6, 4};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_width(cr, 2.2);
        cairo_set_source_rgb(cr, 0.85, 0.33, 0.1);
        cairo_move_to(cr, cd_px(&a, c->mark), a.T), cairo_line_to(cr, cd_px(&a, c->mark), a.T + a.H);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        if (c->mark_label) legend(cr, a.L, 12, 0.85, 0.33, 0.1, 1, c->mark_label);
    }
    char note[96];
    snprintf(note, sizeof note, "%zu faces%s", finite, finite < c->n ? " (non-finite values left out)" : "");
    cairo_set_source_rgb(cr, 0.3, 0.33, 0.37);
    cairo_set_font_size(cr, 10);
    cd_text(cr, a.L + a.W - 4, 12, note, 1.0, 0.5);
    free(cnt);
    return cd_end(&cv, out, err);
}

/* ---- bar chart ---- */

int ch_bars_svg(const ch_bars *c, ch_svg *out, uf_error *err) {
    cd_canvas cv;
    int rc = cd_begin(&cv, c->width, c->height, err);
    if (rc) return rc;
    cairo_t *cr = cv.cr;
    cd_axes a;
    frame(&a, c->width, c->height);
    a.H -= 40; /* room for the rotated labels */
    double lo = isfinite(c->ref) ? c->ref : 0, hi = lo;
    for (size_t k = 0; k < c->n; k++) if (isfinite(c->v[k])) lo = fmin(lo, c->v[k]), hi = fmax(hi, c->v[k]);
    lo = fmin(lo, 0), hi = fmax(hi, 0);
    double pad = hi > lo ? 0.1 * (hi - lo) : 1;
    a.x0 = 0, a.x1 = (double)(c->n ? c->n : 1), a.y0 = lo - (lo < 0 ? pad : 0), a.y1 = hi + pad;
    double bw = a.W / (double)(c->n ? c->n : 1);
    for (size_t k = 0; k < c->n; k++) {
        if (!isfinite(c->v[k])) continue;
        double y0 = cd_py(&a, 0), y1 = cd_py(&a, c->v[k]);
        int off = isfinite(c->ref) && c->v[k] != c->ref;
        cairo_set_source_rgb(cr, off ? 0.8 : 0.35, off ? 0.35 : 0.55, off ? 0.2 : 0.8);
        cairo_rectangle(cr, a.L + bw * (double)k + 0.15 * bw, fmin(y0, y1), 0.7 * bw, fabs(y1 - y0));
        cairo_fill(cr);
        char buf[32];
        snprintf(buf, sizeof buf, "%g", c->v[k]);
        cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
        cairo_set_font_size(cr, 10);
        cd_text(cr, a.L + bw * ((double)k + 0.5), fmin(y0, y1) - 3, buf, 0.5, 1.0);
    }
    /* the frame and y ticks; below it the stage names, rotated, instead of x ticks */
    cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
    cairo_set_line_width(cr, 0.8);
    cairo_rectangle(cr, a.L, a.T, a.W, a.H);
    cairo_stroke(cr);
    double sy = cd_nice_step(a.y1 - a.y0, 5);
    char buf[64];
    cairo_set_font_size(cr, 10);
    for (double v = ceil(a.y0 / sy) * sy; v <= a.y1 + 1e-9 * sy; v += sy) {
        double Y = cd_py(&a, v);
        cairo_move_to(cr, a.L, Y), cairo_line_to(cr, a.L - 4, Y);
        cairo_stroke(cr);
        snprintf(buf, sizeof buf, "%g", fabs(v) < 1e-9 * sy ? 0.0 : v);
        cd_text(cr, a.L - 7, Y, buf, 1.0, 0.5);
    }
    for (size_t k = 0; k < c->n; k++) {
        cairo_save(cr);
        cairo_translate(cr, a.L + bw * ((double)k + 0.5), a.T + a.H + 6);
        cairo_rotate(cr, -M_PI / 6);
        cd_text(cr, 0, 0, c->labels[k], 1.0, 0.0);
        cairo_restore(cr);
    }
    if (c->ylabel) {
        cairo_save(cr);
        cairo_set_font_size(cr, 11);
        cairo_translate(cr, 14, a.T + a.H / 2);
        cairo_rotate(cr, -M_PI / 2);
        cd_text(cr, 0, 0, c->ylabel, 0.5, 0.5);
        cairo_restore(cr);
    }
    if (isfinite(c->ref)) {
        double dash[2] = {6, 4};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_width(cr, 1.6);
        cairo_set_source_rgb(cr, 0.2, 0.5, 0.25);
        cairo_move_to(cr, a.L, cd_py(&a, c->ref)), cairo_line_to(cr, a.L + a.W, cd_py(&a, c->ref));
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        if (c->ref_label) legend(cr, a.L, 12, 0.2, 0.5, 0.25, 1, c->ref_label);
    }
    return cd_end(&cv, out, err);
}
