/* stages/core/sphere/lloyd.h: Lloyd relaxation of a mesh on a sphere (u-Unwrap3D's
 * meshtools.sphere_lloyd_relax_mesh, called every lloyd_every_iter iterations of the area and
 * uniform distortion flows when lloyd_relax_bool is set).
 *
 * One round, for the mesh (V, F) on the sphere of radius R centred at the origin:
 *   b_f = (v_a + v_b + v_c) / 3                        the barycentre of face f = (a, b, c)
 *   c_i = mean of b_f over the faces f around vertex i (unweighted; a vertex in no face keeps
 *         c_i = v_i)
 *   p_i = v_i + omega (c_i - v_i)                       omega = 1: move onto the centroid
 *   g   = sum_f A_f b'_f / sum_f A_f                    the area-weighted centroid of the moved
 *         surface (A_f the area, b'_f the barycentre of face f on the moved points)
 *   v_i = R (p_i - g) / (|p_i - g| + 1e-20)             recentred, back on the sphere
 * repeated n_iter times.  Moving each vertex towards the centroid of its dual cell spreads the
 * vertices evenly and improves the triangles' shape; the topology is unchanged.
 *
 * Two deliberate differences from the reference (docs/COMPATIBILITY.md): the reference's
 * centroid sums over all three axes as well (np.nansum without an axis), so it subtracts one
 * number, g_x + g_y + g_z, from every coordinate instead of the vector g; and it projects onto
 * the unit sphere whatever the flow's `scale`, so that with scale != 1 the relaxed iterate has
 * the wrong radius until the next step.  Here g is the centroid and R the flow's radius.
 *
 *   V  nv x 3 double row-major, updated in place;  F  nf x 3 int32 row-major, 0-based (checked)
 * Errors: UF_EINVAL for a bad index, omega or radius; UF_ENOMEM.  Deterministic (one thread,
 * faces in order).
 */
#ifndef UF_STAGES_CORE_SPHERE_LLOYD_H
#define UF_STAGES_CORE_SPHERE_LLOYD_H

#include <stdint.h>

#include "base/error.h"

int geo_sphere_lloyd_relax(double *V, int nv, const int32_t *F, int nf, int n_iter, double omega, double radius,
                           uf_error *err);

#endif
