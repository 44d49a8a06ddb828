/* stages/core/spatial/triangle_bvh.h: exact closest points on a triangle mesh through a bounding
 * volume hierarchy — trimesh's ProximityQuery.on_surface, as the uv map locates its grid.
 *
 * The hierarchy is a median-split binary tree of triangle bounding boxes (split on the
 * longest axis of the centroids' box, at most 4 triangles per leaf).  A query descends
 * branch-and-bound, nearer child first, pruning boxes farther than the second-best
 * distance found so far; each triangle's closest point is Ericson's region test
 * (Real-Time Collision Detection §5.1.5) with trimesh's tolerance of 1e-13 on the region
 * tests.  The answer is the triangle with the smallest squared distance, with trimesh's
 * tie rule: when the two best squared distances differ by less than 1e-8 and both exceed
 * 1e-8 (the query is off the surface), the triangle whose unit normal has the larger dot
 * product with (query − closest point)/distance wins.  Normals are trimesh's: the unit
 * cross product of the consecutive edges (p1 − p0) × (p2 − p1).
 *
 *   V nv×3 double row-major, F nf×3 int32 row-major 0-based (indices checked at build).
 *
 * A geo_tri_bvh owns its arrays (it copies the triangles); geo_tri_bvh_free accepts NULL.
 * It is read-only after the build, so queries may run in parallel.
 */
#ifndef UF_STAGES_CORE_SPATIAL_TRIANGLE_BVH_H
#define UF_STAGES_CORE_SPATIAL_TRIANGLE_BVH_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef struct geo_bvh_node {
    double lo[3], hi[3];
    int left, right;   /* child node indices, or -1 in a leaf */
    int first, count;  /* a leaf's triangles: order[first .. first+count-1] */
} geo_bvh_node;

typedef struct geo_tri_bvh {
    int nf;
    int n_nodes;
    geo_bvh_node *nodes; /* node 0 is the root */
    int32_t *order;      /* nf triangle indices in leaf order */
    double *tri;         /* nf×9: the corners p0 p1 p2 of each triangle */
    double *normal;      /* nf×3 unit normals, (0,0,0) when |cross| ≤ 1e-13 */
} geo_tri_bvh;

/* Builds the hierarchy of (V, F); nf ≥ 1.  Out is freed first; on failure it is empty. */
int geo_tri_bvh_build(const double *V, int nv, const int32_t *F, int nf, geo_tri_bvh *out,
                      uf_error *err);
void geo_tri_bvh_free(geo_tri_bvh *b);

/* The triangle closest to q (with the tie rule above); c[3] gets the closest point and
 * *d2 its squared distance (either may be NULL). */
int32_t geo_tri_bvh_closest(const geo_tri_bvh *b, const double q[3], double c[3], double *d2);

/* Ericson's closest point to p on triangle (a, b, c), into out[3]. */
void geo_closest_point_triangle(const double p[3], const double a[3], const double b[3],
                                const double c[3], double out[3]);

#endif
