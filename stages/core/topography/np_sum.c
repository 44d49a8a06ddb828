/* stages/core/topography/np_sum.c: numpy's blocked pairwise sum (see np_sum.h). */
#include "stages/core/topography/np_sum.h"

#include <math.h>

static double pairwise(const double *a, size_t n, size_t s, int nan0) {
#define AT(i) (nan0 && isnan(a[(i) * s]) ? 0.0 : a[(i) * s])
    if (n < 8) {
        double r = 0.0;
        for (size_t i = 0; i < n; i++) r += AT(i);
        return r;
    }
    if (n <= 128) {
        double r[8];
        size_t i;
        for (i = 0; i < 8; i++) r[i] = AT(i);
        for (i = 8; i < n - n % 8; i += 8)
            for (size_t j = 0; j < 8; j++) r[j] += AT(i + j);
        double t = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) t += AT(i);
        return t;
    }
#undef AT
    size_t h = n / 2;
    h -= h % 8;
    return pairwise(a, h, s, nan0) + pairwise(a + h * s, n - h, s, nan0);
}

static double blocked(const double *a, size_t n, size_t s, int nan0) {
    double t = 0.0;
    for (size_t k = 0; k < n; k += 8192) t += pairwise(a + k * s, n - k < 8192 ? n - k : 8192, s, nan0);
    return t;
}

double geo_topo_np_sum(const double *a, size_t n, size_t stride) { return blocked(a, n, stride, 0); }

double geo_topo_np_mean(const double *a, size_t n, size_t stride) { return blocked(a, n, stride, 0) / (double)n; }

double geo_topo_np_nanmean(const double *a, size_t n, size_t stride) {
    size_t cnt = 0;
    for (size_t k = 0; k < n; k++) cnt += !isnan(a[k * stride]);
    return cnt ? blocked(a, n, stride, 1) / (double)cnt : NAN;
}
