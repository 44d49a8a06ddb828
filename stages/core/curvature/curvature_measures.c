/* stages/core/curvature/curvature_measures.c: angle-defect Gaussian curvature and quadric-fit mean
 * curvature, the curves u-Unwrap3D's cMCF logs per iteration.
 *
 * The quadric fit follows the maths of Rusinkiewicz-style local fitting as libigl's
 * CurvatureCalculator sets it up: k-ring by BFS, a tangent frame
 * from the vertex normal and the lowest-index neighbour, a least-squares fit
 * w = a u² + b uv + c v² + d u + e v, and the shape operator from the fundamental forms.
 * Only the trace of the shape operator is needed: h = −½ tr(m).
 *
 * Speed (it runs every flow step, on ~100 ring members per vertex): the rings are built once
 * per mesh; per vertex one pass gathers the members' offsets and heights into a scratch
 * buffer (positions and normals interleaved, so a member is three loads), then the rotation
 * into the tangent frame and the 17 normal-equation sums run four rows per AVX2 register
 * (a GCC target clone; baseline x86-64 otherwise); vertices (and faces, for the angle
 * defects) run in parallel with OpenMP, each result computed by one thread, so the output
 * does not depend on the number of threads.
 */
#include "stages/core/curvature/curvature_measures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"

static const double kPi = 3.1415926535897932384626433832795;

/* The corner angle at y between x and z is 2·atan(|û−ŵ| / |û+ŵ|).  Per face, the three unit
 * edge vectors ê01, ê12, ê20 (ê_ab = (b−a)/|b−a|) serve all three corners: at corner 0,
 * û = ê01 and ŵ = −ê20, so û−ŵ = ê01+ê20 and û+ŵ = ê01−ê20 (negation is exact, so this is
 * bit-identical to normalising each corner's edges anew). */
typedef struct unit3 {
    double x, y, z;
} unit3;

/* (b−a)/|b−a|; scalars, not arrays, so that no partial vectorisation goes through memory */
static inline unit3 unit_edge(const double *a, const double *b) {
    double x = b[0] - a[0], y = b[1] - a[1], z = b[2] - a[2];
    double n = sqrt(x * x + y * y + z * z);
    return (unit3){x / n, y / n, z / n};
}

/* 2·atan(|a+b| / |a−b|): the angle between a and −b */
static inline double half_angle(unit3 a, unit3 b) {
    double px = a.x + b.x, py = a.y + b.y, pz = a.z + b.z, mx = a.x - b.x, my = a.y - b.y, mz = a.z - b.z;
    return 2.0 * atan(sqrt(px * px + py * py + pz * pz) / sqrt(mx * mx + my * my + mz * mz));
}

/* angles of face t at its corners 0, 1, 2 */
static inline void face_angles(const double *V, const int32_t *t, double ang[3]) {
    const double *p0 = V + 3 * t[0], *p1 = V + 3 * t[1], *p2 = V + 3 * t[2];
    unit3 e01 = unit_edge(p0, p1), e12 = unit_edge(p1, p2), e20 = unit_edge(p2, p0);
    ang[0] = half_angle(e01, e20), ang[1] = half_angle(e12, e01), ang[2] = half_angle(e20, e12);
}

/* The angles are computed per face (in parallel when built with OpenMP), then subtracted
 * in face order by one thread, so K is bit-identical for any thread count. */
void geo_gaussian_curvature(const double *V, int nv, const int32_t *F, int nf, double *K) {
    for (int i = 0; i < nv; i++) K[i] = 2.0 * kPi;
    double *ang = malloc(sizeof *ang * 3 * (size_t)nf);
    if (!ang) { /* no workspace: the same sums, serially */
        for (int f = 0; f < nf; f++) {
            double a[3];
            face_angles(V, F + 3 * f, a);
            for (int c = 0; c < 3; c++) K[F[3 * f + c]] -= a[c];
        }
        return;
    }
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (nf > 4096)
#endif
    for (int f = 0; f < nf; f++) face_angles(V, F + 3 * f, ang + 3 * f);
    for (int k = 0; k < 3 * nf; k++) K[F[k]] -= ang[k];
    free(ang);
}

void geo_vertex_normals(const double *V, int nv, const int32_t *F, int nf, double *N) {
    memset(N, 0, sizeof *N * 3 * (size_t)nv);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
        double e1[3], e2[3], n[3];
        for (int d = 0; d < 3; d++) e1[d] = b[d] - a[d], e2[d] = c[d] - a[d];
        geo_vec3_cross(e1, e2, n);
        double r = geo_vec3_norm(n);
        if (r == 0.0) continue;
        /* weight: the projected doubled area (libigl doublearea), r = v0−v2, s = v1−v2 */
        double rr[3], ss[3], A2 = 0;
        for (int d = 0; d < 3; d++) rr[d] = a[d] - c[d], ss[d] = b[d] - c[d];
        for (int d = 0; d < 3; d++) {
            double q = rr[d] * ss[(d + 1) % 3] - rr[(d + 1) % 3] * ss[d];
            A2 += q * q;
        }
        A2 = sqrt(A2);
        for (int d = 0; d < 3; d++) n[d] = A2 * (n[d] / r);
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) N[3 * (size_t)t[k] + d] += n[d];
    }
    for (int i = 0; i < nv; i++) {
        double *n = N + 3 * (size_t)i, z = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (z > 0) {
            z = sqrt(z);
            n[0] /= z, n[1] /= z, n[2] /= z;
        }
    }
}

/* Least-squares normal equations for the quadric w = a u² + b uv + c v² + d u + e v: AᵀA
 * needs only the 12 monomials u⁴ … v², Aᵀw five more (the 17 sums of `acc`).  u and v are
 * scaled by a power of two 1/s (s ≈ the ring's size), which is exact: the fit's result
 * does not depend on s, only its conditioning and range do. */
typedef struct quad_acc {
    double u4, u3v, u2v2, uv3, v4, u3, u2v, uv2, v3, u2, uv, v2, wu2, wuv, wv2, wu, wv;
} quad_acc;

typedef double v2d __attribute__((vector_size(16))); /* GCC/clang vector extension */
typedef double v4d __attribute__((vector_size(32)));

/* ring_sums is built twice, for AVX2 and for baseline x86-64, and the loader picks one
 * (GCC target_clones).  Both do the same IEEE operations lane by lane (no FMA), so they
 * give the same bits. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define RING_SUMS_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RING_SUMS_CLONES
#endif

/* Cholesky of the 5×5 system, then unscale by s.  Returns 0, or −1 when rank deficient
 * (coefficients NaN). */
static int fit_quadric(const quad_acc *a, double s, double q[5]) {
    double G[5][5] = {{a->u4}, {a->u3v, a->u2v2}, {a->u2v2, a->uv3, a->v4}, {a->u3, a->u2v, a->uv2, a->u2},
                      {a->u2v, a->uv2, a->v3, a->uv, a->v2}};
    double r[5] = {a->wu2, a->wuv, a->wv2, a->wu, a->wv};
    double tr = a->u4 + a->u2v2 + a->v4 + a->u2 + a->v2;
    for (int j = 0; j < 5; j++) {
        double d = G[j][j];
        for (int k = 0; k < j; k++) d -= G[j][k] * G[j][k];
        if (!(d > 1e-13 * tr)) {
            for (int k = 0; k < 5; k++) q[k] = NAN;
            return -1;
        }
        G[j][j] = sqrt(d);
        for (int i = j + 1; i < 5; i++) {
            double x = G[i][j];
            for (int k = 0; k < j; k++) x -= G[i][k] * G[j][k];
            G[i][j] = x / G[j][j];
        }
    }
    double y[5];
    for (int i = 0; i < 5; i++) {
        double x = r[i];
        for (int k = 0; k < i; k++) x -= G[i][k] * y[k];
        y[i] = x / G[i][i];
    }
    for (int i = 4; i >= 0; i--) {
        double x = y[i];
        for (int k = i + 1; k < 5; k++) x -= G[k][i] * q[k];
        q[i] = x / G[i][i];
    }
    double is = 1.0 / s;
    q[0] *= is * is, q[1] *= is * is, q[2] *= is * is, q[3] *= is, q[4] *= is;
    return 0;
}

/* Fundamental forms of the graph w(u,v) at the origin, from the quadric (a,b,c,d,e):
 *   E = 1+d², F = de, G = 1+e²;  n' = (−d,−e,1)/|·|;  L = 2a·n'_z, M = b·n'_z, N = 2c·n'_z;
 *   shape operator m = [[LG−MF, ME−LF],[ME−LF, NE−MF]]/(EG−F²); κ = −eig(m), so
 *   h = ½(κ1+κ2) = −½ (m00 + m11). */
static double mean_from_quadric(const double q[5]) {
    double a = q[0], b = q[1], c = q[2], d = q[3], e = q[4];
    double E = 1 + d * d, Fm = d * e, G = 1 + e * e;
    double nz = 1.0 / sqrt(d * d + e * e + 1.0);
    double L = 2 * a * nz, M = b * nz, N = 2 * c * nz;
    double det = E * G - Fm * Fm;
    double m00 = (L * G - M * Fm) / det, m11 = (N * E - M * Fm) / det;
    return -0.5 * (m00 + m11);
}

void geo_krings_free(geo_krings *r) {
    if (!r) return;
    free(r->ptr), free(r->idx);
    memset(r, 0, sizeof *r);
}

int geo_krings_build(const geo_csc *adj, int k, geo_krings *out, uf_error *err) {
    int nv = adj->n;
    memset(out, 0, sizeof *out);
    int *stamp = malloc(sizeof *stamp * (size_t)nv), *depth = malloc(sizeof *depth * (size_t)nv);
    long cap = 16L * nv + 16, len = 0;
    out->ptr = malloc(sizeof *out->ptr * ((size_t)nv + 1));
    out->idx = malloc(sizeof *out->idx * (size_t)cap);
    if (!stamp || !depth || !out->ptr || !out->idx) goto oom;
    out->n = nv;
    for (int i = 0; i < nv; i++) stamp[i] = -1;
    out->ptr[0] = 0;
    for (int i = 0; i < nv; i++) {
        if (len + nv > cap) { /* room for a whole ring, worst case */
            long nc = 2 * cap > len + nv ? 2 * cap : len + nv;
            int *ni = realloc(out->idx, sizeof *ni * (size_t)nc);
            if (!ni) goto oom;
            out->idx = ni, cap = nc;
        }
        int *q = out->idx + len, head = 0, tail = 0;
        q[tail] = i, depth[tail++] = 0, stamp[i] = i;
        while (head < tail) {
            int x = q[head], dx = depth[head++];
            if (dx >= k) continue;
            for (int e = adj->p[x]; e < adj->p[x + 1]; e++) {
                int y = adj->i[e];
                if (stamp[y] != i) stamp[y] = i, q[tail] = y, depth[tail++] = dx + 1;
            }
        }
        len += tail;
        out->ptr[i + 1] = len;
    }
    free(stamp), free(depth);
    return 0;
oom:
    free(stamp), free(depth);
    geo_krings_free(out);
    return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the %d-rings of %d vertices", k, nv);
}

/* Positions and normals interleaved per vertex, (x, n_x), (y, n_y), (z, n_z): one ring member
 * is three aligned loads. */
typedef struct vnode {
    v2d xn, yn, zn;
} vnode;

/* The local frame at vertex i: e_z = n, e_x towards the projection of neighbour q onto the
 * tangent plane, e_y = n × e_x.  Returns |P(q) − v_i|, the length the power-of-two scale
 * is taken from. */
static double tangent_frame(const vnode *P, int i, int q, double ex[3], double ey[3]) {
    const vnode *a = P + i, *b = P + q;
    double vi[3] = {a->xn[0], a->yn[0], a->zn[0]}, n[3] = {a->xn[1], a->yn[1], a->zn[1]};
    double vq[3] = {b->xn[0], b->yn[0], b->zn[0]}, t[3], dn = 0, len = 0;
    for (int d = 0; d < 3; d++) t[d] = vq[d] - vi[d], dn += t[d] * n[d];
    for (int d = 0; d < 3; d++) ex[d] = t[d] - dn * n[d], len += ex[d] * ex[d];
    len = sqrt(len);
    for (int d = 0; d < 3; d++) ex[d] /= len;
    geo_vec3_cross(n, ex, ey);
    double ly = geo_vec3_norm(ey);
    for (int d = 0; d < 3; d++) ey[d] /= ly;
    return len;
}

/* Offsets r = p_k − v_i of ring[1..tail) (ring[0] = i, the zero row, is left out) into
 * r0, r1, r2 and w = r·n, in ring order, padded with zero rows to a multiple of 4.  With the
 * projection-plane check (≥ 6 members whose normal faces n, counting i, and fewer than all),
 * only those members are kept.  Returns the number of rows written. */
static int ring_offsets(const vnode *P, const int *ring, int tail, double *r0, double *r1, double *r2, double *w,
                        unsigned char *away) {
    const vnode *c = P + ring[0];
    const double n0 = c->xn[1], n1 = c->yn[1], n2 = c->zn[1];
    const v2d c0 = {c->xn[0], 0}, c1 = {c->yn[0], 0}, c2 = {c->zn[0], 0};
    const v2d m0 = {n0, n0}, m1 = {n1, n1}, m2 = {n2, n2};
    int back = !(n0 * n0 + n1 * n1 + n2 * n2 > 0), m = tail - 1;
    for (int k = 1; k < tail; k++) {
        const vnode *p = P + ring[k];
        v2d q0 = p->xn - c0, q1 = p->yn - c1, q2 = p->zn - c2; /* (r_d, n_k,d) */
        v2d wd = q0 * m0 + q1 * m1 + q2 * m2;                  /* (w = r·n, n_k·n) */
        r0[k - 1] = q0[0], r1[k - 1] = q1[0], r2[k - 1] = q2[0], w[k - 1] = wd[0];
        away[k - 1] = !(wd[1] > 0);
        back += away[k - 1];
    }
    int keep = tail - back;
    if (keep >= 6 && keep < tail) {
        int o = 0;
        for (int k = 0; k < m; k++) /* branch-free: always copy, advance only past kept rows */
            r0[o] = r0[k], r1[o] = r1[k], r2[o] = r2[k], w[o] = w[k], o += !away[k];
        m = o;
    }
    for (; m % 4; m++) r0[m] = r1[m] = r2[m] = w[m] = 0; /* zero rows add exactly nothing */
    return m;
}

/* (by pointer: passing AVX vectors by value would change the ABI between the two clones) */
static inline double hsum(const v4d *x) {
    return ((*x)[0] + (*x)[1]) + ((*x)[2] + (*x)[3]);
}

/* The local coordinates u = r·e_x/s, v = r·e_y/s (f = e_x/s, e_y/s: exact, s being a power
 * of two), written over r0, r1; then the 17 sums over the m rows (m a multiple of 4), four
 * rows per register: lane j sums the rows ≡ j (mod 4), then (l0 + l1) + (l2 + l3).  Loops
 * of 9 and 8 sums keep every accumulator in a register. */
RING_SUMS_CLONES
static void ring_sums(double *u, double *v, const double *r2, const double *w, int m, const double f[6],
                      quad_acc *acc) {
    const v4d ex0 = {f[0], f[0], f[0], f[0]}, ex1 = {f[1], f[1], f[1], f[1]}, ex2 = {f[2], f[2], f[2], f[2]};
    const v4d ey0 = {f[3], f[3], f[3], f[3]}, ey1 = {f[4], f[4], f[4], f[4]}, ey2 = {f[5], f[5], f[5], f[5]};
    for (int k = 0; k < m; k += 4) {
        v4d R0, R1, R2;
        memcpy(&R0, u + k, sizeof R0), memcpy(&R1, v + k, sizeof R1), memcpy(&R2, r2 + k, sizeof R2);
        v4d U = R0 * ex0 + R1 * ex1 + R2 * ex2, V = R0 * ey0 + R1 * ey1 + R2 * ey2;
        memcpy(u + k, &U, sizeof U), memcpy(v + k, &V, sizeof V);
    }
    const v4d z = {0, 0, 0, 0};
    v4d a4 = z, a31 = z, a22 = z, a13 = z, a04 = z, a3 = z, a21 = z, a12 = z, a03 = z;
    for (int k = 0; k < m; k += 4) {
        v4d U, V;
        memcpy(&U, u + k, sizeof U), memcpy(&V, v + k, sizeof V);
        v4d UU = U * U, VV = V * V, UV = U * V;
        a4 += UU * UU, a31 += UU * UV, a22 += UU * VV, a13 += UV * VV, a04 += VV * VV;
        a3 += UU * U, a21 += UU * V, a12 += U * VV, a03 += VV * V;
    }
    v4d b2 = z, b11 = z, b02 = z, w2 = z, w11 = z, w02 = z, w1 = z, w01 = z;
    for (int k = 0; k < m; k += 4) {
        v4d U, V, W;
        memcpy(&U, u + k, sizeof U), memcpy(&V, v + k, sizeof V), memcpy(&W, w + k, sizeof W);
        v4d UU = U * U, VV = V * V, UV = U * V;
        b2 += UU, b11 += UV, b02 += VV;
        w2 += W * UU, w11 += W * UV, w02 += W * VV, w1 += W * U, w01 += W * V;
    }
    *acc = (quad_acc){.u4 = hsum(&a4), .u3v = hsum(&a31), .u2v2 = hsum(&a22), .uv3 = hsum(&a13), .v4 = hsum(&a04),
                      .u3 = hsum(&a3), .u2v = hsum(&a21), .uv2 = hsum(&a12), .v3 = hsum(&a03),
                      .u2 = hsum(&b2), .uv = hsum(&b11), .v2 = hsum(&b02),
                      .wu2 = hsum(&w2), .wuv = hsum(&w11), .wv2 = hsum(&w02), .wu = hsum(&w1), .wv = hsum(&w01)};
}

/* h at vertex i; buf holds 4·cap doubles and cap bytes, cap ≥ tail + 3 */
static double vertex_mean_curvature(const vnode *P, const int *ring, int tail, int q, double *buf, int cap) {
    if (tail < 6 || q < 0) return NAN;
    double ex[3], ey[3];
    double len = tangent_frame(P, ring[0], q, ex, ey);
    double s = len > 0 && isfinite(len) ? ldexp(1.0, ilogb(len) + 2) : 1.0, is = 1.0 / s;
    double f[6] = {ex[0] * is, ex[1] * is, ex[2] * is, ey[0] * is, ey[1] * is, ey[2] * is};
    size_t c = (size_t)cap;
    double *u = buf, *v = buf + c, *r2 = buf + 2 * c, *w = buf + 3 * c;
    int m = ring_offsets(P, ring, tail, u, v, r2, w, (unsigned char *)(buf + 4 * c));
    quad_acc acc;
    ring_sums(u, v, r2, w, m, f, &acc);
    double coef[5];
    return fit_quadric(&acc, s, coef) ? NAN : mean_from_quadric(coef);
}

/* Vertices in parallel when built with OpenMP, with one scratch buffer per thread; each h[i]
 * is computed by one thread from shared read-only data, so h is bit-identical for any
 * thread count. */
int geo_mean_curvature_quadric(const double *V, int nv, const int32_t *F, int nf,
                               const geo_csc *adj, const geo_krings *rings, double *h,
                               uf_error *err) {
    long big = 0;
    for (int i = 0; i < nv; i++) big = rings->ptr[i + 1] - rings->ptr[i] > big ? rings->ptr[i + 1] - rings->ptr[i] : big;
    int cap = (int)((big + 7) / 8 * 8); /* ≥ tail + 3, and 4 rows keep 32-byte alignment */
    size_t bufsize = sizeof(double) * 4 * (size_t)cap + (size_t)cap;
    double *N = malloc(sizeof *N * 3 * (size_t)nv);
    vnode *P = malloc(sizeof *P * (size_t)nv);
    int failed = 0;
    if (!N || !P) {
        free(N), free(P);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature of %d vertices", nv);
    }
    geo_vertex_normals(V, nv, F, nf, N);
    for (int i = 0; i < nv; i++) {
        const double *x = V + 3 * (size_t)i, *n = N + 3 * (size_t)i;
        P[i] = (vnode){{x[0], n[0]}, {x[1], n[1]}, {x[2], n[2]}};
    }
    free(N);
#ifdef _OPENMP
#pragma omp parallel if (nv > 512)
#endif
    {
        double *buf = malloc(bufsize);
        if (!buf) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 256)
#endif
        for (int i = 0; i < nv; i++) {
            int q = -1; /* the lowest-index neighbour */
            for (int k = adj->p[i]; k < adj->p[i + 1]; k++)
                if (adj->i[k] != i) {
                    q = adj->i[k];
                    break;
                }
            int tail = (int)(rings->ptr[i + 1] - rings->ptr[i]);
            h[i] = buf ? vertex_mean_curvature(P, rings->idx + rings->ptr[i], tail, q, buf, cap) : NAN;
        }
        free(buf);
    }
    free(P);
    if (failed) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature of %d vertices", nv);
    return 0;
}

double geo_nanmean_abs(const double *x, int n) {
    double s = 0;
    int c = 0;
    for (int i = 0; i < n; i++)
        if (!isnan(x[i])) s += fabs(x[i]), c++;
    return c ? s / c : NAN;
}

double geo_nanmax_abs(const double *x, int n) {
    double m = NAN;
    for (int i = 0; i < n; i++)
        if (!isnan(x[i]) && (isnan(m) || fabs(x[i]) > m)) m = fabs(x[i]);
    return m;
}
