/* stages/core/sphere/lloyd.c: Lloyd relaxation on a sphere (see lloyd.h). */
#include "stages/core/sphere/lloyd.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"

/* c_i: the unweighted mean of the barycentres of the faces around each vertex, accumulated
 * in face order; a vertex in no face gets its own position. */
static void dual_centroids(const double *V, int nv, const int32_t *F, int nf, double *C, int *count) {
    memset(C, 0, (size_t)nv * 3 * sizeof *C);
    memset(count, 0, (size_t)nv * sizeof *count);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * (size_t)f;
        double b[3];
        for (int d = 0; d < 3; d++) b[d] = (V[3 * (size_t)t[0] + d] + V[3 * (size_t)t[1] + d] + V[3 * (size_t)t[2] + d]) / 3.0;
        for (int k = 0; k < 3; k++) {
            for (int d = 0; d < 3; d++) C[3 * (size_t)t[k] + d] += b[d];
            count[t[k]]++;
        }
    }
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++)
            C[3 * (size_t)i + d] = count[i] ? C[3 * (size_t)i + d] / count[i] : V[3 * (size_t)i + d];
}

int geo_sphere_lloyd_relax(double *V, int nv, const int32_t *F, int nf, int n_iter, double omega, double radius,
                           uf_error *err) {
    if (nv < 0 || nf < 0 || n_iter < 0) return UF_ERR(err, UF_EINVAL, NULL, "negative size or iteration count");
    if (!isfinite(omega)) return UF_ERR(err, UF_EINVAL, NULL, "lloyd_omega must be finite, not %g", omega);
    if (!(radius > 0) || !isfinite(radius)) return UF_ERR(err, UF_EINVAL, NULL, "the sphere's radius must be > 0, not %g", radius);
    for (size_t k = 0; k < 3 * (size_t)nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %zu has vertex %d out of range", k / 3, F[k]);
    if (n_iter == 0 || nv == 0) return 0;
    double *C = malloc((size_t)nv * 3 * sizeof *C);
    int *count = malloc((size_t)nv * sizeof *count);
    if (!C || !count) {
        free(C);
        free(count);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the Lloyd relaxation of %d vertices", nv);
    }
    for (int it = 0; it < n_iter; it++) {
        dual_centroids(V, nv, F, nf, C, count);
        for (size_t k = 0; k < 3 * (size_t)nv; k++) V[k] += omega * (C[k] - V[k]);
        double g[3];
        geo_surface_centroid(V, F, nf, g); /* the reference's area-weighted centroid, nansum */
        for (int d = 0; d < 3; d++)
            if (!isfinite(g[d])) g[d] = 0.0; /* a surface of no area: nothing to recentre on */
        for (int i = 0; i < nv; i++) {
            double *p = V + 3 * (size_t)i;
            for (int d = 0; d < 3; d++) p[d] -= g[d];
            double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) + 1e-20;
            for (int d = 0; d < 3; d++) p[d] = radius * p[d] / r;
        }
    }
    free(C);
    free(count);
    return 0;
}
