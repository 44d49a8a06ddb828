/* tests/core/volume/gaussian_test.c: the separable Gaussian against a direct 3-D sum, plain passes and scipy. */
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/volume/gaussian.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static const char *const mode_names[] = {"reflect", "nearest", "constant", "mirror", "wrap"};

static double *random_volume(pyc_rng *r, size_t n) {
    double *v = malloc(n * sizeof *v);
    for (size_t i = 0; i < n; i++) v[i] = pyc_uniform(r) * 2.0 - 0.5;
    return v;
}

/* Direct reference: out[i] = Σ_{j0,j1,j2} w0[j0] w1[j1] w2[j2] · x̃[i + j], where x̃ is the
 * volume extended by the mode (cval outside for constant); the product kernel is built from
 * exp() directly, normalised per axis by a plain sum. */
static void direct(const double *in, const size_t dims[3], const double sigma[3], geo_boundary mode, double cval,
                   double *out) {
    double *w[3];
    int r[3];
    for (int d = 0; d < 3; d++) {
        r[d] = sigma[d] > 1e-15 ? (int)(4.0 * sigma[d] + 0.5) : 0;
        w[d] = malloc((2 * (size_t)r[d] + 1) * sizeof(double));
        double s = 0;
        for (int j = -r[d]; j <= r[d]; j++) s += w[d][j + r[d]] = sigma[d] > 1e-15 ? exp(-0.5 * j * j / (sigma[d] * sigma[d])) : 1.0;
        for (int j = 0; j <= 2 * r[d]; j++) w[d][j] /= s;
    }
    for (size_t i0 = 0; i0 < dims[0]; i0++)
        for (size_t i1 = 0; i1 < dims[1]; i1++)
            for (size_t i2 = 0; i2 < dims[2]; i2++) {
                double acc = 0;
                for (int j0 = -r[0]; j0 <= r[0]; j0++)
                    for (int j1 = -r[1]; j1 <= r[1]; j1++)
                        for (int j2 = -r[2]; j2 <= r[2]; j2++) {
                            ptrdiff_t q0 = geo_boundary_index(mode, (ptrdiff_t)i0 + j0, dims[0]);
                            ptrdiff_t q1 = geo_boundary_index(mode, (ptrdiff_t)i1 + j1, dims[1]);
                            ptrdiff_t q2 = geo_boundary_index(mode, (ptrdiff_t)i2 + j2, dims[2]);
                            double x = (q0 < 0 || q1 < 0 || q2 < 0)
                                           ? cval
                                           : in[((size_t)q0 * dims[1] + (size_t)q1) * dims[2] + (size_t)q2];
                            acc += w[0][j0 + r[0]] * w[1][j1 + r[1]] * w[2][j2 + r[2]] * x;
                        }
                out[(i0 * dims[1] + i1) * dims[2] + i2] = acc;
            }
    for (int d = 0; d < 3; d++) free(w[d]);
}

/* Plain reference of the filter's arithmetic: three full passes of scipy's symmetric
 * correlate1d, y[i] = w0·x[i] + Σ_{j=r…1} (x̃[i−j] + x̃[i+j])·w[j], with the boundary map per
 * tap.  The filter's ring/band/interleaved-lane paths must give exactly these bits. */
static void plain_passes(const double *in, const size_t dims[3], const double sigma[3], geo_boundary mode, double cval,
                         double *out) {
    const size_t n = dims[0] * dims[1] * dims[2];
    double *x = malloc(n * sizeof *x);
    memcpy(out, in, n * sizeof *out);
    for (int d = 0; d < 3; d++) {
        if (!(sigma[d] > 1e-15)) continue;
        const int r = geo_gaussian_radius(sigma[d], 4.0);
        double *k = malloc((2 * (size_t)r + 1) * sizeof *k), *w = k + r;
        geo_gaussian_kernel(sigma[d], r, k);
        memcpy(x, out, n * sizeof *x);
        const size_t stride = d == 0 ? dims[1] * dims[2] : d == 1 ? dims[2] : 1, len = dims[d];
        for (size_t e = 0; e < n; e++) {
            const size_t i = e / stride % len;
            const double *line = x + (e - i * stride);
            double acc = line[i * stride] * w[0];
            for (int j = r; j >= 1; j--) {
                ptrdiff_t a = geo_boundary_index(mode, (ptrdiff_t)i - j, len), b = geo_boundary_index(mode, (ptrdiff_t)i + j, len);
                acc += ((a < 0 ? cval : line[(size_t)a * stride]) + (b < 0 ? cval : line[(size_t)b * stride])) * w[j];
            }
            out[e] = acc;
        }
        free(k);
    }
    free(x);
}

static void boundary_index_should_extend_lines_as_scipy_documents(void) {
    /* n = 4 (a b c d), positions -5 … 8 */
    static const int expect[5][14] = {
        {3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0},        /* reflect: d c b a | a b c d | d c b a */
        {0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3},        /* nearest */
        {-1, -1, -1, -1, -1, 0, 1, 2, 3, -1, -1, -1, -1, -1}, /* constant */
        {1, 2, 3, 2, 1, 0, 1, 2, 3, 2, 1, 0, 1, 2},        /* mirror: d c b | a b c d | c b a */
        {3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0}};       /* wrap */
    for (int m = 0; m < 5; m++)
        for (int i = -5; i <= 8; i++) CHECK_INT(geo_boundary_index((geo_boundary)m, i, 4), expect[m][i + 5]);
    for (int m = 0; m < 5; m++) CHECK_INT(geo_boundary_index((geo_boundary)m, 3, 1), m == 2 ? -1 : 0);
}

static void kernel_should_have_scipys_radius_and_sum_to_one(void) {
    CHECK_INT(geo_gaussian_radius(3.0, 4.0), 12);
    CHECK_INT(geo_gaussian_radius(1.0, 4.0), 4);
    CHECK_INT(geo_gaussian_radius(0.1, 4.0), 0);
    CHECK_INT(geo_gaussian_radius(0.125, 4.0), 1); /* int(0.5 + 0.5) */
    CHECK_INT(geo_gaussian_radius(-1.0, 4.0), -1);
    double w[25], s = 0;
    geo_gaussian_kernel(3.0, 12, w);
    for (int j = 0; j < 25; j++) s += w[j];
    CHECK_NEAR(s, 1.0, 1e-15);
    for (int j = 0; j < 12; j++) CHECK(w[j] == w[24 - j] && w[j] < w[j + 1]);
    CHECK_NEAR(w[13] / w[12], exp(-1.0 / 18.0), 1e-15);
}

static void filter_should_equal_a_direct_3d_sum_for_every_mode(void) {
    static const size_t shapes[][3] = {{7, 6, 9}, {3, 11, 2}, {1, 5, 13}, {12, 1, 1}};
    static const double sigmas[][3] = {{1.0, 0.7, 1.3}, {2.0, 0.0, 0.9}, {0.5, 1.5, 3.0}};
    pyc_rng r = {5};
    uf_error err = {0};
    for (int m = 0; m < 5; m++)
        for (size_t s = 0; s < 4; s++)
            for (size_t k = 0; k < 3; k++) {
                const size_t *dims = shapes[s], n = dims[0] * dims[1] * dims[2];
                double *in = random_volume(&r, n), *out = malloc(n * sizeof *out), *ref = malloc(n * sizeof *ref);
                CHECK_OK(geo_gaussian_filter(in, dims, sigmas[k], (geo_boundary)m, 0.75, 4.0, out, &err), &err);
                direct(in, dims, sigmas[k], (geo_boundary)m, 0.75, ref);
                size_t bad = 0;
                for (size_t i = 0; i < n; i++)
                    if (!(fabs(out[i] - ref[i]) <= 1e-13)) {
                        if (!bad++) fprintf(stderr, "mode %s shape %zu sigma %zu: %.17g vs %.17g\n", mode_names[m], s, k, out[i], ref[i]);
                    }
                CHECK_INT(bad, 0);
                free(in);
                free(out);
                free(ref);
            }
}

static void filter_should_keep_a_constant_volume_constant(void) {
    const size_t dims[3] = {9, 10, 11}, n = 990;
    double *v = malloc(n * sizeof *v), *o = malloc(n * sizeof *o);
    for (size_t i = 0; i < n; i++) v[i] = 2.5;
    uf_error err = {0};
    for (int m = 0; m < 5; m++) {
        CHECK_OK(geo_gaussian_filter(v, dims, (const double[3]){3, 3, 3}, (geo_boundary)m, 2.5, 4.0, o, &err), &err);
        for (size_t i = 0; i < n; i++) CHECK_NEAR(o[i], 2.5, 1e-14);
    }
    free(v);
    free(o);
}

static void filter_should_give_the_same_bits_in_place_and_for_any_thread_count(void) {
    const size_t dims[3] = {21, 34, 47}, n = 21 * 34 * 47;
    pyc_rng r = {11};
    double *v = random_volume(&r, n), *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    const double sigma[3] = {3, 3, 3};
    uf_error err = {0};
    CHECK_OK(geo_gaussian_filter(v, dims, sigma, GEO_BOUNDARY_REFLECT, 0, 4.0, a, &err), &err);
    memcpy(b, v, n * sizeof *b);
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    omp_set_num_threads(saved == 1 ? 3 : 1);
#endif
    CHECK_OK(geo_gaussian_filter(b, dims, sigma, GEO_BOUNDARY_REFLECT, 0, 4.0, b, &err), &err);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    CHECK(memcmp(a, b, n * sizeof *a) == 0);
    free(v);
    free(a);
    free(b);
}

/* Shapes and sigmas that reach every path: rows longer than a chunk with a ragged tail
 * (300 = 128 + 128 + 44), a last band of 5 rows and an odd row count for the paired outputs,
 * radii larger than the volume, radius 0, skipped axes (axis 2 alone on 8-line groups, axis
 * 1 alone), in place, one thread and all threads. */
static void filter_should_give_the_bits_of_plain_correlate1d_passes_on_every_path(void) {
    static const size_t shapes[][3] = {{9, 21, 300}, {4, 3, 5}, {17, 16, 64}, {6, 13, 7}, {10, 10, 10}, {3, 40, 41}};
    static const double sigmas[][3] = {{3.0, 3.0, 3.0}, {3.0, 2.0, 3.0}, {1.0, 0.0, 2.0}, {0.0, 2.0, 0.0},
                                       {0.1, 0.1, 0.1}, {0.8, 1.7, 0.3}};
    pyc_rng r = {23};
    uf_error err = {0};
    for (size_t s = 0; s < sizeof shapes / sizeof shapes[0]; s++)
        for (int m = 0; m < 5; m++) {
            const size_t *dims = shapes[s], n = dims[0] * dims[1] * dims[2];
            double *in = random_volume(&r, n), *out = malloc(n * sizeof *out), *ref = malloc(n * sizeof *ref);
            plain_passes(in, dims, sigmas[s], (geo_boundary)m, 0.75, ref);
            CHECK_OK(geo_gaussian_filter(in, dims, sigmas[s], (geo_boundary)m, 0.75, 4.0, out, &err), &err);
            int same = memcmp(out, ref, n * sizeof *out) == 0;
            if (!same) fprintf(stderr, "shape %zu mode %s differs from the plain passes\n", s, mode_names[m]);
            CHECK(same);
#ifdef _OPENMP
            int saved = omp_get_max_threads();
            omp_set_num_threads(1);
#endif
            memcpy(out, in, n * sizeof *out); /* in place, one thread */
            CHECK_OK(geo_gaussian_filter(out, dims, sigmas[s], (geo_boundary)m, 0.75, 4.0, out, &err), &err);
#ifdef _OPENMP
            omp_set_num_threads(saved);
#endif
            CHECK(memcmp(out, ref, n * sizeof *out) == 0);
            free(in);
            free(out);
            free(ref);
        }
}

static void filter_should_reject_bad_sigma_mode_and_dims(void) {
    double v[8] = {0}, o[8];
    uf_error err = {0};
    CHECK_INT(geo_gaussian_filter(v, (const size_t[3]){2, 2, 2}, (const double[3]){1, NAN, 1}, GEO_BOUNDARY_REFLECT, 0, 4, o, &err),
              UF_EINVAL);
    CHECK(strstr(err.msg, "sigma[1]") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_gaussian_filter(v, (const size_t[3]){2, 2, 2}, (const double[3]){1, 1, 1}, (geo_boundary)9, 0, 4, o, &err),
              UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_gaussian_filter(v, (const size_t[3]){0, 2, 2}, (const double[3]){1, 1, 1}, GEO_BOUNDARY_REFLECT, 0, 4, o, &err),
              UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_gaussian_filter(v, (const size_t[3]){SIZE_MAX / 4, 4, 4}, (const double[3]){1, 1, 1}, GEO_BOUNDARY_REFLECT, 0,
                                  4, o, &err),
              UF_ENOMEM);
}

static void filter_should_equal_scipy_gaussian_filter_for_every_mode(void) {
    if (!pycheck_available("gaussian")) return;
    static const size_t shapes[][3] = {{30, 27, 33}, {5, 40, 3}};
    static const double sigmas[][3] = {{3.0, 3.0, 3.0}, {1.0, 2.5, 0.6}};
    pyc_rng r = {99};
    uf_error err = {0};
    for (int s = 0; s < 2; s++) {
        const size_t *dims = shapes[s], n = dims[0] * dims[1] * dims[2];
        const double *sg = sigmas[s];
        double *in = random_volume(&r, n), *out = malloc(n * sizeof *out), *ref = malloc(n * sizeof *ref);
        char *dir = pycheck_dir(), script[1024];
        CHECK_INT(pycheck_write(dir, "in.f8", in, n * sizeof *in), 0);
        snprintf(script, sizeof script,
                 "v = np.fromfile('in.f8', '<f8').reshape(%zu, %zu, %zu)\n"
                 "ws = [np.fromfile('w%%d.f8' %% d, '<f8') for d in range(3)]\n"
                 "for m in ['reflect', 'nearest', 'constant', 'mirror', 'wrap']:\n"
                 "    ndi.gaussian_filter(v, (%.17g, %.17g, %.17g), mode=m, cval=-0.25, truncate=4.0).astype('<f8').tofile(m + '.f8')\n"
                 "    o = v\n"
                 "    for d in range(3): o = ndi.correlate1d(o, ws[d], axis=d, mode=m, cval=-0.25)\n"
                 "    o.astype('<f8').tofile(m + '_w.f8')\n",
                 dims[0], dims[1], dims[2], sg[0], sg[1], sg[2]);
        for (int d = 0; d < 3; d++) { /* our kernels, for the bit-for-bit check of the filtering itself */
            int rad = geo_gaussian_radius(sg[d], 4.0);
            double w[64];
            geo_gaussian_kernel(sg[d], rad, w);
            char name[16];
            snprintf(name, sizeof name, "w%d.f8", d);
            CHECK_INT(pycheck_write(dir, name, w, (2 * (size_t)rad + 1) * sizeof *w), 0);
        }
        CHECK_INT(pycheck_run(dir, script), 0);
        for (int m = 0; m < 5; m++) {
            char name[32];
            snprintf(name, sizeof name, "%s.f8", mode_names[m]);
            CHECK_OK(geo_gaussian_filter(in, dims, sg, (geo_boundary)m, -0.25, 4.0, out, &err), &err);
            CHECK_INT(pycheck_read(dir, name, ref, n * sizeof *ref), 0);
            size_t bad = 0, differ = 0;
            double worst = 0;
            for (size_t i = 0; i < n; i++) {
                double e = fabs(out[i] - ref[i]);
                if (!(e <= 1e-12)) bad++;
                if (e > worst) worst = e;
                differ += out[i] != ref[i];
            }
            if (bad) fprintf(stderr, "mode %s: %zu values differ by > 1e-12 (worst %g)\n", mode_names[m], bad, worst);
            CHECK_INT(bad, 0);
            fprintf(stderr, "  scipy %s sigma (%g,%g,%g): %zu of %zu values differ in the last bits, worst %.3g\n",
                    mode_names[m], sg[0], sg[1], sg[2], differ, n, worst);
            /* the differences come from the kernel weights only (numpy's vectorised exp vs the C
             * library's): with our weights, scipy's correlate1d gives the same bits */
            snprintf(name, sizeof name, "%s_w.f8", mode_names[m]);
            CHECK_INT(pycheck_read(dir, name, ref, n * sizeof *ref), 0);
            CHECK(memcmp(out, ref, n * sizeof *out) == 0);
        }
        pycheck_done(dir);
        free(in);
        free(out);
        free(ref);
    }
}

int main(void) {
    UF_RUN(boundary_index_should_extend_lines_as_scipy_documents);
    UF_RUN(kernel_should_have_scipys_radius_and_sum_to_one);
    UF_RUN(filter_should_equal_a_direct_3d_sum_for_every_mode);
    UF_RUN(filter_should_keep_a_constant_volume_constant);
    UF_RUN(filter_should_give_the_same_bits_in_place_and_for_any_thread_count);
    UF_RUN(filter_should_give_the_bits_of_plain_correlate1d_passes_on_every_path);
    UF_RUN(filter_should_reject_bad_sigma_mode_and_dims);
    UF_RUN(filter_should_equal_scipy_gaussian_filter_for_every_mode);
    return uf_test_done();
}
