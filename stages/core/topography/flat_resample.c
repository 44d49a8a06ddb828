/* stages/core/topography/flat_resample.c: closest-point resampling of vertex data on the (u, v)
 * grid at the flat sheet's mean depth (see flat_resample.h). */
#include "stages/core/topography/flat_resample.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/spatial/barycentric.h"
#include "stages/core/spatial/triangle_bvh.h"
#include "stages/core/topography/np_sum.h"

int geo_topo_flat_resample(const double *V, int nv, const int32_t *F, int nf, const double *S, int D, int M, int N,
                           double *out, double *level, uf_error *err) {
    if (nv < 3 || nf < 1 || D < 1 || M < 1 || N < 1)
        return UF_ERR(err, UF_EINVAL, NULL, "resampling needs a mesh, vertex data and a grid (%d vertices, %d faces, %d channels, %dx%d)",
                      nv, nf, D, M, N);
    const double d = geo_topo_np_nanmean(V, (size_t)nv, 3);
    if (!isfinite(d)) return UF_ERR(err, UF_EINVAL, NULL, "the flattened mesh has no finite depth");
    if (level) *level = d;
    geo_tri_bvh bvh = {0};
    int rc = geo_tri_bvh_build(V, nv, F, nf, &bvh, err);
    if (rc) return rc;
    const long n = (long)M * N;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256)
#endif
    for (long p = 0; p < n; p++) {
        const double q[3] = {d, (double)(p / N), (double)(p % N)};
        double c[3], lam[3];
        int32_t t = geo_tri_bvh_closest(&bvh, q, c, NULL);
        const double *tri = bvh.tri + 9 * (size_t)t;
        geo_barycentric_cross(tri, tri + 3, tri + 6, c, lam);
        geo_interpolate_corners(F, &t, lam, 1, S, D, out + (size_t)p * D);
    }
    geo_tri_bvh_free(&bvh);
    return 0;
}
