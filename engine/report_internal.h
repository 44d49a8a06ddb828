/* engine/report_internal.h: what the report's files share — a growing text buffer with
 * HTML escaping and base64, provenance look-ups, the page's frame and its figures
 * (engine/report_html.c); the single-run page is engine/report.c, the comparison
 * engine/report_compare.c. */
#ifndef UF_ENGINE_REPORT_INTERNAL_H
#define UF_ENGINE_REPORT_INTERNAL_H

#include <stddef.h>

#include "engine/report.h"

struct cJSON;

typedef struct rb {
    char *p;
    size_t n, cap;
    int oom;
} rb;

void rb_putn(rb *b, const char *s, size_t n);
void rb_put(rb *b, const char *s);
void rb_printf(rb *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* s with & < > " escaped */
void rb_esc(rb *b, const char *s);
/* base64 of n bytes (libcrypto's encoder) */
void rb_base64(rb *b, const unsigned char *d, size_t n);
/* a parameter or metric value, escaped: strings as they are, the rest as compact JSON */
void rb_value(rb *b, const struct cJSON *v);
/* "10.5 MB" */
void rb_size(rb *b, long long bytes);
/* "1.23 s", "2 min 3 s" */
void rb_seconds(rb *b, double s);

/* look-ups in the provenance */
const char *rp_s(const struct cJSON *o, const char *key);
double rp_n(const struct cJSON *o, const char *key, double dflt);
/* "ran", "cached", "failed", "skipped" (or "not run") from a stage's "cache" */
const char *rp_state(const struct cJSON *stage);
/* Milliseconds since 1970 of "…T…Z" (ISO 8601 UTC, with milliseconds); -1 when not one. */
long long rp_iso_ms(const char *iso);
/* The schema default of parameter `name` of stage function `fn`, or NULL (a new cJSON the
 * caller deletes). */
struct cJSON *rp_default(const uf_registry *reg, const char *fn, const char *name);
/* 1 when a and b are the same JSON value */
int rp_same(const struct cJSON *a, const struct cJSON *b);
/* The path of a published file relative to its results folder (provenance paths are
 * absolute under workflow.results). */
const char *rp_rel(const struct cJSON *prov, const char *published);

/* the page: <head> with the style, the provenance marker (hex, may be NULL), the title */
void rp_head(rb *b, const char *title, const char *prov_hex);
void rp_tail(rb *b, const char *footer);
/* one figure: <figure> with an <img> data URI, or the note when it has no image */
void rp_figure(rb *b, const uf_figure *f);
/* the figures of group `group`, in a grid; returns how many */
int rp_figures(rb *b, const uf_figures *figs, const char *group);
/* href of a file of results folder `dir` seen from the page at out_dir (relative when the
 * page is in dir, else a file:// URI), escaped */
void rp_href(rb *b, const char *dir, const char *rel, const char *out_dir);

/* The figures of one run through the kit (empty without one); 0 or an error. */
int rp_kit_figures(const uf_report_opts *o, const struct cJSON *prov, const char *dir, uf_figures *out, uf_error *err);

/* The comparison page of A and B into b (engine/report_compare.c). */
int rp_compare(rb *b, const uf_report_opts *o, const struct cJSON *pa, const struct cJSON *pb, const char *out_dir,
               uf_error *err);

#endif
