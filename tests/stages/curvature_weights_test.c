/* tests/stages/curvature_weights_test.c: the seed's 0/0.5/1 weights, custom scalar names,
 * the no-protrusion error naming the threshold, and the oracle's weights. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"
#include "tests/test.h"

static void write_four(const char *path, const double *a, const double *b, const char *na, const char *nb) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int32_t F[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    const char *names[] = {na, nb, NULL};
    const double *vals[] = {a, b};
    CHECK_INT(uv_write_mesh(path, V, 4, F, 4, NULL, names, vals), 0);
}

static double *weights_of(const uf_harness *h, const char *field) {
    geo_record *r = uf_harness_read_record(h, "weights");
    const geo_field *f = r ? geo_record_get(r, field) : NULL;
    double *w = NULL;
    if (f && f->dims[0] == 1) {
        w = malloc(sizeof *w * f->dims[1]);
        memcpy(w, f->data, sizeof *w * f->dims[1]);
    }
    geo_record_free(r);
    return w;
}

static void weights_should_be_half_per_passing_curvature(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/m.ply", dir);
    const double hr[4] = {0.02, 0.0, 0.02, NAN}, hs[4] = {0.02, 0.011, 0.01, 0.5};
    write_four(path, hr, hs, "H_mean", "H");
    const char *in[] = {"mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "curvature_weights", "{}", in);
    CHECK_OK(h.rc, &h.err);
    double *w = weights_of(&h, "weights"), *wp = weights_of(&h, "weights_proj");
    const double want[4] = {1, 0.5, 0.5, 0.5}; /* 0.01 is not > 0.01; NaN is not > c */
    for (int i = 0; w && wp && i < 4; i++) {
        CHECK_NEAR(w[i], want[i], 0);
        CHECK_NEAR(wp[i], want[i], 0);
    }
    CHECK(w && wp);
    CHECK_NEAR(uf_harness_metric(&h, "weighted_vertices"), 4, 0);
    free(w), free(wp);
    uf_harness_free(&h);
    /* other names and threshold */
    write_four(path, hr, hs, "a", "b");
    uf_harness_run(&h, "curvature_weights", "{\"H_Sref\": \"a\", \"H_S\": \"b\", \"curvature_cutoff_voxels\": 0.015}", in);
    CHECK_OK(h.rc, &h.err);
    w = weights_of(&h, "weights");
    const double want2[4] = {1, 0, 0.5, 0.5};
    for (int i = 0; w && i < 4; i++) CHECK_NEAR(w[i], want2[i], 0);
    free(w);
    uf_harness_free(&h);
    uf_harness_run(&h, "curvature_weights", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "the input mesh has no vertex scalar 'H_mean' (parameter 'H_Sref')");
    uf_harness_free(&h);
    remove(path);
    free(dir);
}

static void no_protrusion_should_be_an_error_naming_the_threshold(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/m.ply", dir);
    const double hr[4] = {0.001, 0.002, 0, -1}, hs[4] = {0.003, 0, 0, 0};
    write_four(path, hr, hs, "H_mean", "H");
    const char *in[] = {"mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "curvature_weights", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "no vertex has a curvature above curvature_cutoff_voxels '0.01' (largest H_Sref 0.002, "
                         "largest H_S 0.003): there is no protrusion to orient the sphere by; lower the threshold");
    uf_harness_free(&h);
    remove(path);
    free(dir);
}

static void the_oracle_weights_should_be_reproduced(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) { uf_test_skip("the blobby_vox oracle is absent"); return; }
    const char *in[] = {"mesh", o.sref_ply, NULL};
    uf_harness h;
    uf_harness_run(&h, "curvature_weights", "{\"curvature_cutoff_voxels\": 0.01}", in);
    CHECK_OK(h.rc, &h.err);
    double *w = weights_of(&h, "weights");
    int diff = 0;
    for (int i = 0; w && i < o.nv; i++) diff += w[i] != o.weights[i];
    CHECK(w && diff == 0);
    free(w);
    uf_harness_free(&h);
    uv_oracle_free(&o);
}

int main(void) {
    UF_RUN(weights_should_be_half_per_passing_curvature);
    UF_RUN(no_protrusion_should_be_an_error_naming_the_threshold);
    UF_RUN(the_oracle_weights_should_be_reproduced);
    return uf_test_done();
}
