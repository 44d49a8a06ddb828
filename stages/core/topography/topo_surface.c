/* stages/core/topography/topo_surface.c: the topographic binary and the sheet's orientation (see
 * topo_surface.h).  The points are reversed chunk by chunk into a small buffer and looked up
 * with map_intensity_interp3's kernel. */
#include "stages/core/topography/topo_surface.h"

#include <stdlib.h>

#include "stages/core/topography/interp.h"

enum { CHUNK = 65536 };

/* One chunk: its points reversed into q, looked up into v, thresholded.  0 or the lookup's code. */
static int chunk(const double *T, size_t k0, size_t m, const uint8_t *c255, const size_t cell_dims[3], double *q,
                 double *v, uint8_t *binary, uf_error *err) {
    for (size_t k = 0; k < m; k++) {
        const double *p = T + 3 * (k0 + k);
        q[3 * k] = p[2], q[3 * k + 1] = p[1], q[3 * k + 2] = p[0];
    }
    int rc = geo_topo_map_intensity(c255, GEO_U8, cell_dims, q, m, GEO_TOPO_LINEAR, 0, 0.0, v, err);
    for (size_t k = 0; k < m && !rc; k++) binary[k0 + k] = v[k] / 255.0 > 0.5;
    return rc;
}

/* The chunks are shared among the threads (static schedule), each looked up by its thread
 * alone (the look-up's own parallel loop is then nested: one thread): the serial reversal of
 * one chunk no longer leaves the other threads spinning.  Every output byte is computed the
 * same way whatever the thread count. */
int geo_topo_binary_from_cell(const double *T, const size_t dims[3], const uint8_t *cell, const size_t cell_dims[3],
                              uint8_t *binary, uf_error *err) {
    const size_t n = dims[0] * dims[1] * dims[2], nc = cell_dims[0] * cell_dims[1] * cell_dims[2];
    uint8_t *c255 = malloc(nc ? nc : 1);
    if (!c255) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topographic binary");
    for (size_t e = 0; e < nc; e++) c255[e] = cell[e] ? 255 : 0;
    double q0[3] = {0, 0, 0}, v0;
    int rc = geo_topo_map_intensity(c255, GEO_U8, cell_dims, q0, 0, GEO_TOPO_LINEAR, 0, 0.0, &v0, err); /* the dims */
    const long nchunks = (long)((n + CHUNK - 1) / CHUNK);
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel if (!rc) reduction(| : failed)
#endif
    {
        double *q = malloc(sizeof *q * 3 * CHUNK), *v = malloc(sizeof *v * CHUNK);
        failed |= !q || !v;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (long c = 0; c < nchunks; c++) {
            const size_t k0 = (size_t)c * CHUNK, m = n - k0 < CHUNK ? n - k0 : CHUNK;
            if (!rc && q && v) failed |= chunk(T, k0, m, c255, cell_dims, q, v, binary, NULL) != 0;
        }
        free(q), free(v);
    }
    if (!rc && failed) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the topographic binary");
    free(c255);
    return rc;
}

double geo_topo_first_coordinate_volume(const double *V, const int32_t *F, int nf) {
    double s = 0.0;
    for (int f = 0; f < nf; f++) {
        const double *a = V + 3 * (size_t)F[3 * f], *b = V + 3 * (size_t)F[3 * f + 1], *c = V + 3 * (size_t)F[3 * f + 2];
        const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double cx = e1[1] * e2[2] - e1[2] * e2[1];
        s += cx / 6.0 * (a[0] + b[0] + c[0]);
    }
    return s;
}

int geo_topo_orient_sheet(const double *V, int32_t *F, int nf) {
    if (!(geo_topo_first_coordinate_volume(V, F, nf) < 0)) return 0;
    for (int f = 0; f < nf; f++) {
        const int32_t t = F[3 * f];
        F[3 * f] = F[3 * f + 2], F[3 * f + 2] = t;
    }
    return 1;
}
