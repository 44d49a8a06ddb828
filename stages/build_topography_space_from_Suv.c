/* stages/build_topography_space_from_Suv.c: stage — the topography space of S_ref(u, v).
 *
 * u-Unwrap3D: unzip.build_topography_space_from_Suv(Sref_uv, Sref_binary,
 * external_gradient_field, pad_size, alpha_step, outer_surf_pts, outer_n_dists, outer_pad_dist,
 * outer_method, outer_smooth_win_factor, inner_n_dists, inner_sdf_method, inner_source_mask,
 * inner_harmonic_ds, inner_method) → (topography_space, (N_in, N_out), alpha_step); the kernel
 * is stages/core/topography/topography_space.h, every step and convention described there.
 * Five switches fix the reference's bugs, off by default (docs/COMPATIBILITY.md).
 *
 * Outputs: `space`, the (D, M, N, 3) float32 volume of (x, y, z) triples (a volume of 3
 * components per voxel, D = N_in + N_out + 1), and `record`: N_inside, N_outside, alpha_step
 * under the seed's names (stages/glue/topography_space_io.h); the seed's
 * topographic_volume_space.mat is a savemat of both with S_uv (workflows/bleb_cell.yaml).
 * Metrics: N_in, N_out, alpha_step, D, M, N, shape ("DxMxNx3"), hausdorff (when computed), harmonic (whether the
 * inward field was the Poisson one), poisson_unknowns, poisson_u_max, inner_flips,
 * inner_shifted (whether the inward flow solved by the shifted 1-ring factor), inner_nnz_factor and the
 * phases' wall seconds (t_outer_field, t_outer, t_poisson, t_inner_field, t_inner_laplacian,
 * t_inner_factor, t_inner_steps; the Laplacian and factor run beside the fields).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/topography_space.h"
#include "stages/glue/artifact.h"
#include "stages/glue/binary_curvature_io.h"
#include "stages/glue/topography_space_io.h"
#include "stages/stages.h"

static int read_options(uf_stage_ctx *sc, geo_topo_space_opts *o, uf_error *err) {
    *o = geo_topo_space_opts_default();
    o->pad_size = (int)uf_param_int(sc, "pad_size");
    if (!(o->alpha_auto = uf_param_is_null(sc, "alpha_step"))) o->alpha_step = uf_param_number(sc, "alpha_step");
    if (!(o->outer_n_auto = uf_param_is_null(sc, "outer_n_dists"))) o->outer_n_dists = uf_param_number(sc, "outer_n_dists");
    o->outer_pad_dist = uf_param_number(sc, "outer_pad_dist");
    o->outer_method = strcmp(uf_param_string(sc, "outer_method"), "active_contours") ? GEO_TOPO_FORWARD_EULER
                                                                                     : GEO_TOPO_ACTIVE_CONTOURS;
    o->outer_smooth_win_factor = uf_param_number(sc, "outer_smooth_win_factor");
    if (uf_param_is_null(sc, "inner_n_dists"))
        return UF_ERR(err, UF_EINVAL, NULL, "'inner_n_dists' is null; give the number of inward steps");
    o->inner_n_dists = uf_param_number(sc, "inner_n_dists");
    o->inner_harmonic = !strcmp(uf_param_string(sc, "inner_sdf_method"), "harmonic");
    o->inner_harmonic_ds = uf_param_number(sc, "inner_harmonic_ds");
    o->inner_method = strcmp(uf_param_string(sc, "inner_method"), "forward_euler") ? GEO_TOPO_ACTIVE_CONTOURS
                                                                                   : GEO_TOPO_FORWARD_EULER;
    o->fix_pole_rows = uf_param_bool(sc, "fix_pole_rows");
    o->antipodal_pole_padding = uf_param_bool(sc, "antipodal_pole_padding");
    o->fix_outer_active_contours = uf_param_bool(sc, "fix_outer_active_contours");
    o->fix_inner_forward_euler_sign = uf_param_bool(sc, "fix_inner_forward_euler_sign");
    o->fix_source_offset = uf_param_bool(sc, "fix_source_offset");
    const char *ps = uf_param_string(sc, "poisson_solver");
    o->poisson_solver = !strcmp(ps, "cholmod") ? GEO_TOPO_POISSON_CHOLMOD : !strcmp(ps, "cg") ? GEO_TOPO_POISSON_CG
                                                                                              : GEO_TOPO_POISSON_AUTO;
    o->progress = uf_progress_hook, o->cancelled = uf_cancelled_hook, o->user = sc;
    return 0;
}

/* The external field: the record's first 4-D numeric field of shape (3, S0, S1, S2), planar
 * C order into *planar (3·S doubles, caller frees). */
static int read_external(uf_stage_ctx *sc, const size_t S[3], double **planar, uf_error *err) {
    *planar = NULL;
    if (!uf_input_path(sc, "external_gradient_field")) return 0;
    geo_record *r = uf_read_record_input(sc, "external_gradient_field", err);
    if (!r) return err->code ? err->code : UF_EIO;
    const geo_field *f = NULL;
    for (size_t k = 0; k < r->n && !f; k++)
        if (r->fields[k].rank == 4 && (r->fields[k].cls == GEO_CLASS_DOUBLE || r->fields[k].cls == GEO_CLASS_SINGLE))
            f = &r->fields[k];
    int rc = 0;
    if (!f || f->dims[0] != 3 || f->dims[1] != S[0] || f->dims[2] != S[1] || f->dims[3] != S[2]) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "'external_gradient_field' needs a field of shape (3, %zu, %zu, %zu)", S[0], S[1], S[2]);
        goto out;
    }
    const size_t n = S[0] * S[1] * S[2];
    *planar = malloc(sizeof **planar * 3 * n);
    if (!*planar) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for 'external_gradient_field'");
        goto out;
    }
    for (size_t c = 0; c < 3; c++)
        for (size_t i = 0; i < S[0]; i++)
            for (size_t j = 0; j < S[1]; j++)
                for (size_t k = 0; k < S[2]; k++) {
                    const size_t e = c + 3 * (i + S[0] * (j + S[1] * k));
                    (*planar)[c * n + (i * S[1] + j) * S[2] + k] =
                        f->cls == GEO_CLASS_SINGLE ? ((const float *)f->data)[e] : ((const double *)f->data)[e];
                }
out:
    geo_record_free(r);
    return rc;
}

static void metrics(uf_stage_ctx *sc, const geo_topo_space_result *r) {
    uf_metric_number(sc, "N_in", r->N_in);
    uf_metric_number(sc, "N_out", r->N_out);
    uf_metric_number(sc, "alpha_step", r->alpha_step);
    uf_metric_number(sc, "D", r->D);
    uf_metric_number(sc, "M", r->M);
    uf_metric_number(sc, "N", r->N);
    char shape[96];
    snprintf(shape, sizeof shape, "%dx%dx%dx3", r->D, r->M, r->N);
    uf_metric_string(sc, "shape", shape);
    if (isfinite(r->hausdorff)) uf_metric_number(sc, "hausdorff", r->hausdorff);
    uf_metric_bool(sc, "harmonic", r->harmonic_used);
    if (r->harmonic_used) {
        uf_metric_number(sc, "poisson_unknowns", (double)r->poisson.unknowns);
        uf_metric_number(sc, "poisson_u_max", r->poisson.u_max);
    }
    uf_metric_number(sc, "inner_flips", (double)r->inner_flips);
    uf_metric_bool(sc, "inner_shifted", r->inner_shifted);
    uf_metric_number(sc, "inner_nnz_factor", r->inner_nnz_factor);
    uf_metric_number(sc, "t_outer_field", r->t_outer_field);
    uf_metric_number(sc, "t_outer", r->t_outer);
    uf_metric_number(sc, "t_poisson", r->t_poisson);
    uf_metric_number(sc, "t_inner_field", r->t_inner_field);
    uf_metric_number(sc, "t_inner_laplacian", r->t_inner_laplacian);
    uf_metric_number(sc, "t_inner_factor", r->t_inner_factor);
    uf_metric_number(sc, "t_inner_steps", r->t_inner_steps);
}

int build_topography_space_from_Suv_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    geo_topo_space_opts o;
    int rc = read_options(sc, &o, err);
    if (rc) return rc;
    geo_volume uv;
    geo_volume_init(&uv);
    geo_mesh pts;
    geo_mesh_init(&pts);
    uint8_t *B = NULL, *src = NULL;
    double *ext = NULL;
    size_t dims[3], sdims[3];
    geo_topo_space_result r = {0};
    if ((rc = uf_read_volume_input(sc, "Sref_uv", &uv, err))) return rc;
    if (uv.dtype != GEO_F64 || uv.dims[2] != 3) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "'Sref_uv' must be an M x N x 3 float64 volume, got %zu x %zu x %zu %s", uv.dims[0],
                    uv.dims[1], uv.dims[2], geo_dtype_name(uv.dtype));
        goto out;
    }
    if ((rc = uf_read_mask_input(sc, "Sref_binary", &B, dims, err))) goto out;
    if (uf_input_path(sc, "outer_surf_pts") && (rc = uf_read_mesh_input(sc, "outer_surf_pts", &pts, err))) goto out;
    if (uf_input_path(sc, "inner_source_mask")) {
        if ((rc = uf_read_mask_input(sc, "inner_source_mask", &src, sdims, err))) goto out;
        if (memcmp(sdims, dims, sizeof dims)) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "'inner_source_mask' (%zu x %zu x %zu) must have Sref_binary's shape (%zu x %zu x %zu)",
                        sdims[0], sdims[1], sdims[2], dims[0], dims[1], dims[2]);
            goto out;
        }
    }
    if ((rc = read_external(sc, dims, &ext, err))) goto out;
    const size_t n = dims[0] * dims[1] * dims[2];
    geo_topo_field external;
    memset(&external, 0, sizeof external);
    if (ext) external = geo_topo_field_of(dims, ext, ext + n, ext + 2 * n, 1);
    const geo_topo_space_inputs in = {uv.data, (int)uv.dims[0], (int)uv.dims[1], B, {dims[0], dims[1], dims[2]},
                                      ext ? &external : NULL, pts.nv ? pts.V : NULL, (size_t)pts.nv, src, NULL};

    /* ---- compute ---- */
    rc = geo_topo_build_space(&in, &o, &r, err);

    /* ---- outputs ---- */
    const size_t tdims[3] = {(size_t)r.D, (size_t)r.M, (size_t)r.N};
    if (!rc) rc = uf_write_topo_space_output(sc, "space", r.T, tdims, err);
    if (!rc) rc = uf_write_topo_params_output(sc, "record", r.N_in, r.N_out, r.alpha_step, err);
    if (!rc) metrics(sc, &r);
    double sp[3]; /* the step and the depths in µm, when S_ref's binary says its voxel size */
    if (!rc && uf_input_spacing(sc, "Sref_binary", sp) &&
        fmax(sp[0], fmax(sp[1], sp[2])) <= fmin(sp[0], fmin(sp[1], sp[2])) * (1 + 1e-9)) {
        uf_metric_number(sc, "voxel_size_um", sp[0]);
        uf_metric_number(sc, "alpha_step_um", r.alpha_step * sp[0]);
        uf_metric_number(sc, "depth_in_um", r.N_in * r.alpha_step * sp[0]);
        uf_metric_number(sc, "depth_out_um", r.N_out * r.alpha_step * sp[0]);
    }
out:
    geo_topo_space_result_free(&r);
    geo_volume_free(&uv);
    geo_mesh_free(&pts);
    free(B), free(src), free(ext);
    return rc;
}
