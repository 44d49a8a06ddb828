/* stages/glue/artifact_image.c: the `image` artifact — an 8-bit picture (gray, RGB or RGBA)
 * stored as a TIFF and published as .tif (a copy) or .png (libpng).
 *
 * An image is a uint8 geo_volume of dims (rows, columns, channels), channels 1, 3 or 4, the
 * layout of a numpy image (H, W, C) that skimage.io.imsave writes; row 0 is the top row.
 * The canonical TIFF is one strip, uncompressed, samples interleaved (PLANARCONFIG_CONTIG),
 * PHOTOMETRIC_RGB for 3 or 4 channels (the 4th an unassociated alpha), MINISBLACK for 1; no
 * date or software tags, so the bytes depend only on the pixels.  The PNG is written by
 * libpng with fixed zlib settings and no tIME or text chunks, so it is deterministic too.
 */
#include <errno.h>
#include <png.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <tiffio.h>
#include <unistd.h>

#include "stages/glue/artifact.h"
#include "stages/core/io/tiff_io.h"

int geo_image_write_tiff(const char *path, const geo_volume *img, uf_error *err) {
    size_t H = img->dims[0], W = img->dims[1], C = img->dims[2];
    if (img->dtype != GEO_U8 || !(C == 1 || C == 3 || C == 4) || H == 0 || W == 0 || H > 0xffffff || W > 0xffffff)
        return UF_ERR(err, UF_EINVAL, NULL, "an image must be uint8 rows x columns x 1, 3 or 4 channels, got %zux%zux%zu %s",
                      H, W, C, geo_dtype_name(img->dtype));
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, "wl", &m);
    if (!t) return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path, m.text[0] ? m.text : strerror(errno));
    int ok = TIFFSetField(t, TIFFTAG_IMAGEWIDTH, (uint32_t)W) && TIFFSetField(t, TIFFTAG_IMAGELENGTH, (uint32_t)H) &&
             TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, (uint16_t)8) &&
             TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, (uint16_t)C) &&
             TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, (uint16_t)SAMPLEFORMAT_UINT) &&
             TIFFSetField(t, TIFFTAG_PHOTOMETRIC, (uint16_t)(C == 1 ? PHOTOMETRIC_MINISBLACK : PHOTOMETRIC_RGB)) &&
             TIFFSetField(t, TIFFTAG_PLANARCONFIG, (uint16_t)PLANARCONFIG_CONTIG) &&
             TIFFSetField(t, TIFFTAG_COMPRESSION, (uint16_t)COMPRESSION_NONE) &&
             TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, (uint32_t)H);
    if (ok && C == 4) {
        uint16_t extra = EXTRASAMPLE_UNASSALPHA;
        ok = TIFFSetField(t, TIFFTAG_EXTRASAMPLES, (uint16_t)1, &extra);
    }
    if (ok) ok = TIFFWriteEncodedStrip(t, 0, img->data, (tmsize_t)(H * W * C)) >= 0;
    if (ok) ok = TIFFWriteDirectory(t);
    TIFFClose(t);
    if (!ok) {
        unlink(path);
        return UF_ERR(err, UF_EIO, NULL, "cannot write the image '%s': %s", path, m.text[0] ? m.text : "libtiff failed");
    }
    return 0;
}

int geo_image_read_tiff(const char *path, geo_volume *out, uf_error *err) {
    geo_volume_free(out);
    geo_tiff_msg m = {{0}};
    TIFF *t = geo_tiff_open(path, "r", &m);
    if (!t) return UF_ERR(err, UF_EIO, NULL, "cannot open the image '%s': %s", path, m.text[0] ? m.text : strerror(errno));
    uint32_t W = 0, H = 0;
    uint16_t spp = 1, bps = 8, planar = PLANARCONFIG_CONTIG;
    TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &W);
    TIFFGetField(t, TIFFTAG_IMAGELENGTH, &H);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bps);
    TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &planar);
    int rc = 0;
    if (bps != 8 || !(spp == 1 || spp == 3 || spp == 4) || planar != PLANARCONFIG_CONTIG || TIFFIsTiled(t))
        rc = UF_ERR(err, UF_EINVAL, NULL, "'%s' is not an 8-bit gray, RGB or RGBA striped image (%u bits, %u samples)",
                    path, (unsigned)bps, (unsigned)spp);
    if (!rc) rc = geo_volume_alloc(out, H, W, spp, GEO_U8, err);
    for (uint32_t r = 0; !rc && r < H; r++)
        if (TIFFReadScanline(t, (uint8_t *)out->data + (size_t)r * W * spp, r, 0) < 0)
            rc = UF_ERR(err, UF_EIO, NULL, "cannot read row %u of '%s': %s", (unsigned)r, path, m.text);
    TIFFClose(t);
    if (rc) geo_volume_free(out);
    return rc;
}

typedef struct png_msg { char text[200]; } png_msg;

static void png_on_error(png_structp p, png_const_charp msg) {
    png_msg *m = png_get_error_ptr(p);
    snprintf(m->text, sizeof m->text, "%s", msg);
    png_longjmp(p, 1);
}

static void png_on_warning(png_structp p, png_const_charp msg) { (void)p, (void)msg; }

/* Writes img as a PNG (no tIME, no text chunks). */
static int write_png(const char *path, const geo_volume *img, uf_error *err) {
    size_t H = img->dims[0], W = img->dims[1], C = img->dims[2];
    FILE *f = fopen(path, "wb");
    if (!f) return UF_ERR(err, UF_EIO, NULL, "cannot create '%s': %s", path, strerror(errno));
    png_msg m = {{0}};
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, &m, png_on_error, png_on_warning);
    png_infop info = p ? png_create_info_struct(p) : NULL;
    png_bytep *rows = malloc(sizeof *rows * H);
    if (!p || !info || !rows) {
        png_destroy_write_struct(&p, &info);
        free(rows);
        fclose(f);
        unlink(path);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the png '%s'", path);
    }
    if (setjmp(png_jmpbuf(p))) {
        png_destroy_write_struct(&p, &info);
        free(rows);
        fclose(f);
        unlink(path);
        return UF_ERR(err, UF_EIO, NULL, "cannot write the png '%s': %s", path, m.text);
    }
    png_init_io(p, f);
    png_set_compression_level(p, 6);
    png_set_IHDR(p, info, (png_uint_32)W, (png_uint_32)H, 8,
                 C == 1 ? PNG_COLOR_TYPE_GRAY : C == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    for (size_t r = 0; r < H; r++) rows[r] = (png_bytep)img->data + r * W * C;
    png_set_rows(p, info, rows);
    png_write_png(p, info, PNG_TRANSFORM_IDENTITY, NULL);
    png_destroy_write_struct(&p, &info);
    free(rows);
    if (fclose(f) != 0) {
        unlink(path);
        return UF_ERR(err, UF_EIO, NULL, "cannot write '%s': %s", path, strerror(errno));
    }
    return 0;
}

int uf_convert_image(const char *src, const char *dst, const char *ext, uf_error *err) {
    if (!strcmp(ext, "tif") || !strcmp(ext, "tiff")) return uf_convert_volume(src, dst, "tif", err); /* a copy */
    if (strcmp(ext, "png") != 0) return UF_ERR(err, UF_EINVAL, NULL, "an image cannot be published as '.%s' (use .tif or .png)", ext);
    geo_volume img;
    geo_volume_init(&img);
    int rc = geo_image_read_tiff(src, &img, err);
    if (!rc) rc = write_png(dst, &img, err);
    geo_volume_free(&img);
    return rc;
}

int uf_write_image_output(uf_stage_ctx *sc, const char *port, const geo_volume *img, uf_error *err) {
    return geo_image_write_tiff(uf_output_path(sc, port), img, err);
}
