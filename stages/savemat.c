/* stages/savemat.c: stage — gather fields of several records (and named numbers) into one,
 * the seed's `scipy.io.savemat(path, {...})` glue (e.g. Step 0's curvature_stats.mat:
 * voxel_size, surf_H, surf_H_colors).
 *
 * Fields are taken from the connected volume inputs va, vb (one field each, named after the
 * port), then the record inputs a, b, c, d in that order, each in its own order, then the
 * numbers of `names` / `values` (1×1 doubles, as savemat stores a Python float).  `rename`
 * entries "old=new" rename fields on the way ("va=topographic_map").  Two fields with one
 * name are an error that names both sources.
 *
 * A volume becomes the array savemat makes of numpy's: shape (n0, n1, n2), or (n0, n1, n2, C)
 * for C > 1 components per voxel, its class from the dtype (uint8, uint16, single, double),
 * MATLAB's column-major element order (element [i0, i1, i2, c] at i0 + n0·(i1 + n1·(i2 +
 * n2·c))).  The voxel size is not saved (savemat of an array has none).
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/stages.h"

static geo_record *copy_record(const geo_record *src, uf_error *err);

enum { TILE = 16 };

/* C order (i0, i1, i2, c) → column-major, in tiles of i0 and i2 so that both sides stay in
 * cache; T the element type. */
#define TO_COLUMN_MAJOR(T)                                                                               \
    do {                                                                                                 \
        const T *src_ = vdata;                                                                           \
        T *dst_ = cm;                                                                                    \
        for (size_t c = 0; c < C; c++)                                                                   \
            for (size_t i1 = 0; i1 < n1; i1++)                                                           \
                for (size_t a0 = 0; a0 < n0; a0 += TILE)                                                 \
                    for (size_t a2 = 0; a2 < n2; a2 += TILE)                                             \
                        for (size_t i2 = a2; i2 < n2 && i2 < a2 + TILE; i2++)                            \
                            for (size_t i0 = a0; i0 < n0 && i0 < a0 + TILE; i0++)                        \
                                dst_[i0 + n0 * (i1 + n1 * (i2 + n2 * c))] = src_[((i0 * n1 + i1) * n2 + i2) * C + c]; \
    } while (0)

/* Volume input `port` as field `name` of dst (see the header). */
static int add_volume(uf_stage_ctx *sc, geo_record *dst, const char *port, const char *name, uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    int rc = uf_read_volume_input_any(sc, port, &v, err);
    if (rc) return rc;
    static const geo_class kClass[] = {GEO_CLASS_UINT8, GEO_CLASS_UINT16, GEO_CLASS_SINGLE, GEO_CLASS_DOUBLE};
    const size_t n0 = v.dims[0], n1 = v.dims[1], n2 = v.dims[2], C = geo_volume_components(&v);
    void *cm = malloc(geo_volume_count(&v) * geo_dtype_size(v.dtype));
    if (!cm) {
        geo_volume_free(&v);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for input '%s' as a MAT array", port);
    }
    const void *vdata = v.data;
    switch (v.dtype) {
    case GEO_U8: TO_COLUMN_MAJOR(uint8_t); break;
    case GEO_U16: TO_COLUMN_MAJOR(uint16_t); break;
    case GEO_F32: TO_COLUMN_MAJOR(float); break;
    case GEO_F64: TO_COLUMN_MAJOR(double); break;
    }
    const size_t dims[4] = {n0, n1, n2, C};
    rc = geo_record_add(dst, name, kClass[v.dtype], C > 1 ? 4 : 3, dims, cm, err);
    free(cm);
    geo_volume_free(&v);
    return rc;
}

/* Element i of the string-array param `name`, or NULL. */
static const char *array_string(uf_stage_ctx *sc, const char *name, size_t i) {
    const cJSON *a = uf_param_json(sc, name);
    const cJSON *e = cJSON_IsArray(a) ? cJSON_GetArrayItem(a, (int)i) : NULL;
    return cJSON_IsString(e) ? e->valuestring : NULL;
}

static size_t array_len(uf_stage_ctx *sc, const char *name) {
    const cJSON *a = uf_param_json(sc, name);
    return cJSON_IsArray(a) ? (size_t)cJSON_GetArraySize(a) : 0;
}

static int copy_field(geo_record *dst, const char *name, const geo_field *f, uf_error *err) {
    if (f->cls != GEO_CLASS_STRUCT) return geo_record_add(dst, name, f->cls, f->rank, f->dims, f->data, err);
    geo_record *sub = copy_record(f->sub, err);
    return sub ? geo_record_add_struct(dst, name, sub, err) : err->code;
}

static geo_record *copy_record(const geo_record *src, uf_error *err) {
    geo_record *r = geo_record_new();
    if (!r) { UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); return NULL; }
    for (size_t i = 0; i < src->n; i++)
        if (copy_field(r, src->fields[i].name, &src->fields[i], err)) { geo_record_free(r); return NULL; }
    return r;
}

/* The new name of `name` under the rename list ("old=new" strings), or `name`. */
static const char *renamed(uf_stage_ctx *sc, const char *name, char *buf, size_t n) {
    size_t k = array_len(sc, "rename");
    for (size_t i = 0; i < k; i++) {
        const char *s = array_string(sc, "rename", i);
        const char *eq = s ? strchr(s, '=') : NULL;
        if (eq && (size_t)(eq - s) == strlen(name) && strncmp(s, name, strlen(name)) == 0) {
            snprintf(buf, n, "%s", eq + 1);
            return buf;
        }
    }
    return name;
}

int savemat_run(uf_stage_ctx *sc, uf_error *err) {
    static const char *const kPorts[] = {"a", "b", "c", "d"}, *const kVolumes[] = {"va", "vb"};
    /* ---- check the params ---- */
    size_t nn = array_len(sc, "names"), nvals = array_len(sc, "values");
    if (nn != nvals)
        return UF_ERR(err, UF_EINVAL, NULL, "'names' has %zu entries but 'values' has %zu; give one value per name", nn, nvals);
    for (size_t i = 0; i < array_len(sc, "rename"); i++) {
        const char *s = array_string(sc, "rename", i);
        if (!s || !strchr(s, '=') || s[0] == '=' || !strchr(s, '=')[1])
            return UF_ERR(err, UF_EINVAL, NULL, "rename entry '%s' is not of the form 'old=new'", s ? s : "");
    }
    geo_record *out = geo_record_new(), *src = NULL;
    const char *from[256] = {0};
    int rc = out ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");

    /* ---- gather ---- */
    for (int p = 0; !rc && p < 2; p++) {
        if (!uf_input_path(sc, kVolumes[p])) continue;
        char buf[128];
        const char *name = renamed(sc, kVolumes[p], buf, sizeof buf);
        if (geo_record_get(out, name)) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "field '%s' comes from input 'vb' and from input 'va'; rename one", name);
            break;
        }
        if (out->n < 256) from[out->n] = kVolumes[p];
        rc = add_volume(sc, out, kVolumes[p], name, err);
    }
    for (int p = 0; !rc && p < 4; p++) {
        if (!uf_input_path(sc, kPorts[p])) continue;
        if (!(src = uf_read_record_input(sc, kPorts[p], err))) { rc = err->code; break; }
        for (size_t i = 0; !rc && i < src->n; i++) {
            char buf[128];
            const char *name = renamed(sc, src->fields[i].name, buf, sizeof buf);
            if (geo_record_get(out, name)) {
                size_t at = 0;
                while (at < out->n && strcmp(out->fields[at].name, name)) at++;
                rc = UF_ERR(err, UF_EINVAL, NULL, "field '%s' comes from input '%s' and from %s%s%s; rename one",
                            name, kPorts[p], at < 256 && from[at] ? "input '" : "", at < 256 && from[at] ? from[at] : "the named numbers",
                            at < 256 && from[at] ? "'" : "");
                break;
            }
            if (out->n < 256) from[out->n] = kPorts[p];
            rc = copy_field(out, name, &src->fields[i], err);
        }
        geo_record_free(src);
        src = NULL;
    }
    for (size_t i = 0; !rc && i < nn; i++) {
        const char *name = array_string(sc, "names", i);
        if (!name || geo_record_get(out, name)) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "named number '%s' clashes with a field of the same name", name ? name : "");
            break;
        }
        rc = geo_record_add_double(out, name, uf_param_array_number(sc, "values", i), err);
    }

    /* ---- output ---- */
    if (!rc && out->n == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "nothing to save: connect an input or give names and values");
    if (!rc) rc = uf_write_record_output(sc, "record", out, err);
    if (!rc) uf_metric_number(sc, "n_fields", (double)out->n);
    geo_record_free(out);
    return rc;
}
