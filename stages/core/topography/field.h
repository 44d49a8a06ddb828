/* stages/core/topography/field.h: the unit vector fields that drive the propagations of
 * build_topography_space_from_Suv.
 *
 * From a scalar volume f (the signed distance of the padded S_ref binary for the outward
 * field, the up-sampled Poisson distance for the inward one), in the reference's arithmetic:
 *     g   = numpy.gradient(f)                                 (3 components, axis order)
 *     g  ← g / float32(|g| + 1e-20)    the denominator rounded to float32 before dividing
 *     g_k ← scipy gaussian_filter(g_k, σ)   per component, mode 'reflect', truncate 4
 *     g  ← g / (|g| + 1e-20)           in double
 * with |g| = sqrt((g0² + g1²) + g2²) as numpy's norm over the component axis.  The field points
 * towards increasing f (into the object for the sdf; towards the ridge of the Poisson
 * distance); where the gradient vanishes the vectors are zero.  σ = 1 outward, 3 inward.
 *
 * Storage: planar, three n0×n1×n2 double arrays in C order (component k = derivative along
 * axis k), owned by the geo_topo_vfield; geo_topo_vfield_free accepts NULL.  Peak memory is
 * four volumes of doubles besides f (the fourth is the Gaussian's output, swapped in).  Every
 * voxel is computed by one thread in the order above: the result does not depend on the thread
 * count; it is bit-identical to numpy/scipy except where the Gaussian's weights differ by an
 * ulp (volume/gaussian.h).
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_FIELD_H
#define UF_STAGES_CORE_TOPOGRAPHY_FIELD_H

#include <stddef.h>

#include "base/error.h"
#include "stages/core/topography/interp.h"

typedef struct geo_topo_vfield {
    size_t dims[3];              /* of the stored arrays */
    double *c[3];
    /* where the arrays sit in a larger grid (geo_topo_unit_field sets the whole-grid values:
     * full = dims, origin 0, valid box [0, dims)); callers that compute on a box set them */
    size_t full[3], origin[3], lo[3], hi[3];
} geo_topo_vfield;

void geo_topo_vfield_free(geo_topo_vfield *v);

/* The borrowed view of v for geo_topo_field_sample (grid `full`, the box as set). */
geo_topo_field geo_topo_vfield_view(const geo_topo_vfield *v);

/* Computes the field of f (dims each ≥ 2) into *out (freed first).  sigma ≥ 0 (0 skips the
 * smoothing).  Returns 0; UF_EINVAL, UF_ENOMEM (naming the volume), UF_ECANCEL when
 * cancelled(user) returns non-zero between the passes (cancelled may be NULL). */
int geo_topo_unit_field(const double *f, const size_t dims[3], double sigma, int (*cancelled)(void *), void *user,
                        geo_topo_vfield *out, uf_error *err);

#endif
