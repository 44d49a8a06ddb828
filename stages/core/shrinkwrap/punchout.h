/* stages/core/shrinkwrap/punchout.h: the punch-out detector and repair — u-Unwrap3D's
 * _detect_nonconverged_triangles and remove_nonshrinkwrap_triangles.
 *
 * Meshes: V nv×3 double row-major (voxel units, image coordinates), F nf×3 int32 0-based.
 * A vertex "average" of a face quantity is the plain mean over its incident faces
 * (igl.average_onto_vertices); an unreferenced vertex has none and is never flagged by
 * the quality or area rules, and the area statistics are over referenced vertices only
 * (the reference's NaN makes the area rule flag nothing when any vertex is unreferenced).
 *
 * Detection (geo_punchout_detect), flag[i] ∈ {0, 1}:
 *   1. κ1, κ2 = geo_principal_curvature(radius = curvature_radius) on the faces, reversed
 *      when the signed volume is negative, so convex = positive; protect = ½(κ1+κ2) > 0.01.
 *   2. q_f = 2·r_in/R_circ = 8(s−a)(s−b)(s−c)/(abc), s the half perimeter (1 equilateral,
 *      0 degenerate, also for a zero-length edge where the reference has NaN); bad_q = q_v < q_thresh.
 *   3. d_i (given: the mean distance to the nearest_k nearest reference vertices);
 *      thr = max(max_dist_cutoff, nanmean(d) + sigma_dist_cutoff·nanstd(d)), population
 *      std; bad_d = d ≥ thr.
 *   4. A_v = the vertex average of igl doublearea (2× area); bad_A = A_v > mean + σ_A·std.
 *   5. flag = (bad_q ∨ bad_d ∨ bad_A) ∧ ¬protect.
 *   6. Faces whose majority (≥ 2 of 3) is flagged form components (trimesh adjacency over
 *      those faces only, mesh_topology.h); only components of > minsize faces survive, and
 *      flag = 1 exactly on their vertices.
 *   7. Voxels (geo_punchout_voxels): p = 3·dilate_voxels, grid int32(max_i V_id) + 2p per
 *      axis; voxel trunc(v) + p set for flagged vertices (C truncation = numpy astype;
 *      a vertex below −p lands outside, where Python indices wrap: it is skipped); closing
 *      with the 6-cross (close_voxels iterations, border 0), fill holes (6-connected),
 *      dilate_voxels 6-cross dilations, erode_voxels erosions (border 0), components of
 *      < minsize voxels removed (6-connectivity, skimage remove_small_objects), components
 *      of > maxsize voxels removed when maxsize ≥ 0 (26-connectivity, skimage label's
 *      default; the reference's loop iterates the booleans as label ids, so it drops
 *      region 1 when any region is too large, else nothing); flag_i = voxel at trunc(v_i) + p.
 *
 * Repair (geo_punchout_repair): the faces with ≥ 2 flagged vertices go; the component with
 * the most vertices is kept (geo_mesh_largest_component: trimesh split, with its
 * fill_holes); clean_mesh_loops(3), fan stitching (hole_patch.h), and trimesh's
 * process+validate clean-up (geo_mesh_clean).
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_PUNCHOUT_H
#define UF_STAGES_CORE_SHRINKWRAP_PUNCHOUT_H

#include <stdint.h>

#include "stages/core/mesh/mesh.h"

typedef struct geo_punchout_opts {
    double q_thresh;          /* 0.1 */
    double max_dist_cutoff;   /* 1.25 (the seed; reference default 1.5) */
    double sigma_dist_cutoff; /* 2 */
    double sigma_area_cutoff; /* 2 */
    int dilate_voxels;        /* 3 */
    int erode_voxels;         /* 1 */
    int close_voxels;         /* 1 (the reference's close_holes_voxels, not exposed by it); 0: no closing */
    int minsize;              /* 10: faces (step 6) and voxels (step 7) */
    long long maxsize;        /* < 0: no limit */
    int curvature_radius;     /* 11 */
    double protect_curvature; /* 0.01 */
} geo_punchout_opts;

/* The seed's values, as above. */
geo_punchout_opts geo_punchout_opts_default(void);

typedef struct geo_punchout_stats {
    int n_rule_flagged;       /* after step 5 */
    int n_protected;          /* vertices with H > protect_curvature */
    int n_component_flagged;  /* after step 6 */
    int n_flagged;            /* final */
    double dist_threshold;    /* thr of step 3 */
    double curvature_seconds; /* wall time of step 1 */
} geo_punchout_stats;

/* Steps 1–7; dist[nv] as in step 3; flag[nv] caller-allocated; st may be NULL.
 * Errors: UF_EINVAL (an empty mesh, a parameter out of range, a grid over 2³¹ voxels or
 * negative extent), UF_ENOMEM. */
int geo_punchout_detect(const geo_mesh *m, const double *dist, const geo_punchout_opts *p, uint8_t *flag,
                        geo_punchout_stats *st, uf_error *err);

/* Step 7 alone (called by geo_punchout_detect): flag is read and overwritten. */
int geo_punchout_voxels(const double *V, int nv, const geo_punchout_opts *p, uint8_t *flag, uf_error *err);

typedef struct geo_repair_stats {
    int faces_removed;        /* by the flag majority */
    int n_components;         /* face components after the removal */
    int loop_faces_removed;   /* by clean_mesh_loops */
    int holes_patched;
} geo_repair_stats;

/* The repair; out is caller-owned (freed first).  UF_EINVAL when no face is left,
 * UF_ENUMERIC when patching does not converge, UF_ENOMEM. */
int geo_punchout_repair(const geo_mesh *m, const uint8_t *flag, geo_mesh *out, geo_repair_stats *st, uf_error *err);

#endif
