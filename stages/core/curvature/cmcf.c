/* stages/core/curvature/cmcf.c: the cMCF loop of u-Unwrap3D on CHOLMOD (see cmcf.h for the maths).
 *
 * One solver object lives for the whole flow: the pattern of L (+ diagonal) is analysed
 * once; each step writes diag(M_k) − δL, refactorises (or runs factor-preconditioned CG
 * warm-started at U_{k−1}) and solves the three coordinates together.
 */
#include "stages/core/curvature/cmcf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/base/clock.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/base/finite.h"
#include "stages/core/curvature/curvature_measures.h"
#include "stages/core/sparse/robust_laplacian.h"

geo_cmcf_opts geo_cmcf_opts_default(void) {
    geo_cmcf_opts o;
    memset(&o, 0, sizeof o);
    o.max_iter = 50;
    o.delta = 1e-4;
    o.rescale_output = 1;
    o.conformalize = 1;
    o.mollify_factor = 1e-5;
    o.solver = GEO_CMCF_CHOLMOD;
    o.ordering = GEO_ORDER_NESDIS;
    o.measures = 1;
    o.pcg_tol = 1e-13;
    o.pcg_refactor = 6; /* bench: the least factorisation + CG time at 28k and 94k vertices */
    return o;
}

void geo_cmcf_result_free(geo_cmcf_result *r) {
    if (!r) return;
    free(r->Usteps);
    free(r->gauss_curvature_iter), free(r->mean_curvature_iter), free(r->max_curvature_iter);
    free(r->canonical_c_all), free(r->canonical_area_all), free(r->flow_d_all);
    memset(r, 0, sizeof *r);
}

static int same_pattern(const geo_csc *a, const geo_csc *b) {
    if (a->n != b->n || a->p[a->n] != b->p[b->n]) return 0;
    return !memcmp(a->p, b->p, sizeof *a->p * ((size_t)a->n + 1)) &&
           !memcmp(a->i, b->i, sizeof *a->i * (size_t)a->p[a->n]);
}

/* Laplacian (and, for robust_L, its mass) of positions X (row-major) into L / M. */
static int laplacian_of(const double *X, int nv, const int32_t *F, int nf, const geo_cmcf_opts *o,
                        geo_csc *L, double *M, uf_error *err) {
    if (o->robust_L) return geo_robust_laplacian(X, nv, F, nf, o->mollify_factor, L, M, err);
    int rc = geo_cotmatrix(X, nv, F, nf, L, err);
    if (!rc && M) geo_massmatrix_barycentric(X, nv, F, nf, M);
    return rc;
}

/* One step's measures in flight: a copy of U_k and the per-vertex scratch.  busy is set by
 * the loop and cleared by the task (seq_cst atomics, so rc/err are visible after). */
enum { MEASURE_SLOTS = 4 };
typedef struct mslot {
    double *U, *h, *K, t; /* t: CPU seconds of the tasks run in this slot */
    int busy, rc;
    uf_error err;
} mslot;

typedef struct work {
    double *U, *Uprev, *W, *B, *X, *M, *A2; /* row-major nv×3 or nv, nf */
    mslot ms[MEASURE_SLOTS];
    geo_csc L, Lnext, adj; /* adj: mesh neighbours, for the k-rings */
    geo_krings rings;
    geo_spd *s;
} work;

static void work_free(work *w) {
    free(w->U), free(w->Uprev), free(w->W), free(w->B), free(w->X), free(w->M);
    free(w->A2);
    for (int q = 0; q < MEASURE_SLOTS; q++) free(w->ms[q].U), free(w->ms[q].h), free(w->ms[q].K);
    geo_csc_free(&w->L), geo_csc_free(&w->Lnext), geo_csc_free(&w->adj);
    geo_krings_free(&w->rings);
    geo_spd_free(w->s);
}

static int alloc_result(geo_cmcf_result *r, int nv, int max_iter) {
    size_t K = (size_t)max_iter;
    r->Usteps = malloc(sizeof *r->Usteps * (size_t)nv * 3 * (K + 1));
    r->gauss_curvature_iter = malloc(sizeof(double) * (K + 1));
    r->mean_curvature_iter = malloc(sizeof(double) * (K + 1));
    r->max_curvature_iter = malloc(sizeof(double) * (K + 1));
    r->canonical_c_all = malloc(sizeof(double) * 3 * (K + 1));
    r->canonical_area_all = malloc(sizeof(double) * (K + 1));
    r->flow_d_all = malloc(sizeof(double) * (K + 1));
    return r->Usteps && r->gauss_curvature_iter && r->mean_curvature_iter && r->max_curvature_iter &&
           r->canonical_c_all && r->canonical_area_all && r->flow_d_all;
}

/* One step's linear solve: W (column-major) from B with A already set in the solver. */
static int solve_step(work *w, int k, int nv, const geo_cmcf_opts *o, geo_cmcf_result *r,
                      int *need_factor, uf_error *err) {
    double t0 = geo_thread_cpu_seconds();
    int rc = 0;
    if (o->solver == GEO_CMCF_PCG && !*need_factor) {
        /* warm start by an explicit Euler predictor, W₀ = U + δ·M⁻¹·L·U (column-major): the
         * residual of W₀ is O(δ²) instead of O(δ) for W₀ = U, which saves CG iterations */
        for (int d = 0; d < 3; d++) {
            double *col = w->W + (size_t)d * nv, *lu = w->X;
            for (int i = 0; i < nv; i++) col[i] = w->Uprev[3 * i + d];
            geo_csc_mul(&w->L, col, lu);
            for (int i = 0; i < nv; i++) col[i] += o->delta * lu[i] / w->M[i];
        }
        uf_error e2;
        uf_error_clear(&e2);
        rc = geo_spd_pcg(w->s, w->B, 3, w->W, o->pcg_tol, 4 * o->pcg_refactor + 20, &e2);
        int its = geo_spd_get_stats(w->s).pcg_iterations;
        r->cg_iterations += its;
        r->t_solve += geo_thread_cpu_seconds() - t0;
        if (!rc) {
            if (its > o->pcg_refactor) *need_factor = 1;
            return 0;
        }
        *need_factor = 1; /* CG failed: fall through to a fresh factorisation */
    }
    t0 = geo_thread_cpu_seconds();
    uf_error e2;
    uf_error_clear(&e2);
    rc = geo_spd_factor(w->s, &e2);
    r->t_factor += geo_thread_cpu_seconds() - t0;
    r->refactorisations++;
    t0 = geo_thread_cpu_seconds();
    if (rc == UF_ENUMERIC) { /* not positive definite: LU as the reference's PARDISO/SuperLU */
        r->lu_steps++;
        rc = geo_spd_solve_lu(w->s, w->B, 3, w->W, err);
        if (rc) uf_error_hint(err, "step %d is singular; set 'robust_L: true' (degenerate faces) or a smaller 'delta'", k);
        *need_factor = 1;
    } else if (rc) {
        *err = e2;
    } else {
        rc = geo_spd_solve(w->s, w->B, 3, w->W, err);
        *need_factor = o->solver == GEO_CMCF_PCG ? k < 2 : 1;
    }
    r->t_solve += geo_thread_cpu_seconds() - t0;
    return rc;
}

/* The curvature measures of one step, from m->U, into slot j of out: mean and max |h| of
 * the quadric fits (when o->measures) and mean |K| of the angle defects. */
static int measure_step(mslot *m, const work *w, const int32_t *F, int nf, const geo_cmcf_opts *o, int j,
                        geo_cmcf_result *out) {
    double t0 = geo_thread_cpu_seconds();
    int nv = out->nv;
    if (o->measures) {
        int rc = geo_mean_curvature_quadric(m->U, nv, F, nf, &w->adj, &w->rings, m->h, &m->err);
        if (rc) return rc;
        out->mean_curvature_iter[j] = geo_nanmean_abs(m->h, nv);
        out->max_curvature_iter[j] = geo_nanmax_abs(m->h, nv);
    } else {
        out->mean_curvature_iter[j] = out->max_curvature_iter[j] = NAN;
    }
    geo_gaussian_curvature(m->U, nv, F, nf, m->K);
    out->gauss_curvature_iter[j] = geo_nanmean_abs(m->K, nv);
    m->t += geo_thread_cpu_seconds() - t0;
    return 0;
}

/* Starts the measures of step j+1 on a copy of U: a task that runs alongside the next
 * steps, in one of MEASURE_SLOTS slots (waiting only when all are in flight).  Returns an
 * earlier task's error, if any. */
static int launch_measures(work *w, const int32_t *F, int nf, const geo_cmcf_opts *o, int j,
                           geo_cmcf_result *out, uf_error *err) {
    mslot *m = &w->ms[j % MEASURE_SLOTS];
    int busy;
#ifdef _OPENMP
#pragma omp atomic read seq_cst
#endif
    busy = m->busy;
    if (busy) {
#ifdef _OPENMP
#pragma omp taskwait
#endif
    }
    if (m->rc) return *err = m->err, m->rc;
    memcpy(m->U, w->U, sizeof(double) * 3 * (size_t)out->nv);
#ifdef _OPENMP
#pragma omp atomic write seq_cst
#endif
    m->busy = 1;
#ifdef _OPENMP
#pragma omp task default(none) firstprivate(m, w, F, nf, o, j, out)
#endif
    {
        m->rc = measure_step(m, w, F, nf, o, j, out);
#ifdef _OPENMP
#pragma omp atomic write seq_cst
#endif
        m->busy = 0;
    }
    return 0;
}

/* Step k's system: L (rebuilt on U_{k-1} for plain MCF, k > 1) and the mass M of U_{k-1}
 * into the solver as diag(M) − δL, and the right-hand sides B = M·U_{k-1} (column-major).
 * A rebuilt robust L with a new pattern gets a new solver (*need_factor = 1). */
static int assemble_step(work *w, int k, const int32_t *F, int nf, const geo_cmcf_opts *o, const geo_spd_opts *so,
                         geo_cmcf_result *out, int *need_factor, uf_error *err) {
    int nv = out->nv, rc;
    double t0 = geo_thread_cpu_seconds();
    memcpy(w->Uprev, w->U, sizeof(double) * 3 * (size_t)nv);
    if (!o->conformalize && k > 1) {
        if (o->robust_L) {
            if ((rc = geo_robust_laplacian(w->U, nv, F, nf, o->mollify_factor, &w->Lnext, w->M, err))) return rc;
            if (!same_pattern(&w->L, &w->Lnext)) {
                geo_spd_free(w->s);
                if (!(w->s = geo_spd_new(&w->Lnext, so, err))) return err->code;
                *need_factor = 1;
            }
            geo_csc t = w->L;
            w->L = w->Lnext, w->Lnext = t;
        } else {
            geo_cotmatrix_values(w->U, F, nf, &w->L);
            geo_massmatrix_barycentric(w->U, nv, F, nf, w->M);
        }
    } else if (o->robust_L) {
        if ((rc = geo_robust_laplacian(w->U, nv, F, nf, o->mollify_factor, &w->Lnext, w->M, err))) return rc;
    } else {
        geo_massmatrix_barycentric(w->U, nv, F, nf, w->M);
    }
    geo_spd_set(w->s, w->M, -o->delta, &w->L);
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) w->B[(size_t)d * nv + i] = w->M[i] * w->U[3 * i + d];
    out->t_assembly += geo_thread_cpu_seconds() - t0;
    return 0;
}

/* Step k = j+1 after the solve: X = W row-major, its area-weighted centroid c and area,
 * U = (X − c)/√area, and the flow distance Σ_d (Σ_i (U−U_prev)·M·(U−U_prev))² into slot j
 * of out; *sq = √area. */
static void normalise_step(work *w, const int32_t *F, int nf, int j, geo_cmcf_result *out, double c[3],
                           double *sq) {
    int nv = out->nv;
    double t0 = geo_thread_cpu_seconds();
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) w->X[3 * i + d] = w->W[(size_t)d * nv + i];
    geo_doublearea(w->X, F, nf, w->A2);
    double area = 0;
    c[0] = c[1] = c[2] = 0;
    for (int f = 0; f < nf; f++) area += 0.5 * w->A2[f];
    for (int f = 0; f < nf; f++) {
        double wt = 0.5 * w->A2[f] / area;
        for (int d = 0; d < 3; d++) {
            double bc = (w->X[3 * F[3 * f] + d] + w->X[3 * F[3 * f + 1] + d] + w->X[3 * F[3 * f + 2] + d]) / 3.0;
            c[d] += wt * bc;
        }
    }
    double g[3] = {0, 0, 0};
    *sq = sqrt(area);
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) {
            w->U[3 * i + d] = (w->X[3 * i + d] - c[d]) / *sq;
            double e = w->U[3 * i + d] - w->Uprev[3 * i + d];
            g[d] += e * w->M[i] * e;
        }
    out->flow_d_all[j] = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    for (int d = 0; d < 3; d++) out->canonical_c_all[3 * j + d] = c[d];
    out->canonical_area_all[j] = area;
    out->t_assembly += geo_thread_cpu_seconds() - t0;
}

/* Steps 1..max_iter.  Returns 0 (also when stopped on NaN) or the first error; every
 * measures task has finished on return. */
static int flow_loop(work *w, const int32_t *F, int nf, const geo_cmcf_opts *o, const geo_spd_opts *so,
                     geo_cmcf_result *out, uf_error *err) {
    int nv = out->nv, rc = 0;
    size_t n3 = 3 * (size_t)nv;
    double c_acc[3] = {0, 0, 0}, s_acc = 1.0;
    int need_factor = 1;
    for (int k = 1; k <= o->max_iter; k++) {
        if (o->cancelled && o->cancelled(o->user)) {
            rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled at step %d", k);
            break;
        }
        if ((rc = assemble_step(w, k, F, nf, o, so, out, &need_factor, err))) break;
        if ((rc = solve_step(w, k, nv, o, out, &need_factor, err))) break;
        int has_nan = 0;
        for (int i = 0; i < nv; i++) has_nan |= isnan(w->W[i]); /* column 0 only, as the reference */
        if (has_nan) {
            if (k == 1) {
                rc = UF_ERR(err, UF_ENUMERIC, NULL, "the first flow step gave NaN; try a smaller 'delta' "
                            "or 'robust_L: true'");
                break;
            }
            out->stopped_on_nan = 1;
            break;
        }
        int j = k - 1;
        double c[3], sq;
        normalise_step(w, F, nf, j, out, c, &sq);
        if (geo_first_nonfinite(w->U, n3) < n3) { /* the reference stores this step (area 0: NaN) */
            if (k == 1) {
                rc = UF_ERR(err, UF_ENUMERIC, NULL, "the first flow step collapsed the mesh (area %g, the "
                            "normalised positions are not finite): 'delta' (%g) is too large; try a smaller one",
                            out->canonical_area_all[j], o->delta);
                break;
            }
            out->stopped_on_nan = 1;
            break;
        }
        if ((rc = launch_measures(w, F, nf, o, j, out, err))) break;
        for (int d = 0; d < 3; d++) c_acc[d] += c[d];
        s_acc *= sq;
        double *slice = out->Usteps + n3 * (size_t)k;
        for (int i = 0; i < nv; i++)
            for (int d = 0; d < 3; d++)
                slice[(size_t)d * nv + i] = o->rescale_output ? w->U[3 * i + d] * s_acc + c_acc[d] : w->U[3 * i + d];
        out->n_iter = k;
        if (o->progress) o->progress(o->user, (double)k / o->max_iter);
    }
#ifdef _OPENMP
#pragma omp taskwait
#endif
    for (int q = 0; q < MEASURE_SLOTS; q++) {
        out->t_measures += w->ms[q].t;
        if (!rc && w->ms[q].rc) rc = w->ms[q].rc, *err = w->ms[q].err;
    }
    return rc;
}

/* The flow's buffers and its result arrays; 0 or UF_ENOMEM. */
static int work_alloc(work *w, int nv, int nf, const geo_cmcf_opts *o, geo_cmcf_result *out, uf_error *err) {
    size_t n3 = 3 * (size_t)nv;
    w->U = malloc(sizeof(double) * n3), w->Uprev = malloc(sizeof(double) * n3);
    w->W = malloc(sizeof(double) * n3), w->B = malloc(sizeof(double) * n3);
    w->X = malloc(sizeof(double) * n3), w->M = malloc(sizeof(double) * (size_t)nv);
    w->A2 = malloc(sizeof(double) * (size_t)nf);
    int slots_ok = 1;
    for (int q = 0; q < MEASURE_SLOTS; q++) {
        mslot *m = &w->ms[q];
        m->U = malloc(sizeof(double) * n3), m->h = malloc(sizeof(double) * (size_t)nv);
        m->K = malloc(sizeof(double) * (size_t)nv);
        slots_ok &= m->U && m->h && m->K;
    }
    if (!w->U || !w->Uprev || !w->W || !w->B || !w->X || !w->M || !w->A2 || !slots_ok ||
        !alloc_result(out, nv, o->max_iter))
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flow of %d vertices", nv);
    return 0;
}

/* L₀ and M₀ of the input V (checked finite and positive), the mesh adjacency and its
 * k-rings for the measures, and the solver with the pattern of L₀ analysed. */
static int flow_setup(work *w, const double *V, int nv, const int32_t *F, int nf, const geo_cmcf_opts *o,
                      const geo_spd_opts *so, uf_error *err) {
    int rc;
    if ((rc = laplacian_of(V, nv, F, nf, o, &w->L, w->M, err))) return rc;
    if (!geo_csc_finite(&w->L))
        return UF_ERR(err, UF_EINVAL, NULL, "the cotangent Laplacian is not finite: the mesh has degenerate "
                      "(zero-area) faces; set 'robust_L: true'");
    for (int i = 0; i < nv; i++)
        if (!(w->M[i] > 0))
            return UF_ERR(err, UF_EINVAL, NULL, "vertex %d has zero mass (it is in no face, or only in "
                          "zero-area faces); remove unreferenced vertices or set 'robust_L: true'", i);
    if ((rc = geo_laplacian_pattern(nv, F, nf, &w->adj, err))) return rc;
    if (o->measures && (rc = geo_krings_build(&w->adj, 5, &w->rings, err))) return rc;
    if (!(w->s = geo_spd_new(&w->L, so, err))) return err->code;
    return 0;
}

int geo_cmcf(const double *V, int nv, const int32_t *F, int nf, const geo_cmcf_opts *o,
             geo_cmcf_result *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    if (nv < 3 || nf < 1) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has %d vertices and %d faces", nv, nf);
    if (o->max_iter < 0) return UF_ERR(err, UF_EINVAL, NULL, "'max_iter' must be >= 0, got %d", o->max_iter);
    work w;
    memset(&w, 0, sizeof w);
    size_t n3 = 3 * (size_t)nv;
    int rc = work_alloc(&w, nv, nf, o, out, err);
    if (rc) goto fail;
    out->nv = nv;
    /* V0_max: the largest coordinate value, signed, over all entries */
    double vmax = -INFINITY;
    for (size_t k = 0; k < n3; k++) vmax = V[k] > vmax ? V[k] : vmax;
    if (vmax == 0 || !isfinite(vmax)) { /* negative is fine: the reference mirrors and back */
        rc = UF_ERR(err, UF_EINVAL, NULL, "the largest vertex coordinate is %g; the reference divides by it, "
                    "so it must be finite and non-zero", vmax);
        goto fail;
    }
    out->V0_max = vmax;
    for (size_t k = 0; k < n3; k++) w.U[k] = V[k] / vmax;
    double t0 = geo_thread_cpu_seconds();
    geo_spd_opts so = {o->ordering, o->supernodal};
    if ((rc = flow_setup(&w, V, nv, F, nf, o, &so, err))) goto fail;
    out->t_setup = geo_thread_cpu_seconds() - t0;
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) out->Usteps[(size_t)d * nv + i] = w.U[3 * i + d];
    double tw = geo_wall_seconds();
    /* two threads when there are: the solve of step k+1 and the measures of step k at once */
#ifdef _OPENMP
    int nt = omp_get_max_threads() > 1 ? 2 : 1;
#pragma omp parallel num_threads(nt)
#pragma omp master
#endif
    rc = flow_loop(&w, F, nf, o, &so, out, err);
    out->t_wall = geo_wall_seconds() - tw;
    if (rc) goto fail;
    if (!o->rescale_output && out->n_iter > 0) {
        double s1 = sqrt(out->canonical_area_all[0]);
        for (int k = 1; k <= out->n_iter; k++)
            for (int d = 0; d < 3; d++)
                for (int i = 0; i < nv; i++) {
                    double *x = out->Usteps + n3 * (size_t)k + (size_t)d * nv + i;
                    *x = *x * s1 + out->canonical_c_all[d];
                }
    }
    for (size_t k = 0; k < n3 * ((size_t)out->n_iter + 1); k++) out->Usteps[k] *= vmax;
    work_free(&w);
    return 0;
fail:
    work_free(&w);
    geo_cmcf_result_free(out);
    return rc;
}
