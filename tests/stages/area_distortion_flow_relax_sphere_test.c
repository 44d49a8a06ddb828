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

/* The reference with Lloyd on (lloyd_relax_bool=True, its defaults 5, 10, 1) on the same inputs,
 * run here by u-Unwrap3D 496a468 (shared/tools/u-unwrap3d-reference stand-ins, /usr/bin/python3):
 *   meshtools.area_distortion_flow_relax_sphere(conformal, S_ref, max_iter=40, delta=0.1,
 *       stepsize=1, lloyd_relax_bool=True, lloyd_every_iter=5, lloyd_relax_iters=10, lloyd_omega=1.)
 * its curve to the first rise (pick 10).  Ours recentres on the centroid where the reference
 * subtracts the sum of its coordinates (docs/COMPATIBILITY.md): the same pick, the distortion
 * there within 0.2%.  kLloydFixedCurve is the same reference run with only that centroid
 * taken per axis (sphere_lloyd_relax_mesh replaced in the Python session): ours to 1e-9. */
static const double kLloydCurve[12] = {
    2.872630518356655, 2.2048744316643245, 1.7867517031355276, 1.5106287684005812, 1.3269810065654464,
    1.2021049061461082, 1.1518522503950959, 1.1120888477822872, 1.0801062283308778, 1.0548911446529172,
    1.035195054368638, 1.0418371987103991};

static const double kLloydFixedCurve[12] = {
    2.872630518356655, 2.2319458729852206, 1.798782930907264, 1.5152303170310892, 1.3289914600099382,
    1.2029908791159933, 1.154434537246641, 1.114055068121044, 1.0817932727470285, 1.056410388680725,
    1.0365245422103475, 1.0443149618008516};

static void lloyd_relaxation_should_pick_as_the_reference_does(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2);
    char *dir = uf_test_tmpdir(), ps[4200], pr[4200];
    uv_ply(ps, sizeof ps, dir, "sphere.ply", S, nv, F, nf);
    uv_ply(pr, sizeof pr, dir, "sref.ply", V, nv, F, nf);
    uf_harness R;
    run(&R, "{\"max_iter\": 40, \"delta\": 0.1, \"stepsize\": 1, \"lloyd_relax_bool\": true}", ps, pr);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "min_area_distort"), 10, 0);
    geo_record *rec = uf_harness_read_record(&R, "record");
    const geo_field *c = rec ? geo_record_get(rec, "area_distortion_iter_curve") : NULL;
    double worst = 0;
    for (int k = 0; c && k < 12 && k < (int)c->dims[1]; k++)
        worst = fmax(worst, fabs(((const double *)c->data)[k] - kLloydFixedCurve[k]) / kLloydFixedCurve[k]);
    double at = uf_harness_metric(&R, "distortion_at_min");
    printf("  lloyd: pick %g, distortion at pick %.12f (reference %.12f, with the centroid fix %.12f), curve "
           "within %.1e of the fixed reference\n", uf_harness_metric(&R, "min_area_distort"), at, kLloydCurve[10],
           kLloydFixedCurve[10], worst);
    CHECK(c && c->dims[1] == 12);
    CHECK(worst < 1e-9);
    CHECK(fabs(at - kLloydCurve[10]) < 2e-3 * kLloydCurve[10]);
    geo_record_free(rec);
    uf_harness_free(&R);
    uv_remove_dir(dir);
    free(dir), free(S), free(V), free(F);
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
    UF_RUN(lloyd_relaxation_should_pick_as_the_reference_does);
    return uf_test_done();
}
