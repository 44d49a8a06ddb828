/* tests/stages/measure_parameterization_distortion_test.c: the distortion stage on the
 * reference's own meshes: S_ref against u-Unwrap3D's conformal sphere gives the mean area
 * distortion the reference's Step 3 curve starts from, and against its equiareal sphere
 * the value at the pick; the record carries per-face arrays of the right sizes; meshes with
 * other faces are refused. */
#include <math.h>

#include "tests/core/sphere_fixtures.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"

static void run(uf_harness *h, const char *mesh, const char *param) {
    uf_harness_run(h, "measure_parameterization_distortion", "{}", (const char *const[]){"mesh", mesh, "param", param, NULL});
}

static void reference_spheres_give_the_reference_area_distortions(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p2[1024], p3[1024];
    sf_oracle_path(p2, sizeof p2, "step2_tutte.mat");
    sf_oracle_path(p3, sizeof p3, "step3_area_relax.mat");
    double *S = sf_read_rows(p2, "sphere_vertices", &n2), *E = sf_read_rows(p3, "equiareal_vertices", &n2);
    size_t nc = 0, d[3];
    double *curve = ox_read(p3, "area_distortion_iter_curve", &nc, d);
    char *dir = uf_test_tmpdir(), pr[4200], ps[4200], pe[4200];
    uv_ply(pr, sizeof pr, dir, "sref.ply", V, nv, F, nf);
    uv_ply(ps, sizeof ps, dir, "conformal.ply", S, nv, F, nf);
    uv_ply(pe, sizeof pe, dir, "equiareal.ply", E, nv, F, nf);
    uf_harness R;
    run(&R, pr, ps);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "mean_area_distortion"), curve[0], 1e-12);
    CHECK(uf_harness_metric(&R, "mean_quasi_conformal_error") >= 1);
    CHECK(uf_harness_metric(&R, "mean_MIPS") >= 2);
    geo_record *rec = uf_harness_read_record(&R, "record");
    const geo_field *q = rec ? geo_record_get(rec, "quasi_conformal_error") : NULL, *ang = rec ? geo_record_get(rec, "angle_distortion") : NULL;
    CHECK(q && q->dims[1] == (size_t)nf && ang && ang->dims[0] == (size_t)nf && ang->dims[1] == 3);
    printf("  conformal sphere: qc %.5f, area %.5f, MIPS %.5f, |angle| %.3f deg\n",
           uf_harness_metric(&R, "mean_quasi_conformal_error"), uf_harness_metric(&R, "mean_area_distortion"),
           uf_harness_metric(&R, "mean_MIPS"), uf_harness_metric(&R, "mean_abs_angle_distortion"));
    geo_record_free(rec);
    uf_harness_free(&R);
    run(&R, pr, pe);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "mean_area_distortion"), curve[12], 1e-12);
    printf("  equiareal sphere: qc %.5f, area %.5f\n", uf_harness_metric(&R, "mean_quasi_conformal_error"),
           uf_harness_metric(&R, "mean_area_distortion"));
    uf_harness_free(&R);
    F[0] = F[1];
    uv_ply(pe, sizeof pe, dir, "equiareal.ply", E, nv, F, nf);
    run(&R, pr, pe);
    CHECK_INT(R.rc, UF_EINVAL);
    uf_harness_free(&R);
    uv_remove_dir(dir);
    free(dir), free(S), free(E), free(curve), free(V), free(F);
}

int main(void) {
    UF_RUN(reference_spheres_give_the_reference_area_distortions);
    return uf_test_done();
}
