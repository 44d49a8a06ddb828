/* stages/core/volume/gaussian.c: separable Gaussian filter with scipy.ndimage boundary modes.
 *
 * Every pass is one kernel, conv_rows (or conv_rows2, two outputs sharing their loads):
 * given the 2r+1 input rows a tap reads it writes one output row, vectorised along the row
 * (the contiguous axis).  The rows a tap reads are copied into a small per-thread ring as
 * the output position advances, so the taps come from L1 without cache-set conflicts (rows
 * a power-of-two stride apart, as in a 256² slab, share L1 sets), and the mode's index map
 * is applied once per row entering the ring, not per tap:
 *   axis 0: unit = (i1, a chunk of CL along i2), walking i0, with the next input rows
 *           prefetched and the next output rows prefetched for writing;
 *   axis 1: inside slab i0, walking i1 band by band, chunk by chunk, into a band buffer;
 *           the slab is updated in place, so boundary rows are read from saved edge rows;
 *   axis 2: 8 band rows at a time are interleaved (8×8 register transposes) into lines of
 *           8-lane vectors with the boundary values on both sides, so that the taps are
 *           aligned vector loads, filtered by conv_lanes and transposed back into the slab
 *           (a leftover row goes through one extended line, whose taps are unaligned).
 * Axes 1 and 2 run slab after slab, so each slab is read and written once from memory.
 * Each element sees the same operations in the same order as in scipy's three full passes
 * (w0·x + Σ_{j=r…1} (x₋ⱼ + x₊ⱼ)·wⱼ), so the result does not depend on the path, the SIMD
 * width or the thread count.
 */
#include "stages/core/volume/gaussian.h"
#include "stages/core/base/big_alloc.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* KB: outputs kept in registers per block; CL: chunk of the contiguous axis walked by axes
 * 0 and 1 (a chunk's ring is ~28 KB for r = 12); BAND: axis-1 rows per band (even);
 * PD, PW: prefetch distances (rows) of axis 0's reads and writes; PB: of axis 1's reads.
 * Measured on 200³ and 256³, σ = 3 (bench/volume_bench.c). */
enum { KB = 32, CL = 128, BAND = 8, PD = 4, PW = 8, PB = 8 };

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
#define bcast(x) ((v8d){(x), (x), (x), (x), (x), (x), (x), (x)})
#ifndef UF_NO_TARGET_CLONES /* define to build the baseline only (tests of the fallback) */
#define CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define CLONES
#endif

/* out[k] = w[0]·rows[r][k] + Σ_{j=r…1} (rows[r−j][k] + rows[r+j][k])·w[j],  k0 ≤ k < len.
 * w is the half kernel (w[j] = weight at ±j).  KB outputs are accumulated in registers
 * over all taps, then stored; the tail runs the same sum 8 and then 1 element at a time. */
CLONES static void conv_rows(const double *const *rows, const double *w, int r, size_t k0, size_t len,
                             double *out) {
    const v8d w0 = bcast(w[0]);
    for (; k0 + KB <= len; k0 += KB) {
        const double *c = rows[r] + k0;
        v8d a0 = ld(c) * w0, a1 = ld(c + 8) * w0, a2 = ld(c + 16) * w0, a3 = ld(c + 24) * w0;
        for (int j = r; j >= 1; j--) {
            const double *a = rows[r - j] + k0, *b = rows[r + j] + k0;
            const v8d wj = bcast(w[j]);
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
    for (; k0 + 8 <= len; k0 += 8) {
        v8d a0 = ld(rows[r] + k0) * w0;
        for (int j = r; j >= 1; j--) a0 += (ld(rows[r - j] + k0) + ld(rows[r + j] + k0)) * bcast(w[j]);
        st(out + k0, a0);
    }
    for (; k0 < len; k0++) {
        double acc = rows[r][k0] * w[0];
        for (int j = r; j >= 1; j--) acc += (rows[r - j][k0] + rows[r + j][k0]) * w[j];
        out[k0] = acc;
    }
}

/* Two outputs at once, each with exactly conv_rows' operations in conv_rows' order: out0 at
 * offset k of rows[0..2r] (centre rows[r]) and out1 at offset k of rows[1..2r+1], for the
 * four columns k = k0 + S·v, v < 4.  The taps are shared: at step j out0 adds rows r∓j, and
 * out1 its step j+1, rows r+1−(j+1) = r−j (the same load) and r+2+j (loaded two steps
 * earlier), so 2r+3 loads serve both outputs instead of 4r+2.  Needs r ≥ 1. */
static inline __attribute__((always_inline)) void pair_block(const double *const *rows, const double *w, int r,
                                                             size_t k0, size_t S, double *out0, double *out1) {
    const v8d w0 = bcast(w[0]), wr = bcast(w[r]), w1 = bcast(w[1]);
    v8d acc0[4], acc1[4], bp[4], bpp[4]; /* bp, bpp: rows r+j+1 and r+j+2 */
    for (int v = 0; v < 4; v++) {
        const size_t k = k0 + S * (size_t)v;
        acc0[v] = ld(rows[r] + k) * w0;
        acc1[v] = ld(rows[r + 1] + k) * w0;
        bpp[v] = ld(rows[2 * r + 1] + k);
        bp[v] = ld(rows[2 * r] + k);
        acc0[v] += (ld(rows[0] + k) + bp[v]) * wr;
    }
    for (int j = r - 1; j >= 1; j--) {
        const v8d wj = bcast(w[j]), wj1 = bcast(w[j + 1]);
        for (int v = 0; v < 4; v++) {
            const size_t k = k0 + S * (size_t)v;
            const v8d a = ld(rows[r - j] + k), b = ld(rows[r + j] + k);
            acc0[v] += (a + b) * wj;
            acc1[v] += (a + bpp[v]) * wj1;
            bpp[v] = bp[v];
            bp[v] = b;
        }
    }
    for (int v = 0; v < 4; v++) {
        const size_t k = k0 + S * (size_t)v;
        acc1[v] += (ld(rows[r] + k) + bpp[v]) * w1;
        st(out0 + k, acc0[v]);
        st(out1 + k, acc1[v]);
    }
}

/* conv_rows for two output rows: out0 from rows[0..2r], out1 from rows[1..2r+1]. */
CLONES static void conv_rows2(const double *const *rows, const double *w, int r, size_t len, double *out0,
                              double *out1) {
    size_t k0 = 0;
    for (; k0 + KB <= len && r >= 1; k0 += KB) pair_block(rows, w, r, k0, 8, out0, out1);
    conv_rows(rows, w, r, k0, len, out0);
    conv_rows(rows + 1, w, r, k0, len, out1);
}

/* conv_rows along the positions of 8 interleaved lines: T[8q + l] is position q of line l
 * (q < n + 2r, the r boundary values of each side included), U[8k + l] its output k < n.
 * rows[t] = T + 8t (2r+2 of them), so this is conv_rows over 8n values with aligned taps,
 * positions paired as (k, k+1). */
CLONES static void conv_lanes(const double **rows, const double *T, const double *w, int r, size_t n, double *U) {
    for (int t = 0; t <= 2 * r + 1; t++) rows[t] = T + 8 * (size_t)t;
    size_t k0 = 0;
    for (; k0 + 64 <= 8 * n && r >= 1; k0 += 64) pair_block(rows, w, r, k0, 16, U, U + 8);
    conv_rows(rows, w, r, k0, 8 * n, U);
}

/* o[8i + l] = a[l·sa + i] for i, l < 8 (an 8×8 block transposed, in registers), and the
 * inverse when called with strides swapped. */
#if defined(__clang__)
#define SHUF(a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#else
typedef long long v8l __attribute__((vector_size(64)));
#define SHUF(a, b, ...) __builtin_shuffle(a, b, (v8l){__VA_ARGS__})
#endif
static inline __attribute__((always_inline)) void transpose8(const double *a, size_t sa, double *o, size_t so) {
    v8d x[8], y[8];
    for (int i = 0; i < 8; i++) x[i] = ld(a + (size_t)i * sa);
    for (int i = 0; i < 8; i += 2) {
        y[i] = SHUF(x[i], x[i + 1], 0, 8, 2, 10, 4, 12, 6, 14);
        y[i + 1] = SHUF(x[i], x[i + 1], 1, 9, 3, 11, 5, 13, 7, 15);
    }
    for (int i = 0; i < 8; i += 4)
        for (int h = 0; h < 2; h++) {
            x[i + h] = SHUF(y[i + h], y[i + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
            x[i + h + 2] = SHUF(y[i + h], y[i + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        }
    for (int i = 0; i < 4; i++) {
        st(o + (size_t)i * so, SHUF(x[i], x[i + 4], 0, 1, 2, 3, 8, 9, 10, 11));
        st(o + (size_t)(i + 4) * so, SHUF(x[i], x[i + 4], 4, 5, 6, 7, 12, 13, 14, 15));
    }
}

/* T[8i + l] = lines[l·sa + i] for i < n, l < 8 (8 lines interleaved), and back. */
CLONES static void interleave8(const double *lines, size_t sa, double *T, size_t n) {
    size_t i = 0;
    for (; i + 8 <= n; i += 8) transpose8(lines + i, sa, T + 8 * i, 8);
    for (; i < n; i++)
        for (size_t l = 0; l < 8; l++) T[8 * i + l] = lines[l * sa + i];
}
CLONES static void deinterleave8(const double *T, double *lines, size_t sa, size_t n) {
    size_t i = 0;
    for (; i + 8 <= n; i += 8) transpose8(T + 8 * i, 8, lines + i, sa);
    for (; i < n; i++)
        for (size_t l = 0; l < 8; l++) lines[l * sa + i] = T[8 * i + l];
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

/* Per-thread buffers. */
typedef struct work {
    const double **rows; /* 2·rmax + 2 tap pointers */
    double *ring;        /* 2·r + 2 rows, ring_stride apart: the taps of one or two outputs */
    size_t ring_stride;
    double *edges;       /* axis 1: copies of the slab's first and last r + 1 rows */
    double *band;        /* axis 1: BAND output rows, before axis 2 */
    double *ext;         /* axis 2: a line with r2 boundary values on each side */
    double *lanes;       /* axis 2: 8 interleaved lines with their boundary values */
    double *lanes_out;   /* axis 2: their outputs, interleaved */
} work;

/* A row stride (doubles) ≥ len with an odd number of 64-byte lines, so that the ring's rows
 * fall in different L1 sets. */
static size_t padded_stride(size_t len) {
    size_t lines = (len + 7) / 8;
    return 8 * (lines + (lines % 2 ? 2 : 1));
}

/* The ring slot of extended position q ≥ −r, and the tap pointers of the output(s) from
 * position i: rows[t] = slot of i − r + t, t = 0…2r + extra. */
static double *ring_slot(const work *wk, ptrdiff_t q, int r) {
    return wk->ring + (size_t)((q + r) % (2 * (ptrdiff_t)r + 2)) * wk->ring_stride;
}
static void ring_taps(work *wk, ptrdiff_t i, int r, int extra, size_t c) {
    for (int t = 0; t <= 2 * r + extra; t++) wk->rows[t] = ring_slot(wk, i - r + t, r) + c;
}

/* Axis 0 from src into dst (distinct buffers).  Unit = (i1, chunk of CL along i2): extended
 * positions q = −r…n0+r−1 of the unit's column enter the ring one by one (through the mode's
 * index map, with the next rows prefetched and the next output rows prefetched for writing),
 * and outputs come out two at a time, so the taps are read from a small L1 block. */
static void pass_axis0(const plan *p, const double *src, double *dst, work *wk) {
    const size_t n0 = p->dims[0], n1 = p->dims[1], n2 = p->dims[2], nc = (n2 + CL - 1) / CL, slab = n1 * n2;
    const int r = p->ax[0].r;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (size_t u = 0; u < n1 * nc; u++) {
        if (!wk->ring) continue; /* a thread without buffers (the call fails) */
        const size_t i1 = u / nc, c = (u % nc) * CL, len = n2 - c < CL ? n2 - c : CL;
        const double *col = src + i1 * n2 + c;
        double *dcol = dst + i1 * n2 + c;
        ptrdiff_t next = -r;
        for (size_t i0 = 0; i0 < n0; i0 += 2) {
            const int two = i0 + 1 < n0;
            for (; next <= (ptrdiff_t)i0 + r + two; next++) {
                const ptrdiff_t m = next >= 0 && next < (ptrdiff_t)n0 ? next : geo_boundary_index(p->mode, next, n0);
                memcpy(ring_slot(wk, next, r), m < 0 ? p->crow : col + (size_t)m * slab, len * sizeof(double));
                const ptrdiff_t pf = next + PD, pw = next - r + PW;
                if (pf >= 0 && pf < (ptrdiff_t)n0)
                    for (size_t b = 0; b < len; b += 8) __builtin_prefetch(col + (size_t)pf * slab + b);
                if (pw >= 0 && pw < (ptrdiff_t)n0)
                    for (size_t b = 0; b < len; b += 8) __builtin_prefetch(dcol + (size_t)pw * slab + b, 1);
            }
            ring_taps(wk, (ptrdiff_t)i0, r, two, 0);
            if (two) conv_rows2(wk->rows, p->ax[0].w, r, len, dcol + i0 * slab, dcol + (i0 + 1) * slab);
            else conv_rows(wk->rows, p->ax[0].w, r, 0, len, dcol + i0 * slab);
        }
    }
}

/* Fills the r boundary values on each side of line[0..n): line[−r..−1], line[n..n+r−1]. */
static void extend_line(const plan *p, double *line, size_t n, int r) {
    const double cval = p->crow[0];
    for (ptrdiff_t t = 1; t <= r; t++) {
        ptrdiff_t lo = geo_boundary_index(p->mode, -t, n), hi = geo_boundary_index(p->mode, (ptrdiff_t)n - 1 + t, n);
        line[-t] = lo < 0 ? cval : line[lo];
        line[(ptrdiff_t)n - 1 + t] = hi < 0 ? cval : line[hi];
    }
}

/* Axis 2 of one line src (n2 values) into dst, through ext. */
static void axis2_line(const plan *p, const double *src, double *dst, work *wk) {
    const int r = p->ax[2].r;
    memcpy(wk->ext + r, src, p->dims[2] * sizeof(double));
    extend_line(p, wk->ext + r, p->dims[2], r);
    for (int t = 0; t <= 2 * r; t++) wk->rows[t] = wk->ext + t;
    conv_rows(wk->rows, p->ax[2].w, r, 0, p->dims[2], dst);
}

/* Axis 2 of 8 lines src (stride n2) into dst (may alias), interleaved through lanes. */
static void axis2_lines8(const plan *p, const double *src, double *dst, work *wk) {
    const size_t n2 = p->dims[2];
    const int r = p->ax[2].r;
    double *T = wk->lanes, *line0 = T + 8 * (size_t)r;
    interleave8(src, n2, line0, n2);
    for (ptrdiff_t t = 1; t <= r; t++) { /* boundary positions, all 8 lines at once */
        ptrdiff_t lo = geo_boundary_index(p->mode, -t, n2), hi = geo_boundary_index(p->mode, (ptrdiff_t)n2 - 1 + t, n2);
        for (int l = 0; l < 8; l++) {
            line0[8 * -t + l] = lo < 0 ? p->crow[0] : line0[8 * lo + l];
            line0[8 * ((ptrdiff_t)n2 - 1 + t) + l] = hi < 0 ? p->crow[0] : line0[8 * hi + l];
        }
    }
    conv_lanes(wk->rows, T, p->ax[2].w, r, n2, wk->lanes_out);
    deinterleave8(wk->lanes_out, dst, n2, n2);
}

/* Axes 1 and 2 on one slab, in place.  Axis 1 runs as axis 0 does, over the rows of the
 * slab (extended positions from the slab while not yet overwritten, boundary positions from
 * the saved edge rows), band of BAND output rows by band and, inside a band, chunk of CL
 * columns by chunk, so that a chunk's taps stay in L1; each band row then gets axis 2 back
 * into the slab. */
static void slab_pass(const plan *p, double *slab, work *wk) {
    const size_t n1 = p->dims[1], n2 = p->dims[2];
    if (!p->ax[1].active) {
        size_t i1 = 0;
        for (; i1 + 8 <= n1; i1 += 8) axis2_lines8(p, slab + i1 * n2, slab + i1 * n2, wk);
        for (; i1 < n1; i1++) axis2_line(p, slab + i1 * n2, slab + i1 * n2, wk);
        return;
    }
    const int r = p->ax[1].r;
    /* edge rows: [0, e_lo) and [e_hi, n1), every row a boundary position can map to */
    const size_t e_lo = n1 < (size_t)r + 1 ? n1 : (size_t)r + 1;
    const size_t e_hi = n1 > e_lo + (size_t)r + 1 ? n1 - (size_t)r - 1 : e_lo;
    memcpy(wk->edges, slab, e_lo * n2 * sizeof(double));
    memcpy(wk->edges + e_lo * n2, slab + e_hi * n2, (n1 - e_hi) * n2 * sizeof(double));
    ptrdiff_t next = -r;
    for (size_t b0 = 0; b0 < n1; b0 += BAND) {
        const size_t b1 = b0 + BAND < n1 ? b0 + BAND : n1;
        const ptrdiff_t start = next;
        for (size_t c = 0; c < n2; c += CL) {
            const size_t len = n2 - c < CL ? n2 - c : CL;
            next = start;
            for (size_t i1 = b0; i1 < b1; i1 += 2) {
                const int two = i1 + 1 < b1;
                for (; next <= (ptrdiff_t)i1 + r + two; next++) {
                    const double *s;
                    if (next >= 0 && next < (ptrdiff_t)n1) {
                        s = slab + (size_t)next * n2;
                    } else {
                        const ptrdiff_t m = geo_boundary_index(p->mode, next, n1);
                        s = m < 0 ? p->crow
                            : (size_t)m < e_lo ? wk->edges + (size_t)m * n2
                                               : wk->edges + (e_lo + (size_t)m - e_hi) * n2;
                    }
                    memcpy(ring_slot(wk, next, r) + c, s + c, len * sizeof(double));
                    if (c == 0 && next + PB >= 0 && next + PB < (ptrdiff_t)n1)
                        for (size_t b = 0; b < n2; b += 8) __builtin_prefetch(slab + (size_t)(next + PB) * n2 + b);
                }
                ring_taps(wk, (ptrdiff_t)i1, r, two, c);
                double *o = wk->band + (i1 - b0) * n2 + c;
                if (two) conv_rows2(wk->rows, p->ax[1].w, r, len, o, o + n2);
                else conv_rows(wk->rows, p->ax[1].w, r, 0, len, o);
            }
        }
        size_t i1 = b0;
        if (p->ax[2].active)
            for (; i1 + 8 <= b1; i1 += 8) axis2_lines8(p, wk->band + (i1 - b0) * n2, slab + i1 * n2, wk);
        for (; i1 < b1; i1++) {
            const double *o = wk->band + (i1 - b0) * n2;
            if (p->ax[2].active) axis2_line(p, o, slab + i1 * n2, wk);
            else memcpy(slab + i1 * n2, o, n2 * sizeof(double));
        }
    }
}

/* Axis 0 from src into out (when active; else out already holds the input), then axes 1
 * and 2 slab by slab in out.  Returns -1 if a thread could not get its buffers. */
static int run(const plan *p, const double *src, double *out) {
    const size_t n0 = p->dims[0], n1 = p->dims[1], n2 = p->dims[2];
    const size_t r0 = (size_t)p->ax[0].r, r1 = (size_t)p->ax[1].r, r2 = (size_t)p->ax[2].r;
    const size_t rmax = r0 > r1 ? (r0 > r2 ? r0 : r2) : (r1 > r2 ? r1 : r2);
    const size_t ls = padded_stride(p->ax[1].active ? n2 : (n2 < CL ? n2 : CL));
    const size_t ring_rows = 2 * (r0 > r1 ? r0 : r1) + 2;
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel
#endif
    {
        work wk = {.ring_stride = ls};
        wk.rows = malloc((2 * rmax + 2) * sizeof *wk.rows);
        wk.ring = aligned_alloc(64, ring_rows * ls * sizeof(double)); /* ls·8 is a multiple of 64 */
        wk.edges = p->ax[1].active ? malloc((2 * r1 + 2) * n2 * sizeof(double)) : NULL;
        wk.band = p->ax[1].active ? malloc(BAND * n2 * sizeof(double)) : NULL;
        wk.ext = malloc((n2 + 2 * r2) * sizeof(double));
        wk.lanes = aligned_alloc(64, 8 * (n2 + 2 * r2 + 1) * sizeof(double));
        wk.lanes_out = aligned_alloc(64, 8 * n2 * sizeof(double));
        const int ok = wk.rows && wk.ring && wk.ext && wk.lanes && wk.lanes_out && ((wk.edges && wk.band) || !p->ax[1].active);
        if (!ok) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
            free(wk.ring);
            wk.ring = NULL;
        }
        if (p->ax[0].active) pass_axis0(p, src, out, &wk); /* ends with a barrier */
        const size_t slabs = p->ax[1].active || p->ax[2].active ? n0 : 0;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (size_t i0 = 0; i0 < slabs; i0++)
            if (ok) slab_pass(p, out + i0 * n1 * n2, &wk);
        free(wk.rows);
        free(wk.ring);
        free(wk.edges);
        free(wk.band);
        free(wk.ext);
        free(wk.lanes);
        free(wk.lanes_out);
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
        copy = geo_big_malloc(n * sizeof(double));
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
