/* stages/core/spatial/kdtree.h: a static 3-D kd-tree for exact nearest-neighbour queries, and the
 * point-cloud-utils chamfer distance built on it (the shrinkwrap's fit measure).
 *
 * chamfer(A, B) = mean_{b∈B} min_{a∈A} |a − b| + mean_{a∈A} min_{b∈B} |a − b|
 * (unsquared Euclidean distances, the SUM of the two means, points only).
 * Points are n×3 doubles, row-major.  The tree keeps its own reordered copy of P (32 bytes
 * per point with the index array), so P may be freed after geo_kdtree_new.  Owned by the
 * caller: geo_kdtree_free accepts NULL.  Queries are exact, read-only and may run
 * concurrently; ties go to the lowest point index, so results do not depend on the thread
 * count (queries run in parallel with OpenMP when built with it).
 */
#ifndef UF_STAGES_CORE_SPATIAL_KDTREE_H
#define UF_STAGES_CORE_SPATIAL_KDTREE_H

#include <stddef.h>

#include "base/error.h"

typedef struct geo_kdtree geo_kdtree;

/* Builds the tree over P (n ≥ 1 points, all finite, else UF_EINVAL). */
geo_kdtree *geo_kdtree_new(const double *P, size_t n, uf_error *err);
void geo_kdtree_free(geo_kdtree *t);

/* For each of the nq queries Q (nq×3): idx[i] (may be NULL) the nearest point's index, dist[i]
 * (may be NULL) its Euclidean distance.  A query with a NaN coordinate gets idx 0, dist NaN. */
void geo_kdtree_nearest(const geo_kdtree *t, const double *Q, size_t nq, size_t *idx, double *dist);

/* For each query row i of Q (nq×3): mean[i] = the mean of the Euclidean distances to its k
 * nearest points (1 ≤ k ≤ the tree's size), summed from the nearest out — what
 * numpy.nanmean(point_cloud_utils.k_nearest_neighbors(Q, P, k)[0], axis=1) gives.  Exact
 * and deterministic like geo_kdtree_nearest (ties by the lower index); a query with a NaN
 * coordinate gets NaN.  Returns 0; UF_EINVAL for k out of range; UF_ENOMEM. */
int geo_kdtree_knn_mean(const geo_kdtree *t, const double *Q, size_t nq, int k, double *mean, uf_error *err);

/* chamfer(A, B) as above, with trees ta over A and tb over B (either may be NULL: built and
 * freed inside).  The sums run in index order, so *out is deterministic.  Returns 0;
 * UF_EINVAL for an empty set, a non-finite point or a tree whose size does not match its
 * set; UF_ENOMEM. */
int geo_chamfer_distance(const double *A, size_t na, const geo_kdtree *ta, const double *B, size_t nb,
                         const geo_kdtree *tb, double *out, uf_error *err);

#endif
