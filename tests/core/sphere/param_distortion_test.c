/* tests/core/sphere/param_distortion_test.c: the parameterisation distortion measures
 * (stages/core/sphere/param_distortion.h): identity and similarity give the ideal values, an
 * analytic axis stretch gives its singular values, and random meshes agree with a numpy
 * transcription of the reference's formulas (homogeneous 3×3 solve, eigh, arccos). */
#include "stages/core/sphere/param_distortion.h"

#include "tests/core/pycheck.h"
#include "tests/core/sphere_fixtures.h"

static void a_mesh_against_itself_and_a_similar_copy_is_undistorted(void) {
    double *V; int32_t *F; int nv, nf;
    sf_ellipsoid(2, 2, 1, 0.7, &V, &nv, &F, &nf);
    double *W = malloc(sizeof *W * 3 * nv), c = cos(0.3), s = sin(0.3);
    for (int i = 0; i < nv; i++) { /* rotate about z, scale 3.5, shift */
        double x = V[3 * i], y = V[3 * i + 1], z = V[3 * i + 2];
        W[3 * i] = 3.5 * (c * x - s * y) + 1, W[3 * i + 1] = 3.5 * (s * x + c * y) - 2, W[3 * i + 2] = 3.5 * z + 4;
    }
    geo_param_distortion d;
    uf_error err = {0};
    CHECK_OK(geo_param_distortion_measure(V, W, nv, F, nf, 1, 1, &d, &err), &err);
    CHECK_NEAR(d.mean_stretch, 1, 1e-9);
    CHECK_NEAR(d.mean_area_distortion, 1, 1e-12);
    CHECK_NEAR(d.mean_mips, 2, 1e-9);
    CHECK(d.max_abs_angle_distortion < 1e-5);
    for (int f = 0; f < nf; f++) {
        CHECK_NEAR(d.sigma1[f], 3.5, 1e-9);
        CHECK_NEAR(d.sigma2[f], 3.5, 1e-9);
    }
    geo_param_distortion_free(&d);
    free(W), free(V), free(F);
}

/* a flat triangle stretched by 2 along x: σ = (2, 1) whatever its orientation in the plane */
static void an_axis_stretch_has_its_analytic_singular_values(void) {
    const double V[] = {0, 0, 0, 1, 0.2, 0, 0.3, 1.1, 0, 0.9, 0.8, 0}, W[] = {0, 0, 0, 2, 0.2, 0, 0.6, 1.1, 0, 1.8, 0.8, 0};
    const int32_t F[] = {0, 1, 2, 1, 3, 2};
    geo_param_distortion d;
    uf_error err = {0};
    CHECK_OK(geo_param_distortion_measure(V, W, 4, F, 2, 1, 0, &d, &err), &err);
    for (int f = 0; f < 2; f++) {
        CHECK_NEAR(d.sigma1[f], 2, 1e-12);
        CHECK_NEAR(d.sigma2[f], 1, 1e-12);
        CHECK_NEAR(d.stretch[f], 2, 1e-12);
        CHECK_NEAR(d.mips[f], 2.5, 1e-12);
        CHECK_NEAR(d.area_mips[f], 2.5 * 2.5, 1e-12);
        CHECK_NEAR(d.mips_plus[f], 4, 1e-12);
        CHECK_NEAR(d.area_distortion[f], 1, 1e-12); /* both faces double: fractions equal */
    }
    CHECK_NEAR(d.mean_stretch, 2, 1e-12);
    geo_param_distortion_free(&d);
}

static const char *script =
    "n, m = 60, 100\n"
    "V1 = np.fromfile('v1.bin').reshape(n, 3); V2 = np.fromfile('v2.bin').reshape(n, 3)\n"
    "F = np.fromfile('f.bin', dtype=np.int32).reshape(m, 3)\n"
    "def flat(P):\n"
    "    T = P[F]; A = T[:, 1] - T[:, 0]; B = T[:, 2] - T[:, 0]; la = np.linalg.norm(A, axis=1)\n"
    "    p1 = np.stack([la, 0 * la], 1); p2 = np.stack([np.sum(A * B, 1), np.linalg.norm(np.cross(A, B), axis=1)], 1) / la[:, None]\n"
    "    X = np.stack([0 * p1, p1, p2], 1)\n"
    "    return np.concatenate([X, np.ones((m, 3, 1))], -1).transpose(0, 2, 1)\n"
    "def area(P):\n"
    "    T = P[F]; return 0.5 * np.linalg.norm(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]), axis=1)\n"
    "def jac(P1, P2):\n"
    "    J = np.matmul(flat(P2), np.linalg.inv(flat(P1)))[:, :2, :2]\n"
    "    ev = np.linalg.eigh(np.matmul(J.transpose(0, 2, 1), J))[0]\n"
    "    return np.sqrt(ev.max(1)), np.sqrt(ev.min(1))\n"
    "s1, s2 = jac(V1, V2)\n"
    "a1, a2 = area(V1), area(V2)\n"
    "qc = np.sqrt(s1**2 / s2**2); meanqc = np.nansum(a1 * qc / a1.sum())\n"
    "ad = (a1 / a1.sum()) / (a2 / a2.sum())\n"
    "t1, t2 = jac(V1 / a1.sum(), V2 / a2.sum())\n"
    "mips = t1 / t2 + t2 / t1; amips = mips * (t1 * t2 + 1 / (t1 * t2)) ** 1.5; mp = t1 / t2 + t1 * t2\n"
    "def ang(P):\n"
    "    T = P[F]; out = []\n"
    "    for k in range(3):\n"
    "        a = T[:, (k + 1) % 3] - T[:, k]; b = T[:, (k + 2) % 3] - T[:, k]\n"
    "        out.append(np.arccos(np.sum(a * b, 1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))))\n"
    "    return np.stack(out, 1)\n"
    "angd = (ang(V2) - ang(V1)) * 180 / np.pi\n"
    "np.concatenate([s1, s2, qc, ad, mips, amips, mp, angd.ravel(), [meanqc, np.nanmean(ad), np.nansum(a1 * mips / a1.sum())]]).tofile('out.bin')\n";

static void random_meshes_agree_with_a_numpy_transcription_of_the_reference(void) {
    if (!pycheck_available("param distortion")) return;
    enum { n = 60, m = 100 };
    static double V1[3 * n], V2[3 * n], out[10 * m + 3];
    static int32_t F[3 * m];
    pyc_rng r = {42};
    for (int k = 0; k < 3 * n; k++) V1[k] = pyc_uniform(&r), V2[k] = pyc_uniform(&r) * 2 - 0.5;
    for (int f = 0; f < m; f++) {
        int a = (int)(pyc_uniform(&r) * n), b, c;
        do b = (int)(pyc_uniform(&r) * n); while (b == a);
        do c = (int)(pyc_uniform(&r) * n); while (c == a || c == b);
        F[3 * f] = a, F[3 * f + 1] = b, F[3 * f + 2] = c;
    }
    char *dir = pycheck_dir();
    CHECK(!pycheck_write(dir, "v1.bin", V1, sizeof V1) && !pycheck_write(dir, "v2.bin", V2, sizeof V2) &&
          !pycheck_write(dir, "f.bin", F, sizeof F));
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK(!pycheck_read(dir, "out.bin", out, sizeof out));
    pycheck_done(dir);
    geo_param_distortion d;
    uf_error err = {0};
    CHECK_OK(geo_param_distortion_measure(V1, V2, n, F, m, 1.5, 1, &d, &err), &err);
    const double *mine[7] = {d.sigma1, d.sigma2, d.stretch, d.area_distortion, d.mips, d.area_mips, d.mips_plus};
    for (int q = 0; q < 7; q++)
        for (int f = 0; f < m; f++) CHECK_NEAR(mine[q][f], out[q * m + f], 1e-7 * fmax(1, fabs(out[q * m + f])));
    for (int k = 0; k < 3 * m; k++) CHECK_NEAR(d.angle_distortion[k], out[7 * m + k], 1e-7);
    CHECK_NEAR(d.mean_stretch, out[10 * m], 1e-9 * out[10 * m]);
    CHECK_NEAR(d.mean_area_distortion, out[10 * m + 1], 1e-9 * out[10 * m + 1]);
    CHECK_NEAR(d.mean_mips, out[10 * m + 2], 1e-9 * out[10 * m + 2]);
    geo_param_distortion_free(&d);
}

int main(void) {
    UF_RUN(a_mesh_against_itself_and_a_similar_copy_is_undistorted);
    UF_RUN(an_axis_stretch_has_its_analytic_singular_values);
    UF_RUN(random_meshes_agree_with_a_numpy_transcription_of_the_reference);
    return uf_test_done();
}
