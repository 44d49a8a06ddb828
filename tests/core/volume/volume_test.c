/* tests/core/volume/volume_test.c: the volume type: sizes, refusals, transpose, 0/255 form. */
#include "stages/core/volume/volume.h"

#include <stdint.h>
#include <stdlib.h>

#include "tests/test.h"

static void alloc_should_zero_fill_and_set_unit_spacing(void) {
    geo_volume v;
    uf_error err = {0};
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc(&v, 3, 4, 5, GEO_F32, &err), &err);
    CHECK_INT(geo_volume_count(&v), 60);
    const float *p = v.data;
    int nonzero = 0;
    for (size_t i = 0; i < 60; i++) nonzero += p[i] != 0.0f;
    CHECK_INT(nonzero, 0);
    CHECK(v.spacing[0] == 1.0 && v.spacing[1] == 1.0 && v.spacing[2] == 1.0);
    geo_volume_free(&v);
    CHECK(v.data == NULL && geo_volume_count(&v) == 0);
    geo_volume_free(NULL);
}

static void zero_dimension_should_be_a_clear_error(void) {
    geo_volume v;
    uf_error err = {0};
    geo_volume_init(&v);
    CHECK_INT(geo_volume_alloc(&v, 4, 0, 4, GEO_U8, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "zero dimension") != NULL);
    CHECK(v.data == NULL);
}

static void dimensions_whose_product_overflows_should_fail_before_allocating(void) {
    geo_volume v;
    uf_error err = {0};
    geo_volume_init(&v);
    size_t big = (size_t)1 << 22; /* (2^22)^3 = 2^66 elements */
    CHECK_INT(geo_volume_alloc(&v, big, big, big, GEO_U8, &err), UF_ENOMEM);
    CHECK(strstr(err.msg, "overflows") != NULL);
    uf_error_clear(&err);
    /* 2^21·2^21·2^21 = 2^63 elements fits, ×8 bytes does not */
    CHECK_INT(geo_volume_alloc(&v, big / 2, big / 2, big / 2, GEO_F64, &err), UF_ENOMEM);
    CHECK(strstr(err.msg, "overflows") != NULL);
    CHECK(v.data == NULL);
}

static void a_volume_larger_than_physical_memory_should_be_refused_by_name(void) {
    geo_volume v;
    uf_error err = {0};
    geo_volume_init(&v);
    /* 100000^3 bytes = 1e15 bytes: more than any test machine has */
    CHECK_INT(geo_volume_alloc(&v, 100000, 100000, 100000, GEO_U8, &err), UF_ENOMEM);
    CHECK(strstr(err.msg, "100000x100000x100000") != NULL);
    CHECK(strstr(err.msg, "memory") != NULL);
    CHECK(v.data == NULL);
}

/* out[j] = in[i] with i[perm[k]] = j[k], checked element by element against the definition. */
static void transpose_should_match_numpy_axes_semantics_for_every_permutation(void) {
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    geo_volume in, out;
    uf_error err = {0};
    geo_volume_init(&in);
    geo_volume_init(&out);
    const size_t n[3] = {3, 4, 5};
    CHECK_OK(geo_volume_alloc(&in, n[0], n[1], n[2], GEO_U16, &err), &err);
    in.spacing[0] = 0.5; in.spacing[1] = 2; in.spacing[2] = 3;
    uint16_t *p = in.data;
    for (size_t i = 0; i < 60; i++) p[i] = (uint16_t)(i * 7 + 1);
    for (int q = 0; q < 6; q++) {
        const int *pm = perms[q];
        CHECK_OK(geo_volume_transpose(&in, pm, &out, &err), &err);
        for (int k = 0; k < 3; k++) {
            CHECK_INT(out.dims[k], n[pm[k]]);
            CHECK(out.spacing[k] == in.spacing[pm[k]]);
        }
        const uint16_t *o = out.data;
        int bad = 0;
        size_t j[3], i[3];
        for (j[0] = 0; j[0] < out.dims[0]; j[0]++)
            for (j[1] = 0; j[1] < out.dims[1]; j[1]++)
                for (j[2] = 0; j[2] < out.dims[2]; j[2]++) {
                    for (int k = 0; k < 3; k++) i[pm[k]] = j[k];
                    size_t oi = (j[0] * out.dims[1] + j[1]) * out.dims[2] + j[2];
                    size_t ii = (i[0] * n[1] + i[1]) * n[2] + i[2];
                    bad += o[oi] != p[ii];
                }
        CHECK_INT(bad, 0);
    }
    /* (2,1,0) twice is the identity, as the seed's double transpose */
    geo_volume back;
    geo_volume_init(&back);
    const int rev[3] = {2, 1, 0};
    CHECK_OK(geo_volume_transpose(&in, rev, &out, &err), &err);
    CHECK_OK(geo_volume_transpose(&out, rev, &back, &err), &err);
    CHECK(memcmp(back.data, in.data, 60 * sizeof(uint16_t)) == 0);
    const int notperm[3] = {0, 0, 2};
    CHECK_INT(geo_volume_transpose(&in, notperm, &out, &err), UF_EINVAL);
    geo_volume_free(&in);
    geo_volume_free(&out);
    geo_volume_free(&back);
}

static void to_u8_255_should_map_nonzero_to_255_and_keep_spacing(void) {
    geo_volume in, out;
    uf_error err = {0};
    geo_volume_init(&in);
    geo_volume_init(&out);
    CHECK_OK(geo_volume_alloc(&in, 1, 2, 3, GEO_F64, &err), &err);
    in.spacing[2] = 0.16;
    double *p = in.data;
    p[0] = 0; p[1] = 1; p[2] = -0.5; p[3] = NAN; p[4] = -0.0; p[5] = 1e-300;
    CHECK_OK(geo_volume_to_u8_255(&in, &out, &err), &err);
    const uint8_t *o = out.data;
    const uint8_t want[6] = {0, 255, 255, 255, 0, 255};
    CHECK(memcmp(o, want, 6) == 0);
    CHECK(out.dtype == GEO_U8 && out.spacing[2] == 0.16);
    geo_volume_free(&in);
    geo_volume_free(&out);
}

static void copy_should_be_deep(void) {
    geo_volume a, b;
    uf_error err = {0};
    geo_volume_init(&a);
    geo_volume_init(&b);
    CHECK_OK(geo_volume_alloc(&a, 2, 2, 2, GEO_U8, &err), &err);
    ((uint8_t *)a.data)[3] = 9;
    a.spacing[1] = 4;
    CHECK_OK(geo_volume_copy(&b, &a, &err), &err);
    ((uint8_t *)a.data)[3] = 1;
    CHECK_INT(((uint8_t *)b.data)[3], 9);
    CHECK(b.spacing[1] == 4);
    geo_volume_free(&a);
    geo_volume_free(&b);
}

/* C values per voxel: count, copy, transpose (numpy's transpose(perm + (3,))) and the 0/255
 * form keep each voxel's values together; C = 0 and an overflowing C are errors. */
static void components_should_travel_with_their_voxel(void) {
    uf_error err = {0};
    geo_volume v, t, c, b;
    geo_volume_init(&v), geo_volume_init(&t), geo_volume_init(&c), geo_volume_init(&b);
    CHECK_INT((long)geo_volume_components(&v), 1);
    CHECK_OK(geo_volume_alloc_c(&v, 2, 3, 4, 2, GEO_U16, &err), &err);
    CHECK_INT((long)geo_volume_count(&v), 48);
    for (size_t i = 0; i < 48; i++) ((uint16_t *)v.data)[i] = (uint16_t)i;
    CHECK_OK(geo_volume_copy(&c, &v, &err), &err);
    CHECK(geo_volume_components(&c) == 2 && ((uint16_t *)c.data)[47] == 47);
    CHECK_OK(geo_volume_transpose(&v, (const int[3]){2, 0, 1}, &t, &err), &err);
    CHECK(t.dims[0] == 4 && t.dims[1] == 2 && t.dims[2] == 3 && geo_volume_components(&t) == 2);
    int bad = 0;
    for (size_t j0 = 0; j0 < 4; j0++) /* t[j0, j1, j2, k] = v[j1, j2, j0, k] */
        for (size_t j1 = 0; j1 < 2; j1++)
            for (size_t j2 = 0; j2 < 3; j2++)
                for (size_t k = 0; k < 2; k++)
                    bad += ((uint16_t *)t.data)[((j0 * 2 + j1) * 3 + j2) * 2 + k] != ((j1 * 3 + j2) * 4 + j0) * 2 + k;
    CHECK_INT(bad, 0);
    CHECK_OK(geo_volume_to_u8_255(&v, &b, &err), &err);
    CHECK(geo_volume_components(&b) == 2 && ((uint8_t *)b.data)[0] == 0 && ((uint8_t *)b.data)[47] == 255);
    CHECK_INT(geo_volume_alloc_c(&t, 2, 2, 2, 0, GEO_U8, &err), UF_EINVAL);
    CHECK_INT(geo_volume_alloc_c(&t, 1u << 20, 1u << 20, 1u << 20, (size_t)1 << 40, GEO_U8, &err), UF_ENOMEM);
    geo_volume_free(&v), geo_volume_free(&t), geo_volume_free(&c), geo_volume_free(&b);
}

int main(void) {
    UF_RUN(alloc_should_zero_fill_and_set_unit_spacing);
    UF_RUN(zero_dimension_should_be_a_clear_error);
    UF_RUN(dimensions_whose_product_overflows_should_fail_before_allocating);
    UF_RUN(a_volume_larger_than_physical_memory_should_be_refused_by_name);
    UF_RUN(transpose_should_match_numpy_axes_semantics_for_every_permutation);
    UF_RUN(to_u8_255_should_map_nonzero_to_255_and_keep_spacing);
    UF_RUN(copy_should_be_deep);
    UF_RUN(components_should_travel_with_their_voxel);
    return uf_test_done();
}
