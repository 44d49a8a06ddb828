/* bench/shrinkwrap_bench.c: wall seconds of geo_shrinkwrap_genus0_basic with the seed's
 * parameters (spec step1b §3.1, 'seed' column), split into voxelisation, alpha search,
 * attraction field, active-contour solves, remeshing (+ subdivision) and chamfer.
 *
 *   shrinkwrap_bench MESH [--epochs N] [--min-size N] [--direct]
 * `run_shrinkwrap_bench` passes the bundled cell (data/bleb_cell.obj, genus 2); the seed runs it on the
 * cell's cMCF reference (Step 1), which the lead passes here.  --epochs N sets
 * total_shrinkwrap_iters = 10·N (seed: 10 epochs), --min-size the subdivision target (seed:
 * 40000), --direct the active contour's direct 2-ring solver (the default: the shifted 1-ring
 * one, active_contour.h).  Prints the alpha interval, the per-epoch chamfer / Euler / lr, the split (wall and
 * process CPU seconds) and the peak resident memory.  Figures, not pass/fail. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "stages/core/base/clock.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/shrinkwrap/shrinkwrap.h"

int main(int argc, char **argv) {
    const char *path = NULL;
    int epochs = 10, min_size = 40000, direct = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--epochs") && i + 1 < argc) epochs = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--min-size") && i + 1 < argc) min_size = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--direct")) direct = 1;
        else path = argv[i];
    }
    if (!path) {
        fprintf(stderr, "usage: shrinkwrap_bench MESH [--epochs N] [--min-size N] [--direct]\n");
        return 2;
    }
    uf_error err = {0};
    geo_mesh in;
    geo_mesh_init(&in);
    if (geo_mesh_read(path, &in, &err)) {
        fprintf(stderr, "shrinkwrap_bench: %s\n", err.msg);
        return 1;
    }
    long long chi = 0;
    geo_euler_number(in.F, in.nf, in.nv, &chi, &err);
    printf("%s: %d vertices, %d faces, Euler %lld\n", path, in.nv, in.nf, chi);

    geo_shrinkwrap_opts o = geo_shrinkwrap_opts_default();
    o.use_GVF = 1, o.GVF_mu = 0.01, o.GVF_iterations = 15;
    o.voxelize_padsize = 50, o.voxelize_dilate_ksize = 3, o.voxelize_erode_ksize = 2, o.extra_pad = 25;
    o.genus0_alpha_frac = 0.15, o.genus0_alpha_auto = 1, o.genus0_offset = 0.1, o.genus0_tol = 1e-3;
    o.total_shrinkwrap_iters = 10 * epochs, o.decay_rate = 0.75, o.remesh_iters = 10;
    o.min_size = min_size, o.min_lr = 0.24, o.alpha = 0.1, o.beta = 0.5;
    o.keep_all_meshes = 0;
    o.direct_solve = direct;

    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    double t0 = geo_wall_seconds();
    int rc = geo_shrinkwrap_genus0_basic(&in, &o, &r, &err);
    double total = geo_wall_seconds() - t0;
    if (rc) {
        fprintf(stderr, "shrinkwrap_bench: %s\n", err.msg);
        geo_mesh_free(&in);
        return 1;
    }
    printf("grid %zu x %zu x %zu; mean extent %.3f, mean edge %.4f\n", r.vol_dims[0], r.vol_dims[1], r.vol_dims[2],
           r.mean_extent, r.avg_edge);
    printf("alpha: start [%.9g, %.9g] -> interval [%.15g, %.15g], used %.15g; %d wraps (+%d ahead, unused; %d rounds) / %d tests / %d failures; "
           "genus0 %s (raw wrap), picked component Euler %lld, %d vertices\n",
           r.alpha_min, r.alpha_max, r.alpha_lo, r.alpha_hi, r.alpha_used, r.n_wraps, r.n_speculative, r.n_rounds, r.n_tests, r.n_failures,
           r.genus0_reached ? "reached" : "NOT reached", r.genus0_euler, r.genus0.nv);
    for (int k = 0; k < r.n; k++)
        printf("  entry %2d: chamfer %.6f  Euler %lld  lr %.8g%s\n", k, r.chamfer[k], r.euler[k], r.lr[k],
               k == r.best ? "  <- best" : "");
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("seconds: voxelize %.2f  alpha search %.2f  field %.2f  active contour %.2f  remesh %.2f  chamfer %.2f  "
           "total %.2f  (peak RSS %.0f MB)\n",
           r.t_voxelize, r.t_alpha, r.t_field, r.t_solve, r.t_remesh, r.t_chamfer, total, ru.ru_maxrss / 1024.0);
    printf("cpu seconds: voxelize %.2f  alpha search %.2f  field %.2f  active contour %.2f  remesh %.2f  chamfer %.2f  "
           "process total %.2f\n",
           r.c_voxelize, r.c_alpha, r.c_field, r.c_solve, r.c_remesh, r.c_chamfer,
           (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
               1e-6 * (double)ru.ru_stime.tv_usec);
    printf("active-contour solves: %d epochs shifted 1-ring, %d direct 2-ring\n", r.n_shifted, r.n_direct);
    geo_shrinkwrap_result_free(&r);
    geo_mesh_free(&in);
    return 0;
}
