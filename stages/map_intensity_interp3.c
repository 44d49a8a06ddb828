/* stages/map_intensity_interp3.c: stage — a volume sampled at query points.
 *
 * u-Unwrap3D: image_fn.map_intensity_interp3(query_pts, grid_shape, I_ref, method, cast_uint8,
 * fill_value): RegularGridInterpolator((arange(n0), arange(n1), arange(n2)), I_ref, method,
 * bounds_error=False, fill_value)(query_pts); the kernel is stages/core/topography/interp.h
 * (bit-identical to scipy for 'linear' and 'nearest').  The query points are a mesh's vertices
 * or three of its vertex scalars (`points`), optionally reversed (`reverse_points`, the seed's
 * [..., ::-1]); the values go back onto that mesh as a vertex scalar and into a record.
 * Metrics: n_points, n_outside (points that got fill_value), n_nan.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/interp.h"
#include "stages/glue/artifact.h"
#include "stages/stages.h"

/* The n×3 query points of m (caller frees). */
static int query_points(uf_stage_ctx *sc, const geo_mesh *m, double **P, uf_error *err) {
    const size_t np = uf_param_array_len(sc, "points");
    const double *src[3] = {NULL, NULL, NULL};
    if (!uf_param_is_null(sc, "points")) {
        if (np != 3) return UF_ERR(err, UF_EINVAL, NULL, "'points' names %zu vertex scalars; it needs 3", np);
        const cJSON *arr = uf_param_json(sc, "points");
        for (int k = 0; k < 3; k++) {
            const cJSON *it = cJSON_GetArrayItem(arr, k);
            const char *name = cJSON_GetStringValue(it);
            if (!name || !(src[k] = geo_mesh_scalar(m, name)))
                return UF_ERR(err, UF_EINVAL, NULL, "the query mesh has no vertex scalar '%.64s'", name ? name : "?");
        }
    }
    *P = malloc(sizeof **P * 3 * (size_t)(m->nv ? m->nv : 1));
    if (!*P) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d query points", m->nv);
    const int rev = uf_param_bool(sc, "reverse_points");
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) {
            const int from = rev ? 2 - k : k;
            (*P)[3 * (size_t)i + k] = src[0] ? src[from][i] : m->V[3 * (size_t)i + from];
        }
    return 0;
}

static int check_grid_shape(uf_stage_ctx *sc, const size_t dims[3], uf_error *err) {
    if (uf_param_is_null(sc, "grid_shape")) return 0;
    const size_t n = uf_param_array_len(sc, "grid_shape");
    int same = n == 3;
    for (size_t k = 0; same && k < 3; k++) same = uf_param_array_number(sc, "grid_shape", k) == (double)dims[k];
    if (!same)
        return UF_ERR(err, UF_EINVAL, NULL, "'grid_shape' must equal I_ref's shape [%zu, %zu, %zu]", dims[0], dims[1], dims[2]);
    return 0;
}

int map_intensity_interp3_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_topo_method method;
    int rc = geo_topo_method_parse(uf_param_string(sc, "method"), &method, err);
    if (rc) return rc;
    geo_mesh m;
    geo_mesh_init(&m);
    geo_volume v;
    geo_volume_init(&v);
    double *P = NULL, *vals = NULL;
    if ((rc = uf_read_mesh_input(sc, "query", &m, err)) || (rc = uf_read_volume_input(sc, "I_ref", &v, err)) ||
        (rc = check_grid_shape(sc, v.dims, err)) || (rc = query_points(sc, &m, &P, err)))
        goto out;

    /* ---- compute ---- */
    vals = malloc(sizeof *vals * (size_t)(m.nv ? m.nv : 1));
    if (!vals) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d values", m.nv);
        goto out;
    }
    const double fill = uf_param_number(sc, "fill_value");
    rc = geo_topo_map_intensity(v.data, v.dtype, v.dims, P, (size_t)m.nv, method, uf_param_bool(sc, "cast_uint8"), fill,
                                vals, err);

    /* ---- outputs ---- */
    if (!rc) rc = geo_mesh_set_scalar(&m, uf_param_string(sc, "scalar"), vals, err);
    if (!rc) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    geo_record *r = rc ? NULL : geo_record_new();
    if (!rc && !r) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the values record");
    if (!rc) rc = geo_record_add_row(r, "I_query", vals, (size_t)m.nv, err);
    if (!rc) rc = uf_write_record_output(sc, "values", r, err);
    geo_record_free(r);
    if (!rc) {
        long outside = 0, nan = 0;
        for (int i = 0; i < m.nv; i++) {
            const double *q = P + 3 * (size_t)i;
            int out = 0;
            for (int d = 0; d < 3; d++) out |= q[d] < 0 || q[d] > (double)(v.dims[d] - 1);
            outside += out, nan += isnan(vals[i]);
        }
        uf_metric_number(sc, "n_points", m.nv);
        uf_metric_number(sc, "n_outside", (double)outside);
        uf_metric_number(sc, "n_nan", (double)nan);
    }
out:
    geo_mesh_free(&m);
    geo_volume_free(&v);
    free(P), free(vals);
    return rc;
}
