/* stages/glue/topography_space_io.c: the topography space record (see topography_space_io.h). */
#include "stages/glue/topography_space_io.h"

#include <math.h>
#include <matio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"

enum { TILE = 16 };

void uf_topo_space_free(uf_topo_space *s) {
    if (!s) return;
    free(s->T);
    memset(s, 0, sizeof *s);
}

int uf_write_topo_space_output(uf_stage_ctx *sc, const char *port, const double *T, const size_t dims[3],
                               const double *S_uv, int N_in, int N_out, double alpha_step, uf_error *err) {
    const size_t D = dims[0], M = dims[1], N = dims[2], n = D * M * N;
    float *t = malloc(sizeof *t * 3 * (n ? n : 1));
    double *s = malloc(sizeof *s * 3 * M * N);
    geo_record *r = geo_record_new();
    int rc = 0;
    if (!t || !s || !r) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topography space record");
        goto out;
    }
    /* C order (d, u, v, c) → MATLAB's column-major (d fastest), in tiles of d and v so that both
     * sides stay in cache */
    for (size_t c = 0; c < 3; c++)
        for (size_t u = 0; u < M; u++)
            for (size_t d0 = 0; d0 < D; d0 += TILE)
                for (size_t v0 = 0; v0 < N; v0 += TILE)
                    for (size_t v = v0; v < N && v < v0 + TILE; v++)
                        for (size_t d = d0; d < D && d < d0 + TILE; d++)
                            t[d + D * (u + M * (v + N * c))] = (float)T[((d * M + u) * N + v) * 3 + c];
    for (size_t u = 0; u < M; u++)
        for (size_t v = 0; v < N; v++)
            for (size_t c = 0; c < 3; c++) s[u + M * (v + N * c)] = S_uv[(u * N + v) * 3 + c];
    const size_t td[4] = {D, M, N, 3}, sd[3] = {M, N, 3};
    if (!(rc = geo_record_add(r, "topographic_map", GEO_CLASS_SINGLE, 4, td, t, err)) &&
        !(rc = geo_record_add(r, "uv_map", GEO_CLASS_DOUBLE, 3, sd, s, err)) &&
        !(rc = geo_record_add_int64(r, "N_inside", N_in, err)) && !(rc = geo_record_add_int64(r, "N_outside", N_out, err)) &&
        !(rc = geo_record_add_double(r, "alpha_step", alpha_step, err)))
        rc = uf_write_record_output(sc, port, r, err);
out:
    free(t), free(s);
    geo_record_free(r);
    return rc;
}

/* A scalar variable of the open MAT file as a double, or `dflt` when absent. */
static double mat_scalar(mat_t *mat, const char *name, double dflt) {
    matvar_t *v = Mat_VarRead(mat, name);
    double x = dflt;
    if (v && v->data && v->rank == 2 && v->dims[0] * v->dims[1] >= 1) switch (v->data_type) {
        case MAT_T_DOUBLE: x = ((const double *)v->data)[0]; break;
        case MAT_T_SINGLE: x = ((const float *)v->data)[0]; break;
        case MAT_T_INT64: x = (double)((const int64_t *)v->data)[0]; break;
        case MAT_T_INT32: x = ((const int32_t *)v->data)[0]; break;
        case MAT_T_UINT8: x = ((const uint8_t *)v->data)[0]; break;
        default: break;
        }
    Mat_VarFree(v);
    return x;
}

/* Only the fields it needs, straight from matio (a whole record would copy uv_map and the map
 * once more). */
int uf_read_topo_space_input(uf_stage_ctx *sc, const char *port, uf_topo_space *s, uf_error *err) {
    memset(s, 0, sizeof *s);
    const char *path = uf_input_path(sc, port);
    if (!path) return UF_ERR(err, UF_EINVAL, NULL, "input '%s' is not connected", port);
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat) return UF_ERR(err, UF_EIO, NULL, "cannot open the record of input '%s'", port);
    matvar_t *f = Mat_VarRead(mat, "topographic_map");
    int rc = 0;
    if (!f || f->rank != 4 || f->dims[3] != 3 || !f->data || (f->data_type != MAT_T_SINGLE && f->data_type != MAT_T_DOUBLE)) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "input '%s' has no field 'topographic_map' of shape (D, M, N, 3)", port);
        goto out;
    }
    const size_t D = f->dims[0], M = f->dims[1], N = f->dims[2], n = D * M * N;
    s->T = malloc(sizeof *s->T * 3 * (n ? n : 1));
    if (!s->T) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu topography space", D, M, N);
        goto out;
    }
    const int single = f->data_type == MAT_T_SINGLE;
    for (size_t c = 0; c < 3; c++) /* tiles of d and v, as the writer */
        for (size_t u = 0; u < M; u++)
            for (size_t d0 = 0; d0 < D; d0 += TILE)
                for (size_t v0 = 0; v0 < N; v0 += TILE)
                    for (size_t v = v0; v < N && v < v0 + TILE; v++)
                        for (size_t d = d0; d < D && d < d0 + TILE; d++) {
                            const size_t e = d + D * (u + M * (v + N * c));
                            s->T[((d * M + u) * N + v) * 3 + c] =
                                single ? (double)((const float *)f->data)[e] : ((const double *)f->data)[e];
                        }
    s->dims[0] = D, s->dims[1] = M, s->dims[2] = N;
    s->N_in = (int)mat_scalar(mat, "N_inside", 0), s->N_out = (int)mat_scalar(mat, "N_outside", 0);
    s->alpha_step = mat_scalar(mat, "alpha_step", NAN);
out:
    Mat_VarFree(f);
    Mat_Close(mat);
    if (rc) uf_topo_space_free(s);
    return rc;
}

int uf_read_topo_space_dims(uf_stage_ctx *sc, const char *port, size_t dims[3], uf_error *err) {
    const char *path = uf_input_path(sc, port);
    if (!path) return UF_ERR(err, UF_EINVAL, NULL, "input '%s' is not connected", port);
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat) return UF_ERR(err, UF_EIO, NULL, "cannot open the record of input '%s'", port);
    matvar_t *v = Mat_VarReadInfo(mat, "topographic_map");
    int rc = 0;
    if (!v || v->rank != 4 || v->dims[3] != 3)
        rc = UF_ERR(err, UF_EINVAL, NULL, "input '%s' has no field 'topographic_map' of shape (D, M, N, 3)", port);
    else
        dims[0] = v->dims[0], dims[1] = v->dims[1], dims[2] = v->dims[2];
    Mat_VarFree(v);
    Mat_Close(mat);
    return rc;
}
