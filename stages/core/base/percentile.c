/* stages/core/base/percentile.c: numpy's linear percentile by quickselect (see percentile.h). */
#include "stages/core/base/percentile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
