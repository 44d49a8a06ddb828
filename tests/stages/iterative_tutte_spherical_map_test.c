/* tests/stages/iterative_tutte_spherical_map_test.c: the Step 2 stage on u-Unwrap3D's own
 * input (blobby_vox's S_ref) with the seed's parameters — the same inverted-face counts
 * and the same sphere as the reference, the input's faces kept — and the seed's assertion
 * turned into a failure that names the parameters to change. */
#include <math.h>

#include "stages/core/sphere/tutte_sphere.h"
#include "stages/stages.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/stages/sphere_stage_fixture.h"

static const uf_stage kStage = {"iterative_tutte_spherical_map", 1, "test", iterative_tutte_spherical_map_inputs,
                                iterative_tutte_spherical_map_outputs, iterative_tutte_spherical_map_run};

static void seed_parameters_reproduce_the_reference_sphere_and_counts(void) {
    double *V; int32_t *F; int nv, nf, n2;
    if (!sf_load_sref(&V, &nv, &F, &nf)) { uf_test_skip("oracle blobby_vox absent"); return; }
    char p[1024];
    sf_oracle_path(p, sizeof p, "step2_tutte.mat");
    double *U = sf_read_rows(p, "sphere_vertices", &n2);
    geo_mesh m = ss_mesh(V, nv, F, nf);
    const geo_mesh *ins[] = {&m, NULL};
    ss_run R = ss_go(&kStage, "{\"deltaL\": 5e-3, \"min_iter\": 5, \"max_iter\": 25, \"mollify_factor\": 1e-5, \"scale\": 1.0}", ins);
    CHECK_OK(R.rc, &R.err);
    CHECK_NEAR(ss_metric(&R, "iterations"), 6, 0);
    CHECK_NEAR(ss_metric(&R, "n_inverted_faces_last"), 0, 0);
    geo_mesh out;
    geo_mesh_init(&out);
    uf_error err;
    CHECK_OK(geo_mesh_read_ply(R.out[0], &out, &err), &err);
    CHECK_INT(out.nv, nv);
    CHECK(out.nf == nf && !memcmp(out.F, F, sizeof(int32_t) * 3 * nf));
    if (out.nv == nv) CHECK(sf_max_abs_diff(out.V, U, 3 * (size_t)nv) < 1e-9);
    geo_record *rec = geo_record_read_mat(R.out[1], &err);
    const geo_field *c = rec ? geo_record_get(rec, "n_inverted_faces") : NULL;
    CHECK(c && c->cls == GEO_CLASS_INT64 && c->dims[1] == 6);
    for (int k = 0; c && k < 6; k++) CHECK_INT(((const int64_t *)c->data)[k], 0);
    geo_record_free(rec);
    geo_mesh_free(&out), geo_mesh_free(&m);
    ss_free(&R);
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
    geo_mesh m = ss_mesh(V, nv, F, nf);
    const geo_mesh *ins[] = {&m, NULL};
    ss_run R = ss_go(&kStage, "{\"min_iter\": 0, \"max_iter\": 1}", ins);
    CHECK_INT(R.rc, UF_ENUMERIC);
    CHECK(strstr(R.err.msg, "'max_iter'") && strstr(R.err.msg, "'deltaL'") && strstr(R.err.msg, "inverted"));
    printf("  banana, 1 iteration: %s\n", R.err.msg);
    ss_free(&R);
    geo_mesh_free(&m);
    free(V), free(F);
}

int main(void) {
    UF_RUN(seed_parameters_reproduce_the_reference_sphere_and_counts);
    UF_RUN(remaining_inversions_fail_the_stage_naming_the_parameters);
    return uf_test_done();
}
