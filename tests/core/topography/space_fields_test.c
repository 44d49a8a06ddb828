/* tests/core/topography/space_fields_test.c: the Step 5 fields on a box equal the whole-volume
 * fields bit for bit on the valid box, and look-ups beyond it are reported. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/poisson.h"
#include "stages/core/topography/resample.h"
#include "stages/core/topography/space_fields.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* A lumpy blob in a padded 60×52×56 volume. */
static uint8_t *blob(const size_t P[3]) {
    uint8_t *B = calloc(P[0] * P[1] * P[2], 1);
    for (size_t i = 0; i < P[0]; i++)
        for (size_t j = 0; j < P[1]; j++)
            for (size_t k = 0; k < P[2]; k++) {
                const double x = i - 30.0, y = j - 25.0, z = k - 28.0, r = sqrt(x * x + y * y + z * z);
                B[(i * P[1] + j) * P[2] + k] = r < 11 + 2 * sin(0.5 * x) * cos(0.4 * y);
            }
    return B;
}

/* Every stored value of `box` in its valid box equals `whole`'s. */
static int same_on_valid(const geo_topo_vfield *box, const geo_topo_vfield *whole) {
    int bad = 0;
    for (size_t i = box->lo[0]; i < box->hi[0]; i++)
        for (size_t j = box->lo[1]; j < box->hi[1]; j++)
            for (size_t k = box->lo[2]; k < box->hi[2]; k++) {
                const size_t e = ((i - box->origin[0]) * box->dims[1] + j - box->origin[1]) * box->dims[2] + k - box->origin[2];
                const size_t g = (i * whole->dims[1] + j) * whole->dims[2] + k;
                for (int c = 0; c < 3; c++) bad += memcmp(&box->c[c][e], &whole->c[c][g], sizeof(double)) != 0;
            }
    return bad;
}

static void box_fields_should_equal_whole_fields_where_valid(void) {
    const size_t P[3] = {60, 52, 56};
    uint8_t *B = blob(P);
    const double pts[6] = {24, 20, 22, 36, 30, 33}; /* a reach around the blob's middle */
    const geo_topo_box reach = geo_topo_box_of_points(pts, 2, 3.0, P), whole = geo_topo_box_whole(P);
    geo_topo_vfield a = {0}, w = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_sdf_field(B, P, reach, 1.0, NULL, NULL, &a, &err), &err);
    CHECK_OK(geo_topo_sdf_field(B, P, whole, 1.0, NULL, NULL, &w, &err), &err);
    CHECK(a.dims[0] * a.dims[1] * a.dims[2] < P[0] * P[1] * P[2]);
    for (int d = 0; d < 3; d++) CHECK(a.lo[d] <= reach.lo[d] && a.hi[d] >= reach.lo[d] + reach.n[d]);
    CHECK_INT(same_on_valid(&a, &w), 0);
    /* a look-up inside the reach is served; one beyond the valid box is a miss */
    const geo_topo_field fa = geo_topo_vfield_view(&a), fw = geo_topo_vfield_view(&w);
    const double q[6] = {30.3, 25.7, 28.1, 5.5, 5.5, 5.5};
    double va[6], vw[6];
    CHECK_INT(geo_topo_field_sample(&fa, q, 2, va), 1);
    CHECK_INT(geo_topo_field_sample(&fw, q, 2, vw), 0);
    CHECK(!memcmp(va, vw, 3 * sizeof(double)) && isnan(va[3]));
    geo_topo_vfield_free(&a), geo_topo_vfield_free(&w);
    /* the harmonic field: resize and σ = 3 on a box */
    uint8_t *Bd;
    size_t q3[3];
    CHECK_OK(geo_topo_downsample_binary(B, P, 2.0, &Bd, q3, &err), &err);
    double *u = malloc(sizeof *u * q3[0] * q3[1] * q3[2]);
    CHECK_OK(geo_topo_poisson_distance(Bd, q3, NULL, NULL, u, NULL, &err), &err);
    CHECK_OK(geo_topo_resized_field(u, q3, P, reach, 3.0, NULL, NULL, &a, &err), &err);
    CHECK_OK(geo_topo_resized_field(u, q3, P, whole, 3.0, NULL, NULL, &w, &err), &err);
    CHECK_INT(same_on_valid(&a, &w), 0);
    geo_topo_vfield_free(&a), geo_topo_vfield_free(&w);
    free(B), free(Bd), free(u);
}

int main(void) {
    UF_RUN(box_fields_should_equal_whole_fields_where_valid);
    return uf_test_done();
}
