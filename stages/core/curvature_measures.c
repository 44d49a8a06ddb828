/* stages/core/curvature_measures.c: angle-defect Gaussian curvature and quadric-fit mean
 * curvature, the curves u-Unwrap3D's cMCF logs per iteration.
 *
 * The quadric fit follows the maths of Rusinkiewicz-style local fitting as libigl's
 * CurvatureCalculator sets it up (reference step0-1 §6): k-ring by BFS, a tangent frame
 * from the vertex normal and the lowest-index neighbour, a least-squares fit
 * w = a u² + b uv + c v² + d u + e v, and the shape operator from the fundamental forms.
 * Only the trace of the shape operator is needed: h = −½ tr(m).
 */
#include "stages/core/curvature_measures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double kPi = 3.1415926535897932384626433832795;

/* angle at y between x and z: 2·atan(|û−ŵ| / |û+ŵ|) */
static double corner_angle(const double *x, const double *y, const double *z) {
    double u[3], w[3], nu = 0, nw = 0;
    for (int d = 0; d < 3; d++) u[d] = x[d] - y[d], w[d] = z[d] - y[d];
    for (int d = 0; d < 3; d++) nu += u[d] * u[d], nw += w[d] * w[d];
    nu = sqrt(nu), nw = sqrt(nw);
    double dm = 0, dp = 0;
    for (int d = 0; d < 3; d++) {
        double a = u[d] / nu, b = w[d] / nw;
        dm += (a - b) * (a - b), dp += (a + b) * (a + b);
    }
    return 2.0 * atan(sqrt(dm) / sqrt(dp));
}

void geo_gaussian_curvature(const double *V, int nv, const int32_t *F, int nf, double *K) {
    for (int i = 0; i < nv; i++) K[i] = 2.0 * kPi;
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        for (int c = 0; c < 3; c++)
            K[t[c]] -= corner_angle(V + 3 * t[(c + 1) % 3], V + 3 * t[c], V + 3 * t[(c + 2) % 3]);
    }
}

void geo_vertex_normals(const double *V, int nv, const int32_t *F, int nf, double *N) {
    memset(N, 0, sizeof *N * 3 * (size_t)nv);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
        double e1[3], e2[3], n[3];
        for (int d = 0; d < 3; d++) e1[d] = b[d] - a[d], e2[d] = c[d] - a[d];
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double r = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (r == 0.0) continue;
        /* weight: the projected doubled area (libigl doublearea), r = v0−v2, s = v1−v2 */
        double rr[3], ss[3], A2 = 0;
        for (int d = 0; d < 3; d++) rr[d] = a[d] - c[d], ss[d] = b[d] - c[d];
        for (int d = 0; d < 3; d++) {
            double q = rr[d] * ss[(d + 1) % 3] - rr[(d + 1) % 3] * ss[d];
            A2 += q * q;
        }
        A2 = sqrt(A2);
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) N[3 * t[k] + d] += A2 * (n[d] / r);
    }
    for (int i = 0; i < nv; i++) {
        double *n = N + 3 * i, z = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (z > 0) {
            z = sqrt(z);
            n[0] /= z, n[1] /= z, n[2] /= z;
        }
    }
}

/* Least-squares normal equations for the quadric w = a u² + b uv + c v² + d u + e v, in
 * coordinates scaled by 1/s (s ≈ the ring's radius) so that AᵀA is well conditioned; AᵀA
 * needs only the 12 monomials u⁴ … v², Aᵀw five more (the 17 sums of `acc`). */
typedef struct quad_acc {
    double u4, u3v, u2v2, uv3, v4, u3, u2v, uv2, v3, u2, uv, v2, wu2, wuv, wv2, wu, wv;
} quad_acc;

static void acc_add(quad_acc *q, double u, double v, double w) {
    double uu = u * u, uvp = u * v, vv = v * v;
    q->u4 += uu * uu, q->u3v += uu * uvp, q->u2v2 += uu * vv, q->uv3 += uvp * vv, q->v4 += vv * vv;
    q->u3 += uu * u, q->u2v += uu * v, q->uv2 += u * vv, q->v3 += vv * v;
    q->u2 += uu, q->uv += uvp, q->v2 += vv;
    q->wu2 += w * uu, q->wuv += w * uvp, q->wv2 += w * vv, q->wu += w * u, q->wv += w * v;
}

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

int geo_mean_curvature_quadric(const double *V, int nv, const int32_t *F, int nf,
                               const geo_csc *adj, const geo_krings *rings, double *h,
                               uf_error *err) {
    double *N = malloc(sizeof *N * 3 * (size_t)nv);
    if (!N) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature of %d vertices", nv);
    geo_vertex_normals(V, nv, F, nf, N);
    for (int i = 0; i < nv; i++) {
        const int *ring = rings->idx + rings->ptr[i];
        int tail = (int)(rings->ptr[i + 1] - rings->ptr[i]);
        if (tail < 6) {
            h[i] = NAN;
            continue;
        }
        const double *n = N + 3 * i, *vi = V + 3 * i;
        /* pass 1: the projection-plane check (keep members whose normal faces n, if ≥ 6
         * and fewer than all) and the ring's radius for scaling */
        int keep = 0;
        double r2max = 0;
        for (int k = 0; k < tail; k++) {
            const double *nk = N + 3 * ring[k], *p = V + 3 * ring[k];
            keep += nk[0] * n[0] + nk[1] * n[1] + nk[2] * n[2] > 0;
            double dx = p[0] - vi[0], dy = p[1] - vi[1], dz = p[2] - vi[2];
            r2max = fmax(r2max, dx * dx + dy * dy + dz * dz);
        }
        int filter = keep >= 6 && keep < tail;
        /* frame: e_x towards the projection of the lowest-index neighbour, e_y = n × e_x */
        int q = -1;
        for (int k = adj->p[i]; k < adj->p[i + 1]; k++)
            if (adj->i[k] != i) {
                q = adj->i[k];
                break;
            }
        double ex[3], ey[3], t[3], dn = 0, len = 0;
        for (int d = 0; d < 3; d++) t[d] = V[3 * q + d] - vi[d], dn += t[d] * n[d];
        for (int d = 0; d < 3; d++) ex[d] = t[d] - dn * n[d], len += ex[d] * ex[d];
        len = sqrt(len);
        for (int d = 0; d < 3; d++) ex[d] /= len;
        ey[0] = n[1] * ex[2] - n[2] * ex[1];
        ey[1] = n[2] * ex[0] - n[0] * ex[2];
        ey[2] = n[0] * ex[1] - n[1] * ex[0];
        len = sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]);
        for (int d = 0; d < 3; d++) ey[d] /= len;
        /* pass 2: local coordinates, accumulated straight into the normal equations */
        double s = sqrt(r2max), is = s > 0 ? 1.0 / s : 0.0;
        quad_acc acc;
        memset(&acc, 0, sizeof acc);
        for (int k = 0; k < tail; k++) {
            const double *p = V + 3 * ring[k];
            if (filter) {
                const double *nk = N + 3 * ring[k];
                if (!(nk[0] * n[0] + nk[1] * n[1] + nk[2] * n[2] > 0)) continue;
            }
            double r0 = p[0] - vi[0], r1 = p[1] - vi[1], r2 = p[2] - vi[2];
            double u = (r0 * ex[0] + r1 * ex[1] + r2 * ex[2]) * is;
            double v = (r0 * ey[0] + r1 * ey[1] + r2 * ey[2]) * is;
            acc_add(&acc, u, v, r0 * n[0] + r1 * n[1] + r2 * n[2]);
        }
        double coef[5];
        h[i] = s > 0 && !fit_quadric(&acc, s, coef) ? mean_from_quadric(coef) : NAN;
    }
    free(N);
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
