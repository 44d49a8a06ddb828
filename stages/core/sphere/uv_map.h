/* stages/core/sphere/uv_map.h: the equirectangular uv grid on the unit sphere, its location on a
 * sphere mesh, barycentric pull-back of vertex values, and the length-ratio aspect ratio —
 * the kernels of unzip.uv_map_sphere_surface_parameterization.
 *
 * Grid (M rows, W columns; row-major pixel k = i·W + j):
 *     θ_i = linspace(−π, 0, M)[i],  φ_j = linspace(−π, π, W)[j]   (numpy's linspace:
 *           i·step + start, the last entry set to the stop exactly)
 *     g_ij = (sin θ_i cos φ_j, sin θ_i sin φ_j, cos θ_i)
 *   Row 0 is the south pole (z = −1), row M−1 the north pole; columns 0 and W−1 are both
 *   the +x meridian (the seam).  Pole rows and the seam column are kept degenerate and
 *   duplicated, as the reference has them.
 * Match: each grid point's closest point c on the sphere mesh (spatial/triangle_bvh.h, trimesh's
 *   rule), the triangle index t and the barycentric weights of c in t by the "cross"
 *   method: e0 = P1−P0, e1 = P2−P0, w = c−P0, n = e0×e1,
 *   β2 = ((e0×w)·n)/(n·n), β1 = ((w×e1)·n)/(n·n), β0 = 1 − β1 − β2 (no clamping).
 * Width from a ratio h: W = 2·⌊(⌊h·M⌋ + 1)/2⌋ (even; ⌊·⌋ is Python's int(), truncation).
 * Units: the grid is on the unit sphere; pulled-back values keep their own units.
 */
#ifndef UF_STAGES_CORE_SPHERE_UV_MAP_H
#define UF_STAGES_CORE_SPHERE_UV_MAP_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "stages/core/spatial/triangle_bvh.h"

/* g: M·W×3 doubles, as above.  M, W ≥ 2. */
void geo_uv_grid(int M, int W, double *g);

/* Locates nq points Q (nq×3) on the mesh in `bvh` (built on the sphere's V, F):
 * tri[nq] the triangle indices, bary[nq×3] the weights, row-major. */
void geo_uv_match(const geo_tri_bvh *bvh, const double *Q, size_t nq, int32_t *tri, double *bary);

/* out[k·D + d] = Σ_r bary[k,r] · vals[F[tri[k], r]·D + d] for D channels of per-vertex
 * values vals (nv×D row-major). */
void geo_uv_interpolate(const int32_t *F, const int32_t *tri, const double *bary, size_t nq,
                        const double *vals, int D, double *out);

/* Labels: out[k·D + d] = the mode of the three vertex labels of triangle tri[k] in channel
 * d (scipy.stats.mode: ties and all-different go to the smallest value). */
void geo_uv_labels(const int32_t *F, const int32_t *tri, size_t nq, const int64_t *labels, int D,
                   int64_t *out);

typedef enum geo_uv_avg { GEO_UV_NANMEAN = 0, GEO_UV_NANMEDIAN } geo_uv_avg;

/* Length ratio of an M×W×3 map S (row-major (i, j, xyz)):
 *   L_v = avg over columns j of Σ_i |S[i+1,j] − S[i,j]|   (NaN lengths skipped, nansum)
 *   L_u = avg over rows i of Σ_j |S[i,j+1] − S[i,j]|
 *   h = L_u / L_v.  avg is nanmean or nanmedian (median of an even count: mean of the two
 *   middle values).  Returns NaN when every length is NaN. */
double geo_uv_length_ratio(const double *S, int M, int W, geo_uv_avg avg);

/* W = 2·⌊(⌊h·M⌋ + 1)/2⌋, or −1 when h·M is not finite or the width would be < 2 or too large. */
int geo_uv_width(double h, int M);

#endif
