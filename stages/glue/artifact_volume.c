/* stages/glue/artifact_volume.c: publishing a volume (or image) artifact.
 *
 * The canonical bytes are already the TIFF users open (pages along the first index, ImageJ
 * calibration when known, channels as an ImageJ hyperstack), so publishing under another
 * TIFF extension is a byte copy (a volume of C components per voxel too: its TIFF is an ImageJ
 * hyperstack of C channels, which Fiji opens as such) — except float64, which ImageJ cannot open: published as
 * float32 (7 significant digits: coordinates, curvatures, distances and colours lose
 * nothing a viewer or a measurement needs; the stages keep reading the exact float64).  A stage that wants
 * the seed's published layout (mesh_S_binary.tif: transposed, uint8 0/255) produces that
 * volume as its own output with geo_volume_transpose and geo_volume_to_u8_255.
 */
#include "stages/glue/artifact.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <tiffio.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "stages/core/io/tiff_io.h"

static int copy_file(const char *src, const char *dst, uf_error *err) {
    FILE *in = fopen(src, "rb");
    if (!in) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", src, strerror(errno));
    FILE *out = fopen(dst, "wb");
    if (!out) {
        int e = errno;
        fclose(in);
        return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", dst, strerror(e));
    }
    char buf[1 << 16];
    size_t n;
    int bad = 0, e = 0;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n) { bad = 1; e = errno; break; }
    if (!bad && ferror(in)) { bad = 1; e = errno; }
    fclose(in);
    if (fclose(out) != 0 && !bad) { bad = 1; e = errno; }
    if (bad) {
        unlink(dst);
        return UF_ERR(err, e == ENOSPC ? UF_ENOSPC : UF_EIO, NULL, "cannot write '%s': %s", dst,
                      strerror(e));
    }
    return 0;
}

/* float64 → float32, rounded to nearest; an error for a finite value beyond float32's range. */
static int publish_f32(const char *src, const char *dst, uf_error *err) {
    geo_volume v, f;
    geo_volume_init(&v), geo_volume_init(&f);
    int rc = geo_volume_read_tiff(src, &v, err);
    if (!rc) rc = geo_volume_alloc_c(&f, v.dims[0], v.dims[1], v.dims[2], geo_volume_components(&v), GEO_F32, err);
    const size_t n = geo_volume_count(&v);
    for (size_t i = 0; !rc && i < n; i++) {
        const double x = ((const double *)v.data)[i];
        if (isfinite(x) && fabs(x) > FLT_MAX)
            rc = UF_ERR(err, UF_EINVAL, NULL, "'%s' holds %g, beyond float32: cannot publish it as a .tif ImageJ opens", src, x);
        ((float *)f.data)[i] = (float)x;
    }
    if (!rc) {
        memcpy(f.spacing, v.spacing, sizeof f.spacing);
        f.calibrated = v.calibrated, f.channels_last = v.channels_last;
        rc = geo_volume_write_tiff(dst, &f, err);
    }
    geo_volume_free(&v), geo_volume_free(&f);
    return rc;
}

/* The dtype of a canonical volume TIFF's first page, without reading its pixels; -1 unknown. */
static int first_dtype(const char *path) {
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, "r", &m);
    if (!t) return -1;
    uint16_t bps = 0, fmt = SAMPLEFORMAT_UINT;
    TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bps);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &fmt);
    TIFFClose(t);
    return fmt == SAMPLEFORMAT_IEEEFP && bps == 64 ? GEO_F64 : 0;
}

int uf_describe_volume(const char *path, char *out, size_t n, uf_error *err) {
    geo_tiff_info in;
    int rc = geo_tiff_read_info(path, &in, err);
    if (rc) return rc;
    const size_t C = in.components ? in.components : 1;
    const char *dt = in.dtype < 0 ? "unknown" : geo_dtype_name((geo_dtype)in.dtype);
    const int cal = in.known[0] && in.known[1] && in.known[2];
    size_t k = 0;
    k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%s ", dt);
    if (C > 1) k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%zux%zux%zux%zu", in.pages / C, in.rows, in.columns, C);
    else if (in.channels > 1 && in.slices == 1 && in.frames == 1 && in.channels == in.pages)
        k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%zux%zux%zu channels", in.rows, in.columns, in.channels);
    else k += (size_t)snprintf(out + k, k < n ? n - k : 0, "%zux%zux%zu", in.pages, in.rows, in.columns);
    if (cal) snprintf(out + k, k < n ? n - k : 0, ", calibrated");
    return 0;
}

int uf_convert_volume(const char *src, const char *dst, const char *ext, uf_error *err) {
    /* ImageJ opens no 64-bit float TIFF: a float64 volume (the cache keeps it, exact, for the
     * stages) is published as float32; every other volume as its canonical bytes */
    if (!strcmp(ext, "tif") || !strcmp(ext, "tiff"))
        return first_dtype(src) == GEO_F64 ? publish_f32(src, dst, err) : copy_file(src, dst, err);
    return UF_ERR(err, UF_EINVAL, NULL, "a volume cannot be published as '.%s' (use .tif)", ext);
}
