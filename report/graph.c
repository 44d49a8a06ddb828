/* report/graph.c: the stage graph — stages as boxes coloured by what happened to them
 * (ran, cached, failed, skipped), with their wall times, in layers from top to bottom
 * (a stage one row below the lowest stage it reads from), edges from each producer to
 * its consumers (see charts.h).
 *
 * Layout: layer = 1 + the largest layer of the parents; within a layer the stages keep
 * the given (topological) order, then two passes sort them by the mean position of their
 * parents (stable, so ties keep that order): deterministic, and few crossings for the
 * mostly linear workflows of the pipeline. */
#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/chart_draw.h"

enum { BOX_H = 48, ROW_GAP = 28, COL_GAP = 18, PAD = 16, LEGEND_H = 30 };

typedef struct gnode {
    int layer;
    double w, x;   /* box width, centre */
    double key;    /* sort key within the layer */
    size_t slot;   /* position within the layer */
} gnode;

static void colours(const char *state, double fill[3], double line[3]) {
    static const struct { const char *s; double f[3], l[3]; } kC[] = {
        {"ran", {0.91, 0.96, 0.91}, {0.18, 0.49, 0.2}},
        {"cached", {0.89, 0.95, 0.99}, {0.08, 0.4, 0.75}},
        {"failed", {1.0, 0.92, 0.93}, {0.78, 0.16, 0.16}},
    };
    for (size_t i = 0; i < 3; i++)
        if (!strcmp(state, kC[i].s)) {
            memcpy(fill, kC[i].f, sizeof kC[i].f);
            memcpy(line, kC[i].l, sizeof kC[i].l);
            return;
        }
    fill[0] = fill[1] = fill[2] = 0.96;
    line[0] = line[1] = line[2] = 0.55;
}

static void status_text(const ch_node *n, char *out, size_t size) {
    if (!strcmp(n->state, "ran")) snprintf(out, size, "ran in %.2f s", n->seconds);
    else if (!strcmp(n->state, "cached")) snprintf(out, size, "cached (computed in %.2f s)", n->seconds);
    else snprintf(out, size, "%s", n->state);
}

static int by_key(const void *a, const void *b) {
    const gnode *x = *(const gnode *const *)a, *y = *(const gnode *const *)b;
    if (x->key != y->key) return x->key < y->key ? -1 : 1;
    return x->slot < y->slot ? -1 : x->slot > y->slot; /* stable */
}

/* Orders each layer by the mean slot of the nodes' parents. */
static void order_layers(const ch_node *nodes, gnode *g, size_t n, int layers, gnode **tmp) {
    for (int pass = 0; pass < 2; pass++)
        for (int L = 1; L < layers; L++) {
            size_t m = 0;
            for (size_t i = 0; i < n; i++) {
                if (g[i].layer != L) continue;
                double s = 0;
                for (size_t p = 0; p < nodes[i].n_parents; p++) s += (double)g[nodes[i].parents[p]].slot;
                g[i].key = nodes[i].n_parents ? s / (double)nodes[i].n_parents : (double)g[i].slot;
                tmp[m++] = &g[i];
            }
            qsort(tmp, m, sizeof *tmp, by_key);
            for (size_t k = 0; k < m; k++) tmp[k]->slot = k;
        }
}

int ch_graph_svg(const ch_node *nodes, size_t n, ch_svg *out, uf_error *err) {
    gnode *g = calloc(n ? n : 1, sizeof *g);
    gnode **tmp = calloc(n ? n : 1, sizeof *tmp);
    double *row_w = NULL;
    if (!g || !tmp) { free(g), free(tmp); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the stage graph"); }
    int layers = 0;
    for (size_t i = 0; i < n; i++) {
        for (size_t p = 0; p < nodes[i].n_parents; p++)
            if (nodes[i].parents[p] < i && g[nodes[i].parents[p]].layer + 1 > g[i].layer) g[i].layer = g[nodes[i].parents[p]].layer + 1;
        layers = g[i].layer + 1 > layers ? g[i].layer + 1 : layers;
    }
    size_t *fill = calloc((size_t)layers + 1, sizeof *fill);
    row_w = calloc((size_t)layers + 1, sizeof *row_w);
    if (!fill || !row_w) { free(g), free(tmp), free(fill), free(row_w); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
    for (size_t i = 0; i < n; i++) g[i].slot = fill[g[i].layer]++;
    order_layers(nodes, g, n, layers, tmp);
    /* box widths from the text, measured on a scratch surface */
    cairo_surface_t *ms = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cairo_t *m = cairo_create(ms);
    cairo_select_font_face(m, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    char st[96];
    for (size_t i = 0; i < n; i++) {
        cairo_set_font_size(m, 12);
        double w = cd_text_width(m, nodes[i].id);
        cairo_set_font_size(m, 10);
        w = fmax(w, cd_text_width(m, nodes[i].fn));
        status_text(&nodes[i], st, sizeof st);
        g[i].w = fmax(w, cd_text_width(m, st)) + 20;
    }
    cairo_destroy(m);
    cairo_surface_destroy(ms);
    /* rows: boxes left to right by slot, each row centred */
    double width = 560;
    for (int L = 0; L < layers; L++) {
        size_t k = 0;
        for (size_t s = 0; s < fill[L]; s++)
            for (size_t i = 0; i < n; i++)
                if (g[i].layer == L && g[i].slot == s) { row_w[L] += g[i].w + (k++ ? COL_GAP : 0); break; }
        width = fmax(width, row_w[L] + 2 * PAD);
    }
    for (int L = 0; L < layers; L++) {
        double x = (width - row_w[L]) / 2;
        for (size_t s = 0; s < fill[L]; s++)
            for (size_t i = 0; i < n; i++)
                if (g[i].layer == L && g[i].slot == s) { g[i].x = x + g[i].w / 2; x += g[i].w + COL_GAP; break; }
    }
    /* edges that skip layers run down lanes right of every box, so they cross none */
    double right = 0;
    size_t lanes = 0;
    for (size_t i = 0; i < n; i++) {
        right = fmax(right, g[i].x + g[i].w / 2);
        for (size_t p = 0; p < nodes[i].n_parents; p++)
            lanes += nodes[i].parents[p] < i && g[i].layer - g[nodes[i].parents[p]].layer > 1;
    }
    width = fmax(width, right + (lanes ? 14 + 9 * (double)lanes : 0) + PAD);
    int W = (int)ceil(width), H = PAD + LEGEND_H + layers * (BOX_H + ROW_GAP) + PAD;
    cd_canvas cv;
    int rc = cd_begin(&cv, W, H, err);
    if (rc) { free(g), free(tmp), free(fill), free(row_w); return rc; }
    cairo_t *cr = cv.cr;
#define TOP(i) ((double)(PAD + LEGEND_H + g[i].layer * (BOX_H + ROW_GAP)))
    /* edges under the boxes */
    cairo_set_source_rgb(cr, 0.55, 0.58, 0.62);
    cairo_set_line_width(cr, 1.1);
    size_t lane = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t p = 0; p < nodes[i].n_parents; p++) {
            size_t j = nodes[i].parents[p];
            if (j >= i) continue;
            double x0 = g[j].x, y0 = TOP(j) + BOX_H, x1 = g[i].x, y1 = TOP(i) - 4, h = ROW_GAP / 2.0;
            cairo_move_to(cr, x0, y0);
            if (g[i].layer - g[j].layer > 1) {
                double lx = right + 14 + 9 * (double)lane++;
                cairo_curve_to(cr, x0, y0 + h, x0, y0 + h, (x0 + lx) / 2, y0 + h);
                cairo_curve_to(cr, lx, y0 + h, lx, y0 + h, lx, y0 + h + 6);
                cairo_line_to(cr, lx, y1 - h - 2);
                cairo_curve_to(cr, lx, y1 - h + 2, lx, y1 - h + 2, (lx + x1) / 2, y1 - h + 2);
                cairo_curve_to(cr, x1, y1 - h + 2, x1, y1 - h + 2, x1, y1);
            } else {
                cairo_curve_to(cr, x0, y0 + ROW_GAP * 0.9, x1, y1 - ROW_GAP * 0.9, x1, y1);
            }
            cairo_stroke(cr);
            cairo_move_to(cr, x1, y1 + 4), cairo_line_to(cr, x1 - 3.5, y1 - 2), cairo_line_to(cr, x1 + 3.5, y1 - 2);
            cairo_close_path(cr);
            cairo_fill(cr);
        }
    for (size_t i = 0; i < n; i++) {
        double f[3], l[3], x = g[i].x - g[i].w / 2, y = TOP(i), r = 6;
        colours(nodes[i].state, f, l);
        cairo_new_sub_path(cr);
        cairo_arc(cr, x + g[i].w - r, y + r, r, -M_PI / 2, 0);
        cairo_arc(cr, x + g[i].w - r, y + BOX_H - r, r, 0, M_PI / 2);
        cairo_arc(cr, x + r, y + BOX_H - r, r, M_PI / 2, M_PI);
        cairo_arc(cr, x + r, y + r, r, M_PI, 3 * M_PI / 2);
        cairo_close_path(cr);
        cairo_set_source_rgb(cr, f[0], f[1], f[2]);
        cairo_fill_preserve(cr);
        double dash[2] = {4, 3};
        cairo_set_dash(cr, dash, strcmp(nodes[i].state, "ran") && strcmp(nodes[i].state, "cached") &&
                                         strcmp(nodes[i].state, "failed") ? 2 : 0, 0);
        cairo_set_line_width(cr, 1.6);
        cairo_set_source_rgb(cr, l[0], l[1], l[2]);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
        cairo_set_font_size(cr, 12);
        cairo_set_source_rgb(cr, 0.1, 0.12, 0.14);
        cd_text(cr, g[i].x, y + 12, nodes[i].id, 0.5, 0.5);
        cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, 10);
        cairo_set_source_rgb(cr, 0.35, 0.38, 0.42);
        cd_text(cr, g[i].x, y + 25, nodes[i].fn, 0.5, 0.5);
        status_text(&nodes[i], st, sizeof st);
        cairo_set_source_rgb(cr, l[0], l[1], l[2]);
        cd_text(cr, g[i].x, y + 38, st, 0.5, 0.5);
    }
#undef TOP
    /* the legend */
    static const char *const kStates[] = {"ran", "cached", "failed", "skipped"};
    double lx = PAD;
    for (int k = 0; k < 4; k++) {
        size_t c = 0;
        for (size_t i = 0; i < n; i++) c += !strcmp(nodes[i].state, kStates[k]) || (k == 3 && !strcmp(nodes[i].state, "not run"));
        double f[3], l[3];
        colours(kStates[k], f, l);
        cairo_rectangle(cr, lx, PAD, 14, 12);
        cairo_set_source_rgb(cr, f[0], f[1], f[2]);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, l[0], l[1], l[2]);
        cairo_set_line_width(cr, 1.4);
        cairo_stroke(cr);
        snprintf(st, sizeof st, "%s: %zu", kStates[k], c);
        cairo_set_font_size(cr, 11);
        cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
        cd_text(cr, lx + 20, PAD + 6, st, 0.0, 0.5);
        lx += 20 + cd_text_width(cr, st) + 22;
    }
    free(g), free(tmp), free(fill), free(row_w);
    return cd_end(&cv, out, err);
}
