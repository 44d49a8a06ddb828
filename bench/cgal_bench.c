/* bench/cgal_bench.c: seconds of the CGAL-backed stages on the synthetic cell with handles.
 *
 *     cgal_bench [n_handles]      (default 2)
 *
 * Builds the synthetic cell (stages/synthetic_cell.c defaults: body radius 30, 10 blebs, plus
 * n_handles tunnels) and runs, in-process through the stage harness, best of 3 each:
 *   marching_cubes_mesh_binary  the seed's Step 1 Sref call (presmooth 1, CGAL, remesh_samples
 *                               0.25, predecimate off, min_mesh_size 10000), the Step 0 call
 *                               (remesh_samples 0.5), and the pyacvd path (0.5, predecimate);
 *   incremental_isotropic_remesh on the Sref mesh at its default target;
 *   transfer_mesh_measurements   of a vertex scalar from the cell's marching-cubes surface onto
 *                               the Sref mesh (AABB closest points + barycentrics).
 * Prints wall time, vertex counts and the Euler number of each output.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/stages/stage_harness.h"

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Runs `stage` 3 times; keeps the last harness in *h (caller frees); returns the best time. */
static double timed(uf_harness *h, const char *stage, const char *params, const char *const *in) {
    double best = 1e30;
    for (int r = 0; r < 3; r++) {
        if (r) uf_harness_free(h);
        double t0 = now();
        uf_harness_run(h, stage, params, in);
        double t = now() - t0;
        if (h->rc) {
            fprintf(stderr, "%s failed: %s\n", stage, h->err.msg);
            exit(1);
        }
        if (t < best) best = t;
    }
    return best;
}

static void report(const char *what, double t, const uf_harness *h) {
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    long long chi = 0;
    if (!geo_mesh_read_ply(uf_harness_output(h, "mesh"), &m, &err)) geo_euler_number(m.F, m.nf, m.nv, &chi, &err);
    printf("%-44s %8.3f s   %7d vertices  %7d faces  euler %lld\n", what, t, m.nv, m.nf, chi);
    geo_mesh_free(&m);
}

int main(int argc, char **argv) {
    int handles = argc > 1 ? atoi(argv[1]) : 2;
    char params[256];
    snprintf(params, sizeof params, "{\"n_handles\": %d, \"handle_radius\": 5}", handles);
    const char *none[] = {NULL};
    uf_harness cell, sref, s0, ac, iso, tr;
    double t = timed(&cell, "synthetic_cell", params, none);
    report("synthetic_cell", t, &cell);
    const char *bin[] = {"binary", uf_harness_output(&cell, "binary"), NULL};
    t = timed(&sref, "marching_cubes_mesh_binary",
              "{\"presmooth\": 1.0, \"remesh\": true, \"remesh_method\": \"CGAL\", \"remesh_samples\": 0.25, "
              "\"predecimate\": false, \"min_mesh_size\": 10000}", bin);
    report("marching_cubes_mesh_binary (Sref: CGAL 0.25)", t, &sref);
    t = timed(&s0, "marching_cubes_mesh_binary",
              "{\"remesh\": true, \"remesh_method\": \"CGAL\", \"remesh_samples\": 0.5, \"predecimate\": false, "
              "\"min_mesh_size\": null}", bin);
    report("marching_cubes_mesh_binary (CGAL 0.5)", t, &s0);
    t = timed(&ac, "marching_cubes_mesh_binary",
              "{\"remesh\": true, \"remesh_method\": \"pyacvd\", \"remesh_samples\": 0.5, \"min_mesh_size\": null}", bin);
    report("marching_cubes_mesh_binary (pyacvd 0.5)", t, &ac);
    t = timed(&ac, "marching_cubes_mesh_binary", "{\"remesh\": false, \"min_mesh_size\": null}", bin);
    report("marching_cubes_mesh_binary (no remesh)", t, &ac);
    const char *im[] = {"mesh", uf_harness_output(&sref, "mesh"), NULL};
    t = timed(&iso, "incremental_isotropic_remesh", "{}", im);
    report("incremental_isotropic_remesh (default L)", t, &iso);
    /* the source: the cell's marching-cubes surface with a scalar */
    geo_mesh src;
    geo_mesh_init(&src);
    uf_error err = {0};
    char path[4096];
    uf_harness_path(&cell, "source.ply", path, sizeof path);
    if (geo_mesh_read_ply(uf_harness_output(&cell, "mesh"), &src, &err)) return 1;
    double *x = malloc((size_t)src.nv * sizeof *x);
    for (int i = 0; i < src.nv; i++) x[i] = src.V[3 * i] + 0.5 * src.V[3 * i + 1];
    if (geo_mesh_set_scalar(&src, "H", x, &err) || geo_mesh_write_ply(path, &src, &err)) return 1;
    const char *tin[] = {"source", path, "target", uf_harness_output(&sref, "mesh"), NULL};
    t = timed(&tr, "transfer_mesh_measurements", "{}", tin);
    char what[128];
    snprintf(what, sizeof what, "transfer_mesh_measurements (%d → target)", src.nv);
    report(what, t, &tr);
    free(x);
    geo_mesh_free(&src);
    uf_harness_free(&cell);
    uf_harness_free(&sref);
    uf_harness_free(&s0);
    uf_harness_free(&ac);
    uf_harness_free(&iso);
    uf_harness_free(&tr);
    return 0;
}
