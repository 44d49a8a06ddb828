/* stages/core/gaussian.c: separable Gaussian filter with scipy.ndimage boundary modes.
 *
 * Every pass is one kernel, conv_rows: given the 2r+1 input rows a tap reads (already
 * resolved through the boundary mode) it writes one output row, vectorised along the row.
 *   axis 0: for each output row (i0, i1) the taps are the rows (map(i0 + j), i1); threads
 *           take i1 and walk i0, so the 2r+1 rows in use stay in cache (a slab-fused
 *           variant that reads 2r+1 input slabs per output slab measured 3x slower);
 *   axis 1: inside slab i0, taps are the rows (i0, map(i1 + j)) of the slab, into a
 *           per-thread slab buffer;
 *   axis 2: each row is copied into an extended line (boundary values on both sides) and
 *           the taps are that line shifted by j, back into the slab.
 * Axes 1 and 2 run slab after slab, so each slab is read and written once from memory.
 * Each element sees the same operations in the same order as in scipy's three full passes.
 */
#include "stages/core/gaussian.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { KB = 32 }; /* outputs kept in registers per block of conv_rows */

static int count_voxels(const size_t dims[3], size_t *n, uf_error *err) {
    size_t c = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] == 0) return UF_ERR(err, UF_EINVAL, NULL, "volume dimension %d is zero", d);
        if (dims[d] > (size_t)PTRDIFF_MAX / 4 || c > SIZE_MAX / dims[d] / sizeof(double))
            return UF_ERR(err, UF_ENOMEM, NULL, "volume %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        c *= dims[d];
    }
    *n = c;
    return 0;
}

ptrdiff_t geo_boundary_index(geo_boundary mode, ptrdiff_t i, size_t n) {
    const ptrdiff_t m = (ptrdiff_t)n;
    if (i >= 0 && i < m) return i;
    switch (mode) {
    case GEO_BOUNDARY_NEAREST: return i < 0 ? 0 : m - 1;
    case GEO_BOUNDARY_CONSTANT: return -1;
    case GEO_BOUNDARY_WRAP: return ((i % m) + m) % m;
    case GEO_BOUNDARY_MIRROR: { /* period 2(n−1), edge samples not repeated */
        if (m == 1) return 0;
        ptrdiff_t p = 2 * (m - 1), k = ((i % p) + p) % p;
        return k < m ? k : p - k;
    }
    case GEO_BOUNDARY_REFLECT:
    default: { /* period 2n, edge samples repeated */
        ptrdiff_t p = 2 * m, k = ((i % p) + p) % p;
        return k < m ? k : p - 1 - k;
    }
    }
}

int geo_gaussian_radius(double sigma, double truncate) {
    if (!(sigma >= 0.0) || !(truncate >= 0.0) || !isfinite(sigma) || !isfinite(truncate)) return -1;
    double r = truncate * sigma + 0.5;
    return r > (double)(1 << 20) ? -1 : (int)r;
}

/* numpy's pairwise summation (what phi.sum() does): blocks of 8 accumulators up to 128
 * elements, halving above. */
static double pairwise_sum(const double *a, size_t n) {
    if (n < 8) {
        double s = 0.0;
        for (size_t i = 0; i < n; i++) s += a[i];
        return s;
    }
    if (n <= 128) {
        double r[8];
        size_t i;
        for (i = 0; i < 8; i++) r[i] = a[i];
        for (i = 8; i < n - n % 8; i += 8)
            for (size_t j = 0; j < 8; j++) r[j] += a[i + j];
        double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) s += a[i];
        return s;
    }
    size_t h = n / 2;
    h -= h % 8;
    return pairwise_sum(a, h) + pairwise_sum(a + h, n - h);
}

/* w[r + j] = exp(−0.5/σ² · j²) / Σ, j = −r…r; the factor is formed first, as numpy does. */
void geo_gaussian_kernel(double sigma, int radius, double *w) {
    const double c = -0.5 / (sigma * sigma);
    const size_t n = 2 * (size_t)radius + 1;
    for (int j = -radius; j <= radius; j++) w[j + radius] = exp(c * (double)((long long)j * j));
    const double s = pairwise_sum(w, n);
    for (size_t k = 0; k < n; k++) w[k] = w[k] / s;
}

/* GNU vector extensions (gcc, clang): 8 doubles, unaligned loads and stores; one zmm
 * register in the AVX-512 clone, two ymm in the AVX2 one, four xmm in the baseline.  With
 * -ffp-contract=off every lane does exactly the scalar operations, so all clones give the
 * same bits. */
typedef double v8d __attribute__((vector_size(64)));
typedef double v8du __attribute__((vector_size(64), aligned(8), may_alias));
#define ld(p) (*(const v8du *)(p))
#define st(p, v) (*(v8du *)(p) = (v))

/* out[k] = w[0]·rows[r][k] + Σ_{j=r…1} (rows[r−j][k] + rows[r+j][k])·w[j],  k < len.
 * w is the half kernel (w[j] = weight at ±j).  KB outputs are accumulated in registers
 * over all taps, then stored; the tail runs the same sum per element. */
#ifndef UF_NO_TARGET_CLONES /* define to build the baseline only (tests of the fallback) */
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
static void conv_rows(const double *const *rows, const double *w, int r, size_t len, double *out) {
    size_t k0 = 0;
    const v8d w0 = {w[0], w[0], w[0], w[0], w[0], w[0], w[0], w[0]};
    for (; k0 + KB <= len; k0 += KB) {
        const double *c = rows[r] + k0;
        v8d a0 = ld(c) * w0, a1 = ld(c + 8) * w0, a2 = ld(c + 16) * w0, a3 = ld(c + 24) * w0;
        for (int j = r; j >= 1; j--) {
            const double *a = rows[r - j] + k0, *b = rows[r + j] + k0;
            const v8d wj = {w[j], w[j], w[j], w[j], w[j], w[j], w[j], w[j]};
            a0 += (ld(a) + ld(b)) * wj;
            a1 += (ld(a + 8) + ld(b + 8)) * wj;
            a2 += (ld(a + 16) + ld(b + 16)) * wj;
            a3 += (ld(a + 24) + ld(b + 24)) * wj;
        }
        st(out + k0, a0);
        st(out + k0 + 8, a1);
        st(out + k0 + 16, a2);
        st(out + k0 + 24, a3);
    }
    for (; k0 < len; k0++) {
        double acc = rows[r][k0] * w[0];
        for (int j = r; j >= 1; j--) acc += (rows[r - j][k0] + rows[r + j][k0]) * w[j];
        out[k0] = acc;
    }
}

/* One axis' filter: half kernel and radius; active = sigma > 1e-15. */
typedef struct axis_filter {
    int active, r;
    double *w; /* w[0..r] */
} axis_filter;

typedef struct plan {
    size_t dims[3];
    axis_filter ax[3];
    geo_boundary mode;
    const double *crow; /* a row of n_max copies of cval (constant mode) */
} plan;

/* Axis 0 from src into dst (distinct buffers); a work-shared loop, called by every thread
 * (a thread without buffers, ok = 0, still joins it). */
static void pass_axis0(const plan *p, const double *src, double *dst, const double **rows, int ok) {
    const size_t n0 = p->dims[0], n1 = p->dims[1], n2 = p->dims[2];
    const int r = p->ax[0].r;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (size_t i1 = 0; i1 < n1; i1++)
        for (size_t i0 = 0; i0 < n0 && ok; i0++) {
            const int inside = i0 >= (size_t)r && i0 + (size_t)r < n0; /* no boundary rows */
            for (int t = 0; t <= 2 * r; t++) {
                ptrdiff_t q = inside ? (ptrdiff_t)i0 - r + t : geo_boundary_index(p->mode, (ptrdiff_t)i0 - r + t, n0);
                rows[t] = q < 0 ? p->crow : src + ((size_t)q * n1 + i1) * n2;
            }
            conv_rows(rows, p->ax[0].w, r, n2, dst + (i0 * n1 + i1) * n2);
        }
}

/* Axes 1 and 2 on one slab, in place; tmp holds n1·n2 doubles, ext n2 + 2r2. */
static void slab_pass(const plan *p, double *slab, double *tmp, double *ext, const double **rows) {
    const size_t n1 = p->dims[1], n2 = p->dims[2];
    const double *cur = slab;
    if (p->ax[1].active) {
        const int r = p->ax[1].r;
        for (size_t i1 = 0; i1 < n1; i1++) {
            const int inside = i1 >= (size_t)r && i1 + (size_t)r < n1;
            for (int t = 0; t <= 2 * r; t++) {
                ptrdiff_t q = inside ? (ptrdiff_t)i1 - r + t : geo_boundary_index(p->mode, (ptrdiff_t)i1 - r + t, n1);
                rows[t] = q < 0 ? p->crow : slab + (size_t)q * n2;
            }
            conv_rows(rows, p->ax[1].w, r, n2, tmp + i1 * n2);
        }
        cur = tmp;
    }
    if (p->ax[2].active) {
        const int r = p->ax[2].r;
        const double cval = p->crow[0];
        for (size_t i1 = 0; i1 < n1; i1++) {
            const double *line = cur + i1 * n2;
            memcpy(ext + r, line, n2 * sizeof(double));
            for (ptrdiff_t t = 0; t < r; t++) { /* the r boundary values on each side */
                ptrdiff_t q = geo_boundary_index(p->mode, t - r, n2), u = (ptrdiff_t)n2 + r + t;
                ptrdiff_t qu = geo_boundary_index(p->mode, (ptrdiff_t)n2 + t, n2);
                ext[t] = q < 0 ? cval : line[q];
                ext[u] = qu < 0 ? cval : line[qu];
            }
            for (int t = 0; t <= 2 * r; t++) rows[t] = ext + t;
            conv_rows(rows, p->ax[2].w, r, n2, slab + i1 * n2);
        }
    } else if (cur != slab) {
        memcpy(slab, cur, n1 * n2 * sizeof(double));
    }
}

/* Axis 0 from src into out (when active; else out already holds the input), then axes 1
 * and 2 slab by slab in out.  Returns -1 if a thread could not get its buffers. */
static int run(const plan *p, const double *src, double *out) {
    const size_t n0 = p->dims[0], n1 = p->dims[1], n2 = p->dims[2];
    int rmax = 0;
    for (int d = 0; d < 3; d++) rmax = p->ax[d].r > rmax ? p->ax[d].r : rmax;
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel
#endif
    {
        const double **rows = malloc((2 * (size_t)rmax + 1) * sizeof *rows);
        double *tmp = p->ax[1].active ? malloc(n1 * n2 * sizeof(double)) : NULL;
        double *ext = malloc((n2 + 2 * (size_t)p->ax[2].r) * sizeof(double));
        int ok = rows && ext && (tmp || !p->ax[1].active);
        if (!ok) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
        if (p->ax[0].active) pass_axis0(p, src, out, rows, ok); /* ends with a barrier */
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (size_t i0 = 0; i0 < n0; i0++)
            if (ok && (p->ax[1].active || p->ax[2].active)) slab_pass(p, out + i0 * n1 * n2, tmp, ext, rows);
        free(rows);
        free(tmp);
        free(ext);
    }
    return failed ? -1 : 0;
}

int geo_gaussian_filter(const double *in, const size_t dims[3], const double sigma[3], geo_boundary mode,
                        double cval, double truncate, double *out, uf_error *err) {
    /* check inputs */
    size_t n = 0;
    int rc = count_voxels(dims, &n, err);
    if (rc) return rc;
    if ((unsigned)mode > GEO_BOUNDARY_WRAP) return UF_ERR(err, UF_EINVAL, NULL, "unknown boundary mode '%d'", (int)mode);
    plan p = {.dims = {dims[0], dims[1], dims[2]}, .mode = mode};
    for (int d = 0; d < 3; d++) {
        int r = geo_gaussian_radius(sigma[d], truncate);
        if (r < 0)
            return UF_ERR(err, UF_EINVAL, NULL, "sigma[%d] '%g' with truncate '%g' does not give a kernel radius", d,
                          sigma[d], truncate);
        p.ax[d].active = sigma[d] > 1e-15;
        p.ax[d].r = p.ax[d].active ? r : 0;
    }

    /* allocate: kernels, the cval row, a copy of in when filtering in place along axis 0 */
    const size_t nmax = dims[2] > dims[1] ? dims[2] : dims[1];
    double *kern[3] = {0}, *crow = malloc(nmax * sizeof(double)), *copy = NULL;
    int ok = crow != NULL;
    for (int d = 0; d < 3 && ok; d++) {
        kern[d] = malloc((2 * (size_t)p.ax[d].r + 1) * sizeof(double));
        ok = kern[d] != NULL;
    }
    if (ok && p.ax[0].active && in == out) {
        copy = malloc(n * sizeof(double));
        ok = copy != NULL;
    }
    if (!ok) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the gaussian filter of a %zux%zux%zu volume", dims[0],
                    dims[1], dims[2]);
        goto done;
    }

    /* compute */
    for (size_t i = 0; i < nmax; i++) crow[i] = cval;
    p.crow = crow;
    for (int d = 0; d < 3; d++) {
        if (!p.ax[d].active) continue;
        geo_gaussian_kernel(sigma[d], p.ax[d].r, kern[d]);
        p.ax[d].w = kern[d] + p.ax[d].r; /* half kernel, centre first */
    }
    const double *src = in;
    if (copy) {
        memcpy(copy, in, n * sizeof(double));
        src = copy;
    } else if (!p.ax[0].active && in != out) {
        memcpy(out, in, n * sizeof(double));
    }
    if (run(&p, src, out))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the gaussian filter line buffers");

done:
    for (int d = 0; d < 3; d++) free(kern[d]);
    free(crow);
    free(copy);
    return rc;
}
