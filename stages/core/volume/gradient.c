/* stages/core/volume/gradient.c: numpy.gradient (edge_order=1) and divergence on 3D volumes.
 *
 * One routine computes the derivative of voxel (i0,i1,i2) along an axis from its two
 * neighbours along that axis (the stride of the axis apart), so the three axes share it
 * and the divergence sums the three derivatives per voxel without temporaries.  Loops run
 * over contiguous rows; the derivative along axis 2 is taken inside each row.
 */
#include "stages/core/volume/gradient.h"

#include <math.h>
#include <stdint.h>

#include "stages/core/volume/volume.h"

static int check(const size_t dims[3], const double *spacing, int need_axis, uf_error *err) {
    size_t n;
    int rc = geo_volume_dims_count(dims, &n, err);
    if (rc) return rc;
    for (int d = 0; d < 3; d++) {
        if ((need_axis < 0 || need_axis == d) && dims[d] < 2)
            return UF_ERR(err, UF_EINVAL, NULL,
                          "axis %d has %zu sample; the gradient needs at least 2 (numpy edge_order 1)", d, dims[d]);
        if (spacing && (need_axis < 0 || need_axis == d) && (!isfinite(spacing[d]) || spacing[d] == 0.0))
            return UF_ERR(err, UF_EINVAL, NULL, "spacing[%d] is '%g'; expected a finite non-zero value", d, spacing[d]);
    }
    return 0;
}

/* ∂f/∂i at index i (of n along the axis), the axis' neighbours `stride` elements apart. */
static inline double deriv(const double *f, size_t i, size_t n, size_t stride, double h) {
    if (i == 0) return (f[stride] - f[0]) / h;
    if (i == n - 1) return (f[0] - f[-(ptrdiff_t)stride]) / h;
    return (f[stride] - f[-(ptrdiff_t)stride]) / (2.0 * h);
}

int geo_gradient_axis(const double *f, const size_t dims[3], int axis, double h, double *g, uf_error *err) {
    if (axis < 0 || axis > 2) return UF_ERR(err, UF_EINVAL, NULL, "axis '%d' is not 0, 1 or 2", axis);
    const double sp[3] = {h, h, h};
    int rc = check(dims, sp, axis, err);
    if (rc) return rc;
    const size_t n1 = dims[1], n2 = dims[2];
    const size_t stride[3] = {n1 * n2, n2, 1};
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t i0 = 0; i0 < dims[0]; i0++)
        for (size_t i1 = 0; i1 < n1; i1++) {
            const size_t base = (i0 * n1 + i1) * n2, idx[2] = {i0, i1};
            const double *fr = f + base;
            double *gr = g + base;
            if (axis == 2) { /* the ends apart, so that the interior loop has no branch */
                gr[0] = deriv(fr, 0, n2, 1, h), gr[n2 - 1] = deriv(fr + n2 - 1, n2 - 1, n2, 1, h);
                for (size_t i2 = 1; i2 + 1 < n2; i2++) gr[i2] = (fr[i2 + 1] - fr[i2 - 1]) / (2.0 * h);
            } else {
                const size_t i = idx[axis], n = dims[axis], s = stride[axis];
                const double *up = i + 1 < n ? fr + s : fr, *down = i > 0 ? fr - s : fr; /* as deriv() */
                const double den = (i == 0 || i == n - 1) ? h : 2.0 * h;
                for (size_t i2 = 0; i2 < n2; i2++) gr[i2] = (up[i2] - down[i2]) / den;
            }
        }
    return 0;
}

int geo_gradient(const double *f, const size_t dims[3], const double *spacing, double *g0, double *g1, double *g2,
                 uf_error *err) {
    double *g[3] = {g0, g1, g2};
    for (int d = 0; d < 3; d++) {
        if (!g[d]) continue;
        int rc = geo_gradient_axis(f, dims, d, spacing ? spacing[d] : 1.0, g[d], err);
        if (rc) return rc;
    }
    return 0;
}

int geo_divergence(const double *v0, const double *v1, const double *v2, const size_t dims[3],
                   const double *spacing, double *div, uf_error *err) {
    int rc = check(dims, spacing, -1, err);
    if (rc) return rc;
    const double h[3] = {spacing ? spacing[0] : 1.0, spacing ? spacing[1] : 1.0, spacing ? spacing[2] : 1.0};
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2];
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t i0 = 0; i0 < n0; i0++)
        for (size_t i1 = 0; i1 < n1; i1++) {
            const size_t base = (i0 * n1 + i1) * n2;
            for (size_t i2 = 0; i2 < n2; i2++) {
                const size_t e = base + i2;
                const double t0 = deriv(v0 + e, i0, n0, n1 * n2, h[0]);
                const double t1 = deriv(v1 + e, i1, n1, n2, h[1]);
                const double t2 = deriv(v2 + e, i2, n2, 1, h[2]);
                div[e] = (t0 + t1) + t2;
            }
        }
    return 0;
}
