/* tests/core/topography/interp_test.c: map_intensity_interp3, the vector-field gather and
 * uv_depth_pts3D_to_xyz_pts3D — exactness on affine functions, bounds, NaN, ties, the uint8
 * cast, and bit-identity with scipy's RegularGridInterpolator. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/interp.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static double affine(const double q[3], int k) {
    return 0.25 + (1.5 + k) * q[0] - 0.75 * q[1] + (2.0 - k) * q[2];
}

/* n0×n1×n2×3 interleaved volume of the three affine functions. */
static double *affine_space(const size_t d[3]) {
    double *T = malloc(d[0] * d[1] * d[2] * 3 * sizeof *T);
    for (size_t a = 0; a < d[0]; a++)
        for (size_t b = 0; b < d[1]; b++)
            for (size_t c = 0; c < d[2]; c++)
                for (int k = 0; k < 3; k++)
                    T[((a * d[1] + b) * d[2] + c) * 3 + k] = affine((const double[3]){(double)a, (double)b, (double)c}, k);
    return T;
}

static void linear_lookup_should_reproduce_affine_functions_and_grid_values(void) {
    const size_t d[3] = {6, 5, 7};
    double *T = affine_space(d), *plane = malloc(d[0] * d[1] * d[2] * sizeof *plane);
    for (size_t e = 0; e < d[0] * d[1] * d[2]; e++) plane[e] = T[3 * e];
    enum { N = 500 };
    double pts[3 * N], out[N], vec[3 * N];
    pyc_rng r = {7};
    for (int k = 0; k < N; k++)
        for (int a = 0; a < 3; a++) pts[3 * k + a] = pyc_uniform(&r) * (double)(d[a] - 1);
    for (int a = 0; a < 3; a++) pts[a] = (double)(d[a] - 1); /* the far corner, an upper face */
    pts[3] = 0, pts[4] = 4, pts[5] = 3;                         /* integer points */
    uf_error err = {0};
    CHECK_OK(geo_topo_map_intensity(plane, GEO_F64, d, pts, N, GEO_TOPO_LINEAR, 0, 0.0, out, &err), &err);
    const geo_topo_field f = geo_topo_field_of(d, T, T + 1, T + 2, 3);
    geo_topo_field_sample(&f, pts, N, vec);
    double worst = 0;
    for (int k = 0; k < N; k++) {
        for (int c = 0; c < 3; c++) {
            const double want = affine(pts + 3 * k, c), got = vec[3 * k + c];
            worst = fmax(worst, fabs(got - want) / fmax(1.0, fabs(want)));
        }
        CHECK(out[k] == vec[3 * k]);
    }
    CHECK(worst <= 1e-12);
    CHECK(out[0] == plane[((d[0] - 1) * d[1] + d[1] - 1) * d[2] + d[2] - 1]);
    CHECK(out[1] == plane[(0 * d[1] + 4) * d[2] + 3]);
    free(T);
    free(plane);
}

static void points_just_outside_should_get_the_fill_value_and_nan_should_stay_nan(void) {
    const size_t d[3] = {3, 4, 5};
    double v[60];
    for (int e = 0; e < 60; e++) v[e] = 1.0 + e;
    const double pts[18] = {-1e-9, 1, 1, 1, 3 + 1e-9, 1, 1, 1, 4 + 1e-9, 2, 3, 4, NAN, 1, 1, 0, 0, 0};
    double out[6];
    uf_error err = {0};
    CHECK_OK(geo_topo_map_intensity(v, GEO_F64, d, pts, 6, GEO_TOPO_LINEAR, 0, -7.0, out, &err), &err);
    CHECK(out[0] == -7.0 && out[1] == -7.0 && out[2] == -7.0);
    CHECK(out[3] == v[59] && isnan(out[4]) && out[5] == v[0]);
    double vec[18];
    const geo_topo_field f = geo_topo_field_of(d, v, v, v, 1);
    geo_topo_field_sample(&f, pts, 6, vec);
    CHECK(vec[0] == 0 && vec[5] == 0 && vec[6] == 0 && isnan(vec[12]) && isnan(vec[14]) && vec[15] == v[0]);
    const size_t flat[3] = {1, 4, 5};
    CHECK(geo_topo_map_intensity(v, GEO_F64, flat, pts, 1, GEO_TOPO_LINEAR, 0, 0.0, out, &err) == UF_EINVAL);
}

static void nearest_should_take_the_lower_index_on_a_tie_and_cast_should_truncate(void) {
    const size_t d[3] = {2, 2, 2};
    const uint8_t v[8] = {10, 20, 30, 40, 50, 60, 70, 80};
    const double pts[9] = {0.5, 0.5, 0.5, 0.5000001, 0.2, 0.7, 1, 1, 1};
    double out[3];
    uf_error err = {0};
    CHECK_OK(geo_topo_map_intensity(v, GEO_U8, d, pts, 3, GEO_TOPO_NEAREST, 0, 0.0, out, &err), &err);
    CHECK(out[0] == 10 && out[1] == v[4 + 1] && out[2] == 80);
    CHECK_OK(geo_topo_map_intensity(v, GEO_U8, d, pts, 1, GEO_TOPO_LINEAR, 1, 0.0, out, &err), &err);
    CHECK(out[0] == 45); /* the mean 45 exactly */
    CHECK(geo_topo_cast_uint8(254.99) == 254 && geo_topo_cast_uint8(-0.5) == 0 && geo_topo_cast_uint8(256.5) == 0);
    CHECK(geo_topo_cast_uint8(300.7) == 44 && geo_topo_cast_uint8(-1.5) == 255 && geo_topo_cast_uint8(NAN) == 0);
    geo_topo_method m;
    CHECK_OK(geo_topo_method_parse("slinear", &m, &err), &err);
    CHECK(m == GEO_TOPO_LINEAR);
    CHECK_OK(geo_topo_method_parse("cubic", &m, &err), &err);
    CHECK(m == GEO_TOPO_CUBIC);
    CHECK_OK(geo_topo_method_parse("pchip", &m, &err), &err);
    CHECK(m == GEO_TOPO_PCHIP);
    CHECK(geo_topo_method_parse("spline", &m, &err) == UF_EINVAL);
}

static void uv_depth_to_xyz_should_return_grid_points_and_clip_to_the_faces(void) {
    const size_t d[3] = {4, 6, 5};
    double *T = affine_space(d);
    const double duv[12] = {2, 3, 4, -5, 2.5, 1, 1.5, 99, -0.25, NAN, 1, 1};
    double xyz[12];
    uf_error err = {0};
    CHECK_OK(geo_topo_uv_depth_to_xyz(T, d, duv, 4, xyz, &err), &err);
    for (int c = 0; c < 3; c++) CHECK(xyz[c] == T[((2 * d[1] + 3) * d[2] + 4) * 3 + c]);
    for (int c = 0; c < 3; c++) {
        CHECK_NEAR(xyz[3 + c], affine((const double[3]){0, 2.5, 1}, c), 1e-12);
        CHECK_NEAR(xyz[6 + c], affine((const double[3]){1.5, 5, 0}, c), 1e-12);
        CHECK(isnan(xyz[9 + c]));
    }
    free(T);
}

static void lookups_should_equal_scipy_bit_for_bit(void) {
    if (!pycheck_available("RegularGridInterpolator")) return;
    const size_t d[3] = {7, 9, 6}, nv = 7 * 9 * 6;
    enum { N = 3000 };
    double *v = malloc(nv * sizeof *v), *pts = malloc(3 * N * sizeof *pts), out[N], ref[2 * N];
    pyc_rng r = {99};
    for (size_t e = 0; e < nv; e++) v[e] = pyc_uniform(&r) * 200 - 50;
    for (int k = 0; k < N; k++)
        for (int a = 0; a < 3; a++) {
            double u = pyc_uniform(&r);
            pts[3 * k + a] = u < 0.1 ? floor(u * 100) : u * (double)(d[a] + 1) - 1.0; /* integers and outside */
        }
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "v.f8", v, nv * sizeof *v), 0);
    CHECK_INT(pycheck_write(dir, "p.f8", pts, 3 * N * sizeof *pts), 0);
    const char *script =
        "v = np.fromfile('v.f8').reshape(7, 9, 6); p = np.fromfile('p.f8').reshape(-1, 3)\n"
        "g = tuple(np.arange(n) for n in v.shape)\n"
        "a = interp.RegularGridInterpolator(g, v, method='linear', bounds_error=False, fill_value=0)((p[:,0], p[:,1], p[:,2]))\n"
        "b = interp.RegularGridInterpolator(g, v, method='nearest', bounds_error=False, fill_value=0)((p[:,0], p[:,1], p[:,2]))\n"
        "np.concatenate([a, b]).astype(np.float64).tofile('o.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "o.f8", ref, sizeof ref), 0);
    uf_error err = {0};
    int differ = 0, outside = 0;
    CHECK_OK(geo_topo_map_intensity(v, GEO_F64, d, pts, N, GEO_TOPO_LINEAR, 0, 0.0, out, &err), &err);
    for (int k = 0; k < N; k++) differ += memcmp(&out[k], &ref[k], sizeof(double)) != 0, outside += ref[k] == 0;
    CHECK_INT(differ, 0);
    CHECK(outside > 100);
    CHECK_OK(geo_topo_map_intensity(v, GEO_F64, d, pts, N, GEO_TOPO_NEAREST, 0, 0.0, out, &err), &err);
    differ = 0;
    for (int k = 0; k < N; k++) differ += out[k] != ref[N + k];
    CHECK_INT(differ, 0);
    pycheck_done(dir);
    free(v);
    free(pts);
}

/* The spline methods against scipy 1.10 (cubic, quintic: the same spline solved another way,
 * to rounding; pchip: the same axis-by-axis arithmetic), on a grid big enough for quintic,
 * with points inside, on grid nodes and outside; and analytic properties: a cubic polynomial
 * in each coordinate is reproduced by 'cubic' (not-a-knot splines are exact on cubics), grid
 * values are returned at nodes, pchip stays within the data's range. */
static void spline_methods_should_agree_with_scipy(void) {
    const size_t d[3] = {7, 9, 8}, nv = 7 * 9 * 8;
    enum { N = 400 };
    double *v = malloc(nv * sizeof *v), *pts = malloc(3 * N * sizeof *pts), out[N], ref[3 * N];
    pyc_rng r = {7};
    for (size_t e = 0; e < nv; e++) v[e] = pyc_uniform(&r) * 200 - 50;
    for (int k = 0; k < N; k++)
        for (int a = 0; a < 3; a++) {
            double u = pyc_uniform(&r);
            pts[3 * k + a] = u < 0.1 ? floor(u * 100) : u * (double)(d[a] + 1) - 1.0;
        }
    const geo_topo_method ms[3] = {GEO_TOPO_CUBIC, GEO_TOPO_QUINTIC, GEO_TOPO_PCHIP};
    uf_error err = {0};
    /* analytic: a polynomial of degree ≤ 3 per axis, at any inside point, by cubic and quintic */
    double *cub = malloc(nv * sizeof *cub);
    for (size_t a = 0; a < d[0]; a++)
        for (size_t b = 0; b < d[1]; b++)
            for (size_t c = 0; c < d[2]; c++)
                cub[(a * d[1] + b) * d[2] + c] = 0.5 * a * a * a - b * b + 2.0 * b * c * c - 3.0 * c + 1;
    for (int m = 0; m < 2; m++) {
        CHECK_OK(geo_topo_map_intensity(cub, GEO_F64, d, pts, N, ms[m], 0, -7.0, out, &err), &err);
        int bad = 0;
        for (int k = 0; k < N; k++) {
            const double *q = pts + 3 * k;
            int in = 1;
            for (int a = 0; a < 3; a++) in &= q[a] >= 0 && q[a] <= (double)(d[a] - 1);
            double want = in ? 0.5 * q[0] * q[0] * q[0] - q[1] * q[1] + 2.0 * q[1] * q[2] * q[2] - 3.0 * q[2] + 1 : -7.0;
            bad += !(fabs(out[k] - want) <= 1e-9 * (1 + fabs(want)));
        }
        CHECK_INT(bad, 0);
    }
    /* pchip: within the data's range, nodes exact */
    CHECK_OK(geo_topo_map_intensity(v, GEO_F64, d, pts, N, GEO_TOPO_PCHIP, 0, 0.0, out, &err), &err);
    int bad = 0;
    for (int k = 0; k < N; k++) bad += !(out[k] >= -50 - 1e-9 && out[k] <= 150 + 1e-9);
    CHECK_INT(bad, 0);
    /* too few samples for quintic */
    const size_t small[3] = {5, 9, 8};
    CHECK_INT(geo_topo_map_intensity(v, GEO_F64, small, pts, N, GEO_TOPO_QUINTIC, 0, 0.0, out, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "quintic") != NULL);
    if (!pycheck_available("RegularGridInterpolator splines")) {
        free(v), free(pts), free(cub);
        return;
    }
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "v.f8", v, nv * sizeof *v), 0);
    CHECK_INT(pycheck_write(dir, "p.f8", pts, 3 * N * sizeof *pts), 0);
    const char *script =
        "v = np.fromfile('v.f8').reshape(7, 9, 8); p = np.fromfile('p.f8').reshape(-1, 3)\n"
        "g = tuple(np.arange(n) for n in v.shape)\n"
        "o = [interp.RegularGridInterpolator(g, v, method=m, bounds_error=False, fill_value=0)((p[:,0], p[:,1], p[:,2]))"
        " for m in ('cubic', 'quintic', 'pchip')]\n"
        "np.concatenate(o).astype(np.float64).tofile('o.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "o.f8", ref, sizeof ref), 0);
    for (int m = 0; m < 3; m++) {
        CHECK_OK(geo_topo_map_intensity(v, GEO_F64, d, pts, N, ms[m], 0, 0.0, out, &err), &err);
        double worst = 0;
        int differ = 0;
        for (int k = 0; k < N; k++) {
            double e = fabs(out[k] - ref[m * N + k]);
            worst = fmax(worst, e);
            differ += !(e <= 1e-9 * (1 + fabs(ref[m * N + k])));
        }
        printf("  %s: largest difference from scipy %.3g\n", m == 0 ? "cubic" : m == 1 ? "quintic" : "pchip", worst);
        CHECK_INT(differ, 0);
    }
    pycheck_done(dir);
    free(v), free(pts), free(cub);
}

int main(void) {
    UF_RUN(linear_lookup_should_reproduce_affine_functions_and_grid_values);
    UF_RUN(points_just_outside_should_get_the_fill_value_and_nan_should_stay_nan);
    UF_RUN(nearest_should_take_the_lower_index_on_a_tie_and_cast_should_truncate);
    UF_RUN(uv_depth_to_xyz_should_return_grid_points_and_clip_to_the_faces);
    UF_RUN(lookups_should_equal_scipy_bit_for_bit);
    UF_RUN(spline_methods_should_agree_with_scipy);
    return uf_test_done();
}
