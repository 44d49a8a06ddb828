/* stages/core/shrinkwrap/attract_field.c: the edge-attracting unit vector field of a binary volume.
 *
 * u-Unwrap3D's edge_attract_gradient_vector as one pipeline on plain
 * arrays: two-sided EDT → sdf, numpy.gradient, a reflect-mode Gaussian per component, unit
 * normalisation, the reference's GVF_diffuse3D rounds, the sign flip at the binary boundary
 * and the optional renormalisation, every step in the reference's floating-point order.
 *
 * Memory: besides the caller's field (3·N doubles) and optional sdf (N), one planar u,v,w
 * set (3·N; its first third holds the sdf when the caller wants none) and the list of
 * mirrored boundary voxels.  The GVF rounds ping-pong between that set and the caller's
 * field buffer used as planar scratch; the number of rounds fixes which buffer starts, so
 * that the last round reads the private set and writes the finished interleaved field
 * straight into the caller's buffer.  F (the field before the mirror) is kept only where the
 * mirror changes a value (GVF's data term is zero everywhere else).
 */
#if defined(__linux__) && !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE /* madvise */
#endif
#include "stages/core/shrinkwrap/attract_field.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "stages/core/volume/edt.h"
#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/gradient.h"

geo_attract_field_opts geo_attract_field_opts_default(void) {
    geo_attract_field_opts o;
    memset(&o, 0, sizeof o);
    o.use_GVF = 1;
    o.GVF_mu = 0.01;
    o.GVF_iterations = 10;
    o.smooth_sigma = 1.0;
    o.renormalize = 1;
    return o;
}

/* ---- the mirror boundary of GVF_diffuse3D ----------------------------------------------
 *
 * Per axis of length n ≥ 4, a coordinate c is "extreme" when c = 0 (read from 2) or
 * c = n−1 (read from n−3), and "inner" when 1 ≤ c ≤ n−3 (the reference's arange(1, n−2):
 * n−2 is not inner).  A voxel is overwritten by the voxel with its extreme coordinates
 * replaced when it has one extreme coordinate and two inner ones (faces), two extreme and one
 * inner (edges), or is the corner (0,0,0) or (n0−1,n1−1,n2−1); the other six corners and every
 * boundary voxel with a coordinate n−2 keep their values.  Sources have all coordinates in
 * [1, n−2], so no source is a destination and the writes commute. */
typedef struct mirror {
    size_t n, *dst, *src;
    double *saved; /* 3 per pair: u, v, w at dst before the mirror (the reference's F) */
} mirror;

static void mirror_free(mirror *m) {
    free(m->dst);
    free(m->src);
    free(m->saved);
}

/* The source coordinate of c along an axis of length n, or (size_t)−1 when c is neither
 * extreme nor inner; *extreme tells which. */
static size_t mirror_coord(size_t c, size_t n, int *extreme) {
    *extreme = (c == 0 || c == n - 1);
    if (c == 0) return 2;
    if (c == n - 1) return n - 3;
    return c <= n - 3 ? c : (size_t)-1;
}

static void mirror_visit(mirror *m, const size_t dims[3], size_t i0, size_t i1, size_t i2) {
    const size_t c[3] = {i0, i1, i2};
    size_t s[3];
    int ext = 0, inner = 0, e, all_lo = 1, all_hi = 1;
    for (int d = 0; d < 3; d++) {
        s[d] = mirror_coord(c[d], dims[d], &e);
        ext += e;
        inner += !e && s[d] != (size_t)-1;
        all_lo &= c[d] == 0;
        all_hi &= c[d] == dims[d] - 1;
    }
    if (!((ext == 1 && inner == 2) || (ext == 2 && inner == 1) || (ext == 3 && (all_lo || all_hi)))) return;
    m->dst[m->n] = (i0 * dims[1] + i1) * dims[2] + i2;
    m->src[m->n++] = (s[0] * dims[1] + s[1]) * dims[2] + s[2];
}

static int mirror_new(mirror *m, const size_t dims[3], uf_error *err) {
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2];
    const size_t cap = 2 * (n0 * n1 + n1 * n2 + n0 * n2);
    memset(m, 0, sizeof *m);
    m->dst = malloc(cap * sizeof *m->dst);
    m->src = malloc(cap * sizeof *m->src);
    m->saved = malloc(3 * cap * sizeof *m->saved);
    if (!m->dst || !m->src || !m->saved) {
        mirror_free(m);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the %zu boundary voxels of the gvf mirror", cap);
    }
    for (size_t i0 = 0; i0 < n0; i0++)
        for (size_t i1 = 0; i1 < n1; i1++) {
            if (i0 == 0 || i0 == n0 - 1 || i1 == 0 || i1 == n1 - 1) {
                for (size_t i2 = 0; i2 < n2; i2++) mirror_visit(m, dims, i0, i1, i2);
            } else {
                mirror_visit(m, dims, i0, i1, 0);
                mirror_visit(m, dims, i0, i1, n2 - 1);
            }
        }
    return 0;
}

/* Saves F = c[dst] and applies c[dst] ← c[src] for the three components. */
static void mirror_apply(mirror *m, double *const c[3]) {
    const ptrdiff_t n = (ptrdiff_t)m->n;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t p = 0; p < n; p++)
        for (int k = 0; k < 3; k++) {
            m->saved[3 * p + k] = c[k][m->dst[p]];
            c[k][m->dst[p]] = c[k][m->src[p]];
        }
}

/* ---- per-voxel arithmetic, in the reference's order --------------------------------------- */

/* v ← v / (|v| + eps), |v| = sqrt((v0² + v1²) + v2²) (numpy's norm over the component axis). */
static inline void unit(double v[3], double eps) {
    const double mag = sqrt((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]) + eps;
    v[0] = v[0] / mag;
    v[1] = v[1] / mag;
    v[2] = v[2] / mag;
}

/* The output of a finished voxel: −v on the binary, +v off it, then optionally unit length
 * with +1e-20 (shrinkwrap_genus0_basic), interleaved. */
static inline void finish(double v[3], int inside, int renormalize, double *out) {
    if (inside) v[0] = -v[0], v[1] = -v[1], v[2] = -v[2];
    if (renormalize) unit(v, 1e-20);
    out[0] = v[0], out[1] = v[1], out[2] = v[2];
}

/* scipy.ndimage.laplace term along one axis (correlate1d with the symmetric [1, −2, 1]):
 * x·(−2) + (lo + hi), lo/hi the neighbours with reflect extension (x itself past an end). */
static inline double lap1(double x, double lo, double hi) { return x * -2.0 + (lo + hi); }

/* ---- one GVF round ----------------------------------------------------------------------
 *
 * c ← c + 6μ·Δc − (c − F_c)·|F|² per component, then unit(·, 1e-12).  After the mirror,
 * c − F_c is exactly 0 except on the mirrored voxels, so the sweep over all voxels computes
 * c + 6μ·Δc (subtracting an exact 0 changes no bit) and a second pass recomputes the mirrored
 * voxels with the data term, from the saved F.  Δ is summed as (Δ0 + Δ1) + Δ2 as scipy's
 * generic_laplace accumulates its axes.  The last round writes the finished field. */
typedef struct gvf_round {
    double *src[3];    /* read (and mirrored in place) */
    double *dst[3];    /* planar output, or all NULL in the last round */
    double *field;     /* interleaved output of the last round */
    const uint8_t *binary;
    int renormalize;
    double k6;         /* μ·6, as Python evaluates mu*6*del2(u) */
} gvf_round;

static void gvf_store(const gvf_round *r, size_t e, double t[3]) {
    unit(t, 1e-12);
    if (r->dst[0]) {
        r->dst[0][e] = t[0], r->dst[1][e] = t[1], r->dst[2][e] = t[2];
    } else {
        finish(t, r->binary[e] != 0, r->renormalize, r->field + 3 * e);
    }
}

static void gvf_sweep(const gvf_round *r, const size_t dims[3]) {
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2], s0 = n1 * n2;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t i0 = 0; i0 < (ptrdiff_t)n0; i0++)
        for (size_t i1 = 0; i1 < n1; i1++) {
            const size_t base = ((size_t)i0 * n1 + i1) * n2;
            const size_t b0lo = i0 > 0 ? base - s0 : base, b0hi = (size_t)i0 + 1 < n0 ? base + s0 : base;
            const size_t b1lo = i1 > 0 ? base - n2 : base, b1hi = i1 + 1 < n1 ? base + n2 : base;
            for (size_t i2 = 0; i2 < n2; i2++) {
                const size_t e = base + i2, lo2 = i2 > 0 ? e - 1 : e, hi2 = i2 + 1 < n2 ? e + 1 : e;
                double t[3];
                for (int k = 0; k < 3; k++) {
                    const double *c = r->src[k], x = c[e];
                    const double lap = (lap1(x, c[b0lo + i2], c[b0hi + i2]) + lap1(x, c[b1lo + i2], c[b1hi + i2])) +
                                       lap1(x, c[lo2], c[hi2]);
                    t[k] = x + r->k6 * lap;
                }
                gvf_store(r, e, t);
            }
        }
}

static void gvf_fix_mirrored(const gvf_round *r, const mirror *m, const size_t dims[3]) {
    const size_t n1 = dims[1], n2 = dims[2], st[3] = {n1 * n2, n2, 1};
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t p = 0; p < (ptrdiff_t)m->n; p++) {
        const size_t e = m->dst[p], idx[3] = {e / st[0], e / n2 % n1, e % n2};
        const double *F = m->saved + 3 * p;
        const double m2 = (F[0] * F[0] + F[1] * F[1]) + F[2] * F[2];
        double t[3];
        for (int k = 0; k < 3; k++) {
            const double *c = r->src[k], x = c[e];
            double l[3];
            for (int d = 0; d < 3; d++) {
                const double lo = idx[d] > 0 ? c[e - st[d]] : x, hi = idx[d] + 1 < dims[d] ? c[e + st[d]] : x;
                l[d] = lap1(x, lo, hi);
            }
            t[k] = (x + r->k6 * ((l[0] + l[1]) + l[2])) - (x - F[k]) * m2;
        }
        gvf_store(r, e, t);
    }
}

/* ---- the pipeline ------------------------------------------------------------------------ */

/* Transparent-huge-page advice for the whole 2 MiB pages inside [p, p + bytes): in this
 * project's VMs first-touch page faults cost more than the arithmetic (≈ 1 s of CPU per
 * 500 MB); huge pages cut that by about half.  Only a hint (Linux): contents are untouched
 * and a failure (memory not anonymous, no THP) changes nothing. */
static void advise_huge(void *p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)1 << 21, lo = ((uintptr_t)p + huge - 1) & ~(huge - 1);
    const uintptr_t hi = ((uintptr_t)p + bytes) & ~(huge - 1);
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

/* The planar set, 2 MiB-aligned when large so that all of it can take huge pages; freed with
 * free(). */
static double *planar_new(size_t doubles) {
    const size_t huge = (size_t)1 << 21, bytes = doubles * sizeof(double);
    if (bytes < huge || bytes > SIZE_MAX - huge) return malloc(bytes);
    double *p = aligned_alloc(huge, (bytes + huge - 1) / huge * huge);
    if (p) advise_huge(p, bytes);
    return p;
}

static int check_args(const uint8_t *binary, const size_t dims[3], const geo_attract_field_opts *o, size_t *n_out,
                      uf_error *err) {
    size_t n = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] == 0) return UF_ERR(err, UF_EINVAL, NULL, "binary dimension %d is zero", d);
        if (n > SIZE_MAX / dims[d] / (3 * sizeof(double)))
            return UF_ERR(err, UF_ENOMEM, NULL, "binary %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        n *= dims[d];
    }
    for (int d = 0; d < 3; d++)
        if (dims[d] < 2)
            return UF_ERR(err, UF_EINVAL, NULL, "binary axis %d has '%zu' voxels; the gradient needs at least 2", d,
                          dims[d]);
    if (!isfinite(o->smooth_sigma) || o->smooth_sigma < 0 || geo_gaussian_radius(o->smooth_sigma, 4.0) < 0)
        return UF_ERR(err, UF_EINVAL, NULL, "smooth_sigma '%g' is not a finite value >= 0 (voxels)", o->smooth_sigma);
    if (o->use_GVF) {
        if (!isfinite(o->GVF_mu) || o->GVF_mu < 0)
            return UF_ERR(err, UF_EINVAL, NULL, "GVF_mu '%g' is not a finite value >= 0", o->GVF_mu);
        if (o->GVF_iterations < 0)
            return UF_ERR(err, UF_EINVAL, NULL, "GVF_iterations '%d' is negative", o->GVF_iterations);
        for (int d = 0; d < 3; d++)
            if (o->GVF_iterations > 0 && dims[d] < 4)
                return UF_ERR(err, UF_EINVAL, NULL,
                              "binary axis %d has '%zu' voxels; the gvf mirror boundary needs at least 4", d, dims[d]);
    }
    size_t fg = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(+ : fg)
#endif
    for (ptrdiff_t i = 0; i < (ptrdiff_t)n; i++) fg += binary[i] != 0;
    if (fg == 0) return UF_ERR(err, UF_EINVAL, NULL, "binary has no foreground voxel; the attraction field needs both classes");
    if (fg == n) return UF_ERR(err, UF_EINVAL, NULL, "binary has no background voxel; the attraction field needs both classes");
    *n_out = n;
    return 0;
}

static int stop(const geo_attract_field_opts *o, double fraction, uf_error *err) {
    if (o->cancelled && o->cancelled(o->user)) return UF_ERR(err, UF_ECANCEL, NULL, "attraction field cancelled");
    if (o->progress) o->progress(o->user, fraction);
    return 0;
}

/* sdf = EDT − 1 on the binary, −EDT off it, from the two-sided EDT already in sdf. */
static void sdf_from_edt(const uint8_t *binary, size_t n, double *sdf) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t i = 0; i < (ptrdiff_t)n; i++) sdf[i] = binary[i] ? sdf[i] - 1.0 : -sdf[i];
}

/* G ← G / (|G| + 1e-12) (surf_normal_sdf), then with GVF the entry normalisation of
 * GVF_diffuse3D, G / (|G| + 1e-20); into planar dst, or, when field is set, finished. */
static void normalise(double *const g[3], int gvf_entry, double *const dst[3], double *field, const uint8_t *binary,
                      int renormalize, size_t n) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t i = 0; i < (ptrdiff_t)n; i++) {
        double v[3] = {g[0][i], g[1][i], g[2][i]};
        unit(v, 1e-12);
        if (gvf_entry) unit(v, 1e-20);
        if (field) {
            finish(v, binary[i] != 0, renormalize, field + 3 * (size_t)i);
        } else {
            dst[0][i] = v[0], dst[1][i] = v[1], dst[2][i] = v[2];
        }
    }
}

int geo_attract_field(const uint8_t *binary, const size_t dims[3], const geo_attract_field_opts *o, double *field,
                      double *sdf, uf_error *err) {
    geo_attract_field_opts defaults = geo_attract_field_opts_default();
    if (!o) o = &defaults;
    size_t n = 0;
    int rc = check_args(binary, dims, o, &n, err);
    if (rc) return rc;
    const int rounds = o->use_GVF ? o->GVF_iterations : 0;
    double *a = planar_new(3 * n);
    mirror m = {0};
    if (!a) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the attraction field of %zu voxels", n);
        goto done;
    }
    if (rounds > 0 && (rc = mirror_new(&m, dims, err))) goto done;
    double *const A[3] = {a, a + n, a + 2 * n}, *const P[3] = {field, field + n, field + 2 * n};
    if (!sdf) sdf = A[0]; /* not needed after the gradient, which the Gaussian overwrites */
    advise_huge(field, 3 * n * sizeof *field);

    /* 1–2: sdf and its numpy.gradient (into the caller's buffer, planar) */
    if ((rc = geo_edt_two_sided(binary, dims, NULL, 0, sdf, err))) goto done;
    sdf_from_edt(binary, n, sdf);
    if ((rc = stop(o, 0.1, err))) goto done;
    if ((rc = geo_gradient(sdf, dims, NULL, P[0], P[1], P[2], err))) goto done;
    if ((rc = stop(o, 0.15, err))) goto done;
    /* 3: Gaussian per component, P → A */
    const double sg[3] = {o->smooth_sigma, o->smooth_sigma, o->smooth_sigma};
    for (int k = 0; k < 3; k++) {
        if ((rc = geo_gaussian_filter(P[k], dims, sg, GEO_BOUNDARY_REFLECT, 0.0, 4.0, A[k], err))) goto done;
        if ((rc = stop(o, 0.15 + 0.05 * (k + 1), err))) goto done;
    }
    /* 4: normalise; the last GVF round must read A, so an even count starts from P */
    if (rounds == 0) {
        normalise(A, o->use_GVF, NULL, field, binary, o->renormalize, n);
        rc = stop(o, 1.0, err);
        goto done;
    }
    normalise(A, 1, rounds % 2 ? A : P, NULL, binary, 0, n);
    if ((rc = stop(o, 0.35, err))) goto done;
    /* 5–7: GVF rounds, ping-pong A ↔ P, the last one finishing into field */
    for (int it = 0; it < rounds; it++) {
        const int from_a = (rounds - it) % 2 == 1;
        gvf_round r = {.field = field, .binary = binary, .renormalize = o->renormalize, .k6 = o->GVF_mu * 6};
        for (int k = 0; k < 3; k++) {
            r.src[k] = from_a ? A[k] : P[k];
            r.dst[k] = it + 1 == rounds ? NULL : (from_a ? P[k] : A[k]);
        }
        mirror_apply(&m, r.src);
        gvf_sweep(&r, dims);
        gvf_fix_mirrored(&r, &m, dims);
        if ((rc = stop(o, 0.35 + 0.65 * (it + 1) / rounds, err))) goto done;
    }
done:
    mirror_free(&m);
    free(a);
    return rc;
}

/* ---- sampling ----------------------------------------------------------------------------
 *
 * Per axis (n ≥ 2): i = clamp(floor(x), 0, n−2), y = x − i; the value is the sum over the
 * corners c ∈ {0,1}³ in the order (0,0,0), (0,0,1), …, (1,1,1) of f[i + c]·((w0·w1)·w2),
 * w_d = y_d if c_d else 1 − y_d, accumulated from 0 — scipy's _evaluate_linear arithmetic.
 * An axis with n = 1 has only x = 0 inside and contributes its sample with weight 1. */
void geo_field_sample(const double *field, const size_t dims[3], const double *P, size_t n, double *out) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n > 4096)
#endif
    for (ptrdiff_t q = 0; q < (ptrdiff_t)n; q++) {
        const double *x = P + 3 * q;
        double *o = out + 3 * q, w[3][2];
        size_t i[3], step[3];
        int inside = 1;
        for (int d = 0; d < 3; d++) {
            const double hi = (double)(dims[d] - 1);
            if (!(x[d] >= 0.0 && x[d] <= hi)) { /* also NaN */
                inside = 0;
                break;
            }
            double f = floor(x[d]);
            if (f > hi - 1.0) f = dims[d] > 1 ? hi - 1.0 : 0.0;
            i[d] = (size_t)f;
            step[d] = dims[d] > 1;
            w[d][1] = x[d] - f;
            w[d][0] = 1.0 - w[d][1];
        }
        o[0] = o[1] = o[2] = 0.0;
        if (!inside) continue;
        const size_t s1 = dims[2], s0 = dims[1] * dims[2];
        for (int c0 = 0; c0 < 2; c0++)
            for (int c1 = 0; c1 < 2; c1++)
                for (int c2 = 0; c2 < 2; c2++) {
                    const double wt = (w[0][c0] * w[1][c1]) * w[2][c2];
                    if (wt == 0.0 && (c0 > (int)step[0] || c1 > (int)step[1] || c2 > (int)step[2])) continue;
                    const size_t e = (i[0] + (size_t)c0 * step[0]) * s0 + (i[1] + (size_t)c1 * step[1]) * s1 +
                                     (i[2] + (size_t)c2 * step[2]);
                    for (int k = 0; k < 3; k++) o[k] = o[k] + field[3 * e + k] * wt;
                }
    }
}
