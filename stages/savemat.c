/* stages/savemat.c: stage — gather fields of several records (and named numbers) into one,
 * the seed's `scipy.io.savemat(path, {...})` glue (e.g. Step 0's curvature_stats.mat:
 * voxel_size, surf_H, surf_H_colors).
 *
 * Fields are taken from the connected inputs a, b, c, d in that order, each in its own
 * order, then the numbers of `names` / `values` (1×1 doubles, as savemat stores a Python
 * float).  `rename` entries "old=new" rename fields on the way.  Two fields with one name
 * are an error that names both sources.
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/stages.h"

static geo_record *copy_record(const geo_record *src, uf_error *err);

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
    static const char *const kPorts[] = {"a", "b", "c", "d"};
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
