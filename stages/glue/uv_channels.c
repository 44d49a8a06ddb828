/* stages/glue/uv_channels.c: the uv map stage's scalar, image and label outputs
 * (see uv_channels.h). */
#include "stages/glue/uv_channels.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/sphere/uv_map.h"

static const char *name_at(uf_stage_ctx *sc, const char *param, int i) {
    const cJSON *e = cJSON_GetArrayItem(uf_param_json(sc, param), i);
    return cJSON_IsString(e) ? e->valuestring : NULL;
}

static int list_len(uf_stage_ctx *sc, const char *param) {
    const cJSON *a = uf_param_json(sc, param);
    return cJSON_IsArray(a) ? cJSON_GetArraySize(a) : 0;
}

/* vals[nv×D] (caller frees) from the names of `param`; *D the channel count. */
static double *gather(uf_stage_ctx *sc, const geo_mesh *m, const char *param, int allow_rgb, int *D, uf_error *err) {
    int n = list_len(sc, param), d = 0;
    for (int i = 0; i < n; i++) d += allow_rgb && !strcmp(name_at(sc, param, i), "rgb") ? 3 : 1;
    double *v = malloc(sizeof *v * (size_t)(m->nv ? m->nv : 1) * (size_t)(d ? d : 1));
    if (!v) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d channels of %d vertices", d, m->nv);
        return NULL;
    }
    for (int i = 0, c = 0; i < n; i++) {
        const char *name = name_at(sc, param, i);
        if (allow_rgb && !strcmp(name, "rgb")) {
            if (!m->rgba) {
                UF_ERR(err, UF_EINVAL, NULL, "'%s' asks for 'rgb' but the surface mesh has no vertex colours", param);
                free(v);
                return NULL;
            }
            for (int k = 0; k < m->nv; k++)
                for (int q = 0; q < 3; q++) v[(size_t)k * d + c + q] = m->rgba[4 * (size_t)k + q];
            c += 3;
            continue;
        }
        const double *s = geo_mesh_scalar(m, name);
        if (!s) {
            UF_ERR(err, UF_EINVAL, NULL, "'%s' names '%.64s' but the surface mesh has no such vertex scalar", param, name);
            if (m->n_scalars) uf_error_hint(err, "its vertex scalars start with '%.64s'", m->scalar_names[0]);
            free(v);
            return NULL;
        }
        for (int k = 0; k < m->nv; k++) v[(size_t)k * d + c] = s[k];
        c++;
    }
    *D = d;
    return v;
}

/* An M×W×D grid as a channels-last volume (D pages of M×W, an ImageJ hyperstack of D
 * channels); float32 when `f32` (every value exact in it), else float64. */
static int write_grid(uf_stage_ctx *sc, const char *port, const double *x, int M, int W, int D, int f32,
                      uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    const size_t n = (size_t)M * (size_t)W * (size_t)D;
    int rc = geo_volume_alloc(&v, (size_t)M, (size_t)W, (size_t)D, f32 ? GEO_F32 : GEO_F64, err);
    if (!rc) {
        if (f32)
            for (size_t k = 0; k < n; k++) ((float *)v.data)[k] = (float)x[k];
        else
            memcpy(v.data, x, sizeof *x * n);
        v.channels_last = 1;
        rc = uf_write_volume_output(sc, port, &v, err);
    }
    geo_volume_free(&v);
    return rc;
}

static int write_image(uf_stage_ctx *sc, const double *x, int M, int W, int D, uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    int rc = geo_volume_alloc(&v, (size_t)M, (size_t)W, (size_t)D, GEO_U8, err);
    uint8_t *p = v.data;
    for (size_t k = 0; !rc && k < (size_t)M * W * D; k++) p[k] = x[k] >= 255 ? 255 : x[k] > 0 ? (uint8_t)x[k] : 0;
    if (!rc) rc = uf_write_image_output(sc, "image", &v, err);
    geo_volume_free(&v);
    return rc;
}

int uv_map_write_channels(uf_stage_ctx *sc, const geo_mesh *surf, const int32_t *F, const int32_t *tri,
                          const double *bary, int M, int W, uf_error *err) {
    size_t n = (size_t)M * (size_t)W;
    int D = 0, rc = 0;
    if (list_len(sc, "surface_measurements_scalars") > 0) {
        double *vals = gather(sc, surf, "surface_measurements_scalars", 1, &D, err);
        double *out = vals ? malloc(sizeof *out * n * (size_t)D) : NULL;
        if (!vals) rc = err->code;
        else if (!out) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d uv channels", D);
        if (!rc) {
            geo_uv_interpolate(F, tri, bary, n, vals, D, out);
            rc = write_grid(sc, "uv_scalars", out, M, W, D, 0, err);
        }
        if (!rc && (D == 1 || D == 3 || D == 4)) rc = write_image(sc, out, M, W, D, err);
        free(vals), free(out);
    }
    if (!rc && list_len(sc, "surface_measurements_labels") > 0) {
        double *vals = gather(sc, surf, "surface_measurements_labels", 0, &D, err);
        int64_t *lab = vals ? malloc(sizeof *lab * (size_t)(surf->nv ? surf->nv : 1) * (size_t)D) : NULL;
        int64_t *out = lab ? malloc(sizeof *out * n * (size_t)D) : NULL;
        double *outd = out ? malloc(sizeof *outd * n * (size_t)D) : NULL;
        if (!vals) rc = err->code;
        else if (!outd) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d uv label channels", D);
        for (size_t k = 0; !rc && k < (size_t)surf->nv * (size_t)D; k++) {
            if (!(vals[k] == floor(vals[k])) || fabs(vals[k]) > 9e15)
                rc = UF_ERR(err, UF_EINVAL, NULL, "label value '%g' at vertex %zu is not an integer", vals[k], k / (size_t)D);
            else lab[k] = (int64_t)vals[k];
        }
        if (!rc) {
            geo_uv_labels(F, tri, n, lab, D, out);
            int f32 = 1; /* integers up to 2^24 are exact in float32 */
            for (size_t k = 0; k < n * (size_t)D; k++) {
                outd[k] = (double)out[k];
                f32 &= llabs((long long)out[k]) <= (1LL << 24);
            }
            rc = write_grid(sc, "uv_labels", outd, M, W, D, f32, err);
        }
        free(vals), free(lab), free(out), free(outd);
    }
    return rc;
}
