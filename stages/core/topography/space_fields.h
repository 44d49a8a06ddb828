/* stages/core/topography/space_fields.h: the two fields of build_topography_space_from_Suv, computed
 * only on the box of the padded volume that the propagations can reach.
 *
 * Every step of a field is local except the distance transform: the gradient reads ±1 voxel,
 * the Gaussian (radius r = int(4σ + 0.5)) ±r along each axis, the resize 2 input samples.  So
 * the field computed on a box E equals the whole-volume field, bit for bit, on E shrunk by r + 1
 * on each side of E that is not a face of the volume (the valid box), and the distance
 * transform of a box that holds the binary's foreground grown by 1 equals the whole one on
 * that box (the nearest background voxel of an inside voxel can always be found on the box's
 * shell).  E = the reach box grown by r + 1 (and, for the distance, joined with the
 * foreground box), clipped to the volume.  The look-ups of the flows (interp.h) report points
 * whose cell leaves the valid box, so that the caller can fall back to a whole-volume field.
 *
 * Volumes are C order; the fields are planar (field.h) with their box set.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_SPACE_FIELDS_H
#define UF_STAGES_CORE_TOPOGRAPHY_SPACE_FIELDS_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/topography/field.h"

/* Voxels lo + (0 .. n−1) of a volume. */
typedef struct geo_topo_box {
    size_t lo[3], n[3];
} geo_topo_box;

/* The whole volume P. */
geo_topo_box geo_topo_box_whole(const size_t P[3]);

/* The voxels within `margin` of the bounding box of the n points X (n×3), clipped to P. */
geo_topo_box geo_topo_box_of_points(const double *X, size_t n, double margin, const size_t P[3]);

/* The outward field (σ, field.h) of the signed distance of binary B (dims P), valid on (at least)
 * `reach`.  cancelled may be NULL.  Errors as geo_topo_unit_field. */
int geo_topo_sdf_field(const uint8_t *B, const size_t P[3], geo_topo_box reach, double sigma, int (*cancelled)(void *),
                       void *user, geo_topo_vfield *out, uf_error *err);

/* The inward field (σ) of the Poisson distance u (dims Q) resized to P (resample.h), valid on
 * (at least) `reach`.  Errors as geo_topo_unit_field. */
int geo_topo_resized_field(const double *u, const size_t Q[3], const size_t P[3], geo_topo_box reach, double sigma,
                           int (*cancelled)(void *), void *user, geo_topo_vfield *out, uf_error *err);

#endif
