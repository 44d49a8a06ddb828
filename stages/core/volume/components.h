/* stages/core/volume/components.h: connected components of a binary volume.
 *
 * segmentation.largest_component_vol(vol_binary, connectivity): skimage.measure.label of the
 * foreground with 6-neighbours (connectivity 1) or 26-neighbours (2), then the label with
 * the most voxels (regionprops area); labels are numbered in raster (C) order, so among
 * components of equal size the one whose first voxel comes first wins, as numpy's argmax.
 *
 * mask: dims[0]·dims[1]·dims[2] bytes, C order, non-zero = foreground; rewritten in place
 * to 1 on the largest component and 0 elsewhere.  *n_components and *kept (voxels of the
 * largest) may be NULL.  An empty foreground leaves mask all 0 with *kept = 0 (not an
 * error: the caller says what that means).  UF_ENOMEM when the work arrays do not fit.
 */
#ifndef UF_STAGES_CORE_VOLUME_COMPONENTS_H
#define UF_STAGES_CORE_VOLUME_COMPONENTS_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

int geo_largest_component_u8(uint8_t *mask, const size_t dims[3], int connectivity, size_t *n_components, size_t *kept,
                             uf_error *err);

#endif
