/* tests/stages/measure_parameterization_distortion_test.c: the distortion stage on the
 * reference's own meshes: S_ref against u-Unwrap3D's conformal sphere gives the mean area
 * distortion the reference's Step 3 curve starts from, and against its equiareal sphere
 * the value at the pick; the record carries per-face arrays of the right sizes; meshes with
 * other faces are refused. */
#include <math.h>

#include "stages/stages.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/stages/sphere_stage_fixture.h"

static const uf_stage kStage = {"measure_parameterization_distortion", 1, "test", measure_parameterization_distortion_inputs,
                                measure_parameterization_distortion_outputs, measure_parameterization_distortion_run};

static void reference_spheres_give_the_reference_area_distortions(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024], p3[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2), *E = sf_read_rows(p3, "equiareal_vertices", &n2);
    size_t nc = 0, d[3];
    double *curve = ox_read(p3, "area_distortion_iter_curve", &nc, d);
    geo_mesh mr = ss_mesh(V, nv, F, nf), ms = ss_mesh(S, nv, F, nf), me = ss_mesh(E, nv, F, nf);
    const geo_mesh *a[] = {&mr, &ms, NULL}, *b[] = {&mr, &me, NULL};
    ss_run R = ss_go(&kStage, "{}", a);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(ss_metric(&R, "mean_area_distortion"), curve[0], 1e-12);
    CHECK(ss_metric(&R, "mean_quasi_conformal_error") >= 1);
    CHECK(ss_metric(&R, "mean_MIPS") >= 2);
    uf_error err;
    geo_record *rec = geo_record_read_mat(R.out[0], &err);
    const geo_field *q = rec ? geo_record_get(rec, "quasi_conformal_error") : NULL, *ang = rec ? geo_record_get(rec, "angle_distortion") : NULL;
    CHECK(q && q->dims[1] == (size_t)nf && ang && ang->dims[0] == (size_t)nf && ang->dims[1] == 3);
    printf("  conformal sphere: qc %.5f, area %.5f, MIPS %.5f, |angle| %.3f deg\n", ss_metric(&R, "mean_quasi_conformal_error"),
           ss_metric(&R, "mean_area_distortion"), ss_metric(&R, "mean_MIPS"), ss_metric(&R, "mean_abs_angle_distortion"));
    geo_record_free(rec);
    ss_free(&R);
    R = ss_go(&kStage, "{}", b);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(ss_metric(&R, "mean_area_distortion"), curve[12], 1e-12);
    printf("  equiareal sphere: qc %.5f, area %.5f\n", ss_metric(&R, "mean_quasi_conformal_error"), ss_metric(&R, "mean_area_distortion"));
    ss_free(&R);
    me.F[0] = me.F[1];
    R = ss_go(&kStage, "{}", b);
    CHECK_INT(R.rc, UF_EINVAL);
    ss_free(&R);
    geo_mesh_free(&mr), geo_mesh_free(&ms), geo_mesh_free(&me);
    free(S), free(E), free(curve), free(V), free(F);
}

int main(void) {
    UF_RUN(reference_spheres_give_the_reference_area_distortions);
    return uf_test_done();
}
