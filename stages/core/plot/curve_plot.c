/* stages/core/plot/curve_plot.c: the convergence figure with cairo (see curve_plot.h). */
#include "stages/core/plot/curve_plot.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <math.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* a "nice" tick step (1, 2 or 5 × 10^k) giving about `target` intervals over span */
static double nice_step(double span, int target) {
    double raw = span / target, p = pow(10.0, floor(log10(raw))), f = raw / p;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

/* A sample is drawn when it is finite and at most 1e300 in magnitude (so that spans and
 * pads stay finite); others (NaN, ±inf, overflowing values) are gaps in the curve. */
static int drawable(double v) { return fabs(v) <= 1e300; }

/* The data range [lo, hi] padded as matplotlib's margins do (5% of the span); a range
 * that is empty, a single value or narrower than 1e-9 of its magnitude (a constant curve
 * with round-off) is widened about its centre as matplotlib's nonsingular() does, so
 * that the tick step is always a positive finite number far above the values' ulp. */
static int narrow(double lo, double hi) { return !(hi - lo > 1e-9 * fmax(fabs(lo), fabs(hi)) && hi - lo > 1e-290); }

static void padded_range(double *lo, double *hi) {
    if (!(*lo <= *hi)) { *lo = 0, *hi = 1; }
    double mag = fmax(fabs(*lo), fabs(*hi));
    if (!narrow(*lo, *hi)) {
        double pad = 0.05 * (*hi - *lo);
        *lo -= pad, *hi += pad;
        return;
    }
    double c = 0.5 * (*lo + *hi), half = mag > 1e-290 ? 0.5 * mag : 0.5;
    *lo = c - half, *hi = c + half;
}

static void text_at(cairo_t *cr, double x, double y, const char *s, double ax, double ay) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
    cairo_show_text(cr, s);
}

static void draw(cairo_t *cr, const geo_curve_plot *p) {
    double W = p->width, H = p->height, L = 0.22 * W, R = 0.04 * W, T = 0.04 * H, B = 0.15 * H;
    double pw = W - L - R, ph = H - T - B;
    double ymin = INFINITY, ymax = -INFINITY;
    for (int k = 0; k < p->n; k++)
        if (drawable(p->y[k]) && drawable(p->x[k])) ymin = fmin(ymin, p->y[k]), ymax = fmax(ymax, p->y[k]);
    if (!(ymin <= ymax)) ymin = 0, ymax = 1;
    double dmin = ymin, dmax = ymax;
    padded_range(&ymin, &ymax);
    double xmin = drawable(p->xmin) ? p->xmin : 0, xmax = drawable(p->xmax) && p->xmax > xmin ? p->xmax : xmin + 1;
    if (narrow(xmin, xmax)) padded_range(&xmin, &xmax);
#define PX(v) (L + ((v) - xmin) / (xmax - xmin) * pw)
#define PY(v) (T + ph - ((v) - ymin) / (ymax - ymin) * ph)
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    /* ticks and tick labels */
    cairo_set_line_width(cr, 0.8);
    cairo_set_font_size(cr, 0.033 * W);
    char buf[64];
    double sx = nice_step(xmax - xmin, 5), sy = nice_step(ymax - ymin, 5);
    /* at most kMaxTicks: the range and step are sane (padded_range), this only bounds it */
    enum { kMaxTicks = 64 };
    int nt = 0;
    for (double v = ceil(xmin / sx) * sx; v <= xmax + 1e-9 * sx && nt < kMaxTicks; v += sx, nt++) {
        cairo_move_to(cr, PX(v), T + ph), cairo_line_to(cr, PX(v), T + ph + 4);
        cairo_stroke(cr);
        snprintf(buf, sizeof buf, "%g", fabs(v) < 1e-12 * sx ? 0.0 : v);
        text_at(cr, PX(v), T + ph + 7, buf, 0.5, 0.0);
    }
    nt = 0;
    for (double v = ceil(ymin / sy) * sy; v <= ymax + 1e-9 * sy && nt < kMaxTicks; v += sy, nt++) {
        cairo_move_to(cr, L, PY(v)), cairo_line_to(cr, L - 4, PY(v));
        cairo_move_to(cr, L + pw, PY(v)), cairo_line_to(cr, L + pw - 4, PY(v));
        cairo_stroke(cr);
        snprintf(buf, sizeof buf, "%.3g", fabs(v) < 1e-12 * sy ? 0.0 : v);
        text_at(cr, L - 7, PY(v), buf, 1.0, 0.5);
    }
    cairo_rectangle(cr, L, T, pw, ph);
    cairo_stroke(cr);
    /* axis labels */
    cairo_set_font_size(cr, 0.04 * W);
    text_at(cr, L + pw / 2, H - 0.045 * H, p->xlabel ? p->xlabel : "", 0.5, 1.0);
    cairo_save(cr);
    cairo_translate(cr, 0.035 * W, T + ph / 2);
    cairo_rotate(cr, -M_PI / 2);
    text_at(cr, 0, 0, p->ylabel ? p->ylabel : "", 0.5, 0.5);
    cairo_restore(cr);
    /* the curve, clipped to the axes */
    cairo_save(cr);
    cairo_rectangle(cr, L, T, pw, ph);
    cairo_clip(cr);
    cairo_set_line_width(cr, 1.2);
    int pen = 0;
    for (int k = 0; k < p->n; k++) {
        if (!drawable(p->y[k]) || !drawable(p->x[k])) {
            pen = 0;
            continue;
        }
        if (pen) cairo_line_to(cr, PX(p->x[k]), PY(p->y[k]));
        else cairo_move_to(cr, PX(p->x[k]), PY(p->y[k]));
        pen = 1;
    }
    cairo_stroke(cr);
    for (int k = 0; k < p->n; k++)
        if (drawable(p->y[k]) && drawable(p->x[k])) {
            cairo_arc(cr, PX(p->x[k]), PY(p->y[k]), 1.8, 0, 2 * M_PI);
            cairo_fill(cr);
        }
    /* change points: dashed, from min to max of the curve */
    double dash[2] = {9, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 3);
    for (int k = 0; k < p->n_marks; k++) {
        if (!drawable(p->marks[k])) continue;
        cairo_move_to(cr, PX(p->marks[k]), PY(dmin));
        cairo_line_to(cr, PX(p->marks[k]), PY(dmax));
        cairo_stroke(cr);
    }
    cairo_restore(cr);
#undef PX
#undef PY
}

typedef struct membuf {
    unsigned char *data;
    size_t n, cap;
    int failed;
} membuf;

static cairo_status_t mem_write(void *closure, const unsigned char *data, unsigned int len) {
    membuf *m = closure;
    if (m->n + len > m->cap) {
        size_t cap = (m->cap ? 2 * m->cap : 65536) + len;
        unsigned char *d = realloc(m->data, cap);
        if (!d) return m->failed = 1, CAIRO_STATUS_NO_MEMORY;
        m->data = d, m->cap = cap;
    }
    memcpy(m->data + m->n, data, len);
    m->n += len;
    return CAIRO_STATUS_SUCCESS;
}

/* Writes the SVG with cairo's per-process surface counter ("surface7") renumbered by
 * first appearance, so the same drawing gives the same bytes in any process. */
static void write_data_comment(FILE *f, const geo_curve_plot *p);

static int write_normalised(const char *path, const membuf *m, const geo_curve_plot *p, uf_error *err) {
    FILE *f = fopen(path, "wb");
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot write '%s'", path);
    static const char key[] = "surface";
    long seen[64];
    int nseen = 0;
    size_t i = 0;
    while (i < m->n) {
        if (m->n - i > sizeof key && !memcmp(m->data + i, key, sizeof key - 1) &&
            isdigit(m->data[i + sizeof key - 1])) {
            size_t j = i + sizeof key - 1;
            long id = 0;
            while (j < m->n && isdigit(m->data[j])) id = 10 * id + (m->data[j++] - '0');
            int k = 0;
            while (k < nseen && seen[k] != id) k++;
            if (k == nseen && nseen < 64) seen[nseen++] = id;
            fprintf(f, "%s%d", key, k + 1);
            i = j;
        } else {
            fputc(m->data[i++], f);
        }
    }
    write_data_comment(f, p);
    if (fclose(f)) return UF_ERR(err, UF_EIO, NULL, "cannot write '%s'", path);
    return 0;
}

/* The plot's numbers after the root element, so that the SVG alone can be re-rendered
 * (geo_curve_plot_svg_to_png):  <!-- unwrapflow-curve-plot 1
 *   W H XMIN XMAX N NMARKS \n xlabel \n ylabel \n N lines "x y" \n NMARKS lines --> */
static void put_label(FILE *f, const char *s) {
    for (; s && *s; s++) fputc(*s == '\n' || (*s == '-' && s[1] == '-') ? ' ' : *s, f);
    fputc('\n', f);
}

static void write_data_comment(FILE *f, const geo_curve_plot *p) {
    fprintf(f, "\n<!-- unwrapflow-curve-plot 1\n%.17g %.17g %.17g %.17g %d %d\n", p->width, p->height, p->xmin,
            p->xmax, p->n, p->n_marks);
    put_label(f, p->xlabel);
    put_label(f, p->ylabel);
    for (int k = 0; k < p->n; k++) fprintf(f, "%.17g %.17g\n", p->x[k], p->y[k]);
    for (int k = 0; k < p->n_marks; k++) fprintf(f, "%.17g\n", p->marks[k]);
    fprintf(f, "-->\n");
}

int geo_curve_plot_svg(const char *path, const geo_curve_plot *p, uf_error *err) {
    membuf m = {NULL, 0, 0, 0};
    cairo_surface_t *s = cairo_svg_surface_create_for_stream(mem_write, &m, p->width, p->height);
    cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
    cairo_t *cr = cairo_create(s);
    draw(cr, p);
    cairo_status_t st = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
    cairo_surface_destroy(s);
    int rc = st != CAIRO_STATUS_SUCCESS || m.failed
                 ? UF_ERR(err, UF_EIO, NULL, "cannot draw the svg '%s': %s", path, cairo_status_to_string(st))
                 : write_normalised(path, &m, p, err);
    free(m.data);
    return rc;
}

int geo_curve_plot_png(const char *path, const geo_curve_plot *p, double scale, uf_error *err) {
    int w = (int)ceil(p->width * scale), h = (int)ceil(p->height * scale);
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, scale, scale);
    draw(cr, p);
    cairo_destroy(cr);
    cairo_status_t st = cairo_surface_write_to_png(s, path);
    cairo_surface_destroy(s);
    if (st != CAIRO_STATUS_SUCCESS)
        return UF_ERR(err, UF_EIO, NULL, "cannot write the png '%s': %s", path, cairo_status_to_string(st));
    return 0;
}

int geo_curve_plot_svg_to_png(const char *svg, const char *png, double scale, uf_error *err) {
    FILE *f = fopen(svg, "rb");
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot read '%s'", svg);
    static const char tag[] = "<!-- unwrapflow-curve-plot 1\n";
    char line[4096], xl[4096] = "", yl[4096] = "";
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) found = !strcmp(line, tag);
    geo_curve_plot p;
    memset(&p, 0, sizeof p);
    double *x = NULL, *y = NULL, *mk = NULL;
    int rc = 0;
    if (!found || fscanf(f, "%lf %lf %lf %lf %d %d ", &p.width, &p.height, &p.xmin, &p.xmax, &p.n, &p.n_marks) != 6 ||
        p.n < 0 || p.n_marks < 0 || p.n > 100000000 || p.n_marks > 1000000 || !(p.width > 0 && p.width < 1e5) ||
        !(p.height > 0 && p.height < 1e5) || !fgets(xl, sizeof xl, f) || !fgets(yl, sizeof yl, f)) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "'%s' is not a curve plot written by unwrapflow", svg);
        goto out;
    }
    xl[strcspn(xl, "\n")] = 0, yl[strcspn(yl, "\n")] = 0;
    x = malloc(sizeof *x * ((size_t)p.n + 1)), y = malloc(sizeof *y * ((size_t)p.n + 1));
    mk = malloc(sizeof *mk * ((size_t)p.n_marks + 1));
    if (!x || !y || !mk) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the plot of '%s'", svg);
        goto out;
    }
    for (int k = 0; k < p.n && !rc; k++)
        if (fscanf(f, "%lf %lf", x + k, y + k) != 2) rc = UF_ERR(err, UF_EINVAL, NULL, "'%s': truncated plot data", svg);
    for (int k = 0; k < p.n_marks && !rc; k++)
        if (fscanf(f, "%lf", mk + k) != 1) rc = UF_ERR(err, UF_EINVAL, NULL, "'%s': truncated plot data", svg);
    if (!rc) {
        p.x = x, p.y = y, p.marks = mk, p.xlabel = xl, p.ylabel = yl;
        rc = geo_curve_plot_png(png, &p, scale, err);
    }
out:
    fclose(f);
    free(x), free(y), free(mk);
    return rc;
}
