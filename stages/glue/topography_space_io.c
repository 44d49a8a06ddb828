/* stages/glue/topography_space_io.c: the topography space volume (see topography_space_io.h). */
#include "stages/glue/topography_space_io.h"

#include <stdlib.h>
#include <string.h>

#include "stages/core/io/tiff_io.h"
#include "stages/glue/artifact.h"

void uf_topo_space_free(uf_topo_space *s) {
    if (!s) return;
    free(s->T);
    memset(s, 0, sizeof *s);
}

int uf_write_topo_space_output(uf_stage_ctx *sc, const char *port, const double *T, const size_t dims[3],
                               uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    int rc = geo_volume_alloc_c(&v, dims[0], dims[1], dims[2], 3, GEO_F32, err);
    if (rc) return rc;
    float *t = v.data;
    const size_t n = geo_volume_count(&v);
    for (size_t i = 0; i < n; i++) t[i] = (float)T[i]; /* the same C order, (d, u, v, c) */
    rc = uf_write_volume_output(sc, port, &v, err);
    geo_volume_free(&v);
    return rc;
}

int uf_write_topo_params_output(uf_stage_ctx *sc, const char *port, int N_in, int N_out, double alpha_step,
                                uf_error *err) {
    geo_record *r = geo_record_new();
    if (!r) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topography space's record");
    int rc = geo_record_add_int64(r, "N_inside", N_in, err);
    if (!rc) rc = geo_record_add_int64(r, "N_outside", N_out, err);
    if (!rc) rc = geo_record_add_double(r, "alpha_step", alpha_step, err);
    if (!rc) rc = uf_write_record_output(sc, port, r, err);
    geo_record_free(r);
    return rc;
}

static int not_a_space(const char *port, size_t C, const size_t d[3], int dtype, uf_error *err) {
    UF_ERR(err, UF_EINVAL, NULL,
           "input '%s' is a %zux%zux%zu volume of %zu %s value%s per voxel; a topography space has 3 "
           "(x, y, z) float32 values per voxel",
           port, d[0], d[1], d[2], C, dtype < 0 ? "unknown" : geo_dtype_name((geo_dtype)dtype), C == 1 ? "" : "s");
    uf_error_hint(err, "connect build_topography_space_from_Suv's 'space' to '%s'", port);
    return UF_EINVAL;
}

int uf_read_topo_space_input(uf_stage_ctx *sc, const char *port, uf_topo_space *s, uf_error *err) {
    memset(s, 0, sizeof *s);
    geo_volume v;
    geo_volume_init(&v);
    int rc = uf_read_volume_input_any(sc, port, &v, err);
    if (rc) return rc;
    if (geo_volume_components(&v) != 3 || (v.dtype != GEO_F32 && v.dtype != GEO_F64)) {
        rc = not_a_space(port, geo_volume_components(&v), v.dims, (int)v.dtype, err);
        geo_volume_free(&v);
        return rc;
    }
    const size_t n = geo_volume_count(&v);
    s->T = malloc(sizeof *s->T * n);
    if (!s->T) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu topography space", v.dims[0], v.dims[1],
                    v.dims[2]);
        geo_volume_free(&v);
        return rc;
    }
    for (size_t i = 0; i < n; i++)
        s->T[i] = v.dtype == GEO_F32 ? (double)((const float *)v.data)[i] : ((const double *)v.data)[i];
    memcpy(s->dims, v.dims, sizeof s->dims);
    geo_volume_free(&v);
    return 0;
}

int uf_read_topo_space_dims(uf_stage_ctx *sc, const char *port, size_t dims[3], uf_error *err) {
    const char *path = uf_input_path(sc, port);
    if (!path) return UF_ERR(err, UF_EINVAL, NULL, "input '%s' is not connected", port);
    geo_tiff_info in;
    int rc = geo_tiff_read_info(path, &in, err);
    if (rc) return rc;
    const size_t d[3] = {in.pages / in.components, in.rows, in.columns};
    if (in.components != 3 || (in.dtype != GEO_F32 && in.dtype != GEO_F64))
        return not_a_space(port, in.components, d, in.dtype, err);
    memcpy(dims, d, sizeof d);
    return 0;
}
