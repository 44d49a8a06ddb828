/* stages/core/plot/curve_plot.h: a line plot of one curve with dashed vertical markers, drawn
 * with cairo onto an SVG (or PNG) surface — the seed's cMCF convergence figure.
 *
 * The drawing follows the seed's matplotlib call: points (x_k, y_k) joined ('.-', black),
 * a dashed vertical line (width 3) at each marker from min(y) to max(y), x limits [xmin,
 * xmax], y limits the data range padded by 5% (matplotlib's margins), ticks on a 1-2-5
 * ladder, axis labels.  Text uses cairo's toy font API ("sans"), so the same machine and
 * cairo give the same bytes; NaN samples are skipped.  Size in points (72 per inch).
 */
#ifndef UF_STAGES_CORE_PLOT_CURVE_PLOT_H
#define UF_STAGES_CORE_PLOT_CURVE_PLOT_H

#include "base/error.h"

typedef struct geo_curve_plot {
    const double *x, *y;   /* n samples */
    int n;
    const double *marks;   /* n_marks x positions of the dashed lines */
    int n_marks;
    double xmin, xmax;     /* x limits */
    const char *xlabel, *ylabel;
    double width, height;  /* points (seed: 5 in × 5 in = 360 × 360) */
} geo_curve_plot;

int geo_curve_plot_svg(const char *path, const geo_curve_plot *p, uf_error *err);
/* The same drawing as a PNG at `scale` pixels per point. */
int geo_curve_plot_png(const char *path, const geo_curve_plot *p, double scale, uf_error *err);
/* The SVG written by geo_curve_plot_svg carries its numbers in a trailing XML comment;
 * this re-renders it as a PNG (for publishing a `plot` artifact as .png, as the seed's
 * matplotlib figure is). */
int geo_curve_plot_svg_to_png(const char *svg, const char *png, double scale, uf_error *err);

#endif
