/* stages/core/base/face_measures.c: per-face doubled areas, triangle quality and the surface
 * centroid (see face_measures.h). */
#include "stages/core/base/face_measures.h"

#include <math.h>
#include <stddef.h>

#include "stages/core/base/vec3.h"

void geo_doublearea(const double *V, const int32_t *F, int nf, double *A2) {
    for (int f = 0; f < nf; f++) {
        const double *v0 = V + 3 * F[3 * f], *v1 = V + 3 * F[3 * f + 1], *v2 = V + 3 * F[3 * f + 2];
        double r[3], s[3], sum = 0.0;
        for (int d = 0; d < 3; d++) r[d] = v0[d] - v2[d], s[d] = v1[d] - v2[d];
        for (int d = 0; d < 3; d++) {
            double c = r[d] * s[(d + 1) % 3] - r[(d + 1) % 3] * s[d];
            sum += c * c;
        }
        A2[f] = sqrt(sum);
    }
}

void geo_doublearea_cross(const double *V, const int32_t *F, int nf, double *A2) {
    for (int f = 0; f < nf; f++) {
        const double *p0 = V + 3 * (size_t)F[3 * f], *p1 = V + 3 * (size_t)F[3 * f + 1], *p2 = V + 3 * (size_t)F[3 * f + 2];
        double a[3], b[3], x[3];
        for (int d = 0; d < 3; d++) a[d] = p1[d] - p0[d], b[d] = p2[d] - p0[d];
        geo_vec3_cross(a, b, x);
        A2[f] = geo_vec3_norm(x);
    }
}

double geo_doublearea_heron(double l0, double l1, double l2) {
    double a = l0, b = l1, c = l2, t;
    if (a < b) t = a, a = b, b = t;
    if (b < c) t = b, b = c, c = t;
    if (a < b) t = a, a = b, b = t;
    double arg = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    double A2 = 2.0 * 0.25 * sqrt(arg);
    return isnan(A2) ? 0.0 : A2;
}

static double edge_len(const double *a, const double *b) {
    double x = b[0] - a[0], y = b[1] - a[1], z = b[2] - a[2];
    return sqrt(x * x + y * y + z * z);
}

/* r_in = A/s, R = abc/(4A), A² = s(s−a)(s−b)(s−c)  ⇒  2 r_in/R = 8(s−a)(s−b)(s−c)/(abc) */
void geo_triangle_quality(const double *V, const int32_t *F, int nf, double *q) {
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * (size_t)f;
        double a = edge_len(V + 3 * (size_t)t[1], V + 3 * (size_t)t[2]);
        double b = edge_len(V + 3 * (size_t)t[2], V + 3 * (size_t)t[0]);
        double c = edge_len(V + 3 * (size_t)t[0], V + 3 * (size_t)t[1]);
        double s = 0.5 * (a + b + c), abc = a * b * c;
        double x = abc > 0 ? 8 * (s - a) * (s - b) * (s - c) / abc : 0;
        q[f] = x > 0 ? x : 0;
    }
}

/* c = Σ_f dblA_f·b_f / Σ_f dblA_f (the ½ cancels); a face whose term is NaN is skipped, as
 * nansum does. */
void geo_surface_centroid(const double *V, const int32_t *F, int nf, double c[3]) {
    double s[3] = {0, 0, 0}, w = 0;
    for (int f = 0; f < nf; f++) {
        const double *p0 = V + 3 * (size_t)F[3 * f], *p1 = V + 3 * (size_t)F[3 * f + 1], *p2 = V + 3 * (size_t)F[3 * f + 2];
        double r[3], q[3], x[3];
        for (int d = 0; d < 3; d++) r[d] = p0[d] - p2[d], q[d] = p1[d] - p2[d];
        geo_vec3_cross(r, q, x);
        double a = geo_vec3_norm(x);
        if (!isnan(a)) w += a;
        for (int d = 0; d < 3; d++) {
            double t = a * (p0[d] + p1[d] + p2[d]) / 3.0;
            if (!isnan(t)) s[d] += t;
        }
    }
    for (int d = 0; d < 3; d++) c[d] = s[d] / w;
}
