/* tests/stages/attract_surface_mesh_test.c: the refinement half of a punch-out round — a
 * sphere wrap larger than a reference sphere is pulled onto it (the chamfer distance drops),
 * the input and reference are returned as given, and a `history` record gets this round's
 * iterates appended under the next round number, the concatenation the seed intends; and a
 * whole punch-out round after a shrinkwrap (the seed's loop with n_punchout_refinements = 1,
 * which crashes in the reference) gives a genus-0 pick over both lists. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/shrinkwrap.h"
#include "tests/stages/shrinkwrap_fixtures.h"

static char g_ref[4096], g_in[4096], g_knot[4096];
static const double kC[3] = {45, 46, 47};
static const char *kParams =
    "{\"use_GVF\": true, \"GVF_iterations\": 5, \"voxelize_padsize\": 10, \"voxelize_dilate_ksize\": 2,"
    " \"voxelize_erode_ksize\": 2, \"total_shrinkwrap_iters\": 20, \"remesh_iters\": 10, \"min_size\": 2000,"
    " \"decay_rate\": 1.0, \"alpha\": 0.1, \"beta\": 0.5}";

static double mean_radius(const geo_mesh *m) {
    double s = 0;
    for (int i = 0; i < m->nv; i++) {
        double d2 = 0;
        for (int d = 0; d < 3; d++) d2 += (m->V[3 * i + d] - kC[d]) * (m->V[3 * i + d] - kC[d]);
        s += sqrt(d2);
    }
    return s / m->nv;
}

static void a_larger_sphere_should_be_pulled_onto_the_reference(void) {
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "attract_surface_mesh", kParams,
                             (const char *const[]){"mesh_in", g_in, "mesh_ref", g_ref, NULL}), 0);
    if (h.rc) { printf("  stage error: %s\n", h.err.msg); uf_harness_free(&h); return; }
    geo_record *r = uf_harness_read_record(&h, "iterations");
    uf_sw_iters it = {0};
    uf_error err = {0};
    if (r) CHECK_OK(uf_sw_iters_view(r, &it, &err), &err);
    CHECK_INT(it.n, 3);
    for (size_t k = 0; k < it.n; k++) CHECK_INT(it.round[k], 1);
    double best = it.chamfer[0];
    for (size_t k = 1; k < it.n; k++) best = fmin(best, it.chamfer[k]);
    CHECK(best < it.chamfer[0]);
    /* the attractor is the binary's boundary, ~0.6 voxel outside the R = 20 reference
     * (dilate 2 / erode 2, spec §4.1), and the vertices oscillate by ±lr/2 about it */
    geo_mesh last, in, ref, ini;
    uf_harness_read_mesh(&h, "mesh", &last);
    check_closed_mesh(&last, 2, 1);
    CHECK(fabs(mean_radius(&last) - 20.6) < 1.0);
    geo_mesh_init(&in);
    CHECK_OK(geo_mesh_read_ply(g_in, &in, &err), &err);
    uf_harness_read_mesh(&h, "mesh_initial", &ini);
    CHECK_INT(in.nv, ini.nv);
    if (in.nv == ini.nv) CHECK(memcmp(in.V, ini.V, sizeof *in.V * 3 * (size_t)in.nv) == 0);
    uf_harness_read_mesh(&h, "mesh_ref", &ref);
    CHECK_INT(ref.nv, 2562);
    /* a second round appends to the first */
    uf_harness h2;
    CHECK_INT(uf_harness_run(&h2, "attract_surface_mesh", kParams,
                             (const char *const[]){"mesh_in", uf_harness_output(&h, "mesh"), "mesh_ref", g_ref,
                                                   "history", uf_harness_output(&h, "iterations"), NULL}), 0);
    geo_record *r2 = uf_harness_read_record(&h2, "iterations");
    uf_sw_iters it2 = {0};
    if (r2) CHECK_OK(uf_sw_iters_view(r2, &it2, &err), &err);
    CHECK_INT(it2.n, 6);
    CHECK_NEAR(uf_harness_metric(&h2, "round"), 2, 0);
    for (size_t k = 0; k < it2.n && it2.n == 6; k++) {
        CHECK_INT(it2.round[k], k < 3 ? 1 : 2);
        if (k < 3) {
            CHECK(it2.chamfer[k] == it.chamfer[k]);
            geo_mesh a, b;
            geo_mesh_init(&a), geo_mesh_init(&b);
            CHECK_OK(uf_sw_iters_mesh(&it, k, &a, &err), &err);
            CHECK_OK(uf_sw_iters_mesh(&it2, k, &b, &err), &err);
            CHECK(a.nv == b.nv && memcmp(a.V, b.V, sizeof *a.V * 3 * (size_t)a.nv) == 0);
            CHECK(a.nf == b.nf && memcmp(a.F, b.F, sizeof *a.F * 3 * (size_t)a.nf) == 0);
            geo_mesh_free(&a), geo_mesh_free(&b);
        }
    }
    /* the pick over both rounds is genus 0 */
    uf_harness s;
    CHECK_INT(uf_harness_run(&s, "select_genus0_reference", "{}",
                             (const char *const[]){"iterations", uf_harness_output(&h2, "iterations"), NULL}), 0);
    geo_mesh fin;
    uf_harness_read_mesh(&s, "mesh", &fin);
    check_closed_mesh(&fin, 2, 1);
    geo_mesh_free(&fin), geo_mesh_free(&last), geo_mesh_free(&in), geo_mesh_free(&ref), geo_mesh_free(&ini);
    geo_record_free(r), geo_record_free(r2);
    uf_harness_free(&s), uf_harness_free(&h2), uf_harness_free(&h);
}

/* A reference with a cap cut away (not watertight): with make_manifold its binary comes from a
 * watertight wrap, returned as mesh_ref (closed, genus 0), and the sphere is pulled onto it,
 * centred where the reference is (the frame is the reference's: nothing is moved). */
static void an_open_reference_should_be_made_watertight_with_make_manifold(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(4, 20, kC, &m.V, &m.nv, &m.F, &m.nf);
    int kept = 0;
    for (int f = 0; f < m.nf; f++) {
        double z = 0;
        for (int j = 0; j < 3; j++) z += m.V[3 * m.F[3 * f + j] + 2] / 3;
        if (z < kC[2] + 15) memmove(m.F + 3 * kept++, m.F + 3 * f, 3 * sizeof *m.F);
    }
    m.nf = kept;
    char open_ref[4200];
    snprintf(open_ref, sizeof open_ref, "%s.open.ply", g_ref);
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(open_ref, &m, &err), &err);
    geo_mesh_free(&m);
    char p[1024];
    snprintf(p, sizeof p, "%.*s, \"make_manifold\": true, \"watertight_fraction\": 0.1}", (int)strlen(kParams) - 1,
             kParams);
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "attract_surface_mesh", p,
                             (const char *const[]){"mesh_in", g_in, "mesh_ref", open_ref, NULL}), 0);
    if (h.rc) { printf("  stage error: %s\n", h.err.msg); uf_harness_free(&h); return; }
    CHECK_NEAR(uf_harness_metric(&h, "made_watertight"), 1, 0);
    CHECK(uf_harness_metric(&h, "chamfer_best") < uf_harness_metric(&h, "chamfer_first"));
    geo_mesh w, last;
    uf_harness_read_mesh(&h, "mesh_ref", &w);
    check_closed_mesh(&w, 2, 1);
    uf_harness_read_mesh(&h, "mesh", &last);
    check_closed_mesh(&last, 2, 1);
    double c[3] = {0, 0, 0};
    for (int i = 0; i < last.nv; i++)
        for (int d = 0; d < 3; d++) c[d] += last.V[3 * i + d] / last.nv;
    printf("  make_manifold: last iterate mean radius %.3f, centre offset %.3f %.3f %.3f\n", mean_radius(&last),
           c[0] - kC[0], c[1] - kC[1], c[2] - kC[2]);
    CHECK(fabs(mean_radius(&last) - 20.6) < 1.5);
    for (int d = 0; d < 2; d++) CHECK_NEAR(c[d], kC[d], 0.5);
    CHECK_NEAR(c[2], kC[2], 1.5); /* the wrap's lid over the cut is flatter than the cap */
    geo_mesh_free(&w), geo_mesh_free(&last);
    uf_harness_free(&h);
    /* without it, the same open reference is voxelised as it is: not made watertight */
    uf_harness h0;
    CHECK_INT(uf_harness_run(&h0, "attract_surface_mesh", kParams,
                             (const char *const[]){"mesh_in", g_in, "mesh_ref", open_ref, NULL}), 0);
    if (!h0.rc) CHECK_NEAR(uf_harness_metric(&h0, "made_watertight"), 0, 0);
    uf_harness_free(&h0);
}

static void curvature_weighting_should_still_pull_the_sphere_in(void) {
    char p[1024];
    snprintf(p, sizeof p, "%.*s, \"curvature_weighting\": true}", (int)strlen(kParams) - 1, kParams);
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "attract_surface_mesh", p,
                             (const char *const[]){"mesh_in", g_in, "mesh_ref", g_ref, NULL}), 0);
    CHECK(uf_harness_metric(&h, "chamfer_best") < uf_harness_metric(&h, "chamfer_first"));
    geo_mesh last;
    uf_harness_read_mesh(&h, "mesh", &last);
    check_closed_mesh(&last, 2, 1);
    geo_mesh_free(&last);
    uf_harness_free(&h);
}

static void an_unrelated_record_as_history_should_fail_clearly(void) {
    /* a mesh file where a record is expected is caught by the artifact reader; a record
     * without the fields, by the view */
    geo_record *r = geo_record_new();
    uf_error err = {0};
    CHECK_OK(geo_record_add_double(r, "chamfer", 1.0, &err), &err);
    uf_sw_iters it;
    CHECK(uf_sw_iters_view(r, &it, &err) != 0);
    CHECK(strstr(err.msg, "euler_number") != NULL);
    geo_record_free(r);
}


static void a_punch_out_round_should_chain_after_the_shrinkwrap(void) {
    uf_harness sw, pu, at, se;
    CHECK_INT(uf_harness_run(&sw, "shrinkwrap_genus0_basic",
                             "{\"genus0_alpha_auto\": true, \"genus0_alpha_frac\": 0.15, \"genus0_tol\": 0.01,"
                             " \"GVF_iterations\": 5, \"voxelize_padsize\": 10, \"voxelize_erode_ksize\": 2,"
                             " \"total_shrinkwrap_iters\": 20, \"decay_rate\": 0.75, \"min_size\": 3000, \"alpha\": 0.1}",
                             (const char *const[]){"mesh", g_knot, NULL}), 0);
    CHECK_INT(uf_harness_run(&pu, "remove_nonshrinkwrap_triangles", "{}",
                             (const char *const[]){"mesh_in", uf_harness_output(&sw, "mesh"), "mesh_ref", g_knot, NULL}),
              0);
    if (pu.rc) printf("  stage error: %s\n", pu.err.msg);
    geo_mesh p;
    uf_harness_read_mesh(&pu, "mesh", &p);
    check_closed_mesh(&p, 2, 1);
    CHECK_INT(uf_harness_run(&at, "attract_surface_mesh", kParams,
                             (const char *const[]){"mesh_in", uf_harness_output(&pu, "mesh"), "mesh_ref", g_knot,
                                                   "history", uf_harness_output(&sw, "iterations"), NULL}), 0);
    geo_record *r = uf_harness_read_record(&at, "iterations");
    uf_sw_iters it = {0};
    uf_error err = {0};
    if (r) CHECK_OK(uf_sw_iters_view(r, &it, &err), &err);
    CHECK_INT(it.n, 6);
    if (it.n == 6) CHECK(it.round[2] == 0 && it.round[3] == 1);
    CHECK_INT(uf_harness_run(&se, "select_genus0_reference", "{}",
                             (const char *const[]){"iterations", uf_harness_output(&at, "iterations"), NULL}), 0);
    geo_mesh fin;
    uf_harness_read_mesh(&se, "mesh", &fin);
    check_closed_mesh(&fin, 2, 1);
    geo_mesh_free(&p), geo_mesh_free(&fin);
    geo_record_free(r);
    uf_harness_free(&se), uf_harness_free(&at), uf_harness_free(&pu), uf_harness_free(&sw);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_ref, sizeof g_ref, "%s/ref.ply", dir);
    snprintf(g_in, sizeof g_in, "%s/in.ply", dir);
    snprintf(g_knot, sizeof g_knot, "%s/knot.ply", dir);
    free(dir);
    sw_write_sphere(g_ref, 4, 20, kC);
    sw_write_sphere(g_in, 3, 23, kC);
    sw_write_knot(g_knot, 80, 50);
    UF_RUN(a_larger_sphere_should_be_pulled_onto_the_reference);
    UF_RUN(an_open_reference_should_be_made_watertight_with_make_manifold);
    UF_RUN(curvature_weighting_should_still_pull_the_sphere_in);
    UF_RUN(an_unrelated_record_as_history_should_fail_clearly);
    UF_RUN(a_punch_out_round_should_chain_after_the_shrinkwrap);
    return uf_test_done();
}
