/* stages/core/sparse/robust_laplacian.h: the robust Laplacian of Sharp & Crane 2020 ("A Laplacian
 * for Nonmanifold Triangle Meshes"), what u-Unwrap3D gets from robust_laplacian.mesh_laplacian.
 *
 * Construction: edge lengths of the input are mollified (every length += ε, the smallest
 * ε ≥ 0 for which every face satisfies its triangle inequalities with margin
 * δ = mollify_factor × mean edge length); the tufted cover is built (two copies of every
 * face, front and back, glued around each edge in the geometric angular order of the faces
 * there, so that any non-manifold mesh becomes a closed oriented cover); the cover's
 * intrinsic triangulation is flipped to intrinsic Delaunay (edge-length flips); the cotan
 * Laplacian and the lumped (one third of the area) mass are taken on it and halved, since
 * the cover counts every face twice.
 *
 *   V nv×3 double, F nf×3 int32 0-based (repeated vertices in a face are rejected).
 *   L  nv×nv full symmetric CSC in libigl's sign convention (negative semi-definite,
 *      L·1 = 0, off-diagonals ≥ 0 after Delaunay flips); its pattern may hold vertex pairs
 *      that are not mesh edges (flipped edges).  *L is freed first; caller frees.
 *   M  nv lumped masses (length²), > 0 on referenced vertices.
 * Needs mollify_factor > 0 for meshes with zero-area faces or zero-length edges.
 */
#ifndef UF_STAGES_CORE_SPARSE_ROBUST_LAPLACIAN_H
#define UF_STAGES_CORE_SPARSE_ROBUST_LAPLACIAN_H

#include <stdint.h>

#include "base/error.h"
#include "stages/core/sparse/laplacian.h"

int geo_robust_laplacian(const double *V, int nv, const int32_t *F, int nf, double mollify_factor,
                         geo_csc *L, double *M, uf_error *err);

/* Statistics of the last construction, for tests: flips done, mollification ε. */
typedef struct geo_robust_stats {
    long flips;
    double epsilon;
} geo_robust_stats;
int geo_robust_laplacian_stats(const double *V, int nv, const int32_t *F, int nf,
                               double mollify_factor, geo_csc *L, double *M,
                               geo_robust_stats *st, uf_error *err);

#endif
