/* bench/sphere_bench.c: seconds per iteration and in total of Step 2 (iterative Tutte map)
 * and Step 3 (area-distortion relaxation) on blobby_vox's S_ref (the oracle's input, seed
 * parameters, against the reference's own timings in oracle summary.json), on the bundled
 * cell's S_ref (data/bleb_cell.obj after `--cell-steps` cMCF steps, when it is genus 0; the
 * bundled cell has Euler number −2, so the seed's genus-0 shrinkwrap would come first) and on
 * a ≥ 100k-vertex mesh (blobby_vox's S_ref midpoint-subdivided three times: 129,602
 * vertices; bench/sphere_bench_scipy.py times the reference's spsolve on the same systems).
 *
 *   sphere_bench [SHARED_DIR] [--cell OBJ] [--cell-steps K] [--small]
 * Step 3 is timed as the stage runs (stops at the first rise, the seed's pick; capped at 40
 * iterations on the large meshes) and, on blobby_vox, for 100 fixed iterations
 * (run_to_max_iter) for a per-iteration figure comparable with the reference's.  Figures,
 * not pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stages/core/sphere/area_distortion_flow.h"
#include "stages/core/curvature/cmcf.h"
#include "stages/core/sparse/laplacian.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/sphere/tutte_sphere.h"

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* 4-to-1 midpoint subdivision (flat: the surface is unchanged) */
static int subdivide(geo_mesh *m, uf_error *err) {
    geo_csc P = {0};
    if (geo_laplacian_pattern(m->nv, m->F, m->nf, &P, err)) return -1;
    int *mid = malloc(sizeof *mid * (size_t)P.p[P.n]), nv = m->nv;
    for (int j = 0; j < P.n; j++)
        for (int k = P.p[j]; k < P.p[j + 1]; k++) mid[k] = P.i[k] > j ? nv++ : -1;
    double *V = malloc(sizeof *V * 3 * (size_t)nv);
    int32_t *F = malloc(sizeof *F * 12 * (size_t)m->nf);
    memcpy(V, m->V, sizeof *V * 3 * (size_t)m->nv);
    for (int j = 0; j < P.n; j++)
        for (int k = P.p[j]; k < P.p[j + 1]; k++)
            if (mid[k] >= 0)
                for (int d = 0; d < 3; d++) V[3 * mid[k] + d] = 0.5 * (m->V[3 * j + d] + m->V[3 * P.i[k] + d]);
    for (int f = 0; f < m->nf; f++) {
        int32_t c[3], e[3];
        for (int q = 0; q < 3; q++) c[q] = m->F[3 * f + q];
        for (int q = 0; q < 3; q++) {
            int a = c[q] < c[(q + 1) % 3] ? c[q] : c[(q + 1) % 3], b = c[q] ^ c[(q + 1) % 3] ^ a, k = P.p[a];
            while (P.i[k] != b) k++;
            e[q] = mid[k];
        }
        int32_t t[12] = {c[0], e[0], e[2], c[1], e[1], e[0], c[2], e[2], e[1], e[0], e[1], e[2]};
        memcpy(F + 12 * f, t, sizeof t);
    }
    free(m->V), free(m->F), free(mid);
    geo_csc_free(&P);
    m->V = V, m->F = F, m->nf *= 4, m->nv = nv;
    return 0;
}

/* S_ref of blobby_vox: cMCF_vertices and faces of step1_cMCF.mat */
static int load_sref(const char *shared, geo_mesh *m, uf_error *err) {
    char p[2048];
    snprintf(p, sizeof p, "%s/reference/oracle/blobby_vox/step1_cMCF.mat", shared);
    geo_record *r = geo_record_read_mat(p, err);
    if (!r) return -1;
    const geo_field *v = geo_record_get(r, "cMCF_vertices"), *f = geo_record_get(r, "faces");
    if (!v || !f || v->cls != GEO_CLASS_DOUBLE || f->cls != GEO_CLASS_INT64) {
        geo_record_free(r);
        return UF_ERR(err, UF_EINVAL, NULL, "unexpected step1_cMCF.mat");
    }
    int nv = (int)v->dims[0], nf = (int)f->dims[0];
    if (geo_mesh_alloc(m, nv, nf, err)) return -1;
    for (int i = 0; i < nv; i++)
        for (int d = 0; d < 3; d++) m->V[3 * i + d] = ((const double *)v->data)[d * nv + i];
    for (int i = 0; i < nf; i++)
        for (int d = 0; d < 3; d++) m->F[3 * i + d] = (int32_t)((const int64_t *)f->data)[d * nf + i];
    geo_record_free(r);
    return 0;
}

static void bench(const char *label, const geo_mesh *m, int relax_max, int fixed_iters, double ref_tutte, double ref_tutte_it,
                  double ref_relax, double ref_relax_it) {
    uf_error err;
    uf_error_clear(&err);
    geo_tutte_opts to = geo_tutte_opts_default();
    to.min_iter = 5;
    geo_tutte_result t;
    double t0 = now();
    if (geo_tutte_sphere(m->V, m->nv, m->F, m->nf, &to, &t, &err)) {
        printf("%s: tutte error: %s\n", label, err.msg);
        return;
    }
    double tt = now() - t0;
    printf("%-14s %7d  tutte: %2d it, inverted last %d, %.4f s total (setup %.4f; per it: mass %.4f solve %.4f other %.4f; %d factorisations, %d cg it) = %.4f s/it",
           label, m->nv, t.n_iter, t.n_inverted[t.n_iter - 1], tt, t.t_setup, t.t_mass / t.n_iter,
           t.t_solve / t.n_iter, t.t_other / t.n_iter, t.factorisations, t.cg_iterations, (tt - t.t_setup) / t.n_iter);
    if (ref_tutte > 0) printf("  | ref %.4f s (%.4f s/it): %.1fx", ref_tutte, ref_tutte_it, ref_tutte / tt);
    printf("\n");
    geo_adf_opts ao = geo_adf_opts_default();
    ao.max_iter = relax_max, ao.delta = 0.1, ao.stepsize = 1;
    geo_adf_result a;
    t0 = now();
    if (geo_area_distortion_flow(t.U, m->V, m->nv, m->F, m->nf, &ao, &a, &err)) {
        printf("%s: relax error: %s\n", label, err.msg);
        geo_tutte_result_free(&t);
        return;
    }
    double ta = now() - t0;
    printf("%-14s %7d  relax (stage, first rise or %d it): pick %d (%.8f), %d it, %.4f s total = %.5f s/it", label, m->nv, relax_max,
           a.pick, a.pick >= 0 ? a.curve[a.pick] : NAN, a.n_updates, ta, (ta - a.t_setup) / (a.n_updates ? a.n_updates : 1));
    if (ref_relax > 0) printf("  | ref 500 it %.3f s: %.0fx end to end", ref_relax, ref_relax / ta);
    printf("\n");
    geo_adf_result_free(&a);
    ao.max_iter = fixed_iters, ao.run_to_max_iter = 1;
    t0 = now();
    if (fixed_iters > 0 && !geo_area_distortion_flow(t.U, m->V, m->nv, m->F, m->nf, &ao, &a, &err)) {
        ta = now() - t0;
        double k = a.n_updates ? a.n_updates : 1;
        printf("%-14s %7d  relax (%d fixed it): %d it (stop %d), %.4f s = %.5f s/it (advect+assemble %.5f, solve %.5f, other %.5f; %d factorisations, %d cg it)",
               label, m->nv, fixed_iters, a.n_updates, (int)a.stop, ta, ta / k, a.t_assembly / k, a.t_solve / k, a.t_other / k, a.factorisations, a.cg_iterations);
        if (ref_relax_it > 0) printf("  | ref %.5f s/it: %.1fx per it", ref_relax_it, ref_relax_it / (ta / k));
        printf("\n");
        geo_adf_result_free(&a);
    }
    if (ref_tutte > 0 && ref_relax > 0) {
        printf("%-14s end to end (Tutte + relax as the stages run): ref %.3f s\n", label, ref_tutte + ref_relax);
    }
    geo_tutte_result_free(&t);
}

int main(int argc, char **argv) {
    const char *shared = argc > 1 && argv[1][0] != '-' ? argv[1] : "../shared", *cell = NULL;
    int small = 0, cell_steps = 10;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--cell") && i + 1 < argc) cell = argv[++i];
        else if (!strcmp(argv[i], "--cell-steps") && i + 1 < argc) cell_steps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--small")) small = 1;
    }
    uf_error err;
    uf_error_clear(&err);
    geo_mesh m;
    geo_mesh_init(&m);
    if (load_sref(shared, &m, &err)) {
        printf("cannot read the oracle S_ref: %s\n", err.msg);
        return 1;
    }
    /* the reference on this kind of machine (oracle summary.json, blobby_vox): Tutte 0.0843 s
     * (6 it, 0.0135 s/it); relax 500 it 8.921 s, 0.0164 s/it before the NaN collapse */
    bench("blobby_vox", &m, 500, 100, 0.08427, 0.01345, 8.921, 0.01640);
    if (cell) {
        geo_mesh c;
        geo_mesh_init(&c);
        long long chi = 2;
        if (geo_mesh_read(cell, &c, &err)) printf("cell: %s\n", err.msg);
        else if (geo_euler_number(c.F, c.nf, c.nv, &chi, &err) || chi != 2)
            printf("cell: Euler number %lld, not genus 0 (the seed shrinkwraps it first): skipped\n", chi);
        else {
            geo_cmcf_opts co = geo_cmcf_opts_default();
            co.max_iter = cell_steps, co.measures = 0;
            geo_cmcf_result r;
            double t0 = now();
            if (geo_cmcf(c.V, c.nv, c.F, c.nf, &co, &r, &err)) printf("cell cMCF: %s\n", err.msg);
            else {
                for (int i = 0; i < c.nv; i++)
                    for (int d = 0; d < 3; d++) c.V[3 * i + d] = r.Usteps[(size_t)3 * c.nv * cell_steps + (size_t)d * c.nv + i];
                printf("cell S_ref: cMCF %d steps in %.2f s\n", cell_steps, now() - t0);
                geo_cmcf_result_free(&r);
                bench("bleb_cell", &c, 40, 0, 0, 0, 0, 0);
            }
        }
        geo_mesh_free(&c);
    }
    if (!small) {
        for (int k = 0; k < 3; k++)
            if (subdivide(&m, &err)) return 1;
        bench("blobby_vox/64", &m, 40, 0, 0, 0, 0, 0);
    }
    geo_mesh_free(&m);
    return 0;
}
