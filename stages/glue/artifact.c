/* stages/glue/artifact.c: the artifact formats table and the stage-side read/write helpers.
 *
 * The engine moves artifacts as files; this is the only place that knows which io module
 * reads and writes each artifact type's canonical bytes. */
#include "stages/glue/artifact.h"

#include <string.h>

#include "stages/core/plot/curve_plot.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"

static const char *const kMeshExts[] = {"ply", "obj", "off", NULL};
static const char *const kVolumeExts[] = {"tif", "tiff", NULL};
static const char *const kRecordExts[] = {"mat", "json", NULL};
static const char *const kImageExts[] = {"tif", "png", NULL};
static const char *const kPlotExts[] = {"svg", "png", NULL};

static const uf_format kFormats[] = {
    {"image", "tif", kImageExts, uf_convert_image, 0, NULL},
    {"mesh", "ply", kMeshExts, uf_convert_mesh, 0, NULL},
    {"plot", "svg", kPlotExts, uf_convert_plot, 0, NULL},
    {"record", "mat", kRecordExts, uf_convert_record, 0, NULL},
    {"volume", "tif", kVolumeExts, uf_convert_volume, 1, uf_describe_volume},
};

/* A plot is drawn once; its SVG carries the numbers, so .png is a re-render at 2 px/pt. */
int uf_convert_plot(const char *src, const char *dst, const char *ext, uf_error *err) {
    if (strcmp(ext, "png") != 0) return UF_ERR(err, UF_EINVAL, NULL, "a plot cannot be written as '.%s'", ext);
    return geo_curve_plot_svg_to_png(src, dst, 2.0, err);
}

const uf_format *uf_artifact_formats(size_t *n) {
    *n = sizeof kFormats / sizeof kFormats[0];
    return kFormats;
}

static const char *input_or_error(uf_stage_ctx *sc, const char *port, uf_error *err) {
    const char *p = uf_input_path(sc, port);
    if (!p) UF_ERR(err, UF_EINVAL, NULL, "input '%s' is not connected", port);
    return p;
}

int uf_read_mesh_input(uf_stage_ctx *sc, const char *port, geo_mesh *out, uf_error *err) {
    const char *p = input_or_error(sc, port, err);
    return p ? geo_mesh_read_ply(p, out, err) : UF_EINVAL;
}

int uf_write_mesh_output(uf_stage_ctx *sc, const char *port, const geo_mesh *m, uf_error *err) {
    return geo_mesh_write_ply(uf_output_path(sc, port), m, err);
}

int uf_read_volume_input_any(uf_stage_ctx *sc, const char *port, geo_volume *out, uf_error *err) {
    const char *p = input_or_error(sc, port, err);
    return p ? geo_volume_read_tiff(p, out, err) : UF_EINVAL;
}

int uf_read_volume_input(uf_stage_ctx *sc, const char *port, geo_volume *out, uf_error *err) {
    int rc = uf_read_volume_input_any(sc, port, out, err);
    const size_t C = geo_volume_components(out);
    if (rc || C == 1) return rc;
    rc = UF_ERR(err, UF_EINVAL, NULL, "input '%s' is a volume of %zu values per voxel (%zux%zux%zux%zu %s); this stage reads "
                "one value per voxel", port, C, out->dims[0], out->dims[1], out->dims[2], C, geo_dtype_name(out->dtype));
    uf_error_hint(err, "connect a one-component volume to '%s' (a topography space feeds topographic_binary, "
                  "uv_depth_pts3D_to_xyz_pts3D, sample_flattened_topography or savemat)", port);
    geo_volume_free(out);
    return rc;
}

int uf_write_volume_output(uf_stage_ctx *sc, const char *port, const geo_volume *v, uf_error *err) {
    return geo_volume_write_tiff(uf_output_path(sc, port), v, err);
}

geo_record *uf_read_record_input(uf_stage_ctx *sc, const char *port, uf_error *err) {
    const char *p = input_or_error(sc, port, err);
    return p ? geo_record_read_mat(p, err) : NULL;
}

int uf_write_record_output(uf_stage_ctx *sc, const char *port, const geo_record *r, uf_error *err) {
    return geo_record_write_mat(uf_output_path(sc, port), r, err);
}
