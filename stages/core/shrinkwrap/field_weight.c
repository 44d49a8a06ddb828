/* stages/core/shrinkwrap/field_weight.c: the curvature weighting of the shrinkwrap's field (see
 * field_weight.h). */
#include "stages/core/shrinkwrap/field_weight.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/percentile.h"
#include "stages/core/volume/gradient.h"

int geo_curvature_weight_field(const double *sdf, const size_t dims[3], double *field, uf_error *err) {
    size_t n = dims[0] * dims[1] * dims[2];
    double *g = malloc(3 * n * sizeof *g), *H = malloc(n * sizeof *H);
    int rc = 0;
    if (!g || !H) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the curvature weighting");
    if (!rc) rc = geo_gradient(sdf, dims, NULL, g, g + n, g + 2 * n, err);
    if (!rc) {
        for (size_t i = 0; i < n; i++) {
            double s = sqrt(g[i] * g[i] + g[n + i] * g[n + i] + g[2 * n + i] * g[2 * n + i]) + 1e-20;
            g[i] /= s, g[n + i] /= s, g[2 * n + i] /= s;
        }
        rc = geo_divergence(g, g + n, g + 2 * n, dims, NULL, H, err);
    }
    const double ps[2] = {0.01, 99.99};
    double pv[2] = {0, 0};
    if (!rc) {
        for (size_t i = 0; i < n; i++) H[i] = fabs(-0.5 * H[i]);
        rc = geo_percentiles(H, n, ps, 2, pv, err);
    }
    double p0 = pv[0], p1 = pv[1];
    for (size_t i = 0; !rc && i < n; i++) {
        /* numpy.interp(x, (p0, p1), (0, 1)): 0 at or below p0, 1 at or above p1 */
        double w = H[i] <= p0 ? 0.0 : H[i] >= p1 ? 1.0 : (H[i] - p0) / (p1 - p0);
        field[3 * i] *= w, field[3 * i + 1] *= w, field[3 * i + 2] *= w;
    }
    free(g), free(H);
    return rc;
}
