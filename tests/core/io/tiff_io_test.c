/* tests/core/io/tiff_io_test.c: TIFF volumes: round trips per dtype, page order as tifffile and
 * skimage read it, Fiji's spacing metadata, BigTIFF, deterministic bytes, bad files. */
#include "stages/core/io/tiff_io.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "stages/glue/artifact.h"
#include "tests/test.h"

static char *path_in(const char *dir, const char *name) {
    char *p = malloc(strlen(dir) + strlen(name) + 2);
    sprintf(p, "%s/%s", dir, name);
    return p;
}

static int contains(const char *hay, size_t n, const void *needle, size_t m) {
    for (size_t i = 0; i + m <= n; i++)
        if (!memcmp(hay + i, needle, m)) return 1;
    return 0;
}

static int run_python(const char *dir, const char *script, const char *arg) {
    char *py = path_in(dir, "check.py");
    FILE *f = fopen(py, "w");
    fputs(script, f);
    fclose(f);
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s", py, arg);
    free(py);
    return system(cmd);
}

/* v[i0,i1,i2] = 100·i0 + 10·i1 + i2 (+ a fraction for floats): every element says where it is. */
static void fill(geo_volume *v, geo_dtype t, size_t n0, size_t n1, size_t n2) {
    uf_error err = {0};
    geo_volume_init(v);
    geo_volume_alloc(v, n0, n1, n2, t, &err);
    for (size_t i0 = 0; i0 < n0; i0++)
        for (size_t i1 = 0; i1 < n1; i1++)
            for (size_t i2 = 0; i2 < n2; i2++) {
                size_t i = (i0 * n1 + i1) * n2 + i2;
                double x = 100.0 * (double)i0 + 10.0 * (double)i1 + (double)i2;
                switch (t) {
                case GEO_U8: ((uint8_t *)v->data)[i] = (uint8_t)((int)x % 256); break;
                case GEO_U16: ((uint16_t *)v->data)[i] = (uint16_t)x; break;
                case GEO_F32: ((float *)v->data)[i] = (float)(x + 0.25); break;
                case GEO_F64: ((double *)v->data)[i] = x + 1.0 / 3.0; break;
                }
            }
}

static void every_dtype_should_round_trip_with_its_spacing(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "v.tif");
    const geo_dtype types[4] = {GEO_U8, GEO_U16, GEO_F32, GEO_F64};
    for (int k = 0; k < 4; k++) {
        geo_volume v, back;
        uf_error err = {0};
        fill(&v, types[k], 7, 5, 3);
        geo_volume_set_spacing(&v, (const double[3]){0.16, 0.1234567, 2.5});
        geo_volume_init(&back);
        CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
        CHECK_OK(geo_volume_read_tiff(p, &back, &err), &err);
        CHECK(back.dtype == types[k]);
        CHECK(back.dims[0] == 7 && back.dims[1] == 5 && back.dims[2] == 3);
        CHECK(back.data && !memcmp(back.data, v.data, 105 * geo_dtype_size(types[k])));
        for (int a = 0; a < 3; a++) CHECK(back.spacing[a] == v.spacing[a]);
        CHECK(back.calibrated);
        geo_volume_free(&v);
        geo_volume_free(&back);
    }
    free(p);
    free(dir);
}

static void a_single_page_and_large_pages_should_round_trip(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "v.tif");
    geo_volume v, back;
    uf_error err = {0};
    fill(&v, GEO_U8, 1, 4, 6);
    geo_volume_init(&back);
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    CHECK_OK(geo_volume_read_tiff(p, &back, &err), &err);
    CHECK(back.dims[0] == 1 && !memcmp(back.data, v.data, 24));
    geo_volume_free(&v);
    /* a 2 × 1200 × 1200 float32 volume: pages of 5.8 MB */
    fill(&v, GEO_F32, 2, 1200, 1200);
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    CHECK_OK(geo_volume_read_tiff(p, &back, &err), &err);
    CHECK(back.dims[1] == 1200 && !memcmp(back.data, v.data, 2 * 1200 * 1200 * 4));
    geo_volume_free(&v);
    geo_volume_free(&back);
    free(p);
    free(dir);
}

static void two_writes_should_give_identical_bytes(void) {
    char *dir = uf_test_tmpdir(), *p1 = path_in(dir, "a.tif"), *p2 = path_in(dir, "b.tif");
    geo_volume v;
    uf_error err = {0};
    fill(&v, GEO_U16, 4, 3, 5);
    CHECK_OK(geo_volume_write_tiff(p1, &v, &err), &err);
    CHECK_OK(geo_volume_write_tiff(p2, &v, &err), &err);
    size_t n1 = 0, n2 = 0;
    char *b1 = uf_test_read_file(p1, &n1), *b2 = uf_test_read_file(p2, &n2);
    CHECK(b1 && b2 && n1 == n2 && !memcmp(b1, b2, n1));
    CHECK(b1 && b1[0] == 'I' && b1[1] == 'I' && b1[2] == 42); /* little-endian classic TIFF */
    /* ImageJ reads a stack as one block from the first page's offset: the pixels of all
     * pages must be contiguous and in page order */
    CHECK(b1 && contains(b1, n1, v.data, 4 * 3 * 5 * 2));
    free(b1);
    free(b2);
    geo_volume_free(&v);
    free(p1);
    free(p2);
    free(dir);
}

static void forced_bigtiff_should_be_bigtiff_and_read_back(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "big.tif");
    geo_volume v, back;
    uf_error err = {0};
    fill(&v, GEO_U16, 3, 4, 5);
    geo_volume_init(&back);
    const geo_tiff_opts o = {.force_bigtiff = 1};
    CHECK_OK(geo_volume_write_tiff_opts(p, &v, &o, &err), &err);
    size_t n = 0;
    char *b = uf_test_read_file(p, &n);
    CHECK(b && n > 16 && b[0] == 'I' && b[1] == 'I' && b[2] == 43 && b[3] == 0 && b[4] == 8);
    free(b);
    CHECK_OK(geo_volume_read_tiff(p, &back, &err), &err);
    CHECK(back.dims[0] == 3 && !memcmp(back.data, v.data, 60 * 2));
    geo_volume_free(&v);
    geo_volume_free(&back);
    free(p);
    free(dir);
}

/* One Python run (skimage's import alone takes seconds): it checks the files we wrote, then
 * writes files of its own for us to read.  Exit status 77: tifffile or skimage missing. */
static const char kPython[] =
    "import sys\n"
    "try:\n"
    "    import numpy as np, tifffile, skimage.io\n"
    "except ImportError:\n"
    "    sys.exit(77)\n"
    "d = sys.argv[1]\n"
    "i0, i1, i2 = np.indices((6, 4, 5))\n"
    "want = (100*i0 + 10*i1 + i2).astype(np.uint16)\n"
    "for a in (skimage.io.imread(d + '/order.tif'), tifffile.imread(d + '/order.tif')):\n"
    "    if a.shape != (6, 4, 5) or a.dtype != np.uint16 or not np.array_equal(a, want):\n"
    "        print('order', a.shape, a.dtype); sys.exit(1)\n"
    "t = tifffile.TiffFile(d + '/order.tif')\n"
    "m = t.imagej_metadata\n"
    "if not t.is_imagej or m['spacing'] != 0.16 or m['unit'] != 'micron' or m['images'] != 6 or m['slices'] != 6:\n"
    "    print('imagej', m); sys.exit(1)\n"
    "pg = t.pages[0]\n"
    "x = pg.tags['XResolution'].value; y = pg.tags['YResolution'].value\n"
    "if abs(x[1]/x[0] - 0.5) > 1e-6 or abs(y[1]/y[0] - 0.25) > 1e-6: print('res', x, y); sys.exit(1)\n"
    "if 'DateTime' in pg.tags or 'Software' in pg.tags: print('tags'); sys.exit(1)\n"
    "t = tifffile.TiffFile(d + '/big.tif')\n"
    "i0, i1, i2 = np.indices((3, 4, 5))\n"
    "if not t.is_bigtiff or not np.array_equal(t.asarray(), 100*i0 + 10*i1 + i2): print('big'); sys.exit(1)\n"
    "i0, i1, i2 = np.indices((5, 3, 4))\n"
    "tifffile.imwrite(d + '/sk.tif', ((100*i0 + 10*i1 + i2) % 256).astype(np.uint8),\n"
    "                 compression='zlib', imagej=False, photometric='minisblack')\n"
    "tifffile.imwrite(d + '/rgb.tif', np.zeros((4, 4, 3), np.uint8), photometric='rgb')\n"
    "tifffile.imwrite(d + '/ij.tif', (100*i0 + 10*i1 + i2).astype(np.float32), imagej=True,\n"
    "                 photometric='minisblack', resolution=(1/0.5, 1/0.25),\n"
    "                 metadata={'spacing': 2.0, 'unit': 'um'})\n"
    "tifffile.imwrite(d + '/trunc.tif', (100*i0 + 10*i1 + i2).astype('>u2'), imagej=True,\n"
    "                 byteorder='>', truncate=True, photometric='minisblack')\n"
    "if len(tifffile.TiffFile(d + '/trunc.tif').pages) != 1: print('truncate'); sys.exit(1)\n";

static void tifffile_and_skimage_should_read_our_layout_and_we_theirs(void) {
    char *dir = uf_test_tmpdir(), *order = path_in(dir, "order.tif"), *big = path_in(dir, "big.tif");
    geo_volume v, want;
    uf_error err = {0};
    fill(&v, GEO_U16, 6, 4, 5);
    geo_volume_set_spacing(&v, (const double[3]){0.16, 0.25, 0.5});
    CHECK_OK(geo_volume_write_tiff(order, &v, &err), &err);
    geo_volume_free(&v);
    fill(&v, GEO_U16, 3, 4, 5);
    const geo_tiff_opts o = {.force_bigtiff = 1};
    CHECK_OK(geo_volume_write_tiff_opts(big, &v, &o, &err), &err);
    geo_volume_free(&v);
    int rc = run_python(dir, kPython, dir);
    rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
    if (rc == 77 || rc == 127) {
        uf_test_skip("/usr/bin/python3 with tifffile and skimage not found");
    } else {
        CHECK_INT(rc, 0);
        char *sk = path_in(dir, "sk.tif"), *rgb = path_in(dir, "rgb.tif"), *ij = path_in(dir, "ij.tif");
        fill(&want, GEO_U8, 5, 3, 4);
        CHECK_OK(geo_volume_read_tiff(sk, &v, &err), &err); /* zlib-compressed, not ImageJ */
        CHECK(v.dims[0] == 5 && v.dims[1] == 3 && v.dims[2] == 4 && v.dtype == GEO_U8);
        CHECK(v.data && !memcmp(v.data, want.data, 60));
        CHECK(v.spacing[0] == 1 && v.spacing[1] == 1 && v.spacing[2] == 1 && !v.calibrated);
        geo_volume_free(&want);
        CHECK_OK(geo_volume_read_tiff(ij, &v, &err), &err);
        CHECK(v.dtype == GEO_F32 && v.dims[0] == 5);
        CHECK_NEAR(v.spacing[0], 2.0, 0);
        CHECK_NEAR(v.spacing[1], 0.25, 1e-6);
        CHECK_NEAR(v.spacing[2], 0.5, 1e-6);
        CHECK(v.calibrated); /* unit 'um' */
        CHECK(v.data && ((float *)v.data)[(4 * 3 + 2) * 4 + 3] == 423.0f);
        /* ImageJ's > 4 GiB form (one directory, images=5), big-endian */
        char *trunc = path_in(dir, "trunc.tif");
        CHECK_OK(geo_volume_read_tiff(trunc, &v, &err), &err);
        CHECK(v.dtype == GEO_U16 && v.dims[0] == 5 && v.dims[1] == 3 && v.dims[2] == 4);
        CHECK(v.data && ((uint16_t *)v.data)[(4 * 3 + 2) * 4 + 3] == 423);
        free(trunc);
        uf_error_clear(&err);
        CHECK_INT(geo_volume_read_tiff(rgb, &v, &err), UF_EINVAL);
        CHECK(strstr(err.msg, "samples per pixel") != NULL);
        geo_volume_free(&v);
        free(sk);
        free(rgb);
        free(ij);
    }
    free(order);
    free(big);
    free(dir);
}

static void bad_files_and_volumes_should_fail_with_clear_errors(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "junk.tif"), *q = path_in(dir, "none.tif");
    geo_volume v;
    uf_error err = {0};
    geo_volume_init(&v);
    CHECK_INT(geo_volume_read_tiff(q, &v, &err), UF_EIO);
    CHECK(strstr(err.msg, "none.tif") != NULL);
    FILE *f = fopen(p, "w");
    fputs("II*\0not really a tiff", f);
    fclose(f);
    uf_error_clear(&err);
    CHECK_INT(geo_volume_read_tiff(p, &v, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_volume_write_tiff(p, &v, &err), UF_EINVAL); /* empty volume */
    uf_error_clear(&err);
    fill(&v, GEO_U8, 2, 2, 2);
    v.spacing[1] = 0;
    v.calibrated = 1;
    CHECK_INT(geo_volume_write_tiff(p, &v, &err), UF_EINVAL);
    geo_volume_free(&v);
    free(p);
    free(q);
    free(dir);
}

static void publishing_a_volume_as_tiff_should_copy_its_bytes(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "v.tif"), *q = path_in(dir, "pub.tiff");
    geo_volume v;
    uf_error err = {0};
    fill(&v, GEO_U8, 3, 3, 3);
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    CHECK_OK(uf_convert_volume(p, q, "tiff", &err), &err);
    size_t n1 = 0, n2 = 0;
    char *b1 = uf_test_read_file(p, &n1), *b2 = uf_test_read_file(q, &n2);
    CHECK(b1 && b2 && n1 == n2 && !memcmp(b1, b2, n1));
    free(b1);
    free(b2);
    CHECK_INT(uf_convert_volume(p, q, "png", &err), UF_EINVAL);
    geo_volume_free(&v);
    free(p);
    free(q);
    free(dir);
}

int main(void) {
    UF_RUN(every_dtype_should_round_trip_with_its_spacing);
    UF_RUN(a_single_page_and_large_pages_should_round_trip);
    UF_RUN(two_writes_should_give_identical_bytes);
    UF_RUN(forced_bigtiff_should_be_bigtiff_and_read_back);
    UF_RUN(tifffile_and_skimage_should_read_our_layout_and_we_theirs);
    UF_RUN(bad_files_and_volumes_should_fail_with_clear_errors);
    UF_RUN(publishing_a_volume_as_tiff_should_copy_its_bytes);
    return uf_test_done();
}
