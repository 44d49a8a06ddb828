/* tests/cgal/cgal_shim_test.c: the CGAL shim — remesh, alpha wrap, simplification,
 * components, self-intersection, AABB closest points (against brute force), and CGAL
 * exceptions on degenerate input coming back as errors. */
#include <stdlib.h>
#include <string.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

static const double kC[3] = {1.5, -2.0, 0.25};

typedef struct tmesh {
    double *V;
    int32_t *F;
    int nv, nf;
} tmesh;

static void tfree(tmesh *m) {
    free(m->V);
    free(m->F);
    memset(m, 0, sizeof *m);
}

/* Closed, consistently wound, outward, Euler number chi. */
static void check_closed_surface(const tmesh *m, long long chi) {
    geo_edge_stats s;
    long long e = 0;
    uf_error err = {0};
    CHECK(m->nf > 0);
    CHECK_OK(geo_edge_stats_compute(m->F, m->nf, &s, &err), &err);
    CHECK(s.watertight);
    CHECK(s.winding_consistent);
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &e, &err), &err);
    CHECK_INT(e, chi);
    CHECK(geo_signed_volume(m->V, m->F, m->nf) > 0);
}

static double dist3(const double *a, const double *b) {
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static void version_should_be_cgal_5(void) {
    const char *v = geo_cgal_version();
    CHECK(v && v[0] == '5' && v[1] == '.');
}

static void isotropic_remesh_should_give_edges_near_target_on_the_sphere(void) {
    tmesh in = {0}, out = {0};
    const double R = 10, L = 1.2;
    make_icosphere(3, R, kC, &in.V, &in.nv, &in.F, &in.nf);
    uf_error err = {0};
    CHECK_OK(geo_cgal_isotropic_remesh(in.V, in.nv, in.F, in.nf, L, 5, &out.V, &out.nv, &out.F, &out.nf, &err), &err);
    check_closed_surface(&out, 2);
    /* vertex count from the area: V ≈ A/(0.866 L²) */
    double expect = 4 * M_PI * R * R / (0.866 * L * L);
    CHECK(out.nv > 0.7 * expect && out.nv < 1.3 * expect);
    /* edges in [0.8 L, 4/3 L] for most; every vertex near the input surface (projection) */
    int in_range = 0, total = 0;
    for (int f = 0; f < out.nf; f++)
        for (int j = 0; j < 3; j++) {
            double l = dist3(out.V + 3 * out.F[3 * f + j], out.V + 3 * out.F[3 * f + (j + 1) % 3]);
            in_range += l >= 0.7 * L && l <= 1.4 * L;
            total++;
        }
    CHECK(in_range > 0.9 * total);
    double worst = 0;
    for (int i = 0; i < out.nv; i++) worst = fmax(worst, fabs(dist3(out.V + 3 * i, kC) - R));
    CHECK(worst < 0.05 * R); /* the icosphere's chords sag by < R(1 − cos(θ/2)) ≈ 0.6% */
    tfree(&in);
    tfree(&out);
}

static void remesh_should_reject_a_non_manifold_edge(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    const int32_t F[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    tmesh out = {0};
    uf_error err = {0};
    int rc = geo_cgal_isotropic_remesh(V, 5, F, 3, 0.5, 1, &out.V, &out.nv, &out.F, &out.nf, &err);
    CHECK_INT(rc, UF_EINVAL);
    CHECK(strstr(err.msg, "face 2") != NULL);
    CHECK(out.V == NULL && out.nv == 0);
    uf_error_clear(&err);
    CHECK_INT(geo_cgal_isotropic_remesh(V, 5, F, 2, 0, 1, &out.V, &out.nv, &out.F, &out.nf, &err), UF_EINVAL);
}

static void alpha_wrap_should_enclose_the_points_in_a_closed_outward_surface(void) {
    tmesh in = {0}, out = {0};
    const double R = 5, alpha = 1.0, offset = 0.1;
    make_icosphere(3, R, kC, &in.V, &in.nv, &in.F, &in.nf);
    uf_error err = {0};
    CHECK_OK(geo_cgal_alpha_wrap_points(in.V, in.nv, alpha, offset, &out.V, &out.nv, &out.F, &out.nf, &err), &err);
    check_closed_surface(&out, 2);
    /* the wrap is about `offset` outside the points: its vertices' distance to the nearest point */
    double lo = 1e9, hi = 0;
    for (int i = 0; i < out.nv; i++) {
        double d = 1e9;
        for (int j = 0; j < in.nv; j++) d = fmin(d, dist3(out.V + 3 * i, in.V + 3 * j));
        lo = fmin(lo, d);
        hi = fmax(hi, d);
    }
    CHECK(lo > 0.5 * offset);
    CHECK(hi < offset + alpha);
    /* it encloses the sphere: volume above the inscribed polyhedron's */
    CHECK(geo_signed_volume(out.V, out.F, out.nf) > geo_signed_volume(in.V, in.F, in.nf));
    tfree(&in);
    tfree(&out);
}

static void edge_collapse_should_reach_the_face_target_and_keep_the_topology(void) {
    tmesh in = {0}, out = {0};
    make_icosphere(3, 4, kC, &in.V, &in.nv, &in.F, &in.nf);
    uf_error err = {0};
    int target = (int)(0.5 * in.nf);
    CHECK_OK(geo_cgal_simplify_edge_collapse(in.V, in.nv, in.F, in.nf, target, &out.V, &out.nv, &out.F, &out.nf, &err),
             &err);
    CHECK(out.nf <= target && out.nf >= target - 2);
    check_closed_surface(&out, 2);
    tfree(&in);
    tfree(&out);
}

/* two icospheres, the second shifted by `shift` along x0 */
static void two_spheres(double shift, tmesh *m, int *nf1) {
    tmesh a = {0};
    make_icosphere(2, 3, kC, &a.V, &a.nv, &a.F, &a.nf);
    m->nv = 2 * a.nv;
    m->nf = 2 * a.nf;
    m->V = malloc(3 * (size_t)m->nv * sizeof *m->V);
    m->F = malloc(3 * (size_t)m->nf * sizeof *m->F);
    memcpy(m->V, a.V, 3 * (size_t)a.nv * sizeof *a.V);
    memcpy(m->F, a.F, 3 * (size_t)a.nf * sizeof *a.F);
    for (int i = 0; i < a.nv; i++)
        for (int k = 0; k < 3; k++) m->V[3 * (a.nv + i) + k] = a.V[3 * i + k] + (k == 0 ? shift : 0);
    for (int i = 0; i < 3 * a.nf; i++) m->F[3 * a.nf + i] = a.F[i] + a.nv;
    *nf1 = a.nf;
    tfree(&a);
}

static void connected_components_should_match_the_c_labels(void) {
    tmesh m = {0};
    int nf1, n = 0, n2 = 0;
    two_spheres(10, &m, &nf1);
    int32_t *lab = malloc((size_t)m.nf * sizeof *lab), *lab2 = malloc((size_t)m.nf * sizeof *lab2);
    uf_error err = {0};
    CHECK_OK(geo_cgal_connected_components(m.V, m.nv, m.F, m.nf, lab, &n, &err), &err);
    CHECK_OK(geo_face_components(m.F, m.nf, lab2, &n2, &err), &err);
    CHECK_INT(n, 2);
    CHECK_INT(n2, 2);
    int same = 1;
    for (int f = 0; f < m.nf; f++) same &= lab[f] == lab2[f] && lab[f] == (f >= nf1);
    CHECK(same);
    free(lab);
    free(lab2);
    tfree(&m);
}

static void self_intersection_should_find_only_pairs_across_overlapping_spheres(void) {
    tmesh m = {0};
    int nf1, hit = -1, np = 0;
    int32_t *pairs = NULL;
    uf_error err = {0};
    two_spheres(10, &m, &nf1);
    CHECK_OK(geo_cgal_self_intersections(m.V, m.nv, m.F, m.nf, &hit, NULL, NULL, &err), &err);
    CHECK_INT(hit, 0);
    tfree(&m);
    two_spheres(3, &m, &nf1); /* radius 3, centres 3 apart: they cross on a circle */
    CHECK_OK(geo_cgal_self_intersections(m.V, m.nv, m.F, m.nf, &hit, &pairs, &np, &err), &err);
    CHECK_INT(hit, 1);
    CHECK(np > 10);
    int across = 1;
    for (int i = 0; i < np; i++) across &= pairs[2 * i] < nf1 && pairs[2 * i + 1] >= nf1;
    CHECK(across);
    free(pairs);
    tfree(&m);
}

/* Ericson's closest point on triangle abc (Real-Time Collision Detection §5.1.5). */
static void closest_on_triangle(const double *p, const double *a, const double *b, const double *c, double *q) {
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    for (int k = 0; k < 3; k++) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], ap[k] = p[k] - a[k];
#define DOT(u, v) ((u)[0] * (v)[0] + (u)[1] * (v)[1] + (u)[2] * (v)[2])
    double d1 = DOT(ab, ap), d2 = DOT(ac, ap);
    if (d1 <= 0 && d2 <= 0) { memcpy(q, a, 3 * sizeof *q); return; }
    for (int k = 0; k < 3; k++) bp[k] = p[k] - b[k];
    double d3 = DOT(ab, bp), d4 = DOT(ac, bp);
    if (d3 >= 0 && d4 <= d3) { memcpy(q, b, 3 * sizeof *q); return; }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) { double v = d1 / (d1 - d3); for (int k = 0; k < 3; k++) q[k] = a[k] + v * ab[k]; return; }
    for (int k = 0; k < 3; k++) cp[k] = p[k] - c[k];
    double d5 = DOT(ab, cp), d6 = DOT(ac, cp);
    if (d6 >= 0 && d5 <= d6) { memcpy(q, c, 3 * sizeof *q); return; }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) { double w = d2 / (d2 - d6); for (int k = 0; k < 3; k++) q[k] = a[k] + w * ac[k]; return; }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++) q[k] = b[k] + w * (c[k] - b[k]);
        return;
    }
    double den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
#undef DOT
}

static void aabb_closest_should_match_brute_force(void) {
    tmesh m = {0};
    make_icosphere(2, 4, kC, &m.V, &m.nv, &m.F, &m.nf);
    uf_error err = {0};
    geo_cgal_aabb *t = geo_cgal_aabb_new(m.V, m.nv, m.F, m.nf, &err);
    CHECK(t != NULL);
    enum { NQ = 300 };
    double Q[3 * NQ], P[3 * NQ], d2[NQ];
    int32_t fid[NQ];
    uint64_t s = 12345;
    for (int i = 0; i < 3 * NQ; i++) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        Q[i] = kC[i % 3] + ((double)(s >> 11) * 0x1.0p-53 - 0.5) * 14;
    }
    CHECK_OK(geo_cgal_aabb_closest(t, Q, NQ, P, fid, d2, &err), &err);
    int ok = 1, face_ok = 1;
    for (int i = 0; i < NQ; i++) {
        double best = 1e300;
        for (int f = 0; f < m.nf; f++) {
            double q[3];
            closest_on_triangle(Q + 3 * i, m.V + 3 * m.F[3 * f], m.V + 3 * m.F[3 * f + 1], m.V + 3 * m.F[3 * f + 2], q);
            double d = dist3(q, Q + 3 * i);
            if (d < best) best = d;
            if (f == fid[i]) face_ok &= dist3(q, P + 3 * i) < 1e-9;
        }
        ok &= fabs(sqrt(d2[i]) - best) < 1e-9 && fabs(dist3(P + 3 * i, Q + 3 * i) - best) < 1e-9;
    }
    CHECK(ok);
    CHECK(face_ok);
    geo_cgal_aabb_free(t);
    geo_cgal_aabb_free(NULL);
    tfree(&m);
}

static void degenerate_input_should_become_an_error_not_an_abort(void) {
    /* alpha 1e300 (its square overflows) and 1e-170 (its square underflows): CGAL's alpha
     * wrap fails a precondition and throws; the shim must return the error */
    const double P[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double alphas[2] = {1e300, 1e-170};
    for (int i = 0; i < 2; i++) {
        tmesh out = {0};
        uf_error err = {0};
        int rc = geo_cgal_alpha_wrap_points(P, 4, alphas[i], alphas[i], &out.V, &out.nv, &out.F, &out.nf, &err);
        CHECK_INT(rc, UF_ENUMERIC);
        CHECK(strstr(err.msg, "cgal failed in alpha wrap") != NULL);
        CHECK(out.V == NULL && out.F == NULL && out.nv == 0 && out.nf == 0);
    }
    /* what would crash or hang CGAL is refused before: huge coordinates, a tiny target edge */
    uf_error err = {0};
    tmesh out = {0};
    const double Pbig[6] = {0, 0, 0, 1e200, 0, 0};
    CHECK_INT(geo_cgal_alpha_wrap_points(Pbig, 2, 1, 1, &out.V, &out.nv, &out.F, &out.nf, &err), UF_EINVAL);
    const double Vq[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t Fq[] = {0, 1, 2, 2, 1, 3};
    uf_error_clear(&err);
    CHECK_INT(geo_cgal_isotropic_remesh(Vq, 4, Fq, 2, 1e-300, 1, &out.V, &out.nv, &out.F, &out.nf, &err), UF_EINVAL);
    /* a mesh of only degenerate faces has no tree */
    const double V[] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const int32_t F[] = {0, 1, 2};
    uf_error_clear(&err);
    CHECK(geo_cgal_aabb_new(V, 3, F, 1, &err) == NULL);
    CHECK_INT(err.code, UF_EINVAL);
}

int main(void) {
    UF_RUN(version_should_be_cgal_5);
    UF_RUN(isotropic_remesh_should_give_edges_near_target_on_the_sphere);
    UF_RUN(remesh_should_reject_a_non_manifold_edge);
    UF_RUN(alpha_wrap_should_enclose_the_points_in_a_closed_outward_surface);
    UF_RUN(edge_collapse_should_reach_the_face_target_and_keep_the_topology);
    UF_RUN(connected_components_should_match_the_c_labels);
    UF_RUN(self_intersection_should_find_only_pairs_across_overlapping_spheres);
    UF_RUN(aabb_closest_should_match_brute_force);
    UF_RUN(degenerate_input_should_become_an_error_not_an_abort);
    return uf_test_done();
}
