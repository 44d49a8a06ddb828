/* bench/topography_bench.c: Steps 5 and 7 timings — build_topography_space_from_Suv on the
 * blobby_vox oracle inputs with the seed's arguments (to set against the reference's 151 s, of
 * which 141 s are scipy refactorising the inward system 25 times: about 15 s without that), on
 * a workflow run's own Step 4 result (e.g. the bundled cell's), and on a 512³ padded volume
 * (an analytic sphere of radius 150 in 412³, pad 50, a 256 × 512 uv grid); and the topographic
 * cMCF of Step 7 (the tutorial's 10 iterations, delta 1e4, robust_L) on a topographic mesh.
 *
 *   topography_bench SHARED_DIR [--results DIR [--topo-mesh MESH]] [--big] [--repeat K] [--direct]
 * --direct: the inward flow's direct 2-ring solve instead of the shifted 1-ring one;
 * --compare: after the runs, one with each and the largest difference of their spaces.
 * DIR is a results folder of workflows/bleb_cell.yaml (uv/uv_map.tif, sref_binary/binary.tif,
 * surface/mesh.ply); MESH its Step6_topography_mesh/curvature_topographic_mesh_<name>.obj.  Wall and CPU seconds per phase, the peak resident
 * memory of the process so far.  Figures, not pass/fail. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "stages/core/base/clock.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "stages/core/topography/topo_cmcf.h"
#include "stages/core/topography/topography_space.h"
#define to_path to_path_unused /* topo_oracle.h's test helper, not used here */
#include "tests/core/topography/topo_oracle.h"
#undef to_path

static const char *g_shared = "../shared"; /* bench-only: set once from argv */
static int g_direct, g_compare;             /* bench-only: --direct, --compare */

static double peak_mib(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024.0;
}

/* FNV-1a of the space's bytes: the same figure before and after a change means the same bytes. */
static unsigned long long digest(const double *T, size_t n) {
    unsigned long long h = 1469598103934665603ull;
    const unsigned char *p = (const unsigned char *)T;
    for (size_t k = 0; k < n * sizeof *T; k++) h = (h ^ p[k]) * 1099511628211ull;
    return h;
}

static void seed_options(geo_topo_space_opts *o) {
    *o = geo_topo_space_opts_default();
    o->pad_size = 50, o->outer_pad_dist = 10, o->outer_smooth_win_factor = 16, o->inner_n_dists = 25;
    o->inner_harmonic_ds = 4;
}

static void build(const char *what, const geo_topo_space_inputs *in, int repeat) {
    geo_topo_space_opts o;
    seed_options(&o);
    o.inner_direct_solve = g_direct;
    for (int k = 0; k < repeat; k++) {
        geo_topo_space_result r = {0};
        uf_error err = {0};
        const double w0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
        if (geo_topo_build_space(in, &o, &r, &err)) {
            printf("%s: %s\n", what, err.msg);
            return;
        }
        printf("%s: %d x %d x %d, N_in %d, N_out %d, alpha %.6f: %.2f s wall, %.2f s CPU; outer field %.2f, outer %.2f, "
               "Poisson %.3f (%ld unknowns), inner field %.2f, inner L %.2f + factor %.2f (beside, %s, %.2fM entries), "
               "inner steps %.2f; peak %.0f MiB; digest %016llx\n",
               what, r.D, r.M, r.N, r.N_in, r.N_out, r.alpha_step, geo_wall_seconds() - w0, geo_process_cpu_seconds() - c0, r.t_outer_field, r.t_outer,
               r.t_poisson, r.poisson.unknowns, r.t_inner_field, r.t_inner_laplacian, r.t_inner_factor,
               r.inner_shifted ? "shifted" : "direct", r.inner_nnz_factor / 1e6, r.t_inner_steps, peak_mib(),
               digest(r.T, 3 * (size_t)r.D * r.M * r.N));
        geo_topo_space_result_free(&r);
    }
    if (!g_compare) return;
    geo_topo_space_result r[2] = {{0}, {0}};
    uf_error err = {0};
    int rc = 0;
    for (int d = 0; d < 2 && !rc; d++) o.inner_direct_solve = d, rc = geo_topo_build_space(in, &o, &r[d], &err);
    if (!rc && r[0].D == r[1].D && r[0].M == r[1].M && r[0].N == r[1].N) {
        const size_t m = 3 * (size_t)r[0].D * r[0].M * r[0].N;
        double dmax = 0, vmax = 0;
        size_t ndiff = 0, nfloat = 0; /* the published map is single precision */
        for (size_t e = 0; e < m; e++) {
            const double d = fabs(r[0].T[e] - r[1].T[e]);
            dmax = fmax(dmax, d), vmax = fmax(vmax, fabs(r[1].T[e])), ndiff += d > 0;
            nfloat += (float)r[0].T[e] != (float)r[1].T[e];
        }
        printf("%s: shifted vs direct space: max |dT| %.3e (%.2e of max |T| %.1f), %zu of %zu entries differ, "
               "%zu as floats\n",
               what, dmax, dmax / vmax, vmax, ndiff, m, nfloat);
    } else
        printf("%s: compare: %s\n", what, rc ? err.msg : "the two spaces differ in shape");
    geo_topo_space_result_free(&r[0]), geo_topo_space_result_free(&r[1]);
}

static void blobby(int repeat) {
    char p4[1024], p1[1024], p0[1024];
    snprintf(p4, sizeof p4, "%s/reference/oracle/blobby_vox/step4_uv.mat", g_shared);
    snprintf(p1, sizeof p1, "%s/reference/oracle/blobby_vox/step1_Sref_binary.mat", g_shared);
    snprintf(p0, sizeof p0, "%s/reference/oracle/blobby_vox/step0_input_mesh.mat", g_shared);
    int rank;
    size_t dS[4], d[4], dV[4];
    double *S = to_read(p4, "S_uv", &rank, dS), *packed = to_read(p1, "binary", &rank, d);
    double *shape = to_read(p1, "shape", &rank, d), *V = to_read(p0, "vertices", &rank, dV);
    if (!S || !packed || !shape || !V) {
        printf("blobby_vox: the oracle files are not under %s/reference/oracle\n", g_shared);
        free(S), free(packed), free(shape), free(V);
        return;
    }
    const size_t dims[3] = {(size_t)shape[0], (size_t)shape[1], (size_t)shape[2]};
    uint8_t *B = to_unpack(packed, dims[0] * dims[1] * dims[2]);
    const geo_topo_space_inputs in = {S, (int)dS[0], (int)dS[1], B, {dims[0], dims[1], dims[2]}, NULL, V, dV[0], NULL, NULL};
    build("blobby_vox (oracle inputs)", &in, repeat);
    free(S), free(packed), free(shape), free(V), free(B);
}

static void workflow(const char *dir, const char *topo_mesh, int repeat) {
    char p[4300];
    uf_error err = {0};
    geo_volume uv, b;
    geo_volume_init(&uv), geo_volume_init(&b);
    geo_mesh s, t;
    geo_mesh_init(&s), geo_mesh_init(&t);
    snprintf(p, sizeof p, "%s/uv/uv_map.tif", dir);
    int rc = geo_volume_read_tiff(p, &uv, &err);
    snprintf(p, sizeof p, "%s/sref_binary/binary.tif", dir);
    if (!rc) rc = geo_volume_read_tiff(p, &b, &err);
    snprintf(p, sizeof p, "%s/surface/mesh.ply", dir);
    if (!rc) rc = geo_mesh_read_ply(p, &s, &err);
    if (rc) {
        printf("%s: %s\n", dir, err.msg);
        return;
    }
    const geo_topo_space_inputs in = {uv.data, (int)uv.dims[0], (int)uv.dims[1], b.data, {b.dims[0], b.dims[1], b.dims[2]},
                                      NULL, s.V, (size_t)s.nv, NULL, NULL};
    build(dir, &in, repeat);
    if (topo_mesh && geo_mesh_read(topo_mesh, &t, &err) == 0) {
        geo_topo_cmcf_opts o;
        o = geo_topo_cmcf_opts_default();
        o.max_iter = 10, o.delta = 1e4, o.robust_L = 1;
        for (int m = 1; m >= 0; m--) {
            o.measures = m;
            geo_topo_cmcf_result r = {0};
            const double w0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
            if (geo_topo_cmcf(t.V, t.nv, t.F, t.nf, &o, &r, &err) == 0)
                printf("topographic cMCF, %d vertices, %d iterations%s: %.3f s per iteration wall (%.3f CPU), setup %.2f s\n",
                       t.nv, r.n_iter, m ? " with the curvature measures" : "", (geo_wall_seconds() - w0 - r.t_setup) / r.n_iter,
                       (geo_process_cpu_seconds() - c0) / r.n_iter, r.t_setup);
            geo_topo_cmcf_result_free(&r);
        }
    }
    geo_volume_free(&uv), geo_volume_free(&b), geo_mesh_free(&s), geo_mesh_free(&t);
}

/* A sphere of radius 150 in a 412³ volume (512³ padded), uv grid 256 × 512, S 5 voxels out. */
static void big(void) {
    enum { M = 256, N = 512, S = 412 };
    const double R = 150, C = 205.5;
    double *X = malloc(sizeof *X * 3 * M * N), *pts = malloc(sizeof *pts * 3 * 20000);
    uint8_t *B = malloc((size_t)S * S * S);
    for (int r = 0; r < M; r++)
        for (int k = 0; k < N; k++) {
            const double th = -M_PI + M_PI * r / (M - 1), ph = -M_PI + 2 * M_PI * k / (N - 1);
            double *q = X + 3 * (r * N + k);
            q[0] = C + R * sin(th) * cos(ph), q[1] = C + R * sin(th) * sin(ph), q[2] = C + R * cos(th);
        }
    for (size_t i = 0; i < S; i++)
        for (size_t j = 0; j < S; j++)
            for (size_t k = 0; k < S; k++)
                B[(i * S + j) * S + k] = (i - C) * (i - C) + (j - C) * (j - C) + (k - C) * (k - C) <= R * R;
    for (int i = 0; i < 20000; i++) {
        const double z = 1 - (2.0 * i + 1) / 20000, rho = sqrt(1 - z * z), ph = i * 2.399963229728653;
        pts[3 * i] = C + (R + 5) * rho * cos(ph), pts[3 * i + 1] = C + (R + 5) * rho * sin(ph), pts[3 * i + 2] = C + (R + 5) * z;
    }
    const geo_topo_space_inputs in = {X, M, N, B, {S, S, S}, NULL, pts, 20000, NULL, NULL};
    build("512^3 padded sphere", &in, 1);
    free(X), free(pts), free(B);
}

int main(int argc, char **argv) {
    if (argc > 1) g_shared = argv[1];
    const char *results = NULL, *topo_mesh = NULL;
    int do_big = 0, repeat = 2;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--results") && i + 1 < argc) results = argv[++i];
        else if (!strcmp(argv[i], "--big")) do_big = 1;
        else if (!strcmp(argv[i], "--direct")) g_direct = 1;
        else if (!strcmp(argv[i], "--compare")) g_compare = 1;
        else if (!strcmp(argv[i], "--topo-mesh") && i + 1 < argc) topo_mesh = argv[++i];
        else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
    }
    blobby(repeat);
    if (results) workflow(results, topo_mesh, repeat);
    if (do_big) big();
    return 0;
}
