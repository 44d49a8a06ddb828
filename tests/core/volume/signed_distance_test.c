/* tests/core/volume/signed_distance_test.c: the reference's signed distance, by brute force and numpy. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/signed_distance.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* Nearest voxel with (v != 0) == want; the distance, or -1 if none. */
static double nearest(const uint8_t *v, const size_t d[3], size_t i0, size_t i1, size_t i2, int want) {
    double best = -1;
    for (size_t a = 0; a < d[0]; a++)
        for (size_t b = 0; b < d[1]; b++)
            for (size_t c = 0; c < d[2]; c++) {
                if ((v[(a * d[1] + b) * d[2] + c] != 0) != want) continue;
                double x = (double)a - (double)i0, y = (double)b - (double)i1, z = (double)c - (double)i2;
                double r = sqrt(x * x + y * y + z * z);
                if (best < 0 || r < best) best = r;
            }
    return best;
}

static void signed_distance_should_be_inside_distance_minus_one_and_minus_outside_distance(void) {
    static const size_t shapes[][3] = {{7, 8, 9}, {1, 10, 10}, {5, 1, 6}};
    pyc_rng r = {17};
    uf_error err = {0};
    for (int s = 0; s < 3; s++) {
        const size_t *d = shapes[s], n = d[0] * d[1] * d[2];
        uint8_t *v = malloc(n);
        for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(&r) < 0.5 ? 0 : 3;
        double *phi = malloc(n * sizeof *phi);
        CHECK_OK(geo_signed_distance(v, d, phi, &err), &err);
        for (size_t a = 0; a < d[0]; a++)
            for (size_t b = 0; b < d[1]; b++)
                for (size_t c = 0; c < d[2]; c++) {
                    size_t e = (a * d[1] + b) * d[2] + c;
                    if (v[e]) CHECK_NEAR(phi[e], nearest(v, d, a, b, c, 0) - 1.0, 1e-12);
                    else CHECK_NEAR(phi[e], -nearest(v, d, a, b, c, 1), 1e-12);
                }
        free(v);
        free(phi);
    }
}

static void signed_distance_should_be_zero_exactly_on_the_inner_boundary_layer_of_a_ball(void) {
    const size_t d[3] = {21, 21, 21}, n = 21 * 21 * 21;
    uint8_t *v = malloc(n);
    for (int a = 0; a < 21; a++)
        for (int b = 0; b < 21; b++)
            for (int c = 0; c < 21; c++)
                v[(a * 21 + b) * 21 + c] = (a - 10.2) * (a - 10.2) + (b - 9.9) * (b - 9.9) + (c - 10) * (c - 10) <= 49;
    double *phi = malloc(n * sizeof *phi);
    uf_error err = {0};
    CHECK_OK(geo_signed_distance(v, d, phi, &err), &err);
    for (int a = 1; a < 20; a++)
        for (int b = 1; b < 20; b++)
            for (int c = 1; c < 20; c++) {
                size_t e = (size_t)((a * 21 + b) * 21 + c);
                int face_bg = !v[e - 1] || !v[e + 1] || !v[e - 21] || !v[e + 21] || !v[e - 441] || !v[e + 441];
                int face_fg = v[e - 1] || v[e + 1] || v[e - 21] || v[e + 21] || v[e - 441] || v[e + 441];
                if (v[e]) CHECK_INT(phi[e] == 0.0, face_bg);
                else CHECK_INT(phi[e] == -1.0, face_fg);
            }
    CHECK_NEAR(phi[(10 * 21 + 10) * 21 + 10], nearest(v, d, 10, 10, 10, 0) - 1.0, 1e-12);
    CHECK(phi[(10 * 21 + 10) * 21 + 10] > 5.0); /* the centre is deep inside */
    free(v);
    free(phi);
}

static void signed_distance_should_equal_the_reference_expression_in_numpy(void) {
    if (!pycheck_available("signed_distance")) return;
    const size_t d[3] = {19, 23, 17}, n = 19 * 23 * 17;
    pyc_rng r = {5};
    uint8_t *v = malloc(3 * n); /* random, all foreground, all background */
    for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(&r) < 0.9 ? 1 : 0;
    memset(v + n, 1, n);
    memset(v + 2 * n, 0, n);
    double *phi = malloc(n * sizeof *phi), *ref = malloc(3 * n * sizeof *ref);
    char *dir = pycheck_dir(), script[1024];
    CHECK_INT(pycheck_write(dir, "b.u8", v, 3 * n), 0);
    snprintf(script, sizeof script,
             "out = []\n"
             "for pos in np.fromfile('b.u8', np.uint8).reshape(3, %zu, %zu, %zu) > 0:\n"
             "    neg = np.logical_not(pos)\n"
             "    res = ndi.distance_transform_edt(neg) * neg - (ndi.distance_transform_edt(pos) - 1) * pos\n"
             "    out.append(res * -1)\n"
             "np.stack(out).astype('<f8').tofile('phi.f8')\n",
             d[0], d[1], d[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "phi.f8", ref, 3 * n * sizeof *ref), 0);
    uf_error err = {0};
    for (int k = 0; k < 3; k++) {
        CHECK_OK(geo_signed_distance(v + (size_t)k * n, d, phi, &err), &err);
        CHECK(memcmp(phi, ref + (size_t)k * n, n * sizeof *phi) == 0); /* bit-identical, signs of zeros too */
    }
    pycheck_done(dir);
    free(v);
    free(phi);
    free(ref);
}

int main(void) {
    UF_RUN(signed_distance_should_be_inside_distance_minus_one_and_minus_outside_distance);
    UF_RUN(signed_distance_should_be_zero_exactly_on_the_inner_boundary_layer_of_a_ball);
    UF_RUN(signed_distance_should_equal_the_reference_expression_in_numpy);
    return uf_test_done();
}
