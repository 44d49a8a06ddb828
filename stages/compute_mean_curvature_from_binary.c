/* stages/compute_mean_curvature_from_binary.c: stage — per-vertex mean curvature of a mesh,
 * measured on a binary volume of the same object.
 *
 * u-Unwrap3D: meshtools.compute_mean_curvature_from_binary(mesh, binary, smooth_gradient,
 * eps, invert_H, return_H_img).  The binary (mesh axis order, > 0 inside) goes through
 * mean_curvature_binary with smooth = 1 and mask off, hard-wired as in the reference
 * (stages/core/volume/binary_curvature.h); H is sampled trilinearly at the vertices with 0 outside
 * the grid (RegularGridInterpolator, bounds_error False, fill_value 0).  With invert_H false a
 * convex surface has H > 0 (+1/R on a ball of radius R voxels), as the reference computes it,
 * although its docstring promises the opposite sign (docs/COMPATIBILITY.md).
 *
 * Outputs: `mesh` (the input mesh with vertex scalar "H"), `surf_H` (record: surf_H, 1×n),
 * and with return_H_img the volumes the reference returns: `H_img`, `normals`, `sdf`.
 */
#include <math.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/volume/binary_curvature.h"
#include "stages/glue/binary_curvature_io.h"
#include "stages/core/volume/interp3.h"
#include "stages/stages.h"

int compute_mean_curvature_from_binary_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_binary_curvature_opts o = {1.0, 0, 0, 1e-12};
    o.smooth_gradient = uf_param_is_null(sc, "smooth_gradient") ? 0 : uf_param_number(sc, "smooth_gradient");
    o.eps = uf_param_number(sc, "eps");
    int invert = uf_param_bool(sc, "invert_H"), want_img = uf_param_bool(sc, "return_H_img");
    geo_mesh m;
    geo_mesh_init(&m);
    uint8_t *mask = NULL;
    size_t dims[3];
    int rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (!rc) rc = uf_read_mask_input(sc, "binary", &mask, dims, err);
    double sp[3], w = 0; /* the binary's calibration; w: µm per voxel when isotropic */
    const int cal = !rc && uf_input_spacing(sc, "binary", sp);
    if (cal && fmax(sp[0], fmax(sp[1], sp[2])) <= fmin(sp[0], fmin(sp[1], sp[2])) * (1 + 1e-9)) w = sp[0];
    if (rc) goto done0;

    /* ---- allocate ---- */
    size_t n = dims[0] * dims[1] * dims[2];
    double *H = malloc(n * sizeof *H), *normals = NULL, *sdf = NULL, *h = malloc((size_t)m.nv * sizeof *h);
    if (want_img) {
        normals = malloc(3 * n * sizeof *normals);
        sdf = malloc(n * sizeof *sdf);
    }
    if (!H || !h || (want_img && (!normals || !sdf))) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu curvature volume", dims[0], dims[1], dims[2]);
        goto done;
    }

    /* ---- compute: H volume, sampled at the vertices (0 outside the grid) ---- */
    const double fill = 0.0;
    if ((rc = geo_mean_curvature_binary(mask, dims, &o, H, normals, sdf, err)) ||
        (rc = geo_interp3_linear(H, dims, m.V, (size_t)m.nv, 0, &fill, h, err)))
        goto done;
    if (invert)
        for (int i = 0; i < m.nv; i++) h[i] = -1 * h[i];

    /* ---- outputs ---- */
    geo_record *r = geo_record_new();
    if (!r) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    if (!(rc = geo_record_add_row(r, "surf_H", h, (size_t)m.nv, err)))
        rc = uf_write_record_output(sc, "surf_H", r, err);
    geo_record_free(r);
    if (!rc && !(rc = geo_mesh_set_scalar(&m, "H", h, err))) rc = uf_write_mesh_output(sc, "mesh", &m, err);
    if (!rc && want_img && !(rc = uf_write_f64_volume_output(sc, "H_img", H, dims, cal ? sp : NULL, err)) &&
        !(rc = uf_write_normals_output(sc, "normals", normals, dims, err)))
        rc = uf_write_f64_volume_output(sc, "sdf", sdf, dims, cal ? sp : NULL, err);
    if (!rc) {
        double sum = 0;
        for (int i = 0; i < m.nv; i++) sum += h[i];
        uf_metric_number(sc, "mean_H", m.nv ? sum / m.nv : 0);
        if (w > 0) { /* the same in µm⁻¹: H per voxel / (µm per voxel) */
            uf_metric_number(sc, "mean_H_um", m.nv ? sum / m.nv / w : 0);
            uf_metric_number(sc, "voxel_size_um", w);
        }
    }
done:
    free(H);
    free(normals);
    free(sdf);
    free(h);
done0:
    free(mask);
    geo_mesh_free(&m);
    return rc;
}
