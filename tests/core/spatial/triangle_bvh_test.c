/* tests/core/spatial/triangle_bvh_test.c: the triangle BVH against brute force, Ericson's routine
 * against dense sampling of the triangle, and trimesh's tie rule. */
#include "stages/core/spatial/triangle_bvh.h"

#include <math.h>
#include <stdlib.h>

#include "tests/core/icosphere.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static double d2(const double a[3], const double b[3]) {
    double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return x * x + y * y + z * z;
}

static void the_closest_point_should_beat_every_sample_of_the_triangle(void) {
    pyc_rng rng = {11};
    for (int t = 0; t < 200; t++) {
        double P[3][3], q[3], c[3];
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) P[k][d] = pyc_uniform(&rng) * 2 - 1;
        for (int d = 0; d < 3; d++) q[d] = pyc_uniform(&rng) * 4 - 2;
        geo_closest_point_triangle(q, P[0], P[1], P[2], c);
        double best = d2(q, c);
        for (int i = 0; i <= 60; i++)
            for (int j = 0; i + j <= 60; j++) {
                double u = i / 60.0, v = j / 60.0, s[3];
                for (int d = 0; d < 3; d++) s[d] = P[0][d] + u * (P[1][d] - P[0][d]) + v * (P[2][d] - P[0][d]);
                CHECK(best <= d2(q, s) + 1e-12);
            }
        /* c lies in the triangle: barycentric coordinates in [0, 1] */
        double e0[3], e1[3], w[3];
        for (int d = 0; d < 3; d++) e0[d] = P[1][d] - P[0][d], e1[d] = P[2][d] - P[0][d], w[d] = c[d] - P[0][d];
        double a = e0[0] * e0[0] + e0[1] * e0[1] + e0[2] * e0[2], b = e0[0] * e1[0] + e0[1] * e1[1] + e0[2] * e1[2];
        double cc = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
        double p = w[0] * e0[0] + w[1] * e0[1] + w[2] * e0[2], r = w[0] * e1[0] + w[1] * e1[1] + w[2] * e1[2];
        double den = a * cc - b * b, u = (cc * p - b * r) / den, v = (a * r - b * p) / den;
        CHECK(u >= -1e-9 && v >= -1e-9 && u + v <= 1 + 1e-9);
    }
}

static void the_tree_should_agree_with_brute_force(void) {
    const double o[3] = {0.1, -0.2, 0.3};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(3, 1.5, o, &V, &nv, &F, &nf);
    pyc_rng rng = {5};
    for (int i = 0; i < nv; i++) /* roughen, so ties are rare and distances distinct */
        for (int d = 0; d < 3; d++) V[3 * i + d] += 0.02 * (pyc_uniform(&rng) - 0.5);
    geo_tri_bvh b = {0};
    uf_error err = {0};
    CHECK_OK(geo_tri_bvh_build(V, nv, F, nf, &b, &err), &err);
    int worse = 0;
    for (int t = 0; t < 2000; t++) {
        double q[3], c[3], dq;
        for (int d = 0; d < 3; d++) q[d] = o[d] + (pyc_uniform(&rng) * 2 - 1) * (t % 2 ? 3.0 : 1.6);
        int32_t f = geo_tri_bvh_closest(&b, q, c, &dq);
        double best = INFINITY;
        for (int g = 0; g < nf; g++) {
            double p[3];
            geo_closest_point_triangle(q, V + 3 * F[3 * g], V + 3 * F[3 * g + 1], V + 3 * F[3 * g + 2], p);
            best = fmin(best, d2(q, p));
        }
        CHECK(f >= 0 && f < nf);
        worse += !(dq <= best + 1e-8); /* the tie rule may pick a face within 1e-8 */
        CHECK_NEAR(dq, d2(q, c), 1e-15);
    }
    CHECK_INT(worse, 0);
    geo_tri_bvh_free(&b);
    free(V), free(F);
}

/* Two faces at the same distance: the one whose normal faces the query wins. */
static void a_tie_should_go_to_the_face_that_faces_the_query(void) {
    /* a roof: two triangles sharing the edge x = 0, y ∈ [−1, 1], tilted ±45° */
    const double V[] = {0, -1, 0, 0, 1, 0, -1, 0, -1, 1, 0, -1};
    const int32_t F[] = {0, 1, 2, /* normal up-left  */ 0, 3, 1 /* normal up-right */};
    geo_tri_bvh b = {0};
    uf_error err = {0};
    CHECK_OK(geo_tri_bvh_build(V, 4, F, 2, &b, &err), &err);
    double nl = b.normal[2], nr = b.normal[5];
    CHECK(nl > 0 && nr > 0);
    const double ql[3] = {-0.01, 0, 1}, qr[3] = {0.01, 0, 1};
    CHECK_INT(geo_tri_bvh_closest(&b, ql, NULL, NULL), 0);
    CHECK_INT(geo_tri_bvh_closest(&b, qr, NULL, NULL), 1);
    geo_tri_bvh_free(&b);
}

static void bad_faces_should_be_errors(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int32_t F[] = {0, 1, 3};
    geo_tri_bvh b = {0};
    uf_error err = {0};
    CHECK_INT(geo_tri_bvh_build(V, 3, F, 1, &b, &err), UF_EINVAL);
    CHECK_STR(err.msg, "face 0 has vertex index 3 out of range (3 vertices)");
    geo_tri_bvh_free(NULL);
}

int main(void) {
    UF_RUN(the_closest_point_should_beat_every_sample_of_the_triangle);
    UF_RUN(the_tree_should_agree_with_brute_force);
    UF_RUN(a_tie_should_go_to_the_face_that_faces_the_query);
    UF_RUN(bad_faces_should_be_errors);
    return uf_test_done();
}
