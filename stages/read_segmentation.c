/* stages/read_segmentation.c: stage — a segmented cell from a TIFF stack, ready for
 * marching_cubes_mesh_binary.
 *
 * u-Unwrap3D's tutorials (Step 0) read the stack with skimage.io.imread, segment it, and
 * mesh img_binary.transpose(2,1,0); a user with a segmentation already starts at the
 * binary.  This stage reads it (a multi-page TIFF or an ImageJ hyperstack of one channel,
 * uint8 or uint16, pages z, rows y, columns x: stages/core/io/tiff_io.h), picks the cell
 * (labels == label, else every non-zero voxel; then segmentation.largest_component_vol when
 * largest_component: stages/core/volume/components.h) and writes it transposed (2,1,0),
 * uint8 0/1 in mesh axis order [x, y, z], calibrated with the voxel size in µm.
 *
 * Voxel size: voxel_size (a number, or [z, y, x]) when given, else the file's ImageJ
 * unit/spacing and resolution tags.  Bad files are UF_EBADINPUT (the run exits 2), one line
 * naming the file and what to change: not a 3-D stack, several channels or frames, float
 * samples, no foreground, label absent, voxel size neither in the file nor given.
 * Metrics: n_voxels (the cell's), n_components (with largest_component), voxel_size_z/y/x
 * (µm), spacing_source ("parameter" or "file"), anisotropy (max/min spacing).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/glue/params.h"
#include "stages/core/io/tiff_io.h"
#include "stages/core/volume/components.h"
#include "stages/stages.h"

#define BAD(...) UF_ERR(err, UF_EBADINPUT, NULL, __VA_ARGS__)

/* The voxel size [z, y, x] µm: the parameter, else the file's; a warning when both say and differ. */
static int spacing(uf_stage_ctx *sc, const char *path, const geo_tiff_info *in, double zyx[3], uf_error *err) {
    const int file = in->known[0] && in->known[1] && in->known[2];
    if (uf_param_voxel_size(sc, "voxel_size", zyx)) {
        for (int k = 0; file && k < 3; k++)
            if (fabs(in->spacing[k] - zyx[k]) > 1e-6 * zyx[k]) {
                uf_warn(sc, "voxel_size [%g, %g, %g] replaces the file's [%g, %g, %g] µm", zyx[0], zyx[1], zyx[2],
                        in->spacing[0], in->spacing[1], in->spacing[2]);
                break;
            }
        uf_metric_string(sc, "spacing_source", "parameter");
        return 0;
    }
    if (!file) {
        const char *ax[3] = {"z", "y", "x"};
        char missing[16] = "";
        for (int k = 0; k < 3; k++)
            if (!in->known[k]) strcat(missing, missing[0] ? "," : ""), strcat(missing, ax[k]);
        return BAD("'%s' does not say its voxel size along %s (no ImageJ unit/spacing or resolution tags): "
                   "give voxel_size: [z, y, x] in um",
                   path, missing);
    }
    memcpy(zyx, in->spacing, 3 * sizeof *zyx);
    uf_metric_string(sc, "spacing_source", "file");
    return 0;
}

/* mask = the cell's voxels of the (z, y, x) stack v; *n their count. */
static int pick(uf_stage_ctx *sc, const char *path, const geo_volume *v, uint8_t *mask, size_t *n, uf_error *err) {
    const size_t nv = geo_volume_count(v);
    const int has_label = !uf_param_is_null(sc, "label");
    const long long label = has_label ? uf_param_int(sc, "label") : 0;
    unsigned maxv = 0;
    size_t fg = 0;
    for (size_t i = 0; i < nv; i++) {
        unsigned x = v->dtype == GEO_U8 ? ((const uint8_t *)v->data)[i] : ((const uint16_t *)v->data)[i];
        maxv = x > maxv ? x : maxv;
        fg += (mask[i] = has_label ? x == (unsigned long long)label : x != 0);
    }
    if (maxv == 0) return BAD("'%s' has no foreground (every voxel is 0): give the segmentation of the cell", path);
    if (!fg)
        return BAD("label %lld is not in '%s' (its largest label is %u): set 'label' to a label the image holds, "
                   "or null for every non-zero voxel",
                   label, path, maxv);
    *n = fg;
    if (!uf_param_bool(sc, "largest_component")) return 0;
    size_t ncomp = 0;
    int rc = geo_largest_component_u8(mask, v->dims, (int)uf_param_int(sc, "connectivity"), &ncomp, n, err);
    if (!rc) uf_metric_number(sc, "n_components", (double)ncomp);
    return rc;
}

int read_segmentation_run(uf_stage_ctx *sc, uf_error *err) {
    const char *path = uf_param_string(sc, "imgfile");
    geo_tiff_info info;
    int rc = geo_tiff_read_info(path, &info, err);
    if (rc) return rc == UF_EINVAL ? (err->code = UF_EBADINPUT) : rc;
    if ((info.channels > 1 && info.slices > 1) || info.frames > 1)
        return BAD("'%s' is a hyperstack of %zu channels, %zu slices and %zu frames: give one channel of one "
                   "time point",
                   path, info.channels, info.slices, info.frames);
    if (info.channels > 1) /* tifffile.imwrite(imagej=True) of a 3-D array says channels=N */
        uf_warn(sc, "'%s' says %zu channels of one slice; read as %zu z slices", path, info.channels, info.channels);
    if (info.pages < 2)
        return BAD("'%s' is a single 2-D image, not a 3-D stack: give a multi-page TIFF (one page per z slice)", path);
    double zyx[3];
    if ((rc = spacing(sc, path, &info, zyx, err))) return rc;
    geo_volume v, m, out;
    geo_volume_init(&v), geo_volume_init(&m), geo_volume_init(&out);
    if ((rc = geo_volume_read_tiff(path, &v, err))) return rc == UF_EINVAL ? (err->code = UF_EBADINPUT) : rc;
    if (v.dtype != GEO_U8 && v.dtype != GEO_U16)
        rc = BAD("'%s' holds %s samples: a segmentation is uint8 or uint16 (a binary or a label image)", path,
                 geo_dtype_name(v.dtype));
    size_t n = 0;
    if (!rc) rc = geo_volume_alloc(&m, v.dims[0], v.dims[1], v.dims[2], GEO_U8, err);
    if (!rc) rc = pick(sc, path, &v, m.data, &n, err);
    if (!rc) {
        geo_volume_set_spacing(&m, zyx);
        rc = geo_volume_transpose(&m, (const int[3]){2, 1, 0}, &out, err); /* spacing → [x, y, z] */
    }
    if (!rc) rc = uf_write_volume_output(sc, "binary", &out, err);
    if (!rc) {
        uf_metric_number(sc, "n_voxels", (double)n);
        uf_metric_number(sc, "voxel_size_z", zyx[0]);
        uf_metric_number(sc, "voxel_size_y", zyx[1]);
        uf_metric_number(sc, "voxel_size_x", zyx[2]);
        uf_metric_number(sc, "anisotropy", fmax(zyx[0], fmax(zyx[1], zyx[2])) / fmin(zyx[0], fmin(zyx[1], zyx[2])));
    }
    geo_volume_free(&v), geo_volume_free(&m), geo_volume_free(&out);
    return rc;
}
