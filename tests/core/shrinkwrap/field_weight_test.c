/* tests/core/shrinkwrap/field_weight_test.c: the shrinkwrap's curvature weighting — the weighted
 * field on a ball's SDF: the whole chain against a numpy transcription of the reference
 * (np.gradient, the divergence, _normalize99), weights in [0, 1], directions unchanged.
 * The percentile it uses is tested in tests/core/base/percentile_test.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/shrinkwrap/field_weight.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static void a_ball_field_should_be_weighted_as_the_reference(void) {
    enum { X = 30, Y = 27, Z = 25 };
    size_t d[3] = {X, Y, Z}, n = (size_t)X * Y * Z;
    double *sdf = malloc(sizeof *sdf * n), *f = malloc(sizeof *f * 3 * n), *f0 = malloc(sizeof *f0 * 3 * n);
    for (int i = 0; i < X; i++)
        for (int j = 0; j < Y; j++)
            for (int k = 0; k < Z; k++) {
                size_t v = ((size_t)i * Y + j) * Z + k;
                double x = i - 14.3, y = j - 12.9, z = k - 11.6, rr = sqrt(x * x + y * y + z * z);
                sdf[v] = 9 - rr; /* increases inward, as the reference's */
                double u[3] = {x + 0.3, y - 0.2, z + 0.1}, s = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
                for (int c = 0; c < 3; c++) f0[3 * v + c] = f[3 * v + c] = u[c] / s;
            }
    uf_error err = {0};
    CHECK_OK(geo_curvature_weight_field(sdf, d, f, &err), &err);
    int bad = 0;
    for (size_t v = 0; v < n; v++) {
        double w = f[3 * v] / f0[3 * v];
        if (!(w >= 0 && w <= 1)) bad++;
        for (int c = 1; c < 3; c++)
            if (fabs(f[3 * v + c] - w * f0[3 * v + c]) > 1e-15) bad++;
    }
    CHECK_INT(bad, 0);
    if (pycheck_available("the curvature weighting")) {
        char *dir = pycheck_dir();
        CHECK(!pycheck_write(dir, "sdf.bin", sdf, sizeof *sdf * n));
        CHECK(!pycheck_write(dir, "f0.bin", f0, sizeof *f0 * 3 * n));
        CHECK(!pycheck_run(dir, "sdf = np.fromfile('sdf.bin').reshape(30, 27, 25)\n"
                                "f = np.fromfile('f0.bin').reshape(30, 27, 25, 3).transpose(3, 0, 1, 2)\n"
                                "g = np.array(np.gradient(sdf))\n"
                                "g = g / (np.linalg.norm(g, axis=0)[None, ...] + 1e-20)\n"
                                "H = -.5 * np.add.reduce([np.gradient(g[i], axis=i) for i in range(3)])\n"
                                "X = np.abs(H)\n"
                                "w = np.interp(X, (np.percentile(X, 0.01), np.percentile(X, 99.99)), (0, 1))\n"
                                "(f * w[None, ...]).transpose(1, 2, 3, 0).tofile('f.bin')\n"));
        double *py = malloc(sizeof *py * 3 * n);
        CHECK(!pycheck_read(dir, "f.bin", py, sizeof *py * 3 * n));
        double worst = 0;
        for (size_t i = 0; i < 3 * n; i++) worst = fmax(worst, fabs(py[i] - f[i]));
        CHECK(worst < 1e-12);
        free(py);
        pycheck_done(dir);
    }
    free(sdf), free(f), free(f0);
}

int main(void) {
    UF_RUN(a_ball_field_should_be_weighted_as_the_reference);
    return uf_test_done();
}
