/* tests/stages/incremental_isotropic_remesh_test.c: CGAL remeshing keeps the topology and
 * orientation, the default target keeps the density, an explicit target sets it, edges end
 * near the target, and a non-manifold input is an error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "tests/core/icosphere.h"
#include "tests/core/mesh_checks.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_sphere[4096], g_knot[4096], g_bad[4096];
static const double kR = 8, kC[3] = {10, 11, 12};

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_sphere, sizeof g_sphere, "%s/sphere.ply", dir);
    snprintf(g_bad, sizeof g_bad, "%s/bad.ply", dir);
    snprintf(g_knot, sizeof g_knot, "%s/knot.ply", dir);
    free(dir);
    char off[4096];
    snprintf(off, sizeof off, "%s/tests/data/knot.off", uf_test_source_dir());
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error e0 = {0};
    CHECK_OK(geo_mesh_read(off, &m, &e0), &e0);
    CHECK_OK(geo_mesh_write_ply(g_knot, &m, &e0), &e0);
    geo_mesh_free(&m);
    make_icosphere(3, kR, kC, &m.V, &m.nv, &m.F, &m.nf);
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(g_sphere, &m, &err), &err);
    m.F[3 * 5 + 1] = m.F[3 * 5]; /* a face with a repeated vertex… */
    m.F[3 * 6] = m.F[3 * 7];     /* …and broken fans */
    CHECK_OK(geo_mesh_write_ply(g_bad, &m, &err), &err);
    geo_mesh_free(&m);
}

static int run(const char *path, const char *params, geo_mesh *out, uf_harness *h) {
    const char *in[] = {"mesh", path, NULL};
    uf_harness_run(h, "incremental_isotropic_remesh", params, in);
    geo_mesh_init(out);
    if (h->rc == 0) uf_harness_read_mesh(h, "mesh", out);
    return h->rc;
}

static double fraction_near(const geo_mesh *m, double L) {
    int in = 0, n = 0;
    for (int f = 0; f < m->nf; f++)
        for (int j = 0; j < 3; j++) {
            const double *a = m->V + 3 * m->F[3 * f + j], *b = m->V + 3 * m->F[3 * f + (j + 1) % 3];
            double l = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
            in += l > 0.7 * L && l < 1.4 * L;
            n++;
        }
    return (double)in / n;
}

static void default_target_should_keep_the_density_and_the_sphere(void) {
    geo_mesh in, m;
    geo_mesh_init(&in);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(g_sphere, &in, &err), &err);
    uf_harness h;
    CHECK_OK(run(g_sphere, "{}", &m, &h), &h.err);
    check_closed_mesh(&m, 2, 1);
    double L = geo_avg_edge_length(in.V, in.F, in.nf);
    CHECK_NEAR(uf_harness_metric(&h, "target_edge_length"), L, 1e-12);
    CHECK(m.nv > 0.7 * in.nv && m.nv < 1.4 * in.nv);
    CHECK(fraction_near(&m, L) > 0.9);
    double worst = 0;
    for (int i = 0; i < m.nv; i++) {
        double d = 0;
        for (int k = 0; k < 3; k++) d += (m.V[3 * i + k] - kC[k]) * (m.V[3 * i + k] - kC[k]);
        worst = fmax(worst, fabs(sqrt(d) - kR));
    }
    CHECK(worst < 0.02 * kR); /* projected onto the input (chords sag by ≤ 0.6 %) */
    geo_mesh_free(&in);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void explicit_target_should_set_the_vertex_count_from_the_area(void) {
    geo_mesh m;
    uf_harness h;
    const double L = 2.0;
    CHECK_OK(run(g_sphere, "{\"target_edge_length\": 2.0, \"n_iters\": 5}", &m, &h), &h.err);
    check_closed_mesh(&m, 2, 1);
    double expect = 4 * M_PI * kR * kR / (0.866 * L * L);
    CHECK(m.nv > 0.75 * expect && m.nv < 1.25 * expect);
    CHECK(fraction_near(&m, L) > 0.9);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void knot_should_stay_genus_one_and_keep_its_orientation(void) {
    geo_mesh in, m;
    geo_mesh_init(&in);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read(g_knot, &in, &err), &err);
    int outward = geo_signed_volume(in.V, in.F, in.nf) > 0;
    uf_harness h;
    CHECK_OK(run(g_knot, "{\"n_iters\": 3}", &m, &h), &h.err);
    check_closed_mesh(&m, 0, outward);
    CHECK_INT(uf_harness_metric(&h, "euler_number"), 0);
    geo_mesh_free(&in);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void same_input_should_give_the_same_bytes(void) {
    geo_mesh m[2];
    uf_harness h[2];
    for (int r = 0; r < 2; r++) CHECK_OK(run(g_knot, "{\"target_edge_length\": 0.05}", &m[r], &h[r]), &h[r].err);
    CHECK(uf_harness_same_bytes(&h[0], &h[1], "mesh"));
    for (int r = 0; r < 2; r++) {
        geo_mesh_free(&m[r]);
        uf_harness_free(&h[r]);
    }
}

static void non_manifold_input_should_be_an_error(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_INT(run(g_bad, "{}", &m, &h), UF_EINVAL);
    CHECK(strstr(h.err.msg, "face") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(default_target_should_keep_the_density_and_the_sphere);
    UF_RUN(explicit_target_should_set_the_vertex_count_from_the_area);
    UF_RUN(knot_should_stay_genus_one_and_keep_its_orientation);
    UF_RUN(same_input_should_give_the_same_bytes);
    UF_RUN(non_manifold_input_should_be_an_error);
    return uf_test_done();
}
