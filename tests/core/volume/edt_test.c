/* tests/core/volume/edt_test.c: the exact EDT against brute force and against scipy. */
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/volume/edt.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* Random volume: each voxel is zero with probability p_zero. */
static uint8_t *random_binary(pyc_rng *r, size_t n, double p_zero) {
    uint8_t *v = malloc(n);
    for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(r) < p_zero ? 0 : 1 + (uint8_t)(pyc_next(r) % 200);
    return v;
}

/* Brute force: min over all zero voxels q of ((s0 d0)² + (s1 d1)²) + (s2 d2)²; -1 if none. */
static double brute(const uint8_t *v, const size_t dims[3], const double s[3], size_t i0, size_t i1, size_t i2) {
    if (!v[(i0 * dims[1] + i1) * dims[2] + i2]) return 0.0;
    double best = -1.0;
    for (size_t q0 = 0; q0 < dims[0]; q0++)
        for (size_t q1 = 0; q1 < dims[1]; q1++)
            for (size_t q2 = 0; q2 < dims[2]; q2++) {
                if (v[(q0 * dims[1] + q1) * dims[2] + q2]) continue;
                double a = s[0] * ((double)i0 - (double)q0), b = s[1] * ((double)i1 - (double)q1),
                       c = s[2] * ((double)i2 - (double)q2);
                double d2 = (a * a + b * b) + c * c;
                if (best < 0 || d2 < best) best = d2;
            }
    return best;
}

static void edt_should_equal_brute_force_on_random_volumes(void) {
    static const size_t shapes[][3] = {{1, 1, 1}, {1, 1, 17}, {1, 13, 1}, {11, 1, 1}, {5, 7, 3},
                                       {8, 1, 9}, {6, 6, 6}, {3, 10, 12}, {9, 4, 2}, {2, 2, 2}};
    static const double samplings[][3] = {{1, 1, 1}, {0.5, 1.7, 2.3}, {3.0, 0.25, 1.0}};
    static const double pz[] = {0.03, 0.2, 0.6, 0.95};
    pyc_rng r = {42};
    uf_error err = {0};
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++)
        for (size_t k = 0; k < 3; k++)
            for (size_t z = 0; z < 4; z++) {
                const size_t *dims = shapes[s], n = dims[0] * dims[1] * dims[2];
                uint8_t *v = random_binary(&r, n, pz[z]);
                if (!memchr(v, 0, n)) v[pyc_next(&r) % n] = 0; /* the all-ones case is tested apart */
                double *d = malloc(n * sizeof *d), *d2 = malloc(n * sizeof *d2);
                CHECK_OK(geo_edt(v, dims, samplings[k], 0, d, &err), &err);
                CHECK_OK(geo_edt(v, dims, samplings[k], 1, d2, &err), &err);
                int bad = 0;
                for (size_t i0 = 0; i0 < dims[0]; i0++)
                    for (size_t i1 = 0; i1 < dims[1]; i1++)
                        for (size_t i2 = 0; i2 < dims[2]; i2++) {
                            size_t e = (i0 * dims[1] + i1) * dims[2] + i2;
                            double b = brute(v, dims, samplings[k], i0, i1, i2);
                            if (!(fabs(d2[e] - b) <= 1e-12 * b) || !(fabs(d[e] - sqrt(b)) <= 1e-12 * sqrt(b))) {
                                if (!bad++)
                                    CHECK_NEAR(d2[e], b, 1e-12 * b);
                            }
                            if (k == 0 && d2[e] != b) bad++; /* unit sampling: exact integers */
                        }
                CHECK_INT(bad, 0);
                free(v);
                free(d);
                free(d2);
            }
}

static void edt_should_give_zero_everywhere_on_an_all_zero_volume(void) {
    const size_t dims[3] = {4, 5, 6};
    uint8_t v[120] = {0};
    double d[120];
    uf_error err = {0};
    CHECK_OK(geo_edt(v, dims, NULL, 0, d, &err), &err);
    for (int i = 0; i < 120; i++) CHECK(d[i] == 0.0);
}

/* scipy's feature transform of an all-ones volume points at index (-1, 0, 0). */
static void edt_should_measure_to_scipys_phantom_feature_on_an_all_one_volume(void) {
    const size_t dims[3] = {3, 4, 5};
    const double s[3] = {2.0, 0.5, 3.0};
    uint8_t v[60];
    double d[60];
    memset(v, 7, sizeof v);
    uf_error err = {0};
    CHECK_OK(geo_edt(v, dims, s, 0, d, &err), &err);
    for (size_t i0 = 0; i0 < 3; i0++)
        for (size_t i1 = 0; i1 < 4; i1++)
            for (size_t i2 = 0; i2 < 5; i2++) {
                double a = 2.0 * (double)(i0 + 1), b = 0.5 * (double)i1, c = 3.0 * (double)i2;
                CHECK_NEAR(d[(i0 * 4 + i1) * 5 + i2], sqrt(a * a + b * b + c * c), 1e-12);
            }
}

static void edt_should_not_depend_on_the_thread_count(void) {
#ifdef _OPENMP
    const size_t dims[3] = {37, 41, 29}, n = 37 * 41 * 29;
    const double s[3] = {0.7, 1.3, 1.1};
    pyc_rng r = {7};
    uint8_t *v = random_binary(&r, n, 0.01);
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    uf_error err = {0};
    int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    CHECK_OK(geo_edt(v, dims, s, 0, a, &err), &err);
    omp_set_num_threads(3);
    CHECK_OK(geo_edt(v, dims, s, 0, b, &err), &err);
    omp_set_num_threads(saved);
    CHECK(memcmp(a, b, n * sizeof *a) == 0);
    free(v);
    free(a);
    free(b);
#else
    uf_test_skip("built without OpenMP: one thread only");
#endif
}

static void two_sided_edt_should_equal_the_two_one_sided_transforms_bit_for_bit(void) {
    static const size_t shapes[][3] = {{9, 8, 7}, {1, 30, 20}, {16, 1, 1}, {5, 6, 1}};
    static const double s[3] = {0.16, 1.0, 2.5};
    pyc_rng r = {99};
    uf_error err = {0};
    for (int k = 0; k < 4; k++)
        for (int z = 0; z < 4; z++)
            for (int aniso = 0; aniso < 2; aniso++) {
                const size_t *dims = shapes[k], n = dims[0] * dims[1] * dims[2];
                uint8_t *v = random_binary(&r, n, z == 0 ? 0.0 : z == 3 ? 1.0 : 0.3 * z), *inv = malloc(n);
                for (size_t i = 0; i < n; i++) inv[i] = !v[i];
                double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *two = malloc(n * sizeof *two);
                const double *sp = aniso ? s : NULL;
                CHECK_OK(geo_edt(v, dims, sp, 0, a, &err), &err);
                CHECK_OK(geo_edt(inv, dims, sp, 0, b, &err), &err);
                CHECK_OK(geo_edt_two_sided(v, dims, sp, 0, two, &err), &err);
                size_t bad = 0;
                for (size_t i = 0; i < n; i++) bad += two[i] != (v[i] ? a[i] : b[i]);
                CHECK_INT(bad, 0);
                free(v);
                free(inv);
                free(a);
                free(b);
                free(two);
            }
}

static void edt_should_reject_zero_dims_bad_sampling_and_overflowing_sizes(void) {
    uint8_t v[4] = {0};
    double d[4];
    uf_error err = {0};
    CHECK_INT(geo_edt(v, (const size_t[3]){2, 0, 2}, NULL, 0, d, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "dimension 1 is zero") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_edt(v, (const size_t[3]){2, 2, 1}, (const double[3]){1, -1, 1}, 0, d, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "sampling[1]") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_edt(v, (const size_t[3]){SIZE_MAX / 2, 4, 4}, NULL, 0, d, &err), UF_ENOMEM);
    CHECK(strstr(err.msg, "too large") != NULL);
}

static void edt_should_equal_scipy_distance_transform_edt(void) {
    if (!pycheck_available("edt")) return;
    static const size_t shapes[][3] = {{23, 17, 31}, {1, 40, 33}, {12, 12, 1}};
    static const double s[3] = {0.16, 0.5, 1.25};
    pyc_rng r = {2024};
    uf_error err = {0};
    uint8_t *v[3];
    char *dir = pycheck_dir(), script[2048];
    int len = snprintf(script, sizeof script, "for k, shape in enumerate([");
    for (int k = 0; k < 3; k++) {
        const size_t *dims = shapes[k], n = dims[0] * dims[1] * dims[2];
        v[k] = random_binary(&r, n, k == 2 ? 0.0 : 0.05); /* the third is all ones */
        char name[32];
        snprintf(name, sizeof name, "in%d.u8", k);
        CHECK_INT(pycheck_write(dir, name, v[k], n), 0);
        len += snprintf(script + len, sizeof script - (size_t)len, "(%zu, %zu, %zu), ", dims[0], dims[1], dims[2]);
    }
    snprintf(script + len, sizeof script - (size_t)len,
             "]):\n"
             "    v = np.fromfile('in%%d.u8' %% k, np.uint8).reshape(shape)\n"
             "    ndi.distance_transform_edt(v, sampling=(%.17g, %.17g, %.17g)).astype('<f8').tofile('out%%d.f8' %% k)\n"
             "    ndi.distance_transform_edt(v).astype('<f8').tofile('iso%%d.f8' %% k)\n",
             s[0], s[1], s[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    for (int k = 0; k < 3; k++) {
        const size_t *dims = shapes[k], n = dims[0] * dims[1] * dims[2];
        double *mine = malloc(n * sizeof *mine), *ref = malloc(n * sizeof *ref),
               *mine_iso = malloc(n * sizeof *mine), *ref_iso = malloc(n * sizeof *ref);
        CHECK_OK(geo_edt(v[k], dims, s, 0, mine, &err), &err);
        CHECK_OK(geo_edt(v[k], dims, NULL, 0, mine_iso, &err), &err);
        char name[32];
        snprintf(name, sizeof name, "out%d.f8", k);
        CHECK_INT(pycheck_read(dir, name, ref, n * sizeof *ref), 0);
        snprintf(name, sizeof name, "iso%d.f8", k);
        CHECK_INT(pycheck_read(dir, name, ref_iso, n * sizeof *ref), 0);
        size_t bad = 0, bad_iso = 0;
        for (size_t i = 0; i < n; i++) {
            if (!(fabs(mine[i] - ref[i]) <= 1e-12 * (1.0 + ref[i]))) bad++;
            if (mine_iso[i] != ref_iso[i]) bad_iso++;
        }
        CHECK_INT(bad, 0);
        CHECK_INT(bad_iso, 0); /* unit sampling: bit-identical */
        free(v[k]);
        free(mine);
        free(ref);
        free(mine_iso);
        free(ref_iso);
    }
    pycheck_done(dir);
}

int main(void) {
    UF_RUN(edt_should_equal_brute_force_on_random_volumes);
    UF_RUN(edt_should_give_zero_everywhere_on_an_all_zero_volume);
    UF_RUN(edt_should_measure_to_scipys_phantom_feature_on_an_all_one_volume);
    UF_RUN(edt_should_not_depend_on_the_thread_count);
    UF_RUN(two_sided_edt_should_equal_the_two_one_sided_transforms_bit_for_bit);
    UF_RUN(edt_should_reject_zero_dims_bad_sampling_and_overflowing_sizes);
    UF_RUN(edt_should_equal_scipy_distance_transform_edt);
    return uf_test_done();
}
