/* stages/core/spatial/kdtree.c: a static 3-D kd-tree (median splits) with exact nearest-neighbour
 * queries, and the chamfer distance on it (see kdtree.h).
 *
 * Build: the points are reached through an index array perm; a node owns the range
 * perm[lo, hi).  A range of more than kLeaf points is split on the axis of largest extent
 * of its bounding box at the median position m = (lo + hi)/2 by quickselect, so that
 *     P[perm[lo..m)]_d ≤ s ≤ P[perm[m..hi)]_d,  s = P[perm[m]]_d,
 * and both halves are split again: depth ⌈log2(n/kLeaf)⌉, O(n log n) work.  The leaves'
 * coordinates are copied in perm order (one contiguous block per leaf, better cache use).
 *
 * Query q: descend into the half containing q first, then visit the other half only when
 * its lower bound (g_x² + g_y²) + g_z² ≤ best, best the smallest squared distance so far and
 * g the per-axis gaps from q to the half's box (at the root, to the points' bounding box; below,
 * the parent's gaps with g_d = |q_d − s| on the split axis: nanoflann's bound, kept per axis
 * rather than updated by subtraction).  The
 * squared distances are formed the same way for every pair ((x−x')² + (y−y')² + (z−z')², left
 * to right), and floating-point rounding is monotone, so the bound never exceeds the true
 * squared distance of a point in the box: the pruning is exact and the result is the true nearest point,
 * the lowest index among equals (a point with equal distance replaces the best only when its
 * index is lower; "≤" above keeps such points reachable).  The answer is therefore a function
 * of (P, q) alone: independent of the traversal and of the thread count.
 *
 * Why not nanoflann (libnanoflann-dev) or CGAL's spatial searching: measured against
 * nanoflann 1.4.3 (KDTreeSingleIndexAdaptor, leaf size 10, with a result set that keeps the
 * lowest index among equal distances: the same answers for every query), one thread, CPU time,
 * 200k points on a spherical shell of radius 50-55 (load average 12-13): build 106-124 ms here
 * against 69-93; queries near the shell, as this project's are (the chamfer distance of a
 * shrinkwrap iterate to its reference, nearest vertices between neighbouring meshes), 145-159
 * ms here against 221-243 (20k points: 6.7 ms against 7.0); queries in the empty inside of the
 * shell 1710-1772 ms here against 815-831.  So it is no faster where it matters, would bring
 * C++ (and libstdc++) into the spatial area, which the C-only areas link, and needs the tie
 * rule added by hand; CGAL is kept to stages/cgal/.  Adopted from nanoflann instead: the
 * per-axis box bound, which halved the inside-the-shell query time (3832 ms before).
 */
#include "stages/core/spatial/kdtree.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

enum { kLeaf = 8, kMaxDepth = 64 };
static const size_t kMaxPoints = (size_t)1 << 30;

typedef struct kd_node {
    double split;  /* s; unused by leaves */
    int dim;       /* split axis, −1 for a leaf */
    int lo, hi;    /* the range perm[lo, hi) */
    int left, right;
} kd_node;

struct geo_kdtree {
    size_t n;
    size_t *perm;  /* perm[k]: the index in P of the k-th point in tree order */
    double *X;     /* the points in tree order, n×3 */
    kd_node *nodes;
    int nnodes;
    double lo[3], hi[3]; /* the points' bounding box */
};

void geo_kdtree_free(geo_kdtree *t) {
    if (!t) return;
    free(t->perm);
    free(t->X);
    free(t->nodes);
    free(t);
}

static double key(const double *P, const size_t *perm, int k, int d) { return P[3 * perm[k] + d]; }

/* Rearranges perm[lo..hi) so that perm[m] holds the m-th smallest coordinate d, none larger
 * before it and none smaller after it (Hoare/Wirth partitioning about a median-of-three
 * value, which handles runs of equal keys without quadratic cost). */
static void select_median(const double *P, size_t *perm, int lo, int hi, int m, int d) {
    int l = lo, r = hi - 1;
    while (l < r) {
        double a = key(P, perm, l, d), b = key(P, perm, (l + r) / 2, d), c = key(P, perm, r, d);
        double x = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        int i = l, j = r;
        do {
            while (key(P, perm, i, d) < x) i++;
            while (x < key(P, perm, j, d)) j--;
            if (i <= j) {
                size_t t = perm[i];
                perm[i] = perm[j], perm[j] = t;
                i++, j--;
            }
        } while (i <= j);
        if (j < m) l = i;
        if (m < i) r = j;
    }
}

/* Builds the subtree of perm[lo, hi) into nodes[*next ...]; returns its node index. */
static int build(geo_kdtree *t, const double *P, int lo, int hi, int *next) {
    int id = (*next)++;
    kd_node *nd = &t->nodes[id];
    nd->lo = lo, nd->hi = hi, nd->dim = -1, nd->left = nd->right = -1, nd->split = 0;
    if (hi - lo <= kLeaf) return id;
    double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = lo; k < hi; k++)
        for (int d = 0; d < 3; d++) {
            double v = key(P, t->perm, k, d);
            mn[d] = fmin(mn[d], v), mx[d] = fmax(mx[d], v);
        }
    int dim = 0;
    for (int d = 1; d < 3; d++)
        if (mx[d] - mn[d] > mx[dim] - mn[dim]) dim = d;
    if (!(mx[dim] > mn[dim])) return id; /* all points equal: one (large) leaf */
    int m = lo + (hi - lo) / 2;
    select_median(P, t->perm, lo, hi, m, dim);
    double split = key(P, t->perm, m, dim);
    int left = build(t, P, lo, m, next);
    int right = build(t, P, m, hi, next);
    nd = &t->nodes[id]; /* unchanged address: nodes is preallocated */
    nd->dim = dim, nd->split = split, nd->left = left, nd->right = right;
    return id;
}

geo_kdtree *geo_kdtree_new(const double *P, size_t n, uf_error *err) {
    if (n < 1 || n > kMaxPoints)
        return UF_ERR(err, UF_EINVAL, NULL, "a kd-tree needs between 1 and 2^30 points, got '%zu'", n), NULL;
    for (size_t k = 0; k < 3 * n; k++)
        if (!isfinite(P[k]))
            return UF_ERR(err, UF_EINVAL, NULL, "point %zu has a non-finite coordinate", k / 3), NULL;
    geo_kdtree *t = calloc(1, sizeof *t);
    /* a node per split at most 2n/kLeaf·2, bounded safely by 2n */
    size_t maxnodes = 2 * n + 1;
    if (t) {
        t->perm = malloc(sizeof *t->perm * n);
        t->X = malloc(sizeof *t->X * 3 * n);
        t->nodes = malloc(sizeof *t->nodes * maxnodes);
    }
    if (!t || !t->perm || !t->X || !t->nodes) {
        geo_kdtree_free(t);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a kd-tree of %zu points", n), NULL;
    }
    t->n = n;
    for (size_t k = 0; k < n; k++) t->perm[k] = k;
    int next = 0;
    build(t, P, 0, (int)n, &next);
    t->nnodes = next;
    for (int d = 0; d < 3; d++) t->lo[d] = INFINITY, t->hi[d] = -INFINITY;
    for (size_t k = 0; k < n; k++)
        for (int d = 0; d < 3; d++) {
            double v = t->X[3 * k + d] = P[3 * t->perm[k] + d];
            t->lo[d] = fmin(t->lo[d], v), t->hi[d] = fmax(t->hi[d], v);
        }
    return t;
}

/* (g0² + g1²) + g2², in the order the squared distances are formed */
static double bound(const double g[3]) { return g[0] * g[0] + g[1] * g[1] + g[2] * g[2]; }

/* The nearest point to q: its tree position *bk (−1 before any) and squared distance *bd. */
static void nearest_one(const geo_kdtree *t, const double *q, int *bk, double *bd) {
    int stack[kMaxDepth * 2];
    double gaps[kMaxDepth * 2][3];
    int top = 0;
    stack[top] = 0;
    for (int d = 0; d < 3; d++) /* the gaps to the root's box */
        gaps[top][d] = q[d] < t->lo[d] ? t->lo[d] - q[d] : q[d] > t->hi[d] ? q[d] - t->hi[d] : 0.0;
    top++;
    double best = INFINITY;
    int bestk = -1;
    size_t besti = SIZE_MAX;
    while (top > 0) {
        top--;
        double g[3] = {gaps[top][0], gaps[top][1], gaps[top][2]};
        if (bound(g) > best) continue;
        const kd_node *nd = &t->nodes[stack[top]];
        while (nd->dim >= 0) {
            double diff = q[nd->dim] - nd->split;
            int near = diff < 0 ? nd->left : nd->right, far = diff < 0 ? nd->right : nd->left;
            stack[top] = far;
            gaps[top][0] = g[0], gaps[top][1] = g[1], gaps[top][2] = g[2];
            gaps[top][nd->dim] = fabs(diff);
            if (bound(gaps[top]) <= best) top++; /* else the far side cannot hold a nearer point */
            nd = &t->nodes[near];
        }
        for (int k = nd->lo; k < nd->hi; k++) {
            const double *x = t->X + 3 * (size_t)k;
            double dx = q[0] - x[0], dy = q[1] - x[1], dz = q[2] - x[2];
            double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 < best || (d2 == best && t->perm[k] < besti)) best = d2, bestk = k, besti = t->perm[k];
        }
    }
    *bk = bestk, *bd = best;
}

void geo_kdtree_nearest(const geo_kdtree *t, const double *Q, size_t nq, size_t *idx, double *dist) {
    long n = (long)nq;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n > 4096)
#endif
    for (long i = 0; i < n; i++) {
        const double *q = Q + 3 * i;
        int k;
        double d2;
        if (isnan(q[0]) || isnan(q[1]) || isnan(q[2])) {
            if (idx) idx[i] = 0;
            if (dist) dist[i] = NAN;
            continue;
        }
        nearest_one(t, q, &k, &d2);
        if (idx) idx[i] = k >= 0 ? t->perm[k] : 0;
        if (dist) dist[i] = sqrt(d2);
    }
}

/* The k nearest points to q as tree positions bk[0..k) and squared distances bd[0..k), in
 * ascending (distance, index) order; the same pruning as nearest_one against the k-th best
 * (a subtree whose plane is farther than it cannot hold a closer point, and "≤" keeps equal
 * ones reachable for the index tie-break). */
static void knn_one(const geo_kdtree *t, const double *q, int k, int *bk, double *bd, size_t *bi) {
    int stack[kMaxDepth * 2], have = 0;
    double gap[kMaxDepth * 2];
    int top = 0;
    stack[top] = 0, gap[top++] = 0.0;
    while (top > 0) {
        top--;
        if (have == k && gap[top] > bd[k - 1]) continue;
        const kd_node *nd = &t->nodes[stack[top]];
        while (nd->dim >= 0) {
            double diff = q[nd->dim] - nd->split;
            int near = diff < 0 ? nd->left : nd->right, far = diff < 0 ? nd->right : nd->left;
            stack[top] = far, gap[top++] = diff * diff;
            nd = &t->nodes[near];
        }
        for (int j = nd->lo; j < nd->hi; j++) {
            const double *x = t->X + 3 * (size_t)j;
            double dx = q[0] - x[0], dy = q[1] - x[1], dz = q[2] - x[2];
            double d2 = dx * dx + dy * dy + dz * dz;
            size_t pi = t->perm[j];
            if (have == k && !(d2 < bd[k - 1] || (d2 == bd[k - 1] && pi < bi[k - 1]))) continue;
            int at = have < k ? have++ : k - 1; /* insertion into the sorted list */
            while (at > 0 && (d2 < bd[at - 1] || (d2 == bd[at - 1] && pi < bi[at - 1]))) {
                bd[at] = bd[at - 1], bk[at] = bk[at - 1], bi[at] = bi[at - 1];
                at--;
            }
            bd[at] = d2, bk[at] = j, bi[at] = pi;
        }
    }
}

int geo_kdtree_knn_mean(const geo_kdtree *t, const double *Q, size_t nq, int k, double *mean, uf_error *err) {
    if (k < 1 || (size_t)k > t->n)
        return UF_ERR(err, UF_EINVAL, NULL, "cannot take the %d nearest of %zu points", k, t->n);
    long n = (long)nq;
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel if (n > 4096)
#endif
    {
        int *bk = malloc(sizeof *bk * (size_t)k);
        double *bd = malloc(sizeof *bd * (size_t)k);
        size_t *bi = malloc(sizeof *bi * (size_t)k);
        if (!bk || !bd || !bi) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            failed = 1;
        }
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (long i = 0; i < n; i++) {
            const double *q = Q + 3 * i;
            if (!bk || !bd || !bi || isnan(q[0]) || isnan(q[1]) || isnan(q[2])) {
                mean[i] = NAN;
                continue;
            }
            knn_one(t, q, k, bk, bd, bi);
            double s = 0.0;
            for (int j = 0; j < k; j++) s += sqrt(bd[j]);
            mean[i] = s / k;
        }
        free(bk), free(bd), free(bi);
    }
    return failed ? UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d nearest neighbours", k) : 0;
}

/* mean over the rows of Q of the distance to the nearest point of tree t (summed in order) */
static int mean_nearest(const geo_kdtree *t, const double *Q, size_t nq, double *out, uf_error *err) {
    double *d = malloc(sizeof *d * nq);
    if (!d) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu distances", nq);
    geo_kdtree_nearest(t, Q, nq, NULL, d);
    double s = 0.0;
    for (size_t i = 0; i < nq; i++) s += d[i];
    free(d);
    *out = s / (double)nq;
    return 0;
}

int geo_chamfer_distance(const double *A, size_t na, const geo_kdtree *ta, const double *B, size_t nb,
                         const geo_kdtree *tb, double *out, uf_error *err) {
    if (na < 1 || nb < 1 || na > kMaxPoints || nb > kMaxPoints)
        return UF_ERR(err, UF_EINVAL, NULL, "the chamfer distance needs 1 to 2^30 points per set, got '%zu' and '%zu'",
                      na, nb);
    if ((ta && ta->n != na) || (tb && tb->n != nb))
        return UF_ERR(err, UF_EINVAL, NULL, "a kd-tree given to the chamfer distance does not match its point set");
    for (size_t k = 0; k < 3 * na; k++)
        if (!isfinite(A[k])) return UF_ERR(err, UF_EINVAL, NULL, "point %zu of A has a non-finite coordinate", k / 3);
    for (size_t k = 0; k < 3 * nb; k++)
        if (!isfinite(B[k])) return UF_ERR(err, UF_EINVAL, NULL, "point %zu of B has a non-finite coordinate", k / 3);
    /* with finite points of valid counts, building can only fail for memory */
    geo_kdtree *own_a = NULL, *own_b = NULL;
    if (!ta && !(ta = own_a = geo_kdtree_new(A, na, err))) return UF_ENOMEM;
    if (!tb && !(tb = own_b = geo_kdtree_new(B, nb, err))) {
        geo_kdtree_free(own_a);
        return UF_ENOMEM;
    }
    double ab = 0, ba = 0;
    int rc = mean_nearest(ta, B, nb, &ba, err);
    if (!rc) rc = mean_nearest(tb, A, na, &ab, err);
    if (!rc) *out = ba + ab;
    geo_kdtree_free(own_a);
    geo_kdtree_free(own_b);
    return rc;
}
