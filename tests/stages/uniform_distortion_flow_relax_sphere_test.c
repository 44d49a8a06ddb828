/* tests/stages/uniform_distortion_flow_relax_sphere_test.c: the uniform-area relaxation
 * stage: on the conformal sphere of an ellipsoid its first curve value is the mean of
 * (mean face area / face area), computed here independently, the curve falls to the pick,
 * the picked sphere has no inverted face and lies on the sphere; Lloyd relaxation
 * (lloyd_relax_bool) spreads the crowded vertices of that sphere, and off it changes nothing. */
#include <math.h>
#include <string.h>

#include "stages/core/sphere/tutte_sphere.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"

static double area(const double *V, const int32_t *t) {
    const double *a = V + 3 * t[0], *b = V + 3 * t[1], *c = V + 3 * t[2];
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, g[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x = e[1] * g[2] - e[2] * g[1], y = e[2] * g[0] - e[0] * g[2], z = e[0] * g[1] - e[1] * g[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

static void conformal_sphere_of_an_ellipsoid_relaxes_towards_uniform_areas(void) {
    double *V; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 3, 1.5, 1, &V, &nv, &F, &nf);
    geo_tutte_opts o = geo_tutte_opts_default();
    o.min_iter = 5;
    geo_tutte_result t;
    uf_error err;
    CHECK_OK(geo_tutte_sphere(V, nv, F, nf, &o, &t, &err), &err);
    double s = 0, m = 0;
    for (int f = 0; f < nf; f++) s += area(t.U, F + 3 * f);
    for (int f = 0; f < nf; f++) m += (s / nf) / area(t.U, F + 3 * f);
    char *dir = uf_test_tmpdir(), ps[4200];
    uf_harness R;
    uf_harness_run(&R, "uniform_distortion_flow_relax_sphere", "{\"max_iter\": 200, \"stepsize\": 1}",
                   (const char *const[]){"mesh", uv_ply(ps, sizeof ps, dir, "sphere.ply", t.U, nv, F, nf), NULL});
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "distortion_first"), m / nf, 1e-12);
    CHECK_NEAR(uf_harness_metric(&R, "found_minimum"), 1, 0);
    CHECK(uf_harness_metric(&R, "distortion_at_min") < uf_harness_metric(&R, "distortion_first"));
    geo_mesh out;
    uf_harness_read_mesh(&R, "mesh", &out);
    CHECK_INT(geo_count_inverted_faces(out.V, F, nf, 0), 0);
    double worst = 0;
    for (int i = 0; i < out.nv; i++) worst = fmax(worst, fabs(sqrt(out.V[3 * i] * out.V[3 * i] + out.V[3 * i + 1] * out.V[3 * i + 1] + out.V[3 * i + 2] * out.V[3 * i + 2]) - 1));
    CHECK(worst < 1e-12);
    printf("  uniform: %.5f -> %.5f at %g\n", uf_harness_metric(&R, "distortion_first"),
           uf_harness_metric(&R, "distortion_at_min"), uf_harness_metric(&R, "min_area_distort"));
    uf_harness_free(&R);
    geo_mesh_free(&out);
    uv_remove_dir(dir);
    free(dir);
    geo_tutte_result_free(&t);
    free(V), free(F);
}

/* The coefficient of variation of the face areas (std / mean). */
static double area_spread(const double *V, const int32_t *F, int nf) {
    double s = 0, s2 = 0;
    for (int f = 0; f < nf; f++) {
        double a = area(V, F + 3 * f);
        s += a, s2 += a * a;
    }
    double m = s / nf;
    return sqrt(fmax(s2 / nf - m * m, 0)) / m;
}

/* delta 0 and stepsize 0 make the flow's update the identity, so the only change is the Lloyd
 * relaxation after update 0 (k = 0 is a multiple of lloyd_every_iter): the output is v_1. */
static void lloyd_relaxation_should_spread_the_crowded_vertices_of_a_conformal_sphere(void) {
    double *V; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 3, 1.5, 1, &V, &nv, &F, &nf);
    geo_tutte_opts o = geo_tutte_opts_default();
    o.min_iter = 5;
    geo_tutte_result t;
    uf_error err;
    CHECK_OK(geo_tutte_sphere(V, nv, F, nf, &o, &t, &err), &err);
    char *dir = uf_test_tmpdir(), ps[4200];
    const char *in[] = {"mesh", uv_ply(ps, sizeof ps, dir, "sphere.ply", t.U, nv, F, nf), NULL};
    const char *params[3] = {
        "{\"max_iter\": 2, \"delta\": 0, \"stepsize\": 0}",
        "{\"max_iter\": 2, \"delta\": 0, \"stepsize\": 0, \"lloyd_relax_bool\": false, \"lloyd_every_iter\": 1, "
        "\"lloyd_relax_iters\": 3, \"lloyd_omega\": 0.5}",
        "{\"max_iter\": 2, \"delta\": 0, \"stepsize\": 0, \"lloyd_relax_bool\": true}",
    };
    geo_mesh out[3];
    double spread[3];
    for (int r = 0; r < 3; r++) {
        uf_harness R;
        uf_harness_run(&R, "uniform_distortion_flow_relax_sphere", params[r], in);
        CHECK_OK(R.rc, &R.err);
        uf_harness_read_mesh(&R, "mesh", &out[r]);
        spread[r] = area_spread(out[r].V, F, nf);
        uf_harness_free(&R);
    }
    uf_harness R; /* the kernel refuses what the schema bounds (lloyd_every_iter >= 1) */
    uf_harness_run(&R, "uniform_distortion_flow_relax_sphere", "{\"lloyd_every_iter\": 0}", in);
    CHECK(R.rc != 0);
    CHECK_STR(R.err.msg, "'lloyd_every_iter' must be >= 1, got 0");
    uf_harness_free(&R);
    double worst = 0;
    for (int i = 0; i < nv; i++) worst = fmax(worst, fabs(sqrt(out[2].V[3 * i] * out[2].V[3 * i] + out[2].V[3 * i + 1] * out[2].V[3 * i + 1] + out[2].V[3 * i + 2] * out[2].V[3 * i + 2]) - 1));
    printf("  face-area spread (std/mean): start %.4f, lloyd off %.4f, lloyd on %.4f; |v| - 1 <= %.1e\n",
           area_spread(t.U, F, nf), spread[0], spread[2], worst);
    CHECK(memcmp(out[0].V, out[1].V, sizeof(double) * 3 * (size_t)nv) == 0); /* off: the other three do nothing */
    CHECK_NEAR(spread[0], area_spread(t.U, F, nf), 1e-12);
    CHECK(spread[2] < 0.9 * spread[0]); /* 0.696 -> 0.567 */
    CHECK(worst < 1e-12);
    CHECK_INT(geo_count_inverted_faces(out[2].V, F, nf, 0), 0);
    for (int r = 0; r < 3; r++) geo_mesh_free(&out[r]);
    uv_remove_dir(dir);
    free(dir);
    geo_tutte_result_free(&t);
    free(V), free(F);
}

int main(void) {
    UF_RUN(conformal_sphere_of_an_ellipsoid_relaxes_towards_uniform_areas);
    UF_RUN(lloyd_relaxation_should_spread_the_crowded_vertices_of_a_conformal_sphere);
    return uf_test_done();
}
