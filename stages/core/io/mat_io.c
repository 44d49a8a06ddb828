/* stages/core/io/mat_io.c: records to and from MATLAB v5 MAT files, through matio.
 *
 * Writing: Mat_CreateVer with a fixed header text, so the 128-byte header holds no date or
 * host; every variable uncompressed, in field order.  matio writes the same bytes for the
 * same record (tests/core/io/mat_io_test.c checks two writes are identical).  ASCII strings
 * are written as miUTF8 (as scipy writes them), others as UTF-16 code units (MATLAB's
 * char; matio cannot write multi-byte UTF-8, and scipy reads these with
 * uint16_codec='utf-16-le' when they hold no surrogate pairs); nested records as 1×1
 * structs, logical as uint8 with the logical flag.
 *
 * Reading: every variable of the file in order; numeric classes, logical, char (UTF-8,
 * UTF-16 or 8-bit storage, returned as UTF-8) and 1×1 structs.  Complex, sparse, cell and
 * struct-array variables are refused with a message naming them.
 */
#include "stages/core/io/mat_io.h"

#include <errno.h>
#include <matio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "stages/core/io/mat_check.h"

#define MAT_HEADER_TEXT "MATLAB 5.0 MAT-file, written by unwrapflow"

typedef struct class_map {
    geo_class cls;
    enum matio_classes mc;
    enum matio_types mt;
} class_map;

static const class_map kClasses[] = {
    {GEO_CLASS_DOUBLE, MAT_C_DOUBLE, MAT_T_DOUBLE}, {GEO_CLASS_SINGLE, MAT_C_SINGLE, MAT_T_SINGLE},
    {GEO_CLASS_INT8, MAT_C_INT8, MAT_T_INT8},       {GEO_CLASS_UINT8, MAT_C_UINT8, MAT_T_UINT8},
    {GEO_CLASS_INT16, MAT_C_INT16, MAT_T_INT16},    {GEO_CLASS_UINT16, MAT_C_UINT16, MAT_T_UINT16},
    {GEO_CLASS_INT32, MAT_C_INT32, MAT_T_INT32},    {GEO_CLASS_UINT32, MAT_C_UINT32, MAT_T_UINT32},
    {GEO_CLASS_INT64, MAT_C_INT64, MAT_T_INT64},    {GEO_CLASS_UINT64, MAT_C_UINT64, MAT_T_UINT64},
    {GEO_CLASS_LOGICAL, MAT_C_UINT8, MAT_T_UINT8},
};

/* ---- writing ---------------------------------------------------------------------------- */

/* UTF-8 → UTF-16 code units (*n of them; caller frees).  Invalid bytes become U+FFFD. */
static uint16_t *utf8_to_utf16(const char *s, size_t *n) {
    size_t len = strlen(s), k = 0;
    uint16_t *u = malloc((2 * len + 1) * sizeof *u);
    if (!u) return NULL;
    for (size_t i = 0; i < len;) {
        unsigned c = (unsigned char)s[i], cp, extra;
        if (c < 0x80) { cp = c; extra = 0; }
        else if ((c & 0xE0) == 0xC0) { cp = c & 0x1F; extra = 1; }
        else if ((c & 0xF0) == 0xE0) { cp = c & 0x0F; extra = 2; }
        else if ((c & 0xF8) == 0xF0) { cp = c & 0x07; extra = 3; }
        else { cp = 0xFFFD; extra = 0; }
        i++;
        for (unsigned e = 0; e < extra; e++, i++) {
            if (i >= len || ((unsigned char)s[i] & 0xC0) != 0x80) { cp = 0xFFFD; break; }
            cp = (cp << 6) | ((unsigned char)s[i] & 0x3F);
        }
        if (cp >= 0x10000 && cp <= 0x10FFFF) {
            cp -= 0x10000;
            u[k++] = (uint16_t)(0xD800 + (cp >> 10));
            u[k++] = (uint16_t)(0xDC00 + (cp & 0x3FF));
        } else {
            u[k++] = (uint16_t)(cp > 0x10FFFF ? 0xFFFD : cp);
        }
    }
    *n = k;
    return u;
}

static matvar_t *field_to_var(const geo_field *f, uf_error *err);

static matvar_t *record_to_struct(const char *name, const geo_record *r, uf_error *err) {
    size_t dims[2] = {1, 1};
    const char **names = malloc((r->n + 1) * sizeof *names); /* NULL-terminated */
    if (!names) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing struct '%s'", name);
        return NULL;
    }
    for (size_t i = 0; i < r->n; i++) names[i] = r->fields[i].name;
    names[r->n] = NULL;
    matvar_t *st = Mat_VarCreateStruct2(name, 2, dims, names);
    free(names);
    if (!st) {
        UF_ERR(err, UF_ENOMEM, NULL, "matio could not create struct '%s'", name);
        return NULL;
    }
    for (size_t i = 0; i < r->n; i++) {
        matvar_t *fv = field_to_var(&r->fields[i], err);
        if (!fv) {
            Mat_VarFree(st);
            return NULL;
        }
        /* returns the field's previous value (none here; the name is one of the struct's) */
        Mat_VarFree(Mat_VarSetStructFieldByName(st, r->fields[i].name, 0, fv));
    }
    return st;
}

static matvar_t *field_to_var(const geo_field *f, uf_error *err) {
    if (f->cls == GEO_CLASS_STRUCT) return record_to_struct(f->name, f->sub, err);
    if (f->cls == GEO_CLASS_CHAR) {
        const char *str = f->data;
        size_t n = 0, ascii = 1;
        for (const char *c = str; *c; c++) ascii &= (unsigned char)*c < 0x80;
        if (ascii) { /* one byte per character: miUTF8, as scipy writes strings */
            size_t dims[2] = {1, strlen(str)};
            matvar_t *v = Mat_VarCreate(f->name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)str, 0);
            if (!v) UF_ERR(err, UF_ENOMEM, NULL, "matio could not create string '%s'", f->name);
            return v;
        }
        uint16_t *u = utf8_to_utf16(str, &n);
        if (!u) {
            UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing string '%s'", f->name);
            return NULL;
        }
        size_t dims[2] = {1, n};
        matvar_t *v = Mat_VarCreate(f->name, MAT_C_CHAR, MAT_T_UINT16, 2, dims, u, 0);
        free(u);
        if (!v) UF_ERR(err, UF_ENOMEM, NULL, "matio could not create string '%s'", f->name);
        return v;
    }
    const class_map *m = &kClasses[f->cls];
    size_t dims[GEO_RECORD_MAX_RANK];
    memcpy(dims, f->dims, sizeof dims);
    int flags = MAT_F_DONT_COPY_DATA | (f->cls == GEO_CLASS_LOGICAL ? MAT_F_LOGICAL : 0);
    matvar_t *v = Mat_VarCreate(f->name, m->mc, m->mt, f->rank, dims, f->data, flags);
    if (!v) UF_ERR(err, UF_ENOMEM, NULL, "matio could not create variable '%s'", f->name);
    return v;
}

int geo_record_write_mat(const char *path, const geo_record *r, uf_error *err) {
    mat_t *mat = Mat_CreateVer(path, MAT_HEADER_TEXT, MAT_FT_MAT5);
    if (!mat) return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path, strerror(errno));
    int rc = 0;
    for (size_t i = 0; i < r->n && !rc; i++) {
        matvar_t *v = field_to_var(&r->fields[i], err);
        if (!v) { rc = err->code ? err->code : UF_EINTERNAL; break; }
        if (Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0)
            rc = UF_ERR(err, UF_EIO, NULL, "cannot write variable '%s' to '%s'",
                        r->fields[i].name, path);
        Mat_VarFree(v);
    }
    if (Mat_Close(mat) != 0 && !rc) rc = UF_ERR(err, UF_EIO, NULL, "cannot close '%s'", path);
    if (rc) unlink(path);
    return rc;
}

/* ---- reading ---------------------------------------------------------------------------- */

/* Appends code point cp as UTF-8 to out (at least 4 bytes free); returns bytes written. */
static size_t put_utf8(unsigned cp, char *out) {
    if (cp < 0x80) { out[0] = (char)cp; return 1; }
    if (cp < 0x800) { out[0] = (char)(0xC0 | cp >> 6); out[1] = (char)(0x80 | (cp & 0x3F)); return 2; }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | cp >> 12); out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | cp >> 18); out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((cp >> 6) & 0x3F)); out[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

/* The string held by a char variable, as UTF-8 (caller frees). */
static char *char_var_string(const matvar_t *v, const char *where, uf_error *err) {
    size_t n = v->rank == 2 && v->dims[0] <= 1 ? (v->dims[0] ? v->dims[1] : 0) : (size_t)-1;
    if (n == (size_t)-1) {
        UF_ERR(err, UF_EINVAL, NULL, "char variable '%s' is not a single row string", where);
        return NULL;
    }
    if (v->data_type == MAT_T_UTF8 || v->data_type == MAT_T_UINT8 || v->data_type == MAT_T_INT8) {
        size_t nb = v->data ? v->nbytes : 0; /* UTF-8 may hold more bytes than characters */
        char *s = malloc(nb + 1);
        if (!s) { UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", where); return NULL; }
        if (nb) memcpy(s, v->data, nb);
        s[nb] = 0;
        return s;
    }
    if (v->data_type != MAT_T_UINT16 && v->data_type != MAT_T_UTF16) {
        UF_ERR(err, UF_EINVAL, NULL, "char variable '%s' has an unsupported storage type %d",
               where, (int)v->data_type);
        return NULL;
    }
    const uint16_t *u = v->data;
    char *s = malloc(4 * n + 1), *p = s;
    if (!s) { UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", where); return NULL; }
    for (size_t i = 0; u && i < n; i++) {
        unsigned cp = u[i];
        if (cp >= 0xD800 && cp < 0xDC00 && i + 1 < n && u[i + 1] >= 0xDC00 && u[i + 1] < 0xE000) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (u[i + 1] - 0xDC00u);
            i++;
        }
        p += put_utf8(cp, p);
    }
    *p = 0;
    return s;
}

static int var_into_record(geo_record *r, const matvar_t *v, const char *name, uf_error *err);

static int struct_into_record(geo_record *r, matvar_t *v, const char *name, uf_error *err) {
    if (v->rank != 2 || v->dims[0] != 1 || v->dims[1] != 1)
        return UF_ERR(err, UF_EINVAL, NULL, "struct '%s' is a struct array, not a 1x1 struct", name);
    geo_record *sub = geo_record_new();
    if (!sub) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading struct '%s'", name);
    unsigned nf = Mat_VarGetNumberOfFields(v);
    char *const *names = Mat_VarGetStructFieldnames(v);
    for (unsigned i = 0; i < nf; i++) {
        matvar_t *fv = Mat_VarGetStructFieldByIndex(v, i, 0);
        int rc = fv ? var_into_record(sub, fv, names[i], err)
                    : UF_ERR(err, UF_EINVAL, NULL, "struct '%s' lacks field '%s'", name, names[i]);
        if (rc) {
            geo_record_free(sub);
            return rc;
        }
    }
    return geo_record_add_struct(r, name, sub, err);
}

static int var_into_record(geo_record *r, const matvar_t *v, const char *name, uf_error *err) {
    if (v->isComplex) return UF_ERR(err, UF_EINVAL, NULL, "variable '%s' is complex", name);
    if (v->class_type == MAT_C_STRUCT) return struct_into_record(r, (matvar_t *)v, name, err);
    if (v->class_type == MAT_C_CHAR) {
        char *s = char_var_string(v, name, err);
        if (!s) return err->code;
        int rc = geo_record_add_string(r, name, s, err);
        free(s);
        return rc;
    }
    if (v->rank < 2 || v->rank > GEO_RECORD_MAX_RANK)
        return UF_ERR(err, UF_EINVAL, NULL, "variable '%s' has rank %d (at most %d)", name,
                      v->rank, GEO_RECORD_MAX_RANK);
    for (size_t k = 0; k < sizeof kClasses / sizeof kClasses[0]; k++) {
        const class_map *m = &kClasses[k];
        if (m->mc != v->class_type || (m->cls == GEO_CLASS_LOGICAL) != (v->isLogical != 0))
            continue;
        if (v->data && v->data_type != m->mt)
            return UF_ERR(err, UF_EINVAL, NULL, "variable '%s' holds data of type %d, not its "
                          "class's", name, (int)v->data_type);
        size_t count = 1;
        for (int d = 0; d < v->rank; d++) count *= v->dims[d];
        if (count && (!v->data || v->nbytes < count * geo_class_size(m->cls)))
            return UF_ERR(err, UF_EINVAL, NULL, "variable '%s' is truncated", name);
        return geo_record_add(r, name, m->cls, v->rank, v->dims, v->data, err);
    }
    if (v->isLogical) /* logical stored in another integer class: read as its class */
        return UF_ERR(err, UF_EINVAL, NULL, "logical variable '%s' has class %d", name,
                      (int)v->class_type);
    static const char *const kKinds[] = {[MAT_C_CELL] = "a cell array",
                                         [MAT_C_SPARSE] = "a sparse matrix",
                                         [MAT_C_OBJECT] = "an object",
                                         [MAT_C_FUNCTION] = "a function handle"};
    const char *kind = (unsigned)v->class_type < sizeof kKinds / sizeof kKinds[0] &&
                               kKinds[v->class_type] ? kKinds[v->class_type] : "of an unsupported class";
    return UF_ERR(err, UF_EINVAL, NULL, "variable '%s' is %s", name, kind);
}

geo_record *geo_record_read_mat(const char *path, uf_error *err) {
    if (access(path, R_OK) != 0) {
        UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", path, strerror(errno));
        return NULL;
    }
    if (geo_mat_check(path, err)) return NULL; /* matio trusts the sizes a file declares */
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat) {
        UF_ERR(err, UF_EINVAL, NULL, "'%s' is not a MAT file matio can read", path);
        return NULL;
    }
    geo_record *r = geo_record_new();
    size_t n = 0;
    char **names = r ? Mat_GetDir(mat, &n) : NULL; /* owned by mat */
    int rc = r ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", path);
    for (size_t i = 0; i < n && !rc; i++) {
        matvar_t *v = Mat_VarRead(mat, names[i]);
        if (!v) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "cannot read variable '%s' of '%s'", names[i], path);
            break;
        }
        rc = var_into_record(r, v, names[i], err);
        Mat_VarFree(v);
    }
    Mat_Close(mat);
    if (rc) {
        uf_error_context(err, "while reading '%s'", path);
        geo_record_free(r);
        return NULL;
    }
    return r;
}
