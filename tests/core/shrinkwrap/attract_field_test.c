/* tests/core/shrinkwrap/attract_field_test.c: the edge-attracting field on a ball, against numpy/scipy, sampling, errors.
 *
 * The scipy cross-check runs the reference's Python semantics as spec step1b §4.4 states them
 * (sdf from two EDTs, numpy.gradient, gaussian_filter, the GVF_diffuse3D rounds with their
 * face/edge/corner mirror written as the spec lists it, ndimage.laplace, flip, renormalise).
 * Set UF_ATTRACT_BENCH=1 to time the seed's settings on the bleb cell's padded grid.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/shrinkwrap/attract_field.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static geo_attract_field_opts seed_opts(void) {
    geo_attract_field_opts o = geo_attract_field_opts_default();
    o.GVF_iterations = 15; /* the seed's shrinkwrap call; μ 0.01, σ 1, renormalise */
    return o;
}

/* An ellipsoid (x−c)ᵀ diag(1/r²) (x−c) ≤ 1 of voxel centres. */
static uint8_t *ellipsoid(const size_t dims[3], const double c[3], const double r[3]) {
    uint8_t *b = malloc(dims[0] * dims[1] * dims[2]);
    for (size_t i = 0; i < dims[0]; i++)
        for (size_t j = 0; j < dims[1]; j++)
            for (size_t k = 0; k < dims[2]; k++) {
                const double x = ((double)i - c[0]) / r[0], y = ((double)j - c[1]) / r[1], z = ((double)k - c[2]) / r[2];
                b[(i * dims[1] + j) * dims[2] + k] = x * x + y * y + z * z <= 1.0;
            }
    return b;
}

static void ball_field_should_point_onto_the_sphere_from_both_sides(void) {
    const size_t dims[3] = {100, 100, 100}, n = 1000000;
    const double c[3] = {50, 50, 50}, r = 20;
    uint8_t *b = ellipsoid(dims, c, (const double[3]){r, r, r});
    double *f = malloc(3 * n * sizeof *f);
    geo_attract_field_opts o = seed_opts();
    o.renormalize = 0; /* |field| before the shrinkwrap's extra normalisation, which keeps signs */
    uf_error err = {0};
    CHECK_OK(geo_attract_field(b, dims, &o, f, NULL, &err), &err);
    size_t wrong_sign = 0, not_unit = 0, checked = 0;
    double worst_cos = 1;
    for (size_t i = 0; i < dims[0]; i++)
        for (size_t j = 0; j < dims[1]; j++)
            for (size_t k = 0; k < dims[2]; k++) {
                const double d[3] = {(double)i - c[0], (double)j - c[1], (double)k - c[2]};
                const double rho = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                if (rho < 3) continue; /* the medial point: the smoothed gradient vanishes there */
                const size_t e = (i * dims[1] + j) * dims[2] + k;
                const double *v = f + 3 * e;
                const double dot = (v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / rho;
                const int inside = b[e] != 0;
                wrong_sign += inside ? !(dot > 0) : !(dot < 0);
                not_unit += !(fabs(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 1) < 1e-6);
                if (fabs(dot) < worst_cos) worst_cos = fabs(dot);
                checked++;
            }
    CHECK_INT(wrong_sign, 0);
    CHECK_INT(not_unit, 0);
    CHECK(checked > 990000);
    /* radial up to discretisation: the field of a sphere's sdf is ±r̂ */
    CHECK(worst_cos > 0.9);
    fprintf(stderr, "  ball: %zu voxels off the centre, worst |cos(field, r)| %.3f\n", checked, worst_cos);
    /* along 26 rays the sign flips exactly between the last inside and the first outside voxel */
    for (int dx = -1; dx <= 1; dx++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dz = -1; dz <= 1; dz++) {
                if (!dx && !dy && !dz) continue;
                int first_out = -1, first_neg = -1;
                for (int t = 3; t < 49; t++) {
                    const size_t e = ((size_t)(50 + t * dx) * 100 + (size_t)(50 + t * dy)) * 100 + (size_t)(50 + t * dz);
                    const double *v = f + 3 * e, dot = v[0] * dx + v[1] * dy + v[2] * dz;
                    if (first_out < 0 && !b[e]) first_out = t;
                    if (first_neg < 0 && dot < 0) first_neg = t;
                }
                CHECK(first_out > 0);
                CHECK_INT(first_neg, first_out);
            }
    free(b);
    free(f);
}

static void field_should_match_the_reference_semantics_in_numpy_and_scipy(void) {
    if (!pycheck_available("attract field")) return;
    const size_t dims[3] = {23, 31, 19}, n = 23 * 31 * 19;
    uint8_t *b = ellipsoid(dims, (const double[3]){10.3, 17.6, 8.2}, (const double[3]){8.1, 12.4, 6.7});
    static const struct { int gvf, iters, renorm; double mu, sigma; } cases[] = {
        {1, 15, 1, 0.01, 1.0}, /* the seed's shrinkwrap */
        {0, 15, 0, 0.01, 1.0}, /* attract_surface_mesh's field without GVF */
        {1, 4, 0, 0.05, 0.7},  /* an even round count starts the ping-pong from the other buffer */
        {1, 1, 1, 0.02, 0.0},  /* one round, no smoothing */
        {1, 0, 1, 0.01, 1.5}}; /* GVF with zero rounds still normalises on entry */
    const int ncase = (int)(sizeof cases / sizeof cases[0]);
    char *dir = pycheck_dir(), script[6000], line[256];
    CHECK_INT(pycheck_write(dir, "b.u1", b, n), 0);
    int len = snprintf(script, sizeof script,
        "B = np.fromfile('b.u1', np.uint8).reshape(%zu, %zu, %zu) != 0\n"
        "def mirror(f):\n"
        "    sh = f.shape\n"
        "    I = [np.arange(1, k - 2) for k in sh]\n"
        "    E = [[0, k - 1] for k in sh]\n"
        "    S = [[2, k - 3] for k in sh]\n"
        "    f[0, 0, 0] = f[2, 2, 2]\n"
        "    f[-1, -1, -1] = f[sh[0] - 3, sh[1] - 3, sh[2] - 3]\n"
        "    for a in range(3):\n"
        "        # edges: the two axes other than a at their extremes, a inner\n"
        "        f[np.ix_(*[I[d] if d == a else E[d] for d in range(3)])] = f[np.ix_(*[I[d] if d == a else S[d] for d in range(3)])]\n"
        "    for a in range(3):\n"
        "        # faces: axis a at an extreme, the other two inner\n"
        "        f[np.ix_(*[E[d] if d == a else I[d] for d in range(3)])] = f[np.ix_(*[S[d] if d == a else I[d] for d in range(3)])]\n"
        "def field(gvf, iters, renorm, mu, sigma):\n"
        "    sdf = np.where(B, ndi.distance_transform_edt(B) - 1.0, -ndi.distance_transform_edt(~B))\n"
        "    G = np.array(np.gradient(sdf))\n"
        "    if sigma > 0:\n"
        "        G = np.array([ndi.gaussian_filter(g, sigma, mode='reflect', truncate=4.0) for g in G])\n"
        "    G = G / (np.linalg.norm(G, axis=0) + 1e-12)\n"
        "    if gvf:\n"
        "        G = G / (np.linalg.norm(G, axis=0) + 1e-20)\n"
        "        F = G.copy()\n"
        "        m2 = F[0] * F[0] + F[1] * F[1] + F[2] * F[2]\n"
        "        C = G.copy()\n"
        "        for it in range(iters):\n"
        "            for c in C: mirror(c)\n"
        "            C = np.array([C[k] + mu * 6 * ndi.laplace(C[k], mode='reflect') - (C[k] - F[k]) * m2 for k in range(3)])\n"
        "            C = C / (np.sqrt(C[0] ** 2 + C[1] ** 2 + C[2] ** 2) + 1e-12)\n"
        "            F = C.copy()\n"
        "            m2 = F[0] * F[0] + F[1] * F[1] + F[2] * F[2]\n"
        "        G = C\n"
        "    out = np.where(B[None], -G, G)\n"
        "    if renorm:\n"
        "        out = out / (np.linalg.norm(out, axis=0) + 1e-20)\n"
        "    return np.moveaxis(out, 0, -1), sdf\n",
        dims[0], dims[1], dims[2]);
    for (int c = 0; c < ncase; c++) {
        snprintf(line, sizeof line,
                 "f, s = field(%d, %d, %d, %.17g, %.17g)\nf.astype('<f8').tofile('f%d.f8')\ns.astype('<f8').tofile('s.f8')\n",
                 cases[c].gvf, cases[c].iters, cases[c].renorm, cases[c].mu, cases[c].sigma, c);
        len += snprintf(script + len, sizeof script - (size_t)len, "%s", line);
    }
    CHECK(len < (int)sizeof script);
    CHECK_INT(pycheck_run(dir, script), 0);
    double *f = malloc(3 * n * sizeof *f), *ref = malloc(3 * n * sizeof *ref), *sdf = malloc(n * sizeof *sdf),
           *sref = malloc(n * sizeof *sref);
    CHECK_INT(pycheck_read(dir, "s.f8", sref, n * sizeof *sref), 0);
    uf_error err = {0};
    for (int c = 0; c < ncase; c++) {
        geo_attract_field_opts o = geo_attract_field_opts_default();
        o.use_GVF = cases[c].gvf, o.GVF_iterations = cases[c].iters, o.renormalize = cases[c].renorm;
        o.GVF_mu = cases[c].mu, o.smooth_sigma = cases[c].sigma;
        double *want_sdf = c % 2 ? NULL : sdf; /* without an sdf buffer the field keeps it in its scratch */
        CHECK_OK(geo_attract_field(b, dims, &o, f, want_sdf, &err), &err);
        char name[16];
        snprintf(name, sizeof name, "f%d.f8", c);
        CHECK_INT(pycheck_read(dir, name, ref, 3 * n * sizeof *ref), 0);
        double worst = 0;
        size_t differ = 0;
        for (size_t i = 0; i < 3 * n; i++) {
            const double e = fabs(f[i] - ref[i]);
            if (!(e <= worst)) worst = e; /* NaN sticks */
            differ += f[i] != ref[i];
        }
        CHECK(worst <= 1e-10);
        if (cases[c].sigma == 0) CHECK_INT(differ, 0); /* without the Gaussian's weights: the same bits */
        fprintf(stderr, "  case %d (gvf %d, %d rounds, renorm %d): %zu of %zu values differ in the last bits, worst %.3g\n",
                c, cases[c].gvf, cases[c].iters, cases[c].renorm, differ, 3 * n, worst);
        size_t sdf_bad = 0;
        for (size_t i = 0; want_sdf && i < n; i++) sdf_bad += sdf[i] != sref[i];
        CHECK_INT(sdf_bad, 0);
    }
    pycheck_done(dir);
    free(b);
    free(f);
    free(ref);
    free(sdf);
    free(sref);
}

static void field_should_give_the_same_bits_for_any_thread_count(void) {
    const size_t dims[3] = {17, 22, 13}, n = 17 * 22 * 13;
    uint8_t *b = ellipsoid(dims, (const double[3]){8, 10, 6}, (const double[3]){6, 9, 4});
    double *f1 = malloc(3 * n * sizeof *f1), *f2 = malloc(3 * n * sizeof *f2);
    geo_attract_field_opts o = seed_opts();
    uf_error err = {0};
    CHECK_OK(geo_attract_field(b, dims, &o, f1, NULL, &err), &err);
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    omp_set_num_threads(saved == 1 ? 3 : 1);
#endif
    CHECK_OK(geo_attract_field(b, dims, &o, f2, NULL, &err), &err);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    CHECK(memcmp(f1, f2, 3 * n * sizeof *f1) == 0);
    free(b);
    free(f1);
    free(f2);
}

static void sample_should_be_exact_on_a_linear_field_and_zero_outside(void) {
    const size_t dims[3] = {5, 6, 7}, n = 5 * 6 * 7;
    static const double A[3][4] = {{0.5, -1.25, 2.0, 3.0}, {-2.0, 0.75, 0.125, -1.0}, {1.0, 1.0, -0.5, 0.25}};
    double *f = malloc(3 * n * sizeof *f);
    for (size_t i = 0; i < dims[0]; i++)
        for (size_t j = 0; j < dims[1]; j++)
            for (size_t k = 0; k < dims[2]; k++)
                for (int c = 0; c < 3; c++)
                    f[((i * dims[1] + j) * dims[2] + k) * 3 + c] = A[c][0] * i + A[c][1] * j + A[c][2] * k + A[c][3];
    enum { NP = 400 };
    double P[NP * 3], out[NP * 3];
    pyc_rng r = {7};
    for (int p = 0; p < NP; p++)
        for (int d = 0; d < 3; d++) {
            const double hi = (double)(dims[d] - 1);
            const int kind = (int)(pyc_next(&r) % 8); /* mostly interior, some on the faces */
            P[3 * p + d] = kind == 0 ? 0.0 : kind == 1 ? hi : kind == 2 ? floor(pyc_uniform(&r) * hi) : pyc_uniform(&r) * hi;
        }
    geo_field_sample(f, dims, P, NP, out);
    for (int p = 0; p < NP; p++)
        for (int c = 0; c < 3; c++) {
            const double *x = P + 3 * p;
            CHECK_NEAR(out[3 * p + c], A[c][0] * x[0] + A[c][1] * x[1] + A[c][2] * x[2] + A[c][3], 1e-12);
        }
    /* the far corner is inside (inclusive) and returns the corner's value exactly */
    const double corner[3] = {4, 5, 6};
    geo_field_sample(f, dims, corner, 1, out);
    for (int c = 0; c < 3; c++) CHECK(out[c] == f[3 * (n - 1) + c]);
    /* just outside any face, or NaN: zero */
    const double outside[][3] = {{-1e-9, 2, 3}, {4 + 1e-9, 2, 3}, {2, -0.5, 3}, {2, 5.0000001, 3},
                                 {2, 3, -1e-300}, {2, 3, 6.5}, {NAN, 1, 1}, {1, 1, NAN}, {INFINITY, 1, 1}};
    const int no = (int)(sizeof outside / sizeof outside[0]);
    geo_field_sample(f, dims, &outside[0][0], (size_t)no, out);
    for (int p = 0; p < no; p++)
        for (int c = 0; c < 3; c++) CHECK(out[3 * p + c] == 0.0);
    free(f);
}

static void sample_should_equal_scipy_regular_grid_interpolator(void) {
    if (!pycheck_available("field sampling")) return;
    const size_t dims[3] = {9, 11, 7}, n = 9 * 11 * 7;
    enum { NP = 3000 };
    pyc_rng r = {31};
    double *f = malloc(3 * n * sizeof *f), *P = malloc(3 * NP * sizeof *P), *out = malloc(3 * NP * sizeof *out),
           *ref = malloc(3 * NP * sizeof *ref);
    for (size_t i = 0; i < 3 * n; i++) f[i] = pyc_uniform(&r) * 2 - 1;
    for (int p = 0; p < NP; p++)
        for (int d = 0; d < 3; d++) { /* [−0.5, d − 0.5]: about 1 in 9 per axis outside, some on the grid */
            const double x = pyc_uniform(&r) * (double)dims[d] - 0.5;
            P[3 * p + d] = pyc_next(&r) % 6 == 0 ? floor(x + 0.5) : x;
        }
    char *dir = pycheck_dir(), script[1024];
    CHECK_INT(pycheck_write(dir, "f.f8", f, 3 * n * sizeof *f), 0);
    CHECK_INT(pycheck_write(dir, "p.f8", P, 3 * NP * sizeof *P), 0);
    snprintf(script, sizeof script,
             "f = np.fromfile('f.f8', '<f8').reshape(%zu, %zu, %zu, 3)\n"
             "p = np.fromfile('p.f8', '<f8').reshape(-1, 3)\n"
             "g = tuple(np.arange(k) for k in f.shape[:3])\n"
             "o = np.stack([interp.RegularGridInterpolator(g, f[..., c], method='linear', bounds_error=False,\n"
             "              fill_value=0)(p) for c in range(3)], axis=1)\n"
             "o.astype('<f8').tofile('o.f8')\n",
             dims[0], dims[1], dims[2]);
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "o.f8", ref, 3 * NP * sizeof *ref), 0);
    geo_field_sample(f, dims, P, NP, out);
    size_t differ = 0, zero = 0;
    for (int i = 0; i < 3 * NP; i++) differ += out[i] != ref[i], zero += ref[i] == 0.0;
    CHECK_INT(differ, 0);
    CHECK(zero > 600 && zero < 6000); /* both in- and out-of-bounds points were exercised */
    pycheck_done(dir);
    free(f);
    free(P);
    free(out);
    free(ref);
}

static int cancel_now(void *user) { return ++*(int *)user > 2; }
static void record_progress(void *user, double fraction) { *(double *)user = fraction; }

static void field_should_reject_bad_volumes_and_options(void) {
    const size_t dims[3] = {8, 9, 10}, n = 720;
    uint8_t *b = calloc(n, 1);
    double *f = malloc(3 * n * sizeof *f);
    geo_attract_field_opts o = seed_opts();
    uf_error err = {0};
    CHECK_INT(geo_attract_field(b, (const size_t[3]){8, 0, 10}, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "dimension 1 is zero") != NULL);
    uf_error_clear(&err);
    CHECK_INT(geo_attract_field(b, dims, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "no foreground voxel") != NULL);
    uf_error_clear(&err);
    memset(b, 1, n);
    CHECK_INT(geo_attract_field(b, dims, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "no background voxel") != NULL);
    uf_error_clear(&err);
    b[0] = 0;
    o.smooth_sigma = -1;
    CHECK_INT(geo_attract_field(b, dims, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "smooth_sigma '-1'") != NULL);
    uf_error_clear(&err);
    o = seed_opts();
    o.GVF_iterations = -2;
    CHECK_INT(geo_attract_field(b, dims, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "GVF_iterations '-2'") != NULL);
    uf_error_clear(&err);
    o = seed_opts();
    CHECK_INT(geo_attract_field(b, (const size_t[3]){8, 3, 30}, &o, f, NULL, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "axis 1 has '3' voxels") != NULL);
    uf_error_clear(&err);
    o.use_GVF = 0; /* without the mirror, 3 voxels are enough */
    CHECK_OK(geo_attract_field(b, (const size_t[3]){8, 3, 30}, &o, f, NULL, &err), &err);
    /* the hooks: progress ends at 1; a cancel stops with UF_ECANCEL */
    o = seed_opts();
    double last = -1;
    int calls = 0;
    o.progress = record_progress, o.user = &last;
    CHECK_OK(geo_attract_field(b, dims, &o, f, NULL, &err), &err);
    CHECK(last == 1.0);
    o.progress = NULL, o.cancelled = cancel_now, o.user = &calls;
    CHECK_INT(geo_attract_field(b, dims, &o, f, NULL, &err), UF_ECANCEL);
    free(b);
    free(f);
}

/* UF_ATTRACT_BENCH=1: the seed's settings on the bleb cell's padded grid (205×440×255). */
static void field_timing_on_the_bleb_grid_when_asked(void) {
    if (!getenv("UF_ATTRACT_BENCH")) {
        uf_test_skip("timing: set UF_ATTRACT_BENCH=1 to time the 205x440x255 grid");
        return;
    }
    const size_t dims[3] = {205, 440, 255}, n = dims[0] * dims[1] * dims[2];
    uint8_t *b = ellipsoid(dims, (const double[3]){102, 220, 127}, (const double[3]){55, 170, 80});
    double *f = malloc(3 * n * sizeof *f);
    geo_attract_field_opts o = seed_opts();
    uf_error err = {0};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    CHECK_OK(geo_attract_field(b, dims, &o, f, NULL, &err), &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const double s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    fprintf(stderr, "  %zux%zux%zu, GVF 15 rounds, %d threads: %.2f s, %.1f M voxels/s\n", dims[0], dims[1], dims[2],
            threads, s, (double)n / s / 1e6);
    free(b);
    free(f);
}

int main(void) {
    UF_RUN(ball_field_should_point_onto_the_sphere_from_both_sides);
    UF_RUN(field_should_match_the_reference_semantics_in_numpy_and_scipy);
    UF_RUN(field_should_give_the_same_bits_for_any_thread_count);
    UF_RUN(sample_should_be_exact_on_a_linear_field_and_zero_outside);
    UF_RUN(sample_should_equal_scipy_regular_grid_interpolator);
    UF_RUN(field_should_reject_bad_volumes_and_options);
    UF_RUN(field_timing_on_the_bleb_grid_when_asked);
    return uf_test_done();
}
