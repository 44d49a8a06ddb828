/* stages/core/topography/field.c: gradient, float32-rounded normalisation, Gaussian smoothing and
 * renormalisation of a scalar volume into a unit vector field (see field.h). */
#include "stages/core/topography/field.h"
#include "stages/core/base/big_alloc.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/gradient.h"

void geo_topo_vfield_free(geo_topo_vfield *v) {
    if (!v) return;
    for (int k = 0; k < 3; k++) free(v->c[k]), v->c[k] = NULL;
    for (int d = 0; d < 3; d++) v->dims[d] = v->full[d] = v->origin[d] = v->lo[d] = v->hi[d] = 0;
}

geo_topo_field geo_topo_vfield_view(const geo_topo_vfield *v) {
    geo_topo_field f = geo_topo_field_of(v->full, v->c[0], v->c[1], v->c[2], 1);
    for (int d = 0; d < 3; d++) f.origin[d] = v->origin[d], f.sdims[d] = v->dims[d], f.lo[d] = v->lo[d], f.hi[d] = v->hi[d];
    return f;
}

/* g ← g / (|g| + 1e-20), the denominator rounded to float32 when f32. */
static void normalise(double *g0, double *g1, double *g2, size_t n, int f32) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t e = 0; e < n; e++) {
        double s = sqrt((g0[e] * g0[e] + g1[e] * g1[e]) + g2[e] * g2[e]) + 1e-20;
        if (f32) s = (double)(float)s;
        g0[e] = g0[e] / s, g1[e] = g1[e] / s, g2[e] = g2[e] / s;
    }
}

int geo_topo_unit_field(const double *f, const size_t dims[3], double sigma, int (*cancelled)(void *), void *user,
                        geo_topo_vfield *out, uf_error *err) {
    geo_topo_vfield_free(out);
    if (!(sigma >= 0 && isfinite(sigma)))
        return UF_ERR(err, UF_EINVAL, NULL, "the field's smoothing sigma must be finite and >= 0, got '%g'", sigma);
    size_t n = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] < 2)
            return UF_ERR(err, UF_EINVAL, NULL, "the volume needs at least 2 voxels per axis, axis %d has %zu", d,
                          dims[d]);
        if (n > SIZE_MAX / dims[d] / sizeof(double))
            return UF_ERR(err, UF_ENOMEM, NULL, "volume %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        n *= dims[d];
    }
    double *spare = NULL;
    for (int k = 0; k < 3; k++) out->c[k] = geo_big_malloc(sizeof(double) * n);
    if (sigma > 0) spare = geo_big_malloc(sizeof(double) * n);
    int rc = 0;
    if (!out->c[0] || !out->c[1] || !out->c[2] || (sigma > 0 && !spare)) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the vector field of a %zux%zux%zu volume (%.1f GB)",
                    dims[0], dims[1], dims[2], (sigma > 0 ? 4.0 : 3.0) * (double)n * 8 / 1e9);
        goto out;
    }
    for (int d = 0; d < 3; d++) out->dims[d] = out->full[d] = out->hi[d] = dims[d], out->origin[d] = out->lo[d] = 0;
    rc = geo_gradient(f, dims, NULL, out->c[0], out->c[1], out->c[2], err);
    if (rc) goto out;
    normalise(out->c[0], out->c[1], out->c[2], n, 1);
    if (sigma > 0) {
        const double s3[3] = {sigma, sigma, sigma};
        for (int k = 0; k < 3 && !rc; k++) {
            if (cancelled && cancelled(user)) {
                rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
                break;
            }
            rc = geo_gaussian_filter(out->c[k], dims, s3, GEO_BOUNDARY_REFLECT, 0.0, 4.0, spare, err);
            double *t = out->c[k];
            out->c[k] = spare, spare = t;
        }
        if (rc) goto out;
    }
    normalise(out->c[0], out->c[1], out->c[2], n, 0);
out:
    free(spare);
    if (rc) geo_topo_vfield_free(out);
    return rc;
}
