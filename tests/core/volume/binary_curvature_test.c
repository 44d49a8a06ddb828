/* tests/core/volume/binary_curvature_test.c: mean curvature from a binary — analytic balls and the
 * spec's reference numbers (§3), sign convention, translation invariance, mask. */
#include "stages/core/volume/binary_curvature.h"

#include <math.h>
#include <stdlib.h>

#include "stages/core/volume/interp3.h"
#include "stages/core/isosurface/voxelize.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

typedef struct hstats { double mean, min, max; size_t n_fg; } hstats;

/* Icosphere (level 4) of radius R at c → voxelize (pad 25, dilate 2, erode 2) → H at its
 * vertices with the seed's settings (smooth_gradient 3, smooth 1, no mask). */
static hstats voxelized_sphere_H(double R, const double c[3]) {
    hstats s = {0, INFINITY, -INFINITY, 0};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(4, R, c, &V, &nv, &F, &nf);
    geo_voxelize_opts o = geo_voxelize_opts_default();
    o.pad = 25; o.dilate_ksize = 2; o.erode_ksize = 2;
    uint8_t *B = NULL;
    size_t dims[3];
    uf_error err = {0};
    geo_voxelize_info info;
    CHECK_OK(geo_voxelize_mesh(V, nv, F, nf, &o, &B, dims, &info, &err), &err);
    if (!B) goto done;
    s.n_fg = info.n_foreground;
    size_t n = dims[0] * dims[1] * dims[2];
    double *H = malloc(n * sizeof *H), *h = malloc((size_t)nv * sizeof *h);
    geo_binary_curvature_opts co = {1.0, 0, 3.0, 1e-12};
    const double fill = 0;
    CHECK_OK(geo_mean_curvature_binary(B, dims, &co, H, NULL, NULL, &err), &err);
    CHECK_OK(geo_interp3_linear(H, dims, V, (size_t)nv, 0, &fill, h, &err), &err);
    for (int i = 0; i < nv; i++) {
        s.mean += h[i] / nv;
        if (h[i] < s.min) s.min = h[i];
        if (h[i] > s.max) s.max = h[i];
    }
    free(H); free(h); free(B);
done:
    free(V); free(F);
    return s;
}

static void voxelized_spheres_should_have_H_one_over_R(void) {
    const double radii[] = {10, 20, 40};
    for (int k = 0; k < 3; k++) {
        double R = radii[k], c[3] = {R + 20, R + 25, R + 30};
        hstats s = voxelized_sphere_H(R, c);
        if (fabs(s.mean * R - 1) > 0.03)
            uf_test_fail_(__FILE__, __LINE__, "R = %g: mean H %.5f, 1/R = %.5f", R, s.mean, 1 / R);
        double vol = 4.0 / 3.0 * M_PI * R * R * R;
        fprintf(stderr, "  R = %g: mean H·R = %.4f, voxels / (4/3 πR³) = %.4f\n", R, s.mean * R, s.n_fg / vol);
        /* the reference's closing (dilate 2, erode 2) overshoots small spheres (R = 30: +2.05%,
         * spec §2); from R = 40 on the solid is within 1% of the ball */
        if (R >= 40) CHECK_NEAR(s.n_fg / vol, 1, 0.01);
    }
}

static void icosphere_r30_should_match_the_spec_numbers(void) {
    /* spec §3: voxelised icosphere R = 30 at (50,60,70): mean 0.03343, min 0.0253, max 0.0419 */
    const double c[3] = {50, 60, 70};
    hstats s = voxelized_sphere_H(30, c);
    CHECK_NEAR(s.mean, 0.03343, 5e-5);
    CHECK_NEAR(s.min, 0.0253, 5e-5);
    CHECK_NEAR(s.max, 0.0419, 5e-5);
}

/* A digital ball |x − c| ≤ R in an n³ grid. */
static uint8_t *ball_binary(double R, size_t n, const double c[3]) {
    uint8_t *B = malloc(n * n * n);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            for (size_t k = 0; k < n; k++) {
                double x = i - c[0], y = j - c[1], z = k - c[2];
                B[(i * n + j) * n + k] = x * x + y * y + z * z <= R * R;
            }
    return B;
}

static void convex_ball_should_be_positive_and_translation_invariant(void) {
    /* far enough from the borders that the reflect mode and the EDT's edge do not reach */
    const size_t n = 80;
    const double c1[3] = {37.3, 37.8, 38.1}, c2[3] = {40.3, 36.8, 40.1};
    size_t dims[3] = {n, n, n};
    uint8_t *A = ball_binary(12, n, c1), *B = ball_binary(12, n, c2);
    double *HA = malloc(n * n * n * sizeof *HA), *HB = malloc(n * n * n * sizeof *HB);
    geo_binary_curvature_opts o = {1.0, 0, 3.0, 1e-12};
    uf_error err = {0};
    CHECK_OK(geo_mean_curvature_binary(A, dims, &o, HA, NULL, NULL, &err), &err);
    CHECK_OK(geo_mean_curvature_binary(B, dims, &o, HB, NULL, NULL, &err), &err);
    /* on the surface (a point at distance R from the centre): H > 0, near 1/R */
    const double p[3] = {c1[0] + 12, c1[1], c1[2]}, q[3] = {c2[0] + 12, c2[1], c2[2]};
    double ha, hb;
    const double fill = 0;
    geo_interp3_linear(HA, dims, p, 1, 0, &fill, &ha, &err);
    geo_interp3_linear(HB, dims, q, 1, 0, &fill, &hb, &err);
    CHECK(ha > 0);
    CHECK_NEAR(ha * 12, 1, 0.1);
    CHECK_NEAR(ha, hb, 1e-12); /* an integer translation (3, −1, 2) away from the borders */
    free(A); free(B); free(HA); free(HB);
}

static void mask_should_leave_only_the_surface_shell(void) {
    const size_t n = 32;
    const double c[3] = {16, 16, 16};
    size_t dims[3] = {n, n, n};
    uint8_t *A = ball_binary(8, n, c);
    double *H = malloc(n * n * n * sizeof *H);
    geo_binary_curvature_opts o = {2.0, 1, 0, 1e-12};
    uf_error err = {0};
    CHECK_OK(geo_mean_curvature_binary(A, dims, &o, H, NULL, NULL, &err), &err);
    CHECK(isnan(H[0]));                               /* far outside */
    CHECK(isnan(H[(16 * n + 16) * n + 16]));          /* deep inside */
    CHECK(!isnan(H[(24 * n + 16) * n + 16]));         /* on the surface */
    o.smooth = 1.5;
    uf_error e2 = {0};
    CHECK(geo_mean_curvature_binary(A, dims, &o, H, NULL, NULL, &e2) == UF_EINVAL);
    free(A); free(H);
}

int main(void) {
    UF_RUN(voxelized_spheres_should_have_H_one_over_R);
    UF_RUN(icosphere_r30_should_match_the_spec_numbers);
    UF_RUN(convex_ball_should_be_positive_and_translation_invariant);
    UF_RUN(mask_should_leave_only_the_surface_shell);
    return uf_test_done();
}
