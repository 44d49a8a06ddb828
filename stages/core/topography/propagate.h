/* stages/core/topography/propagate.h: the explicit propagation of a uv surface along a vector
 * field — u-Unwrap3D's prop_ref_surface with a given gradient (binary_vol_grad), the
 * 'uniform' smoothing and unit normalisation — and the step count it
 * infers from a Hausdorff distance.
 *
 * X_0 = the M×N×3 grid of points; for k = 0..n−1:
 *     g   = field(X_k)                        (trilinear, 0 outside the field's grid)
 *     g̃   = spherical box smoothing of g       (uv_smooth.h, half-window w)
 *     ĝ   = g̃ / (|g̃| + 1e-12)
 *     X_{k+1} = X_k + d_step·ĝ, each coordinate i clipped to [0, clip_dims[i] − 1]
 * The positions are never smoothed, only the directions; nothing prevents crossings and there
 * is no NaN check.  Step 5 outward: d_step = −α along the sdf field (which points inward).
 *
 * Step count (n_dist = None): n = int64(ceil(H/|d_step|) + pad_dist), H the symmetric
 * Hausdorff distance between all M·N grid points and the reference points, pad_dist a float
 * (Step 5: outer_pad_dist/α) — so n = ceil(H/|d|) + floor(pad_dist), a discontinuous function
 * of H/|d|.  A given n_dist runs ceil(n_dist) steps (numpy's arange), none when ≤ 0.
 *
 * Shapes: X0 M×N×3 row-major; stack (n+1)×M×N×3, caller-allocated, slice 0 = X0.
 */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_PROPAGATE_H
#define UF_STAGES_CORE_TOPOGRAPHY_PROPAGATE_H

#include <stddef.h>

#include "base/error.h"
#include "stages/core/topography/interp.h"

typedef struct geo_topo_prop_opts {
    double d_step;
    int n_steps;
    int smooth_win;          /* w */
    int antipodal_padding;   /* uv_smooth's option; 0 = the reference */
    double clip_dims[3];     /* the volume's shape P (points are clipped to [0, P_i − 1]) */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_topo_prop_opts;

/* Symmetric Hausdorff distance max(max_a min_b |a−b|, max_b min_a |a−b|) between A (na×3) and
 * B (nb×3), exact (kd-trees).  Returns 0; UF_EINVAL for an empty set or a non-finite point. */
int geo_topo_hausdorff(const double *A, size_t na, const double *B, size_t nb, double *H, uf_error *err);

/* The reference's automatic step count (above); UF_EINVAL when it is not finite, negative or
 * above 1e6. */
int geo_topo_auto_steps(double H, double d_step, double pad_dist, int *n, uf_error *err);

/* Steps for a given n_dist: ceil(n_dist) (0 when ≤ 0); UF_EINVAL when not finite or > 1e6. */
int geo_topo_given_steps(double n_dist, int *n, uf_error *err);

/* Runs the propagation into stack (see above).  Returns 0; GEO_TOPO_OUTSIDE_BOX (interp.h) when
 * a point left the field's valid box; UF_EINVAL (grid, window, options), UF_ENOMEM, UF_ECANCEL
 * (checked once per step). */
int geo_topo_prop_ref_surface(const double *X0, int M, int N, const geo_topo_field *field,
                              const geo_topo_prop_opts *o, double *stack, uf_error *err);

#endif
