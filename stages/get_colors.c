/* stages/get_colors.c: colour a mesh by one of its vertex scalars (Visualisation.colors.get_colors).
 *
 * The seed colours the mean curvature as
 *     surf_H_colors = get_colors(surf_H / 0.160, cm.Spectral_r, vmin=-1, vmax=1)
 *     mesh.visual.vertex_colors = uint8(255 * surf_H_colors[:, :3])
 * so this stage reads the vertex scalar `scalar` of the input mesh, divides it by `scale`,
 * maps it through the named matplotlib colormap with get_colors' normalisation
 * (stages/core/plot/colormap.h has the exact rules), and writes
 *     mesh    the input mesh with its vertex colours set: uint8(255·rgb) truncated, alpha 255
 *     colors  a record with one field, colors: the nv×4 double RGBA in [0,1] (the seed's
 *             surf_H_colors, as savemat stores it)
 * Metrics: the vmin and vmax used (the data's when unset), and the number of NaN values.
 */
#include <math.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/plot/colormap.h"
#include "stages/stages.h"

/* The scalar divided by scale (caller frees), or NULL with err set. */
static double *scaled_values(const geo_mesh *m, const char *name, double scale, uf_error *err) {
    const double *h = geo_mesh_scalar(m, name);
    if (!h) {
        UF_ERR(err, UF_EINVAL, NULL, "the input mesh has no vertex scalar '%.64s'", name);
        if (m->n_scalars) uf_error_hint(err, "its first vertex scalar is '%.64s'", m->scalar_names[0]);
        return NULL;
    }
    double *v = malloc((size_t)(m->nv ? m->nv : 1) * sizeof *v);
    if (!v) {
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d values", m->nv);
        return NULL;
    }
    for (int i = 0; i < m->nv; i++) v[i] = h[i] / scale;
    return v;
}

static int write_colors_record(uf_stage_ctx *sc, const double *rgba, int nv, uf_error *err) {
    /* rgba is row-major nv×4; a MAT array is column-major, so transpose into the record */
    double *cm = malloc((size_t)(nv ? nv : 1) * 4 * sizeof *cm);
    if (!cm) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the colour record");
    for (int i = 0; i < nv; i++)
        for (int c = 0; c < 4; c++) cm[(size_t)c * (size_t)nv + (size_t)i] = rgba[4 * (size_t)i + c];
    geo_record *r = geo_record_new();
    const size_t dims[2] = {(size_t)nv, 4};
    int rc = r ? geo_record_add(r, "colors", GEO_CLASS_DOUBLE, 2, dims, cm, err)
               : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the colour record");
    free(cm);
    if (!rc) rc = uf_write_record_output(sc, "colors", r, err);
    geo_record_free(r);
    return rc;
}

int get_colors_run(uf_stage_ctx *sc, uf_error *err) {
    geo_colormap cmap;
    int rc = geo_colormap_get(uf_param_string(sc, "colormap"), &cmap, err);
    if (rc) return rc;
    geo_colors_opts o = {0};
    if ((o.has_vmin = !uf_param_is_null(sc, "vmin"))) o.vmin = uf_param_number(sc, "vmin");
    if ((o.has_vmax = !uf_param_is_null(sc, "vmax"))) o.vmax = uf_param_number(sc, "vmax");
    if ((o.has_bg_label = !uf_param_is_null(sc, "bg_label"))) o.bg_label = uf_param_number(sc, "bg_label");
    const double scale = uf_param_number(sc, "scale");

    geo_mesh m;
    geo_mesh_init(&m);
    rc = uf_read_mesh_input(sc, "mesh", &m, err);
    if (rc) return rc;
    double *v = scaled_values(&m, uf_param_string(sc, "scalar"), scale, err);
    double *rgba = v ? malloc((size_t)(m.nv ? m.nv : 1) * 4 * sizeof *rgba) : NULL;
    uint8_t *u8 = rgba ? malloc((size_t)(m.nv ? m.nv : 1) * 4) : NULL;
    if (!v) rc = err->code;
    else if (!u8) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d colours", m.nv);
    double used[2] = {NAN, NAN};
    if (!rc) rc = geo_get_colors(&cmap, v, (size_t)m.nv, &o, rgba, used, err);
    if (!rc) {
        geo_colors_to_u8(rgba, (size_t)m.nv, u8);
        free(m.rgba);
        m.rgba = u8;
        u8 = NULL;
        rc = uf_write_mesh_output(sc, "mesh", &m, err);
    }
    if (!rc) rc = write_colors_record(sc, rgba, m.nv, err);
    if (!rc) {
        int nan = 0;
        for (int i = 0; i < m.nv; i++) nan += isnan(v[i]);
        if (isfinite(used[0])) uf_metric_number(sc, "vmin", used[0]);
        if (isfinite(used[1])) uf_metric_number(sc, "vmax", used[1]);
        uf_metric_number(sc, "nan_values", nan);
    }
    free(u8);
    free(rgba);
    free(v);
    geo_mesh_free(&m);
    return rc;
}
