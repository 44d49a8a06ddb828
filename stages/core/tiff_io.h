/* stages/core/tiff_io.h: volumes and images as TIFF through libtiff.
 *
 * A volume is written one page per first index (page i0 holds n1 rows × n2 columns), the
 * layout Fiji and skimage.io read as (n0, n1, n2).  uint8, uint16, float32 (and float64
 * read).  BigTIFF is used past 4 GiB.  Spacing is written in ImageJ's metadata form.
 * Writing is deterministic (no date or software tags).
 */
#ifndef UF_CORE_TIFF_IO_H
#define UF_CORE_TIFF_IO_H

#include "stages/core/volume.h"

int geo_volume_read_tiff(const char *path, geo_volume *out, uf_error *err);
int geo_volume_write_tiff(const char *path, const geo_volume *v, uf_error *err);

#endif
