/* tests/core/sphere/uv_map_test.c: the uv grid on a unit sphere against the analytic
 * equirectangular coordinates, barycentric invariants, the length-ratio widths the spec
 * derives, labels, and agreement with the blobby_vox oracle. */
#include "stages/core/sphere/uv_map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/core/pycheck.h"
#include "tests/core/sphere_fixtures.h"
#include "tests/test.h"

typedef struct uvt { double *V; int32_t *F; int nv, nf; geo_tri_bvh b; } uvt;

static void unit_sphere(uvt *u, int levels) {
    const double o[3] = {0, 0, 0};
    make_icosphere(levels, 1.0, o, &u->V, &u->nv, &u->F, &u->nf);
    uf_error err = {0};
    memset(&u->b, 0, sizeof u->b);
    CHECK_OK(geo_tri_bvh_build(u->V, u->nv, u->F, u->nf, &u->b, &err), &err);
}

static void uvt_free(uvt *u) {
    geo_tri_bvh_free(&u->b);
    free(u->V), free(u->F);
}

static double max_circumradius(const uvt *u) {
    double m = 0;
    for (int f = 0; f < u->nf; f++) {
        const double *a = u->V + 3 * u->F[3 * f], *b = u->V + 3 * u->F[3 * f + 1], *c = u->V + 3 * u->F[3 * f + 2];
        double la = 0, lb = 0, lc = 0, e0[3], e1[3], x[3];
        for (int d = 0; d < 3; d++) {
            la += (b[d] - c[d]) * (b[d] - c[d]), lb += (a[d] - c[d]) * (a[d] - c[d]), lc += (a[d] - b[d]) * (a[d] - b[d]);
            e0[d] = b[d] - a[d], e1[d] = c[d] - a[d];
        }
        x[0] = e0[1] * e1[2] - e0[2] * e1[1], x[1] = e0[2] * e1[0] - e0[0] * e1[2], x[2] = e0[0] * e1[1] - e0[1] * e1[0];
        double area2 = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        m = fmax(m, sqrt(la * lb * lc) / (2 * area2));
    }
    return m;
}

static void a_unit_sphere_should_give_the_equirectangular_coordinates(void) {
    uvt u;
    unit_sphere(&u, 5);
    const int M = 64, W = 128;
    size_t n = (size_t)M * W;
    double *g = malloc(sizeof *g * 3 * n), *S = malloc(sizeof *S * 3 * n), *bary = malloc(sizeof *bary * 3 * n);
    int32_t *tri = malloc(sizeof *tri * n);
    geo_uv_grid(M, W, g);
    /* analytic: row i at polar angle π(1 − i/(M−1)), column j at azimuth 2πj/(W−1) */
    double mg = 0;
    for (int i = 0; i < M; i++)
        for (int j = 0; j < W; j++) {
            double th = M_PI * (1 - i / (double)(M - 1)), al = 2 * M_PI * j / (double)(W - 1);
            const double *p = g + 3 * ((size_t)i * W + j);
            mg = fmax(mg, fabs(p[0] - sin(th) * cos(al)) + fabs(p[1] - sin(th) * sin(al)) + fabs(p[2] - cos(th)));
        }
    CHECK(mg < 1e-14);
    geo_uv_match(&u.b, g, n, tri, bary);
    geo_uv_interpolate(u.F, tri, bary, n, u.V, 3, S);
    double rc = max_circumradius(&u), md = 0, bmin = 1, bsum = 0;
    for (size_t k = 0; k < n; k++) {
        md = fmax(md, sqrt((S[3 * k] - g[3 * k]) * (S[3 * k] - g[3 * k]) + (S[3 * k + 1] - g[3 * k + 1]) * (S[3 * k + 1] - g[3 * k + 1]) +
                           (S[3 * k + 2] - g[3 * k + 2]) * (S[3 * k + 2] - g[3 * k + 2])));
        for (int r = 0; r < 3; r++) bmin = fmin(bmin, bary[3 * k + r]);
        bsum = fmax(bsum, fabs(bary[3 * k] + bary[3 * k + 1] + bary[3 * k + 2] - 1));
    }
    printf("  max |S_uv - g| %.3g (bound %.3g), min barycentric %.3g\n", md, rc * rc / 2, bmin);
    CHECK(md <= rc * rc / 2);
    CHECK(bmin >= -1e-12);
    CHECK(bsum < 1e-12);
    /* pole rows constant, seam columns identical */
    double mp = 0, ms = 0;
    for (int j = 1; j < W; j++)
        for (int d = 0; d < 3; d++) {
            mp = fmax(mp, fabs(S[3 * (size_t)j + d] - S[d]));
            mp = fmax(mp, fabs(S[3 * ((size_t)(M - 1) * W + j) + d] - S[3 * ((size_t)(M - 1) * W) + d]));
        }
    for (int i = 0; i < M; i++)
        for (int d = 0; d < 3; d++) ms = fmax(ms, fabs(S[3 * ((size_t)i * W) + d] - S[3 * ((size_t)i * W + W - 1) + d]));
    CHECK(mp < 1e-12);
    CHECK(ms < 1e-12);
    /* every grid point's triangle holds its closest point: brute force over all faces */
    int bad = 0;
    for (size_t k = 0; k < n; k += 13) {
        double best = INFINITY, c[3];
        for (int f = 0; f < u.nf; f++) {
            geo_closest_point_triangle(g + 3 * k, u.V + 3 * u.F[3 * f], u.V + 3 * u.F[3 * f + 1], u.V + 3 * u.F[3 * f + 2], c);
            double e = (c[0] - g[3 * k]) * (c[0] - g[3 * k]) + (c[1] - g[3 * k + 1]) * (c[1] - g[3 * k + 1]) +
                       (c[2] - g[3 * k + 2]) * (c[2] - g[3 * k + 2]);
            best = fmin(best, e);
        }
        double e = (S[3 * k] - g[3 * k]) * (S[3 * k] - g[3 * k]) + (S[3 * k + 1] - g[3 * k + 1]) * (S[3 * k + 1] - g[3 * k + 1]) +
                   (S[3 * k + 2] - g[3 * k + 2]) * (S[3 * k + 2] - g[3 * k + 2]);
        bad += !(e <= best + 1e-8);
    }
    CHECK_INT(bad, 0);
    /* a constant scalar stays constant */
    double *one = malloc(sizeof *one * (size_t)u.nv), *o = malloc(sizeof *o * n), mc = 0;
    for (int i = 0; i < u.nv; i++) one[i] = 2.5;
    geo_uv_interpolate(u.F, tri, bary, n, one, 1, o);
    for (size_t k = 0; k < n; k++) mc = fmax(mc, fabs(o[k] - 2.5));
    CHECK(mc < 1e-12);
    free(one), free(o), free(g), free(S), free(bary), free(tri);
    uvt_free(&u);
}

static void the_length_ratio_should_give_the_360_column_grid(void) {
    const int M = 256, W = 512;
    size_t n = (size_t)M * W;
    double *g = malloc(sizeof *g * 3 * n), *S = malloc(sizeof *S * 3 * n), *bary = malloc(sizeof *bary * 3 * n);
    int32_t *tri = malloc(sizeof *tri * n);
    geo_uv_grid(M, W, g);
    double h = geo_uv_length_ratio(g, M, W, GEO_UV_NANMEDIAN);
    printf("  exact grid h_opt %.7f\n", h);
    CHECK_NEAR(h, 1.409824, 5e-7);
    CHECK_INT(geo_uv_width(h, M), 360);
    uvt u;
    unit_sphere(&u, 5);
    geo_uv_match(&u.b, g, n, tri, bary);
    geo_uv_interpolate(u.F, tri, bary, n, u.V, 3, S);
    h = geo_uv_length_ratio(S, M, W, GEO_UV_NANMEDIAN);
    printf("  10242-vertex icosphere h_opt %.6f\n", h);
    CHECK_NEAR(h, 1.409828, 2e-5);
    CHECK_INT(geo_uv_width(h, M), 360);
    free(g), free(S), free(bary), free(tri);
    uvt_free(&u);
}

static void widths_should_follow_the_even_rounding(void) {
    CHECK_INT(geo_uv_width(1.797, 256), 460);
    CHECK_INT(geo_uv_width(0.8950940039348656, 256), 230);
    CHECK_INT(geo_uv_width(1.79297, 256), 460); /* ⌊459.0⌋ = 459 → 460 */
    CHECK_INT(geo_uv_width(NAN, 256), -1);
}

static void mean_and_median_should_differ_on_a_skewed_map(void) {
    /* a 3×4 map whose middle row is stretched: the mean row length exceeds the median */
    double S[3 * 4 * 3] = {0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) S[3 * (i * 4 + j)] = j * (i == 1 ? 10.0 : 1.0), S[3 * (i * 4 + j) + 1] = i;
    double hm = geo_uv_length_ratio(S, 3, 4, GEO_UV_NANMEAN), hd = geo_uv_length_ratio(S, 3, 4, GEO_UV_NANMEDIAN);
    /* rows: 3, 30, 3 → mean 12, median 3; columns: j=0: 2, j>0: 2·√(1+81j²)… */
    double cols[4], cm = 0;
    for (int j = 0; j < 4; j++) cols[j] = 2 * sqrt(1 + 81.0 * j * j), cm += cols[j] / 4;
    CHECK_NEAR(hm, 12.0 / cm, 1e-12);
    CHECK_NEAR(hd, 3.0 / (0.5 * (cols[1] + cols[2])), 1e-12);
}

static void labels_should_take_the_mode_or_the_smallest(void) {
    const int32_t F[] = {0, 1, 2, 0, 1, 3};
    const int64_t L[] = {5, 5, 7, 9};
    const int32_t tri[] = {0, 1};
    int64_t out[2];
    geo_uv_labels(F, tri, 2, L, 1, out);
    CHECK_INT(out[0], 5);
    const int64_t L2[] = {9, 7, 8, 6};
    geo_uv_labels(F, tri, 2, L2, 1, out);
    CHECK_INT(out[0], 7);
    CHECK_INT(out[1], 6);
}

/* The grid as numpy computes it (its SIMD sin/cos can differ from libm's by an ulp), from
 * /usr/bin/python3; NULL when that is absent. */
static double *numpy_grid(int M, int W) {
    if (!pycheck_available("numpy's uv grid")) return NULL;
    char *dir = pycheck_dir(), script[600];
    snprintf(script, sizeof script,
             "psi, theta = np.meshgrid(np.linspace(-np.pi, np.pi, %d), np.linspace(-np.pi, 0, %d))\n"
             "t, p = theta.ravel(), psi.ravel()\n"
             "np.ascontiguousarray(np.vstack([np.sin(t)*np.cos(p), np.sin(t)*np.sin(p), np.cos(t)]).T).tofile('g.bin')\n",
             W, M);
    double *g = malloc(sizeof *g * 3 * (size_t)M * W);
    if (pycheck_run(dir, script) || pycheck_read(dir, "g.bin", g, sizeof *g * 3 * (size_t)M * W)) free(g), g = NULL;
    pycheck_done(dir);
    return g;
}

typedef struct oracle { double *Vs, *Vr, *Suv, *tid, *bo, *ho; int32_t *F; int nv, nf, W; } oracle;

/* Two passes as the reference (256 x 512, length ratio with nanmedian, then the optimised
 * width) with our grid, or numpy's when `numpy` is set; returns the mismatches. */
static void compare_with_oracle(const oracle *o, const geo_tri_bvh *b, int numpy, double *h, size_t *mismatched,
                                double *s_diff, double *b_diff) {
    const int M = 256;
    int W = 512;
    *mismatched = (size_t)-1, *s_diff = *b_diff = INFINITY, *h = NAN;
    double *g = numpy ? numpy_grid(M, W) : malloc(sizeof *g * 3 * M * W);
    if (!g) return;
    double *S = malloc(sizeof *S * 3 * M * W), *bary = malloc(sizeof *bary * 3 * M * W);
    int32_t *tri = malloc(sizeof *tri * M * W);
    if (!numpy) geo_uv_grid(M, W, g);
    geo_uv_match(b, g, (size_t)M * W, tri, bary);
    geo_uv_interpolate(o->F, tri, bary, (size_t)M * W, o->Vr, 3, S);
    *h = geo_uv_length_ratio(S, M, W, GEO_UV_NANMEDIAN);
    W = geo_uv_width(*h, M);
    free(g);
    g = W == o->W ? (numpy ? numpy_grid(M, W) : malloc(sizeof *g * 3 * M * W)) : NULL;
    if (g) {
        size_t n = (size_t)M * W, bad = 0;
        if (!numpy) geo_uv_grid(M, W, g);
        geo_uv_match(b, g, n, tri, bary);
        geo_uv_interpolate(o->F, tri, bary, n, o->Vr, 3, S);
        double ms = 0, mb = 0;
        for (int i = 0; i < M; i++)
            for (int j = 0; j < W; j++)
                for (int c = 0; c < 3; c++)
                    ms = fmax(ms, fabs(S[3 * ((size_t)i * W + j) + c] - o->Suv[(size_t)i + (size_t)M * ((size_t)j + (size_t)W * c)]));
        for (size_t k = 0; k < n; k++) {
            if (tri[k] != (int32_t)o->tid[k]) {
                bad++;
                continue;
            }
            for (int r = 0; r < 3; r++) mb = fmax(mb, fabs(bary[3 * k + r] - o->bo[k + n * r]));
        }
        *mismatched = bad, *s_diff = ms, *b_diff = mb;
    }
    free(g), free(S), free(bary), free(tri);
}

/* blobby_vox.  With numpy's grid values everything agrees to round-off; with libm's
 * sin/cos an ulp of difference in a few grid points flips trimesh's 1e-8 tie rule to the
 * neighbouring face (docs/COMPATIBILITY.md), so a handful of pixels differ. */
static void the_oracle_uv_map_should_be_reproduced(void) {
    char p1[1024], p4[1024];
    sf_oracle_path(p1, sizeof p1, "step1_cMCF.mat");
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    oracle o = {0};
    int ns = 0;
    size_t cnt, d[3], ct, dt[3];
    o.Vs = sf_read_rows(p4, "equiareal_rot_vertices", &o.nv);
    o.Vr = sf_read_rows(p1, "cMCF_vertices", &ns);
    o.F = o.Vs ? sf_read_faces(p1, &o.nf) : NULL;
    o.Suv = ox_read(p4, "S_uv", &cnt, d), o.tid = ox_read(p4, "uv_tri_ids", &ct, dt);
    o.bo = ox_read(p4, "uv_barycentric", &ct, dt), o.ho = ox_read(p4, "h_opt", &ct, dt);
    if (!o.Vs || !o.Vr || !o.F || !o.Suv || !o.tid || !o.bo || !o.ho) {
        uf_test_skip("the blobby_vox oracle is absent");
    } else {
        o.W = (int)d[1];
        geo_tri_bvh b = {0};
        uf_error err = {0};
        CHECK_OK(geo_tri_bvh_build(o.Vs, o.nv, o.F, o.nf, &b, &err), &err);
        for (int numpy = 0; numpy < 2; numpy++) {
            double h, ms, mb;
            size_t bad;
            compare_with_oracle(&o, &b, numpy, &h, &bad, &ms, &mb);
            if (numpy && isnan(h)) break; /* python absent: skipped with a message */
            printf("  %s grid: h_opt %.12f (oracle %.12f), width %d; triangle ids differ at %zu of %d pixels, "
                   "S_uv max |diff| %.3g voxels, barycentric max |diff| %.3g where the ids agree\n",
                   numpy ? "numpy's" : "our", h, o.ho[0], geo_uv_width(h, 256), bad, 256 * o.W, ms, mb);
            CHECK_INT(geo_uv_width(h, 256), o.W);
            CHECK_NEAR(h, 0.8950940039348656, numpy ? 1e-12 : 2e-5);
            CHECK(mb < 1e-12);
            if (numpy) {
                CHECK_INT(bad, 0);
                CHECK(ms < 1e-9);
            } else {
                CHECK(bad <= 10);
                CHECK(ms < 0.01);
            }
        }
        geo_tri_bvh_free(&b);
    }
    free(o.Vs), free(o.Vr), free(o.F), free(o.Suv), free(o.tid), free(o.bo), free(o.ho);
}

int main(void) {
    UF_RUN(a_unit_sphere_should_give_the_equirectangular_coordinates);
    UF_RUN(the_length_ratio_should_give_the_360_column_grid);
    UF_RUN(widths_should_follow_the_even_rounding);
    UF_RUN(mean_and_median_should_differ_on_a_skewed_map);
    UF_RUN(labels_should_take_the_mode_or_the_smallest);
    UF_RUN(the_oracle_uv_map_should_be_reproduced);
    return uf_test_done();
}
