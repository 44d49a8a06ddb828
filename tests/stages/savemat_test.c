/* tests/stages/savemat_test.c: gathering records, renames, named numbers and clashes. */
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_a[4096], g_b[4096];

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_a, sizeof g_a, "%s/a.mat", dir);
    snprintf(g_b, sizeof g_b, "%s/b.mat", dir);
    free(dir);
    uf_error err = {0};
    geo_record *a = geo_record_new(), *b = geo_record_new();
    const double h[3] = {0.1, -0.2, 0.3};
    double c[12];
    for (int i = 0; i < 12; i++) c[i] = i / 12.0;
    size_t dims[2] = {3, 4};
    CHECK_OK(geo_record_add_row(a, "surf_H", h, 3, &err), &err);
    CHECK_OK(geo_record_add(b, "colors", GEO_CLASS_DOUBLE, 2, dims, c, &err), &err);
    CHECK_OK(geo_record_write_mat(g_a, a, &err), &err);
    CHECK_OK(geo_record_write_mat(g_b, b, &err), &err);
    geo_record_free(a);
    geo_record_free(b);
}

static void seed_curvature_stats_should_have_the_three_fields(void) {
    const char *in[] = {"a", g_a, "b", g_b, NULL};
    uf_harness h;
    uf_harness_run(&h, "savemat",
                   "{\"names\": [\"voxel_size\"], \"values\": [0.16], \"rename\": [\"colors=surf_H_colors\"]}", in);
    CHECK_OK(h.rc, &h.err);
    geo_record *r = uf_harness_read_record(&h, "record");
    CHECK(r && r->n == 3);
    if (r && r->n == 3) {
        CHECK_STR(r->fields[0].name, "surf_H");
        CHECK_STR(r->fields[1].name, "surf_H_colors");
        CHECK_STR(r->fields[2].name, "voxel_size");
        CHECK_INT(r->fields[1].dims[0], 3);
        CHECK_INT(r->fields[1].dims[1], 4);
        CHECK_NEAR(((double *)r->fields[1].data)[5], 5 / 12.0, 0);
        CHECK_NEAR(((double *)r->fields[2].data)[0], 0.16, 0);
    }
    geo_record_free(r);
    uf_harness_free(&h);
}

static void clashes_and_mismatches_should_be_errors(void) {
    const char *in[] = {"a", g_a, "b", g_a, NULL};
    uf_harness h;
    uf_harness_run(&h, "savemat", "{}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "field 'surf_H' comes from input 'b' and from input 'a'; rename one");
    uf_harness_free(&h);
    const char *in2[] = {"a", g_a, NULL};
    uf_harness_run(&h, "savemat", "{\"names\": [\"x\", \"y\"], \"values\": [1]}", in2);
    CHECK_STR(h.err.msg, "'names' has 2 entries but 'values' has 1; give one value per name");
    uf_harness_free(&h);
    uf_harness_run(&h, "savemat", "{\"rename\": [\"surf_H\"]}", in2);
    CHECK_STR(h.err.msg, "rename entry 'surf_H' is not of the form 'old=new'");
    uf_harness_free(&h);
    uf_harness_run(&h, "savemat", "{}", NULL);
    CHECK_STR(h.err.msg, "nothing to save: connect an input or give names and values");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(seed_curvature_stats_should_have_the_three_fields);
    UF_RUN(clashes_and_mismatches_should_be_errors);
    return uf_test_done();
}
