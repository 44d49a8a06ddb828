/* stages/core/io/ply_header.c: PLY header parsing and the size checks on its counts.
 *
 * The header is read line by line (LF or CRLF) up to "end_header"; it must be text and
 * at most 1 MiB, so a binary blob without a header fails fast instead of being scanned.
 */
#include "stages/core/io/ply_header.h"

#include <stdlib.h>
#include <string.h>

#include "stages/core/mesh/mesh.h"
#include "stages/core/io/mesh_scan.h"

#define MAX_HEADER_BYTES (1u << 20)
#define CLIP(len) (int)((len) > 32 ? 32 : (len))

typedef struct type_name { const char *name; int type; } type_name;
static const type_name kTypes[] = {
    {"char", PLY_I8}, {"int8", PLY_I8}, {"uchar", PLY_U8}, {"uint8", PLY_U8},
    {"short", PLY_I16}, {"int16", PLY_I16}, {"ushort", PLY_U16}, {"uint16", PLY_U16},
    {"int", PLY_I32}, {"int32", PLY_I32}, {"uint", PLY_U32}, {"uint32", PLY_U32},
    {"float", PLY_F32}, {"float32", PLY_F32}, {"double", PLY_F64}, {"float64", PLY_F64},
};

size_t ply_type_size(int type) {
    switch (type) {
    case PLY_I8: case PLY_U8: return 1;
    case PLY_I16: case PLY_U16: return 2;
    case PLY_I32: case PLY_U32: case PLY_F32: return 4;
    default: return 8;
    }
}

static int type_of(const char *t, size_t len) {
    for (size_t i = 0; i < sizeof kTypes / sizeof kTypes[0]; i++)
        if (strlen(kTypes[i].name) == len && memcmp(kTypes[i].name, t, len) == 0) return kTypes[i].type;
    return 0;
}

static int is(const char *t, size_t len, const char *word) {
    return len == strlen(word) && memcmp(t, word, len) == 0;
}

void ply_header_free(ply_header *h) {
    for (int i = 0; h->elems && i < h->nelems; i++) free(h->elems[i].props);
    free(h->elems);
    h->elems = NULL;
    h->nelems = 0;
}

static int add_elem(ply_header *h, const char *p, const char *e, const uf_loc *loc, uf_error *err) {
    size_t ln, lc;
    const char *nm = geo_scan_token(&p, e, &ln), *ct = geo_scan_token(&p, e, &lc);
    long long count;
    if (!ln || ln >= 64 || geo_scan_int(ct, lc, &count) || count < 0)
        return UF_ERR(err, UF_EINVAL, loc, "expected 'element <name> <count>'");
    if (h->nelems == PLY_MAX_ELEMS) return UF_ERR(err, UF_EINVAL, loc, "more than %d elements", PLY_MAX_ELEMS);
    ply_elem *el = &h->elems[h->nelems++];
    memset(el, 0, sizeof *el);
    memcpy(el->name, nm, ln);
    el->count = count;
    int mesh_elem = strcmp(el->name, "vertex") == 0 || strcmp(el->name, "face") == 0;
    if (strcmp(el->name, "vertex") == 0) h->vertex_line = loc->line;
    if (strcmp(el->name, "face") == 0) h->face_line = loc->line;
    if (mesh_elem && count > GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, loc, "header claims %lld %s elements, more than %d", count, el->name, GEO_MESH_MAX_ELEMS);
    el->props = malloc(PLY_MAX_PROPS * sizeof *el->props);
    if (!el->props) return UF_ERR(err, UF_ENOMEM, loc, "out of memory for the PLY header");
    return 0;
}

static int add_prop(ply_header *h, const char *p, const char *e, const uf_loc *loc, uf_error *err) {
    if (!h->nelems) return UF_ERR(err, UF_EINVAL, loc, "'property' before any 'element'");
    ply_elem *el = &h->elems[h->nelems - 1];
    if (el->nprops == PLY_MAX_PROPS) return UF_ERR(err, UF_EINVAL, loc, "more than %d properties", PLY_MAX_PROPS);
    ply_prop pr;
    memset(&pr, 0, sizeof pr);
    size_t len;
    const char *t = geo_scan_token(&p, e, &len);
    if (is(t, len, "list")) {
        pr.is_list = 1;
        t = geo_scan_token(&p, e, &len);
        pr.count_type = type_of(t, len);
        if (!pr.count_type || pr.count_type == PLY_F32 || pr.count_type == PLY_F64)
            return UF_ERR(err, UF_EINVAL, loc, "invalid list count type '%.*s'", CLIP(len), t);
        t = geo_scan_token(&p, e, &len);
    }
    pr.type = type_of(t, len);
    if (!pr.type) return UF_ERR(err, UF_EINVAL, loc, "unknown property type '%.*s'", CLIP(len), t);
    t = geo_scan_token(&p, e, &len);
    if (!len || len >= 64) return UF_ERR(err, UF_EINVAL, loc, "expected a property name");
    memcpy(pr.name, t, len);
    el->props[el->nprops++] = pr;
    return 0;
}

/* Every element's rows must fit in the bytes after the header. */
static int check_sizes(const ply_header *h, size_t left, uf_error *err) {
    for (int i = 0; i < h->nelems; i++) {
        const ply_elem *el = &h->elems[i];
        uf_loc loc = {h->name, strcmp(el->name, "face") == 0 ? h->face_line : h->vertex_line, 0};
        size_t row = 0;
        for (int j = 0; j < el->nprops; j++)
            row += h->format == PLY_ASCII ? 2 : ply_type_size(el->props[j].is_list ? el->props[j].count_type : el->props[j].type);
        if (row && (unsigned long long)el->count > (left + 1) / row)
            return UF_ERR(err, UF_EINVAL, &loc, "header claims %lld '%s' elements but only %zu bytes follow",
                          el->count, el->name, left);
        if (row) left -= (size_t)el->count * row < left ? (size_t)el->count * row : left;
    }
    return 0;
}

int ply_header_parse(const char *buf, size_t len, const char *name, ply_header *h, uf_error *err) {
    memset(h, 0, sizeof *h);
    h->name = name;
    h->format = -1;
    uf_loc loc = {name, 1, 0};
    if (len < 4 || memcmp(buf, "ply", 3) != 0 || (buf[3] != '\n' && buf[3] != '\r'))
        return UF_ERR(err, UF_EINVAL, &loc, "not a PLY file: it does not start with 'ply'");
    h->elems = malloc(PLY_MAX_ELEMS * sizeof *h->elems);
    if (!h->elems) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the PLY header");
    size_t hl = len < MAX_HEADER_BYTES ? len : MAX_HEADER_BYTES;
    geo_scan s;
    geo_scan_init(&s, buf, hl, name, 0);
    const char *b, *e;
    int line = 0, rc = 0, got, done = 0;
    geo_scan_line(&s, &b, &e, &line, err); /* "ply" */
    while (!rc && !done && (got = geo_scan_line(&s, &b, &e, &line, err)) == 1) {
        loc.line = line;
        const char *p = b;
        size_t tl;
        const char *t = geo_scan_token(&p, e, &tl);
        if (memchr(b, '\0', (size_t)(e - b))) rc = UF_ERR(err, UF_EINVAL, &loc, "binary data inside the PLY header");
        else if (is(t, tl, "format")) {
            size_t fl;
            const char *f = geo_scan_token(&p, e, &fl);
            h->format = is(f, fl, "ascii") ? PLY_ASCII : is(f, fl, "binary_little_endian") ? PLY_LE
                      : is(f, fl, "binary_big_endian") ? PLY_BE : -1;
            if (h->format < 0) rc = UF_ERR(err, UF_EINVAL, &loc, "unknown PLY format '%.*s'", CLIP(fl), f);
        } else if (is(t, tl, "element")) rc = add_elem(h, p, e, &loc, err);
        else if (is(t, tl, "property")) rc = add_prop(h, p, e, &loc, err);
        else if (is(t, tl, "end_header")) done = 1;
        else if (!is(t, tl, "comment") && !is(t, tl, "obj_info") && tl)
            rc = UF_ERR(err, UF_EINVAL, &loc, "unexpected '%.*s' in the PLY header", CLIP(tl), t);
    }
    if (!rc && !done) rc = UF_ERR(err, UF_EINVAL, &loc, "the PLY header has no 'end_header'");
    if (!rc && h->format < 0) rc = UF_ERR(err, UF_EINVAL, &loc, "the PLY header has no 'format' line");
    h->body = (size_t)(s.p - buf);
    h->body_line = s.next_line;
    if (!rc) rc = check_sizes(h, len - h->body, err);
    geo_scan_free(&s);
    return rc;
}
