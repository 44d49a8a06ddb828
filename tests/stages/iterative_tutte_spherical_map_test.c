/* tests/stages/iterative_tutte_spherical_map_test.c: the Step 2 stage on u-Unwrap3D's own
 * input (blobby_vox's S_ref) with the seed's parameters — the same inverted-face counts
 * and the same sphere as the reference, the input's faces kept — and the seed's assertion
 * turned into a failure that names the parameters to change. */
#include <math.h>

#include "stages/core/sphere/tutte_sphere.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"

/* Runs the stage on V, F (written as PLY into a temporary folder, removed again). */
static void run(uf_harness *h, const char *params, const double *V, int nv, const int32_t *F, int nf) {
    char *dir = uf_test_tmpdir(), p[4200];
    uf_harness_run(h, "iterative_tutte_spherical_map", params,
                   (const char *const[]){"mesh", uv_ply(p, sizeof p, dir, "mesh.ply", V, nv, F, nf), NULL});
    uv_remove_dir(dir);
    free(dir);
}

static void seed_parameters_reproduce_the_reference_sphere_and_counts(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p[1024];
    sf_oracle_path(p, sizeof p, "step2_tutte.mat");
    double *U = sf_read_rows(p, "sphere_vertices", &n2);
    uf_harness R;
    run(&R, "{\"deltaL\": 5e-3, \"min_iter\": 5, \"max_iter\": 25, \"mollify_factor\": 1e-5, \"scale\": 1.0}", V, nv, F, nf);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(uf_harness_metric(&R, "iterations"), 6, 0);
    CHECK_NEAR(uf_harness_metric(&R, "n_inverted_faces_last"), 0, 0);
    geo_mesh out;
    uf_harness_read_mesh(&R, "mesh", &out);
    CHECK_INT(out.nv, nv);
    CHECK(out.nf == nf && !memcmp(out.F, F, sizeof(int32_t) * 3 * nf));
    if (out.nv == nv) CHECK(sf_max_abs_diff(out.V, U, 3 * (size_t)nv) < 1e-9);
    geo_record *rec = uf_harness_read_record(&R, "record");
    const geo_field *c = rec ? geo_record_get(rec, "n_inverted_faces") : NULL;
    CHECK(c && c->cls == GEO_CLASS_INT64 && c->dims[1] == 6);
    for (int k = 0; c && k < 6; k++) CHECK_INT(((const int64_t *)c->data)[k], 0);
    geo_record_free(rec);
    geo_mesh_free(&out);
    uf_harness_free(&R);
    free(U), free(V), free(F);
}

/* a banana: an ellipsoid bent through 300°, so the radial projection from its centroid
 * folds faces that one smoothing step cannot untangle */
static void remaining_inversions_fail_the_stage_naming_the_parameters(void) {
    double *V; int32_t *F; int nv, nf;
    sf_ellipsoid(3, 1, 0.12, 0.12, &V, &nv, &F, &nf);
    const double bend = 300.0 * M_PI / 180.0, R0 = 1.0 / bend * 2;
    for (int i = 0; i < nv; i++) {
        double x = V[3 * i], y = V[3 * i + 1], z = V[3 * i + 2], t = x * bend / 2;
        V[3 * i] = (R0 + y) * sin(t), V[3 * i + 1] = (R0 + y) * cos(t), V[3 * i + 2] = z;
    }
    uf_harness R;
    run(&R, "{\"min_iter\": 0, \"max_iter\": 1}", V, nv, F, nf);
    CHECK_INT(R.rc, UF_ENUMERIC);
    CHECK(strstr(R.err.msg, "'max_iter'") && strstr(R.err.msg, "'deltaL'") && strstr(R.err.msg, "inverted"));
    printf("  banana, 1 iteration: %s\n", R.err.msg);
    uf_harness_free(&R);
    free(V), free(F);
}

int main(void) {
    UF_RUN(seed_parameters_reproduce_the_reference_sphere_and_counts);
    UF_RUN(remaining_inversions_fail_the_stage_naming_the_parameters);
    return uf_test_done();
}
