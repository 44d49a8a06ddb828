/* stages/core/topography/topography_space.c: build_topography_space_from_Suv as its steps — alpha,
 * padding and the outward field, the outward stack, the inward field, the inward stack, the
 * stacking (see topography_space.h).  The outward stack is written straight into its slices
 * of T; the fields are built one after the other, the outward one freed before the inward
 * one when it is no longer needed. */
#include "stages/core/base/clock.h"
#include "stages/core/base/big_alloc.h"
#include "stages/core/base/vec3.h"
#include "stages/core/topography/topography_space.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "stages/core/topography/field.h"
#include "stages/core/topography/mesh_flow.h"
#include "stages/core/topography/np_sum.h"
#include "stages/core/topography/propagate.h"
#include "stages/core/topography/resample.h"
#include "stages/core/topography/space_fields.h"
#include "stages/core/topography/uv_mesh.h"

geo_topo_space_opts geo_topo_space_opts_default(void) {
    geo_topo_space_opts o;
    memset(&o, 0, sizeof o);
    o.pad_size = 50;
    o.alpha_auto = 1;
    o.outer_n_auto = 1;
    o.outer_pad_dist = 20;
    o.outer_method = GEO_TOPO_FORWARD_EULER;
    o.outer_smooth_win_factor = 16;
    o.inner_n_dists = 10;
    o.inner_harmonic = 1;
    o.inner_harmonic_ds = 4;
    o.inner_method = GEO_TOPO_ACTIVE_CONTOURS;
    o.poisson_solver = GEO_TOPO_POISSON_AUTO;
    return o;
}

void geo_topo_space_result_free(geo_topo_space_result *r) {
    if (!r) return;
    free(r->T);
    free(r->poisson_u);
    memset(r, 0, sizeof *r);
}

static double dist3(const double *a, const double *b) {
    double d[3];
    geo_vec3_sub(a, b, d);
    return geo_vec3_norm(d); /* sqrt((d0² + d1²) + d2²), numpy's norm */
}

double geo_topo_auto_alpha(const double *S, int M, int N) {
    double *d = malloc(sizeof *d * (size_t)M * N);
    if (!d || M < 2 || N < 2) return free(d), NAN;
    size_t k = 0;
    for (int r = 0; r < M; r++)
        for (int c = 0; c + 1 < N; c++) d[k++] = dist3(S + 3 * ((size_t)r * N + c + 1), S + 3 * ((size_t)r * N + c));
    const double mx = geo_topo_np_mean(d, k, 1);
    k = 0;
    for (int r = 0; r + 1 < M; r++)
        for (int c = 0; c < N; c++) d[k++] = dist3(S + 3 * ((size_t)(r + 1) * N + c), S + 3 * ((size_t)r * N + c));
    const double my = geo_topo_np_mean(d, k, 1);
    free(d);
    return 0.5 * (mx + my);
}

/* Progress of one phase mapped onto [lo, lo + span] of the whole call. */
typedef struct phase {
    const geo_topo_space_opts *o;
    double lo, span;
} phase;

static void phase_progress(void *u, double f) {
    const phase *p = u;
    if (p->o->progress) p->o->progress(p->o->user, p->lo + p->span * f);
}

static int phase_cancelled(void *u) {
    const phase *p = u;
    return p->o->cancelled && p->o->cancelled(p->o->user);
}

/* The working state of one call. */
typedef struct build {
    const geo_topo_space_inputs *in;
    const geo_topo_space_opts *o;
    geo_topo_space_result *r;
    int M, N, pad, harmonic, inner_ac, outer_ac;
    size_t P[3], nP;
    uint8_t *B;          /* padded binary (or in->Sref_binary) */
    double *X0;          /* M×N×3, padded coordinates */
    double *V0;          /* its uv mesh: vertices (nv×3) and faces */
    int32_t *F;
    int nv, nf;
    geo_topo_vfield out_field, in_field;
    geo_topo_field G_out, G_in;
    /* the active-contour system (S does not depend on the step), made on a second thread */
    pthread_t thread;
    int thread_running;
    int main_threads;    /* the OpenMP team size of the calling thread before the system started */
    atomic_int system_done;
    geo_topo_flow *flow;
    geo_topo_flow_stats flow_st;
    uf_error flow_err;
    int flow_rc;
} build;

static int check_inputs(const geo_topo_space_inputs *in, const geo_topo_space_opts *o, uf_error *err) {
    if (!in->Sref_uv || in->M < 3 || in->N < 3)
        return UF_ERR(err, UF_EINVAL, NULL, "'Sref_uv' must be a uv grid of at least 3x3 points, got %dx%d", in->M, in->N);
    for (size_t k = 0; k < 3 * (size_t)in->M * in->N; k++)
        if (!isfinite(in->Sref_uv[k])) return UF_ERR(err, UF_EINVAL, NULL, "'Sref_uv' has a non-finite coordinate");
    for (int d = 0; d < 3; d++)
        if (in->dims[d] < 2) return UF_ERR(err, UF_EINVAL, NULL, "'Sref_binary' must have at least 2 voxels per axis");
    if (!in->external && o->pad_size < 0) return UF_ERR(err, UF_EINVAL, NULL, "'pad_size' must be >= 0, got '%d'", o->pad_size);
    if (!o->alpha_auto && !(o->alpha_step > 0 && isfinite(o->alpha_step)))
        return UF_ERR(err, UF_EINVAL, NULL, "'alpha_step' must be > 0, got '%g'", o->alpha_step);
    if (!(o->outer_smooth_win_factor >= 1 && o->outer_smooth_win_factor < 1e9))
        return UF_ERR(err, UF_EINVAL, NULL, "'outer_smooth_win_factor' must be >= 1, got '%g'", o->outer_smooth_win_factor);
    if (o->inner_harmonic && !(o->inner_harmonic_ds > 0 && isfinite(o->inner_harmonic_ds)))
        return UF_ERR(err, UF_EINVAL, NULL, "'inner_harmonic_ds' must be > 0, got '%g'", o->inner_harmonic_ds);
    if (!isfinite(o->outer_pad_dist)) return UF_ERR(err, UF_EINVAL, NULL, "'outer_pad_dist' must be finite");
    if (o->outer_n_auto && !in->outer_pts)
        return UF_ERR(err, UF_EINVAL, NULL, "'outer_n_dists' is null and no 'outer_surf_pts' were given to infer it");
    return 0;
}

/* α, the padded binary and the padded uv grid. */
static int prepare(build *b, uf_error *err) {
    const geo_topo_space_inputs *in = b->in;
    geo_topo_space_result *r = b->r;
    const size_t n3 = 3 * (size_t)b->M * b->N;
    r->alpha_step = b->o->alpha_auto ? geo_topo_auto_alpha(in->Sref_uv, b->M, b->N) : b->o->alpha_step;
    if (!(r->alpha_step > 0 && isfinite(r->alpha_step)))
        return UF_ERR(err, UF_EINVAL, NULL, "the automatic 'alpha_step' is '%g': the uv grid has no extent", r->alpha_step);
    b->pad = in->external ? 0 : b->o->pad_size;
    b->nP = 1;
    for (int d = 0; d < 3; d++) b->P[d] = in->dims[d] + 2 * (size_t)b->pad, b->nP *= b->P[d];
    b->X0 = malloc(sizeof *b->X0 * n3);
    if (!b->X0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the uv grid");
    for (size_t k = 0; k < n3; k++) b->X0[k] = in->Sref_uv[k] + b->pad;
    if (in->external) {
        b->B = (uint8_t *)in->Sref_binary, b->G_out = *in->external;
        return 0;
    }
    b->B = geo_big_calloc(b->nP, 1);
    if (!b->B) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the padded %zux%zux%zu volume", b->P[0], b->P[1], b->P[2]);
    for (size_t i = 0; i < in->dims[0]; i++)
        for (size_t j = 0; j < in->dims[1]; j++)
            for (size_t k = 0; k < in->dims[2]; k++)
                b->B[((i + b->pad) * b->P[1] + j + b->pad) * b->P[2] + k + b->pad] =
                    in->Sref_binary[(i * in->dims[1] + j) * in->dims[2] + k] != 0;
    return 0;
}

static int outer_steps(const build *b, int *n, uf_error *err) {
    const geo_topo_space_opts *o = b->o;
    if (!o->outer_n_auto) return geo_topo_given_steps(o->outer_n_dists, n, err);
    double *pts = malloc(sizeof *pts * 3 * (b->in->n_outer ? b->in->n_outer : 1));
    if (!pts) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for 'outer_surf_pts'");
    for (size_t k = 0; k < 3 * b->in->n_outer; k++) pts[k] = b->in->outer_pts[k] + b->pad;
    int rc = geo_topo_hausdorff(b->X0, (size_t)b->M * b->N, pts, b->in->n_outer, &b->r->hausdorff, err);
    free(pts);
    if (!rc) rc = geo_topo_auto_steps(b->r->hausdorff, b->r->alpha_step, o->outer_pad_dist / b->r->alpha_step, n, err);
    return rc;
}

/* The outward field on the box within `margin` of X0, or on the whole volume. */
static int outer_field(build *b, double margin, int whole, uf_error *err) {
    if (b->in->external) return 0;
    geo_topo_vfield_free(&b->out_field);
    const geo_topo_box reach = whole ? geo_topo_box_whole(b->P) : geo_topo_box_of_points(b->X0, (size_t)b->M * b->N, margin, b->P);
    double t0 = geo_wall_seconds();
    int rc = geo_topo_sdf_field(b->B, b->P, reach, 1.0, b->o->cancelled, b->o->user, &b->out_field, err);
    b->G_out = geo_topo_vfield_view(&b->out_field);
    b->r->t_outer_field += geo_wall_seconds() - t0;
    return rc;
}

/* The harmonic distance on the down-sampled grid (once) into r->poisson_u. */
static int harmonic_distance(build *b, uf_error *err) {
    const geo_topo_space_opts *o = b->o;
    geo_topo_space_result *r = b->r;
    uint8_t *Bd = NULL, *src = NULL, *srcp = NULL;
    size_t q[3] = {0}, q2[3];
    double t0 = geo_wall_seconds();
    int rc = geo_topo_downsample_binary(b->B, b->P, o->inner_harmonic_ds, &Bd, q, err);
    if (!rc && b->in->source_mask) {
        const uint8_t *m = b->in->source_mask;
        if (b->pad) {
            srcp = geo_big_calloc(b->nP, 1);
            if (!srcp) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for 'inner_source_mask'");
            for (size_t i = 0; i < b->in->dims[0] && !rc; i++)
                for (size_t j = 0; j < b->in->dims[1]; j++)
                    for (size_t k = 0; k < b->in->dims[2]; k++)
                        srcp[((i + b->pad) * b->P[1] + j + b->pad) * b->P[2] + k + b->pad] =
                            m[(i * b->in->dims[1] + j) * b->in->dims[2] + k] != 0;
            m = srcp;
        }
        if (!rc) rc = geo_topo_downsample_binary(m, b->P, o->inner_harmonic_ds, &src, q2, err);
    }
    memcpy(r->poisson_dims, q, sizeof q);
    const size_t nq = q[0] * q[1] * q[2];
    if (!rc) {
        r->poisson_u = malloc(sizeof *r->poisson_u * (nq ? nq : 1));
        if (!r->poisson_u) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the harmonic distance");
    }
    geo_topo_poisson_opts po;
    po = geo_topo_poisson_opts_default();
    po.solver = o->poisson_solver, po.fix_source_offset = o->fix_source_offset;
    po.cancelled = o->cancelled, po.user = o->user;
    if (!rc && b->in->poisson_u) memcpy(r->poisson_u, b->in->poisson_u, sizeof *r->poisson_u * nq);
    else if (!rc) rc = geo_topo_poisson_distance(Bd, q, src, &po, r->poisson_u, &r->poisson, err);
    free(Bd), free(src), free(srcp);
    r->t_poisson = geo_wall_seconds() - t0;
    return rc;
}

/* The inward field on the box within `margin` of X0, or on the whole volume: the harmonic one,
 * or the outward one (rebuilt on the whole volume when asked). */
static int inner_field(build *b, double margin, int whole, uf_error *err) {
    if (!b->harmonic) {
        int rc = whole ? outer_field(b, 0, 1, err) : 0;
        b->G_in = b->G_out;
        return rc;
    }
    geo_topo_vfield_free(&b->in_field);
    const geo_topo_box reach = whole ? geo_topo_box_whole(b->P) : geo_topo_box_of_points(b->X0, (size_t)b->M * b->N, margin, b->P);
    double t0 = geo_wall_seconds();
    int rc = geo_topo_resized_field(b->r->poisson_u, b->r->poisson_dims, b->P, reach, 3.0, b->o->cancelled, b->o->user,
                                    &b->in_field, err);
    b->G_in = geo_topo_vfield_view(&b->in_field);
    b->r->t_inner_field += geo_wall_seconds() - t0;
    return rc;
}

/* ---- the active-contour system, on a second thread while the fields are built ---- */

static void flow_options(const build *b, geo_topo_flow_opts *fo) {
    *fo = geo_topo_flow_opts_default();
    fo->direct = b->o->inner_direct_solve;
}

static void *system_thread(void *p) {
    build *b = p;
    geo_topo_flow_opts fo;
    flow_options(b, &fo);
    b->flow = geo_topo_flow_new(b->V0, b->nv, b->F, b->nf, &fo, &b->flow_st, &b->flow_err);
    b->flow_rc = b->flow ? 0 : (b->flow_err.code ? b->flow_err.code : UF_ENOMEM);
    atomic_store(&b->system_done, 1);
    return NULL;
}

static int start_system(build *b, uf_error *err) {
    int rc = geo_topo_uv_mesh_faces(b->M, b->N, &b->F, &b->nf, &b->nv, err);
    if (rc) return rc;
    b->V0 = malloc(sizeof *b->V0 * 3 * (size_t)b->nv);
    if (!b->V0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the uv mesh");
    geo_topo_uv_mesh_vertices(b->X0, b->M, b->N, b->V0);
    if (pthread_create(&b->thread, NULL, system_thread, b) == 0) {
        b->thread_running = 1;
#ifdef _OPENMP
        /* one core for the factorisation: the fields run on the others meanwhile (idle OpenMP
         * workers spin, and would take that core from it); restored by join_system */
        b->main_threads = omp_get_max_threads();
        if (b->main_threads > 1) omp_set_num_threads(b->main_threads - 1);
#endif
    } else
        system_thread(b);
    return 0;
}

/* Waits for the system; its error, if any, becomes ours. */
static int join_system(build *b, uf_error *err) {
    if (b->thread_running) {
        pthread_join(b->thread, NULL), b->thread_running = 0;
#ifdef _OPENMP
        if (b->main_threads > 1) omp_set_num_threads(b->main_threads);
#endif
    }
    if (b->flow_rc && err && !err->code) *err = b->flow_err;
    b->r->inner_flips = b->flow_st.flips;
    b->r->inner_shifted = b->flow_st.shifted, b->r->inner_nnz_factor = b->flow_st.nnz_factor;
    b->r->t_inner_laplacian = b->flow_st.t_laplacian, b->r->t_inner_factor = b->flow_st.t_factor;
    return b->flow_rc;
}

/* Joins the system's thread when it has finished, so that the next phase has every core. */
static void join_if_done(build *b) {
    if (b->thread_running && atomic_load(&b->system_done)) join_system(b, NULL);
}

/* An active-contour stack from X0 with step `step`, into the slices of T from `first` on, in
 * order (dir = +1) or backwards (dir = −1). */
static int ac_stack(build *b, const geo_topo_field *field, double step, int niters, int first, int dir, phase *ph,
                    uf_error *err) {
    const size_t slice = 3 * (size_t)b->M * b->N;
    double *U = geo_big_malloc(sizeof *U * 3 * (size_t)b->nv * ((size_t)niters + 1));
    if (!U) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d active-contour steps", niters);
    geo_topo_flow_opts fo;
    flow_options(b, &fo);
    fo.niters = niters, fo.step_size = step;
    fo.progress = phase_progress, fo.cancelled = phase_cancelled, fo.user = ph;
    int rc = geo_topo_flow_run(b->flow, b->V0, field, &fo, U, &b->flow_st, err);
    for (int k = 0; k <= niters && !rc; k++)
        geo_topo_uv_mesh_to_grid(U + 3 * (size_t)b->nv * k, b->M, b->N, b->o->fix_pole_rows,
                                 b->r->T + slice * (size_t)(first + dir * k));
    b->r->t_inner_steps = b->flow_st.t_steps;
    free(U);
    return rc;
}

/* A forward-Euler stack from X0 along field, in order into slices first.. (dir = +1) or
 * reversed into slices first..first−n (dir = −1). */
static int fe_stack(build *b, const geo_topo_field *field, double step, int n, int w, int first, int dir, phase *ph,
                    uf_error *err) {
    const size_t slice = 3 * (size_t)b->M * b->N;
    double *stack = dir > 0 ? b->r->T + slice * (size_t)first : geo_big_malloc(sizeof *stack * slice * ((size_t)n + 1));
    if (!stack) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d steps", n);
    geo_topo_prop_opts po = {step, n, w, b->o->antipodal_pole_padding,
                             {(double)b->P[0], (double)b->P[1], (double)b->P[2]}, phase_progress, phase_cancelled, ph};
    int rc = geo_topo_prop_ref_surface(b->X0, b->M, b->N, field, &po, stack, err);
    if (dir < 0) {
        for (int k = 0; k <= n && !rc; k++) memcpy(b->r->T + slice * (size_t)(first - k), stack + slice * (size_t)k, sizeof *stack * slice);
        free(stack);
    }
    return rc;
}

static int run(build *b, uf_error *err) {
    const geo_topo_space_opts *o = b->o;
    geo_topo_space_result *r = b->r;
    const int M = b->M, N = b->N;
    int rc = prepare(b, err);
    int n_out = 0, n_in = 0;
    if (!rc) rc = outer_steps(b, &n_out, err);
    if (!rc) rc = geo_topo_given_steps(o->inner_n_dists, &n_in, err);
    if (rc) return rc;
    r->N_in = n_in, r->N_out = n_out, r->D = n_in + n_out + 1, r->M = M, r->N = N;
    const size_t slice = 3 * (size_t)M * N;
    /* the space and a stack of the longer direction are held at once: refuse what cannot fit
     * before allocating (alpha_step 1e-9 or n_dists 1e6 asked for terabytes) */
    long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGE_SIZE);
    double need = 2.0 * sizeof *r->T * (double)slice * r->D, have = (double)pages * (double)psize;
    if (pages > 0 && psize > 0 && need > have)
        return UF_ERR(err, UF_ENOMEM, NULL,
                      "a topography space of %d x %d x %d (N_in %d + N_out %d + 1 steps) needs about %.3g GB, more "
                      "than this machine's %.3g GB: lower inner_n_dists or outer_n_dists / outer_pad_dist, or raise "
                      "alpha_step (now %g)", r->D, M, N, n_in, n_out, need / 1e9, have / 1e9, r->alpha_step);
    r->T = geo_big_malloc(sizeof *r->T * slice * (size_t)r->D);
    if (!r->T) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a %dx%dx%d topography space", r->D, M, N);
    if (b->outer_ac && !o->fix_outer_active_contours) b->harmonic = 0, b->inner_ac = 1; /* the reference's tuples */
    /* the Poisson problem before the system's thread starts: both order by METIS, whose random
     * generator is process-wide, so they must not run at the same time */
    if (b->harmonic) rc = harmonic_distance(b, err);
    if (!rc && (b->inner_ac || b->outer_ac)) rc = start_system(b, err);
    const int w = (int)(((M < N) ? M : N) / (int)o->outer_smooth_win_factor);
    const double a = r->alpha_step, out_margin = n_out * a + (b->outer_ac ? 4 : 2);
    /* outward, into slices N_in .. D−1 */
    phase ph = {o, 0.0, 0.3};
    if (!rc) rc = outer_field(b, out_margin, 0, err);
    join_if_done(b);
    const double t_out0 = geo_wall_seconds();
    for (int attempt = 0; attempt < 2 && !rc; attempt++) {
        if (b->outer_ac) {
            rc = join_system(b, err);
            if (!rc) rc = ac_stack(b, &b->G_out, -a, n_out, n_in, +1, &ph, err);
        } else
            rc = fe_stack(b, &b->G_out, -a, n_out, w, n_in, +1, &ph, err);
        if (rc != GEO_TOPO_OUTSIDE_BOX) break;
        rc = outer_field(b, 0, 1, err); /* a point left the box: the whole volume */
    }
    r->t_outer = geo_wall_seconds() - t_out0;
    /* the inward field */
    phase_progress(&ph, 1.0);
    const double in_margin = (b->inner_ac ? 4 : n_in * a + 2);
    if (!rc && b->harmonic) geo_topo_vfield_free(&b->out_field); /* the inward flow uses G_in */
    join_if_done(b);
    if (!rc) rc = inner_field(b, in_margin, 0, err);
    r->harmonic_used = b->harmonic;
    phase_progress(&(phase){o, 0.3, 0.2}, 1.0);
    /* inward, into slices N_in .. 0 */
    ph = (phase){o, 0.5, 0.5};
    for (int attempt = 0; attempt < 2 && !rc; attempt++) {
        if (b->inner_ac) {
            rc = join_system(b, err);
            if (!rc) rc = ac_stack(b, &b->G_in, a, n_in, n_in, -1, &ph, err);
        } else {
            const double step = (b->harmonic || o->fix_inner_forward_euler_sign) ? a : -a;
            double t0 = geo_wall_seconds();
            rc = fe_stack(b, &b->G_in, step, n_in, w, n_in, -1, &ph, err);
            r->t_inner_steps += geo_wall_seconds() - t0;
        }
        if (rc != GEO_TOPO_OUTSIDE_BOX) break;
        rc = inner_field(b, 0, 1, err);
    }
    if (rc) return rc == GEO_TOPO_OUTSIDE_BOX ? UF_ERR(err, UF_EINTERNAL, NULL, "a point left the whole field") : rc;
    /* un-pad and clip to the original box */
    const double hi[3] = {(double)b->in->dims[0] - 1, (double)b->in->dims[1] - 1, (double)b->in->dims[2] - 1};
    const size_t nT = slice * (size_t)r->D;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t k = 0; k < nT; k++) {
        double v = r->T[k] - b->pad;
        const double h = hi[k % 3];
        r->T[k] = v < 0.0 ? 0.0 : v > h ? h : v;
    }
    return 0;
}

int geo_topo_build_space(const geo_topo_space_inputs *in, const geo_topo_space_opts *o, geo_topo_space_result *out,
                         uf_error *err) {
    geo_topo_space_result_free(out);
    out->hausdorff = NAN;
    int rc = check_inputs(in, o, err);
    if (rc) return rc;
    build b = {.in = in, .o = o, .r = out, .M = in->M, .N = in->N, .harmonic = o->inner_harmonic,
               .inner_ac = o->inner_method == GEO_TOPO_ACTIVE_CONTOURS, .outer_ac = o->outer_method == GEO_TOPO_ACTIVE_CONTOURS};
    double t0 = geo_wall_seconds();
    rc = run(&b, err);
    join_system(&b, NULL); /* after an error: the thread still has to finish */
    geo_topo_flow_free(b.flow);
    if (b.B != in->Sref_binary) free(b.B);
    free(b.X0), free(b.V0), free(b.F);
    geo_topo_vfield_free(&b.out_field);
    geo_topo_vfield_free(&b.in_field);
    out->t_total = geo_wall_seconds() - t0;
    if (rc) {
        const double h = out->hausdorff;
        geo_topo_space_result_free(out);
        out->hausdorff = h;
    }
    if (!rc && o->progress) o->progress(o->user, 1.0);
    return rc;
}
