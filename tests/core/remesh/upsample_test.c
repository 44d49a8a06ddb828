/* tests/core/remesh/upsample_test.c: inplane, loop and barycentric subdivision — libigl's order on
 * a hand-worked two-triangle mesh, counts on closed meshes, exact volume and geometry rules. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/upsample.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

static const double kC[3] = {0.5, 1.0, -2.0};

static void inplane_should_number_midpoints_in_face_edge_order(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t F[] = {0, 1, 2, 2, 1, 3};
    /* by the rule of upsample.h: face 0 numbers (0,1)=4, (1,2)=5, (2,0)=6; face 1 meets (2,1)=5
     * again, then (1,3)=7, (3,2)=8 */
    const int32_t want[] = {0, 4, 6, 1, 5, 4, 4, 5, 6, 5, 2, 6, 2, 5, 8, 1, 7, 5, 5, 7, 8, 7, 3, 8};
    double *Vo;
    int32_t *Fo;
    int nv, nf;
    uf_error err = {0};
    CHECK_OK(geo_upsample(V, 4, F, 2, GEO_UPSAMPLE_INPLANE, &Vo, &nv, &Fo, &nf, &err), &err);
    CHECK_INT(nv, 9);
    CHECK_INT(nf, 8);
    CHECK(memcmp(Fo, want, sizeof want) == 0);
    CHECK(memcmp(Vo, V, sizeof V) == 0);
    CHECK_NEAR(Vo[3 * 5], 0.5, 0);
    CHECK_NEAR(Vo[3 * 5 + 1], 0.5, 0);
    CHECK_NEAR(Vo[3 * 8], 0.5, 0);
    CHECK_NEAR(Vo[3 * 8 + 1], 1, 0);
    free(Vo);
    free(Fo);
}

static void inplane_on_a_closed_sphere_should_give_4v_minus_6_and_keep_the_volume(void) {
    double *V, *Vo;
    int32_t *F, *Fo;
    int nv, nf, nvo, nfo;
    make_icosphere(2, 3, kC, &V, &nv, &F, &nf);
    uf_error err = {0};
    CHECK_OK(geo_upsample(V, nv, F, nf, GEO_UPSAMPLE_INPLANE, &Vo, &nvo, &Fo, &nfo, &err), &err);
    CHECK_INT(nvo, 4 * nv - 6);
    CHECK_INT(nfo, 4 * nf);
    geo_edge_stats s;
    CHECK_OK(geo_edge_stats_compute(Fo, nfo, &s, &err), &err);
    CHECK(s.watertight && s.winding_consistent);
    CHECK_NEAR(geo_signed_volume(Vo, Fo, nfo), geo_signed_volume(V, F, nf), 1e-9);
    free(Vo);
    free(Fo);
    free(V);
    free(F);
}

static void loop_should_apply_warren_weights_and_shrink_into_the_hull(void) {
    double *V, *Vo;
    int32_t *F, *Fo;
    int nv, nf, nvo, nfo;
    make_icosphere(0, 1, kC, &V, &nv, &F, &nf); /* icosahedron: every vertex has valence 5 */
    uf_error err = {0};
    CHECK_OK(geo_upsample(V, nv, F, nf, GEO_UPSAMPLE_LOOP, &Vo, &nvo, &Fo, &nfo, &err), &err);
    CHECK_INT(nvo, 4 * nv - 6);
    CHECK_INT(nfo, 4 * nf);
    /* vertex 0: (1 − 5β) v + β Σ neighbours, β = 3/40; the icosahedron's neighbours of a vertex
     * sum to 5 (c + (v − c)/√5) — so new v0 − c = (1 − 5β + 5β/√5)(v0 − c) */
    double beta = 3.0 / 40, f = 1 - 5 * beta + 5 * beta / sqrt(5);
    for (int k = 0; k < 3; k++) CHECK_NEAR(Vo[k] - kC[k], f * (V[k] - kC[k]), 1e-12);
    /* edge vertex of face 0's first edge: 3/8 (a + b) + 1/8 (c + d) — its distance to the centre
     * is below 1 (inside the hull) and above the plain midpoint's */
    double r = 0, rm = 0;
    for (int k = 0; k < 3; k++) {
        double m = 0.5 * (V[3 * F[0] + k] + V[3 * F[1] + k]) - kC[k], d = Vo[3 * nv + k] - kC[k];
        r += d * d;
        rm += m * m;
    }
    CHECK(sqrt(r) < 1 && sqrt(r) < sqrt(rm));
    /* translation invariance (the weights of every new vertex sum to one) */
    double *W, *Wo;
    int32_t *Go;
    int nwo, ngo;
    W = malloc(3 * (size_t)nv * sizeof *W);
    for (int i = 0; i < 3 * nv; i++) W[i] = V[i] + 7.0 * (i % 3 + 1);
    CHECK_OK(geo_upsample(W, nv, F, nf, GEO_UPSAMPLE_LOOP, &Wo, &nwo, &Go, &ngo, &err), &err);
    double dev = 0;
    for (int i = 0; i < 3 * nvo; i++) dev = fmax(dev, fabs(Wo[i] - 7.0 * (i % 3 + 1) - Vo[i]));
    CHECK(dev < 1e-12);
    free(W);
    free(Wo);
    free(Go);
    free(Vo);
    free(Fo);
    free(V);
    free(F);
}

static void loop_should_keep_boundary_curves_on_the_boundary_rule(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t F[] = {0, 1, 2, 2, 1, 3};
    double *Vo;
    int32_t *Fo;
    int nv, nf;
    uf_error err = {0};
    CHECK_OK(geo_upsample(V, 4, F, 2, GEO_UPSAMPLE_LOOP, &Vo, &nv, &Fo, &nf, &err), &err);
    /* every old vertex is on the boundary: 3/4 v + 1/8 (b1 + b2); vertex 0's boundary
     * neighbours are 1 and 2 → (1/8, 1/8) */
    CHECK_NEAR(Vo[0], 0.125, 1e-15);
    CHECK_NEAR(Vo[1], 0.125, 1e-15);
    /* the interior edge (1,2): 3/8 (v1 + v2) + 1/8 (v0 + v3) = (0.5, 0.5) */
    CHECK_NEAR(Vo[3 * 5], 0.5, 1e-15);
    CHECK_NEAR(Vo[3 * 5 + 1], 0.5, 1e-15);
    for (int i = 0; i < nv; i++) CHECK(Vo[3 * i + 2] == 0); /* flat stays flat */
    free(Vo);
    free(Fo);
}

static void barycenter_should_append_face_centres_and_split_in_three(void) {
    double *V, *Vo;
    int32_t *F, *Fo;
    int nv, nf, nvo, nfo;
    make_icosphere(1, 2, kC, &V, &nv, &F, &nf);
    uf_error err = {0};
    CHECK_OK(geo_upsample(V, nv, F, nf, GEO_UPSAMPLE_BARYCENTER, &Vo, &nvo, &Fo, &nfo, &err), &err);
    CHECK_INT(nvo, nv + nf);
    CHECK_INT(nfo, 3 * nf);
    CHECK_INT(Fo[0], F[0]);
    CHECK_INT(Fo[1], F[1]);
    CHECK_INT(Fo[2], nv);
    CHECK_INT(Fo[3], F[1]);
    CHECK_INT(Fo[6], F[2]);
    CHECK_INT(Fo[7], F[0]);
    for (int k = 0; k < 3; k++)
        CHECK_NEAR(Vo[3 * nv + k], (V[3 * F[0] + k] + V[3 * F[1] + k] + V[3 * F[2] + k]) / 3, 1e-15);
    CHECK_NEAR(geo_signed_volume(Vo, Fo, nfo), geo_signed_volume(V, F, nf), 1e-9);
    free(Vo);
    free(Fo);
    free(V);
    free(F);
}

static void unknown_method_should_be_an_error(void) {
    geo_upsample_method m;
    uf_error err = {0};
    CHECK_OK(geo_upsample_method_parse("loop", &m, &err), &err);
    CHECK_INT(m, GEO_UPSAMPLE_LOOP);
    CHECK_INT(geo_upsample_method_parse("butterfly", &m, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'butterfly'") != NULL);
}

int main(void) {
    UF_RUN(inplane_should_number_midpoints_in_face_edge_order);
    UF_RUN(inplane_on_a_closed_sphere_should_give_4v_minus_6_and_keep_the_volume);
    UF_RUN(loop_should_apply_warren_weights_and_shrink_into_the_hull);
    UF_RUN(loop_should_keep_boundary_curves_on_the_boundary_rule);
    UF_RUN(barycenter_should_append_face_centres_and_split_in_three);
    UF_RUN(unknown_method_should_be_an_error);
    return uf_test_done();
}
