/* stages/core/volume/morphology.c: ball, binary dilation / erosion, fill holes.
 *
 * Dilation and erosion are one routine: out[x] = combine over offsets t of in[x + t], with
 * combine = OR over t = −s (dilation) or AND over t = s (erosion), positions outside reading
 * the border value.  It runs row by row: for each offset (t0, t1, t2) the source row
 * (i0+t0, i1+t1) shifted by t2 is OR-ed / AND-ed into the output row, a byte loop the
 * compiler vectorises.  Cost: |S| byte operations per voxel.
 * Fill holes floods the background from the array border, scanline by scanline (one stack
 * entry per run of background along axis 2, each run filled once: linear time), and returns
 * the input plus every background voxel not reached.
 */
#include "stages/core/volume/morphology.h"

#include <stdlib.h>
#include <string.h>

static int count_voxels(const size_t dims[3], size_t *n, uf_error *err) {
    size_t c = 1;
    for (int d = 0; d < 3; d++) {
        if (dims[d] == 0) return UF_ERR(err, UF_EINVAL, NULL, "volume dimension %d is zero", d);
        if (dims[d] > (size_t)PTRDIFF_MAX / 4 || c > SIZE_MAX / 2 / dims[d])
            return UF_ERR(err, UF_ENOMEM, NULL, "volume %zux%zux%zu is too large", dims[0], dims[1], dims[2]);
        c *= dims[d];
    }
    *n = c;
    return 0;
}

int geo_ball(int radius, uint8_t *ball, uf_error *err) {
    if (radius < 0 || radius > 1024) return UF_ERR(err, UF_EINVAL, NULL, "ball radius '%d' is not between 0 and 1024", radius);
    const long long r = radius, k = 2 * r + 1;
    for (long long a = -r; a <= r; a++)
        for (long long b = -r; b <= r; b++)
            for (long long c = -r; c <= r; c++)
                ball[((a + r) * k + (b + r)) * k + (c + r)] = a * a + b * b + c * c <= r * r;
    return 0;
}

typedef struct offset { ptrdiff_t t0, t1, t2; } offset;

/* One application: out = combine over offs of in (0/1 bytes) shifted; bv = border value. */
static void apply(const uint8_t *in, const size_t dims[3], const offset *offs, size_t noffs, int is_and, uint8_t bv,
                  uint8_t *out) {
    const ptrdiff_t n0 = (ptrdiff_t)dims[0], n1 = (ptrdiff_t)dims[1], n2 = (ptrdiff_t)dims[2];
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (ptrdiff_t i0 = 0; i0 < n0; i0++)
        for (ptrdiff_t i1 = 0; i1 < n1; i1++) {
            uint8_t *o = out + (i0 * n1 + i1) * n2;
            memset(o, is_and ? 1 : 0, (size_t)n2);
            for (size_t k = 0; k < noffs; k++) {
                const ptrdiff_t j0 = i0 + offs[k].t0, j1 = i1 + offs[k].t1, t2 = offs[k].t2;
                if (j0 < 0 || j0 >= n0 || j1 < 0 || j1 >= n1) { /* the whole source row is outside */
                    if (bv != (is_and ? 1 : 0)) memset(o, bv, (size_t)n2);
                    continue;
                }
                const uint8_t *src = in + (j0 * n1 + j1) * n2;
                /* positions i2 with 0 <= i2 + t2 < n2 read src, the others the border */
                ptrdiff_t lo = t2 < 0 ? -t2 : 0, hi = t2 > 0 ? n2 - t2 : n2;
                if (lo > n2) lo = n2;
                if (hi < lo) hi = lo;
                if (is_and) {
                    for (ptrdiff_t i2 = lo; i2 < hi; i2++) o[i2] &= src[i2 + t2];
                    if (!bv) {
                        memset(o, 0, (size_t)lo);
                        memset(o + hi, 0, (size_t)(n2 - hi));
                    }
                } else {
                    for (ptrdiff_t i2 = lo; i2 < hi; i2++) o[i2] |= src[i2 + t2];
                    if (bv) {
                        memset(o, 1, (size_t)lo);
                        memset(o + hi, 1, (size_t)(n2 - hi));
                    }
                }
            }
        }
}

static int morph(const uint8_t *in, const size_t dims[3], const uint8_t *strel, const size_t sdims[3], int iterations,
                 int border_value, int is_and, uint8_t *out, uf_error *err) {
    /* check inputs */
    size_t n = 0, ns = 0;
    int rc = count_voxels(dims, &n, err);
    if (rc) return rc;
    if (count_voxels(sdims, &ns, err)) return UF_ERR(err, UF_EINVAL, NULL, "bad structuring element size");
    for (int d = 0; d < 3; d++)
        if (sdims[d] % 2 == 0)
            return UF_ERR(err, UF_EINVAL, NULL, "structuring element dimension %d is '%zu'; expected an odd size", d,
                          sdims[d]);

    /* allocate: the offsets, a 0/1 copy of the input (the previous iteration's result) */
    offset *offs = malloc((ns ? ns : 1) * sizeof *offs);
    uint8_t *a = malloc(n);
    if (!offs || !a) {
        free(offs);
        free(a);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for binary morphology on a %zux%zux%zu volume", dims[0],
                      dims[1], dims[2]);
    }
    size_t noffs = 0;
    const ptrdiff_t c0 = (ptrdiff_t)sdims[0] / 2, c1 = (ptrdiff_t)sdims[1] / 2, c2 = (ptrdiff_t)sdims[2] / 2;
    const int sign = is_and ? 1 : -1; /* dilation reads in[x − s] */
    for (size_t k0 = 0; k0 < sdims[0]; k0++)
        for (size_t k1 = 0; k1 < sdims[1]; k1++)
            for (size_t k2 = 0; k2 < sdims[2]; k2++)
                if (strel[(k0 * sdims[1] + k1) * sdims[2] + k2])
                    offs[noffs++] = (offset){sign * ((ptrdiff_t)k0 - c0), sign * ((ptrdiff_t)k1 - c1),
                                             sign * ((ptrdiff_t)k2 - c2)};

    /* compute: alternate between a and out until the iterations are done or nothing changes */
    for (size_t i = 0; i < n; i++) a[i] = in[i] != 0;
    const uint8_t bv = border_value != 0;
    for (int it = 0;; it++) {
        apply(a, dims, offs, noffs, is_and, bv, out);
        if (iterations >= 1 && it + 1 >= iterations) break;
        if (iterations < 1 && memcmp(a, out, n) == 0) break;
        memcpy(a, out, n);
    }

    free(offs);
    free(a);
    return 0;
}

int geo_binary_dilation(const uint8_t *in, const size_t dims[3], const uint8_t *strel, const size_t sdims[3],
                        int iterations, int border_value, uint8_t *out, uf_error *err) {
    return morph(in, dims, strel, sdims, iterations, border_value, 0, out, err);
}

int geo_binary_erosion(const uint8_t *in, const size_t dims[3], const uint8_t *strel, const size_t sdims[3],
                       int iterations, int border_value, uint8_t *out, uf_error *err) {
    return morph(in, dims, strel, sdims, iterations, border_value, 1, out, err);
}

/* A growable stack of voxel indices. */
typedef struct stack { size_t *v, n, cap; } stack;

static int push(stack *s, size_t i) {
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 4096;
        size_t *v = cap < SIZE_MAX / sizeof *v ? realloc(s->v, cap * sizeof *v) : NULL;
        if (!v) return -1;
        s->v = v;
        s->cap = cap;
    }
    s->v[s->n++] = i;
    return 0;
}

/* Scanline flood of the background from seed e: fills the run of reached-able voxels along
 * axis 2 through e, then pushes one seed per run of unreached background in each
 * neighbouring row, over the run's span widened by `ext` for rows whose offsets include a
 * step along axis 2. */
typedef struct nbr_row { int d0, d1, ext; } nbr_row;

int geo_binary_fill_holes(const uint8_t *in, const size_t dims[3], int connectivity, uint8_t *out, uf_error *err) {
    /* check inputs */
    size_t n = 0;
    int rc = count_voxels(dims, &n, err);
    if (rc) return rc;
    if (connectivity != 6 && connectivity != 18 && connectivity != 26)
        return UF_ERR(err, UF_EINVAL, NULL, "connectivity '%d' is not 6, 18 or 26", connectivity);
    /* neighbouring rows: faces (±1,0), (0,±1) and, for 18 and 26, the diagonals (±1,±1);
     * ext = 1 where the connectivity also steps along axis 2 from that row */
    nbr_row rows[8];
    int nrows = 0;
    for (int d0 = -1; d0 <= 1; d0++)
        for (int d1 = -1; d1 <= 1; d1++) {
            int m = abs(d0) + abs(d1);
            if (m == 0 || (m == 2 && connectivity == 6)) continue;
            rows[nrows++] = (nbr_row){d0, d1, connectivity == 26 || (connectivity == 18 && m == 1)};
        }

    /* out: 1 = foreground, 0 = background not reached yet, 2 = background reached from outside */
    const size_t n0 = dims[0], n1 = dims[1], n2 = dims[2];
    for (size_t i = 0; i < n; i++) out[i] = in[i] != 0;
    stack s = {0};
    int nomem = 0;
    for (size_t i0 = 0; i0 < n0 && !nomem; i0++)
        for (size_t i1 = 0; i1 < n1 && !nomem; i1++) {
            const int face = i0 == 0 || i0 == n0 - 1 || i1 == 0 || i1 == n1 - 1;
            for (size_t i2 = 0; i2 < n2 && !nomem; i2 += (face || i2 == n2 - 1) ? 1 : n2 - 1) {
                const size_t e = (i0 * n1 + i1) * n2 + i2;
                if (out[e] == 0 && push(&s, e)) nomem = 1;
            }
            while (s.n && !nomem) { /* flood from this row's seeds before seeding more */
                const size_t e = s.v[--s.n];
                if (out[e] != 0) continue;
                const size_t row = e / n2, j0 = row / n1, j1 = row % n1;
                uint8_t *line = out + row * n2;
                size_t l = e % n2, r = l;
                while (l > 0 && line[l - 1] == 0) l--;
                while (r + 1 < n2 && line[r + 1] == 0) r++;
                memset(line + l, 2, r - l + 1);
                for (int k = 0; k < nrows && !nomem; k++) {
                    const ptrdiff_t a = (ptrdiff_t)j0 + rows[k].d0, b = (ptrdiff_t)j1 + rows[k].d1;
                    if (a < 0 || b < 0 || a >= (ptrdiff_t)n0 || b >= (ptrdiff_t)n1) continue;
                    const size_t base = ((size_t)a * n1 + (size_t)b) * n2;
                    const size_t lo = l > 0 && rows[k].ext ? l - 1 : l, hi = r + 1 < n2 && rows[k].ext ? r + 1 : r;
                    for (size_t i2 = lo; i2 <= hi; i2++)
                        if (out[base + i2] == 0 && (i2 == lo || out[base + i2 - 1] != 0) && push(&s, base + i2)) {
                            nomem = 1;
                            break;
                        }
                }
            }
        }
    free(s.v);
    if (nomem) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the fill-holes flood of a %zux%zux%zu volume", n0, n1, n2);
    for (size_t i = 0; i < n; i++) out[i] = out[i] != 2;
    return 0;
}
