/* stages/core/sphere/area_distortion_flow.c: the area (and uniform) distortion relaxation of a
 * sphere parameterisation, one iteration as area_distortion_flow.h states it, with the
 * seed's first-rise stop.
 *
 * Everything per iteration is a pass over the faces (areas, normals, gradients, averages);
 * no sparse gradient operator is built.  The cotangent system keeps the pattern of the
 * vertex adjacency plus the diagonal, so CHOLMOD analyses it once and refactorises it
 * numerically each iteration (or, on large meshes, solves by CG preconditioned with an
 * earlier factor: stages/core/sparse/mass_laplacian_solve.h); with conformalize it is factorised once.
 */
#include "stages/core/sphere/area_distortion_flow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/clock.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/base/vec3.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/sparse/mass_laplacian_solve.h"
#include "stages/core/sphere/lloyd.h"
#include "stages/core/sphere/tutte_sphere.h"

geo_adf_opts geo_adf_opts_default(void) {
    geo_adf_opts o;
    memset(&o, 0, sizeof o);
    o.max_iter = 50, o.delta = 0.1, o.stepsize = 0.1, o.scale = 1.0, o.mollify_factor = 1e-5;
    o.lloyd_every_iter = 5, o.lloyd_relax_iters = 10, o.lloyd_omega = 1.0;
    return o;
}

void geo_adf_result_free(geo_adf_result *r) {
    if (!r) return;
    free(r->curve), free(r->V_pick), free(r->d_pick), free(r->V_last), free(r->iter_seconds);
    memset(r, 0, sizeof *r);
}

int geo_first_rise(const double *c, int n) {
    for (int k = 0; k + 1 < n; k++)
        if (c[k + 1] - c[k] > 0) return k;
    return -1;
}

/* Work arrays of one run. */
typedef struct work {
    int nv, nf;
    const int32_t *F;
    double *dblA, *fn;      /* nf, nf×3 unit face normals (0 when the cross product is 0) */
    double *d, *dv, *dtmp;  /* nf face distortion, nv vertex distortion, nv scratch */
    double *g, *gmag;       /* nf×3 face gradients, nf magnitudes */
    double *a, *nu, *na;    /* nv×3 advection, uniform and area-weighted vertex normals */
    int *valence;           /* nv faces at each vertex */
    double *m, *B;          /* nv mass, nv×3 column-major right-hand side / solution */
} work;

static void work_free(work *w) {
    free(w->dblA), free(w->fn), free(w->d), free(w->dv), free(w->dtmp), free(w->g), free(w->gmag);
    free(w->a), free(w->nu), free(w->na), free(w->valence), free(w->m), free(w->B);
}

static int work_alloc(work *w, int nv, const int32_t *F, int nf) {
    memset(w, 0, sizeof *w);
    w->nv = nv, w->nf = nf, w->F = F;
    size_t n = (size_t)nv, m = (size_t)nf;
    w->dblA = malloc(m * sizeof(double)), w->fn = malloc(3 * m * sizeof(double));
    w->d = malloc(m * sizeof(double)), w->dv = malloc(n * sizeof(double)), w->dtmp = malloc(n * sizeof(double));
    w->g = malloc(3 * m * sizeof(double)), w->gmag = malloc(m * sizeof(double));
    w->a = malloc(3 * n * sizeof(double)), w->nu = malloc(3 * n * sizeof(double)), w->na = malloc(3 * n * sizeof(double));
    w->valence = calloc(n, sizeof(int)), w->m = malloc(n * sizeof(double)), w->B = malloc(3 * n * sizeof(double));
    if (!w->dblA || !w->fn || !w->d || !w->dv || !w->dtmp || !w->g || !w->gmag || !w->a || !w->nu || !w->na ||
        !w->valence || !w->m || !w->B)
        return -1;
    for (size_t k = 0; k < 3 * m; k++) w->valence[F[k]]++;
    return 0;
}

/* dblA_f = |(p1−p0)×(p2−p0)| and the unit normal, for every face. */
static void face_geometry(work *w, const double *V) {
    for (int f = 0; f < w->nf; f++) {
        const double *p0 = V + 3 * (size_t)w->F[3 * f], *p1 = V + 3 * (size_t)w->F[3 * f + 1], *p2 = V + 3 * (size_t)w->F[3 * f + 2];
        double a[3], b[3], x[3];
        for (int d = 0; d < 3; d++) a[d] = p1[d] - p0[d], b[d] = p2[d] - p0[d];
        geo_vec3_cross(a, b, x);
        double n = geo_vec3_norm(x);
        w->dblA[f] = n;
        for (int d = 0; d < 3; d++) w->fn[3 * f + d] = n > 0 ? x[d] / n : 0.0;
    }
}

/* d_f = r_f / (dblA_f / A), A = nansum(dblA)/2; returns the plain mean of d (NaN propagates). */
static double face_distortion(work *w, const double *ref_frac) {
    double A = 0, mean = 0;
    for (int f = 0; f < w->nf; f++) if (!isnan(w->dblA[f])) A += w->dblA[f];
    A *= 0.5;
    for (int f = 0; f < w->nf; f++) w->d[f] = ref_frac[f] / (w->dblA[f] / A), mean += w->d[f];
    return mean / w->nf;
}

/* s_i = (1/|F(i)|) Σ_{f∋i} s_f for ncol columns (row-major nf×ncol → nv×ncol). */
static void average_onto_vertices(const work *w, const double *sf, int ncol, double *sv) {
    memset(sv, 0, sizeof *sv * (size_t)w->nv * ncol);
    for (int f = 0; f < w->nf; f++)
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < ncol; c++) sv[(size_t)w->F[3 * f + k] * ncol + c] += sf[(size_t)f * ncol + c];
    for (int i = 0; i < w->nv; i++)
        for (int c = 0; c < ncol; c++) sv[(size_t)i * ncol + c] /= w->valence[i];
}

/* libigl per_vertex_attribute_smoothing: s_i ← mean over the face corners at i of the
 * two other corners' values (each neighbour counted once per shared face). */
static void attribute_smoothing(work *w) {
    memset(w->dtmp, 0, sizeof *w->dtmp * (size_t)w->nv);
    for (int f = 0; f < w->nf; f++)
        for (int k = 0; k < 3; k++)
            w->dtmp[w->F[3 * f + k]] += w->dv[w->F[3 * f + (k + 1) % 3]] + w->dv[w->F[3 * f + (k + 2) % 3]];
    for (int i = 0; i < w->nv; i++) w->dv[i] = w->dtmp[i] / (2.0 * w->valence[i]);
}

/* libigl grad on face f for the vertex field s:
 * ∇s = [(s1 − s0)·û×(p0 − p2) + (s2 − s0)·û×(p1 − p0)] / dblA, û = unit((p2−p1)×(p0−p2)). */
static void face_gradient(const double *V, const int32_t *t, const double *s, double *g, double *mag) {
    const double *p0 = V + 3 * (size_t)t[0], *p1 = V + 3 * (size_t)t[1], *p2 = V + 3 * (size_t)t[2];
    double e21[3], e02[3], e10[3], u[3];
    for (int d = 0; d < 3; d++) e21[d] = p2[d] - p1[d], e02[d] = p0[d] - p2[d], e10[d] = p1[d] - p0[d];
    geo_vec3_cross(e21, e02, u);
    double A2 = geo_vec3_norm(u);
    for (int d = 0; d < 3; d++) u[d] /= A2;
    double a = s[t[1]] - s[t[0]], b = s[t[2]] - s[t[0]], m = 0, x1[3], x2[3];
    geo_vec3_cross(u, e02, x1);
    geo_vec3_cross(u, e10, x2);
    for (int d = 0; d < 3; d++) g[d] = (a * x1[d] + b * x2[d]) / A2, m += g[d] * g[d];
    *mag = sqrt(m);
}

static void swap_d(double *x, int i, int j) { double t = x[i]; x[i] = x[j]; x[j] = t; }

/* k-th smallest of x[0..n-1] (reorders x): Hoare quickselect with a median-of-three pivot. */
static double select_kth(double *x, int n, int k) {
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (x[mid] < x[lo]) swap_d(x, mid, lo);
        if (x[hi] < x[lo]) swap_d(x, hi, lo);
        if (x[hi] < x[mid]) swap_d(x, hi, mid);
        double p = x[mid];
        int i = lo, j = hi;
        while (i <= j) {
            while (x[i] < p) i++;
            while (x[j] > p) j--;
            if (i <= j) swap_d(x, i, j), i++, j--;
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else return x[k];
    }
    return x[k];
}

/* numpy nanmedian of x[0..n-1] (reorders x): NaNs dropped, mean of the two middle values
 * for an even count; NaN when all are NaN. */
static double nanmedian(double *x, int n) {
    int m = 0;
    for (int i = 0; i < n; i++) if (!isnan(x[i])) x[m++] = x[i];
    if (!m) return NAN;
    double hi = select_kth(x, m, m / 2);
    if (m % 2) return hi;
    double lo = x[0];
    for (int i = 1; i < m / 2; i++) if (x[i] > lo) lo = x[i];
    return 0.5 * (lo + hi);
}

/* libigl per_vertex_normals: Σ w_f n̂_f normalised (a zero sum stays 0); w = 1 (uniform)
 * into nu, w = dblA (area) into na. */
static void vertex_normals(work *w) {
    memset(w->nu, 0, sizeof *w->nu * 3 * (size_t)w->nv);
    memset(w->na, 0, sizeof *w->na * 3 * (size_t)w->nv);
    for (int f = 0; f < w->nf; f++)
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) {
                size_t i = 3 * (size_t)w->F[3 * f + k] + d;
                w->nu[i] += w->fn[3 * f + d], w->na[i] += w->dblA[f] * w->fn[3 * f + d];
            }
    for (size_t i = 0; i < 2 * (size_t)w->nv; i++) {
        double *n = i < (size_t)w->nv ? w->nu + 3 * i : w->na + 3 * (i - (size_t)w->nv);
        double s = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (s > 0) n[0] /= s, n[1] /= s, n[2] /= s;
    }
}

/* The mean edge length over the face edges (libigl avg_edge_length). */
static double avg_edge_length(const double *V, const int32_t *F, int nf) {
    double s = 0;
    for (int f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) {
            const double *p = V + 3 * (size_t)F[3 * f + k], *q = V + 3 * (size_t)F[3 * f + (k + 1) % 3];
            s += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        }
    return s / (3.0 * nf);
}

/* The advection a_i (nv×3 in w->a) at v from the face distortion in w->d; 0 on success,
 * 1 when σ is not finite for a non-zero median (the reference would go NaN). */
static int advection(work *w, const double *V, int smooth_iters) {
    double *sv = w->dtmp;
    average_onto_vertices(w, w->d, 1, w->dv);
    for (int s = 0; s < smooth_iters; s++) attribute_smoothing(w);
    for (int i = 0; i < w->nv; i++) sv[i] = -log(w->dv[i]);
    for (int f = 0; f < w->nf; f++) face_gradient(V, w->F + 3 * f, sv, w->g + 3 * f, w->gmag + f);
    double h = avg_edge_length(V, w->F, w->nf), med = nanmedian(w->gmag, w->nf), sigma = h / med;
    /* uniform already (log d varies by < 1e-10 across a typical edge, i.e. rounding): no
     * advection — the reference divides by a zero or round-off median (inf·0 = NaN, or
     * rounding noise blown up to a full edge-length step) */
    if (med * h < 1e-10) sigma = 0;
    if (!isfinite(sigma)) return 1;
    for (size_t k = 0; k < 3 * (size_t)w->nf; k++) w->g[k] *= sigma;
    average_onto_vertices(w, w->g, 3, w->a);
    for (int i = 0; i < w->nv; i++) {
        double *a = w->a + 3 * (size_t)i, *n = w->nu + 3 * (size_t)i, an = 0;
        for (int d = 0; d < 3; d++) if (!isnan(a[d] * n[d])) an += a[d] * n[d];
        for (int d = 0; d < 3; d++) a[d] -= an * n[d];
    }
    return 0;
}

/* Position of entry (r, c) in the CSC pattern L (binary search in column c). */
static int locate(const geo_csc *L, int r, int c) {
    int lo = L->p[c], hi = L->p[c + 1] - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (L->i[mid] < r) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* For every face and edge e (opposite corner e) the four CSC slots (s,d), (d,s), (s,s),
 * (d,d) the cotangent weight goes to: 12 per face, computed once (the pattern is fixed). */
static int *cot_slots(const geo_csc *L, const int32_t *F, int nf) {
    int *slot = malloc(sizeof *slot * 12 * (size_t)nf);
    for (int f = 0; slot && f < nf; f++)
        for (int e = 0; e < 3; e++) {
            int sv = F[3 * f + (e + 1) % 3], dv = F[3 * f + (e + 2) % 3], *q = slot + 12 * (size_t)f + 4 * e;
            q[0] = locate(L, sv, dv), q[1] = locate(L, dv, sv), q[2] = locate(L, sv, sv), q[3] = locate(L, dv, dv);
        }
    return slot;
}

/* libigl cotmatrix values and barycentric mass in one pass, with the arithmetic (and order)
 * of geo_cotmatrix_values and geo_massmatrix_barycentric: C = (l_a² + l_b² − l_e²)/(4·A2),
 * A2 Kahan's Heron on the three lengths; m_i = Σ A2/6. */
static void cot_and_mass(const double *V, const int32_t *F, int nf, const int *slot, geo_csc *L, double *m, int nv) {
    memset(L->x, 0, sizeof *L->x * (size_t)L->p[L->n]);
    memset(m, 0, sizeof *m * (size_t)nv);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        double l2[3];
        for (int e = 0; e < 3; e++) {
            const double *p = V + 3 * (size_t)t[(e + 1) % 3], *q = V + 3 * (size_t)t[(e + 2) % 3];
            double d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
            l2[e] = d0 * d0 + d1 * d1 + d2 * d2;
        }
        double A2 = geo_doublearea_heron(sqrt(l2[0]), sqrt(l2[1]), sqrt(l2[2]));
        const int *q = slot + 12 * (size_t)f;
        for (int e = 0; e < 3; e++) {
            double C = (l2[(e + 1) % 3] + l2[(e + 2) % 3] - l2[e]) / (4.0 * A2);
            L->x[q[4 * e]] += C, L->x[q[4 * e + 1]] += C, L->x[q[4 * e + 2]] -= C, L->x[q[4 * e + 3]] -= C;
        }
        for (int c = 0; c < 3; c++) m[t[c]] += A2 / 6.0;
    }
}

typedef struct solver {
    geo_csc L;              /* cotangent (or robust) Laplacian of the current state */
    geo_sphere_solver ss;
    int fixed;              /* conformalize: L, m and the factor are those of the start */
    double *X;              /* nv×3 column-major solution (in: the PCG guess) */
    int *slot;              /* cot_slots of L (cotangent path) */
} solver;

/* L and m at v into sv->L, w->m; 0, 1 when L is not finite (a degenerate face), or an
 * error code. */
static int assemble(solver *sv, work *w, const double *V, const geo_adf_opts *o, int first, uf_error *err) {
    int rc = 0;
    if (o->robust_L) { /* the pattern follows the flips: a new analysis every time */
        rc = geo_robust_laplacian(V, w->nv, w->F, w->nf, o->mollify_factor, &sv->L, w->m, err);
        geo_spd_free(sv->ss.s), sv->ss.s = NULL, sv->ss.have_factor = 0;
    } else {
        if (first) rc = geo_laplacian_pattern(w->nv, w->F, w->nf, &sv->L, err);
        if (!rc && first && !(sv->slot = cot_slots(&sv->L, w->F, w->nf)))
            rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", w->nf);
        if (!rc) cot_and_mass(V, w->F, w->nf, sv->slot, &sv->L, w->m, w->nv);
    }
    if (rc) return rc;
    if (!geo_csc_finite(&sv->L)) return 1;
    if (!sv->ss.s) {
        int big = w->nv >= GEO_SPHERE_PCG_MIN_VERTICES;
        geo_spd_opts so = {big ? GEO_ORDER_NESDIS : GEO_ORDER_AMD, 0}; /* simplicial: cheaper CG solves */
        sv->ss.s = geo_spd_new(&sv->L, &so, err);
        sv->ss.pcg = big && !o->robust_L;
        if (!sv->ss.s) return err->code ? err->code : UF_ENOMEM;
    }
    return 0;
}

/* One update v_k → v_{k+1} in place (k = iter); 0, 1 (non-finite: stop), 2 (solve
 * failed: stop), or an error code. */
static int update(solver *sv, work *w, double *V, const geo_adf_opts *o, int iter, geo_adf_result *r, uf_error *err) {
    int first = iter == 0;
    double t0 = geo_wall_seconds();
    if (advection(w, V, o->smooth_iters)) return 1;
    int keep_factor = sv->fixed && !first && sv->ss.have_factor;
    int rc = keep_factor ? 0 : assemble(sv, w, V, o, first, err);
    double t1 = geo_wall_seconds();
    if (rc) return rc;
    for (int i = 0; i < w->nv; i++)
        for (int d = 0; d < 3; d++) {
            size_t k = 3 * (size_t)i + d;
            double x = V[k] + o->stepsize * w->a[k] + o->stepsize_N * w->na[k];
            w->B[(size_t)d * w->nv + i] = w->m[i] * x;
            sv->X[(size_t)d * w->nv + i] = x; /* the PCG guess: the advected positions */
        }
    uf_error e2 = {0};
    int src = keep_factor ? geo_spd_solve(sv->ss.s, w->B, 3, sv->X, &e2)
                          : geo_sphere_solve(&sv->ss, w->m, -o->delta, &sv->L, w->B, sv->X, &e2);
    double t2 = geo_wall_seconds();
    if (src) return 2;
    for (int i = 0; i < w->nv; i++)
        for (int d = 0; d < 3; d++) V[3 * (size_t)i + d] = sv->X[(size_t)d * w->nv + i];
    geo_sphere_project(V, w->nv, w->F, w->nf, o->scale, 0.0, 1);
    if (o->lloyd_relax && iter % o->lloyd_every_iter == 0) {
        rc = geo_sphere_lloyd_relax(V, w->nv, w->F, w->nf, o->lloyd_relax_iters, o->lloyd_omega, o->scale, err);
        if (rc) return rc;
    }
    for (size_t j = 0; j < 3 * (size_t)w->nv; j++) if (!isfinite(V[j])) return 1;
    r->t_assembly += t1 - t0, r->t_solve += t2 - t1, r->t_other += geo_wall_seconds() - t2;
    return 0;
}

static int check(int nv, const int32_t *F, int nf, const geo_adf_opts *o, uf_error *err) {
    if (o->max_iter < 0) return UF_ERR(err, UF_EINVAL, NULL, "'max_iter' must be >= 0, got %d", o->max_iter);
    if (o->smooth_iters < 0) return UF_ERR(err, UF_EINVAL, NULL, "'smooth_iters' must be >= 0, got %d", o->smooth_iters);
    if (!isfinite(o->delta) || !(o->delta >= 0)) return UF_ERR(err, UF_EINVAL, NULL, "'delta' must be finite and >= 0, got %g", o->delta);
    if (!isfinite(o->stepsize) || !isfinite(o->stepsize_N))
        return UF_ERR(err, UF_EINVAL, NULL, "'stepsize' and 'stepsize_N' must be finite");
    if (!(o->scale > 0) || !isfinite(o->scale)) return UF_ERR(err, UF_EINVAL, NULL, "'scale' must be > 0, got %g", o->scale);
    if (o->lloyd_every_iter < 1)
        return UF_ERR(err, UF_EINVAL, NULL, "'lloyd_every_iter' must be >= 1, got %d", o->lloyd_every_iter);
    if (o->lloyd_relax_iters < 0)
        return UF_ERR(err, UF_EINVAL, NULL, "'lloyd_relax_iters' must be >= 0, got %d", o->lloyd_relax_iters);
    if (!isfinite(o->lloyd_omega)) return UF_ERR(err, UF_EINVAL, NULL, "'lloyd_omega' must be finite, got %g", o->lloyd_omega);
    if (nv < 4 || nf < 4) return UF_ERR(err, UF_EINVAL, NULL, "the mesh is too small (%d vertices, %d faces)", nv, nf);
    char *seen = calloc((size_t)nv, 1);
    if (!seen) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    int bad = -1, missing = -1;
    for (int k = 0; k < 3 * nf && bad < 0; k++)
        if (F[k] < 0 || F[k] >= nv) bad = k;
        else seen[F[k]] = 1;
    for (int i = 0; i < nv && bad < 0 && missing < 0; i++) if (!seen[i]) missing = i;
    free(seen);
    if (bad >= 0) return UF_ERR(err, UF_EINVAL, NULL, "face %d has vertex index %d out of range", bad / 3, F[bad]);
    if (missing >= 0) return UF_ERR(err, UF_EINVAL, NULL, "vertex %d is in no face", missing);
    return 0;
}

static void keep(geo_adf_result *r, const double *V, const double *d) {
    memcpy(r->V_pick, V, sizeof *V * 3 * (size_t)r->nv);
    memcpy(r->d_pick, d, sizeof *d * (size_t)r->nf);
}

int geo_distortion_flow(const double *V0, int nv, const int32_t *F, int nf, const double *ref_frac,
                        const geo_adf_opts *o, geo_adf_result *r, uf_error *err) {
    memset(r, 0, sizeof *r);
    int rc = check(nv, F, nf, o, err);
    if (rc) return rc;
    double t0 = geo_wall_seconds();
    work w;
    solver sv = {{0}, {0}, o->conformalize, NULL, NULL};
    size_t n3 = 3 * (size_t)nv;
    r->nv = nv, r->nf = nf, r->pick = -1, r->first_nonfinite = -1, r->stop = GEO_ADF_STOP_MAX_ITER;
    r->curve = malloc(sizeof(double) * (size_t)(o->max_iter + 1));
    r->iter_seconds = malloc(sizeof(double) * (size_t)(o->max_iter + 1));
    r->V_pick = malloc(sizeof(double) * n3), r->V_last = malloc(sizeof(double) * n3);
    r->d_pick = malloc(sizeof(double) * (size_t)nf);
    double *prev = malloc(sizeof(double) * n3), *dprev = malloc(sizeof(double) * (size_t)nf);
    sv.X = malloc(sizeof(double) * n3);
    if (work_alloc(&w, nv, F, nf) || !r->curve || !r->iter_seconds || !r->V_pick || !r->V_last || !r->d_pick || !prev || !dprev || !sv.X)
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    double *V = r->V_last;
    if (!rc) memcpy(V, V0, sizeof(double) * n3);
    r->t_setup = geo_wall_seconds() - t0;
    for (int k = 0; !rc && k < o->max_iter; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled at iteration %d", k);
            break;
        }
        double ti = geo_wall_seconds();
        face_geometry(&w, V);
        vertex_normals(&w);
        double c = face_distortion(&w, ref_frac);
        if (!isfinite(c)) {
            r->stop = GEO_ADF_STOP_NONFINITE, r->first_nonfinite = k;
            break;
        }
        r->curve[r->n_curve++] = c;
        if (r->pick < 0 && k > 0 && c - r->curve[k - 1] > 0) {
            r->pick = k - 1;
            keep(r, prev, dprev);
            if (!o->run_to_max_iter) {
                r->stop = GEO_ADF_STOP_RISE;
                break;
            }
        }
        memcpy(prev, V, sizeof(double) * n3), memcpy(dprev, w.d, sizeof(double) * (size_t)nf);
        int u = update(&sv, &w, V, o, k, r, err);
        if (u < 0) rc = u;
        if (u > 0) { /* keep v_k, the last finite state, and its curve entry */
            r->stop = u == 1 ? GEO_ADF_STOP_NONFINITE : GEO_ADF_STOP_SOLVE, r->first_nonfinite = k;
            memcpy(V, prev, sizeof(double) * n3);
            break;
        }
        r->iter_seconds[r->n_updates++] = geo_wall_seconds() - ti;
        if (o->progress) o->progress(o->user, (double)(k + 1) / o->max_iter);
    }
    if (!rc && r->pick < 0) { /* no rise: the last measured state (the curve's minimum so far) */
        if (r->n_curve > 0) keep(r, prev, dprev);
        else {
            memcpy(r->V_pick, V0, sizeof(double) * n3);
            for (int f = 0; f < nf; f++) r->d_pick[f] = NAN;
        }
    }
    if (rc) uf_error_context(err, "in the distortion flow");
    r->lu_solves = sv.ss.lu_solves, r->factorisations = sv.ss.factorisations, r->cg_iterations = sv.ss.cg_iterations;
    geo_csc_free(&sv.L);
    geo_spd_free(sv.ss.s);
    free(sv.X), free(sv.slot);
    work_free(&w);
    free(prev), free(dprev);
    if (rc) geo_adf_result_free(r);
    return rc;
}

/* r_f = dblA_f(S_ref) / A(S_ref), A = nansum(dblA)/2. */
int geo_area_distortion_flow(const double *Vsphere, const double *Vref, int nv, const int32_t *F, int nf,
                             const geo_adf_opts *o, geo_adf_result *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    if (nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces");
    int rc = check(nv, F, nf, o, err);
    if (rc) return rc;
    double *r = malloc(sizeof *r * (size_t)nf), A = 0;
    if (!r) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf);
    geo_doublearea_cross(Vref, F, nf, r);
    for (int f = 0; f < nf; f++)
        if (!isnan(r[f])) A += r[f];
    A *= 0.5;
    for (int f = 0; f < nf; f++) r[f] /= A;
    rc = geo_distortion_flow(Vsphere, nv, F, nf, r, o, out, err);
    free(r);
    return rc;
}
