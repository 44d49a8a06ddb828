/* tests/core/curvature/curvature_measures_test.c: angle defects sum to 2πχ (spheres, tori, the shared
 * meshes), the quadric fit is exact on a quadric graph and ≈ 1/r on a sphere, outward
 * normals, the same bytes for any thread count, and the
 * NaN-aware summaries. */
#include "stages/core/curvature/curvature_measures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

static double total_defect(const fx_mesh *m) {
    double *K = malloc(sizeof(double) * (size_t)m->nv), s = 0;
    char *used = calloc((size_t)m->nv, 1);
    for (int k = 0; k < 3 * m->nf; k++) used[m->F[k]] = 1;
    geo_gaussian_curvature(m->V, m->nv, m->F, m->nf, K);
    for (int i = 0; i < m->nv; i++)
        if (used[i]) s += K[i]; /* an unreferenced vertex has defect 2π and is not in χ */
    free(K), free(used);
    return s;
}

static void total_angle_defect_is_two_pi_times_euler_number(void) {
    double c[3] = {1, 2, 3};
    fx_mesh s = fx_icosphere(3, 5, c), t = fx_torus(20, 11, 3, 1, c);
    CHECK_NEAR(total_defect(&s), 4 * M_PI, 1e-10);
    CHECK_NEAR(total_defect(&t), 0.0, 1e-10);
    fx_free(&s), fx_free(&t);
    /* the closed ones (blobby_3cc has open components, where boundary vertices break it) */
    const char *names[] = {"blobby.off", "knot.off", "handle.off", "sphere966.off"};
    for (int k = 0; k < 4; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/data/meshes/%s", uf_test_shared_dir(), names[k]);
        fx_mesh m;
        if (fx_read_off(path, &m)) {
            uf_test_skip(path);
            continue;
        }
        int chi = fx_euler(&m);
        CHECK_NEAR(total_defect(&m), 2 * M_PI * chi, 1e-9);
        fx_free(&m);
    }
}

static void right_angle_corner_has_defect_pi_over_two(void) {
    fx_mesh m = fx_cube();
    double K[8];
    geo_gaussian_curvature(m.V, m.nv, m.F, m.nf, K);
    for (int i = 0; i < 8; i++) CHECK_NEAR(K[i], M_PI / 2, 1e-14);
    fx_free(&m);
}

/* a (2g+1)² grid on z = a x² + c y², faces counter-clockwise seen from +z */
static fx_mesh quadric_grid(int g, double h, double a, double c) {
    int w = 2 * g + 1;
    fx_mesh m = {malloc(sizeof(double) * 3 * (size_t)(w * w)), malloc(sizeof(int32_t) * 6 * (size_t)(w * w)), w * w, 0};
    for (int i = 0; i < w; i++)
        for (int j = 0; j < w; j++) {
            double x = (i - g) * h, y = (j - g) * h;
            double *p = m.V + 3 * (i * w + j);
            p[0] = x, p[1] = y, p[2] = a * x * x + c * y * y;
        }
    for (int i = 0; i + 1 < w; i++)
        for (int j = 0; j + 1 < w; j++) {
            int v00 = i * w + j, v10 = (i + 1) * w + j, v01 = i * w + j + 1, v11 = (i + 1) * w + j + 1;
            int32_t *f = m.F + 3 * m.nf;
            f[0] = v00, f[1] = v10, f[2] = v11, f[3] = v00, f[4] = v11, f[5] = v01;
            m.nf += 2;
        }
    return m;
}

static void quadric_fit_is_exact_on_a_quadric_graph(void) {
    double a = -0.3, c = -0.7;
    fx_mesh m = quadric_grid(6, 0.1, a, c);
    geo_csc adj = {0};
    geo_krings r = {0};
    double *h = malloc(sizeof(double) * (size_t)m.nv);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_laplacian_pattern(m.nv, m.F, m.nf, &adj, &err), &err);
    CHECK_OK(geo_krings_build(&adj, 5, &r, &err), &err);
    CHECK_INT(r.ptr[1] - r.ptr[0], 36); /* corner: graph distance max(i, j) with the diagonals */
    CHECK_OK(geo_mean_curvature_quadric(m.V, m.nv, m.F, m.nf, &adj, &r, h, &err), &err);
    int centre = 6 * 13 + 6;
    /* at the apex: normal +z, E = G = 1, L = 2a, N = 2c → κ = −2a, −2c, h = −(a + c) */
    CHECK_NEAR(h[centre], -(a + c), 1e-10);
    free(h);
    geo_csc_free(&adj), geo_krings_free(&r), geo_krings_free(NULL);
    fx_free(&m);
}

static void mean_curvature_of_a_sphere_is_the_inverse_radius_with_outward_normals(void) {
    double c[3] = {50, 60, 70};
    fx_mesh m = fx_icosphere(4, 2.0, c);
    geo_csc adj = {0};
    geo_krings r = {0};
    double *h = malloc(sizeof(double) * (size_t)m.nv), *N = malloc(sizeof(double) * 3 * (size_t)m.nv);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_laplacian_pattern(m.nv, m.F, m.nf, &adj, &err), &err);
    CHECK_OK(geo_krings_build(&adj, 5, &r, &err), &err);
    CHECK_OK(geo_mean_curvature_quadric(m.V, m.nv, m.F, m.nf, &adj, &r, h, &err), &err);
    geo_vertex_normals(m.V, m.nv, m.F, m.nf, N);
    for (int i = 0; i < m.nv; i++) {
        CHECK_NEAR(h[i], 0.5, 0.02); /* the 5-ring quadric over-estimates by ~3% here */
        double dot = 0;
        for (int d = 0; d < 3; d++) dot += N[3 * i + d] * (m.V[3 * i + d] - c[d]) / 2.0;
        CHECK(dot > 0.999);
    }
    CHECK_NEAR(geo_nanmean_abs(h, m.nv), 0.5, 0.02);
    free(h), free(N);
    geo_csc_free(&adj), geo_krings_free(&r);
    fx_free(&m);
}

/* h and K of a lumpy sphere with 1 and with 2 threads (parallel over vertices and faces) */
static void one_and_two_threads_give_the_same_bytes(void) {
#ifndef _OPENMP
    uf_test_skip("built without OpenMP");
#else
    double c[3] = {0, 0, 0};
    fx_mesh m = fx_icosphere(4, 10, c); /* 2562 vertices, 5120 faces: both loops run in parallel */
    for (int i = 0; i < m.nv; i++)
        for (int d = 0; d < 3; d++) m.V[3 * i + d] *= 1.0 + 0.2 * sin(1.3 * m.V[3 * i + (d + 2) % 3]);
    geo_csc adj = {0};
    geo_krings r = {0};
    size_t n = (size_t)m.nv;
    double *h1 = malloc(sizeof(double) * n), *h2 = malloc(sizeof(double) * n);
    double *K1 = malloc(sizeof(double) * n), *K2 = malloc(sizeof(double) * n);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_laplacian_pattern(m.nv, m.F, m.nf, &adj, &err), &err);
    CHECK_OK(geo_krings_build(&adj, 5, &r, &err), &err);
    int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    CHECK_OK(geo_mean_curvature_quadric(m.V, m.nv, m.F, m.nf, &adj, &r, h1, &err), &err);
    geo_gaussian_curvature(m.V, m.nv, m.F, m.nf, K1);
    omp_set_num_threads(2);
    CHECK_OK(geo_mean_curvature_quadric(m.V, m.nv, m.F, m.nf, &adj, &r, h2, &err), &err);
    geo_gaussian_curvature(m.V, m.nv, m.F, m.nf, K2);
    omp_set_num_threads(saved);
    CHECK(!memcmp(h1, h2, sizeof(double) * n));
    CHECK(!memcmp(K1, K2, sizeof(double) * n));
    double spread = 0;
    for (size_t i = 0; i < n; i++) spread = fmax(spread, fabs(h1[i] - h1[0]));
    CHECK(spread > 0.01); /* not a constant field */
    free(h1), free(h2), free(K1), free(K2);
    geo_csc_free(&adj), geo_krings_free(&r);
    fx_free(&m);
#endif
}

static void nan_summaries_skip_nans(void) {
    double x[] = {NAN, -3, 1, NAN};
    CHECK_NEAR(geo_nanmean_abs(x, 4), 2.0, 0);
    CHECK_NEAR(geo_nanmax_abs(x, 4), 3.0, 0);
    double y[] = {NAN};
    CHECK(isnan(geo_nanmean_abs(y, 1)) && isnan(geo_nanmax_abs(y, 1)));
}

int main(void) {
    UF_RUN(total_angle_defect_is_two_pi_times_euler_number);
    UF_RUN(right_angle_corner_has_defect_pi_over_two);
    UF_RUN(quadric_fit_is_exact_on_a_quadric_graph);
    UF_RUN(mean_curvature_of_a_sphere_is_the_inverse_radius_with_outward_normals);
    UF_RUN(one_and_two_threads_give_the_same_bytes);
    UF_RUN(nan_summaries_skip_nans);
    return uf_test_done();
}
