/* tests/stages/area_distortion_flow_relax_sphere_test.c: the Step 3 stage on u-Unwrap3D's
 * own inputs (blobby_vox's conformal sphere and S_ref) with the seed's parameters — the
 * reference's pick, distortion curve and equiareal sphere — plus its record, the SVG
 * figure (same bytes when drawn again), the no-minimum warning and the input checks. */
#include <math.h>

#include "stages/stages.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/stages/sphere_stage_fixture.h"

static const uf_stage kStage = {"area_distortion_flow_relax_sphere", 1, "test", area_distortion_flow_relax_sphere_inputs,
                                area_distortion_flow_relax_sphere_outputs, area_distortion_flow_relax_sphere_run};

static const char *kSeed = "{\"max_iter\": 500, \"delta\": 0.1, \"stepsize\": 1}";

static void seed_parameters_pick_the_reference_iteration_and_sphere(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024], p3[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2), *E = sf_read_rows(p3, "equiareal_vertices", &n2);
    size_t nc = 0, d[3];
    double *curve = ox_read(p3, "area_distortion_iter_curve", &nc, d);
    geo_mesh ms = ss_mesh(S, nv, F, nf), mr = ss_mesh(V, nv, F, nf);
    const geo_mesh *ins[] = {&ms, &mr, NULL};
    ss_run R = ss_go(&kStage, kSeed, ins);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(ss_metric(&R, "min_area_distort"), 12, 0);
    CHECK_NEAR(ss_metric(&R, "distortion_at_min"), curve[12], 1e-12);
    CHECK_NEAR(ss_metric(&R, "distortion_first"), curve[0], 1e-12);
    CHECK_NEAR(ss_metric(&R, "iterations"), 13, 0); /* v_0..v_13 measured, stopped at the rise */
    geo_mesh out;
    geo_mesh_init(&out);
    uf_error err;
    CHECK_OK(geo_mesh_read_ply(R.out[0], &out, &err), &err);
    if (out.nv == nv) CHECK(sf_max_abs_diff(out.V, E, 3 * (size_t)nv) < 1e-9);
    geo_record *rec = geo_record_read_mat(R.out[1], &err);
    const geo_field *c = rec ? geo_record_get(rec, "area_distortion_iter_curve") : NULL;
    const geo_field *pk = rec ? geo_record_get(rec, "min_area_distort") : NULL;
    CHECK(c && c->dims[1] == 14 && pk && pk->cls == GEO_CLASS_INT64 && *(const int64_t *)pk->data == 12);
    for (int k = 0; c && k < 14; k++) CHECK_NEAR(((const double *)c->data)[k], curve[k], 1e-12);
    geo_record_free(rec);
    long n1 = 0, n2b = 0;
    char *svg = ss_slurp(R.out[2], &n1);
    CHECK(svg && strstr(svg, "<svg") && strstr(svg, "Area distortion"));
    ss_run R2 = ss_go(&kStage, kSeed, ins);
    char *again = ss_slurp(R2.out[2], &n2b);
    CHECK(again && n1 == n2b && !memcmp(svg, again, (size_t)n1));
    free(svg), free(again);
    ss_free(&R2), ss_free(&R);
    geo_mesh_free(&out), geo_mesh_free(&ms), geo_mesh_free(&mr);
    free(S), free(E), free(curve), free(V), free(F);
}

static void too_few_iterations_warn_and_keep_the_last_state(void) {
    double *V, *S; int32_t *F, *F2; int nv, nf;
    sf_ellipsoid(2, 2, 1, 1, &V, &nv, &F, &nf);
    sf_ellipsoid(2, 1, 1, 1, &S, &nv, &F2, &nf); /* the icosphere itself as the start */
    free(F2); /* the same faces */
    geo_mesh ms = ss_mesh(S, nv, F, nf), mr = ss_mesh(V, nv, F, nf);
    const geo_mesh *ins[] = {&ms, &mr, NULL};
    ss_run R = ss_go(&kStage, "{\"max_iter\": 1, \"stepsize\": 1}", ins);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(ss_metric(&R, "found_minimum"), 0, 0);
    CHECK_NEAR(ss_metric(&R, "min_area_distort"), -1, 0);
    CHECK(ss_warned(&R, "'max_iter'"));
    ss_free(&R);
    /* mismatched faces are refused */
    int32_t t = mr.F[0]; mr.F[0] = mr.F[1]; mr.F[1] = t;
    R = ss_go(&kStage, "{}", ins);
    CHECK_INT(R.rc, UF_EINVAL);
    CHECK(strstr(R.err.msg, "same faces") != NULL);
    ss_free(&R);
    geo_mesh_free(&ms), geo_mesh_free(&mr);
    free(S), free(V), free(F);
}

int main(void) {
    UF_RUN(seed_parameters_pick_the_reference_iteration_and_sphere);
    UF_RUN(too_few_iterations_warn_and_keep_the_last_state);
    return uf_test_done();
}
