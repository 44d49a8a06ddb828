/* report/charts.h: the report's figures drawn with cairo onto SVG surfaces in memory —
 * a line chart with dashed vertical marks, a histogram, a bar chart with a reference line,
 * and the stage graph — each returned as SVG bytes with cairo's per-process surface
 * counter renumbered, so a drawing gives the same bytes in any process.
 *
 * Text uses cairo's toy font API ("sans"), so the same machine and cairo give the same
 * bytes.  Sizes are in points = CSS pixels.  NaN samples are skipped. */
#ifndef UF_REPORT_CHARTS_H
#define UF_REPORT_CHARTS_H

#include <stddef.h>

#include "base/error.h"

typedef struct ch_svg {
    unsigned char *data;  /* malloc'd */
    size_t n;
    int width, height;
} ch_svg;

typedef struct ch_line {
    const double *x, *y;      /* n samples */
    size_t n;
    const double *marks;      /* n_marks x positions drawn dashed (e.g. change points) */
    size_t n_marks;
    double pick;              /* one x drawn dashed in the accent colour (NaN: none) */
    const char *pick_label;   /* its legend text */
    const char *marks_label;  /* the marks' legend text */
    const char *xlabel, *ylabel;
    int logy;                 /* y on a log10 axis (non-positive samples skipped) */
    int width, height;
} ch_line;

typedef struct ch_hist {
    const double *v;          /* n values; NaN and infinities are left out (and counted) */
    size_t n;
    int bins;
    const char *xlabel;
    double mark;              /* an x drawn dashed (e.g. the stage's reported mean; NaN: none) */
    const char *mark_label;
    int width, height;
} ch_hist;

typedef struct ch_bars {
    const char *const *labels; /* n bars */
    const double *v;
    size_t n;
    double ref;               /* a horizontal reference line (NaN: none) */
    const char *ref_label;
    const char *ylabel;
    int width, height;
} ch_bars;

/* One node of the stage graph, in a topological order; parents index earlier nodes. */
typedef struct ch_node {
    const char *id, *fn;      /* stage id and function */
    const char *state;        /* "ran", "cached", "failed", "skipped", "not run" */
    double seconds;           /* wall time (shown for ran and cached) */
    const size_t *parents;
    size_t n_parents;
} ch_node;

int ch_line_svg(const ch_line *c, ch_svg *out, uf_error *err);
int ch_hist_svg(const ch_hist *c, ch_svg *out, uf_error *err);
int ch_bars_svg(const ch_bars *c, ch_svg *out, uf_error *err);
int ch_graph_svg(const ch_node *nodes, size_t n, ch_svg *out, uf_error *err);

#endif
