/* stages/mean_curvature_binary.c: stage — the mean curvature volume of a binary's surface.
 *
 * u-Unwrap3D: segmentation.mean_curvature_binary(binary, smooth, mask, smooth_gradient, eps)
 * → (H, normals, sdf); the kernel is stages/core/volume/binary_curvature.h.  The seed's Step 6 calls
 * it with smooth=3, smooth_gradient=None on the topographic binary.
 */
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/base/big_alloc.h"
#include "stages/core/volume/binary_curvature.h"
#include "stages/glue/binary_curvature_io.h"
#include "stages/stages.h"

int mean_curvature_binary_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_binary_curvature_opts o;
    o.smooth = uf_param_is_null(sc, "smooth") ? 0 : uf_param_number(sc, "smooth");
    o.mask = uf_param_bool(sc, "mask");
    o.smooth_gradient = uf_param_is_null(sc, "smooth_gradient") ? 0 : uf_param_number(sc, "smooth_gradient");
    o.eps = uf_param_number(sc, "eps");
    uint8_t *mask = NULL;
    size_t dims[3];
    int rc = uf_read_mask_input(sc, "binary", &mask, dims, err);
    if (rc) return rc;
    double sp[3]; /* the binary's calibration, carried to the outputs on its grid */
    const int cal = uf_input_spacing(sc, "binary", sp);

    /* ---- compute ---- */
    size_t n = dims[0] * dims[1] * dims[2];
    double *H = geo_big_malloc(n * sizeof *H), *normals = geo_big_malloc(3 * n * sizeof *normals);
    double *sdf = geo_big_malloc(n * sizeof *sdf);
    if (!H || !normals || !sdf)
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu curvature volume", dims[0], dims[1], dims[2]);
    if (!rc) rc = geo_mean_curvature_binary(mask, dims, &o, H, normals, sdf, err);

    /* ---- outputs ---- */
    if (!rc && !(rc = uf_write_f64_volume_output(sc, "H", H, dims, cal ? sp : NULL, err)) &&
        !(rc = uf_write_normals_output(sc, "normals", normals, dims, err)))
        rc = uf_write_f64_volume_output(sc, "sdf", sdf, dims, cal ? sp : NULL, err);
    free(H);
    free(normals);
    free(sdf);
    free(mask);
    return rc;
}
