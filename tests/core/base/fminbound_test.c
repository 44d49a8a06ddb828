/* tests/core/base/fminbound_test.c: the bounded Brent minimiser on a wiggly parabola. */
#include "stages/core/base/fminbound.h"

#include <math.h>

#include "tests/test.h"

static double wiggle(double x, void *ctx) {
    (void)ctx;
    return (x - 1.3) * (x - 1.3) + 0.1 * sin(5 * x);
}

static void fminbound_should_find_a_parabola_minimum(void) {
    int n = 0;
    double x = geo_fminbound(wiggle, NULL, 0.1, 5, 1e-5, 500, &n);
    /* f'(x) = 2(x − 1.3) + 0.5 cos 5x = 0 near 1.3 */
    CHECK_NEAR(2 * (x - 1.3) + 0.5 * cos(5 * x), 0, 1e-4);
    CHECK(n > 3 && n < 50);
}

int main(void) {
    UF_RUN(fminbound_should_find_a_parabola_minimum);
    return uf_test_done();
}
