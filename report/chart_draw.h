/* report/chart_draw.h: what the chart files share (report/charts.c, report/graph.c): an
 * SVG surface drawing into memory, its normalised bytes, text and axes. */
#ifndef UF_REPORT_CHART_DRAW_H
#define UF_REPORT_CHART_DRAW_H

#include <cairo.h>

#include "report/charts.h"

typedef struct cd_canvas {
    cairo_surface_t *s;
    cairo_t *cr;
    unsigned char *p;     /* the SVG bytes cairo has written */
    size_t n, cap;
    int failed, width, height;
} cd_canvas;

/* A white canvas of w × h points; 0 or UF_ENOMEM. */
int cd_begin(cd_canvas *c, int w, int h, uf_error *err);
/* Finishes the drawing into out (surface ids renumbered by first appearance); frees c. */
int cd_end(cd_canvas *c, ch_svg *out, uf_error *err);

/* Text with its anchor at (x, y): ax, ay in [0, 1] of the text's width and height. */
void cd_text(cairo_t *cr, double x, double y, const char *s, double ax, double ay);
double cd_text_width(cairo_t *cr, const char *s);

typedef struct cd_axes {
    double L, T, W, H;    /* the plot area in points */
    double x0, x1, y0, y1;
    int logy;             /* y0, y1 are log10 values */
} cd_axes;

double cd_px(const cd_axes *a, double x);
double cd_py(const cd_axes *a, double y); /* y as data (log10 taken here when logy) */
/* Frame, ticks, tick labels and axis labels. */
void cd_axes_draw(cairo_t *cr, const cd_axes *a, const char *xlabel, const char *ylabel);
/* A 1-2-5 step giving about `target` intervals over span. */
double cd_nice_step(double span, int target);

#endif
