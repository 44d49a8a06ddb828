/* engine/report_html.c: the report's text buffer, escaping, base64, look-ups, page frame
 * and figures (see report_internal.h). */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>
#include <openssl/evp.h>

#include "engine/crate_internal.h"
#include "engine/hash.h"
#include "engine/report_internal.h"

/* ---- the buffer ---- */

static int room(rb *b, size_t n) {
    if (b->oom) return 0;
    if (b->n + n + 1 <= b->cap) return 1;
    size_t cap = b->cap ? b->cap : 1 << 16;
    while (cap < b->n + n + 1) cap *= 2;
    char *p = realloc(b->p, cap);
    if (!p) return b->oom = 1, 0;
    b->p = p, b->cap = cap;
    return 1;
}

void rb_putn(rb *b, const char *s, size_t n) {
    if (!room(b, n)) return;
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

void rb_put(rb *b, const char *s) { rb_putn(b, s, strlen(s)); }

void rb_printf(rb *b, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (k < 0 || !room(b, (size_t)k)) return;
    va_start(ap, fmt);
    vsnprintf(b->p + b->n, (size_t)k + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)k;
}

void rb_esc(rb *b, const char *s) {
    for (const char *p = s ? s : ""; *p;) {
        size_t k = strcspn(p, "&<>\"");
        rb_putn(b, p, k);
        p += k;
        if (!*p) break;
        rb_put(b, *p == '&' ? "&amp;" : *p == '<' ? "&lt;" : *p == '>' ? "&gt;" : "&quot;");
        p++;
    }
}

void rb_base64(rb *b, const unsigned char *d, size_t n) {
    for (size_t off = 0; off < n;) { /* in blocks, so an int count never overflows */
        size_t k = n - off > (3u << 20) ? 3u << 20 : n - off;
        if (!room(b, 4 * ((k + 2) / 3))) return;
        int w = EVP_EncodeBlock((unsigned char *)b->p + b->n, d + off, (int)k);
        b->n += (size_t)w;
        b->p[b->n] = '\0';
        off += k;
    }
}

void rb_value(rb *b, const cJSON *v) {
    if (cJSON_IsString(v)) { rb_esc(b, v->valuestring); return; }
    char *t = v ? cJSON_PrintUnformatted(v) : NULL;
    rb_esc(b, t ? t : "null");
    free(t);
}

void rb_size(rb *b, long long n) {
    if (n < 1000) rb_printf(b, "%lld B", n);
    else if (n < 1000000) rb_printf(b, "%.1f kB", (double)n / 1e3);
    else if (n < 1000000000) rb_printf(b, "%.1f MB", (double)n / 1e6);
    else rb_printf(b, "%.2f GB", (double)n / 1e9);
}

void rb_seconds(rb *b, double s) {
    if (s < 0.01) rb_printf(b, "%.1f ms", s * 1e3);
    else if (s < 60) rb_printf(b, "%.2f s", s);
    else if (s < 3600) rb_printf(b, "%d min %02d s", (int)(s / 60), (int)s % 60);
    else rb_printf(b, "%d h %02d min", (int)(s / 3600), (int)(s / 60) % 60);
}

/* ---- look-ups ---- */

const char *rp_s(const cJSON *o, const char *key) { return cg_s(o, key); }

double rp_n(const cJSON *o, const char *key, double dflt) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : dflt;
}

const char *rp_state(const cJSON *s) {
    const char *c = rp_s(s, "cache");
    if (!c) return "not run";
    if (!strcmp(c, "miss")) return "ran";
    if (!strcmp(c, "hit")) return "cached";
    if (!strcmp(c, "failed") || !strcmp(c, "skipped")) return c;
    return "not run";
}

long long rp_iso_ms(const char *iso) {
    struct tm tm = {0};
    int ms = 0;
    if (!iso || sscanf(iso, "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                       &tm.tm_sec, &ms) != 7)
        return -1;
    tm.tm_year -= 1900, tm.tm_mon -= 1;
    return (long long)timegm(&tm) * 1000 + ms;
}

cJSON *rp_default(const uf_registry *reg, const char *fn, const char *name) {
    const char *text = reg && fn ? uf_registry_schema(reg, fn) : NULL;
    cJSON *s = text ? cJSON_Parse(text) : NULL;
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(s, "properties"), name);
    cJSON *d = p ? cJSON_GetObjectItemCaseSensitive(p, "default") : NULL;
    cJSON *out = d ? cJSON_Duplicate(d, 1) : p ? cJSON_CreateNull() : NULL; /* no default: null (docs/workflow-format.md) */
    cJSON_Delete(s);
    return out;
}

int rp_same(const cJSON *a, const cJSON *b) {
    if (!a || !b) return a == b;
    char *x = uf_json_canonical(a), *y = uf_json_canonical(b);
    int same = x && y && strcmp(x, y) == 0;
    free(x), free(y);
    return same;
}

const char *rp_rel(const cJSON *prov, const char *published) {
    const char *res = rp_s(cJSON_GetObjectItemCaseSensitive(prov, "workflow"), "results");
    size_t n = res ? strlen(res) : 0;
    return n && !strncmp(published, res, n) && published[n] == '/' ? published + n + 1 : published;
}

/* ---- the frame ---- */

static const char kStyle[] =
    "body{font:14px/1.45 system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;color:#1d232a;margin:0 auto;"
    "max-width:1240px;padding:16px 24px 48px}\n"
    "h1{font-size:26px;margin:8px 0 2px}h2{font-size:19px;margin:28px 0 10px;border-bottom:1px solid #d8dde3;"
    "padding-bottom:4px}h3{font-size:15px;margin:16px 0 6px}\n"
    "nav a{margin-right:14px}a{color:#1558a6}code,pre{font:12px/1.4 ui-monospace,SFMono-Regular,Menlo,monospace}\n"
    "pre{background:#f4f6f8;padding:8px 10px;overflow-x:auto;white-space:pre-wrap;word-break:break-all}\n"
    "table{border-collapse:collapse;margin:6px 0 12px;font-size:13px}th,td{border:1px solid #d8dde3;"
    "padding:3px 8px;text-align:left;vertical-align:top}th{background:#f4f6f8}td.num{text-align:right}\n"
    "td.hash{font-family:ui-monospace,monospace;font-size:11px;word-break:break-all;max-width:460px}\n"
    ".badge{display:inline-block;padding:0 7px;border-radius:9px;color:#fff;font-size:12px;font-weight:600}\n"
    ".ran{background:#2e7d32}.cached{background:#1565c0}.failed{background:#c62828}.skipped,.not-run{background:#8a939c}\n"
    ".ok{background:#2e7d32}.cancelled{background:#c62828}\n"
    "tr.changed td{background:#fff6d6}tr.changed td:first-child{font-weight:600}.mark{color:#a15c00;font-weight:600}\n"
    "img.figure[src^=\"data:image/png\"]{image-rendering:pixelated}\n"
    ".grid{display:flex;flex-wrap:wrap;gap:18px}figure{margin:0;max-width:100%}figure img{max-width:100%;height:auto;"
    "border:1px solid #e3e7eb;background:#fff}figcaption{font-size:12px;color:#4a545e;max-width:620px}\n"
    ".note{border:1px dashed #c9a227;padding:8px 10px;background:#fffbea;font-size:13px;max-width:620px}\n"
    "details{border:1px solid #d8dde3;border-radius:4px;margin:6px 0;padding:4px 10px}summary{cursor:pointer}\n"
    ".pair{display:grid;grid-template-columns:1fr 1fr;gap:18px}.muted{color:#6a747e}ul{margin:4px 0 8px}\n"
    "footer{margin-top:36px;font-size:12px;color:#6a747e}\n";

void rp_head(rb *b, const char *title, const char *prov_hex) {
    rb_put(b, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    if (prov_hex) rb_printf(b, "<meta name=\"unwrapflow-provenance-sha256\" content=\"%s\">\n", prov_hex);
    rb_put(b, "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>");
    rb_esc(b, title);
    rb_put(b, "</title>\n<style>\n");
    rb_put(b, kStyle);
    rb_put(b, "</style>\n</head>\n<body>\n");
}

void rp_tail(rb *b, const char *footer) {
    rb_put(b, "<footer>");
    rb_esc(b, footer);
    rb_put(b, "</footer>\n</body>\n</html>\n");
}

void rp_figure(rb *b, const uf_figure *f) {
    rb_put(b, "<figure");
    if (f->id) { rb_put(b, " id=\"fig-"); rb_esc(b, f->id); rb_put(b, "\""); }
    rb_put(b, ">");
    if (f->title) { rb_put(b, "<h3>"); rb_esc(b, f->title); rb_put(b, "</h3>"); }
    if (f->data && f->mime) {
        rb_put(b, "<img class=\"figure\" alt=\"");
        rb_esc(b, f->title ? f->title : f->id);
        rb_printf(b, "\" width=\"%d\" height=\"%d\" src=\"data:", f->width, f->height);
        rb_esc(b, f->mime);
        rb_put(b, ";base64,");
        rb_base64(b, f->data, f->n);
        rb_put(b, "\">");
        if (f->caption) { rb_put(b, "<figcaption>"); rb_esc(b, f->caption); rb_put(b, "</figcaption>"); }
    } else {
        rb_put(b, "<div class=\"note\">");
        rb_esc(b, f->caption ? f->caption : "not drawn");
        rb_put(b, "</div>");
    }
    rb_put(b, "</figure>\n");
}

int rp_figures(rb *b, const uf_figures *figs, const char *group) {
    int k = 0;
    for (size_t i = 0; i < figs->n; i++) {
        if (!figs->v[i].group || strcmp(figs->v[i].group, group) != 0) continue;
        if (!k++) rb_put(b, "<div class=\"grid\">\n");
        rp_figure(b, &figs->v[i]);
    }
    if (k) rb_put(b, "</div>\n");
    return k;
}

void rp_href(rb *b, const char *dir, const char *rel, const char *out_dir) {
    char *enc = NULL;
    if (out_dir && !strcmp(out_dir, dir)) enc = cg_uri_path(rel);
    else {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", dir, rel);
        enc = cg_file_uri(path);
    }
    rb_esc(b, enc ? enc : rel);
    free(enc);
}

void uf_figures_free(uf_figures *f) {
    for (size_t i = 0; f && i < f->n; i++) {
        uf_figure *g = &f->v[i];
        free(g->id), free(g->group), free(g->title), free(g->caption), free(g->mime), free(g->data);
    }
    if (f) free(f->v), f->v = NULL, f->n = 0;
}

int rp_kit_figures(const uf_report_opts *o, const cJSON *prov, const char *dir, uf_figures *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    if (!o->kit || !o->kit->figures) return 0;
    return o->kit->figures(prov, dir, out, err);
}
