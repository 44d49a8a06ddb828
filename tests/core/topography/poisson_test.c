/* tests/core/topography/poisson_test.c: the down/up-sampling conventions and the Poisson
 * distance of Step 5 — zoom sizes and positions, the 0.86 % magnification of a ramp, scipy's
 * zoom and skimage's resize, the reference's full non-symmetric system solved densely, the
 * digital ball, CG against CHOLMOD. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/poisson.h"
#include "stages/core/topography/resample.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void zoom_sizes_should_round_half_to_even(void) {
    CHECK_INT(geo_topo_zoom_size(346, 0.25), 86);
    CHECK_INT(geo_topo_zoom_size(350, 0.25), 88);
    CHECK_INT(geo_topo_zoom_size(351, 0.25), 88);
    CHECK_INT(geo_topo_zoom_size(354, 0.25), 88);
    CHECK_INT(geo_topo_zoom_size(250, 0.25), 62);
    CHECK_INT(geo_topo_zoom_size(207, 0.25), 52);
    CHECK_INT(geo_topo_zoom_size(199, 0.25), 50);
}

/* The down-sampled ramp (samples at o·349/87) resized back to 350 is 1.00862·p − 1.5026. */
static void a_ramp_should_come_back_magnified_by_the_up_sampling(void) {
    const size_t Q[3] = {2, 2, 88}, P[3] = {2, 2, 350};
    double u[4 * 88], up[4 * 350];
    for (int k = 0; k < 4; k++)
        for (int o = 0; o < 88; o++) u[k * 88 + o] = o * (349.0 / 87.0);
    uf_error err = {0};
    CHECK_OK(geo_topo_resize_linear(u, Q, P, up, &err), &err);
    double worst = 0;
    for (int p = 3; p < 347; p++) worst = fmax(worst, fabs(up[p] - (1.00862 * p - 1.5026)));
    CHECK(worst < 0.01);
    CHECK(up[0] >= 0 && up[349] <= 349.0); /* clipped to the input's range */
}

/* Dense Gaussian elimination with partial pivoting; A n×n row-major, overwritten. */
static void dense_solve(double *A, double *b, int n) {
    for (int k = 0; k < n; k++) {
        int piv = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > fabs(A[piv * n + k])) piv = i;
        if (piv != k) {
            for (int j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[piv * n + j], A[piv * n + j] = t;
            }
            double t = b[k];
            b[k] = b[piv], b[piv] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            if (f == 0) continue;
            for (int j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (int j = k + 1; j < n; j++) s -= A[k * n + j] * b[j];
        b[k] = s / A[k * n + k];
    }
}

/* The reference's poisson_dist_tform_3D, literally: the padded Kronecker Laplacian, identity
 * rows for the background, b as described, solved densely, cropped, minimum subtracted. */
static void reference_poisson(const uint8_t *Bd, const size_t q[3], const uint8_t *src, double *u) {
    const int G0 = (int)q[0] + 2, G1 = (int)q[1] + 2, G2 = (int)q[2] + 2, n = G0 * G1 * G2;
    double *A = calloc((size_t)n * n, sizeof *A), *b = calloc((size_t)n, sizeof *b);
    uint8_t *mask = malloc((size_t)n);
    for (int a = 0; a < G0; a++)
        for (int i = 0; i < G1; i++)
            for (int c = 0; c < G2; c++) {
                int g = (a * G1 + i) * G2 + c;
                int pad = a == 0 || i == 0 || c == 0 || a == G0 - 1 || i == G1 - 1 || c == G2 - 1;
                mask[g] = pad ? 1 : Bd[((a - 1) * q[1] + (i - 1)) * q[2] + (c - 1)] != 0;
            }
    for (int a = 0; a < G0; a++)
        for (int i = 0; i < G1; i++)
            for (int c = 0; c < G2; c++) {
                int g = (a * G1 + i) * G2 + c;
                if (!mask[g]) {
                    A[(size_t)g * n + g] = 1;
                    continue;
                }
                A[(size_t)g * n + g] = 6;
                if (a > 0) A[(size_t)g * n + g - G1 * G2] = -1;
                if (a < G0 - 1) A[(size_t)g * n + g + G1 * G2] = -1;
                if (i > 0) A[(size_t)g * n + g - G2] = -1;
                if (i < G1 - 1) A[(size_t)g * n + g + G2] = -1;
                if (c > 0) A[(size_t)g * n + g - 1] = -1;
                if (c < G2 - 1) A[(size_t)g * n + g + 1] = -1;
            }
    if (src) { /* pts = argwhere(src), written into the padded grid unshifted */
        for (size_t a = 0; a < q[0]; a++)
            for (size_t i = 0; i < q[1]; i++)
                for (size_t c = 0; c < q[2]; c++)
                    if (src[(a * q[1] + i) * q[2] + c]) b[(a * G1 + i) * G2 + c] = 1;
    } else
        for (int a = 1; a < G0 - 1; a++)
            for (int i = 1; i < G1 - 1; i++)
                for (int c = 1; c < G2 - 1; c++) b[(a * G1 + i) * G2 + c] = mask[(a * G1 + i) * G2 + c];
    dense_solve(A, b, n);
    double lo = INFINITY;
    for (size_t a = 0; a < q[0]; a++)
        for (size_t i = 0; i < q[1]; i++)
            for (size_t c = 0; c < q[2]; c++) {
                double v = b[((a + 1) * G1 + i + 1) * G2 + c + 1];
                u[(a * q[1] + i) * q[2] + c] = v, lo = fmin(lo, v);
            }
    for (size_t e = 0; e < q[0] * q[1] * q[2]; e++) u[e] -= lo;
    free(A), free(b), free(mask);
}

static double compare(const uint8_t *Bd, const size_t q[3], const uint8_t *src, geo_topo_poisson_solver solver,
                      geo_topo_poisson_stats *st) {
    const size_t n = q[0] * q[1] * q[2];
    double *ref = malloc(n * sizeof *ref), *u = malloc(n * sizeof *u);
    reference_poisson(Bd, q, src, ref);
    geo_topo_poisson_opts o;
    o = geo_topo_poisson_opts_default();
    o.solver = solver;
    uf_error err = {0};
    CHECK_OK(geo_topo_poisson_distance(Bd, q, src, &o, u, st, &err), &err);
    double worst = 0;
    for (size_t e = 0; e < n; e++) worst = fmax(worst, fabs(u[e] - ref[e]));
    free(ref), free(u);
    return worst;
}

static void poisson_should_equal_a_dense_solve_of_the_reference_system(void) {
    const size_t q[3] = {6, 7, 5}, n = 6 * 7 * 5;
    uint8_t Bd[6 * 7 * 5], src[6 * 7 * 5];
    pyc_rng r = {17};
    /* a random blob away from the border */
    for (size_t a = 0; a < q[0]; a++)
        for (size_t i = 0; i < q[1]; i++)
            for (size_t c = 0; c < q[2]; c++)
                Bd[(a * q[1] + i) * q[2] + c] = a > 0 && i > 0 && c > 0 && a < 5 && i < 6 && c < 4 && pyc_uniform(&r) < 0.8;
    geo_topo_poisson_stats st;
    CHECK(compare(Bd, q, NULL, GEO_TOPO_POISSON_CHOLMOD, &st) < 1e-8);
    CHECK(!st.pad_layer && st.residual < 1e-13);
    CHECK(compare(Bd, q, NULL, GEO_TOPO_POISSON_CG, &st) < 1e-8);
    CHECK(st.used_cg && st.cg_iterations > 0);
    /* a blob reaching the border: the pad layer is coupled */
    for (size_t e = 0; e < n; e++) Bd[e] = pyc_uniform(&r) < 0.7;
    CHECK(compare(Bd, q, NULL, GEO_TOPO_POISSON_CHOLMOD, &st) < 1e-8);
    CHECK(st.pad_layer);
    CHECK(compare(Bd, q, NULL, GEO_TOPO_POISSON_CG, &st) < 1e-8);
    /* sources: inside, on the low faces (shifted into the pad layer) and on the background */
    memset(src, 0, sizeof src);
    src[(2 * q[1] + 3) * q[2] + 2] = 1;
    src[(0 * q[1] + 3) * q[2] + 1] = 1;
    for (size_t e = 0; e < n; e++)
        if (!Bd[e]) {
            src[e] = 1;
            break;
        }
    CHECK(compare(Bd, q, src, GEO_TOPO_POISSON_CHOLMOD, &st) < 1e-8);
}

static void the_source_offset_fix_should_move_the_sources_by_one_voxel(void) {
    const size_t q[3] = {9, 9, 9}, n = 729;
    uint8_t Bd[729], src[729] = {0}, shifted[729] = {0};
    for (size_t e = 0; e < n; e++) Bd[e] = 1;
    src[(4 * 9 + 4) * 9 + 4] = 1, shifted[(5 * 9 + 5) * 9 + 5] = 1;
    double u1[729], u2[729];
    geo_topo_poisson_opts o;
    o = geo_topo_poisson_opts_default();
    uf_error err = {0};
    CHECK_OK(geo_topo_poisson_distance(Bd, q, shifted, &o, u1, NULL, &err), &err); /* reference: lands on (4,4,4) */
    o.fix_source_offset = 1;
    CHECK_OK(geo_topo_poisson_distance(Bd, q, src, &o, u2, NULL, &err), &err);
    double worst = 0;
    for (size_t e = 0; e < n; e++) worst = fmax(worst, fabs(u1[e] - u2[e]));
    CHECK(worst < 1e-12);
    CHECK(u2[(4 * 9 + 4) * 9 + 4] > u2[(3 * 9 + 4) * 9 + 4]); /* the peak sits at the source */
}

static void a_digital_ball_should_give_the_torsion_maximum(void) {
    const size_t q[3] = {27, 27, 27}, n = 27 * 27 * 27;
    uint8_t *Bd = malloc(n);
    for (int a = 0; a < 27; a++)
        for (int i = 0; i < 27; i++)
            for (int c = 0; c < 27; c++) Bd[(a * 27 + i) * 27 + c] = (a - 13) * (a - 13) + (i - 13) * (i - 13) + (c - 13) * (c - 13) <= 100;
    double *u = malloc(n * sizeof *u), *v = malloc(n * sizeof *v);
    geo_topo_poisson_opts o;
    o = geo_topo_poisson_opts_default();
    geo_topo_poisson_stats st;
    uf_error err = {0};
    CHECK_OK(geo_topo_poisson_distance(Bd, q, NULL, &o, u, &st, &err), &err);
    CHECK_NEAR(st.u_max, 17.70, 0.05);
    CHECK_NEAR(u[(13 * 27 + 13) * 27 + 13], st.u_max, 1e-12);
    int sym = 1, signs = 1;
    for (int a = 0; a < 27; a++)
        for (int i = 0; i < 27; i++)
            for (int c = 0; c < 27; c++) {
                size_t e = (a * 27 + i) * 27 + c, m = ((26 - a) * 27 + i) * 27 + c;
                sym &= fabs(u[e] - u[m]) < 1e-10;
                signs &= Bd[e] ? u[e] > 0 : u[e] == 0;
            }
    CHECK(sym && signs);
    o.solver = GEO_TOPO_POISSON_CG;
    CHECK_OK(geo_topo_poisson_distance(Bd, q, NULL, &o, v, &st, &err), &err);
    double worst = 0;
    for (size_t e = 0; e < n; e++) worst = fmax(worst, fabs(u[e] - v[e]));
    CHECK(worst < 1e-9);
    free(Bd), free(u), free(v);
}

static void resampling_should_equal_scipy_and_skimage(void) {
    if (!pycheck_available("zoom and resize")) return;
    const size_t P[3] = {23, 30, 19}, np = 23 * 30 * 19;
    uint8_t *B = malloc(np), *ref_b = NULL;
    double *u = NULL, *up = malloc(np * sizeof *up), *ref_up = malloc(np * sizeof *ref_up);
    pyc_rng r = {23};
    for (size_t e = 0; e < np; e++) B[e] = pyc_uniform(&r) < 0.5;
    size_t q[3];
    uint8_t *Bd = NULL;
    uf_error err = {0};
    CHECK_OK(geo_topo_downsample_binary(B, P, 4.0, &Bd, q, &err), &err);
    CHECK(q[0] == 6 && q[1] == 8 && q[2] == 5);
    const size_t nq = q[0] * q[1] * q[2];
    u = malloc(nq * sizeof *u), ref_b = malloc(nq);
    for (size_t e = 0; e < nq; e++) u[e] = pyc_uniform(&r) * 10;
    CHECK_OK(geo_topo_resize_linear(u, q, P, up, &err), &err);
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "b.u1", B, np), 0);
    CHECK_INT(pycheck_write(dir, "u.f8", u, nq * sizeof *u), 0);
    const char *script =
        "import skimage.transform as skt\n"
        "b = np.fromfile('b.u1', dtype=np.uint8).reshape(23, 30, 19) > 0\n"
        "d = ndi.zoom(b*255., zoom=[1./4, 1./4, 1./4], order=1)/255. > 0.5\n"
        "d.astype(np.uint8).tofile('d.u1')\n"
        "u = np.fromfile('u.f8').reshape(d.shape)\n"
        "skt.resize(u, b.shape, order=1, preserve_range=True).astype(np.float64).tofile('up.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "d.u1", ref_b, nq), 0);
    CHECK_INT(pycheck_read(dir, "up.f8", ref_up, np * sizeof *ref_up), 0);
    CHECK(!memcmp(Bd, ref_b, nq));
    double worst = 0;
    for (size_t e = 0; e < np; e++) worst = fmax(worst, fabs(up[e] - ref_up[e]));
    CHECK(worst < 1e-13);
    pycheck_done(dir);
    free(B), free(Bd), free(u), free(up), free(ref_up), free(ref_b);
}

int main(void) {
    UF_RUN(zoom_sizes_should_round_half_to_even);
    UF_RUN(a_ramp_should_come_back_magnified_by_the_up_sampling);
    UF_RUN(poisson_should_equal_a_dense_solve_of_the_reference_system);
    UF_RUN(the_source_offset_fix_should_move_the_sources_by_one_voxel);
    UF_RUN(a_digital_ball_should_give_the_torsion_maximum);
    UF_RUN(resampling_should_equal_scipy_and_skimage);
    return uf_test_done();
}
