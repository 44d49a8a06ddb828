/* stages/core/volume/edt.c: exact Euclidean distance transform (Felzenszwalb–Huttenlocher).
 *
 * Three separable passes, in scipy's accumulation order (axis 0 term first):
 *   1. axis 0, on whole rows: the 1-D distance to the nearest zero along i0 by a forward and
 *      a backward sweep (integer counts, vectorised over i2), stored as (s0·d0)²;
 *   2. axis 1, per slab i0: lower envelope of parabolas on blocks of 8 neighbouring lines
 *      gathered from the slab (one cache line per row);
 *   3. axis 2, per row: lower envelope on the contiguous line; then the square root.
 * Passes 2 and 3 run slab by slab so a slab stays in cache, and skip lines that are zero
 * throughout (already their own result).  Slabs and row groups are split over OpenMP
 * threads, each output element written by one thread only.
 */
#include "stages/core/volume/edt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/volume/volume.h"

enum { BLOCK = 8 }; /* lines gathered together in pass 2: 8 doubles = one cache line */

/* Lower envelope of parabolas, one line:
 *     D[p] = min over q with finite f[q] of  f[q] + (s·(p − q))²,   p, q = 0 … n−1
 * v[0..k] are the parabolas of the envelope; v[j] is lowest from z[j] to z[j+1] (z[0] = −inf,
 * z[k+1] = +inf).  Parabola q meets parabola w at
 *     x = N / M,   N = (f[q] + s²q²) − (f[w] + s²w²),   M = 2 s² (q − w) > 0,
 * kept as the pair (zn, zm) = (N, M) and compared by cross-multiplication, so the loop has no
 * division (for unit sampling all of these are exact integers in doubles).  A line without
 * any finite f stays +inf.  v, zn and zm have room for n entries. */
static void envelope(const double *f, size_t n, double s, double *D, size_t *v, double *zn, double *zm) {
    const double s2 = s * s;
    size_t k = 0;
    int any = 0;
    for (size_t q = 0; q < n; q++) {
        if (!(f[q] < INFINITY)) continue;
        if (!any) { /* the first parabola owns the whole line */
            v[0] = q;
            any = 1;
            continue;
        }
        const double fq = f[q] + s2 * (double)q * (double)q;
        double N, M;
        for (;;) { /* pop the parabolas that q hides (never the first: z[0] = −inf) */
            const size_t w = v[k];
            N = fq - (f[w] + s2 * (double)w * (double)w);
            M = 2.0 * s2 * ((double)q - (double)w);
            if (k == 0 || N * zm[k] > zn[k] * M) break;
            k--;
        }
        k++;
        v[k] = q;
        zn[k] = N;
        zm[k] = M;
    }
    if (!any) {
        for (size_t p = 0; p < n; p++) D[p] = INFINITY;
        return;
    }
    size_t j = 0;
    for (size_t p = 0; p < n; p++) {
        while (j < k && zn[j + 1] < (double)p * zm[j + 1]) j++;
        const double t = s * ((double)p - (double)v[j]);
        D[p] = f[v[j]] + t * t;
    }
}

/* Pass 1: out[i0,i1,:] = (s0 · distance along axis 0)², or +inf: to the nearest zero of in,
 * or (two_sided) to the nearest voxel of the other class (in != 0 vs in == 0). */
static void pass_axis0(const uint8_t *in, const size_t dims[3], double s0, int two_sided, double *out) {
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2], plane = n1 * n2;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t i1 = 0; i1 < n1; i1++) {
        double *row = out + i1 * n2;
        const uint8_t *irow = in + i1 * n2;
        for (size_t i2 = 0; i2 < n2; i2++) row[i2] = (irow[i2] || two_sided) ? INFINITY : 0.0;
        for (size_t i0 = 1; i0 < n0; i0++) {
            const double *prev = out + (i0 - 1) * plane + i1 * n2;
            double *cur = out + i0 * plane + i1 * n2;
            const uint8_t *icur = in + i0 * plane + i1 * n2, *iprev = icur - plane;
            if (two_sided)
                for (size_t i2 = 0; i2 < n2; i2++) cur[i2] = (!icur[i2] != !iprev[i2]) ? 1.0 : prev[i2] + 1.0;
            else
                for (size_t i2 = 0; i2 < n2; i2++) cur[i2] = icur[i2] ? prev[i2] + 1.0 : 0.0;
        }
        for (size_t i0 = n0 - 1; i0-- > 0;) {
            double *next = out + (i0 + 1) * plane + i1 * n2;
            double *cur = out + i0 * plane + i1 * n2;
            const uint8_t *icur = in + i0 * plane + i1 * n2, *inext = icur + plane;
            for (size_t i2 = 0; i2 < n2; i2++) {
                double c = (two_sided && !icur[i2] != !inext[i2]) ? 1.0 : next[i2] + 1.0;
                if (c < cur[i2]) cur[i2] = c;
                double t = s0 * next[i2];
                next[i2] = t * t;
            }
        }
        for (size_t i2 = 0; i2 < n2; i2++) {
            double t = s0 * row[i2];
            row[i2] = t * t;
        }
    }
}

/* Scratch for passes 2 and 3, per thread: BLOCK lines of n1 (values and classes), the
 * envelope arrays, and for the two-sided transform the per-class line and result. */
typedef struct scratch {
    double *lines, *res, *zn, *zm, *f2, *res2;
    uint8_t *cls;
    size_t *v;
} scratch;

static int scratch_alloc(scratch *w, size_t nmax) {
    w->lines = malloc(BLOCK * nmax * sizeof(double));
    w->cls = malloc(BLOCK * nmax);
    w->res = malloc(nmax * sizeof(double));
    w->f2 = malloc(nmax * sizeof(double));
    w->res2 = malloc(nmax * sizeof(double));
    w->zn = malloc(nmax * sizeof(double));
    w->zm = malloc(nmax * sizeof(double));
    w->v = malloc(nmax * sizeof(size_t));
    return w->lines && w->cls && w->res && w->f2 && w->res2 && w->zn && w->zm && w->v;
}

static void scratch_free(scratch *w) {
    free(w->lines);
    free(w->cls);
    free(w->res);
    free(w->f2);
    free(w->res2);
    free(w->zn);
    free(w->zm);
    free(w->v);
}

/* One line of the two-sided transform.  f holds, at each voxel, its own class' partial
 * squared distance; the other class' transform is zero there (those voxels are its sources).
 * So the envelope of class c runs on f masked to zero outside c, and each voxel keeps its own
 * class' result:  D[p] = env(f·[cls = cls[p]])[p].  A class absent from the line is skipped. */
static void line_two_sided(const double *f, const uint8_t *cls, size_t n, double s, double *D, scratch *w) {
    int has[2] = {0, 0};
    for (size_t i = 0; i < n; i++) has[cls[i] != 0] = 1;
    for (int c = 0; c < 2; c++) {
        if (!has[c]) continue;
        for (size_t i = 0; i < n; i++) w->f2[i] = (cls[i] != 0) == c ? f[i] : 0.0;
        envelope(w->f2, n, s, w->res2, w->v, w->zn, w->zm);
        for (size_t i = 0; i < n; i++)
            if ((cls[i] != 0) == c) D[i] = w->res2[i];
    }
}

/* A line of zeros (background everywhere along it so far) is its own envelope. */
static int all_zero(const double *f, size_t n) {
    int nz = 0;
    for (size_t i = 0; i < n; i++) nz |= f[i] != 0.0;
    return !nz;
}

/* Passes 2 and 3 on one slab (n1×n2 doubles), then the square root unless squared; cls is
 * the slab of the input for the two-sided transform, NULL for the plain one. */
static void slab_pass(double *slab, const uint8_t *cls, size_t n1, size_t n2, double s1, double s2, int squared,
                      scratch *w) {
    if (n1 > 1) {
        for (size_t b0 = 0; b0 < n2; b0 += BLOCK) {
            size_t nb = n2 - b0 < BLOCK ? n2 - b0 : BLOCK;
            for (size_t i1 = 0; i1 < n1; i1++)
                for (size_t b = 0; b < nb; b++) w->lines[b * n1 + i1] = slab[i1 * n2 + b0 + b];
            if (cls)
                for (size_t i1 = 0; i1 < n1; i1++)
                    for (size_t b = 0; b < nb; b++) w->cls[b * n1 + i1] = cls[i1 * n2 + b0 + b];
            for (size_t b = 0; b < nb; b++) {
                if (cls) line_two_sided(w->lines + b * n1, w->cls + b * n1, n1, s1, w->res, w);
                else if (all_zero(w->lines + b * n1, n1)) continue; /* stays zero */
                else envelope(w->lines + b * n1, n1, s1, w->res, w->v, w->zn, w->zm);
                for (size_t i1 = 0; i1 < n1; i1++) slab[i1 * n2 + b0 + b] = w->res[i1];
            }
        }
    }
    for (size_t i1 = 0; i1 < n1; i1++) {
        double *row = slab + i1 * n2;
        if (n2 > 1 && cls) {
            memcpy(w->lines, row, n2 * sizeof(double));
            line_two_sided(w->lines, cls + i1 * n2, n2, s2, row, w);
        } else if (n2 > 1 && !all_zero(row, n2)) {
            memcpy(w->lines, row, n2 * sizeof(double));
            envelope(w->lines, n2, s2, row, w->v, w->zn, w->zm);
        }
        if (!squared)
            for (size_t i2 = 0; i2 < n2; i2++) row[i2] = sqrt(row[i2]);
    }
}

/* No zero voxel anywhere: scipy's distance to the phantom feature (−1, 0, 0). */
static void phantom(const size_t dims[3], const double s[3], int squared, double *out) {
    for (size_t i0 = 0; i0 < dims[0]; i0++)
        for (size_t i1 = 0; i1 < dims[1]; i1++)
            for (size_t i2 = 0; i2 < dims[2]; i2++) {
                double a = s[0] * (double)(i0 + 1), b = s[1] * (double)i1, c = s[2] * (double)i2;
                double d2 = (a * a + b * b) + c * c;
                out[(i0 * dims[1] + i1) * dims[2] + i2] = squared ? d2 : sqrt(d2);
            }
}

/* Both entry points: two_sided selects the transform. */
static int edt_run(const uint8_t *in, const size_t dims[3], const double *sampling, int squared, int two_sided,
                   double *out, uf_error *err) {
    /* check inputs */
    size_t n = 0;
    int rc = geo_volume_dims_count(dims, &n, err);
    if (rc) return rc;
    double s[3] = {1.0, 1.0, 1.0};
    for (int d = 0; sampling && d < 3; d++) {
        if (!(sampling[d] > 0.0) || !isfinite(sampling[d]))
            return UF_ERR(err, UF_EINVAL, NULL, "sampling[%d] is '%g'; expected a finite value > 0", d, sampling[d]);
        s[d] = sampling[d];
    }
    int has_zero = memchr(in, 0, n) != NULL, has_one = 0;
    for (size_t i = 0; i < n && two_sided && !has_one; i++) has_one = in[i] != 0;
    if (!has_zero || (two_sided && !has_one)) { /* a class is empty: scipy's phantom feature */
        phantom(dims, s, squared, out);
        return 0;
    }

    /* compute */
    pass_axis0(in, dims, s[0], two_sided, out);
    const size_t n1 = dims[1], n2 = dims[2], nmax = n1 > n2 ? n1 : n2;
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel
#endif
    {
        scratch w;
        int ok = scratch_alloc(&w, nmax);
        if (!ok) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (size_t i0 = 0; i0 < dims[0]; i0++)
            if (ok)
                slab_pass(out + i0 * n1 * n2, two_sided ? in + i0 * n1 * n2 : NULL, n1, n2, s[1], s[2], squared, &w);
        scratch_free(&w);
    }
    if (failed) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the distance transform line buffers");
    return 0;
}

int geo_edt(const uint8_t *in, const size_t dims[3], const double *sampling, int squared, double *out,
            uf_error *err) {
    return edt_run(in, dims, sampling, squared, 0, out, err);
}

int geo_edt_two_sided(const uint8_t *in, const size_t dims[3], const double *sampling, int squared, double *out,
                      uf_error *err) {
    return edt_run(in, dims, sampling, squared, 1, out, err);
}
