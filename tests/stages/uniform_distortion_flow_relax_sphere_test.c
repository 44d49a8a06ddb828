/* tests/stages/uniform_distortion_flow_relax_sphere_test.c: the uniform-area relaxation
 * stage: on the conformal sphere of an ellipsoid its first curve value is the mean of
 * (mean face area / face area), computed here independently, the curve falls to the pick,
 * the picked sphere has no inverted face and lies on the sphere. */
#include <math.h>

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

int main(void) {
    UF_RUN(conformal_sphere_of_an_ellipsoid_relaxes_towards_uniform_areas);
    return uf_test_done();
}
