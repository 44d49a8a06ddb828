/* tests/core/topography/topography_space_test.c: build_topography_space_from_Suv on an analytic
 * sphere — the automatic α, the slice layout (slice N_in = S_uv, the seam, the reference's
 * pole rows or the poles), outward slices at R + kα, inward at R − kα, radius monotone in d,
 * the branches and their bug switches. */
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/topography/topography_space.h"
#include "tests/test.h"

enum { M = 33, N = 41, S = 30 };
static const double R = 10.0, C = 14.5;

static void sphere_grid(double *X, double radius) {
    for (int r = 0; r < M; r++)
        for (int k = 0; k < N; k++) {
            const double th = -M_PI + M_PI * r / (M - 1), ph = -M_PI + 2 * M_PI * k / (N - 1);
            double *p = X + 3 * (r * N + k);
            p[0] = C + radius * sin(th) * cos(ph), p[1] = C + radius * sin(th) * sin(ph), p[2] = C + radius * cos(th);
        }
}

typedef struct fixture {
    double X[M * N * 3], pts[600 * 3];
    uint8_t B[S * S * S];
    geo_topo_space_inputs in;
    geo_topo_space_opts o;
} fixture;

static void setup(fixture *f) {
    sphere_grid(f->X, R);
    for (int i = 0; i < S; i++)
        for (int j = 0; j < S; j++)
            for (int k = 0; k < S; k++)
                f->B[(i * S + j) * S + k] = (i - C) * (i - C) + (j - C) * (j - C) + (k - C) * (k - C) <= R * R;
    for (int i = 0; i < 600; i++) { /* the "cell": a sphere 2 voxels out */
        const double z = 1 - (2.0 * i + 1) / 600, rho = sqrt(1 - z * z), ph = i * 2.399963229728653;
        f->pts[3 * i] = C + (R + 2) * rho * cos(ph), f->pts[3 * i + 1] = C + (R + 2) * rho * sin(ph), f->pts[3 * i + 2] = C + (R + 2) * z;
    }
    f->in = (geo_topo_space_inputs){f->X, M, N, f->B, {S, S, S}, NULL, f->pts, 600, NULL, NULL};
    f->o = geo_topo_space_opts_default();
    f->o.pad_size = 8, f->o.outer_pad_dist = 1, f->o.inner_n_dists = 6, f->o.inner_harmonic_ds = 2;
}

static double radius(const double *p) {
    return sqrt((p[0] - C) * (p[0] - C) + (p[1] - C) * (p[1] - C) + (p[2] - C) * (p[2] - C));
}

/* Mean and spread of the radius over rows 1..M−2 of slice k. */
static void slice_radius(const geo_topo_space_result *r, int k, double *mean, double *spread) {
    double s = 0, lo = INFINITY, hi = -INFINITY;
    int n = 0;
    for (int row = 1; row < M - 1; row++)
        for (int c = 0; c < N; c++) {
            const double q = radius(r->T + 3 * (((size_t)k * M + row) * N + c));
            s += q, n++, lo = fmin(lo, q), hi = fmax(hi, q);
        }
    *mean = s / n, *spread = hi - lo;
}

static void alpha_should_follow_the_analytic_formula(void) {
    double *X = malloc(sizeof *X * 3 * 256 * 460);
    for (int r = 0; r < 256; r++)
        for (int k = 0; k < 460; k++) {
            const double th = -M_PI + M_PI * r / 255, ph = -M_PI + 2 * M_PI * k / 459;
            X[3 * (r * 460 + k)] = 30 * sin(th) * cos(ph), X[3 * (r * 460 + k) + 1] = 30 * sin(th) * sin(ph);
            X[3 * (r * 460 + k) + 2] = 30 * cos(th);
        }
    const double want = 30 * (sin(M_PI / 510) + sin(M_PI / 459) / tan(M_PI / 510) / 256);
    CHECK_NEAR(geo_topo_auto_alpha(X, 256, 460), want, 1e-12);
    CHECK_NEAR(want, 0.31500, 5e-6);
    free(X);
}

static void a_sphere_should_give_concentric_slices(void) {
    fixture *f = malloc(sizeof *f);
    setup(f);
    geo_topo_space_result r = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    const double a = r.alpha_step;
    CHECK_NEAR(a, R * (sin(M_PI / (2 * (M - 1))) + sin(M_PI / (N - 1)) / tan(M_PI / (2 * (M - 1))) / M), 1e-12);
    CHECK_INT(r.N_in, 6);
    CHECK_INT(r.N_out, (int)ceil(r.hausdorff / a) + (int)floor(1 / a));
    CHECK(r.D == r.N_in + r.N_out + 1 && r.M == M && r.N == N && r.harmonic_used);
    /* slice N_in is S_uv (rows 1..M−2, the ±pad round trip), its seam column is column 0 */
    double worst = 0;
    for (int row = 1; row < M - 1; row++)
        for (int c = 0; c < N - 1; c++)
            for (int k = 0; k < 3; k++)
                worst = fmax(worst, fabs(r.T[3 * (((size_t)r.N_in * M + row) * N + c) + k] - f->X[3 * (row * N + c) + k]));
    CHECK(worst < 1e-12);
    int bad = 0;
    const size_t rowlen = 3 * (size_t)N;
    for (int k = 0; k <= r.N_in; k++) {
        const double *s = r.T + (size_t)k * M * rowlen;
        for (int row = 0; row < M; row++) bad += memcmp(s + row * rowlen + 3 * (N - 1), s + row * rowlen, 3 * sizeof(double)) != 0;
        bad += memcmp(s, s + (M - 3) * rowlen, rowlen * sizeof(double)) != 0; /* the reference's row 0 */
    }
    CHECK_INT(bad, 0);
    /* outward slice k at R + kα, inward slice at R − kα (rows 1..M−2) */
    double mean, spread, prev = 0;
    for (int k = 1; k <= r.N_out; k++) {
        slice_radius(&r, r.N_in + k, &mean, &spread);
        CHECK_NEAR(mean, R + k * a, 0.01 * k * a + 0.02);
        CHECK(spread < 0.1);
    }
    for (int k = 1; k <= r.N_in; k++) {
        slice_radius(&r, r.N_in - k, &mean, &spread);
        CHECK_NEAR(mean, R - k * a, 0.03 * k * a + 0.05);
        CHECK(spread < 0.2);
    }
    /* the radius grows strictly with d along every (u, v) column */
    int folds = 0;
    for (int row = 1; row < M - 1; row++)
        for (int c = 0; c < N; c++)
            for (int k = 0; k < r.D; k++) {
                const double q = radius(r.T + 3 * (((size_t)k * M + row) * N + c));
                folds += k > 0 && !(q > prev);
                prev = q;
            }
    CHECK_INT(folds, 0);
    geo_topo_space_result_free(&r);
    /* fix_pole_rows: the poles' own trajectories */
    f->o.fix_pole_rows = 1;
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    const double *pole = r.T + 3 * (size_t)r.N_in * M * N;
    CHECK_NEAR(radius(pole), R, 1e-9);
    CHECK_NEAR(pole[2], C - R, 1e-9);
    slice_radius(&r, 0, &mean, &spread);
    CHECK_NEAR(radius(r.T), mean, 0.1); /* the deepest pole is as deep as its slice */
    geo_topo_space_result_free(&r);
    free(f);
}

static void the_branches_should_follow_the_reference_and_its_switches(void) {
    fixture *f = malloc(sizeof *f);
    setup(f);
    geo_topo_space_result r = {0};
    uf_error err = {0};
    double mean, spread;
    /* outer active contours: the reference then skips the harmonic field */
    f->o.outer_method = GEO_TOPO_ACTIVE_CONTOURS, f->o.outer_n_auto = 0, f->o.outer_n_dists = 3;
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    CHECK(!r.harmonic_used && r.N_out == 3);
    slice_radius(&r, r.N_in + 3, &mean, &spread);
    CHECK_NEAR(mean, R + 3 * r.alpha_step, 0.15);
    geo_topo_space_result_free(&r);
    f->o.fix_outer_active_contours = 1;
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    CHECK(r.harmonic_used);
    geo_topo_space_result_free(&r);
    /* inner forward Euler along the EDT field: the reference's −α moves outward */
    setup(f);
    f->o.inner_harmonic = 0, f->o.inner_method = GEO_TOPO_FORWARD_EULER;
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    slice_radius(&r, 0, &mean, &spread);
    CHECK(mean > R + 1);
    geo_topo_space_result_free(&r);
    f->o.fix_inner_forward_euler_sign = 1;
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &r, &err), &err);
    slice_radius(&r, 0, &mean, &spread);
    CHECK_NEAR(mean, R - 6 * r.alpha_step, 0.3);
    geo_topo_space_result_free(&r);
    /* no outer_surf_pts and no outer_n_dists */
    setup(f);
    f->in.outer_pts = NULL;
    CHECK(geo_topo_build_space(&f->in, &f->o, &r, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "outer_surf_pts") != NULL);
    free(f);
}

/* The same bytes whatever the number of threads (and with the factor on its own thread). */
static void the_space_should_not_depend_on_the_thread_count(void) {
#ifdef _OPENMP
    fixture *f = malloc(sizeof *f);
    setup(f);
    geo_topo_space_result a = {0}, b = {0};
    uf_error err = {0};
    const int before = omp_get_max_threads();
    omp_set_num_threads(1);
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &a, &err), &err);
    omp_set_num_threads(3);
    CHECK_OK(geo_topo_build_space(&f->in, &f->o, &b, &err), &err);
    omp_set_num_threads(before);
    CHECK(a.D == b.D && a.T && b.T && !memcmp(a.T, b.T, sizeof *a.T * 3 * (size_t)a.D * M * N));
    for (int k = 0; a.D == b.D && k < a.D; k++) {
        double w = 0;
        for (size_t e = 0; e < 3 * (size_t)M * N; e++) w = fmax(w, fabs(a.T[k * 3 * M * N + e] - b.T[k * 3 * M * N + e]));
        if (w > 0) fprintf(stderr, "slice %d differs by %g\n", k, w);
    }
    geo_topo_space_result_free(&a), geo_topo_space_result_free(&b);
    free(f);
#else
    uf_test_skip("built without OpenMP");
#endif
}

int main(void) {
    UF_RUN(alpha_should_follow_the_analytic_formula);
    UF_RUN(a_sphere_should_give_concentric_slices);
    UF_RUN(the_branches_should_follow_the_reference_and_its_switches);
    UF_RUN(the_space_should_not_depend_on_the_thread_count);
    return uf_test_done();
}
