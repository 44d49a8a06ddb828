/* stages/core/topography/poisson.c: the torsion (Poisson) distance on the down-sampled S_ref
 * binary, on the unknowns only (see poisson.h).
 *
 * The padded grid (q+2 per axis) is numbered in C order; the unknowns keep that order, so a
 * node's six neighbours have ascending ids in the order −G1G2, −G2, −1, +1, +G2, +G1G2 and
 * a CSC column is written without sorting.
 */
#include "stages/core/topography/poisson.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/sparse/sparse.h"

geo_topo_poisson_opts geo_topo_poisson_opts_default(void) {
    return (geo_topo_poisson_opts){GEO_TOPO_POISSON_AUTO, 60000, 1e-13, 20000, 0, NULL, NULL};
}

typedef struct psystem {
    long n;          /* unknowns */
    int32_t *nb;     /* n×6 neighbour ids, −1 when not an unknown */
    double *rhs;     /* n */
    size_t *node;    /* n: padded-grid index of each unknown */
} psystem;

static void system_free(psystem *s) {
    free(s->nb), free(s->rhs), free(s->node);
}

/* Node classes of the padded grid: 0 background, 1 Ω, 2 pad layer; b: the right-hand side. */
static int classify(const uint8_t *Bd, const size_t q[3], const uint8_t *src, int fix, uint8_t *cls, uint8_t *b) {
    const size_t G1 = q[1] + 2, G2 = q[2] + 2, G0 = q[0] + 2;
    int touches = 0;
    for (size_t a = 0; a < G0; a++)
        for (size_t i = 0; i < G1; i++)
            for (size_t c = 0; c < G2; c++) {
                const size_t g = (a * G1 + i) * G2 + c;
                if (a == 0 || i == 0 || c == 0 || a == G0 - 1 || i == G1 - 1 || c == G2 - 1) {
                    cls[g] = 2;
                    continue;
                }
                const size_t e = ((a - 1) * q[1] + (i - 1)) * q[2] + (c - 1);
                cls[g] = Bd[e] != 0;
                if (cls[g] && (a == 1 || i == 1 || c == 1 || a == G0 - 2 || i == G1 - 2 || c == G2 - 2)) touches = 1;
            }
    memset(b, 0, G0 * G1 * G2);
    if (!src) {
        for (size_t g = 0; g < G0 * G1 * G2; g++) b[g] = cls[g] == 1;
        return touches;
    }
    const size_t off = fix ? 1 : 0;
    for (size_t a = 0; a < q[0]; a++)
        for (size_t i = 0; i < q[1]; i++)
            for (size_t c = 0; c < q[2]; c++)
                if (src[(a * q[1] + i) * q[2] + c]) b[((a + off) * G1 + (i + off)) * G2 + (c + off)] = 1;
    return touches;
}

static int build(const size_t q[3], const uint8_t *cls, const uint8_t *b, int with_pad, psystem *s, uf_error *err) {
    const size_t G1 = q[1] + 2, G2 = q[2] + 2, G0 = q[0] + 2, NG = G0 * G1 * G2;
    const ptrdiff_t step[6] = {-(ptrdiff_t)(G1 * G2), -(ptrdiff_t)G2, -1, 1, (ptrdiff_t)G2, (ptrdiff_t)(G1 * G2)};
    int32_t *id = malloc(sizeof *id * NG);
    if (!id) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the Poisson psystem");
    long n = 0;
    for (size_t g = 0; g < NG; g++) {
        const int unknown = cls[g] == 1 || (with_pad && cls[g] == 2);
        if (unknown && n >= 0x7fffffffL) {
            free(id);
            return UF_ERR(err, UF_ENOMEM, NULL, "the Poisson problem has too many unknowns");
        }
        id[g] = unknown ? (int32_t)n++ : -1;
    }
    s->n = n;
    s->nb = malloc(sizeof *s->nb * 6 * (size_t)(n ? n : 1));
    s->rhs = malloc(sizeof *s->rhs * (size_t)(n ? n : 1));
    s->node = malloc(sizeof *s->node * (size_t)(n ? n : 1));
    if (!s->nb || !s->rhs || !s->node) {
        free(id);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Poisson psystem of %ld unknowns", n);
    }
    for (size_t a = 0; a < G0; a++)
        for (size_t i = 0; i < G1; i++)
            for (size_t c = 0; c < G2; c++) {
                const size_t g = (a * G1 + i) * G2 + c;
                if (id[g] < 0) continue;
                const int32_t p = id[g];
                const int in[6] = {a > 0, i > 0, c > 0, c + 1 < G2, i + 1 < G1, a + 1 < G0};
                double r = b[g];
                for (int k = 0; k < 6; k++) {
                    int32_t v = -1;
                    if (in[k]) {
                        const size_t h = (size_t)((ptrdiff_t)g + step[k]);
                        v = id[h];
                        if (v < 0 && cls[h] == 0) r += b[h]; /* a known background value */
                    }
                    s->nb[6 * (size_t)p + k] = v;
                }
                s->rhs[p] = r;
                s->node[p] = g;
            }
    free(id);
    return 0;
}

/* y = A x, A = 6I − Adj. */
static void apply_A(const psystem *s, const double *x, double *y) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (long p = 0; p < s->n; p++) {
        const int32_t *nb = s->nb + 6 * p;
        double v = 6.0 * x[p];
        for (int k = 0; k < 6; k++)
            if (nb[k] >= 0) v -= x[nb[k]];
        y[p] = v;
    }
}

enum { BLOCK = 4096 };

/* Σ a_i b_i summed per block of BLOCK, then the blocks in order: thread-count independent. */
static double dot(const double *a, const double *b, long n, double *part) {
    const long nb = (n + BLOCK - 1) / BLOCK;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (long k = 0; k < nb; k++) {
        double t = 0.0;
        const long hi = (k + 1) * BLOCK < n ? (k + 1) * BLOCK : n;
        for (long i = k * BLOCK; i < hi; i++) t += a[i] * b[i];
        part[k] = t;
    }
    double t = 0.0;
    for (long k = 0; k < nb; k++) t += part[k];
    return t;
}

static int solve_cg(const psystem *s, const geo_topo_poisson_opts *o, double *x, geo_topo_poisson_stats *st,
                    uf_error *err) {
    const long n = s->n;
    double *r = malloc(sizeof *r * 3 * (size_t)n), *part = malloc(sizeof *part * (size_t)(n / BLOCK + 2));
    if (!r || !part) {
        free(r), free(part);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for conjugate gradients on %ld unknowns", n);
    }
    double *d = r + n, *q = d + n;
    memset(x, 0, sizeof *x * (size_t)n);
    memcpy(r, s->rhs, sizeof *r * (size_t)n);
    memcpy(d, r, sizeof *r * (size_t)n);
    const double bb = dot(s->rhs, s->rhs, n, part);
    double rr = bb;
    int it = 0, rc = 0;
    const double stop = o->cg_tol * o->cg_tol * bb;
    while (rr > stop) {
        if (it >= o->cg_maxit) {
            rc = UF_ERR(err, UF_ENUMERIC, NULL,
                        "conjugate gradients on the Poisson problem did not converge in %d iterations (residual %g)",
                        it, sqrt(rr / bb));
            break;
        }
        if (o->cancelled && it % 64 == 0 && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
            break;
        }
        apply_A(s, d, q);
        const double alpha = rr / dot(d, q, n, part);
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
        for (long i = 0; i < n; i++) x[i] += alpha * d[i], r[i] -= alpha * q[i];
        const double rr_new = dot(r, r, n, part), beta = rr_new / rr;
        rr = rr_new;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
        for (long i = 0; i < n; i++) d[i] = r[i] + beta * d[i];
        it++;
    }
    st->used_cg = 1, st->cg_iterations = it;
    free(r), free(part);
    return rc;
}

static int solve_direct(const psystem *s, double *x, uf_error *err) {
    const long n = s->n;
    geo_csc L = {(int)n, malloc(sizeof(int) * (size_t)(n + 1)), malloc(sizeof(int) * 7 * (size_t)n),
                 malloc(sizeof(double) * 7 * (size_t)n)};
    double *d = malloc(sizeof *d * (size_t)n);
    int rc = 0;
    if (!L.p || !L.i || !L.x || !d) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Poisson psystem of %ld unknowns", n);
        goto out;
    }
    int w = 0;
    L.p[0] = 0;
    for (long p = 0; p < n; p++) {
        const int32_t *nb = s->nb + 6 * p;
        for (int k = 0; k < 3; k++)
            if (nb[k] >= 0) L.i[w] = nb[k], L.x[w++] = 1.0;
        L.i[w] = (int)p, L.x[w++] = 0.0;
        for (int k = 3; k < 6; k++)
            if (nb[k] >= 0) L.i[w] = nb[k], L.x[w++] = 1.0;
        L.p[p + 1] = w;
        d[p] = 6.0;
    }
    const geo_spd_opts so = {GEO_ORDER_METIS, 1};
    geo_spd *sp = geo_spd_new(&L, &so, err);
    if (!sp) {
        rc = err && err->code ? err->code : UF_ENUMERIC;
        goto out;
    }
    geo_spd_set(sp, d, -1.0, &L);
    rc = geo_spd_factor(sp, err);
    if (!rc) rc = geo_spd_solve(sp, s->rhs, 1, x, err);
    geo_spd_free(sp);
out:
    free(L.p), free(L.i), free(L.x), free(d);
    return rc;
}

int geo_topo_poisson_distance(const uint8_t *Bd, const size_t q[3], const uint8_t *src,
                              const geo_topo_poisson_opts *o, double *u, geo_topo_poisson_stats *st, uf_error *err) {
    geo_topo_poisson_opts def;
    if (!o) def = geo_topo_poisson_opts_default(), o = &def;
    geo_topo_poisson_stats local;
    if (!st) st = &local;
    memset(st, 0, sizeof *st);
    if (!q[0] || !q[1] || !q[2]) return UF_ERR(err, UF_EINVAL, NULL, "the Poisson grid has a zero dimension");
    const size_t G1 = q[1] + 2, G2 = q[2] + 2, NG = (q[0] + 2) * G1 * G2, nq = q[0] * q[1] * q[2];
    uint8_t *cls = malloc(2 * NG);
    if (!cls) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the Poisson grid");
    uint8_t *b = cls + NG;
    const int touches = classify(Bd, q, src, o->fix_source_offset, cls, b);
    psystem s = {0};
    double *x = NULL;
    int rc = build(q, cls, b, touches, &s, err);
    if (!rc) {
        x = malloc(sizeof *x * (size_t)(s.n ? s.n : 1));
        if (!x) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the Poisson solution");
    }
    st->unknowns = s.n, st->pad_layer = touches;
    for (size_t g = 0; g < NG; g++) st->domain += cls[g] == 1;
    if (!rc && s.n > 0) {
        const int cg = o->solver == GEO_TOPO_POISSON_CG || (o->solver == GEO_TOPO_POISSON_AUTO && s.n > o->direct_max);
        rc = cg ? solve_cg(&s, o, x, st, err) : solve_direct(&s, x, err);
        if (!rc && !cg) { /* report the residual of the direct solution */
            double *y = malloc(sizeof *y * (size_t)s.n), worst = 0, bmax = 0;
            if (y) {
                apply_A(&s, x, y);
                for (long p = 0; p < s.n; p++)
                    worst = fmax(worst, fabs(y[p] - s.rhs[p])), bmax = fmax(bmax, fabs(s.rhs[p]));
                st->residual = bmax > 0 ? worst / bmax : worst;
                free(y);
            }
        }
    }
    if (!rc) {
        /* the q-grid: the solution on the unknowns, the known values b elsewhere */
        for (size_t a = 0; a < q[0]; a++)
            for (size_t i = 0; i < q[1]; i++)
                for (size_t c = 0; c < q[2]; c++) {
                    const size_t g = ((a + 1) * G1 + (i + 1)) * G2 + (c + 1);
                    u[(a * q[1] + i) * q[2] + c] = b[g];
                }
        for (long p = 0; p < s.n; p++) {
            const size_t g = s.node[p], c = g % G2, i = g / G2 % G1, a = g / G2 / G1;
            if (cls[g] == 1) u[((a - 1) * q[1] + (i - 1)) * q[2] + (c - 1)] = x[p];
        }
        double lo = u[0], hi = u[0];
        for (size_t e = 1; e < nq; e++) lo = fmin(lo, u[e]), hi = fmax(hi, u[e]);
        for (size_t e = 0; e < nq; e++) u[e] = u[e] - lo;
        st->u_max = hi - lo;
    }
    system_free(&s);
    free(x);
    free(cls);
    return rc;
}
