/* tests/core/shrinkwrap/shrinkwrap_test.c: the genus-0 shrinkwrap driver (shrinkwrap.h) and its alpha
 * search (alphawrap_genus0.h): the lr schedule as a pure function, the bisection's interval
 * arithmetic against a literal transcription of the reference loop, the search on real CGAL
 * wraps of a ball with a tunnel, whole runs on genus-1, genus-2 and genus-0 inputs (topology
 * of every Euler-2 iterate, list bookkeeping, subdivision counts, chamfer bounds), the
 * keep_all_meshes = 0 memory rule, determinism, and attract_surface_mesh pulling an offset
 * sphere onto its reference.
 *
 * Inputs are marching-cubes surfaces of the continuous field
 *     f(p) = max(|p − c| − R, max_t (r_t − d_t(p)))      (a ball minus straight tunnels),
 * d_t the distance to tunnel t's axis (along axis 0): each tunnel adds a handle.  Sizes are
 * reduced (R = 16, a few thousand vertices, 2 epochs) to keep the file under a minute. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/shrinkwrap/alphawrap_genus0.h"
#include "stages/core/spatial/kdtree.h"
#include "stages/core/isosurface/marching_cubes.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/shrinkwrap/shrinkwrap.h"
#include "stages/core/remesh/surface_remesh.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

/* ---- fixtures ---- */

/* A ball of radius R with nt tunnels of radius rt along axis 0, at distance 0.45 R from the
 * centre (on the axis for one tunnel), as an outward marching-cubes surface. */
static void make_ball(double R, int nt, double rt, geo_mesh *m) {
    uf_error err = {0};
    size_t n = (size_t)(2 * R + 10), dims[3] = {n, n, n};
    double c = (double)(n - 1) / 2 + 0.0123, *f = malloc(n * n * n * sizeof *f);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            for (size_t k = 0; k < n; k++) {
                double x = (double)i - c, y = (double)j - c, z = (double)k - c;
                double v = sqrt(x * x + y * y + z * z) - R;
                for (int t = 0; t < nt; t++) {
                    double a = 2 * M_PI * t / nt + 0.3, o = nt > 1 ? 0.45 * R : 0;
                    v = fmax(v, rt - hypot(y - o * cos(a), z - o * sin(a)));
                }
                f[(i * n + j) * n + k] = v;
            }
    geo_mc_opts mo = geo_mc_opts_default();
    mo.level = 0; /* normals towards higher f: outward */
    geo_mesh_init(m);
    CHECK_OK(geo_marching_cubes(f, GEO_F64, dims, &mo, &m->V, &m->nv, &m->F, &m->nf, &err), &err);
    free(f);
}

static void make_sphere(int levels, double R, double c, geo_mesh *m) {
    const double cc[3] = {c, c, c};
    geo_mesh_init(m);
    make_icosphere(levels, R, cc, &m->V, &m->nv, &m->F, &m->nf);
}

static long long euler_of(const geo_mesh *m) {
    uf_error err = {0};
    long long chi = 0;
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &chi, &err), &err);
    return chi;
}

/* closed, consistently wound, outward */
static int closed_outward(const geo_mesh *m) {
    uf_error err = {0};
    geo_edge_stats s;
    if (geo_edge_stats_compute(m->F, m->nf, &s, &err)) return 0;
    return s.watertight && s.winding_consistent && geo_signed_volume(m->V, m->F, m->nf) > 0;
}

/* Winding number of the closed mesh m around p (van Oosterom–Strackee solid angles / 4π). */
static double winding(const geo_mesh *m, const double p[3]) {
    double w = 0;
    for (int f = 0; f < m->nf; f++) {
        double a[3], b[3], c[3];
        for (int k = 0; k < 3; k++) {
            a[k] = m->V[3 * m->F[3 * f] + k] - p[k];
            b[k] = m->V[3 * m->F[3 * f + 1] + k] - p[k];
            c[k] = m->V[3 * m->F[3 * f + 2] + k] - p[k];
        }
        double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        double lc = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
        double ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2];
        w += 2 * atan2(det, la * lb * lc + ab * lc + bc * la + ca * lb);
    }
    return w / (4 * M_PI);
}

/* reduced seed parameters (§3.1 'seed' column, smaller grid margins, sizes and epochs) */
static void test_opts(geo_shrinkwrap_opts *o) {
    *o = geo_shrinkwrap_opts_default();
    o->GVF_iterations = 15;
    o->voxelize_padsize = 15, o->voxelize_erode_ksize = 2, o->extra_pad = 15;
    o->genus0_alpha_frac = 0.15, o->genus0_alpha_auto = 1, o->genus0_tol = 0.02;
    o->total_shrinkwrap_iters = 20, o->decay_rate = 0.75, o->remesh_iters = 10;
    o->min_size = 6000, o->alpha = 0.1, o->beta = 0.5;
}

/* ---- the lr rule ---- */

static void lr_should_decay_on_a_worse_chamfer_and_restart_at_one_below_min_lr(void) {
    const double expect[] = {1, 0.75, 0.5625, 0.421875, 0.31640625, 1, 0.75};
    double lr = 1;
    for (int k = 1; k < 7; k++) {
        lr = geo_shrinkwrap_next_lr(lr, 3.0, 3.5, 0.75, 0.24);
        CHECK(lr == expect[k]);
    }
    /* equal or better keeps it (strict comparison), so does a NaN chamfer */
    CHECK(geo_shrinkwrap_next_lr(0.5625, 3.0, 3.0, 0.75, 0.24) == 0.5625);
    CHECK(geo_shrinkwrap_next_lr(0.5625, 3.0, 2.0, 0.75, 0.24) == 0.5625);
    CHECK(geo_shrinkwrap_next_lr(0.5625, 3.0, NAN, 0.75, 0.24) == 0.5625);
}

static void lr_should_stay_constant_with_decay_one(void) {
    double lr = 1;
    for (int k = 0; k < 20; k++) lr = geo_shrinkwrap_next_lr(lr, 1.0, 2.0 + k, 1.0, 0.24);
    CHECK(lr == 1);
}

/* ---- the bisection ---- */

typedef struct oracle {
    int kind;          /* 0: pass iff a ≥ t; 1: a non-monotone pattern; 2: never */
    double t;
    int calls, distinct;
    double seen[256];
} oracle;

static int oracle_pass(const oracle *q, double a) {
    if (q->kind == 0) return a >= q->t;
    if (q->kind == 1) return a >= q->t && ((long)floor(a * 3.7)) % 3 != 1;
    return 0;
}

static int oracle_test(void *user, double a, int slot, int *pass, uf_error *err) {
    (void)err, (void)slot;
    oracle *q = user;
    for (int i = 0; i < q->calls; i++)
        if (q->seen[i] == a) q->distinct = 0; /* a repeat */
    if (q->calls < 256) q->seen[q->calls] = a;
    q->calls++;
    *pass = oracle_pass(q, a);
    return 0;
}

/* The reference loop, written out as the spec gives it (one test per iteration, plus the
 * final wrap): returns the number of wraps it makes. */
static int reference_loop(const oracle *q, double amin, double amax, double tol, double *lo_, double *hi_, double *a_) {
    double lo = amin, hi = amax, a_last = hi;
    int wraps = 0;
    while (fabs(hi - lo) > tol) {
        double a = hi;
        wraps++;
        if (oracle_pass(q, a)) {
            hi = fmax((lo + hi) / 2, amin);
            a_last = a;
        } else {
            lo = a;
            hi = a_last;
        }
    }
    *lo_ = lo, *hi_ = hi, *a_ = a_last;
    return wraps + 1;
}

static void bisection_should_follow_the_reference_interval_arithmetic_with_one_test_per_alpha(void) {
    const int kinds[] = {0, 0, 1, 1, 0};
    const double ts[] = {1.7, 55.0, 3.3, 20.0, 0.5};
    for (int c = 0; c < 5; c++) {
        oracle q = {kinds[c], ts[c], 0, 1, {0}};
        double amin = 1.4, amax = 240.0, tol = 1e-3, lo, hi, a;
        geo_alpha_search s;
        uf_error err = {0};
        CHECK_OK(geo_alpha_bisect(amin, amax, tol, 0, oracle_test, &q, &s, &err), &err);
        int ref_wraps = reference_loop(&q, amin, amax, tol, &lo, &hi, &a);
        CHECK(s.lo == lo && s.hi == hi && s.alpha_used == a);
        CHECK_INT(s.n_tests + 1, ref_wraps);  /* the reference: one wrap per test + the final one */
        CHECK_INT(s.n_wraps, q.calls);
        CHECK(q.distinct);                    /* no alpha wrapped twice */
        CHECK(s.n_wraps <= s.n_tests);
        CHECK(s.n_tests - s.n_wraps <= s.n_failures); /* only a failure causes a re-test */
        CHECK(hi - lo <= tol);
        CHECK(lo >= amin);
        CHECK(a >= hi && a <= hi + tol);
        CHECK(oracle_pass(&q, a));
        if (s.n_failures == 0) CHECK(lo == amin);
    }
}

static void bisection_should_return_the_upper_bound_when_the_first_test_fails(void) {
    oracle q = {2, 0, 0, 1, {0}};
    geo_alpha_search s;
    uf_error err = {0};
    CHECK_OK(geo_alpha_bisect(1.0, 100.0, 0.1, 0, oracle_test, &q, &s, &err), &err);
    CHECK(s.lo == 100.0 && s.hi == 100.0 && s.alpha_used == 100.0);
    CHECK_INT(s.n_tests, 1);
    CHECK_INT(s.n_wraps, 1);
    CHECK_INT(s.n_failures, 1);
    CHECK(geo_alpha_bisect(1.0, 100.0, 0.0, 0, oracle_test, &q, &s, &err) == UF_EINVAL);
}

/* The speculative search's test: a pure oracle that remembers which alpha each slot holds
 * (slots are distinct between the two concurrent calls, so no race) and counts its calls. */
typedef struct spec_oracle {
    oracle q;
    double slot_alpha[GEO_ALPHA_SLOTS];
    int calls;
} spec_oracle;

static int spec_oracle_test(void *user, double a, int slot, int *pass, uf_error *err) {
    (void)err;
    spec_oracle *o = user;
    o->slot_alpha[slot] = a;
#ifdef _OPENMP
#pragma omp atomic
#endif
    o->calls++;
    *pass = oracle_pass(&o->q, a);
    return 0;
}

static int set_threads(int n) {
#ifdef _OPENMP
    int before = omp_get_max_threads();
    omp_set_num_threads(n);
    return before;
#else
    (void)n;
    return 1;
#endif
}

static void bisection_with_speculation_should_be_the_serial_loop_step_for_step(void) {
    const int kinds[] = {0, 0, 1, 1, 0, 2};
    const double ts[] = {1.7, 55.0, 3.3, 20.0, 0.5, 0};
    int before = set_threads(2), spec_total = 0;
    for (int c = 0; c < 6; c++) {
        oracle q = {kinds[c], ts[c], 0, 1, {0}};
        spec_oracle o = {{kinds[c], ts[c], 0, 1, {0}}, {0}, 0};
        double amin = 1.4, amax = 240.0, tol = 1e-3;
        geo_alpha_search s0, s1;
        uf_error err = {0};
        CHECK_OK(geo_alpha_bisect(amin, amax, tol, 0, oracle_test, &q, &s0, &err), &err);
        CHECK_OK(geo_alpha_bisect(amin, amax, tol, 1, spec_oracle_test, &o, &s1, &err), &err);
        CHECK(s1.lo == s0.lo && s1.hi == s0.hi && s1.alpha_used == s0.alpha_used);
        CHECK_INT(s1.n_tests, s0.n_tests);
        CHECK_INT(s1.n_wraps, s0.n_wraps);
        CHECK_INT(s1.n_failures, s0.n_failures);
        CHECK_INT(s0.n_speculative, 0);
        CHECK_INT(o.calls, s1.n_wraps + s1.n_speculative);
        /* the slot it names holds the test at alpha_used */
        CHECK(s1.used_slot >= 0 && s1.used_slot < GEO_ALPHA_SLOTS);
        if (s1.used_slot >= 0) CHECK(o.slot_alpha[s1.used_slot] == s1.alpha_used);
        spec_total += s1.n_speculative;
    }
#ifdef _OPENMP
    CHECK(spec_total > 0); /* with two threads some tests ran ahead of the loop */
#endif
    set_threads(before);
}

/* ---- the alpha search on CGAL wraps ---- */

static void alphawrap_should_close_a_narrow_tunnel_at_about_twice_the_edge_length(void) {
    geo_mesh in, out;
    make_ball(16, 1, 1.1, &in);
    CHECK_INT(euler_of(&in), 0);
    geo_mesh_init(&out);
    geo_alphawrap_info info;
    uf_error err = {0};
    double ell = geo_avg_edge_length(in.V, in.F, in.nf), amin = 2 * ell, tol = 0.02;
    CHECK_OK(geo_alphawrap_genus0(in.V, in.nv, amin, 0.15 * 32 * 32, 0.1, tol, NULL, NULL, &out, &info, &err), &err);
    const geo_alpha_search *s = &info.search;
    CHECK(s->hi - s->lo <= tol);
    CHECK(s->lo >= amin);
    CHECK(s->alpha_used >= s->hi && s->alpha_used <= s->hi + tol);
    CHECK(s->n_wraps <= s->n_tests && s->n_tests - s->n_wraps <= s->n_failures);
    CHECK_INT(info.euler_raw, 2);
    CHECK_INT(info.euler, 2);
    CHECK_INT(euler_of(&out), 2);
    CHECK(closed_outward(&out));
    /* the tunnel (radius 1.1 < 2·ℓ̄) is closed at the lowest alpha tried: no failure */
    CHECK(ell > 0.55);
    CHECK_INT(s->n_failures, 0);
    CHECK(s->lo == amin);
    /* every 7th input vertex is strictly inside */
    int outside = 0;
    for (int i = 0; i < in.nv; i += 7) outside += fabs(winding(&out, in.V + 3 * (size_t)i) - 1) > 1e-6;
    CHECK_INT(outside, 0);
    geo_mesh_free(&in), geo_mesh_free(&out);
}

static void alphawrap_should_retest_the_last_good_alpha_from_memory_after_a_failure(void) {
    geo_mesh in, out;
    make_ball(16, 1, 3.5, &in); /* a tunnel wider than 2·ℓ̄: small alphas carve through it */
    geo_mesh_init(&out);
    geo_alphawrap_info info;
    uf_error err = {0};
    double amin = 2 * geo_avg_edge_length(in.V, in.F, in.nf), tol = 0.05;
    CHECK_OK(geo_alphawrap_genus0(in.V, in.nv, amin, 0.15 * 32 * 32, 0.1, tol, NULL, NULL, &out, &info, &err), &err);
    const geo_alpha_search *s = &info.search;
    CHECK(s->n_failures > 0);
    CHECK(s->lo > amin);                 /* lo moved up to a failed alpha */
    CHECK(s->lo < 3.5 && s->hi > 3.5 - 1.0); /* around the tunnel's radius */
    CHECK(s->hi - s->lo <= tol);
    CHECK(s->alpha_used >= s->hi && s->alpha_used <= s->hi + tol);
    /* every failure but one at the very end is followed by a re-test answered from memory */
    CHECK(s->n_tests - s->n_wraps >= s->n_failures - 1 && s->n_tests - s->n_wraps <= s->n_failures);
    CHECK_INT(info.euler_raw, 2);
    CHECK_INT(euler_of(&out), 2);
    CHECK(closed_outward(&out));
    if (getenv("SHRINKWRAP_TEST_VERBOSE"))
        printf("wide tunnel: [%g, %g] used %g, %d wraps / %d tests / %d failures\n", s->lo, s->hi, s->alpha_used,
               s->n_wraps, s->n_tests, s->n_failures);
    geo_mesh_free(&in), geo_mesh_free(&out);
}

static void alphawrap_should_give_the_same_wrap_with_one_and_two_threads(void) {
    geo_mesh in, out[2];
    make_ball(16, 1, 3.5, &in); /* failures, re-tests and speculation all happen */
    geo_alphawrap_info info[2];
    uf_error err = {0};
    double amin = 2 * geo_avg_edge_length(in.V, in.F, in.nf), tol = 0.05;
    for (int t = 0; t < 2; t++) {
        int before = set_threads(t + 1);
        geo_mesh_init(&out[t]);
        CHECK_OK(geo_alphawrap_genus0(in.V, in.nv, amin, 0.15 * 32 * 32, 0.1, tol, NULL, NULL, &out[t], &info[t], &err),
                 &err);
        set_threads(before);
    }
    CHECK(info[0].search.lo == info[1].search.lo && info[0].search.hi == info[1].search.hi);
    CHECK(info[0].search.alpha_used == info[1].search.alpha_used);
    CHECK_INT(info[0].search.n_wraps, info[1].search.n_wraps);
    CHECK_INT(info[0].search.n_speculative, 0);
    CHECK_INT((int)info[0].euler_raw, (int)info[1].euler_raw);
    CHECK_INT(out[0].nv, out[1].nv);
    CHECK_INT(out[0].nf, out[1].nf);
    if (out[0].nv == out[1].nv && out[0].nf == out[1].nf) {
        CHECK(!memcmp(out[0].V, out[1].V, sizeof *out[0].V * 3 * (size_t)out[0].nv));
        CHECK(!memcmp(out[0].F, out[1].F, sizeof *out[0].F * 3 * (size_t)out[0].nf));
    }
    geo_mesh_free(&in), geo_mesh_free(&out[0]), geo_mesh_free(&out[1]);
}

/* ---- whole runs ---- */

/* SHRINKWRAP_TEST_VERBOSE=1 prints each run's figures */
static void show(const char *what, const geo_shrinkwrap_result *r) {
    if (!getenv("SHRINKWRAP_TEST_VERBOSE")) return;
    printf("%s: alpha [%g, %g] used %.6g (start [%g, %g]), %d wraps / %d tests / %d failures, genus0 nv %d chi %lld\n",
           what, r->alpha_lo, r->alpha_hi, r->alpha_used, r->alpha_min, r->alpha_max, r->n_wraps, r->n_tests,
           r->n_failures, r->genus0.nv, r->genus0_euler);
    for (int k = 0; k < r->n; k++)
        printf("  %d: chamfer %.6f euler %lld lr %g nv %d\n", k, r->chamfer[k], r->euler[k], r->lr[k], r->iter[k].nv);
    printf("  best %d; grid %zux%zux%zu; t voxelize %.2f alpha %.2f field %.2f solve %.2f remesh %.2f chamfer %.2f\n",
           r->best, r->vol_dims[0], r->vol_dims[1], r->vol_dims[2], r->t_voxelize, r->t_alpha, r->t_field, r->t_solve,
           r->t_remesh, r->t_chamfer);
}

static void check_run(const geo_mesh *in, const geo_shrinkwrap_result *r, const geo_shrinkwrap_opts *o) {
    show("run", r);
    int E = o->total_shrinkwrap_iters / o->remesh_iters;
    CHECK_INT(r->n, E + 1);
    CHECK(r->genus0_reached);
    CHECK_INT(r->genus0_euler, 2);
    CHECK_INT(euler_of(&r->genus0), 2);
    CHECK(closed_outward(&r->genus0));
    /* entry 0 = the wrap subdivided until ≥ min_size: nv → 4 nv − 6 per round on genus 0 */
    long long nv = r->genus0.nv;
    while (nv < o->min_size) nv = 4 * nv - 6;
    CHECK_INT(r->iter[0].nv, nv);
    CHECK(r->lr[0] == 0 && r->lr[1] == 1);
    for (int k = 0; k < r->n; k++) {
        CHECK(isfinite(r->chamfer[k]) && r->chamfer[k] > 0);
        CHECK_INT(r->euler[k], euler_of(&r->iter[k]));
        if (r->euler[k] == 2) CHECK(closed_outward(&r->iter[k]));
        if (k >= 1 && k + 1 < r->n)
            CHECK(r->lr[k + 1] == geo_shrinkwrap_next_lr(r->lr[k], r->chamfer[k - 1], r->chamfer[k], o->decay_rate, o->min_lr));
    }
    /* best = numpy argmin */
    int b = 0;
    for (int k = 1; k < r->n; k++)
        if (r->chamfer[k] < r->chamfer[b]) b = k;
    CHECK_INT(r->best, b);
    /* last = the last iterate, in the input's coordinates (within the input's box ± the
     * binary's margin) */
    CHECK_INT(r->last.nv, r->iter[r->n - 1].nv);
    CHECK(!memcmp(r->last.V, r->iter[r->n - 1].V, 3 * (size_t)r->last.nv * sizeof(double)));
    CHECK_INT(r->watertight.nv, in->nv);
    /* the chamfer of the subdivided wrap against the input: wrap vertices lie within offset of
     * the points, midpoints at most half an edge (< alpha_used) further; input points lie
     * within offset + alpha_used of the wrap except inside the closed tunnels, whose share
     * of the surface (2π r_t·2R / 4πR² ≈ 15 % for r_t = 1.1, R = 16, two tunnels) times a
     * mean depth ≤ R/2 adds ≤ 1.2 voxel: chamfer[0] < 2(offset + alpha_used) + 1.2 */
    CHECK(r->chamfer[0] < 2 * (o->genus0_offset + r->alpha_used) + 1.2);
    CHECK(r->chamfer[r->best] <= r->chamfer[0]);
    CHECK(r->t_voxelize > 0 && r->t_alpha > 0 && r->t_field > 0 && r->t_solve > 0 && r->t_chamfer > 0);
}

static void shrinkwrap_should_return_genus0_iterates_for_a_ball_with_one_tunnel(void) {
    geo_mesh in;
    make_ball(16, 1, 1.1, &in);
    geo_shrinkwrap_opts o;
    test_opts(&o);
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    uf_error err = {0};
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &r, &err), &err);
    if (r.n) check_run(&in, &r, &o);
    /* §10.1.6: the tight wrap is far better than the attracted iterates, which oscillate
     * about the dilated binary's boundary */
    CHECK(r.chamfer[0] < 1.5);
    CHECK_INT(r.best, 0);
    /* the active contour's shifted 1-ring solve ran every epoch; the direct 2-ring one gives
     * the same pick, Euler numbers and (two epochs: little room for round-off to grow)
     * chamfers to 1e-9 */
    CHECK_INT(r.n_shifted, 2);
    CHECK_INT(r.n_direct, 0);
    geo_shrinkwrap_result d;
    geo_shrinkwrap_result_init(&d);
    o.direct_solve = 1;
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &d, &err), &err);
    CHECK_INT(d.n_direct, 2);
    CHECK_INT(d.n, r.n);
    CHECK_INT(d.best, r.best);
    for (int k = 0; k < r.n && k < d.n; k++) {
        CHECK_INT(d.euler[k], r.euler[k]);
        CHECK_NEAR(d.chamfer[k], r.chamfer[k], 1e-9 * r.chamfer[k]);
    }
    geo_shrinkwrap_result_free(&d);
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&in);
}

static void shrinkwrap_should_return_genus0_iterates_for_a_ball_with_two_tunnels(void) {
    geo_mesh in;
    make_ball(16, 2, 1.1, &in);
    CHECK_INT(euler_of(&in), -2);
    geo_shrinkwrap_opts o;
    test_opts(&o);
    o.keep_all_meshes = 0, o.min_size = 2000;
    geo_shrinkwrap_result r, all;
    geo_shrinkwrap_result_init(&r), geo_shrinkwrap_result_init(&all);
    uf_error err = {0};
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &r, &err), &err);
    CHECK_INT(r.n, 3);
    /* one subdivision of a closed genus-0 mesh: V + E = 4V − 6 */
    CHECK(r.genus0.nv < 2000 && 4 * r.genus0.nv - 6 >= 2000);
    if (r.n) CHECK_INT(r.iter[0].nv, 4 * r.genus0.nv - 6);
    for (int k = 0; k < r.n; k++) CHECK((r.iter[k].nv > 0) == (k == 0 || k == r.best || k == r.n - 1));
    /* the kept entries and every number are those of a keep-all run */
    o.keep_all_meshes = 1;
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &all, &err), &err);
    if (all.n == r.n && r.n) {
        check_run(&in, &all, &o);
        CHECK(!memcmp(r.chamfer, all.chamfer, (size_t)r.n * sizeof *r.chamfer));
        CHECK(!memcmp(r.euler, all.euler, (size_t)r.n * sizeof *r.euler));
        for (int k = 0; k < r.n; k++)
            if (r.iter[k].nv) {
                CHECK_INT(r.iter[k].nv, all.iter[k].nv);
                CHECK(!memcmp(r.iter[k].V, all.iter[k].V, 3 * (size_t)r.iter[k].nv * sizeof(double)));
            }
    }
    geo_shrinkwrap_result_free(&r), geo_shrinkwrap_result_free(&all);
    geo_mesh_free(&in);
}

static void shrinkwrap_of_a_sphere_should_run_and_stay_genus0_and_repeat_byte_for_byte(void) {
    geo_mesh in;
    make_sphere(4, 16, 22.3, &in);
    geo_shrinkwrap_opts o;
    test_opts(&o);
    geo_shrinkwrap_result a, b;
    geo_shrinkwrap_result_init(&a), geo_shrinkwrap_result_init(&b);
    uf_error err = {0};
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &a, &err), &err);
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &b, &err), &err);
    if (a.n == 3 && b.n == 3) {
        check_run(&in, &a, &o);
        for (int k = 0; k < a.n; k++) CHECK_INT(a.euler[k], 2);
        CHECK(!memcmp(a.chamfer, b.chamfer, 3 * sizeof *a.chamfer));
        CHECK(a.alpha_used == b.alpha_used && a.n_wraps == b.n_wraps);
        for (int k = 0; k < a.n; k++) {
            CHECK_INT(a.iter[k].nv, b.iter[k].nv);
            CHECK_INT(a.iter[k].nf, b.iter[k].nf);
            if (a.iter[k].nv == b.iter[k].nv && a.iter[k].nf == b.iter[k].nf) {
                CHECK(!memcmp(a.iter[k].V, b.iter[k].V, 3 * (size_t)a.iter[k].nv * sizeof(double)));
                CHECK(!memcmp(a.iter[k].F, b.iter[k].F, 3 * (size_t)a.iter[k].nf * sizeof(int32_t)));
            }
        }
    }
    geo_shrinkwrap_result_free(&a), geo_shrinkwrap_result_free(&b);
    geo_mesh_free(&in);
}

static void attract_should_pull_an_enlarged_sphere_towards_its_reference(void) {
    geo_mesh ref, in;
    make_sphere(4, 16, 22.3, &ref);
    make_sphere(3, 19, 22.3, &in); /* 3 voxels outside, coarser */
    geo_shrinkwrap_opts o;
    test_opts(&o);
    o.voxelize_dilate_ksize = 2, o.decay_rate = 1.0, o.min_size = 3000;
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    uf_error err = {0};
    CHECK_OK(geo_attract_surface_mesh(&in, &ref, &o, &r, &err), &err);
    show("attract", &r);
    CHECK_INT(r.n, 3);
    if (r.n == 3) {
        /* entry 0 is the input itself (no subdivision), measured against ref */
        CHECK_INT(r.iter[0].nv, in.nv);
        /* every vertex pair is ≥ 3 apart (the radial gap), and < 3 + an edge of `in` */
        CHECK(r.chamfer[0] >= 6 - 1e-9 && r.chamfer[0] < 2 * (3 + 3.5));
        CHECK(r.best > 0 && r.chamfer[r.best] < 0.5 * r.chamfer[0]);
        for (int k = 0; k < r.n; k++) CHECK(r.lr[k] == (k ? 1.0 : 0.0));
        CHECK(r.iter[2].nv >= 3000);
        CHECK_INT(r.genus0.nv, in.nv);
        CHECK_INT(r.watertight.nv, ref.nv);
        for (int k = 0; k < r.n; k++)
            if (r.euler[k] == 2) CHECK(closed_outward(&r.iter[k]));
    }
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&ref), geo_mesh_free(&in);
}

static void shrinkwrap_should_flag_a_wrap_that_is_not_genus0_and_carry_on(void) {
    geo_mesh in;
    make_ball(16, 1, 3.5, &in);
    geo_shrinkwrap_opts o;
    test_opts(&o);
    o.genus0_alpha_frac = 0.002; /* upper bound ≈ 2 < the tunnel's radius: the first test fails */
    o.total_shrinkwrap_iters = 10, o.min_size = 2000;
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    uf_error err = {0};
    CHECK_OK(geo_shrinkwrap_genus0_basic(&in, &o, &r, &err), &err);
    show("not genus 0", &r);
    CHECK(!r.genus0_reached);
    CHECK_INT(r.n_tests, 1);
    CHECK_INT(r.n_wraps, 1);
    CHECK(r.alpha_lo == r.alpha_max && r.alpha_hi == r.alpha_max && r.alpha_used == r.alpha_max);
    CHECK_INT(r.genus0_euler, 0);
    CHECK_INT(euler_of(&r.genus0), 0);
    CHECK_INT(r.n, 2);
    if (r.n == 2) CHECK_INT(r.euler[0], 0);
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&in);
}

static void shrinkwrap_should_reject_unsupported_options(void) {
    geo_mesh in;
    make_sphere(2, 10, 15, &in);
    geo_shrinkwrap_opts o;
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    uf_error err = {0};
    test_opts(&o);
    o.upsample = 2;
    CHECK(geo_shrinkwrap_genus0_basic(&in, &o, &r, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "'upsample' 2") != NULL);
    test_opts(&o);
    o.remesh_iters = 0;
    uf_error_clear(&err);
    CHECK(geo_shrinkwrap_genus0_basic(&in, &o, &r, &err) == UF_EINVAL);
    test_opts(&o);
    o.decay_rate = 0;
    uf_error_clear(&err);
    CHECK(geo_attract_surface_mesh(&in, &in, &o, &r, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "'decay_rate'") != NULL);
    geo_mesh empty;
    geo_mesh_init(&empty);
    test_opts(&o);
    uf_error_clear(&err);
    CHECK(geo_shrinkwrap_genus0_basic(&empty, &o, &r, &err) == UF_EINVAL);
    CHECK_INT(r.n, 0);
    geo_shrinkwrap_result_free(&r);
    geo_shrinkwrap_result_free(NULL);
    geo_mesh_free(&in);
}

int main(void) {
    UF_RUN(lr_should_decay_on_a_worse_chamfer_and_restart_at_one_below_min_lr);
    UF_RUN(lr_should_stay_constant_with_decay_one);
    UF_RUN(bisection_should_follow_the_reference_interval_arithmetic_with_one_test_per_alpha);
    UF_RUN(bisection_should_return_the_upper_bound_when_the_first_test_fails);
    UF_RUN(bisection_with_speculation_should_be_the_serial_loop_step_for_step);
    UF_RUN(shrinkwrap_should_reject_unsupported_options);
    UF_RUN(alphawrap_should_close_a_narrow_tunnel_at_about_twice_the_edge_length);
    UF_RUN(alphawrap_should_retest_the_last_good_alpha_from_memory_after_a_failure);
    UF_RUN(alphawrap_should_give_the_same_wrap_with_one_and_two_threads);
    UF_RUN(shrinkwrap_should_return_genus0_iterates_for_a_ball_with_one_tunnel);
    UF_RUN(shrinkwrap_should_return_genus0_iterates_for_a_ball_with_two_tunnels);
    UF_RUN(shrinkwrap_of_a_sphere_should_run_and_stay_genus0_and_repeat_byte_for_byte);
    UF_RUN(shrinkwrap_should_flag_a_wrap_that_is_not_genus0_and_carry_on);
    UF_RUN(attract_should_pull_an_enlarged_sphere_towards_its_reference);
    return uf_test_done();
}
