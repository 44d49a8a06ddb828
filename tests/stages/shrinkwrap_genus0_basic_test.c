/* tests/stages/shrinkwrap_genus0_basic_test.c: the genus-0 shrinkwrap stage — a genus-0
 * input passes through untouched (the seed's `if`), a genus-1 knot becomes a closed genus-0
 * surface close to it with the seed's bookkeeping (11-style lists, the subdivided wrap as
 * entry 0), the iterations record carries what select_genus0_reference needs, and
 * impossible parameters fail with a message naming them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/shrinkwrap.h"
#include "tests/stages/shrinkwrap_fixtures.h"

static char g_sphere[4096], g_knot[4096];
static const double kC[3] = {40, 41, 42};

/* Small but complete settings: the seed's values except sizes and epoch counts. */
static const char *kParams =
    "{\"use_GVF\": true, \"GVF_mu\": 0.01, \"GVF_iterations\": 5, \"voxelize_padsize\": 10,"
    " \"voxelize_dilate_ksize\": 3, \"voxelize_erode_ksize\": 2, \"extra_pad\": 25,"
    " \"genus0_alpha_frac\": 0.15, \"genus0_alpha_auto\": true, \"genus0_tol\": 0.01,"
    " \"total_shrinkwrap_iters\": 20, \"decay_rate\": 0.75, \"remesh_iters\": 10, \"min_size\": 3000,"
    " \"min_lr\": 0.24, \"alpha\": 0.1, \"beta\": 0.5}";

static void a_genus0_input_should_pass_through_untouched(void) {
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "shrinkwrap_genus0_basic", "{}", (const char *const[]){"mesh", g_sphere, NULL}), 0);
    CHECK(uf_harness_output(&h, "mesh") == NULL);
    CHECK(uf_harness_output(&h, "genus0") == NULL);
    CHECK(uf_harness_output(&h, "watertight_in") == NULL);
    CHECK_NEAR(uf_harness_metric(&h, "skipped"), 1, 0);
    geo_record *r = uf_harness_read_record(&h, "iterations");
    uf_sw_iters it = {0};
    uf_error err = {0};
    if (r) CHECK_OK(uf_sw_iters_view(r, &it, &err), &err);
    CHECK(it.skipped);
    CHECK_INT(it.n, 1);
    CHECK_INT(it.euler[0], 2);
    /* and the pick passes it through bit for bit, unremeshed */
    uf_harness s;
    CHECK_INT(uf_harness_run(&s, "select_genus0_reference", "{}",
                             (const char *const[]){"iterations", uf_harness_output(&h, "iterations"), NULL}), 0);
    geo_mesh a, b;
    geo_mesh_init(&a);
    CHECK_OK(geo_mesh_read_ply(g_sphere, &a, &err), &err);
    uf_harness_read_mesh(&s, "mesh", &b);
    CHECK_INT(a.nv, b.nv);
    CHECK_INT(a.nf, b.nf);
    if (a.nv == b.nv && a.nf == b.nf) {
        CHECK(memcmp(a.V, b.V, sizeof *a.V * 3 * (size_t)a.nv) == 0);
        CHECK(memcmp(a.F, b.F, sizeof *a.F * 3 * (size_t)a.nf) == 0);
    }
    geo_mesh_free(&a), geo_mesh_free(&b);
    geo_record_free(r);
    uf_harness_free(&s);
    uf_harness_free(&h);
}

static void a_genus1_knot_should_become_a_close_genus0_surface(void) {
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "shrinkwrap_genus0_basic", kParams, (const char *const[]){"mesh", g_knot, NULL}), 0);
    if (h.rc) { printf("  stage error: %s\n", h.err.msg); uf_harness_free(&h); return; }
    CHECK_NEAR(uf_harness_metric(&h, "euler_number_in"), 0, 0);
    CHECK_NEAR(uf_harness_metric(&h, "genus0_reached"), 1, 0);
    geo_mesh g0, last, in;
    uf_harness_read_mesh(&h, "genus0", &g0);
    uf_harness_read_mesh(&h, "mesh", &last);
    uf_harness_read_mesh(&h, "watertight_in", &in);
    check_closed_mesh(&g0, 2, 1);
    geo_record *r = uf_harness_read_record(&h, "iterations");
    uf_sw_iters it = {0};
    uf_error err = {0};
    if (r) CHECK_OK(uf_sw_iters_view(r, &it, &err), &err);
    CHECK(!it.skipped);
    CHECK_INT(it.n, 20 / 10 + 1);
    /* entry 0: the wrap subdivided until ≥ min_size, V → 4V − 6 per round for genus 0 */
    long long nv = g0.nv;
    while (nv < 3000) nv = 4 * nv - 6;
    CHECK_INT(it.nv[0], nv);
    double alpha = uf_harness_metric(&h, "alpha_used"), lo = uf_harness_metric(&h, "alpha_lo"),
           hi = uf_harness_metric(&h, "alpha_hi");
    CHECK(hi - lo <= 0.01 + 1e-12);
    CHECK(alpha >= hi - 1e-12 && alpha <= hi + 0.01 + 1e-12);
    size_t best = 0;
    for (size_t k = 0; k < it.n; k++) {
        CHECK_INT(it.round[k], 0);
        if (it.chamfer[k] < it.chamfer[best]) best = k;
        if (it.euler[k] == 2) {
            geo_mesh m;
            geo_mesh_init(&m);
            CHECK_OK(uf_sw_iters_mesh(&it, k, &m, &err), &err);
            check_closed_mesh(&m, 2, 1);
            geo_mesh_free(&m);
        }
    }
    /* the last iterate is the `mesh` output */
    CHECK_INT(it.nv[it.n - 1], last.nv);
    /* The wrap's vertices lie on facets carved by balls narrower than alpha around points at
     * distance offset (0.1) from the input, so every wrap vertex (midpoints included) is within
     * alpha + offset of an input vertex and every input vertex within about alpha of the wrap:
     * the chamfer (two means) of the best iterate is below 2·(alpha + offset) + 1 voxel of
     * slack for the attraction field's outward bias (~1.5 voxels, spec §4.1). */
    CHECK(it.chamfer[best] < 2 * (alpha + 0.1) + 1);
    /* the pick: genus 0, closed, remeshed */
    uf_harness s;
    CHECK_INT(uf_harness_run(&s, "select_genus0_reference", "{}",
                             (const char *const[]){"iterations", uf_harness_output(&h, "iterations"), NULL}), 0);
    geo_mesh fin;
    uf_harness_read_mesh(&s, "mesh", &fin);
    check_closed_mesh(&fin, 2, 1);
    CHECK_NEAR(uf_harness_metric(&s, "picked_iterate"), (double)best, 0);
    CHECK_NEAR(uf_harness_metric(&s, "fallback"), 0, 0);
    geo_mesh_free(&fin), geo_mesh_free(&g0), geo_mesh_free(&last), geo_mesh_free(&in);
    geo_record_free(r);
    uf_harness_free(&s);
    uf_harness_free(&h);
}

static void a_sphere_should_be_wrapped_when_skip_is_off(void) {
    uf_harness h;
    char p[2048];
    snprintf(p, sizeof p, "%.*s, \"skip_if_genus0\": false}", (int)strlen(kParams) - 1, kParams);
    CHECK_INT(uf_harness_run(&h, "shrinkwrap_genus0_basic", p, (const char *const[]){"mesh", g_sphere, NULL}), 0);
    CHECK_NEAR(uf_harness_metric(&h, "skipped"), 0, 0);
    geo_mesh m;
    uf_harness_read_mesh(&h, "mesh", &m);
    check_closed_mesh(&m, 2, 1);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void an_open_surface_should_be_made_watertight_with_make_manifold(void) {
    /* a sphere with a few faces cut out: Euler 1, not watertight */
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(3, 20, kC, &m.V, &m.nv, &m.F, &m.nf);
    m.nf -= 3;
    char path[4200];
    snprintf(path, sizeof path, "%s.open.ply", g_sphere);
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(path, &m, &err), &err);
    geo_mesh_free(&m);
    char p[2048];
    snprintf(p, sizeof p, "%.*s, \"make_manifold\": true, \"watertight_fraction\": 0.1}", (int)strlen(kParams) - 1,
             kParams);
    uf_harness h;
    CHECK_INT(uf_harness_run(&h, "shrinkwrap_genus0_basic", p, (const char *const[]){"mesh", path, NULL}), 0);
    if (h.rc) printf("  stage error: %s\n", h.err.msg);
    CHECK_NEAR(uf_harness_metric(&h, "made_watertight"), 1, 0);
    geo_mesh w, last;
    uf_harness_read_mesh(&h, "watertight_in", &w);
    check_closed_mesh(&w, 2, 1);
    uf_harness_read_mesh(&h, "mesh", &last);
    check_closed_mesh(&last, 2, 1);
    /* the results are in the input's frame: the last iterate surrounds the sphere's centre */
    double c[3] = {0, 0, 0};
    for (int i = 0; i < last.nv; i++)
        for (int d = 0; d < 3; d++) c[d] += last.V[3 * i + d] / last.nv;
    for (int d = 0; d < 3; d++) CHECK_NEAR(c[d], kC[d], 1.0);
    geo_mesh_free(&w), geo_mesh_free(&last);
    uf_harness_free(&h);
}

static void fewer_total_iterations_than_one_epoch_should_fail_naming_them(void) {
    uf_harness h;
    int rc = uf_harness_run(&h, "shrinkwrap_genus0_basic",
                            "{\"total_shrinkwrap_iters\": 5, \"remesh_iters\": 10, \"genus0_alpha_auto\": true}",
                            (const char *const[]){"mesh", g_knot, NULL});
    CHECK(rc != 0);
    CHECK(strstr(h.err.msg, "total_shrinkwrap_iters") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_sphere, sizeof g_sphere, "%s/sphere.ply", dir);
    snprintf(g_knot, sizeof g_knot, "%s/knot.ply", dir);
    free(dir);
    sw_write_sphere(g_sphere, 3, 20, kC);
    sw_write_knot(g_knot, 80, 50);
    UF_RUN(a_genus0_input_should_pass_through_untouched);
    UF_RUN(a_genus1_knot_should_become_a_close_genus0_surface);
    UF_RUN(a_sphere_should_be_wrapped_when_skip_is_off);
    UF_RUN(an_open_surface_should_be_made_watertight_with_make_manifold);
    UF_RUN(fewer_total_iterations_than_one_epoch_should_fail_naming_them);
    return uf_test_done();
}
