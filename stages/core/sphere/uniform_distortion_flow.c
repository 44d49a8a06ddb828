/* stages/core/sphere/uniform_distortion_flow.c: the uniform-distortion sphere relaxation, the
 * area flow's iteration with the per-face target fraction nanmean_f(dblA_f/A) of the
 * input sphere (= 2/m up to rounding; computed as the reference does).
 */
#include "stages/core/sphere/uniform_distortion_flow.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/base/face_measures.h"

int geo_uniform_distortion_flow(const double *Vs, int nv, const int32_t *F, int nf,
                                const geo_adf_opts *o, geo_adf_result *out, uf_error *err) {
    if (nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces");
    for (int k = 0; k < 3 * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %d has vertex index %d out of range", k / 3, F[k]);
    double *r = malloc(sizeof *r * (size_t)nf), A = 0, mean = 0;
    if (!r) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf);
    int n = 0;
    geo_doublearea_cross(Vs, F, nf, r);
    for (int f = 0; f < nf; f++)
        if (!isnan(r[f])) A += r[f];
    A *= 0.5;
    for (int f = 0; f < nf; f++)
        if (!isnan(r[f] / A)) mean += r[f] / A, n++;
    mean = n ? mean / n : NAN;
    for (int f = 0; f < nf; f++) r[f] = mean;
    int rc = geo_distortion_flow(Vs, nv, F, nf, r, o, out, err);
    free(r);
    return rc;
}
