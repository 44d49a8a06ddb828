/* bench/vs_reference_bench.c: our side of bench/vs_reference.sh — the seed's cMCF and
 * area-distortion flow on a given mesh, timed, one JSON object per run on stdout.
 *
 *   vs_reference_bench cmcf MESH                 50 steps, δ 1e-4, the stage's solver rule
 *                                                (direct below 20k vertices, factor-
 *                                                preconditioned CG above), the change point
 *   vs_reference_bench adf SPHERE SREF MAXITER   area_distortion_flow_relax_sphere (δ 0.1,
 *                                                stepsize 1) for MAXITER iterations
 * Threads: OMP_NUM_THREADS.  Wall seconds (CLOCK_MONOTONIC) around the kernel call and the
 * process CPU seconds (all threads) — the same two clocks run_oracle.py records for the
 * reference.  Figures, not pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stages/core/base/clock.h"
#include "stages/core/curvature/cmcf.h"
#include "stages/core/curvature/find_peaks.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/sphere/area_distortion_flow.h"

static double cpu_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int read_mesh(const char *path, geo_mesh *m) {
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(m);
    if (geo_mesh_read(path, m, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.msg);
        return -1;
    }
    return 0;
}

static int bench_cmcf(const char *path) {
    geo_mesh m;
    if (read_mesh(path, &m)) return 1;
    geo_cmcf_opts o = geo_cmcf_opts_default(); /* the seed's arguments */
    o.solver = m.nv >= 20000 ? GEO_CMCF_PCG : GEO_CMCF_CHOLMOD;
    geo_cmcf_result r;
    uf_error err;
    uf_error_clear(&err);
    double w0 = geo_wall_seconds(), c0 = cpu_seconds();
    int rc = geo_cmcf(m.V, m.nv, m.F, m.nf, &o, &r, &err);
    double wall = geo_wall_seconds() - w0, cpu = cpu_seconds() - c0;
    if (rc) {
        fprintf(stderr, "cmcf: %s\n", err.msg);
        return 1;
    }
    int peaks[64], np = 0;
    geo_curvature_cutoff_indices(r.gauss_curvature_iter, r.n_iter, GEO_AVG_NANMEAN, 1, 15, 1e-7, 5, peaks, &np, NULL,
                                 &err);
    printf("{\"step\": \"cmcf\", \"nv\": %d, \"iterations\": %d, \"wall_s\": %.6f, \"cpu_s\": %.6f, "
           "\"measures_cpu_s\": %.6f, \"solver\": \"%s\", \"inds\": [",
           m.nv, r.n_iter, wall, cpu, r.t_measures, o.solver == GEO_CMCF_PCG ? "cholmod-pcg" : "cholmod");
    for (int k = 0; k < np && k < 64; k++) printf("%s%d", k ? ", " : "", peaks[k]);
    printf("]}\n");
    geo_cmcf_result_free(&r);
    geo_mesh_free(&m);
    return 0;
}

static int bench_adf(const char *sphere, const char *sref, int max_iter) {
    geo_mesh s, ref;
    if (read_mesh(sphere, &s) || read_mesh(sref, &ref)) return 1;
    if (s.nv != ref.nv || s.nf != ref.nf) {
        fprintf(stderr, "adf: the sphere and S_ref differ in size\n");
        return 1;
    }
    geo_adf_opts o = geo_adf_opts_default();
    o.max_iter = max_iter, o.delta = 0.1, o.stepsize = 1; /* the seed's */
    o.run_to_max_iter = 1;                                /* as the reference's loop, for per-iteration figures */
    geo_adf_result r;
    uf_error err;
    uf_error_clear(&err);
    double w0 = geo_wall_seconds(), c0 = cpu_seconds();
    int rc = geo_area_distortion_flow(s.V, ref.V, s.nv, s.F, s.nf, &o, &r, &err);
    double wall = geo_wall_seconds() - w0, cpu = cpu_seconds() - c0;
    if (rc) {
        fprintf(stderr, "adf: %s\n", err.msg);
        return 1;
    }
    double med = 0;
    if (r.n_updates > 0) { /* median of the per-iteration wall seconds */
        double *t = malloc(sizeof *t * (size_t)r.n_updates);
        memcpy(t, r.iter_seconds, sizeof *t * (size_t)r.n_updates);
        for (int a = 1; a < r.n_updates; a++)
            for (int b = a; b > 0 && t[b - 1] > t[b]; b--) {
                double x = t[b];
                t[b] = t[b - 1], t[b - 1] = x;
            }
        med = r.n_updates % 2 ? t[r.n_updates / 2] : 0.5 * (t[r.n_updates / 2 - 1] + t[r.n_updates / 2]);
        free(t);
    }
    printf("{\"step\": \"adf\", \"nv\": %d, \"iterations\": %d, \"wall_s\": %.6f, \"cpu_s\": %.6f, "
           "\"median_iter_s\": %.6f, \"pick\": %d, \"value_at_pick\": ",
           s.nv, r.n_updates, wall, cpu, med, r.pick);
    if (r.pick >= 0 && isfinite(r.curve[r.pick])) printf("%.17g}\n", r.curve[r.pick]);
    else printf("null}\n"); /* JSON has no NaN */
    geo_adf_result_free(&r);
    geo_mesh_free(&s), geo_mesh_free(&ref);
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 3 && !strcmp(argv[1], "cmcf")) return bench_cmcf(argv[2]);
    if (argc == 5 && !strcmp(argv[1], "adf")) return bench_adf(argv[2], argv[3], atoi(argv[4]));
    fprintf(stderr, "usage: vs_reference_bench cmcf MESH | adf SPHERE SREF MAXITER\n");
    return 2;
}
