/* tests/stages/select_genus0_reference_test.c: the seed's pick after the shrinkwrap — the
 * first iterate with the smallest chamfer distance, unless it is not genus 0: then the
 * closest genus-0 iterate with a warning, and an error naming what to change when there is
 * none; the isotropic remesh keeps the topology; `remesh: false` returns the iterate as
 * stored. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/shrinkwrap.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/stages/shrinkwrap_fixtures.h"

static char g_dir[4096];
static const double kC[3] = {30, 30, 30};

/* Writes an iterations record whose entries are the given meshes with these chamfers. */
static void write_record(const char *path, fx_mesh *ms, const double *chamfer, int n) {
    geo_shrinkwrap_result r;
    geo_shrinkwrap_result_init(&r);
    r.n = n;
    r.chamfer = calloc((size_t)n, sizeof *r.chamfer), r.lr = calloc((size_t)n, sizeof *r.lr);
    r.euler = calloc((size_t)n, sizeof *r.euler), r.iter = calloc((size_t)n, sizeof *r.iter);
    uf_error err = {0};
    for (int k = 0; k < n; k++) {
        r.chamfer[k] = chamfer[k];
        geo_mesh_init(&r.iter[k]);
        CHECK_OK(geo_mesh_alloc(&r.iter[k], ms[k].nv, ms[k].nf, &err), &err);
        memcpy(r.iter[k].V, ms[k].V, sizeof(double) * 3 * (size_t)ms[k].nv);
        memcpy(r.iter[k].F, ms[k].F, sizeof(int32_t) * 3 * (size_t)ms[k].nf);
        CHECK_OK(geo_euler_number(ms[k].F, ms[k].nf, ms[k].nv, &r.euler[k], &err), &err);
    }
    geo_record *rec = NULL;
    CHECK_OK(uf_sw_record_from_result(&r, 0, NULL, &rec, &err), &err);
    CHECK_OK(geo_record_write_mat(path, rec, &err), &err);
    geo_record_free(rec);
    geo_shrinkwrap_result_free(&r);
}

static int run(const char *rec, const char *params, uf_harness *h) {
    return uf_harness_run(h, "select_genus0_reference", params, (const char *const[]){"iterations", rec, NULL});
}

static void the_closest_genus0_iterate_should_be_picked_first_on_ties(void) {
    fx_mesh ms[3] = {fx_icosphere(2, 10, kC), fx_icosphere(3, 10, kC), fx_icosphere(2, 11, kC)};
    double ch[3] = {2.0, 1.5, 1.5};
    char p[4200];
    snprintf(p, sizeof p, "%s/tie.mat", g_dir);
    write_record(p, ms, ch, 3);
    uf_harness h;
    CHECK_INT(run(p, "{\"remesh\": false}", &h), 0);
    CHECK_NEAR(uf_harness_metric(&h, "picked_iterate"), 1, 0);
    CHECK_NEAR(uf_harness_metric(&h, "fallback"), 0, 0);
    geo_mesh m;
    uf_harness_read_mesh(&h, "mesh", &m);
    CHECK_INT(m.nv, ms[1].nv);
    if (m.nv == ms[1].nv) CHECK(memcmp(m.V, ms[1].V, sizeof(double) * 3 * (size_t)m.nv) == 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    /* remeshed: still a closed genus-0 surface of about the same density */
    CHECK_INT(run(p, "{}", &h), 0);
    uf_harness_read_mesh(&h, "mesh", &m);
    check_closed_mesh(&m, 2, 1);
    CHECK(m.nv > ms[1].nv / 2 && m.nv < ms[1].nv * 2);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    for (int k = 0; k < 3; k++) fx_free(&ms[k]);
}

static void a_non_genus0_best_should_fall_back_with_a_warning(void) {
    fx_mesh ms[3] = {fx_icosphere(2, 10, kC), fx_torus(24, 12, 10, 3, kC), fx_icosphere(2, 12, kC)};
    double ch[3] = {2.0, 1.0, 1.8};
    char p[4200];
    snprintf(p, sizeof p, "%s/torus.mat", g_dir);
    write_record(p, ms, ch, 3);
    uf_harness h;
    CHECK_INT(run(p, "{\"remesh\": false}", &h), 0);
    CHECK_NEAR(uf_harness_metric(&h, "seed_iterate"), 1, 0);
    CHECK_NEAR(uf_harness_metric(&h, "picked_iterate"), 2, 0);
    CHECK_NEAR(uf_harness_metric(&h, "fallback"), 1, 0);
    uf_harness_free(&h);
    /* only the torus: nothing to pick */
    snprintf(p, sizeof p, "%s/only_torus.mat", g_dir);
    write_record(p, ms + 1, ch + 1, 1);
    CHECK(run(p, "{}", &h) != 0);
    CHECK(strstr(h.err.msg, "genus0_alpha_frac") != NULL);
    CHECK(strstr(h.err.msg, "Euler number 0") != NULL);
    uf_harness_free(&h);
    for (int k = 0; k < 3; k++) fx_free(&ms[k]);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_dir, sizeof g_dir, "%s", dir);
    free(dir);
    UF_RUN(the_closest_genus0_iterate_should_be_picked_first_on_ties);
    UF_RUN(a_non_genus0_best_should_fall_back_with_a_warning);
    return uf_test_done();
}
