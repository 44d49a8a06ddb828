/* bench/uv_bench.c: Step 4 timings — closest-point location of a 256 × 512 uv grid on a
 * ≥ 100k-vertex sphere (a level-7 icosphere, 163,842 vertices), the aspect-ratio searches
 * (length ratio, Beltrami) on a 256 × 512 map, and the uv stage's kernels end to end on the
 * blobby_vox oracle (two grid passes, length ratio, colour channels), to set against the
 * reference's 6.33 s (summary.json: 6.26 s in trimesh's on_surface).
 *
 *   uv_bench [SHARED_DIR]
 * Wall seconds, best of 3 (single thread).  Figures, not pass/fail. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "stages/core/spatial/triangle_bvh.h"
#include "stages/core/sphere/uv_aspect.h"
#include "stages/core/sphere/uv_map.h"
#include "tests/core/icosphere.h"
#include "tests/core/sphere_fixtures.h"

static const char *g_shared = "../shared"; /* bench-only: set once from argv */
const char *uf_test_shared_dir(void) { return g_shared; }

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Location + interpolation of an M × W grid; returns seconds of the best of 3 runs. */
static double time_pass(const geo_tri_bvh *b, const int32_t *F, const double *Vs, int M, int W, double *S) {
    size_t n = (size_t)M * W;
    double *g = malloc(sizeof *g * 3 * n), *bary = malloc(sizeof *bary * 3 * n), best = 1e30;
    int32_t *tri = malloc(sizeof *tri * n);
    for (int r = 0; r < 3; r++) {
        double t0 = now();
        geo_uv_grid(M, W, g);
        geo_uv_match(b, g, n, tri, bary);
        geo_uv_interpolate(F, tri, bary, n, Vs, 3, S);
        double t = now() - t0;
        best = t < best ? t : best;
    }
    free(g), free(bary), free(tri);
    return best;
}

int main(int argc, char **argv) {
    if (argc > 1) g_shared = argv[1];
    uf_error err = {0};
    /* 1. point location on a big sphere */
    const double o[3] = {0, 0, 0};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(7, 1.0, o, &V, &nv, &F, &nf);
    geo_tri_bvh b = {0};
    double t0 = now();
    if (geo_tri_bvh_build(V, nv, F, nf, &b, &err)) return 1;
    double tb = now() - t0;
    double *S = malloc(sizeof *S * 3 * 256 * 512);
    double tq = time_pass(&b, F, V, 256, 512, S);
    printf("point location, 256 x 512 grid on a %d-vertex sphere: tree %.3f s, queries %.3f s (%.2f us/point)\n", nv,
           tb, tq, 1e6 * tq / (256.0 * 512));
    geo_tri_bvh_free(&b);
    free(V), free(F);
    /* 2 and 3: the oracle */
    char p1[1024], p4[1024];
    sf_oracle_path(p1, sizeof p1, "step1_cMCF.mat");
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    int ns = 0;
    double *Vs = sf_read_rows(p4, "equiareal_rot_vertices", &nv), *Vr = sf_read_rows(p1, "cMCF_vertices", &ns);
    F = Vs ? sf_read_faces(p1, &nf) : NULL;
    if (!F || !Vr) {
        printf("blobby_vox oracle absent: skipping the stage figures\n");
        return 0;
    }
    double best = 1e30, h = 0;
    int W = 0;
    double *col = malloc(sizeof *col * 3 * (size_t)nv), *out = malloc(sizeof *out * 3 * 256 * 512);
    for (int i = 0; i < 3 * nv; i++) col[i] = (i * 7) % 256;
    for (int r = 0; r < 3; r++) {
        t0 = now();
        geo_tri_bvh bb = {0};
        if (geo_tri_bvh_build(Vs, nv, F, nf, &bb, &err)) return 1;
        size_t n = 256 * 512;
        double *g = malloc(sizeof *g * 3 * n), *bary = malloc(sizeof *bary * 3 * n);
        int32_t *tri = malloc(sizeof *tri * n);
        geo_uv_grid(256, 512, g);
        geo_uv_match(&bb, g, n, tri, bary);
        geo_uv_interpolate(F, tri, bary, n, Vr, 3, S);
        h = geo_uv_length_ratio(S, 256, 512, GEO_UV_NANMEDIAN);
        W = geo_uv_width(h, 256);
        n = 256 * (size_t)W;
        geo_uv_grid(256, W, g);
        geo_uv_match(&bb, g, n, tri, bary);
        geo_uv_interpolate(F, tri, bary, n, Vr, 3, S);
        geo_uv_interpolate(F, tri, bary, n, col, 3, out);
        double t = now() - t0;
        best = t < best ? t : best;
        free(g), free(bary), free(tri);
        geo_tri_bvh_free(&bb);
    }
    printf("uv stage kernels on blobby_vox (%d vertices; 256 x 512 pass, length ratio, 256 x %d pass, colours): "
           "%.3f s (reference 6.33 s, of which trimesh on_surface 6.26 s)\n", nv, W, best);
    /* the aspect-ratio searches on the first-pass map */
    geo_tri_bvh bb = {0};
    geo_tri_bvh_build(Vs, nv, F, nf, &bb, &err);
    time_pass(&bb, F, Vr, 256, 512, S);
    geo_tri_bvh_free(&bb);
    double tl = 1e30, tbel = 1e30, hb = 0;
    int evals = 0;
    for (int r = 0; r < 3; r++) {
        t0 = now();
        h = geo_uv_length_ratio(S, 256, 512, GEO_UV_NANMEDIAN);
        double t = now() - t0;
        tl = t < tl ? t : tl;
        t0 = now();
        geo_uv_beltrami_opt(S, 256, 512, 0.1, 5, &hb, &evals, &err);
        t = now() - t0;
        tbel = t < tbel ? t : tbel;
    }
    printf("aspect ratio on the 256 x 512 map: length_ratio %.4f s (h %.6f), beltrami %.3f s (h %.6f, %d evaluations)\n",
           tl, h, tbel, hb, evals);
    free(S), free(out), free(col), free(Vs), free(Vr), free(F);
    return 0;
}
