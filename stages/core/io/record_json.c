/* stages/core/io/record_json.c: a record as JSON text, the .json form publish writes.
 *
 * Layout, deterministic and locale-independent:
 *   - one key per line, two-space indent, keys in field order;
 *   - singleton dimensions are squeezed (as scipy.io.loadmat(squeeze_me=True)): a 1×1
 *     array is a number, a 1×n or n×1 array a flat list, an n×4 array a list of n rows;
 *     an array with a zero dimension is [];
 *   - arrays nest row-major (the outer list runs over the first dimension); the innermost
 *     list is written on one line;
 *   - doubles in the engine's canonical number form (uf_json_number: integers as integers,
 *     else the shortest of 15–17 digits that reads back exactly); singles as the shortest
 *     of 6–9 digits that reads back to the same float; integers exactly; logical as
 *     true/false; NaN and infinities as null (JSON has no form for them);
 *   - strings with JSON escapes for '"', '\\' and control characters; structs as objects.
 */
#include "stages/core/io/record_json.h"

#include <errno.h>
#include <inttypes.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/numfmt.h"

/* Shortest %.Ng (N = 6..9) of f that strtof reads back to f, with '.' as decimal point
 * whatever the locale, and the exponent without '+' or leading zeros. */
static void format_single(float f, char *out, size_t n) {
    char buf[48];
    if (!isfinite(f)) { snprintf(out, n, "null"); return; }
    for (int p = 6; p <= 9; p++) {
        snprintf(buf, sizeof buf, "%.*g", p, (double)f);
        if (strtof(buf, NULL) == f) break; /* same locale on both sides */
    }
    const char *dp = localeconv()->decimal_point;
    size_t dpl = strlen(dp), k = 0;
    for (const char *s = buf; *s && k + 1 < n;) {
        if (dpl && !strncmp(s, dp, dpl)) { out[k++] = '.'; s += dpl; continue; }
        if (*s == 'e') {
            out[k++] = 'e';
            s++;
            if (*s == '+') s++;
            else if (*s == '-' && k + 1 < n) out[k++] = *s++;
            while (*s == '0' && s[1]) s++;
            continue;
        }
        out[k++] = *s++;
    }
    out[k] = 0;
}

static void put_string(FILE *fp, const char *s) {
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') { fputc('\\', fp); fputc(*p, fp); }
        else if (*p == '\n') fputs("\\n", fp);
        else if (*p == '\t') fputs("\\t", fp);
        else if (*p == '\r') fputs("\\r", fp);
        else if (*p < 0x20) fprintf(fp, "\\u%04x", *p);
        else fputc(*p, fp);
    }
    fputc('"', fp);
}

static void put_element(FILE *fp, geo_class cls, const void *data, size_t i) {
    char buf[64];
    switch (cls) {
    case GEO_CLASS_DOUBLE: uf_json_number(((const double *)data)[i], buf, sizeof buf); fputs(buf, fp); break;
    case GEO_CLASS_SINGLE: format_single(((const float *)data)[i], buf, sizeof buf); fputs(buf, fp); break;
    case GEO_CLASS_INT8: fprintf(fp, "%d", ((const int8_t *)data)[i]); break;
    case GEO_CLASS_UINT8: fprintf(fp, "%u", ((const uint8_t *)data)[i]); break;
    case GEO_CLASS_INT16: fprintf(fp, "%d", ((const int16_t *)data)[i]); break;
    case GEO_CLASS_UINT16: fprintf(fp, "%u", ((const uint16_t *)data)[i]); break;
    case GEO_CLASS_INT32: fprintf(fp, "%" PRId32, ((const int32_t *)data)[i]); break;
    case GEO_CLASS_UINT32: fprintf(fp, "%" PRIu32, ((const uint32_t *)data)[i]); break;
    case GEO_CLASS_INT64: fprintf(fp, "%" PRId64, ((const int64_t *)data)[i]); break;
    case GEO_CLASS_UINT64: fprintf(fp, "%" PRIu64, ((const uint64_t *)data)[i]); break;
    case GEO_CLASS_LOGICAL: fputs(((const uint8_t *)data)[i] ? "true" : "false", fp); break;
    case GEO_CLASS_CHAR: case GEO_CLASS_STRUCT: break;
    }
}

static void indent(FILE *fp, int depth) {
    for (int i = 0; i < depth; i++) fputs("  ", fp);
}

/* Writes the sub-array at squeezed level `lv` (of k) with column-major base offset `base`;
 * e[] are the squeezed dims and st[] their column-major strides. */
static void put_array(FILE *fp, const geo_field *f, const size_t *e, const size_t *st, int k,
                      int lv, size_t base, int depth) {
    fputc('[', fp);
    for (size_t i = 0; i < e[lv]; i++) {
        if (lv == k - 1) {
            if (i) fputs(", ", fp);
            put_element(fp, f->cls, f->data, base + i * st[lv]);
        } else {
            fputs(i ? ",\n" : "\n", fp);
            indent(fp, depth + 1);
            put_array(fp, f, e, st, k, lv + 1, base + i * st[lv], depth + 1);
        }
    }
    if (lv < k - 1 && e[lv]) {
        fputc('\n', fp);
        indent(fp, depth);
    }
    fputc(']', fp);
}

static void put_record(FILE *fp, const geo_record *r, int depth);

static void put_field(FILE *fp, const geo_field *f, int depth) {
    if (f->cls == GEO_CLASS_STRUCT) { put_record(fp, f->sub, depth); return; }
    if (f->cls == GEO_CLASS_CHAR) { put_string(fp, f->data); return; }
    size_t e[GEO_RECORD_MAX_RANK], st[GEO_RECORD_MAX_RANK], stride = 1;
    int k = 0, empty = 0;
    for (int d = 0; d < f->rank; d++) {
        if (f->dims[d] == 0) empty = 1;
        if (f->dims[d] != 1) { e[k] = f->dims[d]; st[k] = stride; k++; }
        stride *= f->dims[d];
    }
    if (empty) fputs("[]", fp);
    else if (k == 0) put_element(fp, f->cls, f->data, 0);
    else put_array(fp, f, e, st, k, 0, 0, depth);
}

static void put_record(FILE *fp, const geo_record *r, int depth) {
    if (!r->n) { fputs("{}", fp); return; }
    fputs("{\n", fp);
    for (size_t i = 0; i < r->n; i++) {
        indent(fp, depth + 1);
        put_string(fp, r->fields[i].name);
        fputs(": ", fp);
        put_field(fp, &r->fields[i], depth + 1);
        fputs(i + 1 < r->n ? ",\n" : "\n", fp);
    }
    indent(fp, depth);
    fputc('}', fp);
}

int geo_record_write_json(const char *path, const geo_record *r, uf_error *err) {
    FILE *fp = fopen(path, "wb");
    if (!fp) return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path, strerror(errno));
    put_record(fp, r, 0);
    fputc('\n', fp);
    int bad = ferror(fp);
    int e = errno;
    if (fclose(fp) != 0 && !bad) { bad = 1; e = errno; }
    if (bad) {
        remove(path);
        return UF_ERR(err, e == ENOSPC ? UF_ENOSPC : UF_EIO, NULL, "cannot write '%s': %s", path,
                      strerror(e));
    }
    return 0;
}
