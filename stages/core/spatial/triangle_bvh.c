/* stages/core/spatial/triangle_bvh.c: a triangle BVH and exact closest-point queries on it.
 *
 * Build: the triangles' centroids are partitioned (quickselect) along the longest axis of
 * their bounding box and split at the median until at most 4 remain (a leaf); each node keeps the box of its
 * triangles.  Query: a depth-first branch-and-bound that keeps the two smallest squared
 * distances d1 ≤ d2 (the second is needed by trimesh's tie rule), visits the nearer child
 * first and skips any box whose squared distance to q exceeds d2.  See triangle_bvh.h.
 */
#include "stages/core/spatial/triangle_bvh.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"

enum { LEAF_SIZE = 4, STACK_MAX = 128 };
static const double kZero = 1e-13; /* trimesh tol.zero */

typedef struct keyed { double k; int32_t i; double c[3]; } keyed; /* key, triangle, centroid×3 */

static int cmp_keyed(const void *a, const void *b) {
    const keyed *x = a, *y = b;
    if (x->k < y->k) return -1;
    if (x->k > y->k) return 1;
    return (x->i > y->i) - (x->i < y->i);
}

void geo_tri_bvh_free(geo_tri_bvh *b) {
    if (!b) return;
    free(b->nodes), free(b->order), free(b->tri), free(b->normal);
    memset(b, 0, sizeof *b);
}

#define MIN2(a, b) ((a) < (b) ? (a) : (b))
#define MAX2(a, b) ((a) > (b) ? (a) : (b))

/* A leaf's box from its triangles; an inner node's from its children's boxes. */
static void node_box(const geo_tri_bvh *b, geo_bvh_node *n) {
    if (n->left >= 0) {
        const geo_bvh_node *l = &b->nodes[n->left], *r = &b->nodes[n->right];
        for (int d = 0; d < 3; d++) n->lo[d] = MIN2(l->lo[d], r->lo[d]), n->hi[d] = MAX2(l->hi[d], r->hi[d]);
        return;
    }
    for (int d = 0; d < 3; d++) n->lo[d] = DBL_MAX, n->hi[d] = -DBL_MAX;
    for (int k = n->first; k < n->first + n->count; k++) {
        const double *t = b->tri + 9 * (size_t)b->order[k];
        for (int c = 0; c < 3; c++)
            for (int d = 0; d < 3; d++) n->lo[d] = MIN2(n->lo[d], t[3 * c + d]), n->hi[d] = MAX2(n->hi[d], t[3 * c + d]);
    }
}

/* Quickselect (median-of-three pivots): afterwards x[0 .. n/2-1] ≤ x[n/2] ≤ x[n/2+1 ..] in
 * the (key, index) order, which is all the median split needs; O(n) expected. */
static void select_median(keyed *x, int n) {
    int lo = 0, hi = n - 1, k = n / 2;
    while (hi > lo) {
        int mid = lo + (hi - lo) / 2;
        if (cmp_keyed(&x[mid], &x[lo]) < 0) { keyed t = x[mid]; x[mid] = x[lo]; x[lo] = t; }
        if (cmp_keyed(&x[hi], &x[lo]) < 0) { keyed t = x[hi]; x[hi] = x[lo]; x[lo] = t; }
        if (cmp_keyed(&x[hi], &x[mid]) < 0) { keyed t = x[hi]; x[hi] = x[mid]; x[mid] = t; }
        keyed piv = x[mid];
        int i = lo, j = hi;
        while (i <= j) {
            while (cmp_keyed(&x[i], &piv) < 0) i++;
            while (cmp_keyed(&x[j], &piv) > 0) j--;
            if (i <= j) { keyed t = x[i]; x[i] = x[j]; x[j] = t; i++, j--; }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else break;
    }
}

/* Partitions node n's range of `all` (the triangles with their centroids, in the order of
 * b->order) about the median centroid along the widest centroid axis. */
static void split_range(geo_tri_bvh *b, const geo_bvh_node *n, keyed *all) {
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    keyed *x = all + n->first;
    for (int k = 0; k < n->count; k++)
        for (int d = 0; d < 3; d++) lo[d] = MIN2(lo[d], x[k].c[d]), hi[d] = MAX2(hi[d], x[k].c[d]);
    int ax = 0;
    for (int d = 1; d < 3; d++)
        if (hi[d] - lo[d] > hi[ax] - lo[ax]) ax = d;
    for (int k = 0; k < n->count; k++) x[k].k = x[k].c[ax];
    select_median(x, n->count);
    for (int k = 0; k < n->count; k++) b->order[n->first + k] = x[k].i;
}

int geo_tri_bvh_build(const double *V, int nv, const int32_t *F, int nf, geo_tri_bvh *out,
                      uf_error *err) {
    geo_tri_bvh_free(out);
    if (nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "a closest-point search needs at least one triangle");
    for (size_t k = 0; k < 3 * (size_t)nf; k++)
        if (F[k] < 0 || F[k] >= nv)
            return UF_ERR(err, UF_EINVAL, NULL, "face %zu has vertex index %d out of range (%d vertices)",
                          k / 3, (int)F[k], nv);
    out->nf = nf;
    out->nodes = malloc(sizeof *out->nodes * (2 * (size_t)nf));
    out->order = malloc(sizeof *out->order * (size_t)nf);
    out->tri = malloc(sizeof *out->tri * 9 * (size_t)nf);
    out->normal = malloc(sizeof *out->normal * 3 * (size_t)nf);
    keyed *tmp = malloc(sizeof *tmp * (size_t)nf);
    if (!out->nodes || !out->order || !out->tri || !out->normal || !tmp) {
        free(tmp);
        geo_tri_bvh_free(out);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the search tree of %d triangles", nf);
    }
    for (int f = 0; f < nf; f++) {
        double *t = out->tri + 9 * (size_t)f, *nn = out->normal + 3 * (size_t)f;
        tmp[f].i = f, tmp[f].k = 0;
        for (int c = 0; c < 3; c++) memcpy(t + 3 * c, V + 3 * (size_t)F[3 * (size_t)f + c], 3 * sizeof *t);
        double e0[3], e1[3];
        for (int d = 0; d < 3; d++) e0[d] = t[3 + d] - t[d], e1[d] = t[6 + d] - t[3 + d];
        geo_vec3_cross(e0, e1, nn);
        double len = geo_vec3_norm(nn);
        for (int d = 0; d < 3; d++) nn[d] = len > 1e-13 ? nn[d] / len : 0.0;
        out->order[f] = f;
        for (int d = 0; d < 3; d++) tmp[f].c[d] = t[d] + t[3 + d] + t[6 + d];
    }
    /* breadth-first: node k's children are appended; a node is split when > LEAF_SIZE */
    out->n_nodes = 1;
    out->nodes[0] = (geo_bvh_node){{0}, {0}, -1, -1, 0, nf};
    for (int k = 0; k < out->n_nodes; k++) {
        geo_bvh_node *n = &out->nodes[k];
        if (n->count <= LEAF_SIZE) continue;
        split_range(out, n, tmp);
        int half = n->count / 2, l = out->n_nodes, r = out->n_nodes + 1;
        out->nodes[l] = (geo_bvh_node){{0}, {0}, -1, -1, n->first, half};
        out->nodes[r] = (geo_bvh_node){{0}, {0}, -1, -1, n->first + half, n->count - half};
        n->left = l, n->right = r;
        out->n_nodes += 2;
    }
    for (int k = out->n_nodes - 1; k >= 0; k--) node_box(out, &out->nodes[k]); /* children first */
    free(tmp);
    return 0;
}

/* Region test on the triangle's Voronoi regions: vertex, edge or face interior, with the
 * comparisons against 0 loosened by 1e-13 as trimesh does. */
void geo_closest_point_triangle(const double p[3], const double a[3], const double b[3],
                                const double c[3], double out[3]) {
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    for (int d = 0; d < 3; d++)
        ab[d] = b[d] - a[d], ac[d] = c[d] - a[d], ap[d] = p[d] - a[d], bp[d] = p[d] - b[d], cp[d] = p[d] - c[d];
#define DOT(u, v) ((u)[0] * (v)[0] + (u)[1] * (v)[1] + (u)[2] * (v)[2])
    double d1 = DOT(ab, ap), d2 = DOT(ac, ap);
    if (d1 < kZero && d2 < kZero) { memcpy(out, a, 3 * sizeof *out); return; }
    double d3 = DOT(ab, bp), d4 = DOT(ac, bp);
    if (d3 > -kZero && d4 <= d3) { memcpy(out, b, 3 * sizeof *out); return; }
    double vc = d1 * d4 - d3 * d2;
    if (vc < kZero && d1 > -kZero && d3 < kZero) {
        double v = d1 / (d1 - d3);
        for (int d = 0; d < 3; d++) out[d] = a[d] + v * ab[d];
        return;
    }
    double d5 = DOT(ab, cp), d6 = DOT(ac, cp);
    if (d6 > -kZero && d5 <= d6) { memcpy(out, c, 3 * sizeof *out); return; }
    double vb = d5 * d2 - d1 * d6;
    if (vb < kZero && d2 > -kZero && d6 < kZero) {
        double w = d2 / (d2 - d6);
        for (int d = 0; d < 3; d++) out[d] = a[d] + w * ac[d];
        return;
    }
    double va = d3 * d6 - d5 * d4;
    if (va < kZero && d4 - d3 > -kZero && d5 - d6 > -kZero) {
        double d43 = d4 - d3, w = d43 / (d43 + (d5 - d6));
        for (int d = 0; d < 3; d++) out[d] = b[d] + w * (c[d] - b[d]);
        return;
    }
    double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
    for (int d = 0; d < 3; d++) out[d] = a[d] + ab[d] * v + ac[d] * w;
#undef DOT
}

static double box_d2(const geo_bvh_node *n, const double q[3]) {
    double s = 0;
    for (int d = 0; d < 3; d++) {
        double e = q[d] < n->lo[d] ? n->lo[d] - q[d] : q[d] > n->hi[d] ? q[d] - n->hi[d] : 0.0;
        s += e * e;
    }
    return s;
}

typedef struct best2 { double d[2]; int32_t f[2]; double c[2][3]; } best2;

static void offer(best2 *bs, int32_t f, double d2, const double c[3]) {
    if (d2 < bs->d[0] || (d2 == bs->d[0] && f < bs->f[0])) {
        bs->d[1] = bs->d[0], bs->f[1] = bs->f[0];
        memcpy(bs->c[1], bs->c[0], sizeof bs->c[0]);
        bs->d[0] = d2, bs->f[0] = f;
        memcpy(bs->c[0], c, sizeof bs->c[0]);
    } else if (d2 < bs->d[1] || (d2 == bs->d[1] && f < bs->f[1])) {
        bs->d[1] = d2, bs->f[1] = f;
        memcpy(bs->c[1], c, sizeof bs->c[1]);
    }
}

int32_t geo_tri_bvh_closest(const geo_tri_bvh *b, const double q[3], double c[3], double *d2) {
    best2 bs = {{INFINITY, INFINITY}, {-1, -1}, {{0}}};
    int stack[STACK_MAX], top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const geo_bvh_node *n = &b->nodes[stack[--top]];
        if (box_d2(n, q) > bs.d[1]) continue;
        if (n->left < 0) {
            for (int k = n->first; k < n->first + n->count; k++) {
                int32_t f = b->order[k];
                const double *t = b->tri + 9 * (size_t)f;
                double p[3];
                geo_closest_point_triangle(q, t, t + 3, t + 6, p);
                double e0 = q[0] - p[0], e1 = q[1] - p[1], e2 = q[2] - p[2];
                offer(&bs, f, e0 * e0 + e1 * e1 + e2 * e2, p);
            }
            continue;
        }
        double dl = box_d2(&b->nodes[n->left], q), dr = box_d2(&b->nodes[n->right], q);
        int first = dl <= dr ? n->left : n->right, second = dl <= dr ? n->right : n->left;
        if (top + 2 > STACK_MAX) continue; /* cannot happen: depth ≤ log2(nf) + 1 */
        stack[top++] = second; /* pushed first, popped last */
        stack[top++] = first;
    }
    int k = 0;
    if (bs.f[1] >= 0 && bs.d[1] - bs.d[0] < 1e-8 && bs.d[0] > 1e-8 && bs.d[1] > 1e-8) {
        double dot[2];
        for (int j = 0; j < 2; j++) {
            const double *nn = b->normal + 3 * (size_t)bs.f[j];
            double s = sqrt(bs.d[j]), v[3];
            for (int d = 0; d < 3; d++) v[d] = (q[d] - bs.c[j][d]) / s;
            dot[j] = nn[0] * v[0] + nn[1] * v[1] + nn[2] * v[2];
        }
        k = dot[1] > dot[0];
    }
    if (c) memcpy(c, bs.c[k], 3 * sizeof *c);
    if (d2) *d2 = bs.d[k];
    return bs.f[k];
}
