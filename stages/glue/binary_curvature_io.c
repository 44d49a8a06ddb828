/* stages/glue/binary_curvature_io.c: mask input, f64 volume and normal-field outputs. */
#include "stages/glue/binary_curvature_io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/io/tiff_io.h"

int uf_read_mask_input(uf_stage_ctx *sc, const char *port, uint8_t **mask, size_t dims[3], uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    int rc = uf_read_volume_input(sc, port, &v, err);
    if (rc) return rc;
    size_t n = geo_volume_count(&v);
    uint8_t *m = malloc(n ? n : 1);
    if (!m) { geo_volume_free(&v); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel mask", n); }
    for (size_t i = 0; i < n; i++) {
        switch (v.dtype) {
        case GEO_U8: m[i] = ((const uint8_t *)v.data)[i] > 0; break;
        case GEO_U16: m[i] = ((const uint16_t *)v.data)[i] > 0; break;
        case GEO_F32: m[i] = ((const float *)v.data)[i] > 0; break;
        case GEO_F64: m[i] = ((const double *)v.data)[i] > 0; break;
        }
    }
    memcpy(dims, v.dims, sizeof v.dims);
    geo_volume_free(&v);
    *mask = m;
    return 0;
}

int uf_input_spacing(uf_stage_ctx *sc, const char *port, double spacing[3]) {
    const char *p = uf_input_path(sc, port);
    geo_tiff_info in;
    uf_error e;
    uf_error_clear(&e);
    if (!p || geo_tiff_read_info(p, &in, &e) || !(in.known[0] && in.known[1] && in.known[2])) return 0;
    memcpy(spacing, in.spacing, sizeof in.spacing);
    return 1;
}

int uf_write_f64_volume_output(uf_stage_ctx *sc, const char *port, const double *data, const size_t dims[3],
                               const double *spacing, uf_error *err) {
    geo_volume v;
    geo_volume_init(&v);
    memcpy(v.dims, dims, sizeof v.dims);
    v.dtype = GEO_F64;
    if (spacing) geo_volume_set_spacing(&v, spacing);
    v.data = (void *)(uintptr_t)data; /* borrowed for the write only; not freed */
    return uf_write_volume_output(sc, port, &v, err);
}

int uf_write_normals_output(uf_stage_ctx *sc, const char *port, const double *normals, const size_t dims[3],
                            uf_error *err) {
    size_t n = dims[0] * dims[1] * dims[2];
    if (n > SIZE_MAX / (3 * sizeof(double))) return UF_ERR(err, UF_ENOMEM, NULL, "normal field too large");
    double *cm = malloc(3 * n * sizeof *cm);
    geo_record *r = geo_record_new();
    int rc = 0;
    if (!cm || !r) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the normal field"); goto done; }
    /* column-major (c, i0, i1, i2): c + 3·(i0 + n0·(i1 + n1·i2)); transposed by 32×32 tiles of
     * (i0, i2) so that both the reads and the writes stay in cache */
    enum { TILE = 32 };
    for (size_t i1 = 0; i1 < dims[1]; i1++)
        for (size_t a0 = 0; a0 < dims[0]; a0 += TILE)
            for (size_t a2 = 0; a2 < dims[2]; a2 += TILE) {
                const size_t e0 = a0 + TILE < dims[0] ? a0 + TILE : dims[0],
                             e2 = a2 + TILE < dims[2] ? a2 + TILE : dims[2];
                for (size_t i2 = a2; i2 < e2; i2++)
                    for (size_t i0 = a0; i0 < e0; i0++) {
                        size_t src = (i0 * dims[1] + i1) * dims[2] + i2, dst = 3 * (i0 + dims[0] * (i1 + dims[1] * i2));
                        for (size_t c = 0; c < 3; c++) cm[dst + c] = normals[c * n + src];
                    }
            }
    size_t rdims[4] = {3, dims[0], dims[1], dims[2]};
    if (!(rc = geo_record_add(r, "normals", GEO_CLASS_DOUBLE, 4, rdims, cm, err)))
        rc = uf_write_record_output(sc, port, r, err);
done:
    free(cm);
    geo_record_free(r);
    return rc;
}
