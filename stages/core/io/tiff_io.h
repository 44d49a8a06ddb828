/* stages/core/io/tiff_io.h: volumes and images as TIFF through libtiff.
 *
 * A volume is written one page per first index (page i0 holds n1 rows × n2 columns), the
 * layout Fiji and skimage.io read as (n0, n1, n2).  uint8, uint16, float32, float64.
 * BigTIFF is used past 4 GiB.  A calibrated volume's spacing is written in ImageJ's metadata
 * form (spacing = s0, XResolution = 1/s2, YResolution = 1/s1, unit micron; exact values in a
 * uf_spacing key); an uncalibrated one carries no unit, spacing or resolution at all (ImageJ
 * then shows pixels).  A channels_last volume (rows, columns, C) is written as C pages, an
 * ImageJ hyperstack with channels=C, and read back as (rows, columns, C).  A volume of C > 1
 * components per voxel (n0, n1, n2, C) is written as n0·C pages, an ImageJ hyperstack of n0
 * slices of C channels (channel fastest; Fiji opens no multi-sample float pixels, channels it
 * does), and read back as (n0, n1, n2, C) — the files this module wrote only (their
 * uf_layout key says so), other hyperstacks stay n0·C pages.
 * Writing is deterministic (no date or software tags, little-endian on every machine).
 */
#ifndef UF_STAGES_CORE_IO_TIFF_IO_H
#define UF_STAGES_CORE_IO_TIFF_IO_H

#include "stages/core/volume/volume.h"

struct tiff; /* libtiff's TIFF */

/* The first libtiff error of a call, collected instead of printed (warnings are dropped). */
typedef struct geo_tiff_msg {
    char text[256];
} geo_tiff_msg;

/* TIFFOpen with its error and warning handlers routed into m (set m->text[0] = 0 first);
 * NULL on failure, with the reason in m->text.  Shared by the TIFF readers and writers. */
struct tiff *geo_tiff_open(const char *path, const char *mode, geo_tiff_msg *m);

/* Reads every page of a striped, one-sample TIFF (any compression libtiff decodes) into
 * out (freed first; caller frees with geo_volume_free): dims (pages, rows, columns), dtype
 * from the samples; calibrated with the spacing in µm when all three axes are known (ImageJ
 * metadata: unit= micron/um/nm/mm/cm, spacing=, the resolutions), else uncalibrated (1,1,1);
 * an ImageJ hyperstack of C channels, one slice and one frame comes back channels_last, one of
 * our components layout as C components per voxel.  Pages of
 * different sizes or types, tiled files and multi-sample pixels are UF_EINVAL.  ImageJ's
 * form for stacks past 4 GiB (one directory, images=N, pages contiguous) is read too. */
int geo_volume_read_tiff(const char *path, geo_volume *out, uf_error *err);
/* Writes v (any dtype; Fiji opens float64 by converting it to 32-bit) as described above;
 * a partial file is removed on failure. */
int geo_volume_write_tiff(const char *path, const geo_volume *v, uf_error *err);

/* What a file says of itself, without reading the pixels: pages (ImageJ images= for its
 * single-directory form), ImageJ's channels/slices/frames (1 when absent), and the voxel
 * size in µm per axis (pages, rows, columns) where known[k] (see geo_volume_read_tiff; a
 * plain TIFF's resolution tags with ResolutionUnit cm or inch give axes 1 and 2); page 0's
 * rows and columns, its dtype (a geo_dtype, -1 for one geo_volume_read_tiff does not read)
 * and the components per voxel (1, or C of our components layout: geo_volume_read_tiff then
 * gives pages / C × rows × columns × C).  A file whose components layout does not match
 * its page count is UF_EINVAL. */
typedef struct geo_tiff_info {
    size_t pages, channels, slices, frames;
    double spacing[3];
    int known[3];
    size_t rows, columns, components;
    int dtype;
} geo_tiff_info;
int geo_tiff_read_info(const char *path, geo_tiff_info *out, uf_error *err);

typedef struct geo_tiff_opts {
    int force_bigtiff; /* write BigTIFF whatever the size (tests the > 4 GiB path) */
} geo_tiff_opts;
/* geo_volume_write_tiff with options; o may be NULL. */
int geo_volume_write_tiff_opts(const char *path, const geo_volume *v, const geo_tiff_opts *o,
                               uf_error *err);

#endif
