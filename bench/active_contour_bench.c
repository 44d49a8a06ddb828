/* bench/active_contour_bench.c: the solvers of one active-contour epoch S·U = U + lr·g on the
 * shrinkwrap's own meshes, S = I − αL + βL² (α 0.1, β 0.5: the seed's), CPU and wall seconds.
 *
 *   active_contour_bench MESH ALPHA [--offset O] [--min-size N] [--remesh]
 * The mesh of epoch 0: one alpha wrap of MESH's vertices at ALPHA (offset O, default 0.1; the
 * shrinkwrap bench prints the alpha its search used), midpoint-subdivided to ≥ N vertices
 * (default 40000); --remesh: that of a later epoch (ACVD remesh, then subdivided again).
 * For each variant: analysis, factorisation and 10 solves of 3 right-hand sides, the factor's
 * nonzeros and the largest difference of the solution from the first variant's.
 * Figures, not pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/clock.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/core/remesh/upsample.h"
#include "stages/core/shrinkwrap/active_contour.h"
#include "stages/core/shrinkwrap/alphawrap_genus0.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/sparse/shifted_ldl.h"
#include "stages/core/sparse/sparse.h"

static int subdivide_to(geo_mesh *m, int min_size, uf_error *err) {
    while (m->nv < min_size) {
        double *V;
        int32_t *F;
        int nv, nf;
        if (geo_upsample(m->V, m->nv, m->F, m->nf, GEO_UPSAMPLE_INPLANE, &V, &nv, &F, &nf, err)) return 1;
        geo_mesh_free(m);
        m->V = V, m->F = F, m->nv = nv, m->nf = nf;
    }
    return 0;
}

typedef struct variant {
    const char *name;
    geo_ordering ordering;
    int supernodal;
} variant;

int main(int argc, char **argv) {
    const char *path = NULL;
    double alpha = 0, offset = 0.1;
    int min_size = 40000, remesh = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--offset") && i + 1 < argc) offset = atof(argv[++i]);
        else if (!strcmp(argv[i], "--min-size") && i + 1 < argc) min_size = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--remesh")) remesh = 1;
        else if (!path) path = argv[i];
        else alpha = atof(argv[i]);
    }
    if (!path || !(alpha > 0)) {
        fprintf(stderr, "usage: active_contour_bench MESH ALPHA [--offset O] [--min-size N] [--remesh]\n");
        return 2;
    }
    uf_error err = {0};
    geo_mesh in, w;
    geo_mesh_init(&in), geo_mesh_init(&w);
    geo_alphawrap_info info;
    if (geo_mesh_read(path, &in, &err) || geo_alphawrap_once(in.V, in.nv, alpha, offset, &w, &info, &err) ||
        subdivide_to(&w, min_size, &err) || (remesh && geo_mesh_remesh_pyacvd(&w, 0.5, 1, 100, &err)) ||
        subdivide_to(&w, min_size, &err)) {
        fprintf(stderr, "active_contour_bench: %s\n", err.msg);
        return 1;
    }
    int n = w.nv;
    geo_active_contour_opts o = geo_active_contour_opts_default();
    o.alpha = 0.1, o.beta = 0.5;
    geo_csc S = {0}, L = {0};
    double c0 = geo_process_cpu_seconds(), t0 = geo_wall_seconds();
    if (geo_active_contour_system(w.V, n, w.F, w.nf, &o, &S, &err) || geo_cotmatrix(w.V, n, w.F, w.nf, &L, &err)) {
        fprintf(stderr, "active_contour_bench: %s\n", err.msg);
        return 1;
    }
    printf("%s wrapped at alpha %g: %d vertices%s; S nnz %d (assembly %.3f s cpu, %.3f s wall)\n", path, alpha, n,
           remesh ? " (remeshed)" : "", S.p[n], geo_process_cpu_seconds() - c0, geo_wall_seconds() - t0);
    double *B = malloc(sizeof *B * 3 * (size_t)n), *X = malloc(sizeof *X * 3 * (size_t)n);
    double *X0 = malloc(sizeof *X0 * 3 * (size_t)n), *zero = calloc((size_t)n, sizeof *zero);
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) B[(size_t)c * n + i] = w.V[3 * (size_t)i + c] + 0.5;
    const variant vs[] = {{"metis supernodal", GEO_ORDER_METIS, 1},
                          {"metis simplicial", GEO_ORDER_METIS, 0},
                          {"amd supernodal", GEO_ORDER_AMD, 1}};
    int nvar = getenv("AC_BENCH_ALL") ? 3 : 2; /* AMD loses on fill: only on request */
    for (int v = 0; v < nvar; v++) {
        geo_spd_opts so = {vs[v].ordering, vs[v].supernodal};
        double a0 = geo_process_cpu_seconds(), w0 = geo_wall_seconds();
        geo_spd *sp = geo_spd_new(&S, &so, &err);
        double a1 = geo_process_cpu_seconds(), w1 = geo_wall_seconds();
        if (!sp) {
            fprintf(stderr, "active_contour_bench: %s\n", err.msg);
            return 1;
        }
        geo_spd_set(sp, zero, 1.0, &S);
        if (geo_spd_factor(sp, &err)) {
            fprintf(stderr, "active_contour_bench: %s\n", err.msg);
            return 1;
        }
        double a2 = geo_process_cpu_seconds(), w2 = geo_wall_seconds();
        for (int k = 0; k < 10; k++) geo_spd_solve(sp, B, 3, X, &err);
        double a3 = geo_process_cpu_seconds(), w3 = geo_wall_seconds();
        double d = 0, m = 0;
        if (v == 0) memcpy(X0, X, sizeof *X * 3 * (size_t)n);
        for (size_t k = 0; k < 3 * (size_t)n; k++) d = fmax(d, fabs(X[k] - X0[k])), m = fmax(m, fabs(X0[k]));
        printf("  %-26s analyse %.3f/%.3f  factor %.3f/%.3f (nnz %.4g)  10 solves %.3f/%.3f  total %.3f/%.3f s "
               "cpu/wall; vs first %.1e\n",
               vs[v].name, a1 - a0, w1 - w0, a2 - a1, w2 - w1, geo_spd_get_stats(sp).nnz_factor, a3 - a2, w3 - w2,
               a3 - a0, w3 - w0, d / m);
        geo_spd_free(sp);
    }
    /* the shifted complex 1-ring solve of active_contour.h (METIS order of L) */
    {
        double sr = o.alpha / (2 * o.beta), si = sqrt(4 * o.beta * o.gamma - o.alpha * o.alpha) / (2 * o.beta);
        double a0 = geo_process_cpu_seconds(), w0 = geo_wall_seconds();
        geo_spd_opts so = {GEO_ORDER_METIS, 0};
        geo_spd *ord = geo_spd_new(&L, &so, &err);
        double a1 = geo_process_cpu_seconds(), w1 = geo_wall_seconds();
        geo_shifted_ldl *f = ord ? geo_shifted_ldl_new(&L, geo_spd_perm(ord), sr, si, &err) : NULL;
        geo_spd_free(ord);
        double a2 = geo_process_cpu_seconds(), w2 = geo_wall_seconds();
        if (!f) {
            fprintf(stderr, "active_contour_bench: %s\n", err.msg);
            return 1;
        }
        for (int k = 0; k < 10; k++) geo_shifted_ldl_solve_im(f, B, 3, 1.0 / (o.beta * si), X, &err);
        double a3 = geo_process_cpu_seconds(), w3 = geo_wall_seconds();
        double d = 0, m = 0;
        for (size_t k = 0; k < 3 * (size_t)n; k++) d = fmax(d, fabs(X[k] - X0[k])), m = fmax(m, fabs(X0[k]));
        printf("  %-26s analyse %.3f/%.3f  factor %.3f/%.3f (nnz %.4g cplx)  10 solves %.3f/%.3f  total %.3f/%.3f s "
               "cpu/wall; vs first %.1e\n",
               "shifted 1-ring (complex)", a1 - a0, w1 - w0, a2 - a1, w2 - w1, geo_shifted_ldl_nnz(f), a3 - a2, w3 - w2,
               a3 - a0, w3 - w0, d / m);
        geo_shifted_ldl_free(f);
    }
    /* the 1-ring I − L (a complex shifted solve has its pattern) */
    for (int v = 0; v < 2; v++) {
        geo_spd_opts so = {v ? GEO_ORDER_AMD : GEO_ORDER_METIS, 0};
        double *one = malloc(sizeof *one * (size_t)n);
        for (int i = 0; i < n; i++) one[i] = 1;
        double a0 = geo_process_cpu_seconds(), w0 = geo_wall_seconds();
        geo_spd *sp = geo_spd_new(&L, &so, &err);
        double a1 = geo_process_cpu_seconds(), w1 = geo_wall_seconds();
        geo_spd_set(sp, one, -1.0, &L);
        geo_spd_factor(sp, &err);
        double a2 = geo_process_cpu_seconds(), w2 = geo_wall_seconds();
        for (int k = 0; k < 10; k++) geo_spd_solve(sp, B, 3, X, &err);
        double a3 = geo_process_cpu_seconds(), w3 = geo_wall_seconds();
        printf("  1-ring I - L, %-6s simpl. analyse %.3f/%.3f  factor %.3f/%.3f (nnz %.4g)  10 solves %.3f/%.3f\n",
               geo_ordering_name(so.ordering), a1 - a0, w1 - w0, a2 - a1, w2 - w1, geo_spd_get_stats(sp).nnz_factor,
               a3 - a2, w3 - w2);
        geo_spd_free(sp), free(one);
    }
    free(B), free(X), free(X0), free(zero);
    geo_csc_free(&S), geo_csc_free(&L);
    geo_mesh_free(&w), geo_mesh_free(&in);
    return 0;
}
