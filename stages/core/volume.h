/* stages/core/volume.h: a dense 3D array.
 *
 *   dims[3]  sizes (n0, n1, n2); element [i0,i1,i2] is at ((i0*n1)+i1)*n2+i2: C order, the
 *            last index fastest, as numpy.  Volumes made from meshes are in mesh axis order:
 *            voxel [i0,i1,i2] is the point (x0,x1,x2) = (i0,i1,i2).
 *   dtype    element type; data holds n0*n1*n2 elements of it
 *   spacing  physical size of a voxel per axis (1,1,1 when unknown); written to TIFF metadata
 *
 * A geo_volume owns data.  geo_volume_alloc checks n0*n1*n2*size for overflow and for a size
 * that cannot be allocated before it allocates, and reports either as a clear UF_ENOMEM.
 */
#ifndef UF_CORE_VOLUME_H
#define UF_CORE_VOLUME_H

#include <stddef.h>
#include <stdint.h>

#include "engine/error.h"

typedef enum geo_dtype { GEO_U8 = 0, GEO_U16, GEO_F32, GEO_F64 } geo_dtype;

typedef struct geo_volume {
    size_t dims[3];
    geo_dtype dtype;
    void *data;
    double spacing[3];
} geo_volume;

size_t geo_dtype_size(geo_dtype t);
void geo_volume_init(geo_volume *v);
void geo_volume_free(geo_volume *v);
/* Allocates a zeroed volume (after freeing what v held); any zero dim is an error. */
int geo_volume_alloc(geo_volume *v, size_t n0, size_t n1, size_t n2, geo_dtype t, uf_error *err);
size_t geo_volume_count(const geo_volume *v);

#endif
