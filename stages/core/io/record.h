/* stages/core/io/record.h: named scalars and N-d arrays, what the seed saves with savemat.
 *
 * A record is an ordered list of fields.  Each field is an N-d array of one class with
 * dims[0..rank-1] in MATLAB's sense (column-major data, as MAT files store it), a string,
 * or a nested record (a MATLAB struct).  Scalars are 1×1 arrays.  Field order is kept as
 * added; the canonical MAT writer sorts nothing, so stages add fields in a fixed order.
 *
 * A geo_record owns its fields and their data.  geo_record_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_IO_RECORD_H
#define UF_STAGES_CORE_IO_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef enum geo_class {
    GEO_CLASS_DOUBLE = 0, GEO_CLASS_SINGLE, GEO_CLASS_INT8, GEO_CLASS_UINT8, GEO_CLASS_INT16,
    GEO_CLASS_UINT16, GEO_CLASS_INT32, GEO_CLASS_UINT32, GEO_CLASS_INT64, GEO_CLASS_UINT64,
    GEO_CLASS_LOGICAL, /* uint8 0/1 */
    GEO_CLASS_CHAR,    /* data: a NUL-terminated UTF-8 string; dims 1×strlen */
    GEO_CLASS_STRUCT   /* sub: a nested record; dims 1×1 */
} geo_class;

#define GEO_RECORD_MAX_RANK 8

struct geo_record;

typedef struct geo_field {
    char *name;
    geo_class cls;
    int rank;                          /* ≥ 2 as MATLAB (a scalar is 1×1) */
    size_t dims[GEO_RECORD_MAX_RANK];
    void *data;                        /* column-major elements of cls, or the string */
    struct geo_record *sub;            /* GEO_CLASS_STRUCT only */
} geo_field;

typedef struct geo_record {
    geo_field *fields;
    size_t n, cap;
} geo_record;

geo_record *geo_record_new(void);
void geo_record_free(geo_record *r);
size_t geo_class_size(geo_class c);

/* Adds a field, copying `data` (count = product of dims elements of cls; may be NULL when
 * a dim is 0).  Names must be valid MATLAB identifiers (a letter, then letters, digits or
 * '_', at most 63); a second add of a name replaces the first in place (same position).
 * cls must be a numeric class or LOGICAL: strings and structs have their own adders.
 * On failure the record is unchanged, except that a replaced field may be gone. */
int geo_record_add(geo_record *r, const char *name, geo_class cls, int rank, const size_t *dims,
                   const void *data, uf_error *err);
/* Conveniences: a 1×1 double, a 1×1 logical, a 1×1 int64, a string, a 1×n double row. */
int geo_record_add_double(geo_record *r, const char *name, double v, uf_error *err);
int geo_record_add_logical(geo_record *r, const char *name, int v, uf_error *err);
int geo_record_add_int64(geo_record *r, const char *name, int64_t v, uf_error *err);
int geo_record_add_string(geo_record *r, const char *name, const char *s, uf_error *err);
int geo_record_add_row(geo_record *r, const char *name, const double *v, size_t n, uf_error *err);
/* Adds a nested record, taking ownership of `sub` (freed on failure too). */
int geo_record_add_struct(geo_record *r, const char *name, geo_record *sub, uf_error *err);
/* The field named `name`, or NULL (borrowed). */
const geo_field *geo_record_get(const geo_record *r, const char *name);
/* *count = product of f's dims (1 for a struct; strlen for a string); UF_ENOMEM on overflow. */
int geo_field_count(const geo_field *f, size_t *count, uf_error *err);

#endif
