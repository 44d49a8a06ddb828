/* stages/core/topography/propagate.c: forward-Euler propagation of a uv surface with smoothed
 * unit directions, and its Hausdorff step count (see propagate.h). */
#include "stages/core/topography/propagate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/spatial/kdtree.h"
#include "stages/core/topography/uv_smooth.h"

static double directed(const geo_kdtree *t, const double *Q, size_t nq, double *dist) {
    geo_kdtree_nearest(t, Q, nq, NULL, dist);
    double m = 0.0;
    for (size_t i = 0; i < nq; i++) m = dist[i] > m ? dist[i] : m;
    return m;
}

int geo_topo_hausdorff(const double *A, size_t na, const double *B, size_t nb, double *H, uf_error *err) {
    if (!na || !nb) return UF_ERR(err, UF_EINVAL, NULL, "the Hausdorff distance needs two non-empty point sets");
    geo_kdtree *ta = geo_kdtree_new(A, na, err), *tb = ta ? geo_kdtree_new(B, nb, err) : NULL;
    double *dist = malloc(sizeof *dist * (na > nb ? na : nb));
    int rc = 0;
    if (!ta || !tb) rc = err && err->code ? err->code : UF_EINVAL;
    else if (!dist) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Hausdorff distance");
    else {
        const double ab = directed(tb, A, na, dist), ba = directed(ta, B, nb, dist);
        *H = ab > ba ? ab : ba;
    }
    geo_kdtree_free(ta);
    geo_kdtree_free(tb);
    free(dist);
    return rc;
}

int geo_topo_auto_steps(double H, double d_step, double pad_dist, int *n, uf_error *err) {
    const double v = ceil(H / fabs(d_step)) + pad_dist;
    if (!isfinite(v) || v < 0 || v > 1e6)
        return UF_ERR(err, UF_EINVAL, NULL,
                      "the automatic step count ceil(%g/%g) + %g is not a usable number of steps", H, fabs(d_step),
                      pad_dist);
    *n = (int)v; /* int64() truncates toward zero */
    return 0;
}

int geo_topo_given_steps(double n_dist, int *n, uf_error *err) {
    if (!isfinite(n_dist) || n_dist > 1e6)
        return UF_ERR(err, UF_EINVAL, NULL, "the number of steps '%g' is not usable", n_dist);
    *n = n_dist > 0 ? (int)ceil(n_dist) : 0;
    return 0;
}

int geo_topo_prop_ref_surface(const double *X0, int M, int N, const geo_topo_field *field,
                              const geo_topo_prop_opts *o, double *stack, uf_error *err) {
    if (o->n_steps < 0) return UF_ERR(err, UF_EINVAL, NULL, "the number of steps must be >= 0, got '%d'", o->n_steps);
    if (!isfinite(o->d_step)) return UF_ERR(err, UF_EINVAL, NULL, "the step must be finite, got '%g'", o->d_step);
    geo_topo_uv_smoother *sm = geo_topo_uv_smoother_new(M, N, o->smooth_win, o->antipodal_padding, err);
    if (!sm) return err && err->code ? err->code : UF_EINVAL;
    const size_t n = (size_t)M * N, n3 = 3 * n;
    double *g = malloc(sizeof *g * n3);
    if (!g) {
        geo_topo_uv_smoother_free(sm);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the propagation of a %dx%d grid", M, N);
    }
    memcpy(stack, X0, sizeof *stack * n3);
    const double hi[3] = {o->clip_dims[0] - 1, o->clip_dims[1] - 1, o->clip_dims[2] - 1};
    int rc = 0;
    for (int k = 0; k < o->n_steps; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        const double *X = stack + (size_t)k * n3;
        double *Y = stack + (size_t)(k + 1) * n3;
        if (geo_topo_field_sample(field, X, n, g)) {
            rc = GEO_TOPO_OUTSIDE_BOX;
            break;
        }
        geo_topo_uv_smooth(sm, g, g);
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
        for (size_t i = 0; i < n; i++) {
            const double *gi = g + 3 * i, s = sqrt((gi[0] * gi[0] + gi[1] * gi[1]) + gi[2] * gi[2]) + 1e-12;
            for (int c = 0; c < 3; c++) {
                double y = X[3 * i + c] + o->d_step * (gi[c] / s);
                Y[3 * i + c] = y < 0.0 ? 0.0 : y > hi[c] ? hi[c] : y;
            }
        }
        if (o->progress) o->progress(o->user, (double)(k + 1) / o->n_steps);
    }
    free(g);
    geo_topo_uv_smoother_free(sm);
    return rc;
}
