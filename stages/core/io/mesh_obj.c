/* stages/core/io/mesh_obj.c: Wavefront OBJ reader and trimesh-style writer.
 *
 * Reader (the subset trimesh 4.x reads, see docs/COMPATIBILITY.md):
 *   v x y z [r g b]   ≥ 6 numbers: columns 3–5 are a colour; 4 or 5: only x y z are used.
 *                     Colours are kept only when every v line has one (uint8 as to_rgba).
 *   f a b c ...       corners "v", "v/vt", "v//vn" or "v/vt/vn"; 1-based; negative indices
 *                     are relative (−1 = the last vertex defined above the line, as the OBJ
 *                     specification says); polygons fan-triangulated (mesh_scan.h).
 *   everything else   (vt, vn, o, g, usemtl, mtllib, s, l, comments) is skipped.
 *   CRLF and backslash-continued lines are accepted.  Only vertices referenced by a face
 *   are kept, in file order, and the faces are re-indexed.
 * Writer (trimesh export_obj, digits=8): a header comment, "v x y z[ r g b]" with %.8f
 * and colours as c/255, "f a b c" 1-based, and a final empty line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/io/mesh_scan.h"

typedef struct obj_reader {
    double *V, *C;          /* positions and colours as read, nv×3 each (C may lag) */
    size_t nv, cap;
    int all_coloured;       /* every v line so far had ≥ 6 numbers */
    geo_tri_buf tris;
    long long max_index;    /* largest 0-based positive index seen, and its line */
    int max_index_line;
} obj_reader;

static int push_vertex(obj_reader *r, const double *x, int ncol, const uf_loc *loc, uf_error *err) {
    if (r->nv >= (size_t)GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, loc, "more than %d vertices", GEO_MESH_MAX_ELEMS);
    if (r->nv == r->cap) {
        size_t cap = r->cap ? r->cap * 2 : 1024;
        double *V = realloc(r->V, cap * 3 * sizeof *V);
        if (V) r->V = V;
        double *C = V ? realloc(r->C, cap * 3 * sizeof *C) : NULL;
        if (!C) return UF_ERR(err, UF_ENOMEM, loc, "out of memory for %zu vertices", cap);
        r->C = C;
        r->cap = cap;
    }
    memcpy(r->V + 3 * r->nv, x, 3 * sizeof *x);
    if (ncol >= 6) memcpy(r->C + 3 * r->nv, x + 3, 3 * sizeof *x);
    else r->all_coloured = 0;
    r->nv++;
    return 0;
}

static int parse_v(obj_reader *r, const char *p, const char *e, const uf_loc *loc, uf_error *err) {
    double x[6];
    int n = 0;
    size_t len;
    for (const char *t = geo_scan_token(&p, e, &len); len; t = geo_scan_token(&p, e, &len)) {
        double v;
        if (geo_scan_double(t, len, &v))
            return UF_ERR(err, UF_EINVAL, loc, "expected a number in vertex line, got '%.*s'", (int)(len > 32 ? 32 : len), t);
        if (n < 6) x[n] = v;
        n++;
    }
    if (n < 3) return UF_ERR(err, UF_EINVAL, loc, "vertex line has %d numbers, expected at least 3", n);
    for (int i = 0; i < 3; i++)
        if (!isfinite(x[i])) return UF_ERR(err, UF_EINVAL, loc, "vertex has a non-finite coordinate");
    return push_vertex(r, x, n, loc, err);
}

/* One face corner "a", "a/t", "a//n" or "a/t/n"; returns 0 with the vertex index in *a. */
static int corner_index(const char *t, size_t len, long long *a) {
    const char *s1 = memchr(t, '/', len);
    size_t la = s1 ? (size_t)(s1 - t) : len;
    if (geo_scan_int(t, la, a)) return -1;
    if (!s1) return 0;
    const char *rest = s1 + 1, *end = t + len;
    const char *s2 = memchr(rest, '/', (size_t)(end - rest));
    long long dummy;
    size_t lt = s2 ? (size_t)(s2 - rest) : (size_t)(end - rest);
    if (lt && geo_scan_int(rest, lt, &dummy)) return -1;
    if (!s2) return lt ? 0 : -1;   /* "a/" is malformed */
    size_t ln = (size_t)(end - s2 - 1);
    return geo_scan_int(s2 + 1, ln, &dummy) ? -1 : 0;
}

static int parse_f(obj_reader *r, const char *p, const char *e, const uf_loc *loc, uf_error *err) {
    long long stack_idx[16], *idx = stack_idx;
    int k = 0, cap = 16, rc = 0;
    size_t len;
    for (const char *t = geo_scan_token(&p, e, &len); len; t = geo_scan_token(&p, e, &len)) {
        long long a;
        if (corner_index(t, len, &a)) {
            rc = UF_ERR(err, UF_EINVAL, loc, "malformed face corner '%.*s'", (int)(len > 32 ? 32 : len), t);
            goto done;
        }
        if (a == 0) {
            rc = UF_ERR(err, UF_EINVAL, loc, "face vertex index 0 is invalid (OBJ indices start at 1)");
            goto done;
        }
        if (a < 0) {
            /* relative: −1 is the most recent vertex defined before this line */
            a += (long long)r->nv;
            if (a < 0) {
                rc = UF_ERR(err, UF_EINVAL, loc, "relative face index '%.*s' points before the first vertex",
                            (int)(len > 32 ? 32 : len), t);
                goto done;
            }
        } else {
            a -= 1;
            if (a >= GEO_MESH_MAX_ELEMS) {
                rc = UF_ERR(err, UF_EINVAL, loc, "face vertex index '%.*s' is out of range", (int)(len > 32 ? 32 : len), t);
                goto done;
            }
            if (a > r->max_index) { r->max_index = a; r->max_index_line = loc->line; }
        }
        if (k == GEO_MESH_MAX_ELEMS) {
            rc = UF_ERR(err, UF_EINVAL, loc, "face has more than %d corners", GEO_MESH_MAX_ELEMS);
            goto done;
        }
        if (k == cap) {
            long long *n = malloc((size_t)cap * 2 * sizeof *n);
            if (!n) { rc = UF_ERR(err, UF_ENOMEM, loc, "out of memory for a face"); goto done; }
            memcpy(n, idx, (size_t)k * sizeof *n);
            if (idx != stack_idx) free(idx);
            idx = n;
            cap *= 2;
        }
        idx[k++] = a;
    }
    if (k < 3) rc = UF_ERR(err, UF_EINVAL, loc, "face has %d vertices, at least 3 are needed", k);
    else rc = geo_tri_push(&r->tris, idx, k, loc, err);
done:
    if (idx != stack_idx) free(idx);
    return rc;
}

/* Keeps the referenced vertices in file order and re-indexes the faces. */
static int build_mesh(obj_reader *r, const char *name, geo_mesh *out, uf_error *err) {
    uf_loc loc = {name, r->max_index_line, 0};
    if (r->nv == 0 && r->tris.nf == 0) {
        loc.line = 0;
        return UF_ERR(err, UF_EINVAL, &loc, "no vertex or face lines: not an OBJ mesh");
    }
    if (r->tris.nf && r->max_index >= (long long)r->nv)
        return UF_ERR(err, UF_EINVAL, &loc, "face vertex index %lld is out of range (%zu vertices)",
                      r->max_index + 1, r->nv);
    int32_t *map = malloc((r->nv ? r->nv : 1) * sizeof *map);
    if (!map) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu vertices", r->nv);
    for (size_t i = 0; i < r->nv; i++) map[i] = -1;
    for (size_t i = 0; i < 3 * r->tris.nf; i++) map[r->tris.F[i]] = 0;
    int nv = 0;
    for (size_t i = 0; i < r->nv; i++)
        if (map[i] == 0) map[i] = nv++;
    int rc = geo_mesh_alloc(out, nv, (int)r->tris.nf, err);
    if (!rc && r->all_coloured && nv) {
        out->rgba = malloc((size_t)nv * 4);
        if (!out->rgba) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
    }
    double *col = NULL;
    if (!rc && out->rgba) {
        col = malloc((size_t)nv * 3 * sizeof *col);
        if (!col) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
    }
    if (!rc) {
        for (size_t i = 0; i < r->nv; i++) {
            if (map[i] < 0) continue;
            memcpy(out->V + 3 * (size_t)map[i], r->V + 3 * i, 3 * sizeof(double));
            if (col) memcpy(col + 3 * (size_t)map[i], r->C + 3 * i, 3 * sizeof(double));
        }
        for (size_t i = 0; i < 3 * r->tris.nf; i++) out->F[i] = map[r->tris.F[i]];
    }
    if (!rc && col) {
        uint8_t *rgb = malloc((size_t)nv * 3);
        if (!rgb) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
        else if (geo_scan_colours(col, (size_t)nv * 3, rgb)) {
            uf_loc l0 = {name, 0, 0};
            rc = UF_ERR(err, UF_EINVAL, &l0, "vertex colours must be fractions in [0, 1] or integers in [0, 255]");
        } else
            for (int i = 0; i < nv; i++) {
                memcpy(out->rgba + 4 * (size_t)i, rgb + 3 * (size_t)i, 3);
                out->rgba[4 * (size_t)i + 3] = 255;
            }
        free(rgb);
    }
    free(col);
    free(map);
    if (rc) geo_mesh_free(out);
    return rc;
}

static int keyword_is(const char *t, size_t len, const char *kw) {
    return len == strlen(kw) && memcmp(t, kw, len) == 0;
}

int geo_mesh_parse_obj(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err) {
    geo_mesh_free(out);
    obj_reader r;
    memset(&r, 0, sizeof r);
    r.all_coloured = 1;
    r.max_index = -1;
    geo_scan s;
    geo_scan_init(&s, buf, len, name, GEO_SCAN_CONTINUATIONS);
    const char *b, *e;
    int line = 0, got, rc = 0;
    while (!rc && (got = geo_scan_line(&s, &b, &e, &line, err)) == 1) {
        uf_loc loc = {name, line, 0};
        const char *p = b;
        size_t tl;
        const char *t = geo_scan_token(&p, e, &tl);
        if (keyword_is(t, tl, "v")) rc = parse_v(&r, p, e, &loc, err);
        else if (keyword_is(t, tl, "f")) rc = parse_f(&r, p, e, &loc, err);
        else if (tl && memchr(t, '\0', tl)) rc = UF_ERR(err, UF_EINVAL, &loc, "binary data in an OBJ file");
    }
    if (got < 0) rc = got;
    if (!rc) rc = build_mesh(&r, name, out, err);
    geo_scan_free(&s);
    free(r.V);
    free(r.C);
    geo_tri_free(&r.tris);
    return rc;
}

int geo_mesh_write_obj(const char *path, const geo_mesh *m, uf_error *err) {
    uf_loc loc = {path, 0, 0};
    FILE *f = fopen(path, "wb");
    if (!f) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    fputs("# https://github.com/mikedh/trimesh\n", f);
    for (int i = 0; i < m->nv; i++) {
        const double *v = m->V + 3 * (size_t)i;
        fprintf(f, "v %.8f %.8f %.8f", v[0], v[1], v[2]);
        if (m->rgba) {
            const uint8_t *c = m->rgba + 4 * (size_t)i;
            fprintf(f, " %.8f %.8f %.8f", c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
        }
        fputc('\n', f);
    }
    for (int i = 0; i < m->nf; i++) {
        const int32_t *t = m->F + 3 * (size_t)i;
        fprintf(f, "f %d %d %d\n", (int)t[0] + 1, (int)t[1] + 1, (int)t[2] + 1);
    }
    fputc('\n', f);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    return 0;
}
