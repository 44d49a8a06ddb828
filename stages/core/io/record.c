/* stages/core/io/record.c: the record type (named N-d arrays, strings and nested records).
 *
 * Fields live in a growing array in insertion order; look-up is a linear scan (records hold
 * a handful of fields).  Element counts are overflow-checked before any copy.
 */
#include "stages/core/io/record.h"

#include <stdlib.h>
#include <string.h>

size_t geo_class_size(geo_class c) {
    switch (c) {
    case GEO_CLASS_DOUBLE: case GEO_CLASS_INT64: case GEO_CLASS_UINT64: return 8;
    case GEO_CLASS_SINGLE: case GEO_CLASS_INT32: case GEO_CLASS_UINT32: return 4;
    case GEO_CLASS_INT16: case GEO_CLASS_UINT16: return 2;
    case GEO_CLASS_INT8: case GEO_CLASS_UINT8: case GEO_CLASS_LOGICAL: case GEO_CLASS_CHAR:
        return 1;
    case GEO_CLASS_STRUCT: return 0;
    }
    return 0;
}

geo_record *geo_record_new(void) {
    return calloc(1, sizeof(geo_record));
}

static void field_free(geo_field *f) {
    free(f->name);
    free(f->data);
    geo_record_free(f->sub);
    memset(f, 0, sizeof *f);
}

void geo_record_free(geo_record *r) {
    if (!r) return;
    for (size_t i = 0; i < r->n; i++) field_free(&r->fields[i]);
    free(r->fields);
    free(r);
}

/* MATLAB identifier: a letter, then letters, digits or '_', at most 63 characters. */
static int valid_name(const char *s) {
    size_t n = strlen(s);
    if (n == 0 || n > 63) return 0;
    if (!((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) return 0;
    for (size_t i = 1; i < n; i++) {
        char c = s[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_'))
            return 0;
    }
    return 1;
}

int geo_field_count(const geo_field *f, size_t *count, uf_error *err) {
    size_t n = 1;
    for (int k = 0; k < f->rank; k++) {
        if (f->dims[k] && n > SIZE_MAX / f->dims[k])
            return UF_ERR(err, UF_ENOMEM, NULL, "field '%s' has more elements than fit in memory",
                          f->name ? f->name : "");
        n *= f->dims[k];
    }
    *count = n;
    return 0;
}

/* The slot for `name`: the existing field (emptied) or a new one at the end. */
static geo_field *slot(geo_record *r, const char *name, uf_error *err) {
    for (size_t i = 0; i < r->n; i++)
        if (!strcmp(r->fields[i].name, name)) {
            free(r->fields[i].data);
            geo_record_free(r->fields[i].sub);
            r->fields[i].data = NULL;
            r->fields[i].sub = NULL;
            return &r->fields[i];
        }
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 8;
        geo_field *f = realloc(r->fields, cap * sizeof *f);
        if (!f) {
            UF_ERR(err, UF_ENOMEM, NULL, "out of memory adding field '%s'", name);
            return NULL;
        }
        r->fields = f;
        r->cap = cap;
    }
    geo_field *f = &r->fields[r->n];
    memset(f, 0, sizeof *f);
    f->name = strdup(name);
    if (!f->name) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory adding field '%s'", name);
        return NULL;
    }
    r->n++;
    return f;
}

int geo_record_add(geo_record *r, const char *name, geo_class cls, int rank, const size_t *dims,
                   const void *data, uf_error *err) {
    if (!valid_name(name))
        return UF_ERR(err, UF_EINVAL, NULL, "'%.64s' is not a valid MATLAB field name", name);
    if (cls == GEO_CLASS_STRUCT || cls == GEO_CLASS_CHAR || (unsigned)cls > GEO_CLASS_STRUCT)
        return UF_ERR(err, UF_EINVAL, NULL, "field '%s': use the string or struct adder", name);
    if (rank < 2 || rank > GEO_RECORD_MAX_RANK)
        return UF_ERR(err, UF_EINVAL, NULL, "field '%s' has rank %d, not 2..%d", name, rank,
                      GEO_RECORD_MAX_RANK);
    geo_field tmp = {.name = (char *)name, .cls = cls, .rank = rank};
    memcpy(tmp.dims, dims, (size_t)rank * sizeof *dims);
    size_t count = 0;
    int rc = geo_field_count(&tmp, &count, err);
    if (rc) return rc;
    size_t es = geo_class_size(cls);
    if (count > SIZE_MAX / es)
        return UF_ERR(err, UF_ENOMEM, NULL, "field '%s' is larger than fits in memory", name);
    if (count && !data) return UF_ERR(err, UF_EINVAL, NULL, "field '%s' has no data", name);
    void *copy = malloc(count ? count * es : 1); /* copied first: data may be the old field's */
    if (!copy) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory copying field '%s'", name);
    if (count) memcpy(copy, data, count * es);
    geo_field *f = slot(r, name, err);
    if (!f) {
        free(copy);
        return UF_ENOMEM;
    }
    f->cls = cls;
    f->rank = rank;
    memset(f->dims, 0, sizeof f->dims);
    memcpy(f->dims, tmp.dims, sizeof f->dims);
    f->data = copy;
    return 0;
}

int geo_record_add_double(geo_record *r, const char *name, double v, uf_error *err) {
    const size_t d[2] = {1, 1};
    return geo_record_add(r, name, GEO_CLASS_DOUBLE, 2, d, &v, err);
}

int geo_record_add_logical(geo_record *r, const char *name, int v, uf_error *err) {
    const size_t d[2] = {1, 1};
    const uint8_t b = v ? 1 : 0;
    return geo_record_add(r, name, GEO_CLASS_LOGICAL, 2, d, &b, err);
}

int geo_record_add_int64(geo_record *r, const char *name, int64_t v, uf_error *err) {
    const size_t d[2] = {1, 1};
    return geo_record_add(r, name, GEO_CLASS_INT64, 2, d, &v, err);
}

int geo_record_add_row(geo_record *r, const char *name, const double *v, size_t n, uf_error *err) {
    const size_t d[2] = {1, n};
    return geo_record_add(r, name, GEO_CLASS_DOUBLE, 2, d, v, err);
}

int geo_record_add_string(geo_record *r, const char *name, const char *s, uf_error *err) {
    if (!valid_name(name))
        return UF_ERR(err, UF_EINVAL, NULL, "'%.64s' is not a valid MATLAB field name", name);
    char *copy = strdup(s); /* copied first: s may be the old field's */
    if (!copy) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory copying field '%s'", name);
    geo_field *f = slot(r, name, err);
    if (!f) {
        free(copy);
        return UF_ENOMEM;
    }
    f->cls = GEO_CLASS_CHAR;
    f->rank = 2;
    memset(f->dims, 0, sizeof f->dims);
    f->dims[0] = 1;
    f->dims[1] = strlen(copy);
    f->data = copy;
    return 0;
}

int geo_record_add_struct(geo_record *r, const char *name, geo_record *sub, uf_error *err) {
    if (!valid_name(name)) {
        geo_record_free(sub);
        return UF_ERR(err, UF_EINVAL, NULL, "'%.64s' is not a valid MATLAB field name", name);
    }
    if (sub == r) return UF_ERR(err, UF_EINVAL, NULL, "record cannot contain itself");
    geo_field *f = slot(r, name, err);
    if (!f) {
        geo_record_free(sub);
        return UF_ENOMEM;
    }
    f->cls = GEO_CLASS_STRUCT;
    f->rank = 2;
    memset(f->dims, 0, sizeof f->dims);
    f->dims[0] = f->dims[1] = 1;
    f->sub = sub;
    return 0;
}

const geo_field *geo_record_get(const geo_record *r, const char *name) {
    for (size_t i = 0; i < r->n; i++)
        if (!strcmp(r->fields[i].name, name)) return &r->fields[i];
    return NULL;
}
