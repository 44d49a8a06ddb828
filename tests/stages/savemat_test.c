/* tests/stages/savemat_test.c: gathering records, renames, named numbers and clashes; volumes
 * (one component and several) as numpy's arrays in MATLAB's order, first. */
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_a[4096], g_b[4096], g_v1[4096], g_v2[4096];

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_a, sizeof g_a, "%s/a.mat", dir);
    snprintf(g_b, sizeof g_b, "%s/b.mat", dir);
    snprintf(g_v1, sizeof g_v1, "%s/v1.tif", dir);
    snprintf(g_v2, sizeof g_v2, "%s/v2.tif", dir);
    free(dir);
    uf_error err = {0};
    geo_volume v; /* uint16 2x3x4, value 100·i0 + 10·i1 + i2; then uint8 2x3x4 of 2 components */
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc(&v, 2, 3, 4, GEO_U16, &err), &err);
    for (size_t i = 0; i < 24; i++) ((uint16_t *)v.data)[i] = (uint16_t)(100 * (i / 12) + 10 * (i / 4 % 3) + i % 4);
    CHECK_OK(geo_volume_write_tiff(g_v1, &v, &err), &err);
    CHECK_OK(geo_volume_alloc_c(&v, 2, 3, 4, 2, GEO_U8, &err), &err);
    for (size_t i = 0; i < 48; i++) ((uint8_t *)v.data)[i] = (uint8_t)i;
    CHECK_OK(geo_volume_write_tiff(g_v2, &v, &err), &err);
    geo_volume_free(&v);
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

static void volumes_should_come_first_as_numpys_arrays(void) {
    const char *in[] = {"a", g_a, "va", g_v1, "vb", g_v2, NULL};
    uf_harness h;
    uf_harness_run(&h, "savemat", "{\"rename\": [\"vb=pairs\"]}", in);
    CHECK_OK(h.rc, &h.err);
    geo_record *r = uf_harness_read_record(&h, "record");
    CHECK(r && r->n == 3);
    if (r && r->n == 3) {
        const geo_field *a = &r->fields[0], *b = &r->fields[1];
        CHECK_STR(a->name, "va");
        CHECK_STR(b->name, "pairs");
        CHECK_STR(r->fields[2].name, "surf_H");
        CHECK(a->cls == GEO_CLASS_UINT16 && a->rank == 3 && a->dims[0] == 2 && a->dims[1] == 3 && a->dims[2] == 4);
        CHECK(b->cls == GEO_CLASS_UINT8 && b->rank == 4 && b->dims[0] == 2 && b->dims[1] == 3 && b->dims[2] == 4 && b->dims[3] == 2);
        int bad = 0;
        for (size_t i0 = 0; i0 < 2; i0++) /* column-major: [i0, i1, i2(, c)] at i0 + 2·(i1 + 3·(i2 + 4·c)) */
            for (size_t i1 = 0; i1 < 3; i1++)
                for (size_t i2 = 0; i2 < 4; i2++) {
                    bad += ((const uint16_t *)a->data)[i0 + 2 * (i1 + 3 * i2)] != 100 * i0 + 10 * i1 + i2;
                    for (size_t c = 0; c < 2; c++)
                        bad += ((const uint8_t *)b->data)[i0 + 2 * (i1 + 3 * (i2 + 4 * c))] != ((i0 * 3 + i1) * 4 + i2) * 2 + c;
                }
        CHECK_INT(bad, 0);
    }
    geo_record_free(r);
    uf_harness_free(&h);
    const char *in2[] = {"va", g_v1, "vb", g_v2, NULL};
    uf_harness_run(&h, "savemat", "{\"rename\": [\"vb=va\"]}", in2);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "field 'va' comes from input 'vb' and from input 'va'; rename one");
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(seed_curvature_stats_should_have_the_three_fields);
    UF_RUN(clashes_and_mismatches_should_be_errors);
    UF_RUN(volumes_should_come_first_as_numpys_arrays);
    return uf_test_done();
}
