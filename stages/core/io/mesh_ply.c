/* stages/core/io/mesh_ply.c: PLY reader (ascii, binary little and big endian) and the
 * canonical writer.
 *
 * Reader: any element and property layout.  From element "vertex" it takes x y z (any
 * numeric type), red green blue [alpha] (integers 0..255, or floats as fractions per
 * to_rgba) and every other scalar property as a named vertex scalar; from element "face"
 * the list "vertex_indices" (or "vertex_index"), fan-triangulated.  Other elements and list
 * properties are skipped.  Counts are checked against the bytes after the header (a binary
 * row takes at least the sum of its scalar sizes, an ascii value at least 2 bytes) before
 * anything is allocated, and every read is bounds-checked.  Errors give the line (ascii)
 * or the byte offset (binary).
 * Writer: binary little-endian with a fixed header (see mesh_io.h), bytes assembled
 * explicitly so the file does not depend on the host's byte order.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/io/ply_header.h"
#include "stages/core/io/mesh_scan.h"

/* ---- body cursor: one value at a time, ascii or binary ---------------------------------- */

typedef struct ply_cursor {
    const char *p, *begin, *end;
    int format;       /* PLY_ASCII, PLY_LE, PLY_BE */
    int line;         /* ascii: line of the last token */
    const char *name;
} ply_cursor;

static void cursor_loc(const ply_cursor *c, uf_loc *loc) {
    loc->file = c->name;
    loc->line = c->format == PLY_ASCII ? c->line : 0;
    loc->col = 0;
}

static int read_value(ply_cursor *c, int type, double *out, uf_error *err) {
    uf_loc loc;
    cursor_loc(c, &loc);
    if (c->format == PLY_ASCII) {
        while (c->p < c->end && (*c->p == ' ' || *c->p == '\t' || *c->p == '\r' || *c->p == '\n')) {
            if (*c->p == '\n') c->line++;
            c->p++;
        }
        const char *t = c->p;
        while (c->p < c->end && !(*c->p == ' ' || *c->p == '\t' || *c->p == '\r' || *c->p == '\n')) c->p++;
        size_t len = (size_t)(c->p - t);
        loc.line = c->line;
        if (!len) return UF_ERR(err, UF_EINVAL, &loc, "file ends in the middle of the data");
        if (geo_scan_double(t, len, out))
            return UF_ERR(err, UF_EINVAL, &loc, "expected a number, got '%.*s'", (int)(len > 32 ? 32 : len), t);
        if (type != PLY_F32 && type != PLY_F64 && *out != floor(*out))
            return UF_ERR(err, UF_EINVAL, &loc, "expected an integer, got '%.*s'", (int)(len > 32 ? 32 : len), t);
        return 0;
    }
    size_t n = ply_type_size(type);
    if ((size_t)(c->end - c->p) < n)
        return UF_ERR(err, UF_EINVAL, &loc, "'%s' is truncated at byte %zu", c->name ? c->name : "the PLY file",
                      (size_t)(c->p - c->begin));
    unsigned char b[8];
    for (size_t i = 0; i < n; i++) b[i] = (unsigned char)c->p[c->format == PLY_LE ? i : n - 1 - i];
    c->p += n;
    uint64_t u = 0;
    for (size_t i = n; i-- > 0;) u = (u << 8) | b[i];
    switch (type) {
    case PLY_I8: *out = (int8_t)u; break;
    case PLY_U8: *out = (uint8_t)u; break;
    case PLY_I16: *out = (int16_t)u; break;
    case PLY_U16: *out = (uint16_t)u; break;
    case PLY_I32: *out = (int32_t)u; break;
    case PLY_U32: *out = (uint32_t)u; break;
    case PLY_F32: { uint32_t w = (uint32_t)u; float f; memcpy(&f, &w, 4); *out = f; break; }
    default: { double d; memcpy(&d, &u, 8); *out = d; break; }
    }
    return 0;
}

static size_t cursor_offset(const ply_cursor *c) { return (size_t)(c->p - c->begin); }

/* Reads a list count and checks it against the bytes left. */
static int read_count(ply_cursor *c, const ply_prop *pr, long long *k, uf_error *err) {
    double v;
    int rc = read_value(c, pr->count_type, &v, err);
    if (rc) return rc;
    uf_loc loc;
    cursor_loc(c, &loc);
    size_t left = (size_t)(c->end - c->p), item = c->format == PLY_ASCII ? 1 : ply_type_size(pr->type);
    if (v < 0 || v != floor(v) || v > (double)(left / item + 1) || v > GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, &loc, "list '%s' has an invalid length %.0f (byte %zu)", pr->name, v, cursor_offset(c));
    *k = (long long)v;
    return 0;
}

static int skip_prop(ply_cursor *c, const ply_prop *pr, uf_error *err) {
    double v;
    if (!pr->is_list) return read_value(c, pr->type, &v, err);
    long long k;
    int rc = read_count(c, pr, &k, err);
    for (long long j = 0; !rc && j < k; j++) rc = read_value(c, pr->type, &v, err);
    return rc;
}

/* ---- elements ---------------------------------------------------------------------------- */

typedef struct vertex_slots {
    int xyz[3], rgba[4];    /* property index of x y z, red green blue alpha, or -1 */
    int *scalar_of;         /* property index → scalar slot, or -1 */
} vertex_slots;

static int read_vertices(ply_cursor *c, const ply_elem *el, const vertex_slots *vs, geo_mesh *m,
                         double **sc, double *col, uf_error *err) {
    for (long long i = 0; i < el->count; i++)
        for (int j = 0; j < el->nprops; j++) {
            const ply_prop *pr = &el->props[j];
            if (pr->is_list) { int rc = skip_prop(c, pr, err); if (rc) return rc; continue; }
            double v;
            int rc = read_value(c, pr->type, &v, err);
            if (rc) return rc;
            for (int a = 0; a < 3; a++)
                if (vs->xyz[a] == j) {
                    if (!isfinite(v)) {
                        uf_loc loc;
                        cursor_loc(c, &loc);
                        return UF_ERR(err, UF_EINVAL, &loc, "vertex %lld has a non-finite coordinate (byte %zu)",
                                      i, cursor_offset(c));
                    }
                    m->V[3 * i + a] = v;
                }
            for (int a = 0; a < 4; a++)
                if (vs->rgba[a] == j) col[4 * i + a] = v;
            if (vs->scalar_of[j] >= 0) sc[vs->scalar_of[j]][i] = v;
        }
    return 0;
}

static int read_faces(ply_cursor *c, const ply_elem *el, int list, long long nv, geo_tri_buf *tris, uf_error *err) {
    long long *idx = NULL;
    size_t cap = 0;
    int rc = 0;
    for (long long i = 0; !rc && i < el->count; i++)
        for (int j = 0; !rc && j < el->nprops; j++) {
            const ply_prop *pr = &el->props[j];
            if (j != list) { rc = skip_prop(c, pr, err); continue; }
            long long k;
            rc = read_count(c, pr, &k, err);
            uf_loc loc;
            cursor_loc(c, &loc);
            if (!rc && k < 3)
                rc = UF_ERR(err, UF_EINVAL, &loc, "face %lld has %lld vertices, at least 3 are needed (byte %zu)",
                            i, k, cursor_offset(c));
            if (!rc && (size_t)k > cap) {
                long long *n = realloc(idx, (size_t)k * sizeof *n);
                if (!n) rc = UF_ERR(err, UF_ENOMEM, &loc, "out of memory for a face");
                else { idx = n; cap = (size_t)k; }
            }
            for (long long a = 0; !rc && a < k; a++) {
                double v;
                rc = read_value(c, pr->type, &v, err);
                cursor_loc(c, &loc);
                if (!rc && (v < 0 || v >= (double)nv || v != floor(v)))
                    rc = UF_ERR(err, UF_EINVAL, &loc, "face %lld has vertex index %.0f out of range (%lld vertices, byte %zu)",
                                i, v, nv, cursor_offset(c));
                if (!rc) idx[a] = (long long)v;
            }
            if (!rc) rc = geo_tri_push(tris, idx, (int)k, &loc, err);
        }
    free(idx);
    return rc;
}

static int skip_element(ply_cursor *c, const ply_elem *el, uf_error *err) {
    int rc = 0;
    for (long long i = 0; !rc && el->nprops && i < el->count; i++)
        for (int j = 0; !rc && j < el->nprops; j++) rc = skip_prop(c, &el->props[j], err);
    return rc;
}

/* ---- the mesh ---------------------------------------------------------------------------- */

static int find_prop(const ply_elem *el, const char *name) {
    for (int j = 0; el && j < el->nprops; j++)
        if (strcmp(el->props[j].name, name) == 0) return j;
    return -1;
}

static int setup_vertex(const ply_header *h, const ply_elem *ve, vertex_slots *vs, geo_mesh *m,
                        double ***sc, int *nsc, double **col, uf_error *err) {
    static const char *const kXyz[3] = {"x", "y", "z"}, *const kRgba[4] = {"red", "green", "blue", "alpha"};
    uf_loc loc = {h->name, h->vertex_line, 0};
    long long nv = ve ? ve->count : 0;
    for (int a = 0; a < 3; a++) {
        vs->xyz[a] = find_prop(ve, kXyz[a]);
        if (ve && (vs->xyz[a] < 0 || ve->props[vs->xyz[a]].is_list))
            return UF_ERR(err, UF_EINVAL, &loc, "element 'vertex' has no scalar property '%s'", kXyz[a]);
    }
    for (int a = 0; a < 4; a++) {
        vs->rgba[a] = find_prop(ve, kRgba[a]);
        if (vs->rgba[a] >= 0 && ve->props[vs->rgba[a]].is_list) vs->rgba[a] = -1;
    }
    if (vs->rgba[0] < 0 || vs->rgba[1] < 0 || vs->rgba[2] < 0) vs->rgba[0] = vs->rgba[1] = vs->rgba[2] = vs->rgba[3] = -1;
    int rc = geo_mesh_alloc(m, (int)nv, 0, err);
    int np = ve ? ve->nprops : 0;
    vs->scalar_of = malloc((size_t)(np ? np : 1) * sizeof *vs->scalar_of);
    *sc = calloc((size_t)(np ? np : 1), sizeof **sc);
    if (!rc && (!vs->scalar_of || !*sc)) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the vertex properties");
    for (int j = 0; !rc && j < np; j++) {
        int used = ve->props[j].is_list;
        for (int a = 0; a < 3; a++) used |= vs->xyz[a] == j;
        for (int a = 0; a < 4; a++) used |= vs->rgba[a] == j;
        vs->scalar_of[j] = used ? -1 : (*nsc)++;
        if (used) continue;
        (*sc)[vs->scalar_of[j]] = calloc((size_t)(nv ? nv : 1), sizeof(double));
        if (!(*sc)[vs->scalar_of[j]]) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex scalars");
    }
    if (!rc && vs->rgba[0] >= 0) {
        *col = malloc((size_t)(nv ? nv : 1) * 4 * sizeof **col);
        if (!*col) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
        for (long long i = 0; !rc && i < nv; i++) (*col)[4 * i + 3] = 255;
    }
    return rc;
}

/* Colours: integer-typed channels are taken as they are; float channels as to_rgba. */
static int finish_colours(const ply_header *h, const ply_elem *ve, const vertex_slots *vs, const double *col,
                          geo_mesh *m, uf_error *err) {
    uf_loc loc = {h->name, h->vertex_line, 0};
    size_t nv = (size_t)m->nv;
    m->rgba = malloc(nv ? nv * 4 : 4);
    double *ch = malloc((nv ? nv : 1) * sizeof *ch);
    uint8_t *tmp = malloc(nv ? nv : 1);
    int rc = (!m->rgba || !ch || !tmp) ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours") : 0;
    for (int a = 0; !rc && a < 4; a++) {
        if (vs->rgba[a] < 0) continue; /* alpha absent: stays 255 */
        int type = ve->props[vs->rgba[a]].type;
        for (size_t i = 0; i < nv; i++) ch[i] = col[4 * i + a];
        if (type == PLY_F32 || type == PLY_F64) {
            if (geo_scan_colours(ch, nv, tmp)) rc = UF_ERR(err, UF_EINVAL, &loc, "vertex colours out of range");
        } else
            for (size_t i = 0; i < nv; i++) {
                if (ch[i] < 0 || ch[i] > 255) { rc = UF_ERR(err, UF_EINVAL, &loc, "vertex colour %.0f out of range [0, 255]", ch[i]); break; }
                tmp[i] = (uint8_t)ch[i];
            }
        for (size_t i = 0; !rc && i < nv; i++) m->rgba[4 * i + a] = tmp[i];
    }
    for (size_t i = 0; !rc && vs->rgba[3] < 0 && i < nv; i++) m->rgba[4 * i + 3] = 255;
    free(ch);
    free(tmp);
    return rc;
}

int geo_mesh_parse_ply(const char *buf, size_t len, const char *name, geo_mesh *out, uf_error *err) {
    geo_mesh_free(out);
    ply_header h;
    int rc = ply_header_parse(buf, len, name, &h, err);
    if (rc) {
        ply_header_free(&h);
        return rc;
    }
    const ply_elem *ve = NULL, *fe = NULL;
    for (int i = 0; i < h.nelems; i++) {
        if (!ve && strcmp(h.elems[i].name, "vertex") == 0) ve = &h.elems[i];
        if (!fe && strcmp(h.elems[i].name, "face") == 0) fe = &h.elems[i];
    }
    int list = find_prop(fe, "vertex_indices");
    if (list < 0) list = find_prop(fe, "vertex_index");
    uf_loc floc = {name, h.face_line, 0};
    if (fe && (list < 0 || !fe->props[list].is_list))
        rc = UF_ERR(err, UF_EINVAL, &floc, "element 'face' has no list property 'vertex_indices'");
    vertex_slots vs = {{-1, -1, -1}, {-1, -1, -1, -1}, NULL};
    double **sc = NULL, *col = NULL;
    int nsc = 0;
    geo_tri_buf tris = {0};
    if (!rc) rc = setup_vertex(&h, ve, &vs, out, &sc, &nsc, &col, err);
    ply_cursor c = {buf + h.body, buf, buf + len, h.format, h.body_line, name};
    for (int i = 0; !rc && i < h.nelems; i++) {
        const ply_elem *el = &h.elems[i];
        if (el == ve) rc = read_vertices(&c, el, &vs, out, sc, col, err);
        else if (el == fe) rc = read_faces(&c, el, list, ve ? ve->count : 0, &tris, err);
        else rc = skip_element(&c, el, err);
    }
    if (!rc) {
        free(out->F);
        out->F = tris.F ? tris.F : malloc(3 * sizeof *out->F);
        out->nf = (int)tris.nf;
        tris.F = NULL;
        if (!out->F) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for faces");
    }
    if (!rc && col) rc = finish_colours(&h, ve, &vs, col, out, err);
    for (int j = 0; !rc && ve && j < ve->nprops; j++)
        if (vs.scalar_of[j] >= 0) {
            uf_error ignore; /* a PLY name that is not an identifier is not kept as a scalar */
            uf_error_clear(&ignore);
            int r2 = geo_mesh_set_scalar(out, ve->props[j].name, sc[vs.scalar_of[j]], &ignore);
            if (r2 == UF_ENOMEM) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex scalars");
        }
    for (int j = 0; sc && j < nsc; j++) free(sc[j]);
    free(sc);
    free(col);
    free(vs.scalar_of);
    geo_tri_free(&tris);
    ply_header_free(&h);
    if (rc) geo_mesh_free(out);
    return rc;
}

/* ---- canonical writer ---------------------------------------------------------------------- */

static void put_le(unsigned char *p, uint64_t u, int n) {
    for (int i = 0; i < n; i++) p[i] = (unsigned char)(u >> (8 * i));
}

static void put_f64(unsigned char *p, double d) {
    uint64_t u;
    memcpy(&u, &d, 8);
    put_le(p, u, 8);
}

int geo_mesh_write_ply(const char *path, const geo_mesh *m, uf_error *err) {
    uf_loc loc = {path, 0, 0};
    int rc = geo_mesh_check(m, err);
    if (rc) return rc;
    FILE *f = fopen(path, "wb");
    if (!f) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    fprintf(f, "ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
               "property double x\nproperty double y\nproperty double z\n", m->nv);
    if (m->rgba)
        fputs("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n", f);
    for (int s = 0; s < m->n_scalars; s++) fprintf(f, "property double %s\n", m->scalar_names[s]);
    fprintf(f, "element face %d\nproperty list uchar int vertex_indices\nend_header\n", m->nf);
    size_t row = 24 + (m->rgba ? 4 : 0) + 8 * (size_t)m->n_scalars;
    unsigned char *b = malloc(row > 13 ? row : 13);
    if (!b) { fclose(f); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path); }
    for (int i = 0; i < m->nv; i++) {
        unsigned char *p = b;
        for (int a = 0; a < 3; a++, p += 8) put_f64(p, m->V[3 * (size_t)i + a]);
        if (m->rgba) { memcpy(p, m->rgba + 4 * (size_t)i, 4); p += 4; }
        for (int s = 0; s < m->n_scalars; s++, p += 8) put_f64(p, m->scalars[s][i]);
        fwrite(b, 1, row, f);
    }
    for (int i = 0; i < m->nf; i++) {
        b[0] = 3;
        for (int a = 0; a < 3; a++) put_le(b + 1 + 4 * a, (uint32_t)m->F[3 * (size_t)i + a], 4);
        fwrite(b, 1, 13, f);
    }
    free(b);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) return UF_ERR(err, UF_EIO, &loc, "cannot write '%s'", path);
    return 0;
}
