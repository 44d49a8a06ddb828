/* stages/core/isosurface/voxelize.h: a closed triangle mesh rasterised into a solid binary volume, as
 * u-Unwrap3D's voxelize_image_mesh_pts does it.
 *
 * The volume is in mesh axis order: voxel [i0,i1,i2] is the point (x0,x1,x2) = (i0,i1,i2).
 * Only face centroids are rasterised, after k rounds of midpoint (1→4) subdivision, where
 *     ℓ_max = longest edge,  factor = ℓ_max / dilate_ksize / 2,
 *     k = min(rint(log2 factor), upsample_iters_max)  if factor ≥ pitch/2, else 0;
 * then the centroid voxels are dilated by ball(dilate_ksize), holes filled (6-connectivity),
 * eroded by ball(erode_ksize) with the outside reading 1, all inside a zero border of tol_pad
 * voxels that is cropped at the end.  Shape: (int(max P_d) + pad) per axis, P = centroids +
 * 0.5, unless vol_shape is given.
 *
 * Unlike the reference, a mesh that would be clipped by the grid (coordinates below −0.5,
 * or beyond a given vol_shape) and a shell that does not close (the solid holds less than
 * half the mesh's enclosed volume) are errors that say what to change (docs/COMPATIBILITY.md),
 * as is a coordinate that is not finite or past ±1e9 (no grid of one voxel per unit fits it).
 */
#ifndef UF_STAGES_CORE_ISOSURFACE_VOXELIZE_H
#define UF_STAGES_CORE_ISOSURFACE_VOXELIZE_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef struct geo_voxelize_opts {
    int pad;                 /* voxels added beyond the largest centroid (vol_shape NULL); default 50 */
    int dilate_ksize;        /* ball radius of the dilation, ≥ 1; default 3 */
    int erode_ksize;         /* ball radius of the erosion; < 0 = none (the reference's None); default 1 */
    const size_t *vol_shape; /* 3 sizes in mesh axis order, or NULL for the automatic shape */
    int upsample_iters_max;  /* cap on subdivision rounds; default 10 */
    double pitch;            /* only in the test factor ≥ pitch/2; default 2 */
    int tol_pad;             /* temporary zero border; default 5 */
} geo_voxelize_opts;

typedef struct geo_voxelize_info {
    int upsample_iters;      /* subdivision rounds applied */
    double max_edge_length;  /* ℓ_max */
    size_t n_centroids;      /* centroids rasterised */
    size_t n_foreground;     /* voxels set in the result */
    double mesh_volume;      /* |signed volume| of the mesh, 0 when it is not watertight */
} geo_voxelize_info;

/* The reference's defaults. */
geo_voxelize_opts geo_voxelize_opts_default(void);

/* Voxelises (V nv×3, F nf×3) into *out (malloc'ed n0·n1·n2 bytes of 0/1, C order; caller
 * frees with free()), dims receiving the shape.  info may be NULL.  Returns 0; UF_EINVAL
 * for an empty mesh, bad options, a mesh outside the grid or a shell that does not close;
 * UF_ENOMEM for a volume that does not fit in memory. */
int geo_voxelize_mesh(const double *V, int nv, const int32_t *F, int nf, const geo_voxelize_opts *o,
                      uint8_t **out, size_t dims[3], geo_voxelize_info *info, uf_error *err);

#endif
