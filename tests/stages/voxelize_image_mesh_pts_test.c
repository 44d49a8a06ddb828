/* tests/stages/voxelize_image_mesh_pts_test.c: the stage's outputs and parameter handling. */
#include <stdlib.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/core/icosphere.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_mesh[4096];

static void write_sphere(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_mesh, sizeof g_mesh, "%s/sphere.ply", dir);
    free(dir);
    const double c[3] = {50, 60, 70};
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(4, 30, c, &m.V, &m.nv, &m.F, &m.nf);
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(g_mesh, &m, &err), &err);
    geo_mesh_free(&m);
}

static size_t count_nonzero(const geo_volume *v) {
    size_t n = 0, N = geo_volume_count(v);
    for (size_t i = 0; i < N; i++) n += ((const uint8_t *)v->data)[i] != 0;
    return n;
}

static void seed_params_should_give_the_reference_binary_and_its_image(void) {
    const char *in[] = {"mesh", g_mesh, NULL};
    uf_harness h;
    uf_harness_run(&h, "voxelize_image_mesh_pts", "{\"pad\": 25, \"dilate_ksize\": 2, \"erode_ksize\": 2}", in);
    CHECK_OK(h.rc, &h.err);
    geo_volume b, img;
    uf_error err = {0};
    uf_harness_read_volume(&h, "binary", &b);
    uf_harness_read_volume(&h, "binary_image", &img);
    CHECK_INT(b.dims[0], 105);
    CHECK_INT(b.dims[1], 115);
    CHECK_INT(b.dims[2], 125);
    CHECK_INT(count_nonzero(&b), 115415);
    CHECK_INT(img.dims[0], 125);
    CHECK_INT(img.dims[2], 105);
    size_t bad = 0;
    const uint8_t *B = b.data, *I = img.data;
    for (size_t i0 = 0; i0 < 105 && img.data; i0++)
        for (size_t i1 = 0; i1 < 115; i1++)
            for (size_t i2 = 0; i2 < 125; i2++)
                bad += I[(i2 * 115 + i1) * 105 + i0] != (B[(i0 * 115 + i1) * 125 + i2] ? 255 : 0);
    CHECK_INT(bad, 0);
    CHECK_NEAR(uf_harness_metric(&h, "n_foreground"), 115415, 0);

    /* the shape can come from another volume; not from both */
    char like[4096];
    snprintf(like, sizeof like, "%s", uf_harness_output(&h, "binary"));
    char keep[4096];
    uf_harness_path(&h, "like.tif", keep, sizeof keep);
    CHECK_OK(geo_volume_write_tiff(keep, &b, &err), &err);
    uf_harness h2;
    const char *in2[] = {"mesh", g_mesh, "like", keep, NULL};
    uf_harness_run(&h2, "voxelize_image_mesh_pts", "{\"dilate_ksize\": 3, \"erode_ksize\": 1}", in2);
    CHECK_OK(h2.rc, &h2.err);
    CHECK_NEAR(uf_harness_metric(&h2, "shape_2"), 125, 0);
    uf_harness h3;
    uf_harness_run(&h3, "voxelize_image_mesh_pts", "{\"vol_shape\": [120, 120, 130]}", in2);
    CHECK_INT(h3.rc, UF_EINVAL);
    CHECK(strstr(h3.err.msg, "not both") != NULL);
    uf_harness_free(&h3);
    uf_harness_free(&h2);
    geo_volume_free(&b);
    geo_volume_free(&img);
    uf_harness_free(&h);
}

static void erode_null_should_skip_the_erosion(void) {
    const char *in[] = {"mesh", g_mesh, NULL};
    uf_harness a, b;
    uf_harness_run(&a, "voxelize_image_mesh_pts", "{\"pad\": 25, \"dilate_ksize\": 2, \"erode_ksize\": null}", in);
    uf_harness_run(&b, "voxelize_image_mesh_pts", "{\"pad\": 25, \"dilate_ksize\": 2, \"erode_ksize\": 2}", in);
    CHECK_OK(a.rc, &a.err);
    CHECK(uf_harness_metric(&a, "n_foreground") > uf_harness_metric(&b, "n_foreground"));
    uf_harness_free(&a);
    uf_harness_free(&b);
}

int main(void) {
    write_sphere();
    UF_RUN(seed_params_should_give_the_reference_binary_and_its_image);
    UF_RUN(erode_null_should_skip_the_erosion);
    return uf_test_done();
}
