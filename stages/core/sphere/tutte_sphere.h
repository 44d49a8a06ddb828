/* stages/core/sphere/tutte_sphere.h: u-Unwrap3D's iterative Tutte spherical map
 * (meshtools.iterative_tutte_spherical_map) and the sphere
 * primitives Steps 2 and 3 share, on plain arrays.
 *
 * The map: radial projection of V onto the sphere of radius `scale` about its
 * area-weighted surface centroid, then up to max_iter implicit steps of graph-Laplacian
 * smoothing with the robust (intrinsic Delaunay) lumped mass of the current sphere,
 *     (M_rob(U) + deltaL·(D − A))·W = M_rob(U)·U,   U ← scale·(W − c(W)) / (|W − c(W)| + 1e-12),
 * each followed by the inverted-face count; it stops after iteration ii (0-based) when the
 * count is 0 and ii ≥ min_iter.  No cut, no disk, no stereographic projection.
 *
 * Conventions: V, U nv×3 double row-major; F nf×3 int32 0-based, every vertex referenced.
 * Units: U has the units of `scale`; deltaL multiplies a dimensionless graph Laplacian
 * against a mass in scale², so its effect depends on scale and on nv (as the reference).
 * Results own their arrays; geo_tutte_result_free accepts NULL.
 */
#ifndef UF_STAGES_CORE_SPHERE_TUTTE_SPHERE_H
#define UF_STAGES_CORE_SPHERE_TUTTE_SPHERE_H

#include <stdint.h>

#include "base/error.h"

/* Reprojection onto the sphere: V ← scale·(V − c)/(|V − c| + eps), c the area-weighted
 * surface centroid of the current V (geo_surface_centroid, stages/core/base/face_measures.h)
 * when `centre`, else 0. */
void geo_sphere_project(double *V, int nv, const int32_t *F, int nf, double scale, double eps, int centre);

/* The reference's inverted-face count: face f of U is inverted iff b_f·n_f < 0 (strict),
 * n_f the unit normal of (u1−u0)×(u2−u0) — zero (so never inverted) when the cross
 * product's norm is ≤ 1e-13 (trimesh's face_normals) — negated when `flip` (the input was
 * wound inward, signed volume < 0).  Meaningful for U centred on the origin. */
int geo_count_inverted_faces(const double *U, const int32_t *F, int nf, int flip);

typedef struct geo_tutte_opts {
    double deltaL;          /* ≥ 0, reference default 5e-3 */
    int min_iter, max_iter; /* reference defaults 10, 25 (seed 5, 25) */
    double mollify_factor;  /* ≥ 0, reference default 1e-5 */
    double scale;           /* > 0, sphere radius, default 1 */
    /* optional hooks, once per iteration */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_tutte_opts;

geo_tutte_opts geo_tutte_opts_default(void);

typedef struct geo_tutte_result {
    int nv, n_iter;        /* iterations run */
    double *U;             /* nv×3 row-major, the last iterate */
    int *n_inverted;       /* n_iter counts */
    double *iter_seconds;  /* n_iter wall seconds per iteration */
    long *n_flips;         /* n_iter intrinsic Delaunay flips of the mass each iteration */
    int tufted_cover;      /* 1 when the mesh is not a closed oriented manifold: the mass came
                              from the tufted cover (flips counted on both sheets) */
    int input_inverted;    /* 1 when the input's signed volume is negative */
    int factorisations, cg_iterations, lu_solves; /* of the solver (stages/core/sparse/mass_laplacian_solve.h) */
    double t_setup, t_mass, t_solve, t_other; /* wall seconds, summed (t_solve: factor + solve) */
} geo_tutte_result;

void geo_tutte_result_free(geo_tutte_result *r);

/* Runs the map.  UF_EINVAL on bad options, indices out of range or unreferenced vertices;
 * UF_ENUMERIC when a system is singular (a not positive definite one is solved
 * by LU and counted) or the iterate is not finite; UF_ECANCEL when cancelled.  A last
 * count > 0 is NOT an error here (the stage decides). */
int geo_tutte_sphere(const double *V, int nv, const int32_t *F, int nf, const geo_tutte_opts *o,
                     geo_tutte_result *out, uf_error *err);

#endif
