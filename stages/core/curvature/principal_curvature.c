/* stages/core/curvature/principal_curvature.c: k-ring quadric fits and the principal curvatures.
 *
 * Each vertex is independent: a breadth-first search to `radius` rings with a per-thread
 * stamp array (no ring is stored, so memory stays O(nv) for any radius), the ring
 * members' offsets rotated into the local frame, the 15 + 5 sums of the least-squares
 * normal equations of the quadric, a minimum-norm solve, and the 2×2 shape operator.
 *
 * Maths (see the header): for members p_k with r_k = p_k − v_i, u_k = r_k·e_x,
 * v_k = r_k·e_y, w_k = r_k·n, the rows are (u², uv, v², u, v) and the right-hand side w.
 * With G = AᵀA and g = Aᵀw, the minimum-norm least-squares solution is x = Σ_λ>τ
 * (q_λ·g / λ) q_λ over the eigenpairs of G (Jacobi rotations; τ = 1e-12·λ_max, as the
 * normal equations carry an error of about ε·λ_max).  u, v are scaled by 1/s, s a power of
 * two near the ring's extent (exact), for conditioning; the coefficients are unscaled after.
 * The eigenvalues of the symmetric 2×2 shape matrix [[p, q], [q, t]] are
 * ½(p+t) ± √(¼(p−t)² + q²); κ = −eig.
 */
#include "stages/core/curvature/principal_curvature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"
#include "stages/core/curvature/curvature_measures.h"
#include "stages/core/sparse/laplacian.h"

/* Symmetric 5×5 eigen-decomposition by cyclic Jacobi: on return A's diagonal holds the
 * eigenvalues and the columns of Q the eigenvectors. */
static void jacobi5(double A[5][5], double Q[5][5]) {
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) Q[i][j] = i == j;
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0, diag = 0;
        for (int i = 0; i < 5; i++) {
            diag += A[i][i] * A[i][i];
            for (int j = i + 1; j < 5; j++) off += A[i][j] * A[i][j];
        }
        if (off <= 1e-34 * diag) return;
        for (int p = 0; p < 4; p++)
            for (int q = p + 1; q < 5; q++) {
                if (A[p][q] == 0) continue;
                double th = (A[q][q] - A[p][p]) / (2 * A[p][q]);
                double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 5; k++) { /* A ← Jᵀ A J */
                    double akp = A[k][p], akq = A[k][q];
                    A[k][p] = c * akp - s * akq, A[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 5; k++) {
                    double apk = A[p][k], aqk = A[q][k];
                    A[p][k] = c * apk - s * aqk, A[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 5; k++) {
                    double qkp = Q[k][p], qkq = Q[k][q];
                    Q[k][p] = c * qkp - s * qkq, Q[k][q] = s * qkp + c * qkq;
                }
            }
    }
}

/* Minimum-norm solution x of G x = g (G the 5×5 normal matrix, symmetric PSD). */
static void solve_min_norm(double G[5][5], const double g[5], double x[5]) {
    double Q[5][5], lmax = 0;
    jacobi5(G, Q);
    for (int k = 0; k < 5; k++) lmax = fmax(lmax, G[k][k]);
    for (int j = 0; j < 5; j++) x[j] = 0;
    for (int k = 0; k < 5; k++) {
        double lam = G[k][k];
        if (!(lam > 1e-12 * lmax)) continue;
        double c = 0;
        for (int j = 0; j < 5; j++) c += Q[j][k] * g[j];
        c /= lam;
        for (int j = 0; j < 5; j++) x[j] += c * Q[j][k];
    }
}

/* κ1 ≥ κ2 from the quadric (a, b, c, d, e) as in the header. */
static void curvatures_from_quadric(const double q[5], double *k1, double *k2) {
    double a = q[0], b = q[1], c = q[2], d = q[3], e = q[4];
    double E = 1 + d * d, Fm = d * e, G = 1 + e * e;
    double nu = 1.0 / sqrt(d * d + e * e + 1.0);
    double L = 2 * a * nu, M = b * nu, N = 2 * c * nu, det = E * G - Fm * Fm;
    double p = (L * G - M * Fm) / det, off = (M * E - L * Fm) / det, t = (N * E - M * Fm) / det;
    double mid = 0.5 * (p + t), rad = sqrt(0.25 * (p - t) * (p - t) + off * off);
    *k1 = -(mid - rad), *k2 = -(mid + rad);
}

typedef struct scratch {
    int *stamp, *queue, *depth;
} scratch;

/* κ at vertex i; returns 0 into k1, k2 for a ring of < 6 vertices or a non-finite result */
static void vertex_curvature(const double *V, const double *N, const geo_csc *adj, int radius, int i, scratch *w,
                             double *k1, double *k2) {
    *k1 = *k2 = 0;
    int head = 0, tail = 0;
    w->queue[tail] = i, w->depth[tail++] = 0, w->stamp[i] = i;
    while (head < tail) {
        int x = w->queue[head], dx = w->depth[head++];
        if (dx >= radius) continue;
        for (int e = adj->p[x]; e < adj->p[x + 1]; e++) {
            int y = adj->i[e];
            if (w->stamp[y] != i) w->stamp[y] = i, w->queue[tail] = y, w->depth[tail++] = dx + 1;
        }
    }
    int q = -1; /* the lowest-index neighbour (the pattern's column is ascending) */
    for (int e = adj->p[i]; e < adj->p[i + 1]; e++)
        if (adj->i[e] != i) { q = adj->i[e]; break; }
    if (tail < 6 || q < 0) return;
    const double *n = N + 3 * (size_t)i, *vi = V + 3 * (size_t)i;
    /* projection-plane check: members facing n (depth[] reused as the keep mark) */
    int keep = 0;
    for (int k = 0; k < tail; k++) {
        const double *nk = N + 3 * (size_t)w->queue[k];
        w->depth[k] = nk[0] * n[0] + nk[1] * n[1] + nk[2] * n[2] > 0;
        keep += w->depth[k];
    }
    int use_all = !(keep >= 6 && keep < tail);
    double ex[3], ey[3], r[3], dn = 0, len = 0;
    for (int d = 0; d < 3; d++) r[d] = V[3 * (size_t)q + d] - vi[d], dn += r[d] * n[d];
    for (int d = 0; d < 3; d++) ex[d] = r[d] - dn * n[d], len += ex[d] * ex[d];
    len = sqrt(len);
    if (!(len > 0)) return;
    for (int d = 0; d < 3; d++) ex[d] /= len;
    geo_vec3_cross(n, ex, ey);
    double ly = geo_vec3_norm(ey);
    for (int d = 0; d < 3; d++) ey[d] /= ly;
    double s = ldexp(1.0, ilogb(len * radius)), is = 1.0 / s;
    double S4[5] = {0}, S3[4] = {0}, S2[3] = {0}, W[5] = {0}; /* u⁴..v⁴, u³..v³, u²,uv,v², rhs */
    for (int k = 0; k < tail; k++) {
        if (!use_all && !w->depth[k]) continue;
        const double *p = V + 3 * (size_t)w->queue[k];
        double rx = p[0] - vi[0], ry = p[1] - vi[1], rz = p[2] - vi[2];
        double u = (rx * ex[0] + ry * ex[1] + rz * ex[2]) * is, v = (rx * ey[0] + ry * ey[1] + rz * ey[2]) * is;
        double h = rx * n[0] + ry * n[1] + rz * n[2];
        double uu = u * u, uv = u * v, vv = v * v;
        S4[0] += uu * uu, S4[1] += uu * uv, S4[2] += uu * vv, S4[3] += uv * vv, S4[4] += vv * vv;
        S3[0] += uu * u, S3[1] += uu * v, S3[2] += u * vv, S3[3] += vv * v;
        S2[0] += uu, S2[1] += uv, S2[2] += vv;
        W[0] += h * uu, W[1] += h * uv, W[2] += h * vv, W[3] += h * u, W[4] += h * v;
    }
    /* columns (u², uv, v², u, v) */
    double G[5][5] = {{S4[0], S4[1], S4[2], S3[0], S3[1]}, {S4[1], S4[2], S4[3], S3[1], S3[2]},
                      {S4[2], S4[3], S4[4], S3[2], S3[3]}, {S3[0], S3[1], S3[2], S2[0], S2[1]},
                      {S3[1], S3[2], S3[3], S2[1], S2[2]}};
    double x[5];
    solve_min_norm(G, W, x);
    x[0] *= is * is, x[1] *= is * is, x[2] *= is * is, x[3] *= is, x[4] *= is;
    double a1, a2;
    curvatures_from_quadric(x, &a1, &a2);
    if (isfinite(a1) && isfinite(a2)) *k1 = a1, *k2 = a2;
}

int geo_principal_curvature(const double *V, int nv, const int32_t *F, int nf, int radius, double *k1,
                            double *k2, uf_error *err) {
    if (radius < 2) radius = 2;
    geo_csc adj = {0};
    int rc = geo_laplacian_pattern(nv, F, nf, &adj, err);
    if (rc) return rc;
    double *N = malloc(sizeof *N * 3 * ((size_t)nv + 1));
    if (!N) {
        geo_csc_free(&adj);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the normals of %d vertices", nv);
    }
    geo_vertex_normals(V, nv, F, nf, N);
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel if (nv > 256)
#endif
    {
        scratch w = {malloc(sizeof(int) * ((size_t)nv + 1)), malloc(sizeof(int) * ((size_t)nv + 1)),
                     malloc(sizeof(int) * ((size_t)nv + 1))};
        int ok = w.stamp && w.queue && w.depth;
        if (ok)
            for (int i = 0; i < nv; i++) w.stamp[i] = -1;
        else {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 128)
#endif
        for (int i = 0; i < nv; i++) {
            if (ok) vertex_curvature(V, N, &adj, radius, i, &w, k1 + i, k2 + i);
            else k1[i] = k2[i] = 0;
        }
        free(w.stamp), free(w.queue), free(w.depth);
    }
    free(N);
    geo_csc_free(&adj);
    if (failed) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the %d-rings of %d vertices", radius, nv);
    return 0;
}
