/* stages/core/sphere/uv_map.c: uv grid, point location, barycentric pull-back, length ratio
 * (see uv_map.h for the maths). */
#include "stages/core/sphere/uv_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"

/* numpy.linspace(start, stop, n)[i] */
static double linspace_at(double start, double stop, int n, int i) {
    if (i == n - 1) return stop;
    double step = (stop - start) / (double)(n - 1);
    return (double)i * step + start;
}

void geo_uv_grid(int M, int W, double *g) {
    for (int i = 0; i < M; i++) {
        double th = linspace_at(-M_PI, 0.0, M, i), st = sin(th), ct = cos(th);
        for (int j = 0; j < W; j++) {
            double ph = linspace_at(-M_PI, M_PI, W, j);
            double *p = g + 3 * ((size_t)i * (size_t)W + (size_t)j);
            p[0] = st * cos(ph), p[1] = st * sin(ph), p[2] = ct;
        }
    }
}

void geo_uv_match(const geo_tri_bvh *bvh, const double *Q, size_t nq, int32_t *tri, double *bary) {
    for (size_t k = 0; k < nq; k++) {
        double c[3];
        int32_t t = geo_tri_bvh_closest(bvh, Q + 3 * k, c, NULL);
        const double *P = bvh->tri + 9 * (size_t)t;
        double e0[3], e1[3], w[3], n[3], x[3];
        for (int d = 0; d < 3; d++) e0[d] = P[3 + d] - P[d], e1[d] = P[6 + d] - P[d], w[d] = c[d] - P[d];
        geo_vec3_cross(e0, e1, n);
        double nn = geo_vec3_dot(n, n);
        geo_vec3_cross(e0, w, x);
        double b2 = geo_vec3_dot(x, n) / nn;
        geo_vec3_cross(w, e1, x);
        double b1 = geo_vec3_dot(x, n) / nn;
        tri[k] = t;
        bary[3 * k] = 1.0 - b1 - b2, bary[3 * k + 1] = b1, bary[3 * k + 2] = b2;
    }
}

void geo_uv_interpolate(const int32_t *F, const int32_t *tri, const double *bary, size_t nq,
                        const double *vals, int D, double *out) {
    for (size_t k = 0; k < nq; k++) {
        const int32_t *f = F + 3 * (size_t)tri[k];
        const double *b = bary + 3 * k;
        for (int d = 0; d < D; d++)
            out[k * (size_t)D + (size_t)d] = b[0] * vals[(size_t)f[0] * (size_t)D + (size_t)d] +
                                             b[1] * vals[(size_t)f[1] * (size_t)D + (size_t)d] +
                                             b[2] * vals[(size_t)f[2] * (size_t)D + (size_t)d];
    }
}

void geo_uv_labels(const int32_t *F, const int32_t *tri, size_t nq, const int64_t *labels, int D,
                   int64_t *out) {
    for (size_t k = 0; k < nq; k++) {
        const int32_t *f = F + 3 * (size_t)tri[k];
        for (int d = 0; d < D; d++) {
            int64_t a = labels[(size_t)f[0] * (size_t)D + (size_t)d], b = labels[(size_t)f[1] * (size_t)D + (size_t)d],
                    c = labels[(size_t)f[2] * (size_t)D + (size_t)d], m;
            if (a == b || a == c) m = a;
            else if (b == c) m = b;
            else m = a < b ? (a < c ? a : c) : (b < c ? b : c);
            out[k * (size_t)D + (size_t)d] = m;
        }
    }
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* nanmean or nanmedian of x[0..n-1] (x is reordered by the median). */
static double nan_average(double *x, int n, geo_uv_avg avg) {
    int m = 0;
    for (int k = 0; k < n; k++)
        if (!isnan(x[k])) x[m++] = x[k];
    if (m == 0) return NAN;
    if (avg == GEO_UV_NANMEAN) {
        double s = 0;
        for (int k = 0; k < m; k++) s += x[k];
        return s / m;
    }
    qsort(x, (size_t)m, sizeof *x, cmp_double);
    return m % 2 ? x[m / 2] : 0.5 * (x[m / 2 - 1] + x[m / 2]);
}

static double seg_len(const double *a, const double *b) {
    double d0 = b[0] - a[0], d1 = b[1] - a[1], d2 = b[2] - a[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

double geo_uv_length_ratio(const double *S, int M, int W, geo_uv_avg avg) {
    double *col = malloc(sizeof *col * (size_t)W), *row = malloc(sizeof *row * (size_t)M);
    if (!col || !row) {
        free(col), free(row);
        return NAN;
    }
    for (int j = 0; j < W; j++) {
        double s = 0;
        for (int i = 0; i + 1 < M; i++) {
            double l = seg_len(S + 3 * ((size_t)i * W + j), S + 3 * ((size_t)(i + 1) * W + j));
            if (!isnan(l)) s += l;
        }
        col[j] = s;
    }
    for (int i = 0; i < M; i++) {
        double s = 0;
        for (int j = 0; j + 1 < W; j++) {
            double l = seg_len(S + 3 * ((size_t)i * W + j), S + 3 * ((size_t)i * W + j + 1));
            if (!isnan(l)) s += l;
        }
        row[i] = s;
    }
    double lv = nan_average(col, W, avg), lu = nan_average(row, M, avg);
    free(col), free(row);
    return lu / lv;
}

int geo_uv_width(double h, int M) {
    double x = h * (double)M;
    if (!isfinite(x) || x < 0 || x > 1e8) return -1;
    long w = 2 * (((long)x + 1) / 2);
    return w < 2 ? -1 : (int)w;
}
