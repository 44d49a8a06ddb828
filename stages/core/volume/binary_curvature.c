/* stages/core/volume/binary_curvature.c: H = −½ ∇·(∇Φ/|∇Φ|) of a binary's signed distance Φ.
 *
 * Each step is evaluated in the reference's order and with its arithmetic (numpy gradient,
 * scipy gaussian_filter, numpy's ((g0² + g1²) + g2²) norm), so that results agree with it to
 * round-off.  The full volume is processed; a narrow band would do, but this is fast enough.
 */
#include "stages/core/volume/binary_curvature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/big_alloc.h"
#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/gradient.h"
#include "stages/core/volume/morphology.h"
#include "stages/core/volume/signed_distance.h"

static int apply_mask(const uint8_t *binary, const size_t dims[3], int r, double *H, size_t n, uf_error *err) {
    size_t k = 2 * (size_t)r + 1, sd[3] = {k, k, k};
    uint8_t *ball = malloc(k * k * k), *outer = geo_big_malloc(n), *inner = geo_big_malloc(n);
    int rc = 0;
    if (!ball || !outer || !inner) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the surface mask"); goto done; }
    if ((rc = geo_ball(r, ball, err)) ||
        (rc = geo_binary_dilation(binary, dims, ball, sd, 1, 0, outer, err)) ||
        (rc = geo_binary_erosion(binary, dims, ball, sd, 1, 1, inner, err)))
        goto done;
    for (size_t i = 0; i < n; i++)
        if (!(outer[i] && !inner[i])) H[i] = NAN;
done:
    free(ball);
    free(outer);
    free(inner);
    return rc;
}

int geo_mean_curvature_binary(const uint8_t *binary, const size_t dims[3], const geo_binary_curvature_opts *o,
                              double *H, double *normals, double *sdf, uf_error *err) {
    /* ---- check inputs ---- */
    for (int d = 0; d < 3; d++)
        if (dims[d] < 2) return UF_ERR(err, UF_EINVAL, NULL, "the binary needs at least 2 voxels per axis, axis %d has %zu", d, dims[d]);
    if (o->mask && (!(o->smooth > 0) || o->smooth != floor(o->smooth) || o->smooth > 1024))
        return UF_ERR(err, UF_EINVAL, NULL, "mask needs an integer smooth >= 1 (the ball radius), got %g", o->smooth);
    if (!(o->eps >= 0)) return UF_ERR(err, UF_EINVAL, NULL, "eps must be >= 0, got %g", o->eps);
    size_t n = dims[0] * dims[1] * dims[2];
    if (n / dims[0] / dims[1] != dims[2] || n > SIZE_MAX / (5 * sizeof(double)))
        return UF_ERR(err, UF_ENOMEM, NULL, "a %zux%zux%zu volume does not fit in memory", dims[0], dims[1], dims[2]);

    /* ---- allocate: Φ, three gradient components, one scratch ---- */
    double *phi = sdf ? sdf : geo_big_malloc(n * sizeof *phi);
    double *g = normals ? normals : geo_big_malloc(3 * n * sizeof *g);
    double *tmp = geo_big_malloc(n * sizeof *tmp);
    int rc = 0;
    if (!phi || !g || !tmp) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel curvature volume", n); goto done; }

    /* ---- Φ and g = ∇Φ, smoothed per component ---- */
    if ((rc = geo_signed_distance(binary, dims, phi, err)) ||
        (rc = geo_gradient(phi, dims, NULL, g, g + n, g + 2 * n, err)))
        goto done;
    if (o->smooth_gradient > 0) {
        double s[3] = {o->smooth_gradient, o->smooth_gradient, o->smooth_gradient};
        for (int c = 0; c < 3; c++) {
            if ((rc = geo_gaussian_filter(g + c * n, dims, s, GEO_BOUNDARY_REFLECT, 0, 4.0, tmp, err))) goto done;
            memcpy(g + c * n, tmp, n * sizeof *tmp);
        }
    }

    /* ---- n = g / (|g| + eps) ---- */
    for (size_t i = 0; i < n; i++) {
        double a = g[i], b = g[n + i], c = g[2 * n + i];
        double len = sqrt((a * a + b * b) + c * c) + o->eps;
        g[i] = a / len;
        g[n + i] = b / len;
        g[2 * n + i] = c / len;
    }

    /* ---- H = −½ ∇·n, then smoothed ---- */
    if ((rc = geo_divergence(g, g + n, g + 2 * n, dims, NULL, tmp, err))) goto done;
    for (size_t i = 0; i < n; i++) tmp[i] = -.5 * tmp[i];
    if (o->smooth > 0) {
        double s[3] = {o->smooth, o->smooth, o->smooth};
        if ((rc = geo_gaussian_filter(tmp, dims, s, GEO_BOUNDARY_REFLECT, 0, 4.0, H, err))) goto done;
    } else {
        memcpy(H, tmp, n * sizeof *H);
    }
    if (o->mask) rc = apply_mask(binary, dims, (int)o->smooth, H, n, err);
done:
    if (phi != sdf) free(phi);
    if (g != normals) free(g);
    free(tmp);
    return rc;
}
