/* stages/core/topography/resample.c: corner-aligned zoom down, centre-aligned mirror resize up
 * (see resample.h).  Both are ndimage's zoom_shift for order 1: per axis the input start
 * index and the two weights of every output index are tabulated once, then every output
 * voxel adds its 8 corners as scipy does. */
#include "stages/core/topography/resample.h"

#include <math.h>
#include <stdlib.h>

size_t geo_topo_zoom_size(size_t P, double z) {
    const double x = (double)P * z, f = floor(x), d = x - f;
    if (d > 0.5) return (size_t)f + 1;
    if (d < 0.5) return (size_t)f;
    return ((size_t)f % 2 == 0) ? (size_t)f : (size_t)f + 1;
}

/* One axis of a zoom: for output index o, the lower input index lo[o], whether the upper
 * neighbour exists (hi_ok[o]; else it reads 0 / the mirror), and the weights w[2o], w[2o+1]. */
typedef struct axis_map {
    size_t n_out;
    size_t *lo, *hi;      /* input indices of the two taps */
    unsigned char *zero;  /* 1: the tap reads the constant 0 (down-sampling past the end) */
    double *w;            /* 2 per output index */
} axis_map;

static void axis_free(axis_map *a) {
    free(a->lo), free(a->hi), free(a->zero), free(a->w);
}

static int axis_alloc(axis_map *a, size_t n) {
    a->n_out = n;
    a->lo = malloc(sizeof *a->lo * n), a->hi = malloc(sizeof *a->hi * n);
    a->zero = calloc(2 * n, 1), a->w = malloc(sizeof *a->w * 2 * n);
    return a->lo && a->hi && a->zero && a->w;
}

static size_t mirror(ptrdiff_t i, size_t n);

/* Corner-aligned, constant mode: c = o·z; a position past the last sample (by rounding of
 * o·z) reads the constant 0, as ndimage's map_coordinate; the upper tap of the last sample
 * reads the mirrored neighbour with weight 0, as ndimage's edge taps. */
static void axis_down(axis_map *a, size_t P, double z) {
    for (size_t o = 0; o < a->n_out; o++) {
        const double c = (double)o * z, f = floor(c), t = c - f;
        const size_t i = (size_t)f;
        a->w[2 * o] = 1.0 - t, a->w[2 * o + 1] = t;
        if (c > (double)(P - 1)) {
            a->lo[o] = a->hi[o] = 0, a->zero[2 * o] = a->zero[2 * o + 1] = 1;
            continue;
        }
        a->lo[o] = i, a->hi[o] = mirror((ptrdiff_t)i + 1, P);
    }
}

static size_t mirror(ptrdiff_t i, size_t n) {
    if (n == 1) return 0;
    const ptrdiff_t m = (ptrdiff_t)n, p = 2 * (m - 1);
    ptrdiff_t k = ((i % p) + p) % p;
    return (size_t)(k < m ? k : p - k);
}

/* Centre-aligned, mirror mode: c = (o + 0.5)·z − 0.5, reflected into [0, Q−1]. */
static void axis_up(axis_map *a, size_t Q, double z) {
    for (size_t o = 0; o < a->n_out; o++) {
        double c = ((double)o + 0.5) * z - 0.5;
        if (Q == 1) c = 0.0;
        else {
            const double len = (double)(Q - 1), sz2 = 2.0 * len;
            if (c < 0) c = -c;
            if (c > len) {
                c = c - sz2 * floor(c / sz2);
                if (c > len) c = sz2 - c;
            }
        }
        const double f = floor(c), t = c - f;
        const ptrdiff_t i = (ptrdiff_t)f;
        a->lo[o] = mirror(i, Q), a->hi[o] = mirror(i + 1, Q);
        a->w[2 * o] = 1.0 - t, a->w[2 * o + 1] = t;
    }
}

/* out[o − lo] = Σ_corners ((v·w0)·w1)·w2 for the outputs o in [lo, lo + n) (corners with axis 2
 * fastest); out is n0×n1×n2. */
static void apply(const axis_map a[3], const size_t in_dims[3], const uint8_t *in8, const double *in, const size_t lo[3],
                  const size_t n[3], double *out) {
    const size_t n1 = in_dims[1], n2 = in_dims[2];
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t j0 = 0; j0 < n[0]; j0++)
        for (size_t j1 = 0; j1 < n[1]; j1++)
            for (size_t j2 = 0; j2 < n[2]; j2++) {
                const size_t o[3] = {lo[0] + j0, lo[1] + j1, lo[2] + j2};
                double t = 0.0;
                for (int h = 0; h < 8; h++) {
                    const int b[3] = {h >> 2 & 1, h >> 1 & 1, h & 1};
                    size_t idx[3];
                    int zero = 0;
                    for (int d = 0; d < 3; d++) {
                        idx[d] = b[d] ? a[d].hi[o[d]] : a[d].lo[o[d]];
                        zero |= a[d].zero[2 * o[d] + b[d]];
                    }
                    const size_t e = (idx[0] * n1 + idx[1]) * n2 + idx[2];
                    double coeff = zero ? 0.0 : in8 ? 255.0 * (double)(in8[e] != 0) : in[e];
                    for (int d = 0; d < 3; d++) coeff *= a[d].w[2 * o[d] + b[d]];
                    t += coeff;
                }
                out[(j0 * n[1] + j1) * n[2] + j2] = t;
            }
}

int geo_topo_downsample_binary(const uint8_t *B, const size_t P[3], double ds, uint8_t **out, size_t q[3],
                               uf_error *err) {
    *out = NULL;
    if (!(ds > 0 && isfinite(ds)))
        return UF_ERR(err, UF_EINVAL, NULL, "the down-sampling factor must be finite and > 0, got '%g'", ds);
    const double z = 1.0 / ds;
    size_t n = 1;
    for (int d = 0; d < 3; d++) {
        q[d] = geo_topo_zoom_size(P[d], z);
        if (q[d] == 0 || P[d] == 0)
            return UF_ERR(err, UF_EINVAL, NULL, "down-sampling %zu voxels by '%g' leaves none", P[d], ds);
        n *= q[d];
    }
    axis_map a[3] = {{0}};
    double *tmp = malloc(sizeof *tmp * n);
    *out = malloc(n);
    int ok = tmp && *out;
    for (int d = 0; d < 3 && ok; d++) {
        ok = axis_alloc(&a[d], q[d]);
        if (ok) axis_down(&a[d], P[d], q[d] > 1 ? (double)(P[d] - 1) / (double)(q[d] - 1) : 1.0);
    }
    if (ok) {
        const size_t zero3[3] = {0, 0, 0};
        apply(a, P, B, NULL, zero3, q, tmp);
        for (size_t e = 0; e < n; e++) (*out)[e] = tmp[e] / 255.0 > 0.5;
    }
    for (int d = 0; d < 3; d++) axis_free(&a[d]);
    free(tmp);
    if (!ok) {
        free(*out), *out = NULL;
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory down-sampling a %zux%zux%zu volume", P[0], P[1], P[2]);
    }
    return 0;
}

int geo_topo_resize_linear_box(const double *u, const size_t Q[3], const size_t P[3], const size_t lo[3],
                               const size_t n[3], double *out, uf_error *err) {
    size_t nq = 1, nb = 1;
    for (int d = 0; d < 3; d++) {
        if (!Q[d] || !P[d] || !n[d]) return UF_ERR(err, UF_EINVAL, NULL, "resize with a zero dimension");
        if (lo[d] + n[d] > P[d]) return UF_ERR(err, UF_EINVAL, NULL, "the resize box leaves the output volume");
        nq *= Q[d], nb *= n[d];
    }
    axis_map a[3] = {{0}};
    int ok = 1;
    for (int d = 0; d < 3 && ok; d++) {
        ok = axis_alloc(&a[d], P[d]);
        /* skimage passes zoom factors P/Q; ndimage recomputes the grid-mode ratio Q/P */
        if (ok) axis_up(&a[d], Q[d], (double)Q[d] / (double)P[d]);
    }
    if (ok) {
        apply(a, Q, NULL, u, lo, n, out);
        double mn = u[0], mx = u[0];
        for (size_t e = 1; e < nq; e++) mn = u[e] < mn ? u[e] : mn, mx = u[e] > mx ? u[e] : mx;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
        for (size_t e = 0; e < nb; e++) out[e] = out[e] < mn ? mn : out[e] > mx ? mx : out[e];
    }
    for (int d = 0; d < 3; d++) axis_free(&a[d]);
    if (!ok) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a resize");
    return 0;
}

int geo_topo_resize_linear(const double *u, const size_t Q[3], const size_t P[3], double *out, uf_error *err) {
    const size_t lo[3] = {0, 0, 0};
    return geo_topo_resize_linear_box(u, Q, P, lo, P, out, err);
}
