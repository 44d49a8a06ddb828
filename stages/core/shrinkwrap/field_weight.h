/* stages/core/shrinkwrap/field_weight.h: the shrinkwrap's optional curvature weighting of its attraction
 * field (meshtools.shrinkwrap_genus0_basic / attract_surface_mesh with curvature_weighting).
 *
 *   n  = ∇sdf / (|∇sdf| + 1e-20)          (numpy.gradient, unit spacing)
 *   H  = −½ ∇·n                            (segmentation.mean_curvature_field)
 *   w  = interp(|H|, [P0.01, P99.99], [0, 1]) (the reference's _normalize99: numpy's linear
 *        percentiles of |H| over the whole volume, values outside clipped to 0 and 1)
 *   field ← field · w                      (per voxel, all three components)
 * sdf: N = dims[0]·dims[1]·dims[2] doubles, C order; field: 3·N interleaved (attract_field.h).
 * Pure function; allocates and frees its own scratch (about 3·N doubles).
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_FIELD_WEIGHT_H
#define UF_STAGES_CORE_SHRINKWRAP_FIELD_WEIGHT_H

#include <stddef.h>

#include "base/error.h"

/* Weights field by the normalised |H| of sdf as above.  Returns 0; UF_EINVAL for an axis
 * shorter than 2; UF_ENOMEM. */
int geo_curvature_weight_field(const double *sdf, const size_t dims[3], double *field, uf_error *err);

#endif
