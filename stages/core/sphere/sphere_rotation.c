/* stages/core/sphere/sphere_rotation.c: weighted principal axes of a sphere mesh and their
 * application (see sphere_rotation.h for the steps).  The 3×3 eigenproblem goes to LAPACK's
 * dsyevd, as numpy.linalg.eigh does, to give the same eigenvector signs where possible. */
#include "stages/core/sphere/sphere_rotation.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "stages/core/base/eig3.h"
#include "stages/core/base/vec3.h"

static double det3(const double m[9]) {
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}

void geo_fix_improper_rotation(double E[9]) {
    if (!(det3(E) < 0)) return;
    for (int k = 0; k < 2; k++)
        if (!(E[k * 3 + k] >= 0))
            for (int r = 0; r < 3; r++) E[r * 3 + k] = -E[r * 3 + k];
    double a[3] = {E[0], E[3], E[6]}, b[3] = {E[1], E[4], E[7]};
    double c[3];
    geo_vec3_cross(a, b, c);
    double len = geo_vec3_norm(c) + 1e-12;
    for (int r = 0; r < 3; r++) E[r * 3 + 2] = c[r] / len;
}

int geo_sphere_rotation_optimize(const double *V, int nv, const int32_t *F, int nf,
                                 const double *w, const double *sigma, double R[9], int *extra,
                                 uf_error *err) {
    if (nf < 2) return UF_ERR(err, UF_EINVAL, NULL, "the rotation needs at least 2 faces, got %d", nf);
    /* pass 1: total double area, μ and Σ ω */
    double atot = 0, mu[3] = {0, 0, 0}, wsum = 0;
    for (int f = 0; f < nf; f++) {
        const double *p0 = V + 3 * (size_t)F[3 * f], *p1 = V + 3 * (size_t)F[3 * f + 1], *p2 = V + 3 * (size_t)F[3 * f + 2];
        double r[3], s[3], x[3];
        for (int d = 0; d < 3; d++) r[d] = p0[d] - p2[d], s[d] = p1[d] - p2[d];
        geo_vec3_cross(r, s, x);
        atot += geo_vec3_norm(x);
    }
    double sxx[3][3] = {{0}}, sq[3] = {0, 0, 0};
    /* per-face area fraction and weight, recomputed in each pass (cheap; keeps memory O(1)) */
    for (int pass = 0; pass < 3; pass++) {
        for (int f = 0; f < nf; f++) {
            const int32_t *t = F + 3 * f;
            const double *p0 = V + 3 * (size_t)t[0], *p1 = V + 3 * (size_t)t[1], *p2 = V + 3 * (size_t)t[2];
            double r[3], s[3], b[3], x[3];
            for (int d = 0; d < 3; d++) r[d] = p0[d] - p2[d], s[d] = p1[d] - p2[d], b[d] = (p0[d] + p1[d] + p2[d]) / 3.0;
            geo_vec3_cross(r, s, x);
            double af = geo_vec3_norm(x) / atot;
            double om = af * ((w[t[0]] + w[t[1]] + w[t[2]]) / 3.0);
            if (pass == 0) {
                for (int d = 0; d < 3; d++) mu[d] += b[d] * af;
                wsum += om;
            } else {
                double q[3];
                for (int d = 0; d < 3; d++) q[d] = (b[d] - mu[d]) * om / wsum;
                if (pass == 1) {
                    for (int d = 0; d < 3; d++) sq[d] += q[d];
                } else {
                    double qc[3];
                    for (int d = 0; d < 3; d++) qc[d] = q[d] - sq[d];
                    for (int a = 0; a < 3; a++)
                        for (int c = 0; c <= a; c++) sxx[a][c] += qc[a] * qc[c];
                }
            }
        }
        if (pass == 0) {
            for (int d = 0; d < 3; d++) mu[d] /= nf;
            if (!(wsum != 0) || !isfinite(wsum))
                return UF_ERR(err, UF_ENUMERIC, NULL,
                              "the weights sum to '%g' over the surface: no vertex carries weight, so there are no axes to align",
                              wsum);
        } else if (pass == 1) {
            for (int d = 0; d < 3; d++) sq[d] /= nf;
        }
    }
    double C[9];
    for (int a = 0; a < 3; a++)
        for (int c = 0; c <= a; c++) C[a * 3 + c] = C[c * 3 + a] = sxx[a][c] / (nf - 1);
    double lam[3], E[9], S[9];
    int rc = geo_symmetric_eig3(C, lam, E, err);
    if (rc) return rc;
    /* stable argsort by |λ| (ascending) */
    int ord[3] = {0, 1, 2};
    for (int i = 1; i < 3; i++)
        for (int j = i; j > 0 && fabs(lam[ord[j]]) < fabs(lam[ord[j - 1]]); j--) {
            int t = ord[j];
            ord[j] = ord[j - 1], ord[j - 1] = t;
        }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) S[r * 3 + c] = E[r * 3 + ord[c]];
    geo_sphere_rotation_from_axes(S, V, nv, sigma, R, extra);
    return 0;
}

void geo_sphere_rotation_from_axes(const double E[9], const double *V, int nv, const double *sigma,
                                   double R[9], int *extra) {
    double S[9];
    memcpy(S, E, sizeof S);
    geo_fix_improper_rotation(S);
    /* R = [c2 c1 c0]ᵀ: row k of R is column 2−k of S */
    for (int k = 0; k < 3; k++)
        for (int d = 0; d < 3; d++) R[k * 3 + d] = S[d * 3 + (2 - k)];
    double s = 0;
    for (int i = 0; i < nv; i++) {
        const double *p = V + 3 * (size_t)i;
        double x = R[0] * p[0] + R[1] * p[1] + R[2] * p[2], t = sigma[i] * x;
        if (!isnan(t)) s += t;
    }
    *extra = s < 0;
}

void geo_sphere_rotation_apply(const double *V, int nv, const double R[9], int extra,
                               double additional_rotation_angle_degrees, double *out) {
    double th = (extra ? (M_PI - M_PI / 2) : (0 - M_PI / 2)) + additional_rotation_angle_degrees / 180 * M_PI;
    double c = cos(th), s = sin(th);
    for (int i = 0; i < nv; i++) {
        const double *p = V + 3 * (size_t)i;
        double x = R[0] * p[0] + R[1] * p[1] + R[2] * p[2];
        double y = R[3] * p[0] + R[4] * p[1] + R[5] * p[2];
        double z = R[6] * p[0] + R[7] * p[1] + R[8] * p[2];
        out[3 * (size_t)i] = c * x - s * y;
        out[3 * (size_t)i + 1] = s * x + c * y;
        out[3 * (size_t)i + 2] = z;
    }
}
