/* stages/core/shrinkwrap/alphawrap_genus0.c: the genus-0 alpha wrap — the reference's top-down alpha
 * bisection with each alpha wrapped once, and the largest watertight component.
 *
 * The search keeps every (alpha, pass) it has seen, so that the reference's re-tests of
 * the last good alpha cost nothing.  The wraps live in GEO_ALPHA_SLOTS slots: the one at
 * the latest good alpha (the final pick) and the (at most two) being made.
 *
 * Speculation (two threads): the loop's next alpha depends only on the current test's
 * outcome, so while a = hi is tested, b = max((lo + a)/2, alpha_min) — the next test if a
 * passes — is tested alongside.  If a passes the next round finds b in memory; if a fails,
 * every later alpha lies above lo = a > b and b is never asked for.  The loop itself runs
 * unchanged on the remembered outcomes, so it is the serial loop, step for step.
 */
#include "stages/core/shrinkwrap/alphawrap_genus0.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/cgal/cgal_shim.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"

enum { MAX_TESTS = 4096 };

typedef struct memo {
    double a;
    int pass, slot, used; /* slot: where its wrap is (−1: handed on); used: the loop asked for it */
} memo;

static int find(const memo *m, int n, double a) {
    for (int i = 0; i < n; i++)
        if (m[i].a == a) return i;
    return -1;
}

/* A slot not holding entry `keep`'s result and other than `other`; its old entry loses it. */
static int take_slot(int owner[GEO_ALPHA_SLOTS], memo *m, int keep, int other) {
    for (int j = 0; j < GEO_ALPHA_SLOTS; j++) {
        if (j == other || (keep >= 0 && owner[j] == keep)) continue;
        if (owner[j] >= 0) m[owner[j]].slot = -1;
        owner[j] = -1;
        return j;
    }
    return -1; /* unreachable: 3 slots, at most 2 excluded */
}

/* The tests at a (into *ka) and, when b > 0, at b (kept only when it succeeded). */
static int run_tests(double a, double b, geo_alpha_test_fn test, void *user, memo *seen, int *nseen,
                     int owner[GEO_ALPHA_SLOTS], int keep, int *ka, geo_alpha_search *s, uf_error *err) {
    int spec = b > 0;
    s->n_rounds++;
    int sa = take_slot(owner, seen, keep, -1), sb = spec ? take_slot(owner, seen, keep, sa) : -1;
    int pa = 0, pb = 0, ra = 0, rb = 0;
    uf_error eb;
    uf_error_clear(&eb);
#ifdef _OPENMP
#pragma omp parallel sections num_threads(2) if (spec)
#endif
    {
#ifdef _OPENMP
#pragma omp section
#endif
        ra = test(user, a, sa, &pa, err);
#ifdef _OPENMP
#pragma omp section
#endif
        if (spec) rb = test(user, b, sb, &pb, &eb);
    }
    if (spec) {
        if (rb) s->n_speculative++; /* a call that leaves no entry behind */
        else owner[sb] = *nseen, seen[(*nseen)++] = (memo){b, pb ? 1 : 0, sb, 0};
    }
    if (ra) return ra;
    *ka = *nseen;
    owner[sa] = *nseen, seen[(*nseen)++] = (memo){a, pa ? 1 : 0, sa, 0};
    return 0;
}

/* The loop of the header, verbatim; test() is consulted only for alphas not seen before. */
int geo_alpha_bisect(double alpha_min, double alpha_max, double tol, int speculate, geo_alpha_test_fn test,
                     void *user, geo_alpha_search *s, uf_error *err) {
    memset(s, 0, sizeof *s);
    s->used_slot = -1;
    if (!(tol > 0) || !isfinite(tol))
        return UF_ERR(err, UF_EINVAL, NULL, "the alpha search tolerance must be > 0, got '%g'", tol);
    if (!isfinite(alpha_min) || !isfinite(alpha_max) || !(alpha_min > 0) || !(alpha_max > 0))
        return UF_ERR(err, UF_EINVAL, NULL, "the alpha interval [%g, %g] must be finite and positive", alpha_min,
                      alpha_max);
    memo *seen = malloc((2 * MAX_TESTS + 2) * sizeof *seen);
    if (!seen) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the alpha search");
    int nseen = 0, owner[GEO_ALPHA_SLOTS] = {-1, -1, -1}, two = 0;
#ifdef _OPENMP
    two = speculate && omp_get_max_threads() >= 2;
#else
    (void)speculate;
#endif
    double lo = alpha_min, hi = alpha_max, a_last = hi;
    int rc = 0;
    while (fabs(hi - lo) > tol) {
        if (s->n_tests == MAX_TESTS) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "the alpha search did not narrow to '%g' in %d tests: use a larger tolerance",
                        tol, MAX_TESTS);
            break;
        }
        double a = hi;
        int k = find(seen, nseen, a);
        if (k < 0) {
            double b = fmax((lo + a) / 2, alpha_min); /* the next test if a passes */
            int spec = two && fabs(b - lo) > tol && b != a && find(seen, nseen, b) < 0;
            rc = run_tests(a, spec ? b : -1.0, test, user, seen, &nseen, owner, find(seen, nseen, a_last), &k, s, err);
            if (rc) break;
        }
        if (!seen[k].used) seen[k].used = 1, s->n_wraps++;
        s->n_tests++;
        if (seen[k].pass) {
            hi = fmax((lo + hi) / 2, alpha_min);
            a_last = a;
        } else {
            s->n_failures++;
            lo = a;
            hi = a_last;
        }
    }
    if (!rc) {
        int k = find(seen, nseen, a_last);
        s->used_slot = k >= 0 ? seen[k].slot : -1;
    }
    /* calls beyond the serial loop's: the entries it never asked for (and failed ones) */
    for (int i = 0; i < nseen; i++) s->n_speculative += !seen[i].used;
    free(seen);
    s->lo = lo, s->hi = hi, s->alpha_used = a_last;
    return rc;
}

/* ---- the CGAL test: wrap, Euler number of the whole raw output ---- */

typedef struct wrap_state {
    const double *P;
    int n;
    double offset;
    int (*cancelled)(void *user);
    void *user;
    geo_mesh mesh[GEO_ALPHA_SLOTS]; /* the wrap each slot holds */
    long long euler[GEO_ALPHA_SLOTS];
} wrap_state;

static int wrap_at(const double *P, int n, double alpha, double offset, geo_mesh *out, long long *euler,
                   uf_error *err) {
    geo_mesh_free(out);
    int rc = geo_cgal_alpha_wrap_points(P, n, alpha, offset, &out->V, &out->nv, &out->F, &out->nf, err);
    if (!rc && out->nf == 0) rc = UF_ERR(err, UF_ENUMERIC, NULL, "the alpha wrap at alpha '%g' is empty", alpha);
    if (!rc) rc = geo_euler_number(out->F, out->nf, out->nv, euler, err);
    if (rc) geo_mesh_free(out);
    return rc;
}

/* Thread-safe for distinct slots: it writes only w->mesh[slot] and w->euler[slot]. */
static int wrap_test(void *user, double alpha, int slot, int *pass, uf_error *err) {
    wrap_state *w = user;
    geo_mesh_free(&w->mesh[slot]);
    if (w->cancelled && w->cancelled(w->user)) return UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
    int rc = wrap_at(w->P, w->n, alpha, w->offset, &w->mesh[slot], &w->euler[slot], err);
    if (rc) return rc;
    *pass = w->euler[slot] == 2;
    return 0;
}

int geo_alphawrap_genus0(const double *P, int n, double alpha_min, double alpha_max, double offset, double tol,
                         int (*cancelled)(void *user), void *user, geo_mesh *out, geo_alphawrap_info *info,
                         uf_error *err) {
    memset(info, 0, sizeof *info);
    wrap_state w = {P, n, offset, cancelled, user, {{0}}, {0}};
    for (int j = 0; j < GEO_ALPHA_SLOTS; j++) geo_mesh_init(&w.mesh[j]);
    int rc = geo_alpha_bisect(alpha_min, alpha_max, tol, 1, wrap_test, &w, &info->search, err);
    const geo_mesh *pick = NULL;
    if (!rc) {
        int j = info->search.used_slot;
        if (j >= 0 && w.mesh[j].nf) {
            pick = &w.mesh[j], info->euler_raw = w.euler[j];
        } else { /* the loop never ran: the reference's final wrap is the only one */
            rc = wrap_at(P, n, info->search.alpha_used, offset, &w.mesh[0], &info->euler_raw, err);
            info->search.n_wraps++;
            pick = &w.mesh[0];
        }
    }
    if (!rc) rc = geo_mesh_largest_watertight(pick, out, &info->n_components, &info->n_watertight, err);
    if (!rc) rc = geo_euler_number(out->F, out->nf, out->nv, &info->euler, err);
    for (int j = 0; j < GEO_ALPHA_SLOTS; j++) geo_mesh_free(&w.mesh[j]);
    if (rc) geo_mesh_free(out);
    return rc;
}

int geo_alphawrap_once(const double *P, int n, double alpha, double offset, geo_mesh *out, geo_alphawrap_info *info,
                       uf_error *err) {
    memset(info, 0, sizeof *info);
    info->search.lo = info->search.hi = info->search.alpha_used = alpha;
    info->search.n_wraps = 1;
    int rc = wrap_at(P, n, alpha, offset, out, &info->euler_raw, err);
    int32_t *label = rc ? NULL : malloc((size_t)out->nf * sizeof *label);
    if (!rc && !label) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the components");
    if (!rc) rc = geo_face_components(out->F, out->nf, label, &info->n_components, err);
    free(label);
    if (rc) geo_mesh_free(out);
    info->euler = info->euler_raw;
    return rc;
}

int geo_alphawrap_watertight(const geo_mesh *m, double fraction, geo_mesh *out, double *h, uf_error *err) {
    if (!(fraction > 0) || !isfinite(fraction) || m->nf == 0)
        return UF_ERR(err, UF_EINVAL, NULL, "'watertight_fraction' must be > 0, got '%g'", fraction);
    double *A2 = malloc((size_t)m->nf * sizeof *A2), area = 0;
    if (!A2) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the face areas");
    geo_doublearea(m->V, m->F, m->nf, A2);
    for (int i = 0; i < m->nf; i++) area += A2[i] / 2;
    free(A2);
    double leaf = sqrt(area / (fraction * m->nf));
    if (!(leaf > 0) || !isfinite(leaf))
        return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no area: it cannot be made watertight");
    geo_mesh raw;
    geo_mesh_init(&raw);
    long long chi = 0;
    int rc = wrap_at(m->V, m->nv, leaf, leaf / 2, &raw, &chi, err);
    if (!rc) rc = geo_mesh_largest_watertight(&raw, out, NULL, NULL, err);
    geo_mesh_free(&raw);
    if (h) *h = leaf;
    return rc;
}
