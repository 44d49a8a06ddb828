/* tests/core/base/percentile_test.c: numpy's linear percentile, by hand and against numpy itself
 * (many ties). */
#include "stages/core/base/percentile.h"

#include <math.h>
#include <stdlib.h>

#include "tests/core/pycheck.h"
#include "tests/test.h"

static void percentile_should_interpolate_linearly_between_order_statistics(void) {
    double x[] = {5, 1, 4, 2, 3}, p = 0;
    uf_error err = {0};
    CHECK_OK(geo_percentile(x, 5, 50, &p, &err), &err);
    CHECK_NEAR(p, 3, 0);
    CHECK_OK(geo_percentile(x, 5, 10, &p, &err), &err); /* q = 0.4 between 1 and 2 */
    CHECK_NEAR(p, 1.4, 1e-15);
    CHECK_OK(geo_percentile(x, 5, 100, &p, &err), &err);
    CHECK_NEAR(p, 5, 0);
    CHECK_OK(geo_percentile(x, 5, 0, &p, &err), &err);
    CHECK_NEAR(p, 1, 0);
    CHECK_NEAR(x[0], 5, 0); /* the input is not reordered */
    double one = 7;
    CHECK_OK(geo_percentile(&one, 1, 99.99, &p, &err), &err);
    CHECK_NEAR(p, 7, 0);
}

static void percentile_should_match_numpy_with_ties(void) {
    if (!pycheck_available("numpy.percentile")) return;
    enum { N = 100003 };
    double *x = malloc(sizeof *x * N);
    pyc_rng r = {42};
    for (int i = 0; i < N; i++) x[i] = floor(pyc_uniform(&r) * 1000) / 7; /* many ties */
    char *dir = pycheck_dir();
    CHECK(!pycheck_write(dir, "x.bin", x, sizeof *x * N));
    CHECK(!pycheck_run(dir, "x = np.fromfile('x.bin')\n"
                            "np.array([np.percentile(x, p) for p in (0.01, 12.5, 50, 99.99)]).tofile('p.bin')\n"));
    double py[4], ps[4] = {0.01, 12.5, 50, 99.99};
    CHECK(!pycheck_read(dir, "p.bin", py, sizeof py));
    for (int k = 0; k < 4; k++) {
        double c = 0;
        uf_error err = {0};
        CHECK_OK(geo_percentile(x, N, ps[k], &c, &err), &err);
        CHECK_NEAR(c, py[k], 1e-12 * fabs(py[k]));
    }
    pycheck_done(dir);
    free(x);
}

int main(void) {
    UF_RUN(percentile_should_interpolate_linearly_between_order_statistics);
    UF_RUN(percentile_should_match_numpy_with_ties);
    return uf_test_done();
}
