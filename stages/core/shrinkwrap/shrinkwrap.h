/* stages/core/shrinkwrap/shrinkwrap.h: u-Unwrap3D's genus-0 shrinkwrap (meshtools.shrinkwrap_genus0_basic)
 * and its refinement twin (meshtools.attract_surface_mesh).
 *
 * shrinkwrap_genus0_basic(in):
 *   binary  = voxelize(in, pad = voxelize_padsize, dilate/erode ksize)        (voxelize.h)
 *   padded by extra_pad zeros on every side; the mesh shifted by +extra_pad;
 *   genus-0 start = alphawrap_genus0 (auto: top-down bisection on alpha over
 *     [2·avg_edge, frac·mean_extent²] until the width ≤ tol, offset genus0_offset, each alpha
 *     wrapped once — results cached by alpha — then the largest watertight component)
 *     or one wrap at alpha = frac·mean_extent, offset = genus0_tol (manual);
 *   field   = attract_field(binary) (attract_field.h);
 *   subdivide the wrap (midpoint) until ≥ min_size vertices;
 *   E = total_shrinkwrap_iters / remesh_iters epochs: for e > 0 remesh (decimate + 2×ACVD,
 *     geo_mesh_remesh_pyacvd, 0.5) and subdivide to ≥ min_size; remesh_iters active-contour
 *     steps at lr (active_contour.h); chamfer to the input's vertices (kdtree.h);
 *     lr ← lr·decay_rate if the chamfer grew (back to 1 when that would not exceed min_lr).
 * attract_surface_mesh(in, ref): the binary and the chamfer reference come from `ref`; the
 *   propagated mesh is `in` itself (no wrap, no initial subdivision); field not renormalised.
 * All result meshes are in the input's coordinates.  Entry k of the lists: k = 0 the start
 * mesh (subdivided wrap / in), k = e+1 the mesh after epoch e.  The alpha search and the
 * component pick are stages/core/shrinkwrap/alphawrap_genus0.h.
 * curvature_weighting multiplies the field by the normalised |mean curvature| of the
 * binary's SDF (field_weight.h).  make_manifold (basic, an input that is not watertight):
 * the binary comes from a watertight wrap of the input (geo_alphawrap_watertight, our stand-in
 * for point-cloud-utils' Manifold); as the reference, the input is moved by c_w − c_in (the
 * area-weighted centroids) for the wrap and the flow, and every result is moved back; the
 * `watertight` result is that wrap.  make_manifold (attract, a reference that is not
 * watertight): the binary comes from the reference's wrap, in the reference's own frame, so
 * nothing is moved (the reference's branch moves only the reference, and back by the wrong
 * sign); `watertight` is that wrap.  Not implemented (UF_EINVAL): upsample ≠ 1.
 * Ownership: the result owns everything; geo_shrinkwrap_result_free accepts NULL.  r must
 * be initialised (geo_shrinkwrap_result_init); the functions free what it held first and
 * leave it empty on failure.
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_SHRINKWRAP_H
#define UF_STAGES_CORE_SHRINKWRAP_SHRINKWRAP_H

#include <stddef.h>

#include "base/error.h"
#include "stages/core/mesh/mesh.h"

typedef struct geo_shrinkwrap_opts {
    int use_GVF;               /* 1 */
    double GVF_mu;             /* 0.01 */
    int GVF_iterations;        /* 10 */
    int voxelize_padsize;      /* 25 */
    int voxelize_dilate_ksize; /* 3 */
    int voxelize_erode_ksize;  /* 3 */
    int extra_pad;             /* 25 */
    double genus0_alpha_frac;  /* 0.1 */
    int genus0_alpha_auto;     /* 0 */
    double genus0_offset;      /* 0.1 */
    double genus0_tol;         /* 0.1 */
    int total_shrinkwrap_iters;/* 100 */
    double decay_rate;         /* 1.0 */
    int remesh_iters;          /* 10 */
    int conformalize;          /* 0 */
    int min_size;              /* 80000 */
    double upsample;           /* 1 (only 1 is supported: see docs/COMPATIBILITY.md) */
    double min_lr;             /* 0.24 */
    double deltaL;             /* 5e-4 */
    int make_manifold;         /* 0: a non-watertight input (basic) / reference (attract) gets a
                                  watertight version (geo_alphawrap_watertight) for the binary,
                                  centroids aligned */
    double watertight_fraction;/* 0.1: the resolution of that version (alphawrap_genus0.h) */
    double alpha, beta;        /* 0.2, 0.5 */
    int direct_solve;          /* 0: the active contour's default solver (active_contour.h: the shifted
                                  1-ring factor); 1: the direct 2-ring one (benchmarks, tests) */
    int curvature_weighting;   /* 0 */
    int keep_all_meshes;       /* 1: every iterate in iter[]; 0: only entries 0, best, last
                                  (the others are freed as the run goes: memory of 3 meshes) */
    void (*progress)(void *user, double fraction); /* may be NULL; 0..1, monotone */
    int (*cancelled)(void *user);  /* may be NULL; polled per alpha wrap, in the field, per epoch */
    void *user;
} geo_shrinkwrap_opts;

/* shrinkwrap_genus0_basic's defaults (attract_surface_mesh's differ only in use_GVF = 0);
 * the field's (use_GVF, GVF_mu, GVF_iterations) are geo_attract_field_opts_default's and
 * the contour's (conformalize, deltaL, beta) geo_active_contour_opts_default's. */
geo_shrinkwrap_opts geo_shrinkwrap_opts_default(void);

typedef struct geo_shrinkwrap_result {
    geo_mesh last;        /* mesh_iter[-1] */
    geo_mesh watertight;  /* the input (basic) / ref (attract), as given, or its watertight version */
    geo_mesh genus0;      /* basic: the alpha wrap before subdivision; attract: the input */
    int n;                /* E + 1 entries below */
    double *chamfer;      /* n */
    long long *euler;     /* n */
    double *lr;           /* n: the step size each entry was reached with (entry 0: 0) */
    geo_mesh *iter;       /* n meshes (empty nv = 0 where keep_all_meshes = 0 dropped one) */
    int best;             /* argmin of chamfer[] (numpy's: the first minimum); its mesh is kept */
    /* alpha search (basic, auto): final [lo, hi], the alpha used, CGAL wraps run, tests;
     * manual: lo = hi = alpha_used = frac·mean_extent, n_wraps 1, n_tests 0 */
    double alpha_lo, alpha_hi, alpha_used;
    int n_wraps, n_tests, genus0_reached; /* genus0_reached: Euler(raw wrap at alpha_used) == 2
                                             (attract: Euler(in) == 2) */
    int n_failures;       /* alpha tests that failed (Euler ≠ 2) */
    int n_speculative;    /* wraps made ahead on a second thread and never asked for (timing only) */
    int n_rounds;         /* rounds of one or two wraps at once (timing only) */
    double alpha_min, alpha_max; /* the starting interval [2·avg_edge, frac·mean_extent²] (auto) */
    double mean_extent, avg_edge; /* of the input (trimesh extents; igl avg_edge_length) */
    long long genus0_euler; /* Euler number of `genus0` (the picked component): ≠ 2 = not genus 0 */
    int genus0_components;  /* face components of the raw wrap at alpha_used */
    size_t vol_dims[3];   /* the padded binary / field grid */
    /* wall seconds: voxelize, alpha search, field, active-contour solves, remesh+subdivide, chamfer */
    double t_voxelize, t_alpha, t_field, t_solve, t_remesh, t_chamfer;
    double c_voxelize, c_alpha, c_field, c_solve, c_remesh, c_chamfer; /* the same, process CPU seconds */
    /* epochs whose active contour took the shifted 1-ring / the direct 2-ring solve (active_contour.h) */
    int n_shifted, n_direct;
    /* make_manifold: 1 when the input was not watertight and was wrapped, at leaf size h */
    int made_watertight;
    double watertight_leaf;
} geo_shrinkwrap_result;

void geo_shrinkwrap_result_init(geo_shrinkwrap_result *r);
void geo_shrinkwrap_result_free(geo_shrinkwrap_result *r);

/* The lr rule as a pure function: the step size after an epoch whose chamfer d_new follows
 * d_prev (the reference's learning-rate schedule). */
double geo_shrinkwrap_next_lr(double lr, double d_prev, double d_new, double decay_rate, double min_lr);

/* Returns 0; UF_EINVAL (bad options, empty or non-finite mesh, a voxelisation that does not
 * close), UF_ENUMERIC (solver), UF_ENOMEM, UF_ECANCEL.  The auto alpha search failing its
 * first test (no genus-0 wrap at the upper bound) is not an error: genus0_reached = 0. */
int geo_shrinkwrap_genus0_basic(const geo_mesh *in, const geo_shrinkwrap_opts *o, geo_shrinkwrap_result *r,
                                uf_error *err);
int geo_attract_surface_mesh(const geo_mesh *in, const geo_mesh *ref, const geo_shrinkwrap_opts *o,
                             geo_shrinkwrap_result *r, uf_error *err);

#endif
