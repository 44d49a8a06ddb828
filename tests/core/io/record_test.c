/* tests/core/io/record_test.c: the record type: adding, replacing, names, ownership. */
#include "stages/core/io/record.h"

#include <stdlib.h>

#include "tests/test.h"

static void fields_should_keep_insertion_order_and_copy_data(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new();
    double v[3] = {1, 2, 3};
    CHECK_OK(geo_record_add_row(r, "b", v, 3, &err), &err);
    CHECK_OK(geo_record_add_double(r, "a", 0.16, &err), &err);
    CHECK_OK(geo_record_add_string(r, "s", "hello", &err), &err);
    v[0] = 99;
    CHECK_INT(r->n, 3);
    CHECK_STR(r->fields[0].name, "b");
    CHECK_STR(r->fields[1].name, "a");
    const geo_field *f = geo_record_get(r, "b");
    CHECK(f && f->cls == GEO_CLASS_DOUBLE && f->rank == 2 && f->dims[0] == 1 && f->dims[1] == 3);
    CHECK(((const double *)f->data)[0] == 1.0);
    f = geo_record_get(r, "s");
    CHECK(f && f->cls == GEO_CLASS_CHAR && f->dims[1] == 5);
    CHECK_STR(f->data, "hello");
    CHECK(geo_record_get(r, "missing") == NULL);
    geo_record_free(r);
    geo_record_free(NULL);
}

static void a_second_add_should_replace_in_place(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new();
    CHECK_OK(geo_record_add_double(r, "x", 1, &err), &err);
    CHECK_OK(geo_record_add_double(r, "y", 2, &err), &err);
    CHECK_OK(geo_record_add_int64(r, "x", -7, &err), &err);
    CHECK_INT(r->n, 2);
    CHECK_STR(r->fields[0].name, "x");
    CHECK(r->fields[0].cls == GEO_CLASS_INT64);
    CHECK_INT(((const int64_t *)r->fields[0].data)[0], -7);
    /* replacing a field with its own data must not read freed memory */
    const geo_field *y = geo_record_get(r, "y");
    CHECK_OK(geo_record_add(r, "y", GEO_CLASS_DOUBLE, 2, y->dims, y->data, &err), &err);
    CHECK(((const double *)geo_record_get(r, "y")->data)[0] == 2.0);
    geo_record_free(r);
}

static void invalid_names_and_ranks_should_be_refused(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new();
    CHECK_INT(geo_record_add_double(r, "1abc", 1, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'1abc'") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_record_add_double(r, "a-b", 1, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_record_add_double(r, "", 1, &err), UF_EINVAL);
    uf_error_clear(&err);
    const size_t d1[1] = {3};
    double v[3] = {0};
    CHECK_INT(geo_record_add(r, "v", GEO_CLASS_DOUBLE, 1, d1, v, &err), UF_EINVAL);
    uf_error_clear(&err);
    const size_t dims[2] = {2, 2};
    CHECK_INT(geo_record_add(r, "nodata", GEO_CLASS_DOUBLE, 2, dims, NULL, &err), UF_EINVAL);
    CHECK_INT(r->n, 0);
    geo_record_free(r);
}

static void empty_arrays_and_nd_arrays_should_be_accepted(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new();
    const size_t e[2] = {1, 0};
    CHECK_OK(geo_record_add(r, "inds", GEO_CLASS_INT64, 2, e, NULL, &err), &err);
    const size_t d[3] = {2, 3, 4};
    float a[24];
    for (int i = 0; i < 24; i++) a[i] = (float)i;
    CHECK_OK(geo_record_add(r, "a", GEO_CLASS_SINGLE, 3, d, a, &err), &err);
    size_t count = 0;
    CHECK_OK(geo_field_count(geo_record_get(r, "a"), &count, &err), &err);
    CHECK_INT(count, 24);
    CHECK_OK(geo_field_count(geo_record_get(r, "inds"), &count, &err), &err);
    CHECK_INT(count, 0);
    geo_record_free(r);
}

static void nested_records_should_be_owned_by_the_parent(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new(), *sub = geo_record_new();
    CHECK_OK(geo_record_add_logical(sub, "flag", 1, &err), &err);
    CHECK_OK(geo_record_add_struct(r, "opts", sub, &err), &err);
    const geo_field *f = geo_record_get(r, "opts");
    CHECK(f && f->cls == GEO_CLASS_STRUCT && f->sub == sub);
    CHECK_INT(((const uint8_t *)geo_record_get(f->sub, "flag")->data)[0], 1);
    /* a bad name frees the sub-record it was given (run under ASan to see a leak) */
    CHECK_INT(geo_record_add_struct(r, "9", geo_record_new(), &err), UF_EINVAL);
    geo_record_free(r);
}

int main(void) {
    UF_RUN(fields_should_keep_insertion_order_and_copy_data);
    UF_RUN(a_second_add_should_replace_in_place);
    UF_RUN(invalid_names_and_ranks_should_be_refused);
    UF_RUN(empty_arrays_and_nd_arrays_should_be_accepted);
    UF_RUN(nested_records_should_be_owned_by_the_parent);
    return uf_test_done();
}
