/* stages/core/volume/volume.h: a dense 3D array.
 *
 *   dims[3]  sizes (n0, n1, n2); element [i0,i1,i2] is at ((i0*n1)+i1)*n2+i2: C order, the
 *            last index fastest, as numpy.  Volumes made from meshes are in mesh axis order:
 *            voxel [i0,i1,i2] is the point (x0,x1,x2) = (i0,i1,i2).
 *   dtype    element type; data holds n0*n1*n2 elements of it
 *   spacing  physical size of a voxel per axis in µm, (1,1,1) when unknown
 *   calibrated  1 when spacing is known (the TIFF carries it as ImageJ calibration), 0 when
 *            not (the TIFF then carries none: no calibration rather than a wrong one)
 *   channels_last  1 for a multi-channel 2D image of dims (rows, columns, channels): the TIFF
 *            holds one page per channel (an ImageJ hyperstack with channels=n2), so ImageJ
 *            and napari show n2 channels of n0×n1 rather than n0 slices of n1×n2
 *   components  values per voxel, C ≥ 1 (1 for a plain volume; 0, in a struct zeroed by hand,
 *            means 1): data holds n0*n1*n2*C elements, component c of voxel [i0,i1,i2] at
 *            (((i0*n1)+i1)*n2+i2)*C + c — numpy's (n0, n1, n2, C) array, e.g. the topography
 *            space's (x, y, z) float32 triples.  Not together with channels_last.
 *
 * A geo_volume owns data.  geo_volume_alloc checks n0*n1*n2*size for overflow and for a size
 * larger than the machine's physical memory before it allocates, and reports either as a
 * clear UF_ENOMEM naming the shape; a zero dimension is UF_EINVAL.
 * geo_volume_free accepts NULL and leaves the struct re-initialised (spacing 1,1,1).
 * Functions with an `out` volume free what it held first and leave it empty on failure;
 * out must not be the input.
 */
#ifndef UF_STAGES_CORE_VOLUME_VOLUME_H
#define UF_STAGES_CORE_VOLUME_VOLUME_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef enum geo_dtype { GEO_U8 = 0, GEO_U16, GEO_F32, GEO_F64 } geo_dtype;

typedef struct geo_volume {
    size_t dims[3];
    geo_dtype dtype;
    void *data;
    double spacing[3];
    int calibrated;
    int channels_last;
    size_t components;
} geo_volume;

size_t geo_dtype_size(geo_dtype t);
/* "uint8", "uint16", "float32", "float64" (static storage). */
const char *geo_dtype_name(geo_dtype t);
void geo_volume_init(geo_volume *v);
void geo_volume_free(geo_volume *v);
/* *bytes = n0*n1*n2*size(t), or UF_EINVAL for a zero dim, UF_ENOMEM when it overflows. */
int geo_volume_bytes(size_t n0, size_t n1, size_t n2, geo_dtype t, size_t *bytes, uf_error *err);
/* The same for C components per voxel (C = 0 is UF_EINVAL). */
int geo_volume_bytes_c(size_t n0, size_t n1, size_t n2, size_t C, geo_dtype t, size_t *bytes, uf_error *err);
/* The check the double-valued grid kernels (edt, gradient, interp3) make of a bare dims[3]:
 * *n = dims[0]*dims[1]*dims[2], or UF_EINVAL when an axis is zero, UF_ENOMEM when n doubles
 * would not fit in a size_t. */
int geo_volume_dims_count(const size_t dims[3], size_t *n, uf_error *err);
/* Allocates a zeroed volume (after freeing what v held), spacing (1,1,1), uncalibrated,
 * one component. */
int geo_volume_alloc(geo_volume *v, size_t n0, size_t n1, size_t n2, geo_dtype t, uf_error *err);
/* The same with C ≥ 1 components per voxel. */
int geo_volume_alloc_c(geo_volume *v, size_t n0, size_t n1, size_t n2, size_t C, geo_dtype t, uf_error *err);
/* Number of elements, n0*n1*n2*C (0 for an empty volume). */
size_t geo_volume_count(const geo_volume *v);
/* Components per voxel: v->components, or 1 when it is 0. */
size_t geo_volume_components(const geo_volume *v);
/* Sets spacing (µm, all > 0) and calibrated = 1. */
void geo_volume_set_spacing(geo_volume *v, const double spacing[3]);
/* Deep copy (data, dims, components, dtype, spacing, calibrated, channels_last). */
int geo_volume_copy(geo_volume *dst, const geo_volume *src, uf_error *err);
/* numpy's in.transpose(perm): out.dims[k] = in.dims[perm[k]], out[j0,j1,j2] = in[i] with
 * i[perm[k]] = j[k]; spacing permuted the same way (calibrated kept, channels_last 0).  The seed's published binary is
 * transpose (2,1,0) of the mesh-axis-order volume.  A volume of C > 1 components keeps each
 * voxel's C values together (numpy's transpose(perm + (3,))). */
int geo_volume_transpose(const geo_volume *in, const int perm[3], geo_volume *out, uf_error *err);
/* uint8 volume of 255 where in is non-zero (NaN counts as non-zero) and 0 elsewhere: the
 * seed's uint8(255*B) for a binary B.  Spacing, calibration and components kept. */
int geo_volume_to_u8_255(const geo_volume *in, geo_volume *out, uf_error *err);

#endif
