/* stages/core/volume/resample_iso.c: shape-based interpolation onto the isotropic working
 * grid (see resample_iso.h).  One two-sided EDT of the whole volume, then one x-slice of
 * working points at a time through the trilinear interpolator, so that the point list stays
 * the size of a slice. */
#include "stages/core/volume/resample_iso.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/volume/edt.h"
#include "stages/core/volume/interp3.h"

int geo_resample_binary_iso(const uint8_t *mask, const size_t dims[3], const double spacing[3], double w,
                            size_t out_dims[3], double **out, uf_error *err) {
    *out = NULL;
    if (!(w > 0) || !isfinite(w))
        return UF_ERR(err, UF_EINVAL, NULL, "working voxel size '%g' must be a positive number", w);
    size_t m = 1;
    for (int k = 0; k < 3; k++) {
        if (!(spacing[k] > 0) || !isfinite(spacing[k]) || dims[k] == 0)
            return UF_ERR(err, UF_EINVAL, NULL, "spacing %d '%g' must be a positive number", k, spacing[k]);
        double nk = floor((double)(dims[k] - 1) * spacing[k] / w) + 1;
        if (!(nk < 1e9))
            return UF_ERR(err, UF_ENOMEM, NULL, "a working grid of %g voxels along axis %d is too large", nk, k);
        out_dims[k] = (size_t)nk;
        if (m > SIZE_MAX / sizeof(double) / out_dims[k])
            return UF_ERR(err, UF_ENOMEM, NULL, "the working grid is too large");
        m *= out_dims[k];
    }
    const size_t n = dims[0] * dims[1] * dims[2], slice = out_dims[1] * out_dims[2];
    double *f = malloc(n * sizeof *f), *o = malloc(m * sizeof *o), *pts = malloc(3 * slice * sizeof *pts);
    if (!f || !o || !pts) {
        free(f), free(o), free(pts);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zux%zux%zu working grid", out_dims[0], out_dims[1],
                      out_dims[2]);
    }
    int rc = geo_edt_two_sided(mask, dims, spacing, 0, f, err);
    for (size_t i = 0; !rc && i < n; i++)
        if (!mask[i]) f[i] = -f[i];
    const double fill = -w; /* outside the source grid: background */
    for (size_t i0 = 0; !rc && i0 < out_dims[0]; i0++) {
        size_t q = 0;
        for (size_t i1 = 0; i1 < out_dims[1]; i1++)
            for (size_t i2 = 0; i2 < out_dims[2]; i2++, q++) {
                pts[3 * q] = fmin((double)i0 * w / spacing[0], (double)(dims[0] - 1));
                pts[3 * q + 1] = fmin((double)i1 * w / spacing[1], (double)(dims[1] - 1));
                pts[3 * q + 2] = fmin((double)i2 * w / spacing[2], (double)(dims[2] - 1));
            }
        double *row = o + i0 * slice;
        rc = geo_interp3_linear(f, dims, pts, slice, 0, &fill, row, err);
        for (size_t k = 0; !rc && k < slice; k++) row[k] = fmin(1.0, fmax(0.0, 0.5 + row[k] / w));
    }
    free(f), free(pts);
    if (rc) {
        free(o);
        return rc;
    }
    *out = o;
    return 0;
}
