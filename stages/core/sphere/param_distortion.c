/* stages/core/sphere/param_distortion.c: quasi-conformal error, area distortion, MIPS and angle
 * distortion per face and summarised (see param_distortion.h).
 *
 * J in closed form: with the flat edge matrices E = [[a_x, b_x], [0, b_y]] of the two
 * triangles (columns: the flat p1−p0 and p2−p0), J = E2·E1⁻¹, the linear block of the
 * reference's homogeneous solve T = P2·P1⁻¹.  Its singular values (√ of the eigenvalues
 * of JᵀJ, which the reference takes with eigh) in the closed form for a 2×2 matrix.
 */
#include "stages/core/sphere/param_distortion.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"

void geo_param_distortion_free(geo_param_distortion *d) {
    if (!d) return;
    free(d->sigma1), free(d->sigma2), free(d->stretch), free(d->area_distortion);
    free(d->mips), free(d->area_mips), free(d->mips_plus), free(d->angle_distortion);
    memset(d, 0, sizeof *d);
}

/* Flat edge matrix (ax, bx, by) of face t, and its area |a×b|/2. */
static double flatten(const double *V, const int32_t *t, double s, double e[3]) {
    const double *p0 = V + 3 * (size_t)t[0], *p1 = V + 3 * (size_t)t[1], *p2 = V + 3 * (size_t)t[2];
    double a[3], b[3], x[3];
    for (int d = 0; d < 3; d++) a[d] = (p1[d] - p0[d]) * s, b[d] = (p2[d] - p0[d]) * s;
    geo_vec3_cross(a, b, x);
    double la = geo_vec3_norm(a), cr = geo_vec3_norm(x);
    e[0] = la, e[1] = geo_vec3_dot(a, b) / la, e[2] = cr / la;
    return 0.5 * cr;
}

/* σ1 ≥ σ2 of J = E2·E1⁻¹. */
static void singular_values(const double e1[3], const double e2[3], double *s1, double *s2) {
    /* E1⁻¹ = [[1/ax, −bx/(ax·by)], [0, 1/by]] */
    double i00 = 1 / e1[0], i01 = -e1[1] / (e1[0] * e1[2]), i11 = 1 / e1[2];
    double j00 = e2[0] * i00, j01 = e2[0] * i01 + e2[1] * i11, j10 = 0, j11 = e2[2] * i11;
    /* σ1,2 = (√((j00+j11)² + (j01−j10)²) ± √((j00−j11)² + (j01+j10)²))/2: no cancellation
     * when σ1 ≈ σ2, unlike the eigenvalues of JᵀJ from its trace and determinant */
    double e = hypot(j00 + j11, j01 - j10), f = hypot(j00 - j11, j01 + j10);
    *s1 = 0.5 * (e + f), *s2 = 0.5 * fabs(e - f);
}

static double total_area(const double *V, const int32_t *F, int nf) {
    double s = 0, e[3];
    for (int f = 0; f < nf; f++) {
        double a = flatten(V, F + 3 * f, 1.0, e);
        if (!isnan(a)) s += a;
    }
    return s;
}

/* cosines of the three corner angles of face t (corner k between the edges to the others) */
static void corner_cos(const double *V, const int32_t *t, double c[3]) {
    for (int k = 0; k < 3; k++) {
        const double *p = V + 3 * (size_t)t[k], *q = V + 3 * (size_t)t[(k + 1) % 3], *r = V + 3 * (size_t)t[(k + 2) % 3];
        double a[3], b[3], ab = 0, aa = 0, bb = 0;
        for (int d = 0; d < 3; d++) a[d] = q[d] - p[d], b[d] = r[d] - p[d], ab += a[d] * b[d], aa += a[d] * a[d], bb += b[d] * b[d];
        c[k] = ab / (sqrt(aa) * sqrt(bb));
    }
}

static int alloc_all(geo_param_distortion *d, int nf) {
    size_t m = (size_t)nf;
    d->nf = nf;
    d->sigma1 = malloc(m * sizeof(double)), d->sigma2 = malloc(m * sizeof(double));
    d->stretch = malloc(m * sizeof(double)), d->area_distortion = malloc(m * sizeof(double));
    d->mips = malloc(m * sizeof(double)), d->area_mips = malloc(m * sizeof(double));
    d->mips_plus = malloc(m * sizeof(double)), d->angle_distortion = malloc(3 * m * sizeof(double));
    return d->sigma1 && d->sigma2 && d->stretch && d->area_distortion && d->mips && d->area_mips && d->mips_plus &&
           d->angle_distortion;
}

int geo_param_distortion_measure(const double *V1, const double *V2, int nv, const int32_t *F, int nf,
                                 double theta, int norm_pts, geo_param_distortion *d, uf_error *err) {
    memset(d, 0, sizeof *d);
    if (nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the meshes have no faces");
    for (int k = 0; k < 3 * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %d has vertex index %d out of range", k / 3, F[k]);
    if (!alloc_all(d, nf)) {
        geo_param_distortion_free(d);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf);
    }
    double A1 = total_area(V1, F, nf), A2 = total_area(V2, F, nf);
    double n1 = norm_pts ? 1 / A1 : 1, n2 = norm_pts ? 1 / A2 : 1;
    double ws = 0, wm = 0, wa = 0, wp = 0, sa = 0, ang = 0, amax = 0;
    int na = 0, ng = 0;
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        double e1[3], e2[3], g1[3], g2[3], s1, s2, m1, m2;
        double a1 = flatten(V1, t, 1.0, e1), a2 = flatten(V2, t, 1.0, e2);
        singular_values(e1, e2, &d->sigma1[f], &d->sigma2[f]);
        d->stretch[f] = d->sigma1[f] / d->sigma2[f];
        d->area_distortion[f] = (a1 / A1) / (a2 / A2);
        flatten(V1, t, n1, g1), flatten(V2, t, n2, g2);
        singular_values(g1, g2, &s1, &s2);
        d->mips[f] = s1 / s2 + s2 / s1;
        d->area_mips[f] = d->mips[f] * pow(s1 * s2 + 1 / (s1 * s2), theta);
        d->mips_plus[f] = s1 / s2 + s1 * s2;
        double w = a1 / A1, q;
        if (!isnan(q = w * d->stretch[f])) ws += q;
        if (!isnan(q = w * d->mips[f])) wm += q;
        if (!isnan(q = w * d->area_mips[f])) wa += q;
        if (!isnan(q = w * d->mips_plus[f])) wp += q;
        if (!isnan(d->area_distortion[f])) sa += d->area_distortion[f], na++;
        corner_cos(V1, t, g1), corner_cos(V2, t, g2);
        for (int k = 0; k < 3; k++) {
            m1 = acos(g1[k]), m2 = acos(g2[k]);
            double delta = (m2 - m1) * 180.0 / M_PI;
            d->angle_distortion[3 * f + k] = delta;
            if (!isnan(delta)) ang += fabs(delta), amax = fmax(amax, fabs(delta)), ng++;
        }
    }
    d->mean_stretch = ws, d->mean_mips = wm, d->mean_area_mips = wa, d->mean_mips_plus = wp;
    d->mean_area_distortion = na ? sa / na : NAN;
    d->mean_abs_angle_distortion = ng ? ang / ng : NAN;
    d->max_abs_angle_distortion = ng ? amax : NAN;
    return 0;
}
