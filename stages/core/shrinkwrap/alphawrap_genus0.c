/* stages/core/shrinkwrap/alphawrap_genus0.c: the genus-0 alpha wrap — the reference's top-down alpha
 * bisection with each alpha wrapped once, and the largest watertight component.
 *
 * The search keeps every (alpha, pass) it has seen, so that the reference's re-tests of
 * the last good alpha cost nothing; the CGAL test keeps two wraps alive (the latest good
 * one and the latest one), which is all the final pick can ask for (alphawrap_genus0.h).
 */
#include "stages/core/shrinkwrap/alphawrap_genus0.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"

enum { MAX_TESTS = 4096 };

/* The loop of the header, verbatim; test() is consulted only for alphas not seen before. */
int geo_alpha_bisect(double alpha_min, double alpha_max, double tol, geo_alpha_test_fn test, void *user,
                     geo_alpha_search *s, uf_error *err) {
    memset(s, 0, sizeof *s);
    if (!(tol > 0) || !isfinite(tol))
        return UF_ERR(err, UF_EINVAL, NULL, "the alpha search tolerance must be > 0, got '%g'", tol);
    if (!isfinite(alpha_min) || !isfinite(alpha_max) || !(alpha_min > 0) || !(alpha_max > 0))
        return UF_ERR(err, UF_EINVAL, NULL, "the alpha interval [%g, %g] must be finite and positive", alpha_min,
                      alpha_max);
    double *seen = malloc(2 * MAX_TESTS * sizeof *seen); /* (alpha, pass) pairs */
    if (!seen) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the alpha search");
    double lo = alpha_min, hi = alpha_max, a_last = hi;
    int rc = 0;
    while (fabs(hi - lo) > tol) {
        if (s->n_tests == MAX_TESTS) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "the alpha search did not narrow to '%g' in %d tests: use a larger tolerance",
                        tol, MAX_TESTS);
            break;
        }
        double a = hi;
        int pass = -1;
        for (int i = 0; i < s->n_wraps && pass < 0; i++)
            if (seen[2 * i] == a) pass = (int)seen[2 * i + 1];
        if (pass < 0) {
            if ((rc = test(user, a, &pass, err)) != 0) break;
            seen[2 * s->n_wraps] = a, seen[2 * s->n_wraps + 1] = pass ? 1 : 0;
            s->n_wraps++;
        }
        s->n_tests++;
        if (pass) {
            hi = fmax((lo + hi) / 2, alpha_min);
            a_last = a;
        } else {
            s->n_failures++;
            lo = a;
            hi = a_last;
        }
    }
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
    geo_mesh good, last;   /* latest wrap with Euler 2, latest wrap */
    double good_alpha, last_alpha;
    long long good_euler, last_euler;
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

static int wrap_test(void *user, double alpha, int *pass, uf_error *err) {
    wrap_state *w = user;
    if (w->cancelled && w->cancelled(w->user)) return UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
    long long chi = 0;
    int rc = wrap_at(w->P, w->n, alpha, w->offset, &w->last, &chi, err);
    if (rc) return rc;
    w->last_alpha = alpha, w->last_euler = chi;
    *pass = chi == 2;
    if (*pass) {
        /* the new good wrap takes over `last`'s arrays */
        geo_mesh_free(&w->good);
        w->good = w->last;
        geo_mesh_init(&w->last);
        w->good_alpha = alpha, w->good_euler = chi;
        w->last_alpha = NAN;
    }
    return 0;
}

int geo_alphawrap_genus0(const double *P, int n, double alpha_min, double alpha_max, double offset, double tol,
                         int (*cancelled)(void *user), void *user, geo_mesh *out, geo_alphawrap_info *info,
                         uf_error *err) {
    memset(info, 0, sizeof *info);
    wrap_state w = {P, n, offset, cancelled, user, {0}, {0}, NAN, NAN, 0, 0};
    geo_mesh_init(&w.good), geo_mesh_init(&w.last);
    int rc = geo_alpha_bisect(alpha_min, alpha_max, tol, wrap_test, &w, &info->search, err);
    const geo_mesh *pick = NULL;
    if (!rc) {
        double a = info->search.alpha_used;
        if (w.good.nf && w.good_alpha == a) {
            pick = &w.good, info->euler_raw = w.good_euler;
        } else if (w.last.nf && w.last_alpha == a) {
            pick = &w.last, info->euler_raw = w.last_euler;
        } else { /* the loop never ran: the reference's final wrap is the only one */
            rc = wrap_at(P, n, a, offset, &w.last, &info->euler_raw, err);
            info->search.n_wraps++;
            pick = &w.last;
        }
    }
    if (!rc) rc = geo_mesh_largest_watertight(pick, out, &info->n_components, &info->n_watertight, err);
    if (!rc) rc = geo_euler_number(out->F, out->nf, out->nv, &info->euler, err);
    geo_mesh_free(&w.good), geo_mesh_free(&w.last);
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
