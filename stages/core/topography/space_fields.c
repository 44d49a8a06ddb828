/* stages/core/topography/space_fields.c: the Step 5 fields on the reachable box (see
 * space_fields.h). */
#include "stages/core/topography/space_fields.h"
#include "stages/core/base/big_alloc.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/topography/resample.h"
#include "stages/core/volume/gaussian.h"
#include "stages/core/volume/signed_distance.h"

geo_topo_box geo_topo_box_whole(const size_t P[3]) {
    return (geo_topo_box){{0, 0, 0}, {P[0], P[1], P[2]}};
}

geo_topo_box geo_topo_box_of_points(const double *X, size_t n, double margin, const size_t P[3]) {
    geo_topo_box b;
    for (int d = 0; d < 3; d++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t k = 0; k < n; k++) lo = fmin(lo, X[3 * k + d]), hi = fmax(hi, X[3 * k + d]);
        lo = floor(lo - margin), hi = ceil(hi + margin);
        if (!(lo > 0)) lo = 0; /* NaN too */
        if (!(hi < (double)P[d] - 1)) hi = (double)P[d] - 1;
        if (hi < lo) hi = lo;
        b.lo[d] = (size_t)lo, b.n[d] = (size_t)hi - (size_t)lo + 1;
    }
    return b;
}

/* b grown by g on every side, clipped to P. */
static geo_topo_box grow(geo_topo_box b, size_t g, const size_t P[3]) {
    for (int d = 0; d < 3; d++) {
        size_t lo = b.lo[d] > g ? b.lo[d] - g : 0, hi = b.lo[d] + b.n[d] + g;
        if (hi > P[d]) hi = P[d];
        b.lo[d] = lo, b.n[d] = hi - lo;
    }
    return b;
}

static geo_topo_box join(geo_topo_box a, geo_topo_box b) {
    for (int d = 0; d < 3; d++) {
        size_t lo = a.lo[d] < b.lo[d] ? a.lo[d] : b.lo[d];
        size_t hi = a.lo[d] + a.n[d] > b.lo[d] + b.n[d] ? a.lo[d] + a.n[d] : b.lo[d] + b.n[d];
        a.lo[d] = lo, a.n[d] = hi - lo;
    }
    return a;
}

/* The foreground's bounding box grown by 1 (the whole volume when there is none). */
static geo_topo_box foreground(const uint8_t *B, const size_t P[3]) {
    size_t lo[3] = {P[0], P[1], P[2]}, hi[3] = {0, 0, 0};
    for (size_t i = 0; i < P[0]; i++)
        for (size_t j = 0; j < P[1]; j++)
            for (size_t k = 0; k < P[2]; k++)
                if (B[(i * P[1] + j) * P[2] + k]) {
                    const size_t x[3] = {i, j, k};
                    for (int d = 0; d < 3; d++) lo[d] = x[d] < lo[d] ? x[d] : lo[d], hi[d] = x[d] + 1 > hi[d] ? x[d] + 1 : hi[d];
                }
    if (hi[0] == 0) return geo_topo_box_whole(P);
    geo_topo_box b = {{lo[0], lo[1], lo[2]}, {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}};
    return grow(b, 1, P);
}

/* The field's place: stored on E, valid on E less r + 1 voxels on the sides inside the volume. */
static void place(geo_topo_vfield *v, geo_topo_box E, size_t r, const size_t P[3]) {
    for (int d = 0; d < 3; d++) {
        v->full[d] = P[d], v->origin[d] = E.lo[d];
        const size_t end = E.lo[d] + E.n[d];
        v->lo[d] = E.lo[d] > 0 ? E.lo[d] + r + 1 : 0;
        v->hi[d] = end < P[d] ? (end > r + 1 ? end - r - 1 : 0) : P[d];
        if (v->hi[d] < v->lo[d]) v->hi[d] = v->lo[d];
    }
}

static size_t count(geo_topo_box b) { return b.n[0] * b.n[1] * b.n[2]; }

int geo_topo_sdf_field(const uint8_t *B, const size_t P[3], geo_topo_box reach, double sigma, int (*cancelled)(void *),
                       void *user, geo_topo_vfield *out, uf_error *err) {
    const int r = geo_gaussian_radius(sigma, 4.0);
    if (r < 0) return UF_ERR(err, UF_EINVAL, NULL, "the field's smoothing sigma '%g' is not usable", sigma);
    const geo_topo_box E = join(grow(reach, (size_t)r + 1, P), foreground(B, P));
    const size_t n = count(E);
    uint8_t *sub = geo_big_malloc(n);
    double *sdf = geo_big_malloc(sizeof *sdf * n);
    int rc = 0;
    if (!sub || !sdf) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the distance field of a %zux%zux%zu box", E.n[0], E.n[1], E.n[2]);
        goto out;
    }
    for (size_t i = 0; i < E.n[0]; i++)
        for (size_t j = 0; j < E.n[1]; j++)
            for (size_t k = 0; k < E.n[2]; k++)
                sub[(i * E.n[1] + j) * E.n[2] + k] = B[((E.lo[0] + i) * P[1] + E.lo[1] + j) * P[2] + E.lo[2] + k];
    rc = geo_signed_distance(sub, E.n, sdf, err);
    free(sub), sub = NULL;
    if (!rc) rc = geo_topo_unit_field(sdf, E.n, sigma, cancelled, user, out, err);
    if (!rc) place(out, E, (size_t)r, P);
out:
    free(sub), free(sdf);
    return rc;
}

int geo_topo_resized_field(const double *u, const size_t Q[3], const size_t P[3], geo_topo_box reach, double sigma,
                           int (*cancelled)(void *), void *user, geo_topo_vfield *out, uf_error *err) {
    const int r = geo_gaussian_radius(sigma, 4.0);
    if (r < 0) return UF_ERR(err, UF_EINVAL, NULL, "the field's smoothing sigma '%g' is not usable", sigma);
    const geo_topo_box E = grow(reach, (size_t)r + 1, P);
    double *up = geo_big_malloc(sizeof *up * count(E));
    if (!up)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the harmonic field of a %zux%zux%zu box", E.n[0], E.n[1], E.n[2]);
    int rc = geo_topo_resize_linear_box(u, Q, P, E.lo, E.n, up, err);
    if (!rc) rc = geo_topo_unit_field(up, E.n, sigma, cancelled, user, out, err);
    if (!rc) place(out, E, (size_t)r, P);
    free(up);
    return rc;
}
