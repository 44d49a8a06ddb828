/* stages/voxelize_image_mesh_pts.c: stage — a closed surface mesh as a solid binary volume.
 *
 * u-Unwrap3D: meshtools.voxelize_image_mesh_pts(mesh, pad, dilate_ksize, erode_ksize,
 * vol_shape, upsample_iters_max, pitch, tol_pad); the kernel is stages/core/isosurface/voxelize.h.
 * vol_shape comes from the parameter or from the optional input `like` (another volume's
 * shape, as the seed's Step 1 passes mesh_S_binary.shape[::-1]), not both.
 *
 * Outputs: `binary`, uint8 0/1 in mesh axis order (what the kernel and every later stage
 * use), and `binary_image`, the seed's published form: transpose (2,1,0), uint8 0/255
 * (Step0_input_surface_S/mesh_S_binary.tif).  Both carry voxel_size (µm, else like's when
 * calibrated) as their TIFF calibration, or none when neither is known.
 */
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/isosurface/voxelize.h"
#include "stages/stages.h"

/* The output's shape (and like's voxel size in µm, when calibrated, into *like_vs). */
static int read_shape(uf_stage_ctx *sc, size_t shape[3], int *have, double *like_vs, uf_error *err) {
    *have = 0;
    size_t n = uf_param_array_len(sc, "vol_shape");
    if (n) {
        if (n != 3) return UF_ERR(err, UF_EINVAL, NULL, "vol_shape needs 3 sizes, got %zu", n);
        for (size_t d = 0; d < 3; d++) {
            double v = uf_param_array_number(sc, "vol_shape", d);
            if (!(v >= 1 && v <= 1e9) || v != (double)(size_t)v)
                return UF_ERR(err, UF_EINVAL, NULL, "vol_shape sizes must be positive integers, got %g", v);
            shape[d] = (size_t)v;
        }
        *have = 1;
    }
    if (uf_input_path(sc, "like")) {
        if (*have) return UF_ERR(err, UF_EINVAL, NULL, "give vol_shape or the input 'like', not both");
        geo_volume like;
        geo_volume_init(&like);
        int rc = uf_read_volume_input(sc, "like", &like, err);
        if (rc) return rc;
        memcpy(shape, like.dims, sizeof like.dims);
        if (like.calibrated) *like_vs = like.spacing[0];
        geo_volume_free(&like);
        *have = 1;
    }
    return 0;
}

int voxelize_image_mesh_pts_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_voxelize_opts o = geo_voxelize_opts_default();
    o.pad = (int)uf_param_int(sc, "pad");
    o.dilate_ksize = (int)uf_param_int(sc, "dilate_ksize");
    o.erode_ksize = uf_param_is_null(sc, "erode_ksize") ? -1 : (int)uf_param_int(sc, "erode_ksize");
    o.upsample_iters_max = (int)uf_param_int(sc, "upsample_iters_max");
    o.pitch = uf_param_number(sc, "pitch");
    o.tol_pad = (int)uf_param_int(sc, "tol_pad");
    size_t shape[3];
    int have_shape;
    double vs = uf_param_is_null(sc, "voxel_size") ? 0 : uf_param_number(sc, "voxel_size"), like_vs = 0;
    int rc = read_shape(sc, shape, &have_shape, &like_vs, err);
    if (rc) return rc;
    if (!(vs > 0)) vs = like_vs;
    if (rc) return rc;
    o.vol_shape = have_shape ? shape : NULL;
    geo_mesh m;
    geo_mesh_init(&m);
    if ((rc = uf_read_mesh_input(sc, "mesh", &m, err))) return rc;

    /* ---- compute ---- */
    geo_volume b, img, t;
    geo_volume_init(&b);
    geo_volume_init(&img);
    geo_volume_init(&t);
    geo_voxelize_info info;
    uint8_t *data = NULL;
    rc = geo_voxelize_mesh(m.V, m.nv, m.F, m.nf, &o, &data, b.dims, &info, err);
    geo_mesh_free(&m);
    if (rc) return rc;
    b.dtype = GEO_U8;
    b.data = data;
    if (vs > 0) geo_volume_set_spacing(&b, (const double[3]){vs, vs, vs});

    /* ---- outputs ---- */
    static const int kPerm[3] = {2, 1, 0};
    if (!(rc = uf_write_volume_output(sc, "binary", &b, err)) &&
        !(rc = geo_volume_transpose(&b, kPerm, &t, err)) && !(rc = geo_volume_to_u8_255(&t, &img, err)))
        rc = uf_write_volume_output(sc, "binary_image", &img, err);
    if (!rc) {
        uf_metric_number(sc, "upsample_iters", info.upsample_iters);
        uf_metric_number(sc, "max_edge_length", info.max_edge_length);
        uf_metric_number(sc, "n_foreground", (double)info.n_foreground);
        uf_metric_number(sc, "shape_0", (double)b.dims[0]);
        uf_metric_number(sc, "shape_1", (double)b.dims[1]);
        uf_metric_number(sc, "shape_2", (double)b.dims[2]);
        if (vs > 0) uf_metric_number(sc, "voxel_size_um", vs);
    }
    geo_volume_free(&b);
    geo_volume_free(&t);
    geo_volume_free(&img);
    return rc;
}
