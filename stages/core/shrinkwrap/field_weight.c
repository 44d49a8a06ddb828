/* stages/core/shrinkwrap/field_weight.c: the curvature weighting of the shrinkwrap's field (see
 * field_weight.h). */
#include "stages/core/shrinkwrap/field_weight.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/gradient.h"

/* The k-th smallest of a[0..n-1] (0-based), partially reordering a: Hoare quickselect with a
 * median-of-three pivot; deterministic. */
static double select_kth(double *a, size_t n, size_t k) {
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double x = a[lo], y = a[mid], z = a[hi];
        double pivot = x < y ? (y < z ? y : (x < z ? z : x)) : (x < z ? x : (y < z ? z : y));
        size_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot) i++;
            while (a[j] > pivot) j--;
            if (i <= j) {
                double t = a[i];
                a[i] = a[j], a[j] = t;
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else return a[k];
    }
    return a[k];
}

/* The smallest element of a[from..n-1]. */
static double min_from(const double *a, size_t from, size_t n) {
    double m = a[from];
    for (size_t i = from + 1; i < n; i++)
        if (a[i] < m) m = a[i];
    return m;
}

/* numpy's linear percentile: position q = p/100·(n−1) between the sorted values x[⌊q⌋] and
 * x[⌊q⌋+1], with numpy's lerp (a + t(b − a), or b − (b − a)(1 − t) for t ≥ ½). */
int geo_percentiles(const double *x, size_t n, const double *p, size_t m, double *out, uf_error *err) {
    double *a = malloc(n * sizeof *a);
    if (!a) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a percentile of %zu values", n);
    memcpy(a, x, n * sizeof *a); /* selection only permutes a: one copy serves every p */
    for (size_t j = 0; j < m; j++) {
        double q = p[j] / 100.0 * (double)(n - 1);
        size_t k = (size_t)floor(q);
        if (k >= n - 1) k = n - 1;
        double t = q - (double)k, lo = select_kth(a, n, k);
        double hi = k + 1 < n ? min_from(a, k + 1, n) : lo; /* after selection, a[k+1..] ≥ a[k] */
        out[j] = t >= 0.5 ? hi - (hi - lo) * (1 - t) : lo + t * (hi - lo);
    }
    free(a);
    return 0;
}

int geo_percentile(const double *x, size_t n, double p, double *out, uf_error *err) {
    return geo_percentiles(x, n, &p, 1, out, err);
}

int geo_curvature_weight_field(const double *sdf, const size_t dims[3], double *field, uf_error *err) {
    size_t n = dims[0] * dims[1] * dims[2];
    double *g = malloc(3 * n * sizeof *g), *H = malloc(n * sizeof *H);
    int rc = 0;
    if (!g || !H) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature weighting");
    if (!rc) rc = geo_gradient(sdf, dims, NULL, g, g + n, g + 2 * n, err);
    if (!rc) {
        for (size_t i = 0; i < n; i++) {
            double s = sqrt(g[i] * g[i] + g[n + i] * g[n + i] + g[2 * n + i] * g[2 * n + i]) + 1e-20;
            g[i] /= s, g[n + i] /= s, g[2 * n + i] /= s;
        }
        rc = geo_divergence(g, g + n, g + 2 * n, dims, NULL, H, err);
    }
    const double ps[2] = {0.01, 99.99};
    double pv[2] = {0, 0};
    if (!rc) {
        for (size_t i = 0; i < n; i++) H[i] = fabs(-0.5 * H[i]);
        rc = geo_percentiles(H, n, ps, 2, pv, err);
    }
    double p0 = pv[0], p1 = pv[1];
    for (size_t i = 0; !rc && i < n; i++) {
        /* numpy.interp(x, (p0, p1), (0, 1)): 0 at or below p0, 1 at or above p1 */
        double w = H[i] <= p0 ? 0.0 : H[i] >= p1 ? 1.0 : (H[i] - p0) / (p1 - p0);
        field[3 * i] *= w, field[3 * i + 1] *= w, field[3 * i + 2] *= w;
    }
    free(g), free(H);
    return rc;
}
