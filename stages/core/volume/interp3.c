/* stages/core/volume/interp3.c: trilinear sampling with RegularGridInterpolator semantics.
 *
 * Each point is independent: locate the cell per axis, form the 8 corner weights in scipy's
 * product order, sum in scipy's corner order.  Points are split over OpenMP threads.
 */
#include "stages/core/volume/interp3.h"

#include <math.h>
#include <stdint.h>

#include "stages/core/volume/volume.h"

/* One point; the caller has dealt with bounds and NaN. */
static double sample(const double *vol, const size_t dims[3], const double x[3]) {
    size_t lo[3], hi[3];
    double y[3];
    for (int d = 0; d < 3; d++) {
        const size_t n = dims[d];
        if (n == 1) {
            lo[d] = hi[d] = 0;
            y[d] = 0.0;
            continue;
        }
        const double top = (double)(n - 2);
        double f = floor(x[d]);
        if (f < 0.0) f = 0.0;
        if (f > top) f = top;
        lo[d] = (size_t)f;
        hi[d] = lo[d] + 1;
        y[d] = (x[d] - f) / 1.0; /* (x − grid[i]) / (grid[i+1] − grid[i]) */
    }
    double value = 0.0;
    for (int c = 0; c < 8; c++) {
        const int c0 = c >> 2 & 1, c1 = c >> 1 & 1, c2 = c & 1;
        const double w = ((1.0 * (c0 ? y[0] : 1.0 - y[0])) * (c1 ? y[1] : 1.0 - y[1])) * (c2 ? y[2] : 1.0 - y[2]);
        const size_t e = ((c0 ? hi[0] : lo[0]) * dims[1] + (c1 ? hi[1] : lo[1])) * dims[2] + (c2 ? hi[2] : lo[2]);
        value = value + vol[e] * w;
    }
    return value;
}

static int outside(const size_t dims[3], const double x[3], int *axis) {
    for (int d = 0; d < 3; d++)
        if (!(x[d] >= 0.0 && x[d] <= (double)(dims[d] - 1))) {
            *axis = d;
            return 1;
        }
    return 0;
}

int geo_interp3_linear(const double *vol, const size_t dims[3], const double *pts, size_t npts, int bounds_error,
                       const double *fill_value, double *out, uf_error *err) {
    /* check inputs */
    size_t n;
    int rc = geo_volume_dims_count(dims, &n, err);
    if (rc) return rc;
    if (bounds_error)
        for (size_t k = 0; k < npts; k++) {
            int axis;
            if (outside(dims, pts + 3 * k, &axis))
                return UF_ERR(err, UF_EINVAL, NULL,
                              "point %zu (%g, %g, %g) is out of bounds in dimension %d (0 to %zu)", k, pts[3 * k],
                              pts[3 * k + 1], pts[3 * k + 2], axis, dims[axis] - 1);
        }

    /* compute */
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < npts; k++) {
        const double *x = pts + 3 * k;
        int axis;
        if (isnan(x[0]) || isnan(x[1]) || isnan(x[2])) out[k] = NAN;
        else if (fill_value && outside(dims, x, &axis)) out[k] = *fill_value;
        else out[k] = sample(vol, dims, x);
    }
    return 0;
}
