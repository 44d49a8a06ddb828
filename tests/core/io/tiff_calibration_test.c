/* tests/core/io/tiff_calibration_test.c: what a TIFF says of its voxel size and channels,
 * read back three ways: libtiff's tags (here), tifffile (/usr/bin/python3, Debian's
 * python3-tifffile) and ImageJ itself (Debian's imagej: its opener IJ.openImage through a
 * ten-line Java program, since the macro interpreter's open() needs a display).  The last
 * two skip with a message when missing.
 *
 *   calibrated stack   ImageJ unit=micron, spacing=s0, X/YResolution 1/s2, 1/s1: ImageJ shows
 *                      s2 × s1 × s0 micron
 *   uncalibrated       no unit, spacing or resolution tags: ImageJ shows 1 pixel
 *   channels_last      (M, W, 3) float64 as 3 pages of W × M, channels=3: tifffile sees three
 *                      channels of one W × M image, and we read (M, W, 3) back; published,
 *                      it is float32 (ImageJ opens no 64-bit float), which ImageJ opens as
 *                      three channels */
#include "stages/core/io/tiff_io.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <tiffio.h>

#include "stages/glue/artifact.h"
#include "tests/test.h"

static char *path_in(const char *dir, const char *name) {
    char *p = malloc(strlen(dir) + strlen(name) + 2);
    sprintf(p, "%s/%s", dir, name);
    return p;
}

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

/* Writes the three files of this test into dir. */
static void write_three(const char *dir) {
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc(&v, 4, 5, 6, GEO_U8, &err), &err);
    geo_volume_set_spacing(&v, (const double[3]){0.5, 0.16, 0.2});
    char *p = path_in(dir, "cal.tif");
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    free(p);
    v.calibrated = 0;
    v.spacing[0] = v.spacing[1] = v.spacing[2] = 1;
    p = path_in(dir, "uncal.tif");
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    free(p);
    CHECK_OK(geo_volume_alloc(&v, 7, 9, 3, GEO_F64, &err), &err); /* a uv map: M=7, W=9 */
    for (size_t i = 0; i < 7 * 9 * 3; i++) ((double *)v.data)[i] = (double)i + 0.125;
    v.channels_last = 1;
    p = path_in(dir, "uv.tif");
    CHECK_OK(geo_volume_write_tiff(p, &v, &err), &err);
    char *q = path_in(dir, "uv_pub.tif"); /* as published: float32 */
    CHECK_OK(uf_convert_volume(p, q, "tif", &err), &err);
    free(p), free(q);
    geo_volume_free(&v);
}

static void libtiff_should_read_the_calibration_tags(void) {
    char *dir = uf_test_tmpdir();
    write_three(dir);
    char *p = path_in(dir, "cal.tif");
    TIFF *t = TIFFOpen(p, "r");
    CHECK(t != NULL);
    if (t) {
        float xr = 0, yr = 0;
        uint16_t ru = 0;
        const char *d = NULL;
        CHECK(TIFFGetField(t, TIFFTAG_XRESOLUTION, &xr) && fabs(xr - 5.0f) < 1e-5); /* 1 / 0.2 µm */
        CHECK(TIFFGetField(t, TIFFTAG_YRESOLUTION, &yr) && fabs(yr - 6.25f) < 1e-5); /* 1 / 0.16 µm */
        CHECK(TIFFGetField(t, TIFFTAG_RESOLUTIONUNIT, &ru) && ru == RESUNIT_NONE);
        CHECK(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) && d && strstr(d, "\nunit=micron\n") &&
              strstr(d, "\nspacing=0.5\n") && strstr(d, "\nslices=4\n"));
        TIFFClose(t);
    }
    free(p);
    p = path_in(dir, "uncal.tif");
    t = TIFFOpen(p, "r");
    CHECK(t != NULL);
    if (t) {
        float xr = 0;
        const char *d = NULL;
        CHECK(!TIFFGetField(t, TIFFTAG_XRESOLUTION, &xr)); /* no calibration rather than 1 µm */
        CHECK(!TIFFGetField(t, TIFFTAG_YRESOLUTION, &xr));
        CHECK(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) && d && !strstr(d, "unit=") && !strstr(d, "spacing="));
        TIFFClose(t);
    }
    free(p);
    p = path_in(dir, "uv.tif");
    t = TIFFOpen(p, "r");
    CHECK(t != NULL);
    if (t) {
        uint32_t w = 0, h = 0;
        uint16_t bps = 0, spp = 0;
        const char *d = NULL;
        CHECK_INT(TIFFNumberOfDirectories(t), 3);
        CHECK(TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w) && w == 9 && TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h) && h == 7);
        CHECK(TIFFGetField(t, TIFFTAG_BITSPERSAMPLE, &bps) && bps == 64);
        CHECK(TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp) && spp == 1);
        CHECK(TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) && d && strstr(d, "\nchannels=3\n") &&
              strstr(d, "\nhyperstack=true\n") && strstr(d, "\nimages=3\n"));
        double row[9];
        CHECK(TIFFSetDirectory(t, 2) && TIFFReadScanline(t, row, 1, 0) == 1);
        CHECK(row[4] == (double)((1 * 9 + 4) * 3 + 2) + 0.125); /* page c holds channel c */
        TIFFClose(t);
    }
    free(p);
    free(dir);
}

static void our_reader_should_give_back_what_was_written(void) {
    char *dir = uf_test_tmpdir();
    write_three(dir);
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    char *p = path_in(dir, "cal.tif");
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(v.calibrated && v.spacing[0] == 0.5 && v.spacing[1] == 0.16 && v.spacing[2] == 0.2);
    geo_tiff_info in;
    CHECK_OK(geo_tiff_read_info(p, &in, &err), &err);
    CHECK(in.pages == 4 && in.known[0] && in.known[1] && in.known[2] && in.spacing[0] == 0.5);
    free(p);
    p = path_in(dir, "uncal.tif");
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(!v.calibrated && v.spacing[0] == 1 && v.spacing[2] == 1);
    CHECK_OK(geo_tiff_read_info(p, &in, &err), &err);
    CHECK(!in.known[0] && !in.known[1] && !in.known[2]);
    free(p);
    p = path_in(dir, "uv.tif");
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(v.channels_last && v.dims[0] == 7 && v.dims[1] == 9 && v.dims[2] == 3 && v.dtype == GEO_F64);
    int same = v.data != NULL;
    for (size_t i = 0; same && i < 7 * 9 * 3; i++) same = ((double *)v.data)[i] == (double)i + 0.125;
    CHECK(same);
    free(p);
    p = path_in(dir, "uv_pub.tif");
    CHECK_OK(geo_volume_read_tiff(p, &v, &err), &err);
    CHECK(v.channels_last && v.dims[0] == 7 && v.dims[2] == 3 && v.dtype == GEO_F32);
    same = v.data != NULL;
    for (size_t i = 0; same && i < 7 * 9 * 3; i++) same = ((float *)v.data)[i] == (float)((double)i + 0.125);
    CHECK(same);
    free(p);
    geo_volume_free(&v);
    free(dir);
}

static const char kPython[] =
    "import sys\n"
    "try:\n"
    "    import numpy as np, tifffile\n"
    "except ImportError:\n"
    "    sys.exit(77)\n"
    "d = sys.argv[1]\n"
    "t = tifffile.TiffFile(d + '/cal.tif'); m = t.imagej_metadata; pg = t.pages[0]\n"
    "x = pg.tags['XResolution'].value; y = pg.tags['YResolution'].value\n"
    "if m['unit'] != 'micron' or m['spacing'] != 0.5 or abs(x[1]/x[0] - 0.2) > 1e-6 or abs(y[1]/y[0] - 0.16) > 1e-6:\n"
    "    print('cal', m, x, y); sys.exit(1)\n"
    "t = tifffile.TiffFile(d + '/uncal.tif'); m = t.imagej_metadata\n"
    "if 'unit' in m or 'spacing' in m or 'XResolution' in t.pages[0].tags: print('uncal', m); sys.exit(1)\n"
    "t = tifffile.TiffFile(d + '/uv.tif'); s = t.series[0]; a = s.asarray()\n"
    "want = (np.arange(7*9*3, dtype=float) + 0.125).reshape(7, 9, 3).transpose(2, 0, 1)\n"
    "if s.axes != 'CYX' or a.shape != (3, 7, 9) or a.dtype != np.float64 or not np.array_equal(a, want):\n"
    "    print('uv', s.axes, a.shape, a.dtype); sys.exit(1)\n"
    "a = tifffile.imread(d + '/uv_pub.tif')\n"
    "if a.shape != (3, 7, 9) or a.dtype != np.float32 or not np.array_equal(a, want.astype(np.float32)):\n"
    "    print('uv_pub', a.shape, a.dtype); sys.exit(1)\n";

static void tifffile_should_see_the_spacing_and_the_channels(void) {
    char *dir = uf_test_tmpdir(), *py = path_in(dir, "check.py");
    write_three(dir);
    write_file(py, kPython);
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s", py, dir);
    int rc = system(cmd);
    rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
    if (rc == 77 || rc == 127) uf_test_skip("/usr/bin/python3 with tifffile not found (apt-get install python3-tifffile)");
    else CHECK_INT(rc, 0);
    free(py);
    free(dir);
}

static const char kJava[] =
    "import ij.IJ;\n"
    "import ij.ImagePlus;\n"
    "import ij.measure.Calibration;\n"
    "public class IjInfo {\n"
    "    public static void main(String[] a) {\n"
    "        for (String p : a) {\n"
    "            ImagePlus imp = IJ.openImage(p);\n"
    "            if (imp == null) { System.out.println(\"cannot open \" + p); continue; }\n"
    "            Calibration c = imp.getCalibration();\n"
    "            System.out.println(imp.getWidth() + \" \" + imp.getHeight() + \" c\" + imp.getNChannels() +\n"
    "                \" z\" + imp.getNSlices() + \" bits\" + imp.getBitDepth() + \" \" + c.pixelWidth + \" \" +\n"
    "                c.pixelHeight + \" \" + c.pixelDepth + \" \" + c.getUnit());\n"
    "        }\n"
    "    }\n"
    "}\n";

static void imagej_should_open_them_calibrated_and_as_channels(void) {
    const char *jar = "/usr/share/java/ij.jar";
    if (system("command -v java >/dev/null 2>&1") != 0 || !fopen(jar, "r")) {
        uf_test_skip("ImageJ not found (apt-get install imagej openjdk-17-jdk-headless)");
        return;
    }
    char *dir = uf_test_tmpdir(), *src = path_in(dir, "IjInfo.java"), *out = path_in(dir, "ij.txt");
    write_three(dir);
    write_file(src, kJava);
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd %s && java -Djava.awt.headless=true -cp %s IjInfo.java cal.tif uncal.tif uv_pub.tif > %s 2>&1",
             dir, jar, out);
    int rc = system(cmd);
    size_t n = 0;
    char *text = uf_test_read_file(out, &n);
    if (rc != 0 && text && strstr(text, "error: ")) { /* no compiler: a JRE without the JDK */
        uf_test_skip("java cannot run a source file here (install openjdk-17-jdk-headless)");
    } else {
        CHECK_INT(rc, 0);
        /* width height channels slices bits pixelWidth pixelHeight pixelDepth unit */
        CHECK(text && strstr(text, "6 5 c1 z4 bits8 0.2 0.16 0.5 micron\n"));
        CHECK(text && strstr(text, "6 5 c1 z4 bits8 1.0 1.0 1.0 pixel\n"));
        CHECK(text && strstr(text, "9 7 c3 z1 bits32 1.0 1.0 1.0 pixel\n")); /* float64 opens as 32-bit */
        if (text && !strstr(text, "c3 z1")) fprintf(stderr, "ImageJ said:\n%s", text);
    }
    free(text);
    free(src);
    free(out);
    free(dir);
}

int main(void) {
    UF_RUN(libtiff_should_read_the_calibration_tags);
    UF_RUN(our_reader_should_give_back_what_was_written);
    UF_RUN(tifffile_should_see_the_spacing_and_the_channels);
    UF_RUN(imagej_should_open_them_calibrated_and_as_channels);
    return uf_test_done();
}
