/* tests/core/io/tiff_components_test.c: volumes of C > 1 components per voxel (the topography
 * space's (x, y, z) float32 triples) as TIFF — written as an ImageJ hyperstack of n0 slices of
 * C channels, read back the same by us (data, dims, components, dtype, spacing), by libtiff
 * (the pages and the description), by tifffile (Debian's python3-tifffile: ZCYX) and by ImageJ
 * (Debian's imagej: C channels, n0 slices, 32-bit); the file's hash is not that of the same
 * bytes as one component; geo_tiff_read_info says the shape without the pixels; a file that
 * claims components it does not hold is an error; publishing float64 keeps the components.
 * tifffile and ImageJ skip with a message when missing. */
#include "stages/core/io/tiff_io.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <tiffio.h>

#include "engine/hash.h"
#include "stages/glue/artifact.h"
#include "tests/test.h"

enum { D = 4, M = 5, N = 6, C = 3 };

/* The value of component c of voxel (d, u, v): distinct and exact in float32. */
static double value(size_t d, size_t u, size_t v, size_t c) {
    return 1000.0 * (double)d + 100.0 * (double)u + 10.0 * (double)v + (double)c + 0.25;
}

static char g_dir[4096], g_space[4200], g_flat[4200], g_f64[4200], g_pub[4200];

static void write_files(void) {
    char *d = uf_test_tmpdir();
    snprintf(g_dir, sizeof g_dir, "%s", d);
    free(d);
    snprintf(g_space, sizeof g_space, "%s/space.tif", g_dir);
    snprintf(g_flat, sizeof g_flat, "%s/flat.tif", g_dir);
    snprintf(g_f64, sizeof g_f64, "%s/space64.tif", g_dir);
    snprintf(g_pub, sizeof g_pub, "%s/space64_pub.tif", g_dir);
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc_c(&v, D, M, N, C, GEO_F32, &err), &err);
    CHECK_INT((long)geo_volume_count(&v), D * M * N * C);
    for (size_t a = 0; a < D; a++)
        for (size_t u = 0; u < M; u++)
            for (size_t w = 0; w < N; w++)
                for (size_t c = 0; c < C; c++)
                    ((float *)v.data)[((a * M + u) * N + w) * C + c] = (float)value(a, u, w, c);
    CHECK_OK(geo_volume_write_tiff(g_space, &v, &err), &err);
    v.components = 1, v.dims[2] = N * C; /* the same bytes as one component per voxel */
    CHECK_OK(geo_volume_write_tiff(g_flat, &v, &err), &err);
    geo_volume w;
    geo_volume_init(&w);
    CHECK_OK(geo_volume_alloc_c(&w, D, M, N, C, GEO_F64, &err), &err);
    for (size_t i = 0; i < geo_volume_count(&w); i++) ((double *)w.data)[i] = ((float *)v.data)[i];
    geo_volume_set_spacing(&w, (const double[3]){0.5, 0.16, 0.2});
    CHECK_OK(geo_volume_write_tiff(g_f64, &w, &err), &err);
    CHECK_OK(uf_convert_volume(g_f64, g_pub, "tif", &err), &err);
    geo_volume_free(&v), geo_volume_free(&w);
}

/* 1 when v is the (D, M, N, C) volume of value(), as dtype. */
static int is_the_space(const geo_volume *v, geo_dtype dtype) {
    if (v->dims[0] != D || v->dims[1] != M || v->dims[2] != N || geo_volume_components(v) != C || v->dtype != dtype ||
        v->channels_last)
        return 0;
    for (size_t a = 0; a < D; a++)
        for (size_t u = 0; u < M; u++)
            for (size_t w = 0; w < N; w++)
                for (size_t c = 0; c < C; c++) {
                    const size_t e = ((a * M + u) * N + w) * C + c;
                    const double x = dtype == GEO_F32 ? ((const float *)v->data)[e] : ((const double *)v->data)[e];
                    if (x != value(a, u, w, c)) return 0;
                }
    return 1;
}

static void a_volume_of_components_should_come_back_as_written(void) {
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_read_tiff(g_space, &v, &err), &err);
    CHECK(is_the_space(&v, GEO_F32) && !v.calibrated);
    CHECK_OK(geo_volume_read_tiff(g_f64, &v, &err), &err);
    CHECK(is_the_space(&v, GEO_F64) && v.calibrated && v.spacing[0] == 0.5 && v.spacing[1] == 0.16 &&
          v.spacing[2] == 0.2);
    CHECK_OK(geo_volume_read_tiff(g_pub, &v, &err), &err); /* published: float32, components and calibration kept */
    CHECK(is_the_space(&v, GEO_F32) && v.calibrated && v.spacing[0] == 0.5);
    CHECK_OK(geo_volume_read_tiff(g_flat, &v, &err), &err);
    CHECK(v.dims[2] == N * C && geo_volume_components(&v) == 1);
    geo_volume_free(&v);
    geo_tiff_info in;
    CHECK_OK(geo_tiff_read_info(g_space, &in, &err), &err);
    CHECK(in.pages == D * C && in.components == C && in.rows == M && in.columns == N && in.dtype == GEO_F32);
    CHECK(in.channels == C && in.slices == D && in.frames == 1);
    CHECK_OK(geo_tiff_read_info(g_flat, &in, &err), &err);
    CHECK(in.pages == D && in.components == 1 && in.columns == N * C);
}

static void the_cache_hash_should_tell_the_components_apart(void) {
    uf_hash a, b;
    uf_error err = {0};
    CHECK_OK(uf_hash_file(g_space, &a, &err), &err);
    CHECK_OK(uf_hash_file(g_flat, &b, &err), &err);
    CHECK(!uf_hash_equal(&a, &b));
    /* and the same volume gives the same bytes */
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_read_tiff(g_space, &v, &err), &err);
    char again[4300];
    snprintf(again, sizeof again, "%s/again.tif", g_dir);
    CHECK_OK(geo_volume_write_tiff(again, &v, &err), &err);
    CHECK_OK(uf_hash_file(again, &b, &err), &err);
    CHECK(uf_hash_equal(&a, &b));
    geo_volume_free(&v);
}

static void libtiff_should_see_a_hyperstack_of_channels(void) {
    TIFF *t = TIFFOpen(g_space, "r");
    CHECK(t != NULL);
    if (!t) return;
    const char *d = NULL;
    CHECK_INT(TIFFNumberOfDirectories(t), D * C);
    CHECK(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) && d &&
          strstr(d, "\nimages=12\nchannels=3\nslices=4\nframes=1\n") && strstr(d, "\nhyperstack=true\n") &&
          strstr(d, "\nuf_layout=components\n"));
    int bad = 0;
    for (size_t p = 0; p < D * C; p++) {
        uint16_t spp = 0, bps = 0;
        float row[N];
        CHECK(TIFFSetDirectory(t, (tdir_t)p));
        TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
        TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bps);
        bad += spp != 1 || bps != 32;
        for (uint32_t u = 0; u < M; u++) { /* page d·C + c holds component c of slice d */
            bad += TIFFReadScanline(t, row, u, 0) != 1;
            for (size_t w = 0; w < N; w++) bad += row[w] != (float)value(p / C, u, w, p % C);
        }
    }
    CHECK_INT(bad, 0);
    TIFFClose(t);
}

/* A TIFF that says components (uf_layout) over a page count that does not divide: an error. */
static void a_file_claiming_components_it_lacks_should_be_an_error(void) {
    char path[4300];
    snprintf(path, sizeof path, "%s/liar.tif", g_dir);
    TIFF *t = TIFFOpen(path, "w");
    CHECK(t != NULL);
    if (!t) return;
    for (int p = 0; p < 2; p++) {
        uint8_t px = 7;
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 1u), TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u);
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8), TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        if (!p)
            TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION,
                         "ImageJ=1.11a\nimages=3\nchannels=3\nslices=1\nuf_layout=components\n");
        TIFFWriteScanline(t, &px, 0, 0);
        TIFFWriteDirectory(t);
    }
    TIFFClose(t);
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_INT(geo_volume_read_tiff(path, &v, &err), UF_EINVAL);
    CHECK(strstr(err.msg,
                 "says it holds 3 components per voxel in 1 slices (uf_layout=components), but it has 2 pages") !=
          NULL);
    geo_volume_free(&v);
}

static const char kPython[] =
    "import sys\n"
    "try:\n"
    "    import numpy as np, tifffile\n"
    "except ImportError:\n"
    "    sys.exit(77)\n"
    "d, u, v, c = np.meshgrid(np.arange(4), np.arange(5), np.arange(6), np.arange(3), indexing='ij')\n"
    "want = (1000.0 * d + 100.0 * u + 10.0 * v + c + 0.25).astype(np.float32)  # (D, M, N, 3)\n"
    "s = tifffile.TiffFile(sys.argv[1]).series[0]; a = s.asarray()\n"
    "if s.axes != 'ZCYX' or a.shape != (4, 3, 5, 6) or a.dtype != np.float32 or not np.array_equal(a.transpose(0, 2, "
    "3, 1), want):\n"
    "    print('space', s.axes, a.shape, a.dtype); sys.exit(1)\n"
    "a = tifffile.imread(sys.argv[2])\n"
    "if a.shape != (4, 3, 5, 6) or a.dtype != np.float32 or not np.array_equal(a.transpose(0, 2, 3, 1), want):\n"
    "    print('published', a.shape, a.dtype); sys.exit(1)\n";

static void tifffile_should_read_z_c_y_x(void) {
    char py[4300], cmd[16000];
    snprintf(py, sizeof py, "%s/check.py", g_dir);
    FILE *f = fopen(py, "w");
    CHECK(f != NULL);
    if (!f) return;
    fputs(kPython, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s'", py, g_space, g_pub);
    int rc = system(cmd);
    rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
    if (rc == 77 || rc == 127)
        uf_test_skip("/usr/bin/python3 with tifffile not found (apt-get install python3-tifffile)");
    else CHECK_INT(rc, 0);
}

static const char kJava[] =
    "import ij.IJ;\n"
    "import ij.ImagePlus;\n"
    "public class IjChannels {\n"
    "    public static void main(String[] a) {\n"
    "        for (String p : a) {\n"
    "            ImagePlus imp = IJ.openImage(p);\n"
    "            if (imp == null) { System.out.println(\"cannot open \" + p); continue; }\n"
    "            imp.setPosition(3, 2, 1);\n" /* channel 3 (z), slice 2 (d = 1) */
    "            System.out.println(imp.getWidth() + \" \" + imp.getHeight() + \" c\" + imp.getNChannels() +\n"
    "                \" z\" + imp.getNSlices() + \" t\" + imp.getNFrames() + \" bits\" + imp.getBitDepth() +\n"
    "                \" v\" + imp.getProcessor().getPixelValue(4, 3));\n"
    "        }\n"
    "    }\n"
    "}\n";

static void imagej_should_open_channels_of_slices(void) {
    const char *jar = "/usr/share/java/ij.jar";
    FILE *j = fopen(jar, "r");
    if (system("command -v java >/dev/null 2>&1") != 0 || !j) {
        if (j) fclose(j);
        uf_test_skip("ImageJ not found (apt-get install imagej openjdk-17-jdk-headless)");
        return;
    }
    fclose(j);
    char src[4300], out[4300], cmd[32000];
    snprintf(src, sizeof src, "%s/IjChannels.java", g_dir);
    snprintf(out, sizeof out, "%s/ij.txt", g_dir);
    FILE *f = fopen(src, "w");
    CHECK(f != NULL);
    if (!f) return;
    fputs(kJava, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "cd '%s' && java -Djava.awt.headless=true -cp %s IjChannels.java '%s' '%s' > '%s' 2>&1",
             g_dir, jar, g_space, g_pub, out);
    int rc = system(cmd);
    char *text = uf_test_read_file(out, NULL);
    if (rc != 0 && text && strstr(text, "error: ")) {
        uf_test_skip("java cannot run a source file here (install openjdk-17-jdk-headless)");
    } else {
        CHECK_INT(rc, 0);
        /* width height channels slices frames bits, and the pixel (x 4, y 3) of slice 1, channel 2 */
        char want[128];
        snprintf(want, sizeof want, "6 5 c3 z4 t1 bits32 v%.2f\n", value(1, 3, 4, 2));
        if (!text || !strstr(text, want)) fprintf(stderr, "ImageJ said:\n%s(wanted twice: %s)", text ? text : "", want);
        const char *first = text ? strstr(text, want) : NULL;
        CHECK(first && strstr(first + 1, want)); /* the stage's file and the published one */
    }
    free(text);
}

int main(void) {
    write_files();
    UF_RUN(a_volume_of_components_should_come_back_as_written);
    UF_RUN(the_cache_hash_should_tell_the_components_apart);
    UF_RUN(libtiff_should_see_a_hyperstack_of_channels);
    UF_RUN(a_file_claiming_components_it_lacks_should_be_an_error);
    UF_RUN(tifffile_should_read_z_c_y_x);
    UF_RUN(imagej_should_open_channels_of_slices);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", g_dir);
    return uf_test_done();
}
