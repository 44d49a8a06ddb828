/* tests/core/isosurface/voxelize_test.c: geo_voxelize_mesh against the spec's numbers (§2) and invariants. */
#include "stages/core/isosurface/voxelize.h"

#include <math.h>
#include <stdlib.h>

#include "tests/core/icosphere.h"
#include "tests/test.h"

static void run_ico(int levels, double R, const double c[3], int pad, int dil, int ero, uint8_t **B, size_t dims[3],
                    geo_voxelize_info *info, uf_error *err) {
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(levels, R, c, &V, &nv, &F, &nf);
    geo_voxelize_opts o = geo_voxelize_opts_default();
    o.pad = pad;
    o.dilate_ksize = dil;
    o.erode_ksize = ero;
    geo_voxelize_mesh(V, nv, F, nf, &o, B, dims, info, err);
    free(V);
    free(F);
}

static void icosphere_r30_should_match_the_reference_counts(void) {
    /* spec §2 Verification: shape (105,115,125), 115 415 voxels, centroid (50,60,70) */
    const double c[3] = {50, 60, 70};
    uint8_t *B = NULL;
    size_t dims[3];
    geo_voxelize_info info;
    uf_error err = {0};
    run_ico(4, 30, c, 25, 2, 2, &B, dims, &info, &err);
    CHECK_INT(err.code, 0);
    if (!B) return;
    CHECK_INT(dims[0], 105);
    CHECK_INT(dims[1], 115);
    CHECK_INT(dims[2], 125);
    CHECK_INT(info.upsample_iters, 0);
    CHECK_NEAR(info.max_edge_length, 2.4781, 5e-4);
    double s[3] = {0, 0, 0};
    size_t n = 0;
    for (size_t i0 = 0; i0 < dims[0]; i0++)
        for (size_t i1 = 0; i1 < dims[1]; i1++)
            for (size_t i2 = 0; i2 < dims[2]; i2++)
                if (B[(i0 * dims[1] + i1) * dims[2] + i2]) { n++; s[0] += i0; s[1] += i1; s[2] += i2; }
    CHECK_INT(n, 115415);
    CHECK_INT(info.n_foreground, n);
    CHECK_NEAR(s[0] / n, 50, 1e-9);
    CHECK_NEAR(s[1] / n, 60, 1e-9);
    CHECK_NEAR(s[2] / n, 70, 1e-9);
    free(B);
}

static void coarse_shell_should_fail_with_a_clear_message(void) {
    /* subdivision level 2: the reference returns 1280 voxels; we refuse */
    const double c[3] = {50, 60, 70};
    uint8_t *B = NULL;
    size_t dims[3];
    uf_error err = {0};
    run_ico(2, 30, c, 25, 2, 2, &B, dims, NULL, &err);
    CHECK_INT(err.code, UF_EINVAL);
    CHECK(strstr(err.msg, "did not close") != NULL);
    CHECK(strstr(err.msg, "dilate_ksize") != NULL);
    CHECK(B == NULL);
}

static void integer_translation_should_translate_the_volume(void) {
    const double c1[3] = {40, 45, 50}, c2[3] = {43, 45, 52};
    uint8_t *A = NULL, *B = NULL;
    size_t da[3], db[3];
    uf_error err = {0};
    run_ico(3, 15, c1, 10, 2, 2, &A, da, NULL, &err);
    run_ico(3, 15, c2, 10, 2, 2, &B, db, NULL, &err);
    CHECK_INT(err.code, 0);
    if (!A || !B) { free(A); free(B); return; }
    CHECK_INT(db[0], da[0] + 3);
    CHECK_INT(db[1], da[1]);
    CHECK_INT(db[2], da[2] + 2);
    size_t diff = 0;
    for (size_t i0 = 0; i0 < da[0]; i0++)
        for (size_t i1 = 0; i1 < da[1]; i1++)
            for (size_t i2 = 0; i2 < da[2]; i2++)
                diff += A[(i0 * da[1] + i1) * da[2] + i2] != B[((i0 + 3) * db[1] + i1) * db[2] + i2 + 2];
    CHECK_INT(diff, 0);
    free(A);
    free(B);
}

static void smaller_erosion_should_keep_every_centroid_voxel(void) {
    /* erode ≤ dilate: each rasterised centroid voxel stays foreground (spec §2) */
    const double c[3] = {30, 30, 30};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(3, 12, c, &V, &nv, &F, &nf);
    geo_voxelize_opts o = geo_voxelize_opts_default();
    o.pad = 10; o.dilate_ksize = 3; o.erode_ksize = 2;
    uint8_t *B = NULL;
    size_t dims[3];
    uf_error err = {0};
    CHECK_OK(geo_voxelize_mesh(V, nv, F, nf, &o, &B, dims, NULL, &err), &err);
    size_t missing = 0;
    for (int f = 0; B && f < nf; f++) {
        size_t idx[3];
        for (int d = 0; d < 3; d++)
            idx[d] = (size_t)(((V[3 * F[3 * f] + d] + V[3 * F[3 * f + 1] + d]) + V[3 * F[3 * f + 2] + d]) / 3.0 + 0.5);
        missing += !B[(idx[0] * dims[1] + idx[1]) * dims[2] + idx[2]];
    }
    CHECK_INT(missing, 0);
    free(B); free(V); free(F);
}

static void mesh_outside_the_grid_should_be_an_error(void) {
    const double c[3] = {5, 30, 30}; /* radius 12 reaches x0 = −7 */
    uint8_t *B = NULL;
    size_t dims[3];
    uf_error err = {0};
    run_ico(3, 12, c, 10, 2, 2, &B, dims, NULL, &err);
    CHECK_INT(err.code, UF_EINVAL);
    CHECK(strstr(err.msg, "below the grid") != NULL);
    double *V; int32_t *F; int nv, nf;
    const double c2[3] = {30, 30, 30};
    make_icosphere(3, 12, c2, &V, &nv, &F, &nf);
    geo_voxelize_opts o = geo_voxelize_opts_default();
    size_t shape[3] = {40, 40, 40};
    o.vol_shape = shape;
    uf_error e2 = {0};
    CHECK(geo_voxelize_mesh(V, nv, F, nf, &o, &B, dims, NULL, &e2) == UF_EINVAL);
    CHECK(strstr(e2.msg, "does not fit vol_shape") != NULL);
    shape[0] = shape[1] = shape[2] = 60;
    uf_error e3 = {0};
    CHECK_OK(geo_voxelize_mesh(V, nv, F, nf, &o, &B, dims, NULL, &e3), &e3);
    CHECK_INT(dims[0], 60);
    free(B); free(V); free(F);
}

static void empty_mesh_and_bad_options_should_be_errors(void) {
    geo_voxelize_opts o = geo_voxelize_opts_default();
    uint8_t *B = NULL;
    size_t dims[3];
    uf_error err = {0};
    CHECK(geo_voxelize_mesh(NULL, 0, NULL, 0, &o, &B, dims, NULL, &err) == UF_EINVAL);
    const double V[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int32_t F[3] = {0, 1, 2};
    o.dilate_ksize = 0;
    uf_error e2 = {0};
    CHECK(geo_voxelize_mesh(V, 3, F, 1, &o, &B, dims, NULL, &e2) == UF_EINVAL);
}

int main(void) {
    UF_RUN(icosphere_r30_should_match_the_reference_counts);
    UF_RUN(coarse_shell_should_fail_with_a_clear_message);
    UF_RUN(integer_translation_should_translate_the_volume);
    UF_RUN(smaller_erosion_should_keep_every_centroid_voxel);
    UF_RUN(mesh_outside_the_grid_should_be_an_error);
    UF_RUN(empty_mesh_and_bad_options_should_be_errors);
    return uf_test_done();
}
