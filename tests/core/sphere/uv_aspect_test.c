/* tests/core/sphere/uv_aspect_test.c: the Beltrami aspect ratio — the skimage resize and the
 * whole search against scipy/skimage (via /usr/bin/python3), and the analytic optimum of a
 * plane map.  Its minimiser is tested in tests/core/base/fminbound_test.c. */
#include "stages/core/sphere/uv_aspect.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stages/core/sphere/uv_map.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

/* A plane map S(i, j) = (a·j, b·i, 0) resized to width w has μ = 0 when the resized
 * column step a·n/w equals the row step b, i.e. at h = w/M = a·n/(b·M). */
static void a_plane_map_should_be_optimal_at_its_true_aspect(void) {
    const int M = 40, n = 80;
    double *S = malloc(sizeof *S * 3 * M * n);
    for (int i = 0; i < M; i++)
        for (int j = 0; j < n; j++) {
            double *p = S + 3 * (i * n + j);
            p[0] = 0.7 * j, p[1] = 1.0 * i, p[2] = 0;
        }
    double h;
    uf_error err = {0};
    CHECK_OK(geo_uv_beltrami_opt(S, M, n, 0.1, 5, &h, NULL, &err), &err);
    CHECK_NEAR((int)(h * M), 0.7 * n, 1.0);
    free(S);
}

static void the_search_should_match_scipy_and_skimage(void) {
    if (!pycheck_available("beltrami aspect ratio")) return;
    /* a smooth non-trivial map: an ellipsoid's equirectangular map, 32 × 64 */
    const int M = 32, n = 64, w = 41;
    double *g = malloc(sizeof *g * 3 * M * n), *S = malloc(sizeof *S * 3 * M * n), *R = malloc(sizeof *R * 3 * M * w);
    geo_uv_grid(M, n, g);
    for (int k = 0; k < M * n; k++) S[3 * k] = 2.0 * g[3 * k], S[3 * k + 1] = g[3 * k + 1], S[3 * k + 2] = 1.3 * g[3 * k + 2];
    geo_uv_resize_width(S, M, n, w, R);
    double score = geo_uv_beltrami_score(R, M, w), h;
    int evals = 0;
    uf_error err = {0};
    CHECK_OK(geo_uv_beltrami_opt(S, M, n, 0.1, 5, &h, &evals, &err), &err);
    char *dir = pycheck_dir();
    pycheck_write(dir, "S.bin", S, sizeof *S * 3 * M * n);
    char script[2000];
    snprintf(script, sizeof script,
             "import skimage.transform as sk, scipy.optimize as so\n"
             "M, n = %d, %d\n"
             "S = np.fromfile('S.bin').reshape(M, n, 3)\n"
             "def rs(w): return np.array([sk.resize(S[..., c], (M, w), preserve_range=True) for c in range(3)]).transpose(1, 2, 0)\n"
             "def score(X):\n"
             "    du = np.gradient(X, axis=0); dv = np.gradient(X, axis=1)\n"
             "    E = (du**2).sum(-1); G = (dv**2).sum(-1); F = (du*dv).sum(-1)\n"
             "    mu = (E - G + 2j*F) / ((E + G + 2.*np.sqrt(E*G - F**2)) + 1e-12)\n"
             "    return np.nanmean(np.abs(mu)**2)\n"
             "R = rs(%d)\n"
             "xo, fv, ierr, nf = so.fminbound(lambda h: score(rs(int(h*M))), 0.1, 5, full_output=True)\n"
             "np.concatenate([R.ravel(), [score(R), xo, nf]]).tofile('out.bin')\n",
             M, n, w);
    int rc = pycheck_run(dir, script);
    CHECK_INT(rc, 0);
    size_t nr = (size_t)3 * M * w + 3;
    double *out = malloc(sizeof *out * nr);
    if (!rc && !pycheck_read(dir, "out.bin", out, sizeof *out * nr)) {
        double m = 0;
        for (size_t k = 0; k + 3 < nr; k++) m = fmax(m, fabs(out[k] - R[k]));
        printf("  resize max |diff| %.3g; score %.15g vs %.15g; h_opt %.12f vs %.12f (%d vs %.0f evaluations)\n", m,
               score, out[nr - 3], h, out[nr - 2], evals, out[nr - 1]);
        CHECK(m < 1e-12);
        CHECK_NEAR(score, out[nr - 3], 1e-12);
        CHECK_NEAR(h, out[nr - 2], 1e-9);
        CHECK_INT(evals, (int)out[nr - 1]);
    }
    free(out);
    pycheck_done(dir);
    free(g), free(S), free(R);
}

int main(void) {
    UF_RUN(a_plane_map_should_be_optimal_at_its_true_aspect);
    UF_RUN(the_search_should_match_scipy_and_skimage);
    return uf_test_done();
}
