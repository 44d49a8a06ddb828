/* stages/core/shrinkwrap/alphawrap_genus0.h: u-Unwrap3D's alphawrap_genus0 — the alpha wrap of a point
 * set at the smallest alpha its top-down bisection finds with an Euler-2 wrap, then the largest watertight component of that wrap (geo_mesh_largest_watertight,
 * stages/core/mesh/mesh_repair.h).
 *
 * The bisection, exactly as the reference (only the upper end is ever tested):
 *     lo = alpha_min, hi = alpha_max, a_last = hi
 *     while |hi − lo| > tol:
 *         a = hi; pass = test(a)                 (wrap at a: Euler(whole raw wrap) == 2)
 *         pass:  hi ← max((lo + hi)/2, alpha_min), a_last ← a
 *         fail:  lo ← a, hi ← a_last             (the next test re-tests a_last)
 *     alpha_used = a_last
 * At exit hi − lo ≤ tol and hi ≤ alpha_used ≤ hi + tol (when a test passed), lo ≥ alpha_min.
 * The reference wraps once per test plus once more at a_last; here test() is called once
 * per distinct alpha (the re-test of a_last is answered from memory), and the final wrap is
 * the one already made at a_last.  If the first test fails, lo = hi = alpha_used = alpha_max
 * and the wrap at alpha_max (not genus 0) is what comes out: not an error here.
 *
 * Points are n×3 doubles, voxel units; alpha (carving-ball radius) and offset are absolute
 * lengths (stages/cgal/cgal_shim.h).  Meshes out are caller-owned geo_mesh (freed first).
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_ALPHAWRAP_GENUS0_H
#define UF_STAGES_CORE_SHRINKWRAP_ALPHAWRAP_GENUS0_H

#include "base/error.h"
#include "stages/core/mesh/mesh.h"

typedef struct geo_alpha_search {
    double lo, hi;      /* final interval (the reference's printed "interval") */
    double alpha_used;  /* a_last: the alpha of the returned wrap */
    int n_tests;        /* loop iterations (genus tests, re-tests included) */
    int n_wraps;        /* distinct alphas the loop above tests (CGAL wraps of a serial search) */
    int n_failures;     /* tests that failed */
    int n_speculative;  /* test() calls whose result the loop never asked for (speculate only) */
    int n_rounds;       /* rounds of test() calls (one or two at once): the search's critical path */
    int used_slot;      /* slot holding the test at alpha_used, -1 when it never ran */
} geo_alpha_search;

/* test(user, alpha, slot, &pass, err): 0 with pass = 0/1, or a negative status (stops the
 * search).  slot ∈ [0, GEO_ALPHA_SLOTS) says where the test may keep what it made (a wrap):
 * the search never hands out a slot whose result it may still return (used_slot) until it
 * no longer needs it.  With speculate, two calls (distinct slots) may run at once. */
enum { GEO_ALPHA_SLOTS = 3 };
typedef int (*geo_alpha_test_fn)(void *user, double alpha, int slot, int *pass, uf_error *err);

/* The bisection above with a caller's test.  tol > 0 and finite bounds, else UF_EINVAL;
 * more than 4096 tests (a tol below the doubles' resolution) is UF_EINVAL too.
 * speculate (with OpenMP and ≥ 2 threads): while alpha a is tested, the alpha the loop
 * tests next if a passes is tested on a second thread; its result is used only when the
 * loop reaches it, so lo, hi, alpha_used, n_tests, n_wraps, n_failures and used_slot's
 * content are those of the serial loop, whatever the thread count.  A speculative test
 * that fails with an error is discarded (the loop reruns it if it gets there). */
int geo_alpha_bisect(double alpha_min, double alpha_max, double tol, int speculate, geo_alpha_test_fn test,
                     void *user, geo_alpha_search *s, uf_error *err);

/* What the returned wrap is made of. */
typedef struct geo_alphawrap_info {
    geo_alpha_search search;
    long long euler_raw;    /* Euler number of the whole raw wrap at alpha_used */
    int n_components;       /* its face components */
    int n_watertight;       /* of which watertight with ≥ 4 faces (trimesh split(only_watertight)) */
    long long euler;        /* Euler number of the returned mesh */
} geo_alphawrap_info;

/* alphawrap_genus0(points, max_factor, offset, tol) with the interval [alpha_min,
 * alpha_max] given (the reference: 2·avg edge length, max_factor·mean extent): the
 * bisection with CGAL wraps (speculative on two threads when OpenMP has ≥ 2: the same
 * result, see geo_alpha_bisect), then the largest watertight component of the wrap at
 * alpha_used.  cancelled (may be NULL, must be callable from two threads at once) is
 * polled before every wrap (UF_ECANCEL). */
int geo_alphawrap_genus0(const double *P, int n, double alpha_min, double alpha_max, double offset, double tol,
                         int (*cancelled)(void *user), void *user, geo_mesh *out, geo_alphawrap_info *info,
                         uf_error *err);

/* The manual branch: one wrap at (alpha, offset), no component filtering; info->search has
 * lo = hi = alpha_used = alpha, n_wraps = 1, n_tests = 0. */
int geo_alphawrap_once(const double *P, int n, double alpha, double offset, geo_mesh *out, geo_alphawrap_info *info,
                       uf_error *err);

/* make_manifold's watertight version of a mesh that is not.  The reference
 * calls point-cloud-utils' make_mesh_watertight (Huang et al.'s Manifold) with resolution =
 * fraction·nf octree leaves; Manifold is not available here, so: CGAL's alpha wrap of the
 * vertices at the leaf size that many leaves give on the mesh's area, h = √(area /
 * (fraction·nf)), with alpha = h and offset = h/2, then the largest watertight component.
 * Holes narrower than about 2h are closed.  fraction > 0.  UF_ENUMERIC when no component
 * is watertight. */
int geo_alphawrap_watertight(const geo_mesh *m, double fraction, geo_mesh *out, double *h, uf_error *err);

#endif
