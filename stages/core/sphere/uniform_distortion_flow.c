/* stages/core/sphere/uniform_distortion_flow.c: the uniform-distortion sphere relaxation, the
 * area flow's iteration with the per-face target fraction nanmean_f(dblA_f/A) of the
 * input sphere (= 2/m up to rounding; computed as the reference does).
 */
#include "stages/core/sphere/uniform_distortion_flow.h"

#include <math.h>
#include <stdlib.h>

int geo_uniform_distortion_flow(const double *Vs, int nv, const int32_t *F, int nf,
                                const geo_adf_opts *o, geo_adf_result *out, uf_error *err) {
    if (nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces");
    for (int k = 0; k < 3 * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %d has vertex index %d out of range", k / 3, F[k]);
    double *r = malloc(sizeof *r * (size_t)nf), A = 0, mean = 0;
    if (!r) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf);
    int n = 0;
    for (int f = 0; f < nf; f++) {
        const double *p0 = Vs + 3 * (size_t)F[3 * f], *p1 = Vs + 3 * (size_t)F[3 * f + 1], *p2 = Vs + 3 * (size_t)F[3 * f + 2];
        double a[3], b[3];
        for (int d = 0; d < 3; d++) a[d] = p1[d] - p0[d], b[d] = p2[d] - p0[d];
        double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
        r[f] = sqrt(x * x + y * y + z * z);
        if (!isnan(r[f])) A += r[f];
    }
    A *= 0.5;
    for (int f = 0; f < nf; f++)
        if (!isnan(r[f] / A)) mean += r[f] / A, n++;
    mean = n ? mean / n : NAN;
    for (int f = 0; f < nf; f++) r[f] = mean;
    int rc = geo_distortion_flow(Vs, nv, F, nf, r, o, out, err);
    free(r);
    return rc;
}
