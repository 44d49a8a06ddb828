/* tests/core/spatial/kdtree_test.c: the kd-tree against brute force (random clouds, lattices with
 * many exact ties and duplicated points, one point, all points equal), the chamfer distance
 * against brute force, a hand case and scipy's cKDTree, and the input checks. */
#include "stages/core/spatial/kdtree.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/core/pycheck.h"
#include "tests/test.h"

/* deterministic uniform in [0, 1) (splitmix64) */
static double rnd(uint64_t *s) {
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1p-53;
}

/* the nearest point by brute force, lowest index among equal squared distances */
static size_t brute(const double *P, size_t n, const double *q, double *d) {
    size_t best = 0;
    double bd = INFINITY;
    for (size_t k = 0; k < n; k++) {
        double dx = q[0] - P[3 * k], dy = q[1] - P[3 * k + 1], dz = q[2] - P[3 * k + 2];
        double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < bd) bd = d2, best = k;
    }
    *d = sqrt(bd);
    return best;
}

/* every query's index and distance equal brute force exactly */
static int matches_brute_force(const double *P, size_t n, const double *Q, size_t nq) {
    uf_error err;
    uf_error_clear(&err);
    geo_kdtree *t = geo_kdtree_new(P, n, &err);
    CHECK(t);
    if (!t) return 0;
    size_t *idx = malloc(sizeof *idx * nq);
    double *dist = malloc(sizeof *dist * nq);
    geo_kdtree_nearest(t, Q, nq, idx, dist);
    int bad = 0;
    for (size_t i = 0; i < nq; i++) {
        double d;
        size_t b = brute(P, n, Q + 3 * i, &d);
        if (idx[i] != b || dist[i] != d) {
            if (bad++ < 3) printf("  query %zu: tree %zu (%.17g), brute %zu (%.17g)\n", i, idx[i], dist[i], b, d);
        }
    }
    free(idx), free(dist);
    geo_kdtree_free(t);
    return bad == 0;
}

static void nearest_neighbours_equal_brute_force_on_random_clouds(void) {
    uint64_t s = 1;
    for (int trial = 0; trial < 4; trial++) {
        size_t n = trial == 0 ? 1 : (size_t)(500 + 2500 * trial), nq = 3000;
        double *P = malloc(sizeof *P * 3 * n), *Q = malloc(sizeof *Q * 3 * nq);
        for (size_t k = 0; k < 3 * n; k++) P[k] = 100 * rnd(&s) - 20;
        for (size_t k = 0; k < 3 * nq; k++) Q[k] = 140 * rnd(&s) - 40; /* inside and outside the cloud */
        /* queries exactly on points too */
        for (size_t i = 0; i < nq / 4; i++)
            for (int d = 0; d < 3; d++) Q[3 * i + d] = P[3 * (i % n) + d];
        CHECK(matches_brute_force(P, n, Q, nq));
        free(P), free(Q);
    }
}

static void ties_and_duplicates_go_to_the_lowest_index(void) {
    /* an integer lattice listed three times over in shuffled order: every lattice query has 3
     * points at distance 0, half-integer queries have up to 8·3 equidistant points */
    uint64_t s = 7;
    int m = 9;
    size_t n = 3 * (size_t)(m * m * m);
    double *P = malloc(sizeof *P * 3 * n);
    size_t *ord = malloc(sizeof *ord * n);
    for (size_t k = 0; k < n; k++) ord[k] = k;
    for (size_t k = n - 1; k > 0; k--) {
        size_t r = (size_t)(rnd(&s) * (double)(k + 1)), t = ord[k];
        ord[k] = ord[r], ord[r] = t;
    }
    for (size_t k = 0; k < n; k++) {
        size_t c = ord[k] % (size_t)(m * m * m);
        P[3 * k] = (double)(c % (size_t)m), P[3 * k + 1] = (double)(c / (size_t)m % (size_t)m);
        P[3 * k + 2] = (double)(c / (size_t)(m * m));
    }
    size_t nq = 4000;
    double *Q = malloc(sizeof *Q * 3 * nq);
    for (size_t i = 0; i < nq; i++)
        for (int d = 0; d < 3; d++) Q[3 * i + d] = floor(rnd(&s) * 2 * (m + 2)) / 2 - 1; /* steps of ½ */
    CHECK(matches_brute_force(P, n, Q, nq));
    /* all points equal: always index 0 */
    for (size_t k = 0; k < 3 * n; k++) P[k] = 3.5;
    CHECK(matches_brute_force(P, n, Q, nq));
    free(P), free(Q), free(ord);
}

/* The mean of the k smallest distances from q to P, by sorting all n (brute force), summed
 * from the nearest out as geo_kdtree_knn_mean sums. */
static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double knn_mean_brute(const double *P, size_t n, const double *q, int k, double *scratch) {
    for (size_t j = 0; j < n; j++) {
        double dx = q[0] - P[3 * j], dy = q[1] - P[3 * j + 1], dz = q[2] - P[3 * j + 2];
        scratch[j] = dx * dx + dy * dy + dz * dz;
    }
    qsort(scratch, n, sizeof *scratch, cmp_double);
    double s = 0;
    for (int j = 0; j < k; j++) s += sqrt(scratch[j]);
    return s / k;
}

/* remove_nonshrinkwrap_triangles' nearest_k: the mean distance to the k nearest points equals
 * brute force exactly, on random clouds and on a lattice full of ties; k = 1 is the nearest
 * distance; k past the cloud's size is refused. */
static void k_nearest_mean_distances_equal_brute_force(void) {
    uint64_t s = 3;
    const int ks[] = {1, 2, 3, 7, 16, 50};
    for (int trial = 0; trial < 2; trial++) {
        size_t n = trial ? 729 : 2000, nq = 500;
        double *P = malloc(sizeof *P * 3 * n), *Q = malloc(sizeof *Q * 3 * nq), *sc = malloc(sizeof *sc * n);
        double *m = malloc(sizeof *m * nq), *d1 = malloc(sizeof *d1 * nq);
        for (size_t j = 0; j < n; j++)
            for (int d = 0; d < 3; d++)
                P[3 * j + d] = trial ? (double)(j / (d == 0 ? 1 : d == 1 ? 9 : 81) % 9) : 100 * rnd(&s) - 20;
        for (size_t k = 0; k < 3 * nq; k++) Q[k] = trial ? floor(rnd(&s) * 22) / 2 - 1 : 140 * rnd(&s) - 40;
        for (size_t c = 0; c < sizeof ks / sizeof ks[0]; c++) {
            uf_error err = {0};
            geo_kdtree *t = geo_kdtree_new(P, n, &err);
            CHECK_OK(geo_kdtree_knn_mean(t, Q, nq, ks[c], m, &err), &err);
            int bad = 0;
            for (size_t i = 0; i < nq; i++) bad += m[i] != knn_mean_brute(P, n, Q + 3 * i, ks[c], sc);
            CHECK_INT(bad, 0);
            if (ks[c] == 1) {
                geo_kdtree_nearest(t, Q, nq, NULL, d1);
                CHECK(!memcmp(d1, m, sizeof *m * nq));
            }
            CHECK_INT(geo_kdtree_knn_mean(t, Q, nq, (int)n + 1, m, &err), UF_EINVAL);
            CHECK_INT(geo_kdtree_knn_mean(t, Q, nq, 0, m, &err), UF_EINVAL);
            geo_kdtree_free(t);
        }
        free(P), free(Q), free(sc), free(m), free(d1);
    }
}

static double chamfer_brute(const double *A, size_t na, const double *B, size_t nb) {
    double s1 = 0, s2 = 0, d;
    for (size_t i = 0; i < nb; i++) brute(A, na, B + 3 * i, &d), s1 += d;
    for (size_t i = 0; i < na; i++) brute(B, nb, A + 3 * i, &d), s2 += d;
    return s1 / (double)nb + s2 / (double)na;
}

static void chamfer_is_the_sum_of_the_two_mean_distances(void) {
    uf_error err;
    uf_error_clear(&err);
    /* hand case: A = {0, 10 e_x}, B = {3 e_y}: B→A 3; A→B (3 + √109)/2 */
    double A[] = {0, 0, 0, 10, 0, 0}, B[] = {0, 3, 0}, c = 0;
    CHECK_OK(geo_chamfer_distance(A, 2, NULL, B, 1, NULL, &c, &err), &err);
    CHECK_NEAR(c, 3 + (3 + sqrt(109)) / 2, 1e-14);
    /* random clouds, with and without prebuilt trees, against brute force */
    uint64_t s = 3;
    size_t na = 2000, nb = 3100;
    double *P = malloc(sizeof *P * 3 * na), *Q = malloc(sizeof *Q * 3 * nb);
    for (size_t k = 0; k < 3 * na; k++) P[k] = 50 * rnd(&s);
    for (size_t k = 0; k < 3 * nb; k++) Q[k] = 40 * rnd(&s) + 5;
    double ref = chamfer_brute(P, na, Q, nb), c1 = 0, c2 = 0;
    geo_kdtree *ta = geo_kdtree_new(P, na, &err), *tb = geo_kdtree_new(Q, nb, &err);
    CHECK_OK(geo_chamfer_distance(P, na, NULL, Q, nb, NULL, &c1, &err), &err);
    CHECK_OK(geo_chamfer_distance(P, na, ta, Q, nb, tb, &c2, &err), &err);
    CHECK_NEAR(c1, ref, 1e-12 * ref);
    CHECK(c1 == c2);
    /* symmetric in its arguments, zero on itself */
    CHECK_OK(geo_chamfer_distance(Q, nb, tb, P, na, ta, &c2, &err), &err);
    CHECK_NEAR(c2, c1, 1e-12 * c1);
    CHECK_OK(geo_chamfer_distance(P, na, ta, P, na, ta, &c2, &err), &err);
    CHECK(c2 == 0);
    geo_kdtree_free(ta), geo_kdtree_free(tb);
    free(P), free(Q);
}

static void chamfer_and_indices_agree_with_scipy_ckdtree(void) {
    if (!pycheck_available("scipy cKDTree chamfer")) return;
    uint64_t s = 11;
    size_t na = 700, nb = 900;
    double *P = malloc(sizeof *P * 3 * na), *Q = malloc(sizeof *Q * 3 * nb);
    for (size_t k = 0; k < 3 * na; k++) P[k] = 30 * rnd(&s);
    for (size_t k = 0; k < 3 * nb; k++) Q[k] = 30 * rnd(&s) + 4;
    char *dir = pycheck_dir();
    CHECK(!pycheck_write(dir, "A.bin", P, sizeof *P * 3 * na));
    CHECK(!pycheck_write(dir, "B.bin", Q, sizeof *Q * 3 * nb));
    CHECK(!pycheck_run(dir, "from scipy.spatial import cKDTree as T\n"
                            "A = np.fromfile('A.bin').reshape(-1, 3); B = np.fromfile('B.bin').reshape(-1, 3)\n"
                            "d1, i1 = T(A).query(B); d2, _ = T(B).query(A)\n"
                            "np.array([d1.mean() + d2.mean()]).tofile('c.bin')\n"
                            "i1.astype(np.int64).tofile('i.bin')\n"));
    double py = -1, c = 0;
    int64_t *pi = malloc(sizeof *pi * nb);
    CHECK(!pycheck_read(dir, "c.bin", &py, sizeof py));
    CHECK(!pycheck_read(dir, "i.bin", pi, sizeof *pi * nb));
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_chamfer_distance(P, na, NULL, Q, nb, NULL, &c, &err), &err);
    CHECK_NEAR(c, py, 1e-12 * py);
    geo_kdtree *t = geo_kdtree_new(P, na, &err);
    size_t *idx = malloc(sizeof *idx * nb);
    geo_kdtree_nearest(t, Q, nb, idx, NULL);
    int same = 0;
    for (size_t i = 0; i < nb; i++) same += (int64_t)idx[i] == pi[i];
    CHECK_INT(same, nb); /* random clouds: no ties, so any exact tree agrees */
    geo_kdtree_free(t);
    pycheck_done(dir);
    free(P), free(Q), free(pi), free(idx);
}

static void bad_inputs_are_reported(void) {
    uf_error err;
    uf_error_clear(&err);
    double P[] = {0, 0, 0, NAN, 1, 1}, c;
    CHECK(!geo_kdtree_new(P, 2, &err));
    CHECK_INT(err.code, UF_EINVAL);
    uf_error_clear(&err);
    CHECK(!geo_kdtree_new(P, 0, &err));
    CHECK_INT(err.code, UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_chamfer_distance(P, 1, NULL, P, 0, NULL, &c, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_chamfer_distance(P, 1, NULL, P, 2, NULL, &c, &err), UF_EINVAL);
    uf_error_clear(&err);
    geo_kdtree *t = geo_kdtree_new(P, 1, &err);
    CHECK_INT(geo_chamfer_distance(P, 1, NULL, P + 3, 1, t, &c, &err), UF_EINVAL); /* NaN point */
    uf_error_clear(&err);
    size_t idx = 7;
    double d = 0;
    geo_kdtree_nearest(t, P + 3, 1, &idx, &d);
    CHECK(idx == 0 && isnan(d));
    geo_kdtree_free(t);
    geo_kdtree_free(NULL);
}

int main(void) {
    UF_RUN(nearest_neighbours_equal_brute_force_on_random_clouds);
    UF_RUN(ties_and_duplicates_go_to_the_lowest_index);
    UF_RUN(k_nearest_mean_distances_equal_brute_force);
    UF_RUN(chamfer_is_the_sum_of_the_two_mean_distances);
    UF_RUN(chamfer_and_indices_agree_with_scipy_ckdtree);
    UF_RUN(bad_inputs_are_reported);
    return uf_test_done();
}
