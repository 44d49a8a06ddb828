/* tests/stages/topographic_binary_test.c: the Step 6 glue on an analytic sphere with S = S_ref —
 * the cell fills the deep slices, every (u, v) column crosses the surface once, at depth index
 * N_in (a flat topographic sheet); the 0/255 form and the cross-section figure; a mesh-frame
 * binary gives the same; volumes of the wrong component count are errors. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/tiff_io.h"
#include "stages/glue/artifact.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/topo_fixture.h"
#include "tests/test.h"

static topo_fixture g_f;
static char g_space[4400];

static void make_space(void) {
    const char *in[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, NULL};
    uf_harness h;
    uf_harness_run(&h, "build_topography_space_from_Suv",
                   "{\"pad_size\": 8, \"outer_n_dists\": 8, \"inner_n_dists\": 6, \"inner_harmonic_ds\": 2}", in);
    CHECK_OK(h.rc, &h.err);
    snprintf(g_space, sizeof g_space, "%s/space.tif", g_f.dir);
    char cmd[9000];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", uf_harness_output(&h, "space"), g_space);
    CHECK_INT(system(cmd), 0);
    uf_harness_free(&h);
}

static void the_sheet_of_s_ref_itself_should_be_flat_at_depth_n_in(void) {
    const char *in[] = {"space", g_space, "binary", g_f.image, NULL};
    uf_harness h;
    uf_harness_run(&h, "topographic_binary", "{}", in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_volume b, b255, img;
    geo_volume_init(&b), geo_volume_init(&b255), geo_volume_init(&img);
    CHECK_OK(geo_volume_read_tiff(uf_harness_output(&h, "binary"), &b, &err), &err);
    CHECK_OK(geo_volume_read_tiff(uf_harness_output(&h, "binary_image"), &b255, &err), &err);
    CHECK_OK(geo_image_read_tiff(uf_harness_output(&h, "image"), &img, &err), &err);
    const size_t D = b.dims[0], M = b.dims[1], N = b.dims[2];
    CHECK(D == 15 && M == TF_M && N == TF_N);
    const uint8_t *x = b.data, *y = b255.data;
    int mismatch = 0, bad_depth = 0;
    double mean = 0;
    for (size_t e = 0; e < D * M * N; e++) mismatch += y[e] != (x[e] ? 255 : 0);
    for (size_t u = 1; u + 1 < M; u++) /* rows 0 and M−1 of the inner slices hold the reference's row copies */
        for (size_t v = 0; v < N; v++) {
            size_t d = 0;
            while (d < D && x[(d * M + u) * N + v]) d++;
            bad_depth += fabs((double)d - 6.5) > 2.5;
            mean += (double)d / (double)((M - 2) * N);
        }
    CHECK_INT(mismatch, 0);
    CHECK_INT(bad_depth, 0);
    CHECK_NEAR(mean, 6.5, 1.0); /* the 0.5 level of a digital ball sits within ~0.5 voxel of R */
    CHECK_NEAR(uf_harness_metric(&h, "columns_one_crossing"), (double)(M * N), (double)(2 * N));
    CHECK(img.dims[0] == M && img.dims[1] == N + N + M + 16 && img.dims[2] == 3);
    geo_volume_free(&b), geo_volume_free(&b255), geo_volume_free(&img);
    const double n_true = uf_harness_metric(&h, "n_true");
    uf_harness_free(&h);
    /* a mesh-frame binary, indexed by (x, y, z) */
    const char *in2[] = {"space", g_space, "binary", g_f.binary, NULL};
    uf_harness_run(&h, "topographic_binary", "{\"image_frame\": false}", in2);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_metric(&h, "n_true") == n_true);
    uf_harness_free(&h);
}

/* The space where a one-value-per-voxel volume belongs, and a one-component volume as the
 * space: errors naming the port. */
static void volumes_of_the_wrong_component_count_should_be_errors(void) {
    const char *in[] = {"space", g_space, "binary", g_space, NULL};
    uf_harness h;
    uf_harness_run(&h, "topographic_binary", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "input 'binary' is a volume of 3 values per voxel (15x33x41x3 float32); this stage reads one "
                            "value per voxel") != NULL);
    uf_harness_free(&h);
    const char *in2[] = {"space", g_f.binary, "binary", g_f.image, NULL};
    uf_harness_run(&h, "topographic_binary", "{}", in2);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "input 'space' is a 30x30x30 volume of 1 uint8 value per voxel") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    if (tf_write(&g_f)) return uf_test_done();
    make_space();
    UF_RUN(the_sheet_of_s_ref_itself_should_be_flat_at_depth_n_in);
    UF_RUN(volumes_of_the_wrong_component_count_should_be_errors);
    return uf_test_done();
}
