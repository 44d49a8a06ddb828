/* tests/core/shrinkwrap/active_contour_test.c: the active-contour flow — S = γI − αL + βL² is exactly
 * symmetric, equals the dense product, is SPD with eigenvalues ≥ γ and maps 1 to γ·1; a
 * constant field translates exactly; a zero field only smooths a sphere (centroid fixed, the
 * radius shrinks by the predicted l = 1 factor); the spec's shrinkwrap replica (§10.3) on a
 * voxelised R = 40 sphere with the real attraction field; degenerate triangles give
 * UF_ENUMERIC; the conformalize branch keeps a sphere a sphere; bad options are refused; the
 * shifted complex 1-ring solve (the default) agrees with the direct 2-ring one. */
#include "stages/core/shrinkwrap/active_contour.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/base/clock.h"
#include "stages/core/shrinkwrap/attract_field.h"
#include "stages/core/spatial/kdtree.h"
#include "stages/core/sparse/sparse.h"
#include "stages/core/isosurface/voxelize.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

static const double kC[3] = {30, 30, 30};

typedef struct sphere {
    double *V;
    int32_t *F;
    int nv, nf;
} sphere;

static sphere make_sphere(int levels, double R, const double c[3]) {
    sphere s;
    make_icosphere(levels, R, c, &s.V, &s.nv, &s.F, &s.nf);
    return s;
}

static void free_sphere(sphere *s) { free(s->V), free(s->F); }

/* a constant field v on a dims³ grid (v = 0: the zero field) */
static double *constant_field(size_t dims, const double v[3]) {
    size_t n = dims * dims * dims;
    double *f = malloc(sizeof *f * 3 * n);
    for (size_t k = 0; k < n; k++)
        for (int d = 0; d < 3; d++) f[3 * k + d] = v[d];
    return f;
}

static void centroid_and_radius(const double *U, int n, const double c[3], double cen[3], double *mean_r) {
    double r = 0;
    cen[0] = cen[1] = cen[2] = 0;
    for (int i = 0; i < n; i++) {
        double d2 = 0;
        for (int d = 0; d < 3; d++) cen[d] += U[3 * i + d], d2 += (U[3 * i + d] - c[d]) * (U[3 * i + d] - c[d]);
        r += sqrt(d2);
    }
    for (int d = 0; d < 3; d++) cen[d] /= n;
    *mean_r = r / n;
}

static void system_is_symmetric_spd_and_maps_ones_to_gamma(void) {
    sphere s = make_sphere(2, 10, kC);
    int n = s.nv;
    CHECK_INT(n, 162);
    if (n != 162) return;
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    o.gamma = 2.0;
    geo_csc S = {0}, L = {0};
    CHECK_OK(geo_active_contour_system(s.V, n, s.F, s.nf, &o, &S, &err), &err);
    CHECK_OK(geo_cotmatrix(s.V, n, s.F, s.nf, &L, &err), &err);
    /* dense γI − αL + βL·L from L */
    double *Ld = calloc((size_t)n * n, sizeof *Ld), *Sd = calloc((size_t)n * n, sizeof *Sd);
    for (int j = 0; j < n; j++)
        for (int k = L.p[j]; k < L.p[j + 1]; k++) Ld[(size_t)L.i[k] * n + j] = L.x[k];
    double worst = 0;
    int asym = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double ll = 0;
            for (int k = 0; k < n; k++) ll += Ld[(size_t)i * n + k] * Ld[(size_t)k * n + j];
            Sd[(size_t)i * n + j] = (i == j ? o.gamma : 0) - o.alpha * Ld[(size_t)i * n + j] + o.beta * ll;
        }
    int stored = 0;
    for (int j = 0; j < n; j++)
        for (int k = S.p[j]; k < S.p[j + 1]; k++) {
            int i = S.i[k];
            CHECK(k == S.p[j] || S.i[k - 1] < i);
            worst = fmax(worst, fabs(S.x[k] - Sd[(size_t)i * n + j]));
            Sd[(size_t)i * n + j] = 0, stored++;
            /* exact symmetry: (j, i) is stored with the same bits */
            int twin = 0;
            for (int q = S.p[i]; q < S.p[i + 1]; q++) twin += S.i[q] == j && S.x[q] == S.x[k];
            asym += twin != 1;
        }
    double rest = 0; /* entries outside the stored pattern must be zero */
    for (size_t k = 0; k < (size_t)n * n; k++) rest = fmax(rest, fabs(Sd[k]));
    CHECK(worst < 1e-13);
    CHECK(rest < 1e-13);
    CHECK_INT(asym, 0);
    CHECK(stored > 7 * n); /* the 2-ring, not just the 1-ring */
    /* S·1 = γ·1 */
    double *one = malloc(sizeof *one * (size_t)n), *y = malloc(sizeof *y * (size_t)n);
    for (int i = 0; i < n; i++) one[i] = 1;
    geo_csc_mul(&S, one, y);
    double dev = 0;
    for (int i = 0; i < n; i++) dev = fmax(dev, fabs(y[i] - o.gamma));
    CHECK(dev < 1e-12);
    /* SPD: CHOLMOD factorises it, and xᵀSx ≥ γ|x|² for random x */
    geo_spd_opts so = {GEO_ORDER_AMD, 1};
    geo_spd *sp = geo_spd_new(&S, &so, &err);
    CHECK(sp);
    double *zero = calloc((size_t)n, sizeof *zero);
    geo_spd_set(sp, zero, 1.0, &S);
    CHECK_OK(geo_spd_factor(sp, &err), &err);
    uint64_t st = 5;
    for (int t = 0; t < 20; t++) {
        double xx = 0, xsx = 0;
        for (int i = 0; i < n; i++) {
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            one[i] = (double)(st >> 11) * 0x1p-53 - 0.5;
            xx += one[i] * one[i];
        }
        geo_csc_mul(&S, one, y);
        for (int i = 0; i < n; i++) xsx += one[i] * y[i];
        CHECK(xsx >= o.gamma * xx * (1 - 1e-12));
    }
    geo_spd_free(sp);
    free(Ld), free(Sd), free(one), free(y), free(zero);
    geo_csc_free(&S), geo_csc_free(&L);
    free_sphere(&s);
}

static void constant_field_translates_and_zero_field_only_smooths(void) {
    sphere s = make_sphere(4, 10, kC);
    int n = s.nv;
    double z[3] = {0, 0, 0}, v[3] = {0.3, 0, 0.4}; /* unit direction (0.6, 0, 0.8) */
    size_t dims[3] = {64, 64, 64};
    double *f0 = constant_field(64, z), *f1 = constant_field(64, v);
    double *U0 = malloc(sizeof *U0 * 3 * (size_t)n), *U1 = malloc(sizeof *U1 * 3 * (size_t)n);
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    o.step_size = 0.7;
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f0, dims, &o, U0, &err), &err);
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f1, dims, &o, U1, &err), &err);
    double dev = 0, u[3] = {0.6, 0, 0.8};
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++)
            dev = fmax(dev, fabs(U1[3 * i + d] - U0[3 * i + d] - o.niters * o.step_size * u[d]));
    CHECK(dev < 1e-9);
    /* zero field: centroid fixed; every vertex stays on a sphere (symmetry), which shrinks
     * by the l = 1 eigenvalue of S: L·x ≈ −λx with λ ≈ 2·(area per vertex)/R² = 8π/n */
    double cen[3], r;
    centroid_and_radius(U0, n, kC, cen, &r);
    for (int d = 0; d < 3; d++) CHECK_NEAR(cen[d], kC[d], 1e-10);
    double r0;
    centroid_and_radius(s.V, n, kC, cen, &r0);
    double lam = 8 * M_PI / n, pred = r0 * pow(1 + o.alpha * lam + o.beta * lam * lam, -o.niters);
    CHECK(r < r0);
    CHECK_NEAR((r0 - r) / (r0 - pred), 1.0, 0.05);
    free(f0), free(f1), free(U0), free(U1);
    free_sphere(&s);
}

static double mean_radius(const double *U, int n, const double c[3]) {
    double cen[3], r;
    centroid_and_radius(U, n, c, cen, &r);
    return r;
}

/* spec §10.3: R = 40 reference (10 242 vertices) voxelised with the seed's dilate 3 / erode 2,
 * the seed's attraction field (GVF 15 × 0.01, σ 1, renormalised), wrap = 2 562-vertex sphere
 * at R + 0.1, lr = 1, 10 steps: mean radius ≈ 41.9, chamfer ≈ 4.2 (1.26 at the start) */
static void replica_wraps_a_voxelised_sphere_as_the_spec_reports(void) {
    const double c[3] = {64, 64, 64};
    sphere ref = make_sphere(5, 40, c), wrap = make_sphere(4, 40.1, c);
    CHECK_INT(ref.nv, 10242);
    CHECK_INT(wrap.nv, 2562);
    uf_error err;
    uf_error_clear(&err);
    size_t shape[3] = {128, 128, 128}, dims[3];
    geo_voxelize_opts vo = geo_voxelize_opts_default();
    vo.erode_ksize = 2;
    vo.vol_shape = shape;
    uint8_t *bin = NULL;
    CHECK_OK(geo_voxelize_mesh(ref.V, ref.nv, ref.F, ref.nf, &vo, &bin, dims, NULL, &err), &err);
    size_t N = dims[0] * dims[1] * dims[2], fg = 0;
    for (size_t k = 0; k < N; k++) fg += bin[k];
    double req = cbrt(3.0 * (double)fg / (4 * M_PI));
    /* spec §4.1: the binary's boundary lies ≈ 1.5–1.7 voxels outside the input (41.75 for a
     * finer, 0.76-voxel-edge input; this one has ≈ 1.3-voxel edges) */
    CHECK(req - 40 > 1.45 && req - 40 < 1.8);
    geo_attract_field_opts ao = geo_attract_field_opts_default();
    ao.GVF_iterations = 15;
    double *field = malloc(sizeof *field * 3 * N);
    CHECK_OK(geo_attract_field(bin, dims, &ao, field, NULL, &err), &err);
    free(bin);
    double c0 = 0, c1 = 0;
    CHECK_OK(geo_chamfer_distance(wrap.V, (size_t)wrap.nv, NULL, ref.V, (size_t)ref.nv, NULL, &c0, &err), &err);
    CHECK_NEAR(c0, 1.26, 0.02);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    double *U = malloc(sizeof *U * 3 * (size_t)wrap.nv);
    CHECK_OK(geo_active_contour(wrap.V, wrap.nv, wrap.F, wrap.nf, field, dims, &o, U, &err), &err);
    CHECK_OK(geo_chamfer_distance(U, (size_t)wrap.nv, NULL, ref.V, (size_t)ref.nv, NULL, &c1, &err), &err);
    double r = mean_radius(U, wrap.nv, c);
    printf("  replica: binary radius %.3f, chamfer %.3f → %.3f, mean radius %.3f\n", req, c0, c1, r);
    CHECK_NEAR(r, 41.9, 0.15);
    CHECK_NEAR(c1, 4.2, 0.3);
    /* one step fewer: the odd step of the oscillation, inside the attractor (41.06 / 2.7) */
    o.niters = 9;
    CHECK_OK(geo_active_contour(wrap.V, wrap.nv, wrap.F, wrap.nf, field, dims, &o, U, &err), &err);
    CHECK_OK(geo_chamfer_distance(U, (size_t)wrap.nv, NULL, ref.V, (size_t)ref.nv, NULL, &c1, &err), &err);
    r = mean_radius(U, wrap.nv, c);
    printf("  replica after 9 steps: chamfer %.3f, mean radius %.3f\n", c1, r);
    CHECK_NEAR(r, 41.06, 0.15);
    CHECK_NEAR(c1, 2.7, 0.3);
    free(field), free(U);
    free_sphere(&ref), free_sphere(&wrap);
}

static void degenerate_triangle_is_a_numeric_error_not_nan(void) {
    sphere s = make_sphere(2, 10, kC);
    /* move vertex a of face 0 to the midpoint of its other two corners: zero area */
    int a = s.F[0], b = s.F[1], cc = s.F[2];
    for (int d = 0; d < 3; d++) s.V[3 * a + d] = (s.V[3 * b + d] + s.V[3 * cc + d]) / 2;
    double z[3] = {0, 0, 0};
    size_t dims[3] = {4, 4, 4};
    double *f = constant_field(4, z), *U = malloc(sizeof *U * 3 * (size_t)s.nv);
    for (int k = 0; k < 3 * s.nv; k++) U[k] = -7;
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, dims, &o, U, &err), UF_ENUMERIC);
    CHECK(strstr(err.msg, "degenerate") != NULL);
    int untouched = 1;
    for (int k = 0; k < 3 * s.nv; k++) untouched &= U[k] == -7;
    CHECK(untouched);
    uf_error_clear(&err);
    o.conformalize = 1;
    CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, dims, &o, U, &err), UF_ENUMERIC);
    free(f), free(U);
    free_sphere(&s);
}

static void conformalized_flow_keeps_a_sphere_a_sphere(void) {
    sphere s = make_sphere(3, 20, kC);
    int n = s.nv;
    double z[3] = {0, 0, 0}, v[3] = {0, -1, 0};
    size_t dims[3] = {64, 64, 64};
    double *f0 = constant_field(64, z), *f1 = constant_field(64, v);
    double *U0 = malloc(sizeof *U0 * 3 * (size_t)n), *U1 = malloc(sizeof *U1 * 3 * (size_t)n);
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    o.conformalize = 1;
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f0, dims, &o, U0, &err), &err);
    double cen[3], r, r0, rmin = INFINITY, rmax = 0;
    centroid_and_radius(U0, n, kC, cen, &r);
    for (int d = 0; d < 3; d++) CHECK_NEAR(cen[d], kC[d], 1e-10);
    for (int i = 0; i < n; i++) {
        double d2 = 0;
        for (int d = 0; d < 3; d++) d2 += (U0[3 * i + d] - kC[d]) * (U0[3 * i + d] - kC[d]);
        rmin = fmin(rmin, sqrt(d2)), rmax = fmax(rmax, sqrt(d2));
    }
    centroid_and_radius(s.V, n, kC, cen, &r0);
    /* (M − δL)x' = Mx with L·x ≈ −(2/R²)·M·x: x' ≈ x/(1 + 2δ/R²) per step */
    double pred = r0 * pow(1 + 2 * o.deltaL / (r0 * r0), -o.niters);
    CHECK(r < r0);
    CHECK_NEAR((r0 - r) / (r0 - pred), 1.0, 0.1);
    printf("  conformalize: radius %.9f → %.9f (predicted %.9f), spread %.3g\n", r0, r, pred, rmax - rmin);
    CHECK(rmax - rmin < 0.2 * (r0 - r)); /* shrinks (nearly) uniformly: still a sphere */
    /* (M − δL)·1 = M·1: a constant field translates exactly here too */
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f1, dims, &o, U1, &err), &err);
    double dev = 0;
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) dev = fmax(dev, fabs(U1[3 * i + d] - U0[3 * i + d] - o.niters * v[d]));
    CHECK(dev < 1e-9);
    free(f0), free(f1), free(U0), free(U1);
    free_sphere(&s);
}

static void output_may_alias_input_and_runs_repeat_exactly(void) {
    sphere s = make_sphere(3, 12, kC);
    int n = s.nv;
    double v[3] = {0.2, -0.1, 0.3};
    size_t dims[3] = {64, 64, 64};
    double *f = constant_field(64, v), *U = malloc(sizeof *U * 3 * (size_t)n);
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f, dims, &o, U, &err), &err);
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, f, dims, &o, s.V, &err), &err);
    CHECK(memcmp(U, s.V, sizeof *U * 3 * (size_t)n) == 0);
    free(f), free(U);
    free_sphere(&s);
}

static void bad_options_and_faces_are_refused(void) {
    sphere s = make_sphere(1, 5, kC);
    double z[3] = {0, 0, 0}, *f = constant_field(4, z), *U = malloc(sizeof *U * 3 * (size_t)s.nv);
    size_t dims[3] = {4, 4, 4}, zdims[3] = {4, 0, 4};
    uf_error err;
    geo_active_contour_opts o, bad;
    o = geo_active_contour_opts_default();
    double *vals[] = {&bad.alpha, &bad.beta, &bad.gamma, &bad.step_size};
    double badv[] = {-1, -1, 0, NAN};
    for (int k = 0; k < 4; k++) {
        bad = o;
        *vals[k] = badv[k];
        uf_error_clear(&err);
        CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, dims, &bad, U, &err), UF_EINVAL);
    }
    bad = o, bad.niters = -1;
    uf_error_clear(&err);
    CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, dims, &bad, U, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, zdims, &o, U, &err), UF_EINVAL);
    s.F[4] = s.nv;
    uf_error_clear(&err);
    CHECK_INT(geo_active_contour(s.V, s.nv, s.F, s.nf, f, dims, &o, U, &err), UF_EINVAL);
    free(f), free(U);
    free_sphere(&s);
}

/* ---- benchmark (UF_BENCH=1): a 90 776-vertex cube sphere, the phases of one call ---------- */

/* the surface points of the lattice [0,k]³ (6k² + 2), two outward triangles per unit square,
 * projected onto the sphere (c, R) */
static sphere cube_sphere(int k, double R, const double c[3]) {
    int m = k + 1;
    int *id = malloc(sizeof *id * (size_t)m * m * m);
    for (size_t q = 0; q < (size_t)m * m * m; q++) id[q] = -1;
    sphere s = {malloc(sizeof(double) * 3 * (6 * (size_t)k * k + 2)), malloc(sizeof(int32_t) * 3 * 12 * (size_t)k * k),
                0, 0};
    for (int a = 0; a < 3; a++)
        for (int side = 0; side < 2; side++)
            for (int u = 0; u < k; u++)
                for (int v = 0; v < k; v++) {
                    int q[4][3], corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, vid[4];
                    for (int t = 0; t < 4; t++) {
                        q[t][a] = side * k, q[t][(a + 1) % 3] = u + corner[t][0], q[t][(a + 2) % 3] = v + corner[t][1];
                        int *slot = &id[((size_t)q[t][0] * m + q[t][1]) * m + q[t][2]];
                        if (*slot < 0) {
                            double p[3], nn = 0;
                            for (int d = 0; d < 3; d++) p[d] = q[t][d] - k / 2.0, nn += p[d] * p[d];
                            for (int d = 0; d < 3; d++) s.V[3 * s.nv + d] = c[d] + R * p[d] / sqrt(nn);
                            *slot = s.nv++;
                        }
                        vid[t] = *slot;
                    }
                    /* (u, v) → (axis a+1, a+2) is right-handed with axis a: counter-clockwise
                     * seen from +a, so the side k faces keep the order, the side 0 faces flip */
                    int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
                    for (int t = 0; t < 2; t++) {
                        int32_t *f = s.F + 3 * s.nf++;
                        f[0] = vid[tri[t][0]], f[1] = vid[tri[t][side ? 1 : 2]], f[2] = vid[tri[t][side ? 2 : 1]];
                    }
                }
    free(id);
    return s;
}

/* ---- the shifted solver path (GEO_AC_SHIFTED) against the direct 2-ring solve ------------ */

/* a smooth field on a 128³ grid pointing at the sphere (c, rs): tanh(rs − r) times the radial unit vector */
static double *sphere_field(const double c[3], double rs) {
    size_t N = 128 * 128 * 128;
    double *field = malloc(sizeof *field * 3 * N);
    for (size_t q = 0; q < N; q++) {
        double p[3] = {(double)(q / (128 * 128)) - c[0], (double)(q / 128 % 128) - c[1], (double)(q % 128) - c[2]};
        double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) + 1e-12, sg = tanh(rs - r);
        for (int d = 0; d < 3; d++) field[3 * q + d] = sg * p[d] / r;
    }
    return field;
}

/* a cube sphere (irregular triangles) with every vertex moved by up to ±0.15 (a fixed LCG) */
static sphere rough_sphere(int k, double R, const double c[3]) {
    sphere s = cube_sphere(k, R, c);
    unsigned long long x = 88172645463325252ULL;
    for (int i = 0; i < 3 * s.nv; i++) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        s.V[i] += 0.3 * ((double)(x >> 11) / 9007199254740992.0 - 0.5);
    }
    return s;
}

static double max_rel_diff(const double *a, const double *b, size_t n) {
    double d = 0, m = 0;
    for (size_t i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i])), m = fmax(m, fabs(b[i]));
    return d / m;
}

/* 21 602 vertices, 10 steps of the sphere field: the shifted complex 1-ring solve (the
 * default) within 1e-11 of the direct 2-ring one (both solve the same well-conditioned
 * system to rounding; the field is continuous, so the steps do not amplify it much),
 * the same bytes with 1 and 2 threads; parameters with real roots (α² ≥ 4βγ) or β = 0 take
 * the direct solve, bytes and all; a bad solver value is refused. */
static void shifted_solve_agrees_with_direct_and_is_thread_invariant(void) {
    const double c[3] = {64, 64, 64};
    sphere s = rough_sphere(60, 40, c);
    int n = s.nv;
    CHECK_INT(n, 21602);
    size_t n3 = 3 * (size_t)n, dims[3] = {128, 128, 128};
    double *field = sphere_field(c, 41.75);
    double *Ud = malloc(sizeof *Ud * 4 * n3), *Us = Ud + n3, *U1 = Us + n3, *Ur = U1 + n3;
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    CHECK_INT(o.solver, GEO_AC_SHIFTED);
    geo_active_contour_stats st = {0};
    o.stats = &st;
    o.solver = GEO_AC_DIRECT;
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &o, Ud, &err), &err);
    CHECK_INT(st.n_direct, 1);
    o.solver = GEO_AC_SHIFTED;
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &o, Us, &err), &err);
    CHECK_INT(st.n_shifted, 1);
    double e = max_rel_diff(Us, Ud, n3);
    printf("  shifted 1-ring vs direct 2-ring, 10 steps: %.2e of max |U|\n", e);
    CHECK(e < 1e-11);
    CHECK(e > 0); /* two different computations (a zero would mean the direct one ran twice) */
#ifdef _OPENMP
    int saved = omp_get_max_threads();
    omp_set_num_threads(saved == 1 ? 2 : 1);
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &o, U1, &err), &err);
    omp_set_num_threads(saved);
    CHECK(memcmp(U1, Us, sizeof *U1 * n3) == 0);
#endif
    /* real roots: α² = 1 ≥ 4βγ = 0.8, and β = 0: the direct solve, identical bytes */
    geo_active_contour_opts q[2] = {o, o};
    q[0].alpha = 1.0, q[0].beta = 0.2, q[1].beta = 0;
    for (int k = 0; k < 2; k++) {
        st = (geo_active_contour_stats){0};
        CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &q[k], Ur, &err), &err);
        CHECK_INT(st.n_direct, 1);
        q[k].solver = GEO_AC_DIRECT;
        CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &q[k], U1, &err), &err);
        CHECK(memcmp(U1, Ur, sizeof *U1 * n3) == 0);
    }
    o.solver = (geo_ac_solver)7;
    CHECK_INT(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &o, Ur, &err), UF_EINVAL);
    free(field), free(Ud);
    free_sphere(&s);
}

static void benchmark_a_90k_vertex_flow_when_asked(void) {
    if (!getenv("UF_BENCH")) {
        uf_test_skip("set UF_BENCH=1 to time a 90k-vertex flow and chamfer");
        return;
    }
    const double c[3] = {64, 64, 64};
    sphere s = cube_sphere(123, 40, c), t = cube_sphere(123, 41.9, c);
    int n = s.nv;
    size_t dims[3] = {128, 128, 128}, N = 128 * 128 * 128;
    double *field = malloc(sizeof *field * 3 * N); /* unit field towards the sphere of radius 41.75 */
    for (size_t q = 0; q < N; q++) {
        double p[3] = {(double)(q / (128 * 128)) - c[0], (double)(q / 128 % 128) - c[1], (double)(q % 128) - c[2]};
        double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) + 1e-12, sg = r > 41.75 ? -1 : 1;
        for (int d = 0; d < 3; d++) field[3 * q + d] = sg * p[d] / r;
    }
    uf_error err;
    uf_error_clear(&err);
    geo_active_contour_opts o = geo_active_contour_opts_default();
    geo_csc S = {0};
    double t0 = geo_wall_seconds(), u0 = geo_process_cpu_seconds();
    CHECK_OK(geo_active_contour_system(s.V, n, s.F, s.nf, &o, &S, &err), &err);
    double t1 = geo_wall_seconds(), u1 = geo_process_cpu_seconds();
    printf("  %d vertices, %d faces (wall / cpu seconds)\n", n, s.nf);
    printf("  assembly of S (cotmatrix, L², nnz %d): %.3f / %.3f\n", S.p[n], t1 - t0, u1 - u0);
    double *zero = calloc((size_t)n, sizeof *zero), *B = malloc(sizeof *B * 3 * (size_t)n), *X = malloc(sizeof *X * 3 * (size_t)n);
    double *g = malloc(sizeof *g * 3 * (size_t)n);
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) B[(size_t)d * n + i] = s.V[3 * i + d];
    const geo_spd_opts variants[] = {{GEO_ORDER_AMD, 1}, {GEO_ORDER_AMD, 0}, {GEO_ORDER_METIS, 1}};
    for (int v = 0; v < 3; v++) {
        geo_spd_opts so = variants[v];
        double a0 = geo_wall_seconds(), c0 = geo_process_cpu_seconds();
        geo_spd *sp = geo_spd_new(&S, &so, &err);
        double a1 = geo_wall_seconds(), c1 = geo_process_cpu_seconds();
        geo_spd_set(sp, zero, 1.0, &S);
        CHECK_OK(geo_spd_factor(sp, &err), &err);
        double a2 = geo_wall_seconds(), c2 = geo_process_cpu_seconds();
        for (int it = 0; it < 10; it++) CHECK_OK(geo_spd_solve(sp, B, 3, X, &err), &err);
        double a3 = geo_wall_seconds(), c3 = geo_process_cpu_seconds();
        printf("  %-6s %-10s analyse %.3f / %.3f, factorise %.3f / %.3f (nnz %.3g), 10 solves %.3f / %.3f\n",
               geo_ordering_name(so.ordering), so.supernodal ? "supernodal" : "simplicial", a1 - a0, c1 - c0, a2 - a1,
               c2 - c1, geo_spd_get_stats(sp).nnz_factor, a3 - a2, c3 - c2);
        geo_spd_free(sp);
    }
    double b0 = geo_wall_seconds(), d0 = geo_process_cpu_seconds();
    for (int it = 0; it < 10; it++) geo_field_sample(field, dims, s.V, (size_t)n, g);
    double b1 = geo_wall_seconds(), d1 = geo_process_cpu_seconds();
    double *U = malloc(sizeof *U * 3 * (size_t)n);
    CHECK_OK(geo_active_contour(s.V, n, s.F, s.nf, field, dims, &o, U, &err), &err);
    double b2 = geo_wall_seconds(), d2 = geo_process_cpu_seconds();
    printf("  10 field samplings %.3f / %.3f; geo_active_contour (niters 10) %.3f / %.3f\n", b1 - b0, d1 - d0,
           b2 - b1, d2 - d1);
    double cd;
    geo_kdtree *tree = geo_kdtree_new(t.V, (size_t)t.nv, &err);
    double b3 = geo_wall_seconds(), d3 = geo_process_cpu_seconds();
    CHECK_OK(geo_chamfer_distance(s.V, (size_t)n, NULL, t.V, (size_t)t.nv, NULL, &cd, &err), &err);
    double b4 = geo_wall_seconds(), d4 = geo_process_cpu_seconds();
    printf("  kd-tree build (%d points) %.3f / %.3f; chamfer %d vs %d (both trees built inside) %.3f / %.3f\n",
           t.nv, b3 - b2, d3 - d2, n, t.nv, b4 - b3, d4 - d3);
    CHECK_NEAR(cd, 2 * 1.9, 0.1); /* two concentric spheres 1.9 apart, same sampling */
    geo_kdtree_free(tree);
    free(field), free(zero), free(B), free(X), free(g), free(U);
    geo_csc_free(&S);
    free_sphere(&s), free_sphere(&t);
}

int main(void) {
    UF_RUN(system_is_symmetric_spd_and_maps_ones_to_gamma);
    UF_RUN(constant_field_translates_and_zero_field_only_smooths);
    UF_RUN(replica_wraps_a_voxelised_sphere_as_the_spec_reports);
    UF_RUN(degenerate_triangle_is_a_numeric_error_not_nan);
    UF_RUN(conformalized_flow_keeps_a_sphere_a_sphere);
    UF_RUN(output_may_alias_input_and_runs_repeat_exactly);
    UF_RUN(bad_options_and_faces_are_refused);
    UF_RUN(shifted_solve_agrees_with_direct_and_is_thread_invariant);
    UF_RUN(benchmark_a_90k_vertex_flow_when_asked);
    return uf_test_done();
}
