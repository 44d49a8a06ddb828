/* stages/core/spatial/barycentric.c: 'cross' barycentrics, corner interpolation, corner mode. */
#include "stages/core/spatial/barycentric.h"

#include <stddef.h>

#include "stages/core/base/vec3.h"

void geo_barycentric_cross(const double a[3], const double b[3], const double c[3], const double q[3], double lam[3]) {
    double e1[3], e2[3], w[3], n[3], t[3];
    for (int k = 0; k < 3; k++) e1[k] = b[k] - a[k], e2[k] = c[k] - a[k], w[k] = q[k] - a[k];
    geo_vec3_cross(e1, e2, n);
    double nn = geo_vec3_dot(n, n);
    geo_vec3_cross(e1, w, t);
    lam[2] = geo_vec3_dot(t, n) / nn;
    geo_vec3_cross(w, e2, t);
    lam[1] = geo_vec3_dot(t, n) / nn;
    lam[0] = 1 - lam[1] - lam[2];
}

void geo_interpolate_corners(const int32_t *F, const int32_t *tri, const double *lam, int n, const double *S, int D,
                             double *out) {
    for (int i = 0; i < n; i++) {
        const int32_t *f = F + 3 * (size_t)tri[i];
        const double *l = lam + 3 * (size_t)i;
        for (int d = 0; d < D; d++)
            out[(size_t)i * D + d] = l[0] * S[(size_t)f[0] * D + d] + l[1] * S[(size_t)f[1] * D + d] +
                                     l[2] * S[(size_t)f[2] * D + d];
    }
}

void geo_mode_corners(const int32_t *F, const int32_t *tri, int n, const double *S, int D, double *out) {
    for (int i = 0; i < n; i++) {
        const int32_t *f = F + 3 * (size_t)tri[i];
        for (int d = 0; d < D; d++) {
            double a = S[(size_t)f[0] * D + d], b = S[(size_t)f[1] * D + d], c = S[(size_t)f[2] * D + d], m;
            if (a == b || a == c) m = a;
            else if (b == c) m = b;
            else m = a < b ? (a < c ? a : c) : (b < c ? b : c);
            out[(size_t)i * D + d] = m;
        }
    }
}
