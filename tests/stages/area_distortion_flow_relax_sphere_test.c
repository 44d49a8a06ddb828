/* tests/stages/area_distortion_flow_relax_sphere_test.c: the Step 3 stage on u-Unwrap3D's
 * own inputs (blobby_vox's conformal sphere and S_ref) with the seed's parameters — the
 * reference's pick, distortion curve and equiareal sphere — plus its record, the SVG
 * figure (same bytes when drawn again), the no-minimum warning and the input checks. */
#include <math.h>

#include "tests/core/sphere_fixtures.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"

static const char *kSeed = "{\"max_iter\": 500, \"delta\": 0.1, \"stepsize\": 1}";

static void run(uf_harness *h, const char *params, const char *sphere, const char *sref) {
    uf_harness_run(h, "area_distortion_flow_relax_sphere", params,
                   (const char *const[]){"mesh", sphere, "mesh_orig", sref, NULL});
}

static void seed_parameters_pick_the_reference_iteration_and_sphere(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024], p3[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2), *E = sf_read_rows(p3, "equiareal_vertices", &n2);
    size_t nc = 0, d[3];
    double *curve = ox_read(p3, "area_distortion_iter_curve", &nc, d);
    char *dir = uf_test_tmpdir(), ps[4200], pr[4200];
    uv_ply(ps, sizeof ps, dir, "sphere.ply", S, nv, F, nf);
    uv_ply(pr, sizeof pr, dir, "sref.ply", V, nv, F, nf);
    uf_harness R;
    run(&R, kSeed, ps, pr);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "min_area_distort"), 12, 0);
    CHECK_NEAR(uf_harness_metric(&R, "distortion_at_min"), curve[12], 1e-12);
    CHECK_NEAR(uf_harness_metric(&R, "distortion_first"), curve[0], 1e-12);
    CHECK_NEAR(uf_harness_metric(&R, "iterations"), 13, 0); /* v_0..v_13 measured, stopped at the rise */
    geo_mesh out;
    uf_harness_read_mesh(&R, "mesh", &out);
    if (out.nv == nv) CHECK(sf_max_abs_diff(out.V, E, 3 * (size_t)nv) < 1e-9);
    geo_record *rec = uf_harness_read_record(&R, "record");
    const geo_field *c = rec ? geo_record_get(rec, "area_distortion_iter_curve") : NULL;
    const geo_field *pk = rec ? geo_record_get(rec, "min_area_distort") : NULL;
    CHECK(c && c->dims[1] == 14 && pk && pk->cls == GEO_CLASS_INT64 && *(const int64_t *)pk->data == 12);
    for (int k = 0; c && k < 14; k++) CHECK_NEAR(((const double *)c->data)[k], curve[k], 1e-12);
    geo_record_free(rec);
    char *svg = uf_harness_read_bytes(&R, "plot", NULL);
    CHECK(svg && strstr(svg, "<svg") && strstr(svg, "Area distortion"));
    uf_harness R2;
    run(&R2, kSeed, ps, pr);
    CHECK(uf_harness_same_bytes(&R, &R2, "plot"));
    free(svg);
    uf_harness_free(&R2), uf_harness_free(&R);
    geo_mesh_free(&out);
    uv_remove_dir(dir);
    free(dir), free(S), free(E), free(curve), free(V), free(F);
}

static void too_few_iterations_warn_and_keep_the_last_state(void) {
    double *V, *S; int32_t *F, *F2; int nv, nf;
    sf_ellipsoid(2, 2, 1, 1, &V, &nv, &F, &nf);
    sf_ellipsoid(2, 1, 1, 1, &S, &nv, &F2, &nf); /* the icosphere itself as the start */
    free(F2); /* the same faces */
    char *dir = uf_test_tmpdir(), ps[4200], pr[4200];
    uv_ply(ps, sizeof ps, dir, "sphere.ply", S, nv, F, nf);
    uv_ply(pr, sizeof pr, dir, "ellipsoid.ply", V, nv, F, nf);
    uf_harness R;
    run(&R, "{\"max_iter\": 1, \"stepsize\": 1}", ps, pr);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "found_minimum"), 0, 0);
    CHECK_NEAR(uf_harness_metric(&R, "min_area_distort"), -1, 0);
    CHECK(uf_harness_warned(&R, "'max_iter'"));
    uf_harness_free(&R);
    /* mismatched faces are refused */
    int32_t t = F[0]; F[0] = F[1]; F[1] = t;
    uv_ply(pr, sizeof pr, dir, "ellipsoid.ply", V, nv, F, nf);
    run(&R, "{}", ps, pr);
    CHECK_INT(R.rc, UF_EINVAL);
    CHECK(strstr(R.err.msg, "same faces") != NULL);
    uf_harness_free(&R);
    uv_remove_dir(dir);
    free(dir), free(S), free(V), free(F);
}

int main(void) {
    UF_RUN(seed_parameters_pick_the_reference_iteration_and_sphere);
    UF_RUN(too_few_iterations_warn_and_keep_the_last_state);
    return uf_test_done();
}
