/* report/figures.c: which figures a run calls for, from what its provenance says ran, and
 * where their numbers are in its result files (the kit's `figures`, see kit.h):
 *   graph    the stage graph (up to 400 stages)
 *   run      per select_cmcf_reference (else per conformalized_mean_curvature_flow with the
 *            find_all_curvature_cutoff_index reading it): the Gaussian-curvature curve of
 *            the flow with the change points and the chosen iteration; per area- or
 *            uniform-distortion relaxation: its mean area distortion per iteration with the
 *            pick; per uv map: its image as published (.png)
 *   quality  the Euler number every stage that reports one reported; per conformal sphere
 *            (iterative_tutte_spherical_map) its inverted faces per iteration; per
 *            measure_parameterization_distortion the per-face area distortion and
 *            conformal error, as histograms, with the stage's means; per
 *            transfer_mesh_measurements the distance of each target vertex to the source
 *            surface (the seed workflow's input_to_sref: the input surface S to S_ref)
 * Nothing is computed that the run did not record: the curves and histograms are the
 * stages' own numbers from their published .mat files (or, when not published, the run's
 * cache objects); a figure whose file is missing or unreadable becomes a note saying so. */
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "engine/fs.h"
#include "report/charts.h"
#include "report/kit.h"
#include "stages/core/io/mat_io.h"

#define J(o, k) cJSON_GetObjectItemCaseSensitive((o), (k))

typedef struct figs {
    const cJSON *prov;
    const char *dir;
    uf_figures *out;
    uf_error *err;
    int rc;
} figs;

static const char *S(const cJSON *o, const char *k) {
    const cJSON *v = J(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static int has_outputs(const cJSON *s) {
    const char *c = S(s, "cache");
    return c && (!strcmp(c, "hit") || !strcmp(c, "miss"));
}

static char *dupf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *dupf(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = k >= 0 ? malloc((size_t)k + 1) : NULL;
    if (s) {
        va_start(ap, fmt);
        vsnprintf(s, (size_t)k + 1, fmt, ap);
        va_end(ap);
    }
    return s;
}

/* Appends a figure (taking svg's bytes, or none: a note); caption and title malloc'd here. */
static void add(figs *F, const char *id, const char *group, char *title, char *caption, const char *mime,
                unsigned char *data, size_t n, int w, int h) {
    uf_figure *v = realloc(F->out->v, (F->out->n + 1) * sizeof *v);
    if (!v) { free(title), free(caption), free(data); F->rc = F->rc ? F->rc : UF_ERR(F->err, UF_ENOMEM, NULL, "out of memory"); return; }
    F->out->v = v;
    uf_figure *f = &v[F->out->n++];
    memset(f, 0, sizeof *f);
    f->id = strdup(id), f->group = strdup(group), f->title = title, f->caption = caption;
    f->mime = data ? strdup(mime) : NULL;
    f->data = data, f->n = n, f->width = w, f->height = h;
}

static void add_svg(figs *F, const char *id, const char *group, char *title, char *caption, ch_svg *svg) {
    add(F, id, group, title, caption, "image/svg+xml", svg->data, svg->n, svg->width, svg->height);
}

/* A drawing that failed, or a file that is missing, as a note in the figure's place. */
static void note(figs *F, const char *id, const char *group, char *title, const uf_error *e) {
    add(F, id, group, title, dupf("not drawn: %s", e->msg), NULL, NULL, 0, 0, 0);
}

static const cJSON *stage_by_id(const cJSON *prov, const char *id, size_t n) {
    const cJSON *s;
    cJSON_ArrayForEach(s, J(prov, "stages"))
        if (S(s, "id") && strlen(S(s, "id")) == n && !strncmp(S(s, "id"), id, n)) return s;
    return NULL;
}

/* The published copy of output `port` of stage s ending in `ext`, as a path under the
 * results folder (into path), else for a .mat its artifact in the run's cache; 0, or -1
 * when there is none. */
static int published(const figs *F, const cJSON *s, const char *port, const char *ext, char *path, size_t n) {
    const char *res = S(J(F->prov, "workflow"), "results");
    const cJSON *p;
    cJSON_ArrayForEach(p, J(J(J(s, "outputs"), port), "published")) {
        const char *abs = cJSON_IsString(p) ? p->valuestring : NULL;
        size_t la = abs ? strlen(abs) : 0, le = strlen(ext), lr = res ? strlen(res) : 0;
        if (!abs || la < le || strcmp(abs + la - le, ext)) continue;
        const char *rel = lr && !strncmp(abs, res, lr) && abs[lr] == '/' ? abs + lr + 1 : abs;
        return uf_fs_join_buf(path, n, F->dir, rel) ? -1 : 0;
    }
    /* not published (a workflow lists only what people open): the numbers are read from the
     * run's cache, whose object of a record is its canonical .mat (read, never written) */
    const char *cache = S(J(F->prov, "workflow"), "cache"), *hex = S(J(J(s, "outputs"), port), "sha256");
    if (!cache || !hex || strlen(hex) != 64 || strcmp(ext, ".mat") != 0) return -1;
    struct stat sb;
    if ((size_t)snprintf(path, n, "%s/objects/sha256/%.2s/%s", cache, hex, hex + 2) >= n || stat(path, &sb) != 0) return -1;
    return 0;
}

/* field `name` of r as doubles (caller frees), its count in *n; NULL with e set */
static double *doubles(const geo_record *r, const char *name, const char *file, size_t *n, uf_error *e) {
    const geo_field *f = r ? geo_record_get(r, name) : NULL;
    size_t cnt = 0;
    if (!f || f->cls == GEO_CLASS_CHAR || f->cls == GEO_CLASS_STRUCT || geo_field_count(f, &cnt, e)) {
        if (!e->code) UF_ERR(e, UF_EINVAL, NULL, "'%s' has no numeric '%s'", file, name);
        return NULL;
    }
    double *v = malloc(sizeof *v * (cnt ? cnt : 1));
    if (!v) { UF_ERR(e, UF_ENOMEM, NULL, "out of memory"); return NULL; }
    for (size_t i = 0; i < cnt; i++) {
        const unsigned char *d = f->data;
        switch (f->cls) {
        case GEO_CLASS_DOUBLE: v[i] = ((const double *)d)[i]; break;
        case GEO_CLASS_SINGLE: v[i] = ((const float *)d)[i]; break;
        case GEO_CLASS_INT64: v[i] = (double)((const int64_t *)d)[i]; break;
        case GEO_CLASS_INT32: v[i] = ((const int32_t *)d)[i]; break;
        case GEO_CLASS_UINT8: case GEO_CLASS_LOGICAL: v[i] = d[i]; break;
        default: v[i] = NAN; break; /* the stages write only the classes above */
        }
    }
    *n = cnt;
    return v;
}

static geo_record *read_mat(const char *path, uf_error *e) {
    return geo_record_read_mat(path, e);
}

/* ---- run: the cMCF curvature curve ---- */

static void cmcf_curve(figs *F, const cJSON *s, const char *measures_port, const cJSON *cutoff) {
    char path[PATH_MAX], ipath[PATH_MAX], id[300];
    snprintf(id, sizeof id, "cmcf-curvature:%s", S(s, "id"));
    char *title = dupf("cMCF: Gaussian curvature per iteration (%s)", S(s, "id"));
    uf_error e;
    uf_error_clear(&e);
    if (published(F, s, measures_port, ".mat", path, sizeof path)) {
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published its '%s' output as no .mat file", S(s, "id"), measures_port);
        note(F, id, "run", title, &e);
        return;
    }
    geo_record *r = read_mat(path, &e), *ri = NULL;
    size_t n = 0, ni = 0, nind = 0;
    double *g = r ? doubles(r, "gauss_curvature_iter", path, &n, &e) : NULL, *inds = NULL, *ind = NULL;
    if (g && cutoff && !published(F, cutoff, "inds", ".mat", ipath, sizeof ipath)) { /* the flow's own measures */
        ri = read_mat(ipath, &e);
        inds = ri ? doubles(ri, "inds", ipath, &ni, &e) : NULL;
    } else if (g) { /* select_cmcf_reference's measures carry inds and ind */
        inds = doubles(r, "inds", path, &ni, &e);
        ind = inds ? doubles(r, "ind", path, &nind, &e) : NULL;
    }
    double *x = g ? malloc(sizeof *x * (n ? n : 1)) : NULL;
    ch_svg svg;
    int rc = e.code ? e.code : !x ? UF_ERR(&e, UF_ENOMEM, NULL, "out of memory") : 0;
    for (size_t k = 0; !rc && k < n; k++) x[k] = (double)(k + 1); /* the seed numbers iterations from 1 */
    const char *rel = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    if (!rc) {
        ch_line c = {x, g, n, inds, ni, ind && nind ? ind[0] : NAN, "reference iteration (ind)", "change points (inds)",
                     "iteration", "abs. Gaussian curvature", 0, 560, 300};
        rc = ch_line_svg(&c, &svg, &e);
    }
    if (!rc) {
        char *cap = ind && nind ? dupf("gauss_curvature_iter of %s; %zu change points (inds, dashed); the reference "
                                       "iteration ind = %g (orange)", rel, ni, ind[0])
                                : dupf("gauss_curvature_iter of %s; %zu change points (inds of find_all_curvature_cutoff_index, "
                                       "dashed)", rel, ni);
        add_svg(F, id, "run", title, cap, &svg);
    } else note(F, id, "run", title, &e);
    free(x), free(g), free(inds), free(ind);
    geo_record_free(r), geo_record_free(ri);
}

/* ---- run: the area-distortion relaxation ---- */

static void distortion_curve(figs *F, const cJSON *s) {
    char path[PATH_MAX], id[300];
    snprintf(id, sizeof id, "area-distortion:%s", S(s, "id"));
    char *title = dupf("%s: mean area distortion per iteration (%s)", S(s, "stage"), S(s, "id"));
    uf_error e;
    uf_error_clear(&e);
    geo_record *r = NULL;
    if (published(F, s, "record", ".mat", path, sizeof path))
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published its 'record' output as no .mat file", S(s, "id"));
    else r = read_mat(path, &e);
    size_t n = 0, np = 0;
    double *y = r ? doubles(r, "area_distortion_iter_curve", path, &n, &e) : NULL;
    double *pick = y ? doubles(r, "min_area_distort", path, &np, &e) : NULL, *x = pick ? malloc(sizeof *x * (n ? n : 1)) : NULL;
    ch_svg svg;
    int rc = e.code ? e.code : !x ? UF_ERR(&e, UF_ENOMEM, NULL, "out of memory") : 0;
    for (size_t k = 0; !rc && k < n; k++) x[k] = (double)k;
    double p = np && pick[0] >= 0 ? pick[0] : NAN;
    if (!rc) {
        ch_line c = {x, y, n, NULL, 0, p, "the pick (min_area_distort)", NULL, "iteration", "mean area distortion", 1, 560, 300};
        rc = ch_line_svg(&c, &svg, &e);
    }
    if (!rc) {
        const char *rel = strrchr(path, '/') + 1;
        add_svg(F, id, "run", title,
                isfinite(p) ? dupf("area_distortion_iter_curve of %s (log axis); picked iteration %g", rel, p)
                            : dupf("area_distortion_iter_curve of %s (log axis); the curve never rose (no pick)", rel),
                &svg);
    } else note(F, id, "run", title, &e);
    free(x), free(y), free(pick);
    geo_record_free(r);
}

/* ---- run: the uv map, as published ---- */

static void uv_map(figs *F, const cJSON *s) {
    char path[PATH_MAX], id[300];
    snprintf(id, sizeof id, "uv-map:%s", S(s, "id"));
    char *title = dupf("uv map (%s)", S(s, "id"));
    uf_error e;
    uf_error_clear(&e);
    if (published(F, s, "image", ".png", path, sizeof path)) {
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published no .png of its 'image' (publish it as .png to see it here)", S(s, "id"));
        note(F, id, "run", title, &e);
        return;
    }
    size_t n = 0;
    char *data = uf_fs_read_all(path, &n, NULL, &e);
    if (!data) { note(F, id, "run", title, &e); return; }
    int w = 0, h = 0; /* the PNG's own size, from its IHDR chunk */
    if (n > 24 && !memcmp(data + 12, "IHDR", 4)) {
        const unsigned char *u = (const unsigned char *)data;
        w = (int)((unsigned)u[16] << 24 | (unsigned)u[17] << 16 | (unsigned)u[18] << 8 | u[19]);
        h = (int)((unsigned)u[20] << 24 | (unsigned)u[21] << 16 | (unsigned)u[22] << 8 | u[23]);
    }
    if (w > 1100) h = (int)((double)h * 1100 / w), w = 1100;
    if (w > 0 && w < 512) h = (int)((double)h * 512 / w), w = 512; /* small maps shown larger (pixelated) */
    add(F, id, "run", title, dupf("%s as the stage published it", strrchr(path, '/') + 1), "image/png",
        (unsigned char *)data, n, w, h);
}

/* ---- quality ---- */

static void euler_numbers(figs *F) {
    const cJSON *s;
    size_t n = 0, cap = (size_t)cJSON_GetArraySize(J(F->prov, "stages"));
    const char **labels = calloc(cap + 1, sizeof *labels);
    double *v = calloc(cap + 1, sizeof *v);
    if (!labels || !v) { free(labels), free(v); return; }
    cJSON_ArrayForEach(s, J(F->prov, "stages")) {
        const cJSON *m = J(J(s, "metrics"), "euler_number");
        if (has_outputs(s) && cJSON_IsNumber(m)) labels[n] = S(s, "id"), v[n++] = m->valuedouble;
    }
    if (n) {
        ch_bars c = {labels, v, n, 2, "2: a closed genus-0 surface (sphere-like)", "Euler number", 560, 300};
        ch_svg svg;
        uf_error e;
        uf_error_clear(&e);
        char *title = strdup("Euler number of each stage's mesh");
        if (!ch_bars_svg(&c, &svg, &e))
            add_svg(F, "euler-numbers", "quality", title,
                    dupf("the metric euler_number of the %zu stage%s reporting it; a sphere map needs 2", n, n == 1 ? "" : "s"), &svg);
        else note(F, "euler-numbers", "quality", title, &e);
    }
    free(labels), free(v);
}

static void inverted_faces(figs *F, const cJSON *s) {
    char path[PATH_MAX], id[300];
    snprintf(id, sizeof id, "inverted-faces:%s", S(s, "id"));
    char *title = dupf("inverted faces of the conformal sphere per iteration (%s)", S(s, "id"));
    uf_error e;
    uf_error_clear(&e);
    geo_record *r = NULL;
    if (published(F, s, "record", ".mat", path, sizeof path))
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published its 'record' output as no .mat file", S(s, "id"));
    else r = read_mat(path, &e);
    size_t n = 0;
    double *y = r ? doubles(r, "n_inverted_faces", path, &n, &e) : NULL, *x = y ? malloc(sizeof *x * (n ? n : 1)) : NULL;
    int rc = e.code ? e.code : !x ? UF_ERR(&e, UF_ENOMEM, NULL, "out of memory") : 0;
    for (size_t k = 0; !rc && k < n; k++) x[k] = (double)(k + 1);
    ch_svg svg;
    if (!rc) {
        ch_line c = {x, y, n, NULL, 0, NAN, NULL, NULL, "iteration", "inverted faces", 0, 560, 260};
        rc = ch_line_svg(&c, &svg, &e);
    }
    if (!rc)
        add_svg(F, id, "quality", title,
                dupf("n_inverted_faces of %s: %g after the last iteration", strrchr(path, '/') + 1, n ? y[n - 1] : NAN), &svg);
    else note(F, id, "quality", title, &e);
    free(x), free(y);
    geo_record_free(r);
}

static void distortion_histograms(figs *F, const cJSON *s) {
    static const struct { const char *field, *what, *metric; } kH[] = {
        {"area_distortion", "per-face area distortion", "mean_area_distortion"},
        {"quasi_conformal_error", "per-face conformal error (quasi-conformal error)", "mean_quasi_conformal_error"},
    };
    char path[PATH_MAX];
    uf_error e;
    uf_error_clear(&e);
    geo_record *r = NULL;
    if (published(F, s, "record", ".mat", path, sizeof path))
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published its 'record' output as no .mat file", S(s, "id"));
    else r = read_mat(path, &e);
    for (size_t q = 0; q < 2; q++) {
        char id[300];
        snprintf(id, sizeof id, "%s:%s", kH[q].field, S(s, "id"));
        char *title = dupf("%s (%s)", kH[q].what, S(s, "id"));
        uf_error fe = e;
        size_t n = 0;
        double *v = r ? doubles(r, kH[q].field, path, &n, &fe) : NULL;
        const cJSON *mean = J(J(s, "metrics"), kH[q].metric);
        ch_svg svg;
        int rc = fe.code;
        if (!rc) {
            ch_hist c = {v, n, 40, kH[q].field, cJSON_IsNumber(mean) ? mean->valuedouble : NAN, kH[q].metric, 560, 280};
            rc = ch_hist_svg(&c, &svg, &fe);
        }
        if (!rc)
            add_svg(F, id, "quality", title,
                    cJSON_IsNumber(mean) ? dupf("%s of %s; the stage's %s is %g", kH[q].field, strrchr(path, '/') + 1,
                                                kH[q].metric, mean->valuedouble)
                                         : dupf("%s of %s", kH[q].field, strrchr(path, '/') + 1),
                    &svg);
        else note(F, id, "quality", title, &fe);
        free(v);
    }
    geo_record_free(r);
}

/* What input `port` of stage s reads: the producing stage's id (before the dot), or "?". */
static void source_of(const cJSON *s, const char *port, char *out, size_t n) {
    const char *from = S(J(J(s, "inputs"), port), "from"), *dot = from ? strchr(from, '.') : NULL;
    if (from) snprintf(out, n, "%.*s", dot ? (int)(dot - from) : (int)strlen(from), from);
    else snprintf(out, n, "?");
}

/* Per transfer_mesh_measurements: how far each target vertex lies from the source surface
 * (match_params.distance), as a histogram with the stage's mean and max.  In the seed
 * workflow: the input surface S to S_ref (input_to_sref), and S_ref to cMCF_mesh_S. */
static void match_distances(figs *F, const cJSON *s) {
    char id[300], src[200], tgt[200], path[PATH_MAX];
    source_of(s, "source", src, sizeof src), source_of(s, "target", tgt, sizeof tgt);
    snprintf(id, sizeof id, "match-distance:%s", S(s, "id"));
    char *title = dupf("distance from the vertices of '%s' to the surface of '%s' (%s)", tgt, src, S(s, "id"));
    uf_error e;
    uf_error_clear(&e);
    geo_record *r = NULL;
    if (published(F, s, "match_params", ".mat", path, sizeof path))
        UF_ERR(&e, UF_EINVAL, NULL, "stage '%s' published its 'match_params' output as no .mat file", S(s, "id"));
    else r = read_mat(path, &e);
    size_t n = 0;
    double *v = r ? doubles(r, "distance", path, &n, &e) : NULL;
    const cJSON *mean = J(J(s, "metrics"), "mean_distance"), *max = J(J(s, "metrics"), "max_distance");
    ch_svg svg;
    int rc = e.code;
    if (!rc) {
        ch_hist c = {v,   n,  40, "distance (voxels)", cJSON_IsNumber(mean) ? mean->valuedouble : NAN, "mean_distance",
                     560, 280};
        rc = ch_hist_svg(&c, &svg, &e);
    }
    if (!rc)
        add_svg(F, id, "quality", title,
                dupf("distance of %s (%zu vertices of '%s', each to its closest point on '%s'); mean %g, max %g",
                     strrchr(path, '/') + 1, n, tgt, src, cJSON_IsNumber(mean) ? mean->valuedouble : NAN,
                     cJSON_IsNumber(max) ? max->valuedouble : NAN),
                &svg);
    else note(F, id, "quality", title, &e);
    free(v);
    geo_record_free(r);
}

/* ---- the graph ---- */

static void stage_graph(figs *F) {
    const cJSON *stages = J(F->prov, "stages"), *s;
    size_t n = (size_t)cJSON_GetArraySize(stages), k = 0, np = 0;
    char *title = strdup("Stage graph");
    if (!n) { free(title); return; }
    if (n > 400) {
        uf_error e;
        uf_error_clear(&e);
        UF_ERR(&e, UF_EINVAL, NULL, "the graph is drawn for up to 400 stages; this run has %zu (see the table)", n);
        note(F, "stage-graph", "graph", title, &e);
        return;
    }
    ch_node *nodes = calloc(n, sizeof *nodes);
    size_t *parents = calloc(n * 8 + 1, sizeof *parents), cap = n * 8 + 1;
    if (!nodes || !parents) { free(nodes), free(parents), free(title); return; }
    cJSON_ArrayForEach(s, stages) {
        const char *c = S(s, "cache");
        ch_node *d = &nodes[k];
        d->id = S(s, "id") ? S(s, "id") : "?", d->fn = S(s, "stage") ? S(s, "stage") : "?";
        d->state = !c ? "not run" : !strcmp(c, "miss") ? "ran" : !strcmp(c, "hit") ? "cached" : !strcmp(c, "failed") ? "failed"
                 : !strcmp(c, "skipped") ? "skipped" : "not run";
        const cJSON *w = J(s, "wall_s");
        d->seconds = cJSON_IsNumber(w) ? w->valuedouble : 0;
        d->parents = parents + np;
        const cJSON *in;
        cJSON_ArrayForEach(in, J(s, "inputs")) {
            const char *from = S(in, "from"), *dot = from ? strchr(from, '.') : NULL;
            const cJSON *up = dot ? stage_by_id(F->prov, from, (size_t)(dot - from)) : NULL;
            size_t j = 0;
            for (const cJSON *t = stages->child; t && t != up; t = t->next) j++;
            if (!up || j >= k || np == cap) continue;
            int dup = 0;
            for (size_t q = 0; q < d->n_parents; q++) dup |= d->parents[q] == j;
            if (!dup) parents[np++] = j, d->n_parents++;
        }
        k++;
    }
    ch_svg svg;
    uf_error e;
    uf_error_clear(&e);
    if (!ch_graph_svg(nodes, n, &svg, &e))
        add_svg(F, "stage-graph", "graph", title,
                strdup("each stage with its function and what happened to it in this run; cached stages show the time "
                       "of the run that computed them; an arrow goes from a stage to each stage reading its outputs"),
                &svg);
    else note(F, "stage-graph", "graph", title, &e);
    free(nodes), free(parents);
}

int uf_report_figures(const cJSON *prov, const char *results_dir, uf_figures *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    figs F = {prov, results_dir, out, err, 0};
    const cJSON *s;
    stage_graph(&F);
    int have_select = 0;
    cJSON_ArrayForEach(s, J(prov, "stages")) have_select |= has_outputs(s) && !strcmp(S(s, "stage"), "select_cmcf_reference");
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        const char *fn = S(s, "stage");
        if (!fn || !has_outputs(s)) continue;
        if (!strcmp(fn, "select_cmcf_reference")) cmcf_curve(&F, s, "measures", NULL);
        else if (!have_select && !strcmp(fn, "conformalized_mean_curvature_flow")) {
            const cJSON *t, *cut = NULL; /* the change-point stage reading this flow's measures */
            char want[300];
            snprintf(want, sizeof want, "%s.measures", S(s, "id"));
            cJSON_ArrayForEach(t, J(prov, "stages"))
                if (has_outputs(t) && S(t, "stage") && !strcmp(S(t, "stage"), "find_all_curvature_cutoff_index") &&
                    S(J(J(t, "inputs"), "measures"), "from") && !strcmp(S(J(J(t, "inputs"), "measures"), "from"), want))
                    cut = cut ? cut : t;
            cmcf_curve(&F, s, "measures", cut);
        } else if (!strcmp(fn, "area_distortion_flow_relax_sphere") || !strcmp(fn, "uniform_distortion_flow_relax_sphere"))
            distortion_curve(&F, s);
        else if (!strcmp(fn, "uv_map_sphere_surface_parameterization")) uv_map(&F, s);
    }
    euler_numbers(&F);
    cJSON_ArrayForEach(s, J(prov, "stages")) {
        const char *fn = S(s, "stage");
        if (!fn || !has_outputs(s)) continue;
        if (!strcmp(fn, "iterative_tutte_spherical_map")) inverted_faces(&F, s);
        else if (!strcmp(fn, "measure_parameterization_distortion")) distortion_histograms(&F, s);
        else if (!strcmp(fn, "transfer_mesh_measurements")) match_distances(&F, s);
    }
    if (F.rc) uf_figures_free(out);
    return F.rc;
}
