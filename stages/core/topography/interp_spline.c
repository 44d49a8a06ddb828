/* stages/core/topography/interp_spline.c: RegularGridInterpolator's spline methods on voxel grids
 * (see interp.h): 'cubic' and 'quintic' (tensor-product interpolating B-splines) and 'pchip'.
 *
 * cubic / quintic (degree k = 3 / 5).  scipy 1.10 folds 1-D make_interp_spline(x, y, k) fits
 * axis by axis (last axis first) at each point; each fit is linear in the data and is the
 * not-a-knot interpolant with knots  t = (x_0)^(k+1), x_{m+1} … x_{n−m−2}, (x_{n−1})^(k+1),
 * m = (k−1)/2, so the fold is the tensor-product spline interpolating the volume at every
 * voxel, whatever the order of the axes.  Here the spline's coefficients are solved once for
 * the whole volume, axis by axis: on each line along an axis, A c = y with A_ij = B_j(x_i),
 * the collocation matrix, which is banded (half-width k) and totally positive (Schoenberg–
 * Whitney holds at the data sites), so band Gaussian elimination without pivoting is stable
 * (de Boor, A Practical Guide to Splines, XIII).  A point then reads (k+1)^3 coefficients:
 *     f(q) = Σ_a Σ_b Σ_c N_a(q_0) N_b(q_1) N_c(q_2) C[l_0−k+a, l_1−k+b, l_2−k+c],
 * N the k+1 basis functions non-zero on the knot interval l_d ∋ q_d (Cox–de Boor recursion).
 * Agreement with scipy is to rounding (the operations differ), not to the bit.
 *
 * pchip: not linear in the data, so the fold's order matters; it is followed exactly: along
 * axis 2 first, then 1, then 0, each a 1-D PchipInterpolator (Fritsch–Carlson slopes with
 * scipy's weighted harmonic mean, here of equal weights as the spacing is 1, and its
 * one-sided three-point end slopes, shape-preserving) evaluated as scipy's PPoly does
 * (Σ c_j s^(3−j), s the offset in the interval).  Each 1-D value depends on at most the 4
 * samples around its interval (3 at an end), so a point reads a 4×4×4 window instead of
 * scipy's whole planes, with the same arithmetic per value.
 */
#include "stages/core/topography/interp_spline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- B-splines ---------------------------------------------------------------------------- */

typedef struct axis_spline {
    int n, k;
    double *t;   /* n + k + 1 knots */
    double *lu;  /* n × (2k+1) band of the LU of the collocation matrix, A[i][j] at [i·w + j − i + k] */
} axis_spline;

/* The knot interval l (k ≤ l ≤ n−1) with t_l ≤ x < t_{l+1}; the last one for x = x_{n−1}. */
static int knot_interval(const axis_spline *s, double x) {
    int lo = s->k, hi = s->n - 1; /* t_lo ≤ x holds (x ≥ 0), find the largest such l ≤ n−1 */
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (s->t[mid] <= x) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

/* N[0..k]: the basis functions l−k .. l at x (Cox–de Boor, Piegl & Tiller A2.2). */
static void basis(const axis_spline *s, int l, double x, double *N) {
    double left[6], right[6];
    N[0] = 1.0;
    for (int j = 1; j <= s->k; j++) {
        left[j] = x - s->t[l + 1 - j], right[j] = s->t[l + j] - x;
        double saved = 0.0;
        for (int r = 0; r < j; r++) {
            double tmp = N[r] / (right[r + 1] + left[j - r]);
            N[r] = saved + right[r + 1] * tmp;
            saved = left[j - r] * tmp;
        }
        N[j] = saved;
    }
}

static int axis_spline_init(axis_spline *s, int n, int k, uf_error *err) {
    s->n = n, s->k = k;
    int w = 2 * k + 1, m = (k - 1) / 2;
    s->t = malloc(sizeof *s->t * (size_t)(n + k + 1));
    s->lu = calloc((size_t)n * (size_t)w, sizeof *s->lu);
    if (!s->t || !s->lu) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a spline of %d samples", n);
    int q = 0;
    for (int j = 0; j <= k; j++) s->t[q++] = 0.0;
    for (int j = m + 1; j <= n - m - 2; j++) s->t[q++] = (double)j;
    for (int j = 0; j <= k; j++) s->t[q++] = (double)(n - 1);
    double N[6];
    for (int i = 0; i < n; i++) { /* row i: B_{l−k..l}(x_i) */
        int l = knot_interval(s, (double)i);
        basis(s, l, (double)i, N);
        for (int r = 0; r <= k; r++) s->lu[(size_t)i * w + (l - k + r) - i + k] = N[r];
    }
    /* band LU without pivoting, in place: L unit lower (below the diagonal), U upper */
    for (int p = 0; p < n; p++) {
        double piv = s->lu[(size_t)p * w + k];
        if (!(fabs(piv) > 0)) return UF_ERR(err, UF_ENUMERIC, NULL, "singular spline collocation (%d samples)", n);
        for (int i = p + 1; i <= p + k && i < n; i++) {
            double *ri = s->lu + (size_t)i * w, *rp = s->lu + (size_t)p * w;
            double f = ri[p - i + k] / piv;
            ri[p - i + k] = f;
            for (int j = p + 1; j <= p + k && j < n; j++) ri[j - i + k] -= f * rp[j - p + k];
        }
    }
    return 0;
}

static void axis_spline_free(axis_spline *s) { free(s->t), free(s->lu); }

/* y (n values at stride st) ← A⁻¹ y. */
static void axis_solve(const axis_spline *s, double *y, size_t st) {
    int n = s->n, k = s->k, w = 2 * k + 1;
    for (int i = 1; i < n; i++) {
        const double *ri = s->lu + (size_t)i * w;
        double v = y[(size_t)i * st];
        for (int j = i - k < 0 ? 0 : i - k; j < i; j++) v -= ri[j - i + k] * y[(size_t)j * st];
        y[(size_t)i * st] = v;
    }
    for (int i = n - 1; i >= 0; i--) {
        const double *ri = s->lu + (size_t)i * w;
        double v = y[(size_t)i * st];
        for (int j = i + 1; j <= i + k && j < n; j++) v -= ri[j - i + k] * y[(size_t)j * st];
        y[(size_t)i * st] = v / ri[k];
    }
}

static double value_of(const void *vol, geo_dtype dt, size_t e) {
    switch (dt) {
    case GEO_U8: return (double)((const uint8_t *)vol)[e];
    case GEO_U16: return (double)((const uint16_t *)vol)[e];
    case GEO_F32: return (double)((const float *)vol)[e];
    default: return ((const double *)vol)[e];
    }
}

static int bspline_eval(const void *vol, geo_dtype dt, const size_t dims[3], int k, const double *pts, size_t n,
                        const unsigned char *skip, double *out, uf_error *err) {
    axis_spline ax[3];
    memset(ax, 0, sizeof ax);
    size_t total = dims[0] * dims[1] * dims[2];
    double *C = malloc(sizeof *C * total);
    int rc = C ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the spline of a %zux%zux%zu volume", dims[0],
                            dims[1], dims[2]);
    for (int d = 0; d < 3 && !rc; d++) rc = axis_spline_init(&ax[d], (int)dims[d], k, err);
    if (!rc) {
        for (size_t e = 0; e < total; e++) C[e] = value_of(vol, dt, e);
        const size_t stride[3] = {dims[1] * dims[2], dims[2], 1};
        for (int d = 0; d < 3; d++) { /* every line along axis d */
            const int o1 = d == 0 ? 1 : 0, o2 = d == 2 ? 1 : 2;
            long lines = (long)(dims[o1] * dims[o2]);
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
            for (long li = 0; li < lines; li++) {
                size_t a = (size_t)li / dims[o2], b = (size_t)li % dims[o2];
                axis_solve(&ax[d], C + a * stride[o1] + b * stride[o2], stride[d]);
            }
        }
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
        for (size_t p = 0; p < n; p++) {
            if (skip[p]) continue;
            const double *q = pts + 3 * p;
            int l[3];
            double N[3][6];
            for (int d = 0; d < 3; d++) l[d] = knot_interval(&ax[d], q[d]), basis(&ax[d], l[d], q[d], N[d]);
            double v = 0.0;
            for (int a = 0; a <= k; a++) {
                double va = 0.0;
                for (int b = 0; b <= k; b++) {
                    const double *row = C + ((size_t)(l[0] - k + a) * dims[1] + (size_t)(l[1] - k + b)) * dims[2] +
                                        (size_t)(l[2] - k);
                    double vb = 0.0;
                    for (int c = 0; c <= k; c++) vb += N[2][c] * row[c];
                    va += N[1][b] * vb;
                }
                v += N[0][a] * va;
            }
            out[p] = v;
        }
    }
    for (int d = 0; d < 3; d++) axis_spline_free(&ax[d]);
    free(C);
    return rc;
}

/* ---- pchip -------------------------------------------------------------------------------- */

static double sgn(double x) { return (double)((x > 0) - (x < 0)); }

/* scipy's _edge_case with h0 = h1 = 1. */
static double edge_slope(double m0, double m1) {
    double d = ((2.0 + 1.0) * m0 - 1.0 * m1) / (1.0 + 1.0);
    if (sgn(d) != sgn(m0)) return 0.0;
    if (sgn(m0) != sgn(m1) && fabs(d) > 3.0 * fabs(m0)) return 3.0 * m0;
    return d;
}

/* scipy's interior slope at a node between slopes ma (left) and mb (right), unit spacing. */
static double inner_slope(double ma, double mb) {
    if (sgn(mb) != sgn(ma) || mb == 0 || ma == 0) return 0.0;
    double w1 = 2.0 * 1.0 + 1.0, w2 = 1.0 + 2.0 * 1.0;
    double whmean = (w1 / ma + w2 / mb) / (w1 + w2);
    return 1.0 / whmean;
}

/* The 1-D pchip of the n samples y(0..n−1) at x ∈ [0, n−1], reading only y(lo..hi) through
 * v[j] = y(lo + j): the interval i, the slopes at its two nodes, scipy's PPoly sum. */
static double pchip_1d(const double *v, int lo, int n, double x) {
    int i = (int)floor(x);
    if (i > n - 2) i = n - 2;
    if (i < 0) i = 0;
#define Y(j) v[(j) - lo]
    double d0, d1;
    if (n == 2) {
        d0 = d1 = (Y(1) - Y(0)) / 1.0;
    } else {
        double m_i = (Y(i + 1) - Y(i)) / 1.0;
        if (i == 0) d0 = edge_slope(m_i, (Y(2) - Y(1)) / 1.0);
        else d0 = inner_slope((Y(i) - Y(i - 1)) / 1.0, m_i);
        if (i + 1 == n - 1) d1 = edge_slope(m_i, (Y(i) - Y(i - 1)) / 1.0);
        else d1 = inner_slope(m_i, (Y(i + 2) - Y(i + 1)) / 1.0);
    }
    double slope = (Y(i + 1) - Y(i)) / 1.0, t = (d0 + d1 - 2 * slope) / 1.0;
    double c[4] = {t / 1.0, (slope - d0) / 1.0 - t, d0, Y(i)};
#undef Y
    double s = x - (double)i, res = 0.0, z = 1.0;
    for (int kp = 0; kp < 4; kp++) {
        res = res + c[3 - kp] * z * 1.0;
        if (kp < 3) z *= s;
    }
    return res;
}

/* The sample window of a pchip value at x along an axis of n samples: [*lo, *hi]. */
static void pchip_window(int n, double x, int *lo, int *hi) {
    int i = (int)floor(x);
    if (i > n - 2) i = n - 2;
    if (i < 0) i = 0;
    *lo = i - 1 < 0 ? 0 : i - 1, *hi = i + 2 > n - 1 ? n - 1 : i + 2;
    if (n >= 3 && *hi - *lo < 2) *hi = *lo + 2 > n - 1 ? n - 1 : *lo + 2, *lo = *hi - 2; /* the 3-point ends */
}

static void pchip_eval(const void *vol, geo_dtype dt, const size_t dims[3], const double *pts, size_t n,
                       const unsigned char *skip, double *out) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t p = 0; p < n; p++) {
        if (skip[p]) continue;
        const double *q = pts + 3 * p;
        int lo[3], hi[3];
        for (int d = 0; d < 3; d++) pchip_window((int)dims[d], q[d], &lo[d], &hi[d]);
        double f1[4][4], f0[4], line[4];
        for (int a = lo[0]; a <= hi[0]; a++) {
            for (int b = lo[1]; b <= hi[1]; b++) { /* along axis 2 */
                for (int c = lo[2]; c <= hi[2]; c++)
                    line[c - lo[2]] = value_of(vol, dt, ((size_t)a * dims[1] + (size_t)b) * dims[2] + (size_t)c);
                f1[a - lo[0]][b - lo[1]] = pchip_1d(line, lo[2], (int)dims[2], q[2]);
            }
            f0[a - lo[0]] = pchip_1d(f1[a - lo[0]], lo[1], (int)dims[1], q[1]); /* along axis 1 */
        }
        out[p] = pchip_1d(f0, lo[0], (int)dims[0], q[0]); /* along axis 0 */
    }
}

int geo_topo_spline_interp(const void *vol, geo_dtype dtype, const size_t dims[3], const double *pts, size_t n,
                           int degree, int pchip, const unsigned char *skip, double *out, uf_error *err) {
    int k = pchip ? 3 : degree;
    for (int d = 0; d < 3; d++)
        if (dims[d] <= (size_t)k)
            return UF_ERR(err, UF_EINVAL, NULL,
                          "there are %zu samples along axis %d, but method '%s' needs at least %d per axis", dims[d],
                          d, pchip ? "pchip" : k == 3 ? "cubic" : "quintic", k + 1);
    if (pchip) {
        pchip_eval(vol, dtype, dims, pts, n, skip, out);
        return 0;
    }
    return bspline_eval(vol, dtype, dims, k, pts, n, skip, out, err);
}
