/* stages/core/io/tiff_io.c: volumes to and from multi-page TIFF, through libtiff.
 *
 * Page i0 holds the n1×n2 slice v[i0,:,:] (ImageLength n1 rows, ImageWidth n2 columns),
 * minisblack, one sample, uncompressed, little-endian, one strip per page, the pages'
 * pixels one contiguous block after all directories (as ImageJ writes stacks).  The first
 * page carries ImageJ's metadata:
 *     ImageDescription "ImageJ=1.11a\nimages=N\nslices=N\n" (when N > 1)
 *         calibrated:   "unit=micron\nspacing=s0\nloop=false\nuf_spacing=s0 s1 s2\n",
 *                       XResolution = 1/s2, YResolution = 1/s1 (pixels per µm), ResolutionUnit
 *                       none: Fiji shows the stack with its voxel size;
 *         uncalibrated: "loop=false\n" and no resolution tags: Fiji shows pixels.
 *     channels_last (rows, columns, C): the C pages are the channels, and the description
 *         says "images=C\nchannels=C\nslices=1\nframes=1\nhyperstack=true\nmode=grayscale\n
 *         uf_layout=channels_last\n" (then the calibration as above), so ImageJ, napari and
 *         tifffile show C channels; the reader turns such a file (only ours, by uf_layout: a
 *         tifffile imagej=True 3-D array also says channels=N) back into (rows, columns, C).
 *     C > 1 components per voxel (n0, n1, n2, C): n0·C pages in ImageJ's hyperstack order,
 *         channel fastest (page i0·C + c holds component c of slice i0), and the description
 *         says "images=n0·C\nchannels=C\nslices=n0\nframes=1\nhyperstack=true\n
 *         mode=grayscale\nuf_layout=components\n": ImageJ shows n0 slices of C channels
 *         (it opens no 3-sample float pixels, so the components are not samples of a page),
 *         tifffile reads (n0, C, n1, n2), axes ZCYX; the reader (by uf_layout again) gives
 *         back the (n0, n1, n2, C) volume.
 * (uf_spacing repeats the three spacings exactly, since TIFF rationals round them; Fiji and
 * tifffile ignore keys they do not know).  No DateTime, Software or host tags, so the same
 * volume gives the same bytes.  BigTIFF ("w8") once the pixel data passes 4 GiB − 16 MiB
 * (room for the directories), or when forced.
 *
 * Reading also takes ImageJ's form for stacks past 4 GiB: one directory, images=N, the N
 * pages contiguous after the first.
 *
 * libtiff's messages go to a per-handle handler that keeps the first error for uf_error;
 * nothing is printed.
 */
#include "stages/core/io/tiff_io.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <tiffio.h>
#include <unistd.h>

#include "base/numfmt.h"

#define BIGTIFF_THRESHOLD ((uint64_t)0xFFFFFFFFu - (16u << 20))

static int on_error(TIFF *t, void *ud, const char *module, const char *fmt, va_list ap) {
    (void)t;
    geo_tiff_msg *m = ud;
    if (!m->text[0]) {
        char buf[200];
        vsnprintf(buf, sizeof buf, fmt, ap);
        snprintf(m->text, sizeof m->text, "%s: %s", module ? module : "libtiff", buf);
    }
    return 1;
}

static int on_warning(TIFF *t, void *ud, const char *module, const char *fmt, va_list ap) {
    (void)t, (void)ud, (void)module, (void)fmt, (void)ap;
    return 1;
}

TIFF *geo_tiff_open(const char *path, const char *mode, geo_tiff_msg *m) {
    TIFFOpenOptions *o = TIFFOpenOptionsAlloc();
    if (!o) return NULL;
    TIFFOpenOptionsSetErrorHandlerExtR(o, on_error, m);
    TIFFOpenOptionsSetWarningHandlerExtR(o, on_warning, m);
    TIFF *t = TIFFOpenExt(path, mode, o);
    TIFFOpenOptionsFree(o);
    return t;
}

/* ---- writing ---------------------------------------------------------------------------- */

static void description(const geo_volume *v, size_t channels, char *out, size_t n) {
    size_t k = 0;
    const size_t C = geo_volume_components(v);
#define PUT(...) (k += (size_t)snprintf(out + k, k < n ? n - k : 0, __VA_ARGS__))
    PUT("ImageJ=1.11a\n");
    if (channels) /* a hyperstack of `channels` pages, one slice, one frame */
        PUT("images=%zu\nchannels=%zu\nslices=1\nframes=1\nhyperstack=true\nmode=grayscale\n"
            "uf_layout=channels_last\n", channels, channels);
    else if (C > 1) /* a hyperstack of n0 slices of C channels */
        PUT("images=%zu\nchannels=%zu\nslices=%zu\nframes=1\nhyperstack=true\nmode=grayscale\n"
            "uf_layout=components\n", v->dims[0] * C, C, v->dims[0]);
    else if (v->dims[0] > 1)
        PUT("images=%zu\nslices=%zu\n", v->dims[0], v->dims[0]);
    if (v->calibrated) {
        char s[3][40];
        for (int d = 0; d < 3; d++) uf_json_number(v->spacing[d], s[d], sizeof s[d]);
        PUT("unit=micron\nspacing=%s\nloop=false\nuf_spacing=%s %s %s\n", s[0], s[0], s[1], s[2]);
    } else
        PUT("loop=false\n");
#undef PUT
}

/* Tags of page i0 (one strip of n1 rows); then the directory is written with its strip
 * offsets deferred, so the pixel data can follow all directories contiguously. */
static int write_directory(TIFF *t, const geo_volume *v, size_t i0, const char *desc) {
    const size_t es = geo_dtype_size(v->dtype);
    const int is_float = v->dtype == GEO_F32 || v->dtype == GEO_F64;
    int ok = TIFFSetField(t, TIFFTAG_IMAGEWIDTH, (uint32_t)v->dims[2]) &&
             TIFFSetField(t, TIFFTAG_IMAGELENGTH, (uint32_t)v->dims[1]) &&
             TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, (uint16_t)(8 * es)) &&
             TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, (uint16_t)1) &&
             TIFFSetField(t, TIFFTAG_SAMPLEFORMAT,
                          (uint16_t)(is_float ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT)) &&
             TIFFSetField(t, TIFFTAG_PHOTOMETRIC, (uint16_t)PHOTOMETRIC_MINISBLACK) &&
             TIFFSetField(t, TIFFTAG_PLANARCONFIG, (uint16_t)PLANARCONFIG_CONTIG) &&
             TIFFSetField(t, TIFFTAG_COMPRESSION, (uint16_t)COMPRESSION_NONE) &&
             TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, (uint32_t)v->dims[1]);
    if (ok && v->calibrated)
        ok = TIFFSetField(t, TIFFTAG_XRESOLUTION, 1.0 / v->spacing[2]) &&
             TIFFSetField(t, TIFFTAG_YRESOLUTION, 1.0 / v->spacing[1]) &&
             TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, (uint16_t)RESUNIT_NONE);
    if (ok && i0 == 0) ok = TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, desc);
    return ok && TIFFDeferStrileArrayWriting(t) && TIFFWriteCheck(t, 0, "write_directory") &&
           TIFFWriteDirectory(t);
}

/* Component c of the n voxels of src (C values each, es bytes a value) into dst. */
static void gather(void *dst, const void *src, size_t n, size_t C, size_t c, size_t es) {
#define GATHER(T)                                                                            \
    for (size_t i = 0; i < n; i++) ((T *)dst)[i] = ((const T *)src)[i * C + c]
    switch (es) {
    case 1: GATHER(uint8_t); break;
    case 2: GATHER(uint16_t); break;
    case 4: GATHER(uint32_t); break;
    default: GATHER(uint64_t); break;
    }
#undef GATHER
}

/* The inverse: dst's component c of n voxels from the n values of src. */
static void scatter(void *dst, const void *src, size_t n, size_t C, size_t c, size_t es) {
#define SCATTER(T)                                                                           \
    for (size_t i = 0; i < n; i++) ((T *)dst)[i * C + c] = ((const T *)src)[i]
    switch (es) {
    case 1: SCATTER(uint8_t); break;
    case 2: SCATTER(uint16_t); break;
    case 4: SCATTER(uint32_t); break;
    default: SCATTER(uint64_t); break;
    }
#undef SCATTER
}

/* ImageJ (and tifffile for ImageJ files) read a stack as one contiguous block from the first
 * page's offset, so the layout is: header, every directory, then the pages in order.
 * Pass 1 writes the directories with deferred strip offsets; pass 2 walks them once to
 * learn their offsets, then appends each page's strip and patches its directory in place.
 * With C > 1 components, page i0·C + c is gathered into a page-sized buffer first. */
static int write_pages(TIFF *t, const geo_volume *v, size_t channels, geo_tiff_msg *m, const char *path,
                       uf_error *err) {
    const size_t C = geo_volume_components(v), es = geo_dtype_size(v->dtype);
    const size_t np = v->dims[0] * C, plane = v->dims[1] * v->dims[2], page = plane * es;
    char desc[512];
    description(v, channels, desc, sizeof desc);
    for (size_t i0 = 0; i0 < np; i0++)
        if (!write_directory(t, v, i0, desc))
            return UF_ERR(err, UF_EIO, NULL, "cannot write page %zu of '%s': %s", i0, path,
                          m->text[0] ? m->text : "libtiff failed");
    uint64_t *off = malloc(np * sizeof *off);
    unsigned char *buf = C > 1 ? malloc(page) : NULL;
    if (!off || (C > 1 && !buf)) {
        free(off), free(buf);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing '%s'", path);
    }
    int ok = TIFFSetDirectory(t, 0);
    off[0] = TIFFCurrentDirOffset(t);
    for (size_t i0 = 1; ok && i0 < np; i0++) {
        ok = TIFFReadDirectory(t);
        off[i0] = TIFFCurrentDirOffset(t);
    }
    size_t i0 = 0;
    for (; ok && i0 < np; i0++) {
        const unsigned char *p = (const unsigned char *)v->data + i0 * page;
        if (C > 1) {
            gather(buf, (const unsigned char *)v->data + (i0 / C) * page * C, plane, C, i0 % C, es);
            p = buf;
        }
        ok = TIFFSetSubDirectory(t, off[i0]) &&
             TIFFWriteEncodedStrip(t, 0, (void *)p, (tmsize_t)page) >= 0 &&
             TIFFForceStrileArrayWriting(t);
    }
    free(off), free(buf);
    if (!ok)
        return UF_ERR(err, UF_EIO, NULL, "cannot write the pixels of '%s': %s", path,
                      m->text[0] ? m->text : "libtiff failed");
    return 0;
}

int geo_volume_write_tiff_opts(const char *path, const geo_volume *v, const geo_tiff_opts *o,
                               uf_error *err) {
    size_t bytes = 0;
    const size_t C = geo_volume_components(v);
    int rc = geo_volume_bytes_c(v->dims[0], v->dims[1], v->dims[2], C, v->dtype, &bytes, err);
    if (rc) return rc;
    if (!v->data) return UF_ERR(err, UF_EINVAL, NULL, "cannot write an empty volume to '%s'", path);
    if (C > 1 && v->channels_last)
        return UF_ERR(err, UF_EINVAL, NULL, "a channels-last image of %zu components per pixel cannot be written to '%s'", C, path);
    if (v->dims[1] > UINT32_MAX || v->dims[2] > UINT32_MAX || v->dims[0] > (UINT32_MAX - 1) / C)
        return UF_ERR(err, UF_EINVAL, NULL, "volume '%zux%zux%zu' has more or larger pages than "
                      "TIFF allows", v->dims[0], v->dims[1], v->dims[2]);
    for (int k = 0; k < 3; k++)
        if (!(v->spacing[k] > 0) || v->spacing[k] > 1e300)
            return UF_ERR(err, UF_EINVAL, NULL, "volume spacing %d is not a positive number", k);
    const int big = (o && o->force_bigtiff) || (uint64_t)bytes > BIGTIFF_THRESHOLD;
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, big ? "w8l" : "wl", &m);
    if (!t)
        return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path,
                      m.text[0] ? m.text : strerror(errno));
    geo_volume planar; /* a channels-last image as one page per channel: (C, rows, columns) */
    geo_volume_init(&planar);
    if (v->channels_last) rc = geo_volume_transpose(v, (const int[3]){2, 0, 1}, &planar, err);
    if (!rc) rc = write_pages(t, v->channels_last ? &planar : v, v->channels_last ? v->dims[2] : 0, &m, path, err);
    geo_volume_free(&planar);
    TIFFClose(t);
    if (!rc && m.text[0]) rc = UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, m.text);
    if (rc) unlink(path);
    return rc;
}

int geo_volume_write_tiff(const char *path, const geo_volume *v, uf_error *err) {
    return geo_volume_write_tiff_opts(path, v, NULL, err);
}

/* ---- reading ---------------------------------------------------------------------------- */

/* strtod of a '.'-decimal number whatever the locale. */
static double parse_number(const char *s, char **end) {
    char buf[64];
    const char *dp = localeconv()->decimal_point;
    size_t k = 0;
    for (; *s && *s != '\n' && *s != ' ' && k + strlen(dp) + 1 < sizeof buf; s++) {
        if (*s == '.') { memcpy(buf + k, dp, strlen(dp)); k += strlen(dp); }
        else buf[k++] = *s;
    }
    buf[k] = 0;
    char *e = NULL;
    double x = strtod(buf, &e);
    if (end) *end = (e == buf) ? NULL : (char *)s;
    return x;
}

/* The value of "\nkey=" in an ImageJ description (up to the line's end, at most n-1
 * characters) into out; 0 when absent. */
static int ij_value(const char *d, const char *key, char *out, size_t n) {
    char pat[40];
    snprintf(pat, sizeof pat, "\n%s=", key);
    const char *p = strstr(d, pat);
    if (!p) return 0;
    p += strlen(pat);
    size_t k = 0;
    while (p[k] && p[k] != '\n' && k + 1 < n) k++;
    memcpy(out, p, k);
    out[k] = 0;
    return 1;
}

/* Micrometres per ImageJ unit, or 0 for a unit that is not a length ("pixel", "inch" too). */
static double unit_um(const char *u) {
    if (!strcmp(u, "micron") || !strcmp(u, "um") || !strcmp(u, "\xc2\xb5m") || !strcmp(u, "\xb5m") ||
        !strcmp(u, "microns") || !strcmp(u, "\\u00B5m"))
        return 1.0;
    if (!strcmp(u, "nm")) return 1e-3;
    if (!strcmp(u, "mm")) return 1e3;
    if (!strcmp(u, "cm")) return 1e4;
    if (!strcmp(u, "m") || !strcmp(u, "meter")) return 1e6;
    if (!strcmp(u, "inch")) return 25400.0;
    return 0;
}

/* Spacing in µm from page 0: ImageJ's description (uf_spacing, else spacing= for axis 0
 * and the resolutions for axes 1, 2, all in its unit=), else the resolution tags with
 * ResolutionUnit centimetre or inch (axes 1, 2 only).  known[k] = 1 where found. */
static void read_spacing(TIFF *t, double spacing[3], int known[3]) {
    const char *d = NULL;
    float xr = 0, yr = 0;
    uint16_t ru = RESUNIT_NONE;
    int have_x = TIFFGetField(t, TIFFTAG_XRESOLUTION, &xr) && xr > 0 && isfinite(xr);
    int have_y = TIFFGetField(t, TIFFTAG_YRESOLUTION, &yr) && yr > 0 && isfinite(yr);
    TIFFGetFieldDefaulted(t, TIFFTAG_RESOLUTIONUNIT, &ru);
    if (!TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) || !d || strncmp(d, "ImageJ=", 7)) {
        double per = ru == RESUNIT_CENTIMETER ? 1e4 : ru == RESUNIT_INCH ? 25400.0 : 0;
        if (per > 0 && have_x) spacing[2] = per / xr, known[2] = 1;
        if (per > 0 && have_y) spacing[1] = per / yr, known[1] = 1;
        return;
    }
    char val[128];
    if (ij_value(d, "uf_spacing", val, sizeof val)) {
        char *p = val;
        double s[3];
        int k = 0;
        for (; k < 3 && p; k++) {
            s[k] = parse_number(p, &p);
            if (p && *p == ' ') p++;
        }
        if (k == 3 && p && s[0] > 0 && s[1] > 0 && s[2] > 0) {
            memcpy(spacing, s, sizeof s);
            known[0] = known[1] = known[2] = 1;
            return;
        }
    }
    double um = ij_value(d, "unit", val, sizeof val) ? unit_um(val) : 0;
    if (!(um > 0)) return; /* no unit or "pixel": uncalibrated */
    char *e = NULL;
    double z = ij_value(d, "spacing", val, sizeof val) ? parse_number(val, &e) : 0;
    if (e && z > 0 && isfinite(z)) spacing[0] = z * um, known[0] = 1;
    if (have_x) spacing[2] = um / xr, known[2] = 1;
    if (have_y) spacing[1] = um / yr, known[1] = 1;
}

/* The dtype of the current page, or -1. */
static int page_dtype(TIFF *t, uint32_t *w, uint32_t *h, const char *path, tdir_t page, uf_error *err) {
    uint16_t bps = 0, spp = 1, fmt = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    if (!TIFFGetField(t, TIFFTAG_IMAGEWIDTH, w) || !TIFFGetField(t, TIFFTAG_IMAGELENGTH, h) ||
        !TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bps))
        return UF_ERR(err, UF_EINVAL, NULL, "page %u of '%s' lacks its size tags", (unsigned)page, path);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &fmt);
    TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &planar);
    if (spp != 1)
        return UF_ERR(err, UF_EINVAL, NULL, "page %u of '%s' has %u samples per pixel; a volume "
                      "needs 1", (unsigned)page, path, (unsigned)spp);
    if (TIFFIsTiled(t))
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' is tiled; only striped TIFFs are read", path);
    if (fmt == SAMPLEFORMAT_UINT && bps == 8) return GEO_U8;
    if (fmt == SAMPLEFORMAT_UINT && bps == 16) return GEO_U16;
    if (fmt == SAMPLEFORMAT_IEEEFP && bps == 32) return GEO_F32;
    if (fmt == SAMPLEFORMAT_IEEEFP && bps == 64) return GEO_F64;
    return UF_ERR(err, UF_EINVAL, NULL, "page %u of '%s' has %u-bit samples of format %u; "
                  "uint8, uint16, float32 and float64 are read", (unsigned)page, path,
                  (unsigned)bps, (unsigned)fmt);
}

/* ImageJ's images=N on page 0, or 0. */
static size_t imagej_images(TIFF *t) {
    const char *d = NULL, *k;
    if (!TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) || !d || strncmp(d, "ImageJ=", 7) ||
        !(k = strstr(d, "\nimages=")))
        return 0;
    char *end = NULL;
    unsigned long long v = strtoull(k + 8, &end, 10);
    return end != k + 8 && v < SIZE_MAX ? (size_t)v : 0;
}

/* ImageJ writes stacks past 4 GiB with a single directory and images=N: the N pages follow
 * the first one uncompressed and contiguously.  Reads them straight from the file. */
static int read_imagej_block(TIFF *t, const char *path, size_t nimg, geo_volume *out, uf_error *err) {
    uint16_t comp = COMPRESSION_NONE;
    uint64_t *offs = NULL;
    TIFFGetFieldDefaulted(t, TIFFTAG_COMPRESSION, &comp);
    if (comp != COMPRESSION_NONE || !TIFFGetField(t, TIFFTAG_STRIPOFFSETS, &offs) || !offs)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' holds %zu ImageJ images in one compressed or "
                      "strip-less page", path, nimg);
    const size_t bytes = geo_volume_count(out) * geo_dtype_size(out->dtype);
    struct stat st;
    int fd = TIFFFileno(t);
    if (fstat(fd, &st) != 0 || offs[0] > (uint64_t)st.st_size ||
        (uint64_t)st.st_size - offs[0] < (uint64_t)bytes)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' is shorter than its %zu ImageJ images", path, nimg);
    unsigned char *dst = out->data;
    for (size_t done = 0; done < bytes;) {
        ssize_t got = pread(fd, dst + done, bytes - done, (off_t)(offs[0] + done));
        if (got <= 0)
            return UF_ERR(err, UF_EIO, NULL, "cannot read '%s': %s", path,
                          got < 0 ? strerror(errno) : "unexpected end of file");
        done += (size_t)got;
    }
    if (TIFFIsByteSwapped(t)) {
        const size_t n = geo_volume_count(out);
        if (out->dtype == GEO_U16) TIFFSwabArrayOfShort(out->data, (tmsize_t)n);
        if (out->dtype == GEO_F32) TIFFSwabArrayOfFloat(out->data, (tmsize_t)n);
        if (out->dtype == GEO_F64) TIFFSwabArrayOfDouble(out->data, (tmsize_t)n);
    }
    return 0;
}

static void imagej_sizes(TIFF *t, size_t *channels, size_t *slices, size_t *frames);

/* Components per voxel of page 0's file: C of our uf_layout=components (checked against the
 * page count), else 1; UF_EINVAL for a file that says components but is not laid out so. */
static int file_components(TIFF *t, size_t pages, const char *path, size_t *C, uf_error *err) {
    const char *d = NULL;
    char val[40];
    *C = 1;
    if (!TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) || !d || strncmp(d, "ImageJ=", 7) ||
        !ij_value(d, "uf_layout", val, sizeof val) || strcmp(val, "components"))
        return 0;
    size_t c, z, f;
    imagej_sizes(t, &c, &z, &f);
    if (c < 2 || f != 1 || z > SIZE_MAX / c || c * z != pages)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' says it holds %zu components per voxel in %zu slices "
                      "(uf_layout=components), but it has %zu pages", path, c, z, pages);
    *C = c;
    return 0;
}

static int read_pages(TIFF *t, const char *path, geo_volume *out, geo_tiff_msg *m, uf_error *err) {
    uint32_t w = 0, h = 0;
    tdir_t n = TIFFNumberOfDirectories(t);
    int dt = page_dtype(t, &w, &h, path, 0, err);
    if (dt < 0) return dt;
    const size_t nimg = imagej_images(t);
    size_t C = 1;
    int rc = file_components(t, n == 1 && nimg > 1 ? nimg : n, path, &C, err);
    if (rc) return rc;
    if (C > 1 && n == 1)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' holds its %zu components in one directory; "
                      "only one page per component and slice is read", path, C);
    rc = geo_volume_alloc_c(out, (n == 1 && nimg > 1 ? nimg : n) / C, h, w, C, (geo_dtype)dt, err);
    if (rc) return rc;
    int known[3] = {0, 0, 0};
    read_spacing(t, out->spacing, known);
    if (known[0] && known[1] && known[2]) out->calibrated = 1;
    else out->spacing[0] = out->spacing[1] = out->spacing[2] = 1.0;
    if (n == 1 && nimg > 1) return read_imagej_block(t, path, nimg, out, err);
    const size_t es = geo_dtype_size(out->dtype), row = (size_t)w * es, page = (size_t)h * row;
    unsigned char *buf = C > 1 ? malloc(page) : NULL;
    if (C > 1 && !buf) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory reading '%s'", path);
    for (tdir_t p = 0; !rc && p < n; p++) {
        uint32_t pw = 0, ph = 0, rps = 0;
        if (p && !TIFFReadDirectory(t)) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "cannot read page %u of '%s': %s", (unsigned)p, path, m->text);
            break;
        }
        int pdt = page_dtype(t, &pw, &ph, path, p, err);
        if (pdt < 0) {
            rc = pdt;
            break;
        }
        if (pw != w || ph != h || pdt != dt) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "page %u of '%s' is %ux%u %s, page 0 is %ux%u %s",
                        (unsigned)p, path, ph, pw, geo_dtype_name((geo_dtype)pdt), h, w,
                        geo_dtype_name((geo_dtype)dt));
            break;
        }
        TIFFGetFieldDefaulted(t, TIFFTAG_ROWSPERSTRIP, &rps);
        if (rps == 0 || rps > h) rps = h;
        unsigned char *dst = C > 1 ? buf : (unsigned char *)out->data + (size_t)p * page;
        for (uint32_t r = 0, s = 0; !rc && r < h; r += rps, s++) {
            size_t rows = h - r < rps ? h - r : rps;
            tmsize_t got = TIFFReadEncodedStrip(t, s, dst + (size_t)r * row, (tmsize_t)(rows * row));
            if (got != (tmsize_t)(rows * row))
                rc = UF_ERR(err, UF_EINVAL, NULL, "page %u of '%s' is truncated or corrupt%s%s",
                            (unsigned)p, path, m->text[0] ? ": " : "", m->text);
        }
        if (!rc && C > 1)
            scatter((unsigned char *)out->data + ((size_t)p / C) * page * C, buf, (size_t)h * w, C, (size_t)p % C, es);
    }
    free(buf);
    return rc;
}

/* ImageJ's hyperstack sizes from page 0's description (1 where absent). */
static void imagej_sizes(TIFF *t, size_t *channels, size_t *slices, size_t *frames) {
    const char *d = NULL;
    *channels = *slices = *frames = 1;
    if (!TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) || !d || strncmp(d, "ImageJ=", 7)) return;
    char val[40];
    size_t *dst[3] = {channels, slices, frames};
    const char *keys[3] = {"channels", "slices", "frames"};
    for (int k = 0; k < 3; k++)
        if (ij_value(d, keys[k], val, sizeof val)) {
            unsigned long long x = strtoull(val, NULL, 10);
            if (x >= 1 && x < SIZE_MAX) *dst[k] = (size_t)x;
        }
}

int geo_tiff_read_info(const char *path, geo_tiff_info *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    out->spacing[0] = out->spacing[1] = out->spacing[2] = 1.0;
    if (access(path, R_OK) != 0)
        return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", path, strerror(errno));
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, "r", &m);
    if (!t)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' is not a TIFF file libtiff can read: %s", path,
                      m.text[0] ? m.text : "unknown error");
    const size_t nimg = imagej_images(t), ndir = TIFFNumberOfDirectories(t);
    out->pages = ndir == 1 && nimg > 1 ? nimg : ndir;
    imagej_sizes(t, &out->channels, &out->slices, &out->frames);
    read_spacing(t, out->spacing, out->known);
    uint32_t w = 0, h = 0;
    TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
    out->rows = h, out->columns = w;
    int rc = file_components(t, out->pages, path, &out->components, err);
    uf_error ignore = {0};
    const int dt = page_dtype(t, &w, &h, path, 0, &ignore);
    out->dtype = dt < 0 ? -1 : dt;
    TIFFClose(t);
    return rc;
}

/* A file written with channels_last (uf_layout=channels_last): the pages (C, rows, columns)
 * back to (rows, columns, C).  Other ImageJ files with channels= stay pages: tifffile's
 * imwrite(imagej=True) of any 3-D array says channels=N, most often of a z-stack. */
static int to_channels_last(TIFF *t, geo_volume *v, uf_error *err) {
    size_t c, z, f;
    imagej_sizes(t, &c, &z, &f);
    const char *d = NULL;
    char val[40];
    int ours = TIFFGetField(t, TIFFTAG_IMAGEDESCRIPTION, &d) && d && !strncmp(d, "ImageJ=", 7) &&
               ij_value(d, "uf_layout", val, sizeof val) && !strcmp(val, "channels_last");
    if (!ours || z != 1 || f != 1 || c != v->dims[0]) return 0;
    geo_volume img;
    geo_volume_init(&img);
    int rc = geo_volume_transpose(v, (const int[3]){1, 2, 0}, &img, err);
    if (rc) return rc;
    geo_volume_free(v);
    *v = img;
    v->channels_last = 1;
    return 0;
}

int geo_volume_read_tiff(const char *path, geo_volume *out, uf_error *err) {
    geo_volume_free(out);
    if (access(path, R_OK) != 0)
        return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", path, strerror(errno));
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, "r", &m);
    if (!t)
        return UF_ERR(err, UF_EINVAL, NULL, "'%s' is not a TIFF file libtiff can read: %s", path,
                      m.text[0] ? m.text : "unknown error");
    int rc = read_pages(t, path, out, &m, err);
    if (!rc && TIFFSetDirectory(t, 0)) rc = to_channels_last(t, out, err);
    TIFFClose(t);
    if (rc) geo_volume_free(out);
    return rc;
}
