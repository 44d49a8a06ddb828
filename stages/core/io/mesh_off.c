/* stages/core/io/mesh_off.c: Object File Format (OFF, COFF) reader and writer.
 *
 *   [# comments, blank lines anywhere; '#' to the end of a line is a comment]
 *   OFF | COFF  [nv nf ne]        the counts may follow on the keyword's line
 *   nv nf ne
 *   x y z [r g b [a]]             nv lines; colours only for COFF (0..1 or 0..255)
 *   k i1 … ik [face colour]       nf lines; 0-based; polygons fan-triangulated
 * All vertices are kept (trimesh does not drop unreferenced OFF vertices).  The counts are
 * checked against the bytes left in the file before anything is allocated: a vertex line
 * takes at least 6 bytes ("0 0 0\n") and a face line at least 2; faces are not allocated
 * ahead, they grow as they are read.
 * Writer: "OFF" (or "COFF" with colours as 0..255 integers), coordinates as %.17g.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/io/mesh_scan.h"

#define CLIP(len) (int)((len) > 32 ? 32 : (len))

/* Next line with at least one token; 1, or 0 at the end, or < 0. */
static int content_line(geo_scan *s, const char **b, const char **e, int *line, uf_error *err) {
    int got;
    while ((got = geo_scan_line(s, b, e, line, err)) == 1) {
        const char *p = *b;
        size_t len;
        geo_scan_token(&p, *e, &len);
        if (len) return 1;
    }
    return got;
}

static int parse_counts(const char *p, const char *e, long long c[3], int *n) {
    size_t len;
    *n = 0;
    for (const char *t = geo_scan_token(&p, e, &len); len; t = geo_scan_token(&p, e, &len)) {
        if (*n == 3 || geo_scan_int(t, len, &c[*n])) return -1;
        (*n)++;
    }
    return 0;
}

typedef struct off_header {
    int coloured;
    long long nv, nf;
} off_header;

static int read_header(geo_scan *s, off_header *h, uf_error *err) {
    const char *b, *e;
    int line = 0, got = content_line(s, &b, &e, &line, err);
    uf_loc loc = {s->name, line, 0};
    if (got < 0) return got;
    if (got == 0) return UF_ERR(err, UF_EINVAL, &loc, "no OFF header: the file has only comments");
    const char *p = b;
    size_t len;
    const char *t = geo_scan_token(&p, e, &len);
    if (len == 3 && strncasecmp(t, "OFF", 3) == 0) h->coloured = 0; /* trimesh: header.upper() */
    else if (len == 4 && strncasecmp(t, "COFF", 4) == 0) h->coloured = 1;
    else return UF_ERR(err, UF_EINVAL, &loc, "expected 'OFF' or 'COFF', got '%.*s'", CLIP(len), t);
    long long c[3];
    int n;
    if (parse_counts(p, e, c, &n)) return UF_ERR(err, UF_EINVAL, &loc, "malformed OFF counts");
    if (n == 0) {
        got = content_line(s, &b, &e, &line, err);
        loc.line = line;
        if (got < 0) return got;
        if (got == 0) return UF_ERR(err, UF_EINVAL, &loc, "file ends before the vertex and face counts");
        if (parse_counts(b, e, c, &n)) return UF_ERR(err, UF_EINVAL, &loc, "malformed OFF counts");
    }
    if (n < 2) return UF_ERR(err, UF_EINVAL, &loc, "expected 'vertices faces edges' counts");
    if (c[0] < 0 || c[1] < 0) return UF_ERR(err, UF_EINVAL, &loc, "negative OFF counts");
    if (c[0] > GEO_MESH_MAX_ELEMS || c[1] > GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, &loc, "header claims %lld vertices and %lld faces, more than %d",
                      c[0], c[1], GEO_MESH_MAX_ELEMS);
    size_t left = (size_t)(s->end - s->p);
    if ((size_t)c[0] * 6 + (size_t)c[1] * 2 > left + 1)
        return UF_ERR(err, UF_EINVAL, &loc,
                      "header claims %lld vertices and %lld faces but only %zu bytes follow", c[0], c[1], left);
    h->nv = c[0];
    h->nf = c[1];
    return 0;
}

static int read_vertices(geo_scan *s, const off_header *h, geo_mesh *m, double *col, int *alpha, uf_error *err) {
    const char *b, *e;
    int line = 0;
    *alpha = 1;
    for (long long i = 0; i < h->nv; i++) {
        int got = content_line(s, &b, &e, &line, err);
        uf_loc loc = {s->name, line, 0};
        if (got < 0) return got;
        if (got == 0) return UF_ERR(err, UF_EINVAL, &loc, "file ends after %lld of %lld vertices", i, h->nv);
        double x[7];
        int n = 0;
        const char *p = b;
        size_t len;
        for (const char *t = geo_scan_token(&p, e, &len); len && n < 7; t = geo_scan_token(&p, e, &len)) {
            if (geo_scan_double(t, len, &x[n]))
                return UF_ERR(err, UF_EINVAL, &loc, "expected a number in vertex line, got '%.*s'", CLIP(len), t);
            n++;
        }
        if (n < 3) return UF_ERR(err, UF_EINVAL, &loc, "vertex line has %d numbers, expected at least 3", n);
        if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
            return UF_ERR(err, UF_EINVAL, &loc, "vertex has a non-finite coordinate");
        memcpy(m->V + 3 * i, x, 3 * sizeof *x);
        if (!col) continue;
        if (n < 6) return UF_ERR(err, UF_EINVAL, &loc, "COFF vertex line needs x y z r g b, has %d numbers", n);
        memcpy(col + 4 * i, x + 3, 3 * sizeof *x);
        col[4 * i + 3] = n >= 7 ? x[6] : 0;
        if (n < 7) *alpha = 0;
    }
    return 0;
}

static int read_faces(geo_scan *s, const off_header *h, geo_tri_buf *tris, uf_error *err) {
    const char *b, *e;
    int line = 0, rc = 0;
    long long *idx = NULL;
    size_t cap = 0;
    for (long long i = 0; !rc && i < h->nf; i++) {
        int got = content_line(s, &b, &e, &line, err);
        uf_loc loc = {s->name, line, 0};
        if (got < 0) { rc = got; break; }
        if (got == 0) { rc = UF_ERR(err, UF_EINVAL, &loc, "file ends after %lld of %lld faces", i, h->nf); break; }
        const char *p = b;
        size_t len;
        const char *t = geo_scan_token(&p, e, &len);
        long long k;
        if (geo_scan_int(t, len, &k)) { rc = UF_ERR(err, UF_EINVAL, &loc, "expected a corner count, got '%.*s'", CLIP(len), t); break; }
        if (k < 3) { rc = UF_ERR(err, UF_EINVAL, &loc, "face has %lld vertices, at least 3 are needed", k); break; }
        if ((size_t)k > (size_t)(e - b) || k > GEO_MESH_MAX_ELEMS) { rc = UF_ERR(err, UF_EINVAL, &loc, "face line is shorter than its %lld corners", k); break; }
        if ((size_t)k > cap) {
            long long *n = realloc(idx, (size_t)k * sizeof *n);
            if (!n) { rc = UF_ERR(err, UF_ENOMEM, &loc, "out of memory for a face"); break; }
            idx = n;
            cap = (size_t)k;
        }
        for (long long j = 0; !rc && j < k; j++) {
            t = geo_scan_token(&p, e, &len);
            if (!len) rc = UF_ERR(err, UF_EINVAL, &loc, "face line has %lld of its %lld corners", j, k);
            else if (geo_scan_int(t, len, &idx[j]))
                rc = UF_ERR(err, UF_EINVAL, &loc, "expected a vertex index, got '%.*s'", CLIP(len), t);
            else if (idx[j] < 0 || idx[j] >= h->nv)
                rc = UF_ERR(err, UF_EINVAL, &loc, "face vertex index %lld is out of range (%lld vertices)", idx[j], h->nv);
        }
        if (!rc) rc = geo_tri_push(tris, idx, (int)k, &loc, err);
    }
    free(idx);
    return rc;
}

int geo_mesh_parse_off(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err) {
    geo_mesh_free(out);
    geo_scan s;
    geo_scan_init(&s, buf, len, name, GEO_SCAN_HASH_COMMENTS);
    off_header h = {0, 0, 0};
    geo_tri_buf tris = {0};
    double *col = NULL;
    int alpha = 0;
    int rc = read_header(&s, &h, err);
    if (!rc) rc = geo_mesh_alloc(out, (int)h.nv, 0, err);
    if (!rc && h.coloured) {
        col = malloc((size_t)(h.nv ? h.nv : 1) * 4 * sizeof *col);
        if (!col) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
    }
    if (!rc) rc = read_vertices(&s, &h, out, col, &alpha, err);
    if (!rc) rc = read_faces(&s, &h, &tris, err);
    if (!rc) {
        free(out->F);
        out->F = tris.F ? tris.F : malloc(3 * sizeof *out->F);
        out->nf = (int)tris.nf;
        tris.F = NULL;
        if (!out->F) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for faces");
    }
    if (!rc && col) {
        out->rgba = malloc((size_t)(h.nv ? h.nv : 1) * 4);
        double *rgb = malloc((size_t)(h.nv ? h.nv : 1) * 3 * sizeof *rgb);
        uint8_t *tmp = malloc((size_t)(h.nv ? h.nv : 1) * 3);
        if (!out->rgba || !rgb || !tmp) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
        for (long long i = 0; !rc && i < h.nv; i++) memcpy(rgb + 3 * i, col + 4 * i, 3 * sizeof *rgb);
        uf_loc l0 = {name, 0, 0};
        if (!rc && geo_scan_colours(rgb, (size_t)h.nv * 3, tmp))
            rc = UF_ERR(err, UF_EINVAL, &l0, "vertex colours must be fractions in [0, 1] or integers in [0, 255]");
        for (long long i = 0; !rc && i < h.nv; i++) {
            memcpy(out->rgba + 4 * i, tmp + 3 * i, 3);
            out->rgba[4 * i + 3] = 255;
            rgb[i] = col[4 * i + 3];
        }
        if (!rc && alpha) {
            if (geo_scan_colours(rgb, (size_t)h.nv, tmp))
                rc = UF_ERR(err, UF_EINVAL, &l0, "vertex alpha must be a fraction in [0, 1] or an integer in [0, 255]");
            for (long long i = 0; !rc && i < h.nv; i++) out->rgba[4 * i + 3] = tmp[i];
        }
        free(rgb);
        free(tmp);
    }
    free(col);
    geo_tri_free(&tris);
    geo_scan_free(&s);
    if (rc) geo_mesh_free(out);
    return rc;
}

int geo_mesh_write_off(const char *path, const geo_mesh *m, uf_error *err) {
    uf_loc loc = {path, 0, 0};
    FILE *f = fopen(path, "wb");
    if (!f) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    fprintf(f, "%s\n%d %d 0\n", m->rgba ? "COFF" : "OFF", m->nv, m->nf);
    for (int i = 0; i < m->nv; i++) {
        const double *v = m->V + 3 * (size_t)i;
        fprintf(f, "%.17g %.17g %.17g", v[0], v[1], v[2]);
        if (m->rgba) {
            const uint8_t *c = m->rgba + 4 * (size_t)i;
            fprintf(f, " %d %d %d %d", c[0], c[1], c[2], c[3]);
        }
        fputc('\n', f);
    }
    for (int i = 0; i < m->nf; i++) {
        const int32_t *t = m->F + 3 * (size_t)i;
        fprintf(f, "3 %d %d %d\n", (int)t[0], (int)t[1], (int)t[2]);
    }
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    return 0;
}
