/* stages/core/shrinkwrap/punchout_voxels.c: step 7 of the punch-out detector — the flagged
 * vertices rasterised into a grid, grown into solid regions by closing, hole filling,
 * dilation and erosion, cleaned of small (and optionally large) regions, and read back.
 *
 * The morphology is morphology.h's scipy-exact kernels with the 6-cross (skimage ball(1)).
 * Region sizes come from a breadth-first labelling that keeps only the current region's
 * voxels in its queue (visited voxels are marked 2 in place, so no label volume is needed).
 */
#include "stages/core/shrinkwrap/punchout.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/morphology.h"

/* Removes the regions (conn 6 or 26) of vox with < min_keep or (max_keep ≥ 0) > max_keep voxels. */
static int filter_regions(uint8_t *vox, const size_t d[3], int conn, long long min_keep, long long max_keep,
                          uf_error *err) {
    size_t n = d[0] * d[1] * d[2], cap = 1024, s12 = d[1] * d[2];
    size_t *q = malloc(cap * sizeof *q);
    if (!q) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the voxel regions");
    for (size_t s = 0; s < n; s++) {
        if (vox[s] != 1) continue;
        size_t head = 0, tail = 0;
        q[tail++] = s, vox[s] = 2;
        while (head < tail) {
            size_t x = q[head++], i0 = x / s12, i1 = x / d[2] % d[1], i2 = x % d[2];
            for (int a = -1; a <= 1; a++)
                for (int b = -1; b <= 1; b++)
                    for (int c = -1; c <= 1; c++) {
                        int l1 = abs(a) + abs(b) + abs(c);
                        if (l1 == 0 || (conn == 6 && l1 != 1)) continue;
                        if ((a < 0 && i0 == 0) || (a > 0 && i0 + 1 == d[0]) || (b < 0 && i1 == 0) ||
                            (b > 0 && i1 + 1 == d[1]) || (c < 0 && i2 == 0) || (c > 0 && i2 + 1 == d[2]))
                            continue;
                        size_t y = x + (size_t)((long long)a * (long long)s12 + (long long)b * (long long)d[2] + c);
                        if (vox[y] != 1) continue;
                        if (tail == cap) {
                            size_t *nq = realloc(q, 2 * cap * sizeof *nq);
                            if (!nq) {
                                free(q);
                                return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the voxel regions");
                            }
                            q = nq, cap *= 2;
                        }
                        q[tail++] = y, vox[y] = 2;
                    }
        }
        if ((long long)tail < min_keep || (max_keep >= 0 && (long long)tail > max_keep))
            for (size_t k = 0; k < tail; k++) vox[q[k]] = 0;
    }
    for (size_t s = 0; s < n; s++) vox[s] = vox[s] != 0;
    free(q);
    return 0;
}

/* in → out with op (dilation or erosion) `it` times, 6-cross, border 0; swaps the buffers */
static int cross_op(uint8_t **in, uint8_t **out, const size_t d[3], int erode, int it, uf_error *err) {
    static const uint8_t cross[27] = {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    const size_t sd[3] = {3, 3, 3};
    if (it <= 0) return 0;
    int rc = erode ? geo_binary_erosion(*in, d, cross, sd, it, 0, *out, err)
                   : geo_binary_dilation(*in, d, cross, sd, it, 0, *out, err);
    uint8_t *t = *in;
    *in = *out, *out = t;
    return rc;
}

int geo_punchout_voxels(const double *V, int nv, const geo_punchout_opts *p, uint8_t *flag, uf_error *err) {
    if (nv <= 0) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no vertices");
    long long pad = 3LL * p->dilate_voxels, dim[3];
    double mx[3] = {V[0], V[1], V[2]};
    for (int i = 1; i < nv; i++)
        for (int k = 0; k < 3; k++) mx[k] = fmax(mx[k], V[3 * (size_t)i + k]);
    for (int k = 0; k < 3; k++) {
        if (!(mx[k] > -2147483648.0 && mx[k] < 2147483647.0))
            return UF_ERR(err, UF_EINVAL, NULL, "vertex coordinate %g does not fit the voxel grid", mx[k]);
        dim[k] = (long long)(int32_t)mx[k] + 2 * pad;
        if (dim[k] <= 0)
            return UF_ERR(err, UF_EINVAL, NULL, "the voxel grid has no extent along axis %d (max coordinate %g)", k,
                          mx[k]);
    }
    if ((double)dim[0] * (double)dim[1] * (double)dim[2] > 2147483648.0)
        return UF_ERR(err, UF_EINVAL, NULL, "the voxel grid %lldx%lldx%lld is too large (mesh not in voxel units?)",
                      dim[0], dim[1], dim[2]);
    size_t d[3] = {(size_t)dim[0], (size_t)dim[1], (size_t)dim[2]}, n = d[0] * d[1] * d[2];
    uint8_t *a = calloc(n, 1), *b = malloc(n);
    if (!a || !b) {
        free(a), free(b);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %zu-voxel grid", n);
    }
    /* voxel of vertex i: trunc(v) + pad on each axis, or none (−1) outside the grid */
#define VOXEL_OF(i, out)                                                                      \
    do {                                                                                      \
        long long ix_[3];                                                                     \
        (out) = 0;                                                                            \
        for (int k_ = 0; k_ < 3; k_++) {                                                      \
            double c_ = V[3 * (size_t)(i) + k_];                                              \
            ix_[k_] = c_ > -2147483648.0 ? (long long)(int32_t)c_ + pad : -1;                 \
            if (ix_[k_] < 0 || ix_[k_] >= dim[k_]) (out) = -1;                                \
        }                                                                                     \
        if ((out) == 0) (out) = (long long)(((size_t)ix_[0] * d[1] + (size_t)ix_[1]) * d[2] + (size_t)ix_[2]); \
    } while (0)
    for (int i = 0; i < nv; i++) {
        long long s;
        VOXEL_OF(i, s);
        if (flag[i] && s >= 0) a[s] = 1;
    }
    int rc = cross_op(&a, &b, d, 0, p->close_voxels, err);
    if (!rc) rc = cross_op(&a, &b, d, 1, p->close_voxels, err);
    if (!rc) {
        rc = geo_binary_fill_holes(a, d, 6, b, err);
        uint8_t *t = a;
        a = b, b = t;
    }
    if (!rc) rc = cross_op(&a, &b, d, 0, p->dilate_voxels, err);
    if (!rc) rc = cross_op(&a, &b, d, 1, p->erode_voxels, err);
    if (!rc) rc = filter_regions(a, d, 6, p->minsize, -1, err);
    if (!rc && p->maxsize >= 0) rc = filter_regions(a, d, 26, 0, p->maxsize, err);
    for (int i = 0; !rc && i < nv; i++) {
        long long s;
        VOXEL_OF(i, s);
        flag[i] = s >= 0 && a[s];
    }
#undef VOXEL_OF
    free(a), free(b);
    return rc;
}
