/* stages/core/sphere/tutte_sphere.c: the iterative Tutte spherical map of u-Unwrap3D and the
 * sphere primitives (reprojection about the surface centroid of stages/core/base/face_measures.h,
 * inverted-face count) Steps 2 and 3 share.
 *
 * Per iteration the robust lumped mass of the current sphere is the only thing that changes
 * (for a closed oriented manifold the single-sheet intrinsic Delaunay mass of
 * stages/core/sparse/intrinsic_mass.h, equal to robust_laplacian's M to rounding; otherwise
 * robust_laplacian.h's tufted cover, its L discarded as the reference does): the system
 * M + deltaL·(D − A) keeps the pattern of the vertex adjacency plus the diagonal, so CHOLMOD
 * analyses it once and refactorises numerically each iteration, or, on large meshes, solves
 * by CG preconditioned with an earlier factor (stages/core/sparse/mass_laplacian_solve.h).
 */
#include "stages/core/sphere/tutte_sphere.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/clock.h"
#include "stages/core/base/face_measures.h"
#include "stages/core/base/vec3.h"
#include "stages/core/sparse/intrinsic_mass.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/sparse/robust_laplacian.h"
#include "stages/core/sparse/mass_laplacian_solve.h"

void geo_sphere_project(double *V, int nv, const int32_t *F, int nf, double scale, double eps, int centre) {
    double c[3] = {0, 0, 0};
    if (centre) geo_surface_centroid(V, F, nf, c);
    for (int i = 0; i < nv; i++) {
        double *p = V + 3 * (size_t)i, n = 0;
        for (int d = 0; d < 3; d++) p[d] -= c[d], n += p[d] * p[d];
        n = sqrt(n) + eps;
        for (int d = 0; d < 3; d++) p[d] = scale * p[d] / n;
    }
}

/* b·n̂ < 0 with n̂ = x/|x|, x = (u1−u0)×(u2−u0); |x| ≤ 1e-13 gives n̂ = 0 (trimesh). */
int geo_count_inverted_faces(const double *U, const int32_t *F, int nf, int flip) {
    int count = 0;
    for (int f = 0; f < nf; f++) {
        const double *p0 = U + 3 * (size_t)F[3 * f], *p1 = U + 3 * (size_t)F[3 * f + 1], *p2 = U + 3 * (size_t)F[3 * f + 2];
        double a[3], b[3], x[3], bc = 0, nx = 0;
        for (int d = 0; d < 3; d++) a[d] = p1[d] - p0[d], b[d] = p2[d] - p0[d];
        geo_vec3_cross(a, b, x);
        for (int d = 0; d < 3; d++) nx += x[d] * x[d];
        nx = sqrt(nx);
        if (!(nx > 1e-13)) continue;
        for (int d = 0; d < 3; d++) bc += (p0[d] + p1[d] + p2[d]) / 3.0 * (flip ? -x[d] : x[d]) / nx;
        count += bc < 0;
    }
    return count;
}

geo_tutte_opts geo_tutte_opts_default(void) {
    geo_tutte_opts o;
    memset(&o, 0, sizeof o);
    o.deltaL = 5e-3, o.min_iter = 10, o.max_iter = 25, o.mollify_factor = 1e-5, o.scale = 1.0;
    return o;
}

void geo_tutte_result_free(geo_tutte_result *r) {
    if (!r) return;
    free(r->U), free(r->n_inverted), free(r->iter_seconds), free(r->n_flips);
    memset(r, 0, sizeof *r);
}

static int check_inputs(int nv, const int32_t *F, int nf, const geo_tutte_opts *o, uf_error *err) {
    if (!(o->deltaL >= 0) || !isfinite(o->deltaL))
        return UF_ERR(err, UF_EINVAL, NULL, "'deltaL' must be finite and >= 0, got %g", o->deltaL);
    if (!(o->scale > 0) || !isfinite(o->scale))
        return UF_ERR(err, UF_EINVAL, NULL, "'scale' must be finite and > 0, got %g", o->scale);
    if (!(o->mollify_factor >= 0))
        return UF_ERR(err, UF_EINVAL, NULL, "'mollify_factor' must be >= 0, got %g", o->mollify_factor);
    if (o->max_iter < 1 || o->min_iter < 0)
        return UF_ERR(err, UF_EINVAL, NULL, "need 'max_iter' >= 1 and 'min_iter' >= 0, got %d and %d", o->max_iter, o->min_iter);
    if (nv < 4 || nf < 4) return UF_ERR(err, UF_EINVAL, NULL, "the mesh is too small (%d vertices, %d faces)", nv, nf);
    char *seen = calloc((size_t)nv, 1);
    if (!seen) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    for (int k = 0; k < 3 * nf; k++) {
        if (F[k] < 0 || F[k] >= nv) {
            free(seen);
            return UF_ERR(err, UF_EINVAL, NULL, "face %d has vertex index %d out of range", k / 3, F[k]);
        }
        seen[F[k]] = 1;
    }
    int missing = -1;
    for (int i = 0; i < nv && missing < 0; i++) if (!seen[i]) missing = i;
    free(seen);
    if (missing >= 0)
        return UF_ERR(err, UF_EINVAL, NULL, "vertex %d is in no face (remove unreferenced vertices first)", missing);
    return 0;
}

/* The graph Laplacian L_u = A − D in the cotangent pattern (unique edges, diagonal). */
static void graph_laplacian_values(geo_csc *L) {
    for (int j = 0; j < L->n; j++) {
        int deg = L->p[j + 1] - L->p[j] - 1;
        for (int k = L->p[j]; k < L->p[j + 1]; k++) L->x[k] = L->i[k] == j ? -(double)deg : 1.0;
    }
}

/* M_rob(U): the single-sheet intrinsic Delaunay mass when the mesh is a closed oriented
 * manifold (g), else the tufted-cover construction of robust_laplacian.h. */
static int robust_mass(geo_intrinsic *g, const double *U, int nv, const int32_t *F, int nf, double mollify,
                       double *M, long *flips, uf_error *err) {
    if (g) return geo_intrinsic_delaunay_mass(g, U, mollify, M, flips, err);
    geo_csc Lr = {0};
    geo_robust_stats st = {0};
    int rc = geo_robust_laplacian_stats(U, nv, F, nf, mollify, &Lr, M, &st, err);
    geo_csc_free(&Lr);
    *flips = st.flips;
    return rc;
}

/* One iteration: M = M_rob(U); solve (M − deltaL·L_u)·W = M·U; U ← reprojected W; count. */
static int iterate(double *U, int nv, const int32_t *F, int nf, const geo_tutte_opts *o, geo_sphere_solver *ss,
                   geo_intrinsic *g, const geo_csc *Lu, double *M, double *B, double *X, geo_tutte_result *r,
                   uf_error *err) {
    double t0 = geo_wall_seconds();
    int rc = robust_mass(g, U, nv, F, nf, o->mollify_factor, M, &r->n_flips[r->n_iter], err);
    if (rc) return rc;
    double t1 = geo_wall_seconds();
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) {
            B[(size_t)d * nv + i] = M[i] * U[3 * (size_t)i + d];
            X[(size_t)d * nv + i] = U[3 * (size_t)i + d]; /* the PCG guess */
        }
    rc = geo_sphere_solve(ss, M, -o->deltaL, Lu, B, X, err);
    double t2 = geo_wall_seconds();
    if (rc) return rc;
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) U[3 * (size_t)i + d] = X[(size_t)d * nv + i];
    geo_sphere_project(U, nv, F, nf, o->scale, 1e-12, 1);
    for (size_t k = 0; k < 3 * (size_t)nv; k++)
        if (!isfinite(U[k])) return UF_ERR(err, UF_ENUMERIC, NULL, "the sphere became non-finite at iteration %d", r->n_iter);
    r->n_inverted[r->n_iter] = geo_count_inverted_faces(U, F, nf, r->input_inverted);
    double t3 = geo_wall_seconds();
    r->t_mass += t1 - t0, r->t_solve += t2 - t1, r->t_other += t3 - t2;
    r->iter_seconds[r->n_iter] = t3 - t0;
    r->n_iter++;
    return 0;
}

int geo_tutte_sphere(const double *V, int nv, const int32_t *F, int nf, const geo_tutte_opts *o,
                     geo_tutte_result *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    int rc = check_inputs(nv, F, nf, o, err);
    if (rc) return rc;
    double t0 = geo_wall_seconds();
    out->nv = nv;
    out->U = malloc(sizeof *out->U * 3 * (size_t)nv);
    out->n_inverted = calloc((size_t)o->max_iter, sizeof *out->n_inverted);
    out->iter_seconds = calloc((size_t)o->max_iter, sizeof *out->iter_seconds);
    out->n_flips = calloc((size_t)o->max_iter, sizeof *out->n_flips);
    double *M = malloc(sizeof *M * (size_t)nv), *B = malloc(sizeof *B * 3 * (size_t)nv), *X = malloc(sizeof *X * 3 * (size_t)nv);
    geo_csc Lu = {0};
    geo_sphere_solver ss = {0};
    geo_intrinsic *g = NULL;
    if (!out->U || !out->n_inverted || !out->iter_seconds || !out->n_flips || !M || !B || !X)
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    /* steps 1–3: orientation, radial projection about the input's centroid, L_u */
    if (!rc) {
        out->input_inverted = geo_signed_volume(V, F, nf) < 0;
        memcpy(out->U, V, sizeof *out->U * 3 * (size_t)nv);
        geo_sphere_project(out->U, nv, F, nf, o->scale, 1e-20, 1);
        rc = geo_laplacian_pattern(nv, F, nf, &Lu, err);
    }
    if (!rc) {
        graph_laplacian_values(&Lu);
        int big = nv >= GEO_SPHERE_PCG_MIN_VERTICES;
        geo_spd_opts so = {big ? GEO_ORDER_NESDIS : GEO_ORDER_AMD, 0}; /* simplicial: cheaper CG solves */
        ss.s = geo_spd_new(&Lu, &so, err);
        ss.pcg = nv >= GEO_SPHERE_PCG_MIN_VERTICES;
        if (!ss.s) rc = err->code ? err->code : UF_ENOMEM;
    }
    if (!rc) { /* not a closed oriented manifold: the tufted cover handles it */
        uf_error e2 = {0};
        g = geo_intrinsic_new(F, nf, nv, &e2);
        out->tufted_cover = g == NULL;
    }
    out->t_setup = geo_wall_seconds() - t0;
    /* step 4: iterate until count 0 after min_iter, or max_iter */
    for (int ii = 0; !rc && ii < o->max_iter; ii++) {
        if (o->cancelled && o->cancelled(o->user)) rc = UF_ERR(err, UF_ECANCEL, NULL, "cancelled at iteration %d", ii);
        if (!rc) rc = iterate(out->U, nv, F, nf, o, &ss, g, &Lu, M, B, X, out, err);
        if (!rc && o->progress) o->progress(o->user, (double)(ii + 1) / o->max_iter);
        if (!rc && out->n_inverted[ii] == 0 && ii >= o->min_iter) break;
    }
    if (rc) uf_error_context(err, "in the Tutte spherical map");
    out->factorisations = ss.factorisations, out->cg_iterations = ss.cg_iterations, out->lu_solves = ss.lu_solves;
    geo_spd_free(ss.s);
    geo_intrinsic_free(g);
    geo_csc_free(&Lu);
    free(M), free(B), free(X);
    if (rc) geo_tutte_result_free(out);
    return rc;
}
