/* tests/stages/glue/artifact_image_test.c: image artifacts — TIFF round trip, PNG pixels read back
 * with libpng, deterministic PNG bytes without a time chunk, bad inputs. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/fs.h"
#include "stages/glue/artifact.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void make_image(geo_volume *v, size_t H, size_t W, size_t C) {
    uf_error err = {0};
    geo_volume_init(v);
    CHECK_OK(geo_volume_alloc(v, H, W, C, GEO_U8, &err), &err);
    uint8_t *p = v->data;
    for (size_t k = 0; k < H * W * C; k++) p[k] = (uint8_t)(k * 37 + k / 7);
}

static void images_should_round_trip_and_publish_as_png(void) {
    char *dir = uf_test_tmpdir(), tif[4096], png[4096], png2[4096];
    snprintf(tif, sizeof tif, "%s/a.tif", dir);
    snprintf(png, sizeof png, "%s/a.png", dir);
    snprintf(png2, sizeof png2, "%s/b.png", dir);
    const size_t chans[3] = {3, 1, 4};
    for (int t = 0; t < 3; t++) {
        geo_volume v, r;
        make_image(&v, 7, 11, chans[t]);
        geo_volume_init(&r);
        uf_error err = {0};
        CHECK_OK(geo_image_write_tiff(tif, &v, &err), &err);
        CHECK_OK(geo_image_read_tiff(tif, &r, &err), &err);
        CHECK(r.dims[0] == 7 && r.dims[1] == 11 && r.dims[2] == chans[t]);
        CHECK(r.data && !memcmp(r.data, v.data, 7 * 11 * chans[t]));
        CHECK_OK(uf_convert_image(tif, png, "png", &err), &err);
        CHECK_OK(uf_convert_image(tif, png2, "png", &err), &err);
        png_image im;
        memset(&im, 0, sizeof im);
        im.version = PNG_IMAGE_VERSION;
        CHECK(png_image_begin_read_from_file(&im, png));
        CHECK_INT(im.width, 11);
        CHECK_INT(im.height, 7);
        CHECK_INT(PNG_IMAGE_SAMPLE_CHANNELS(im.format), chans[t]);
        uint8_t *px = malloc(PNG_IMAGE_SIZE(im));
        CHECK(png_image_finish_read(&im, NULL, px, 0, NULL));
        CHECK(!memcmp(px, v.data, 7 * 11 * chans[t]));
        free(px);
        size_t na = 0, nb = 0;
        char *a = uf_fs_read_all(png, &na, NULL, &err), *b = uf_fs_read_all(png2, &nb, NULL, &err);
        CHECK(a && b && na > 0 && na == nb && !memcmp(a, b, na));
        int has_time = 0;
        for (size_t k = 0; a && k + 4 <= na; k++) has_time |= !memcmp(a + k, "tIME", 4);
        CHECK(!has_time);
        free(a), free(b);
        geo_volume_free(&v);
        geo_volume_free(&r);
    }
    free(dir);
}

static void bad_images_should_be_errors(void) {
    geo_volume v;
    make_image(&v, 4, 4, 2);
    uf_error err = {0};
    CHECK_INT(geo_image_write_tiff("/tmp/never.tif", &v, &err), UF_EINVAL);
    CHECK_STR(err.msg, "an image must be uint8 rows x columns x 1, 3 or 4 channels, got 4x4x2 uint8");
    uf_error e2 = {0};
    CHECK_INT(uf_convert_image("/tmp/x.tif", "/tmp/x.jpg", "jpg", &e2), UF_EINVAL);
    CHECK_STR(e2.msg, "an image cannot be published as '.jpg' (use .tif or .png)");
    geo_volume_free(&v);
}

/* skimage.io reads the canonical TIFF as the (H, W, C) uint8 array that was written. */
static void skimage_should_read_the_tiff_as_written(void) {
    if (!pycheck_available("skimage image reading")) return;
    char *dir = pycheck_dir(), tif[4200];
    snprintf(tif, sizeof tif, "%s/img.tif", dir);
    geo_volume v;
    make_image(&v, 5, 9, 3);
    uf_error err = {0};
    CHECK_OK(geo_image_write_tiff(tif, &v, &err), &err);
    int rc = pycheck_run(dir, "import skimage.io as io\n"
                              "im = io.imread('img.tif')\n"
                              "assert im.shape == (5, 9, 3) and im.dtype == np.uint8, im.shape\n"
                              "im.tofile('px.bin')\n");
    CHECK_INT(rc, 0);
    uint8_t px[5 * 9 * 3];
    if (!rc && !pycheck_read(dir, "px.bin", px, sizeof px)) CHECK(!memcmp(px, v.data, sizeof px));
    geo_volume_free(&v);
    pycheck_done(dir);
}

int main(void) {
    UF_RUN(skimage_should_read_the_tiff_as_written);
    UF_RUN(images_should_round_trip_and_publish_as_png);
    UF_RUN(bad_images_should_be_errors);
    return uf_test_done();
}
