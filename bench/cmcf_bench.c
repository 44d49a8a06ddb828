/* bench/cmcf_bench.c: seconds per cMCF iteration, split into assembly, factorisation, solve
 * and the curvature measures, for each solver path and ordering, on the oracle meshes and on
 * a ≥ 100k-vertex mesh (blobby_vox midpoint-subdivided three times: 129,602 vertices).
 *
 *   cmcf_bench [SHARED_DIR] [--cell OBJ] [--dump DIR] [--small] [--quick]
 * --cell adds the bundled cell (data/bleb_cell.obj, 50 steps); --small skips the big mesh;
 * --quick runs only the path the stage picks for 'pardiso' (direct below 20k vertices, CG
 * above).  CPU seconds are per thread doing each part (OMP_NUM_THREADS=1 for the serial
 * figures); 'wall' is wall seconds per step, where the measures overlap the solves when
 * there are two threads.
 * --dump DIR writes each mesh's first-step system (A = M − δL, B = M·U) as Matrix Market
 * files DIR/<mesh>/{A,B}.mtx for bench/cmcf_bench_scipy.py DIR/<mesh>, which times scipy's
 * spsolve (the reference's solver) on it: run on the same machine and day, it relates the
 * oracle's timings to today's load.  Figures, not pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "stages/core/curvature/cmcf.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/io/mesh_io.h"

/* 4-to-1 midpoint subdivision (no smoothing) */
static int subdivide(geo_mesh *m, uf_error *err) {
    geo_csc P = {0};
    if (geo_laplacian_pattern(m->nv, m->F, m->nf, &P, err)) return -1;
    int *mid = malloc(sizeof *mid * (size_t)P.p[P.n]), nv = m->nv;
    for (int k = 0; k < P.p[P.n]; k++) mid[k] = -1;
    for (int j = 0; j < P.n; j++)
        for (int k = P.p[j]; k < P.p[j + 1]; k++)
            if (P.i[k] > j) mid[k] = nv++;
    double *V = malloc(sizeof *V * 3 * (size_t)nv);
    int32_t *F = malloc(sizeof *F * 12 * (size_t)m->nf);
    memcpy(V, m->V, sizeof *V * 3 * (size_t)m->nv);
    for (int j = 0; j < P.n; j++)
        for (int k = P.p[j]; k < P.p[j + 1]; k++)
            if (P.i[k] > j)
                for (int d = 0; d < 3; d++) V[3 * mid[k] + d] = 0.5 * (m->V[3 * j + d] + m->V[3 * P.i[k] + d]);
    for (int f = 0; f < m->nf; f++) {
        int32_t c[3], e[3];
        for (int q = 0; q < 3; q++) c[q] = m->F[3 * f + q];
        for (int q = 0; q < 3; q++) {
            int a = c[q] < c[(q + 1) % 3] ? c[q] : c[(q + 1) % 3], b = c[q] ^ c[(q + 1) % 3] ^ a;
            int k = P.p[a];
            while (P.i[k] != b) k++;
            e[q] = mid[k];
        }
        int32_t t[12] = {c[0], e[0], e[2], c[1], e[1], e[0], c[2], e[2], e[1], e[0], e[1], e[2]};
        memcpy(F + 12 * f, t, sizeof t);
    }
    free(m->V), free(m->F), free(mid);
    geo_csc_free(&P);
    m->V = V, m->F = F, m->nf *= 4, m->nv = nv;
    free(m->rgba), m->rgba = NULL;
    return 0;
}

static void run(const char *label, const geo_mesh *m, int iters, geo_cmcf_solver s, geo_ordering o,
                int super, const geo_cmcf_result *ref) {
    geo_cmcf_opts op = geo_cmcf_opts_default();
    op.max_iter = iters, op.delta = 1e-4, op.solver = s, op.ordering = o, op.supernodal = super;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    if (geo_cmcf(m->V, m->nv, m->F, m->nf, &op, &r, &err)) {
        printf("%s: error %s\n", label, err.msg);
        return;
    }
    double k = r.n_iter, tot = r.t_assembly + r.t_factor + r.t_solve + r.t_measures;
    double dev = 0;
    if (ref)
        for (size_t q = 0; q < 3 * (size_t)m->nv * (size_t)(r.n_iter + 1); q++)
            dev = fmax(dev, fabs(r.Usteps[q] - ref->Usteps[q]) / (fabs(ref->Usteps[q]) + 1e-300 + 1.0));
    printf("%-10s %6d %-6s %-7s %7.3f  %8.5f %8.5f %8.5f %8.5f | %8.5f %8.5f %8.5f  %4d %5d  %.1e\n", label, m->nv,
           s == GEO_CMCF_PCG ? "pcg" : super ? "super" : "direct", geo_ordering_name(o), r.t_setup, r.t_assembly / k, r.t_factor / k,
           r.t_solve / k, r.t_measures / k, (tot - r.t_measures) / k, tot / k, r.t_wall / k, r.refactorisations,
           r.cg_iterations, dev);
    geo_cmcf_result_free(&r);
}

static void bench_mesh(const char *label, const geo_mesh *m, int iters, int quick) {
    if (quick) {
        run(label, m, iters, m->nv >= 20000 ? GEO_CMCF_PCG : GEO_CMCF_CHOLMOD, GEO_ORDER_NESDIS, 0, NULL);
        return;
    }
    geo_cmcf_opts op = geo_cmcf_opts_default();
    op.max_iter = iters, op.delta = 1e-4;
    geo_cmcf_result ref;
    uf_error err;
    uf_error_clear(&err);
    if (geo_cmcf(m->V, m->nv, m->F, m->nf, &op, &ref, &err)) {
        printf("%s: error %s\n", label, err.msg);
        return;
    }
    for (int o = 0; o < 3; o++) run(label, m, iters, GEO_CMCF_CHOLMOD, (geo_ordering)o, 0, &ref);
    run(label, m, iters, GEO_CMCF_CHOLMOD, GEO_ORDER_METIS, 1, &ref);
    run(label, m, iters, GEO_CMCF_PCG, GEO_ORDER_NESDIS, 0, &ref);
    run(label, m, iters, GEO_CMCF_PCG, GEO_ORDER_METIS, 0, &ref);
    geo_cmcf_result_free(&ref);
}

static void dump(const geo_mesh *m, const char *root, const char *label) {
    char dir[2048];
    snprintf(dir, sizeof dir, "%.1000s/%.64s", root, label);
    mkdir(root, 0777); /* the folder and its per-mesh subfolder; either may exist */
    mkdir(dir, 0777);
    geo_csc L = {0};
    uf_error err;
    uf_error_clear(&err);
    geo_cotmatrix(m->V, m->nv, m->F, m->nf, &L, &err);
    double vmax = -INFINITY, *M = malloc(sizeof *M * (size_t)m->nv), *U = malloc(sizeof *U * 3 * (size_t)m->nv);
    for (int k = 0; k < 3 * m->nv; k++) vmax = fmax(vmax, m->V[k]);
    for (int k = 0; k < 3 * m->nv; k++) U[k] = m->V[k] / vmax;
    geo_massmatrix_barycentric(U, m->nv, m->F, m->nf, M);
    char p[4096];
    snprintf(p, sizeof p, "%s/A.mtx", dir);
    FILE *f = fopen(p, "w");
    if (!f) {
        fprintf(stderr, "cmcf_bench: cannot write %s\n", p);
        free(M), free(U), geo_csc_free(&L);
        return;
    }
    fprintf(f, "%%%%MatrixMarket matrix coordinate real general\n%d %d %d\n", L.n, L.n, L.p[L.n]);
    for (int j = 0; j < L.n; j++)
        for (int k = L.p[j]; k < L.p[j + 1]; k++)
            fprintf(f, "%d %d %.17g\n", L.i[k] + 1, j + 1, (L.i[k] == j ? M[j] : 0.0) - 1e-4 * L.x[k]);
    fclose(f);
    snprintf(p, sizeof p, "%s/B.mtx", dir);
    f = fopen(p, "w");
    if (!f) {
        fprintf(stderr, "cmcf_bench: cannot write %s\n", p);
        free(M), free(U), geo_csc_free(&L);
        return;
    }
    fprintf(f, "%%%%MatrixMarket matrix array real general\n%d 3\n", m->nv);
    for (int d = 0; d < 3; d++)
        for (int i = 0; i < m->nv; i++) fprintf(f, "%.17g\n", M[i] * U[3 * i + d]);
    fclose(f);
    free(M), free(U);
    geo_csc_free(&L);
}

int main(int argc, char **argv) {
    const char *shared = argc > 1 && strncmp(argv[1], "--", 2) ? argv[1] : "../shared";
    const char *dumpdir = NULL, *cell = NULL;
    int small = 0, quick = 0;
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--dump") && k + 1 < argc) dumpdir = argv[k + 1];
        if (!strcmp(argv[k], "--cell") && k + 1 < argc) cell = argv[k + 1];
        small |= !strcmp(argv[k], "--small");
        quick |= !strcmp(argv[k], "--quick");
    }
    printf("CPU seconds per iteration (δ = 1e-4); setup (once: L, rings, analysis) in seconds; 'core' =\n"
           "assembly + factor + solve, 'total' adds the measures;\n"
           "refac = factorisations, cg = CG iterations in all, dev = max |X − X_direct,nesdis| / (|X| + 1)\n");
    printf("%-10s %6s %-6s %-7s %7s  %8s %8s %8s %8s | %8s %8s %8s  %4s %5s  %s\n", "mesh", "nv", "path", "order",
           "setup", "assembly", "factor", "solve", "measures", "core", "total", "wall", "refac", "cg", "dev");
    const char *names[] = {"blobby_vox", "knot_vox"};
    geo_mesh big;
    geo_mesh_init(&big);
    for (int t = 0; t < 2; t++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/reference/oracle/%s/%s.obj", shared, names[t], names[t]);
        geo_mesh m;
        geo_mesh_init(&m);
        uf_error err;
        uf_error_clear(&err);
        if (geo_mesh_read(path, &m, &err)) {
            printf("%s: %s\n", path, err.msg);
            continue;
        }
        if (dumpdir) dump(&m, dumpdir, names[t]);
        bench_mesh(names[t], &m, 50, quick);
        if (t == 0) geo_mesh_copy(&big, &m, &err);
        geo_mesh_free(&m);
    }
    uf_error err;
    uf_error_clear(&err);
    if (cell) {
        geo_mesh m;
        geo_mesh_init(&m);
        if (geo_mesh_read(cell, &m, &err)) printf("%s: %s\n", cell, err.msg);
        else {
            if (dumpdir) dump(&m, dumpdir, "bleb_cell");
            bench_mesh("bleb_cell", &m, 50, quick);
        }
        geo_mesh_free(&m);
    }
    if (big.nv && !small) {
        for (int s = 0; s < 3; s++) subdivide(&big, &err);
        if (dumpdir) dump(&big, dumpdir, "blobby_x64");
        bench_mesh("blobby×64", &big, 10, quick);
    }
    geo_mesh_free(&big);
    return 0;
}
