/* stages/core/isosurface/marching_cubes.c: Lewiner's topologically consistent marching cubes.
 *
 * The volume is swept one slab (two neighbouring axis-0 slices) at a time.  For each cube the
 * eight corner signs give the configuration; its ambiguous faces are decided by the asymptotic
 * decider, which picks a pattern; the pattern's entry may ask for one of Lewiner's interior
 * tests; the result names a tiling of the case tables (marching_cubes_tables.c), a list of
 * triangles over the cube's 12 edges and its interior vertex.  Edge vertices are created on
 * first use and remembered per grid edge (two slices of x- and y-edges and one slab of
 * z-edges), so neighbouring cubes share them.
 *
 * Maths (d_k = value_k - level at corner k, in double):
 *   face decider: for a face with corners A,B,C,D in cyclic order where A,C have one sign and
 *     B,D the other, the bilinear interpolant has its saddle at value (AC - BD)/(A+C-B-D); the
 *     positive corners are joined across the face iff that value is > 0, i.e. iff
 *     sign(A)·(AC - BD) > 0.  |AC - BD| < 2.2e-16 is a tie (see marching_cubes.h).
 *   z-slice test (cases 4, 10): on the slice z = t, q(t) = A(t)C(t) - B(t)D(t) is quadratic;
 *     t* = -b/(2a) is its extremum; the signs of the slice corners at t* (and q(t*) for a
 *     diagonal pattern) decide whether the region of sign s is connected through the cube.
 *   edge test (cases 6, 7, 12, 13): the plane through the zero of the reference edge,
 *     perpendicular to it, cuts the three parallel edges at the same t; if at most one of them
 *     is >= 0 there the answer is s > 0, otherwise s < 0.
 *   edge vertex: t = w_hi/(w_lo + w_hi) from the lower corner, w = 1/(2.2e-16 + |d|).
 */
#include "stages/core/isosurface/marching_cubes.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MC_EPS DBL_EPSILON /* numpy.spacing(1.0), skimage's "FLT_EPSILON" */

/* corner offsets (x, y, z) = (i2, i1, i0) */
static const int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
/* edge e: lower corner, upper corner, axis (0 x, 1 y, 2 z) */
static const int kEdge[12][3] = {{0, 1, 0}, {1, 2, 1}, {3, 2, 0}, {0, 3, 1}, {4, 5, 0}, {5, 6, 1},
                                 {7, 6, 0}, {4, 7, 1}, {0, 4, 2}, {1, 5, 2}, {2, 6, 2}, {3, 7, 2}};
/* edges as Lewiner orders their corners (start, end), for the edge test */
static const int kEdgeDir[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
static const int kFace[6][4] = {{0, 4, 5, 1}, {1, 5, 6, 2}, {2, 6, 7, 3},
                                {3, 7, 4, 0}, {0, 3, 2, 1}, {4, 7, 6, 5}};

typedef struct mc_out {
    float *V;           /* float32 vertices as skimage stores them, (i0, i1, i2) */
    int32_t *F;
    size_t nv, cap_v, nf, cap_f;
} mc_out;

static int grow(void **p, size_t *cap, size_t need, size_t elem) {
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 1024;
    while (c < need) c *= 2;
    void *q = realloc(*p, c * elem);
    if (!q) return -1;
    *p = q;
    *cap = c;
    return 0;
}

static int push_vertex(mc_out *o, double x, double y, double z) {
    if (o->nv >= GEO_MC_MAX_VERTS) return -1;
    if (grow((void **)&o->V, &o->cap_v, o->nv + 1, 3 * sizeof(float))) return -1;
    /* output columns are the array axes (i0, i1, i2) = (z, y, x) */
    o->V[3 * o->nv + 0] = (float)z;
    o->V[3 * o->nv + 1] = (float)y;
    o->V[3 * o->nv + 2] = (float)x;
    return (int)o->nv++;
}

static int positives_joined(const double d[8], int face, int tie_pos, int skimage_compat) {
    double A = d[kFace[face][0]], B = d[kFace[face][1]];
    double C = d[kFace[face][2]], D = d[kFace[face][3]];
    double ac_bd = A * C - B * D;
    if (ac_bd > -MC_EPS && ac_bd < MC_EPS) return 1; /* a saddle at the level joins the positives */
    if (skimage_compat && A == 0.0) return tie_pos; /* Lewiner: the minority, cube by cube */
    return (A > 0.0 ? ac_bd : -ac_bd) > 0.0;
}

/* Lewiner's interior test on the slice z = t* (cases 4 and 10). */
static int test_zslice(const double v[8], int s) {
    double a = (v[4] - v[0]) * (v[6] - v[2]) - (v[7] - v[3]) * (v[5] - v[1]);
    double b = v[2] * (v[4] - v[0]) + v[0] * (v[6] - v[2]) - v[1] * (v[7] - v[3]) - v[3] * (v[5] - v[1]);
    double t = -b / (2 * a + MC_EPS);
    if (t < 0 || t > 1) return s > 0;
    double At = v[0] + (v[4] - v[0]) * t, Bt = v[3] + (v[7] - v[3]) * t;
    double Ct = v[2] + (v[6] - v[2]) * t, Dt = v[1] + (v[5] - v[1]) * t;
    int pat = (At >= 0) | (Bt >= 0) << 1 | (Ct >= 0) << 2 | (Dt >= 0) << 3;
    switch (pat) {
    case 5: return At * Ct - Bt * Dt < MC_EPS ? s > 0 : 0;
    case 10: return At * Ct - Bt * Dt >= MC_EPS ? s > 0 : 0;
    case 7: case 11: case 13: case 14: case 15: return s < 0;
    default: return s > 0;
    }
}

/* Lewiner's interior test on the plane through the zero of edge e (cases 6, 7, 12, 13). */
static int test_edge(const double v[8], int e, int s) {
    int a = kEdgeDir[e][0], b = kEdgeDir[e][1];
    int ax = kEdge[e][2];
    double t = v[a] / (v[a] - v[b] + MC_EPS);
    int n_pos = 0;
    for (int c = 0; c < 8; c++) {
        /* the other edges parallel to e, traversed in the same direction */
        if (c == a || kCorner[c][ax] != kCorner[a][ax]) continue;
        int cc[3] = {kCorner[c][0], kCorner[c][1], kCorner[c][2]};
        cc[ax] = kCorner[b][ax];
        int c2 = 0;
        while (kCorner[c2][0] != cc[0] || kCorner[c2][1] != cc[1] || kCorner[c2][2] != cc[2]) c2++;
        n_pos += v[c] + (v[c2] - v[c]) * t >= 0;
    }
    return n_pos <= 1 ? s > 0 : s < 0;
}

geo_mc_opts geo_mc_opts_default(void) {
    geo_mc_opts o = {0.5, {1.0, 1.0, 1.0}, 0, 0};
    return o;
}

void geo_mc_flip_faces(int32_t *F, int nf) {
    for (int f = 0; f < nf; f++) {
        int32_t t = F[3 * f];
        F[3 * f] = F[3 * f + 2];
        F[3 * f + 2] = t;
    }
}

static int same_f32(const double *V, int32_t a, int32_t b) {
    for (int k = 0; k < 3; k++)
        if ((float)V[3 * a + k] != (float)V[3 * b + k]) return 0;
    return 1;
}

int geo_mc_remove_degenerate(double *V, int *nv, int32_t *F, int *nf, uf_error *err) {
    int32_t *map = malloc(sizeof(int32_t) * (size_t)(*nv + 1)), *map2 = malloc(sizeof(int32_t) * (size_t)(*nv + 1));
    if (!map || !map2) {
        free(map);
        free(map2);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertex labels", *nv);
    }
    for (int i = 0; i < *nv; i++) map[i] = i;
    int kept = 0;
    for (int f = 0; f < *nf; f++) {
        int32_t *t = F + 3 * f;
        int ok = 1;
        static const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
        for (int p = 0; p < 3; p++) {
            int32_t a = t[pairs[p][0]], b = t[pairs[p][1]];
            if (same_f32(V, a, b)) {
                int32_t m = map[a] < map[b] ? map[a] : map[b];
                map[a] = map[b] = m;
                ok = 0;
            }
        }
        if (ok) { /* kept faces move down now; renumbered below */
            memmove(F + 3 * kept, t, 3 * sizeof(int32_t));
            kept++;
        }
    }
    int n = 0;
    for (int i = 0; i < *nv; i++) {
        int keep = map[i] == i;
        n += keep;
        map2[i] = n - 1;
        if (keep && n - 1 != i) memmove(V + 3 * (n - 1), V + 3 * i, 3 * sizeof(double));
    }
    for (int i = 0; i < 3 * kept; i++) F[i] = map2[map[F[i]]];
    *nv = n;
    *nf = kept;
    free(map);
    free(map2);
    return 0;
}

static float value_at(const void *vol, geo_dtype t, size_t i) {
    switch (t) {
    case GEO_U8: return (float)((const uint8_t *)vol)[i];
    case GEO_U16: return (float)((const uint16_t *)vol)[i];
    case GEO_F32: return ((const float *)vol)[i];
    default: return (float)((const double *)vol)[i];
    }
}

/* Slice z of the volume as float32 values and their case bits (corner 0..3 pattern of the
 * cube whose lower corner is there). */
static void load_slice(const void *vol, geo_dtype t, const size_t dims[3], size_t z, double level,
                       float *val, unsigned char *q) {
    size_t n1 = dims[1], n2 = dims[2], base = z * n1 * n2;
    for (size_t p = 0; p < n1 * n2; p++) val[p] = value_at(vol, t, base + p);
    for (size_t y = 0; y + 1 < n1; y++) {
        const float *r0 = val + y * n2, *r1 = r0 + n2;
        unsigned char *qr = q + y * n2;
        for (size_t x = 0; x + 1 < n2; x++)
            qr[x] = (unsigned char)(((double)r0[x] > level) | ((double)r0[x + 1] > level) << 1 |
                                    ((double)r1[x + 1] > level) << 2 | ((double)r1[x] > level) << 3);
    }
}

typedef struct mc_sweep {
    const geo_mc_opts *o;
    size_t n1, n2;
    int32_t *ex[2], *ey[2], *ez; /* vertex id per grid edge, -1 when none yet */
    uint64_t *chords;            /* open-addressing set of face chords drawn on upper faces */
    size_t chord_cap, chord_n;
    mc_out out;
} mc_sweep;

static uint64_t chord_key(int32_t a, int32_t b) {
    uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
    return ((uint64_t)hi << 32 | lo) + 1; /* 0 marks an empty slot */
}

static size_t chord_slot(const uint64_t *t, size_t cap, uint64_t k) {
    size_t i = (size_t)((k * 0x9E3779B97F4A7C15ull) >> 17) & (cap - 1);
    while (t[i] && t[i] != k) i = (i + 1) & (cap - 1);
    return i;
}

static int chord_add(mc_sweep *S, uint64_t k) {
    if (2 * (S->chord_n + 1) > S->chord_cap) {
        size_t cap = S->chord_cap ? 2 * S->chord_cap : 256;
        uint64_t *t = calloc(cap, sizeof(uint64_t));
        if (!t) return -1;
        for (size_t i = 0; i < S->chord_cap; i++)
            if (S->chords[i]) t[chord_slot(t, cap, S->chords[i])] = S->chords[i];
        free(S->chords);
        S->chords = t;
        S->chord_cap = cap;
    }
    size_t i = chord_slot(S->chords, S->chord_cap, k);
    if (!S->chords[i]) S->chords[i] = k, S->chord_n++;
    return 0;
}

static int chord_has(const mc_sweep *S, uint64_t k) {
    return S->chord_cap && S->chords[chord_slot(S->chords, S->chord_cap, k)] == k;
}

static int edge_vertex(mc_sweep *S, const double d[8], int e, size_t z, size_t y, size_t x) {
    int lo = kEdge[e][0], hi = kEdge[e][1], ax = kEdge[e][2];
    size_t bx = x + (size_t)kCorner[lo][0], by = y + (size_t)kCorner[lo][1];
    int layer = kCorner[lo][2];
    int32_t *slot = ax == 0 ? &S->ex[layer][by * S->n2 + bx]
                  : ax == 1 ? &S->ey[layer][by * S->n2 + bx] : &S->ez[by * S->n2 + bx];
    if (*slot >= 0) return *slot;
    double w_lo = 1.0 / (MC_EPS + fabs(d[lo])), w_hi = 1.0 / (MC_EPS + fabs(d[hi]));
    double f = w_hi / (w_lo + w_hi);
    double p[3] = {(double)bx, (double)by, (double)(z + (size_t)layer)};
    p[ax] += f;
    *slot = push_vertex(&S->out, p[0], p[1], p[2]);
    return *slot;
}

static int center_vertex(mc_sweep *S, const double d[8], size_t z, size_t y, size_t x) {
    double fx = 0.0, fy = 0.0, fz = 0.0, ff = 0.0;
    for (int k = 0; k < 8; k++) {
        double w = 1.0 / (MC_EPS + fabs(d[k]));
        fx += kCorner[k][0] * w;
        fy += kCorner[k][1] * w;
        fz += kCorner[k][2] * w;
        ff += w;
    }
    return push_vertex(&S->out, (double)x + fx / ff, (double)y + fy / ff, (double)z + fz / ff);
}

static int do_cube(mc_sweep *S, int idx, const double d[8], size_t z, size_t y, size_t x) {
    const geo_mc_config *c = &geo_mc_configs[idx];
    unsigned pat = 0;
    for (int i = 0; i < c->n_faces; i++)
        pat |= (unsigned)positives_joined(d, c->faces[i], c->tie_pos, S->o->skimage_compat) << i;
    const geo_mc_entry *e = &geo_mc_entries[c->first + pat];
    int r = 0;
    if (e->test == 1) r = test_zslice(d, e->s);
    else if (e->test == 2) r = test_edge(d, e->edge, e->s);
    const geo_mc_tiling *t = &geo_mc_tilings[e->tiling[r]];
    int32_t tri[12 + 2 * 8][3];
    int n = t->n, center = -1;
    for (int k = 0; k < n; k++)
        for (int j = 0; j < 3; j++) {
            int ed = geo_mc_triangles[t->first + k][j];
            if (ed == 12) {
                if (center < 0) center = center_vertex(S, d, z, y, x);
                tri[k][j] = center;
            } else {
                tri[k][j] = edge_vertex(S, d, ed, z, y, x);
            }
            if (tri[k][j] < 0) return -1;
        }
    for (int h = 0; h < t->n_chords && !S->o->skimage_compat; h++) {
        const unsigned char *ch = geo_mc_chords[t->chord_first + h];
        int32_t p = edge_vertex(S, d, ch[0], z, y, x), q = edge_vertex(S, d, ch[1], z, y, x);
        uint64_t key = chord_key(p, q);
        if (!ch[2]) { /* upper face: the cube beyond comes later and checks */
            if (chord_add(S, key)) return -1;
            continue;
        }
        if (!chord_has(S, key)) continue;
        /* the cube below drew this chord too: split ours at its midpoint */
        const float *vp = S->out.V + 3 * p, *vq = S->out.V + 3 * q;
        int32_t m = push_vertex(&S->out, ((double)vp[2] + vq[2]) / 2, ((double)vp[1] + vq[1]) / 2,
                                ((double)vp[0] + vq[0]) / 2);
        if (m < 0) return -1;
        for (int k = 0, n0 = n; k < n0; k++)
            for (int j = 0; j < 3; j++) {
                int32_t a = tri[k][j], b = tri[k][(j + 1) % 3], o = tri[k][(j + 2) % 3];
                if ((a == p && b == q) || (a == q && b == p)) {
                    tri[k][0] = a; tri[k][1] = m; tri[k][2] = o;
                    tri[n][0] = m; tri[n][1] = b; tri[n][2] = o;
                    n++;
                    break;
                }
            }
    }
    if (grow((void **)&S->out.F, &S->out.cap_f, S->out.nf + (size_t)n, 3 * sizeof(int32_t))) return -1;
    if (S->out.nf + (size_t)n > GEO_MC_MAX_VERTS) return -1;
    for (int k = 0; k < n; k++) {
        /* the tables wind towards + in (x,y,z); the output axes (z,y,x) mirror that, so the
         * table order is already "outward" there and skimage's winding is its reverse */
        int32_t *f = S->out.F + 3 * S->out.nf++;
        f[0] = S->o->outward ? tri[k][0] : tri[k][2];
        f[1] = tri[k][1];
        f[2] = S->o->outward ? tri[k][2] : tri[k][0];
    }
    return 0;
}

int geo_marching_cubes(const void *vol, geo_dtype dtype, const size_t dims[3],
                       const geo_mc_opts *opts, double **V, int *nv, int32_t **F, int *nf,
                       uf_error *err) {
    *V = NULL;
    *F = NULL;
    *nv = *nf = 0;
    if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
        return UF_ERR(err, UF_EINVAL, NULL, "marching cubes needs at least 2 samples per axis, got '%zux%zux%zu'",
                      dims[0], dims[1], dims[2]);
    if (!isfinite(opts->level))
        return UF_ERR(err, UF_EINVAL, NULL, "marching cubes level must be finite");
    if (dims[1] > SIZE_MAX / dims[2] / 16)
        return UF_ERR(err, UF_ENOMEM, NULL, "volume slice '%zux%zu' is too large", dims[1], dims[2]);
    mc_sweep S;
    memset(&S, 0, sizeof S);
    S.o = opts;
    S.n1 = dims[1];
    S.n2 = dims[2];
    size_t ns = dims[1] * dims[2];
    float *val[2] = {malloc(ns * sizeof(float)), malloc(ns * sizeof(float))};
    unsigned char *q[2] = {malloc(ns), malloc(ns)};
    int32_t *cache = malloc(5 * ns * sizeof(int32_t));
    int rc = 0;
    if (!val[0] || !val[1] || !q[0] || !q[1] || !cache) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for marching cubes slices");
        goto done;
    }
    S.ex[0] = cache; S.ex[1] = cache + ns;
    S.ey[0] = cache + 2 * ns; S.ey[1] = cache + 3 * ns;
    S.ez = cache + 4 * ns;
    memset(cache, 0xff, 5 * ns * sizeof(int32_t));
    load_slice(vol, dtype, dims, 0, opts->level, val[0], q[0]);
    for (size_t z = 0; z + 1 < dims[0]; z++) {
        load_slice(vol, dtype, dims, z + 1, opts->level, val[1], q[1]);
        for (size_t y = 0; y + 1 < S.n1; y++) {
            const unsigned char *q0 = q[0] + y * S.n2, *q1 = q[1] + y * S.n2;
            for (size_t x = 0; x + 1 < S.n2; x++) {
                int idx = q0[x] | q1[x] << 4;
                if (idx == 0 || idx == 255) continue;
                double d[8];
                for (int k = 0; k < 8; k++) {
                    size_t p = (y + (size_t)kCorner[k][1]) * S.n2 + x + (size_t)kCorner[k][0];
                    d[k] = (double)val[kCorner[k][2]][p] - opts->level;
                }
                if (do_cube(&S, idx, d, z, y, x)) {
                    rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory (or over %d elements) in marching cubes",
                                GEO_MC_MAX_VERTS);
                    goto done;
                }
            }
        }
        /* slice z+1 becomes the lower slice */
        float *tv = val[0]; val[0] = val[1]; val[1] = tv;
        unsigned char *tq = q[0]; q[0] = q[1]; q[1] = tq;
        int32_t *t = S.ex[0]; S.ex[0] = S.ex[1]; S.ex[1] = t;
        t = S.ey[0]; S.ey[0] = S.ey[1]; S.ey[1] = t;
        memset(S.ex[1], 0xff, ns * sizeof(int32_t));
        memset(S.ey[1], 0xff, ns * sizeof(int32_t));
        memset(S.ez, 0xff, ns * sizeof(int32_t));
    }
    if (S.out.nv && !(*V = malloc(3 * S.out.nv * sizeof(double)))) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu marching cubes vertices", S.out.nv);
        goto done;
    }
    for (size_t i = 0; i < S.out.nv; i++)
        for (int k = 0; k < 3; k++) (*V)[3 * i + k] = (double)S.out.V[3 * i + k] * opts->spacing[k];
done:
    free(val[0]); free(val[1]); free(q[0]); free(q[1]); free(cache); free(S.chords); free(S.out.V);
    if (rc) {
        free(*V);
        *V = NULL;
        free(S.out.F);
        return rc;
    }
    *F = S.out.F;
    *nv = (int)S.out.nv;
    *nf = (int)S.out.nf;
    return 0;
}
