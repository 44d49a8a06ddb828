/* stages/sample_flattened_topography.c: stage — the tutorial's Step 7 2-D resampling.
 *
 * The tutorial: d̄ = nanmean(flattened d); the grid (d̄, r, c) over the space's M×N pixels;
 * transfer_mesh_measurements(flattened mesh, grid, vertex colours) — closest point on the mesh,
 * 'cross' barycentric weights, blend of the triangle's vertex values — and np.uint8 of the
 * colours: remapped_curvature_color (M×N×3).  Kernel: stages/core/topography/flat_resample.h.
 * Outputs: image (the colours, uint8 by truncation, as numpy's uint8 of values in [0, 255]),
 * scalars (the named vertex scalars, float64).  Metrics: level (d̄), M, N.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/flat_resample.h"
#include "stages/core/topography/interp.h"
#include "stages/glue/artifact.h"
#include "stages/glue/topography_space_io.h"
#include "stages/stages.h"

static int grid_shape(uf_stage_ctx *sc, int *M, int *N, uf_error *err) {
    if (!uf_param_is_null(sc, "grid_shape")) {
        if (uf_param_array_len(sc, "grid_shape") != 2) return UF_ERR(err, UF_EINVAL, NULL, "'grid_shape' needs [M, N]");
        const double a = uf_param_array_number(sc, "grid_shape", 0), b = uf_param_array_number(sc, "grid_shape", 1);
        if (!(a >= 1 && b >= 1 && a <= 1e6 && b <= 1e6)) return UF_ERR(err, UF_EINVAL, NULL, "'grid_shape' sizes must be positive");
        *M = (int)a, *N = (int)b;
        return 0;
    }
    if (!uf_input_path(sc, "space")) return UF_ERR(err, UF_EINVAL, NULL, "give the input 'space' or 'grid_shape'");
    size_t dims[3] = {0, 0, 0};
    int rc = uf_read_topo_space_dims(sc, "space", dims, err);
    *M = (int)dims[1], *N = (int)dims[2];
    return rc;
}

int sample_flattened_topography_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_mesh m;
    geo_mesh_init(&m);
    int M = 0, N = 0, rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (!rc) rc = grid_shape(sc, &M, &N, err);
    const size_t ns = uf_param_array_len(sc, "scalars");
    const int K = (m.rgba ? 3 : 0) + (int)ns;
    double *S = NULL, *out = NULL;
    geo_volume img, vol;
    geo_volume_init(&img), geo_volume_init(&vol);
    if (!rc && K == 0) rc = UF_ERR(err, UF_EINVAL, NULL, "the mesh has no vertex colours and no 'scalars' are named");
    if (!rc) {
        S = malloc(sizeof *S * (size_t)K * (size_t)(m.nv ? m.nv : 1));
        out = malloc(sizeof *out * (size_t)K * (size_t)M * (size_t)N);
        if (!S || !out) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %d x %d resampling", M, N);
    }
    const cJSON *names = uf_param_json(sc, "scalars");
    for (int i = 0; !rc && i < m.nv; i++) {
        int k = 0;
        if (m.rgba)
            for (; k < 3; k++) S[(size_t)i * K + k] = m.rgba[4 * (size_t)i + k];
        for (size_t j = 0; j < ns && !rc; j++) {
            const char *name = cJSON_GetStringValue(cJSON_GetArrayItem(names, (int)j));
            const double *x = name ? geo_mesh_scalar(&m, name) : NULL;
            if (!x) rc = UF_ERR(err, UF_EINVAL, NULL, "the mesh has no vertex scalar '%.64s'", name ? name : "?");
            else S[(size_t)i * K + k + (int)j] = x[i];
        }
    }

    /* ---- compute ---- */
    double level = NAN;
    if (!rc) rc = geo_topo_flat_resample(m.V, m.nv, m.F, m.nf, S, K, M, N, out, &level, err);

    /* ---- outputs ---- */
    const size_t np = (size_t)M * (size_t)N;
    if (!rc && m.rgba) {
        rc = geo_volume_alloc(&img, (size_t)M, (size_t)N, 3, GEO_U8, err);
        for (size_t p = 0; !rc && p < np; p++)
            for (int c = 0; c < 3; c++) ((uint8_t *)img.data)[3 * p + c] = (uint8_t)geo_topo_cast_uint8(out[p * K + c]);
        if (!rc) rc = uf_write_image_output(sc, "image", &img, err);
    }
    if (!rc && ns) {
        rc = geo_volume_alloc(&vol, (size_t)M, (size_t)N, ns, GEO_F64, err);
        for (size_t p = 0; !rc && p < np; p++)
            for (size_t j = 0; j < ns; j++) ((double *)vol.data)[p * ns + j] = out[p * K + (m.rgba ? 3 : 0) + j];
        if (!rc) rc = uf_write_volume_output(sc, "scalars", &vol, err);
    }
    if (!rc) {
        uf_metric_number(sc, "level", level);
        uf_metric_number(sc, "M", M);
        uf_metric_number(sc, "N", N);
    }
    geo_mesh_free(&m);
    geo_volume_free(&img), geo_volume_free(&vol);
    free(S), free(out);
    return rc;
}
