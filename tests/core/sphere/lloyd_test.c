/* tests/core/sphere/lloyd_test.c: Lloyd relaxation on a sphere (stages/core/sphere/lloyd.h):
 * it spreads jittered vertices (the spread of triangle areas drops), keeps every vertex on the
 * sphere of the given radius and the surface centred, leaves the regular icosahedron where it
 * is, and refuses bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/sphere/lloyd.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

/* Coefficient of variation (std / mean) of the triangle areas. */
static double area_spread(const double *V, const int32_t *F, int nf) {
    double s = 0, s2 = 0;
    for (int f = 0; f < nf; f++) {
        const double *a = V + 3 * F[3 * f], *b = V + 3 * F[3 * f + 1], *c = V + 3 * F[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        double A = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        s += A, s2 += A * A;
    }
    double m = s / nf;
    return sqrt(fmax(s2 / nf - m * m, 0)) / m;
}

/* Moves every vertex by up to `amp` (relative) in a deterministic pseudo-random direction, then
 * back onto the sphere of radius R. */
static void jitter(double *V, int nv, double R, double amp) {
    unsigned long long x = 88172645463325252ull;
    for (int i = 0; i < nv; i++) {
        double *p = V + 3 * i, r = 0;
        for (int d = 0; d < 3; d++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            p[d] += R * amp * ((double)(x % 2001) / 1000.0 - 1.0);
        }
        for (int d = 0; d < 3; d++) r += p[d] * p[d];
        for (int d = 0; d < 3; d++) p[d] *= R / sqrt(r);
    }
}

static void max_radius_error_and_centre(const double *V, int nv, double R, double *rerr, double *centre) {
    double c[3] = {0, 0, 0};
    *rerr = 0;
    for (int i = 0; i < nv; i++) {
        const double *p = V + 3 * i;
        *rerr = fmax(*rerr, fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - R));
        for (int d = 0; d < 3; d++) c[d] += p[d] / nv;
    }
    *centre = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

static void relaxation_should_spread_jittered_vertices_on_the_sphere(void) {
    double *V;
    int32_t *F;
    int nv, nf;
    const double R = 2.5, origin[3] = {0, 0, 0};
    make_icosphere(3, R, origin, &V, &nv, &F, &nf);
    jitter(V, nv, R, 0.04);
    double before = area_spread(V, F, nf), rerr, centre0;
    max_radius_error_and_centre(V, nv, R, &rerr, &centre0);
    uf_error err = {0};
    CHECK_OK(geo_sphere_lloyd_relax(V, nv, F, nf, 10, 1.0, R, &err), &err);
    double after = area_spread(V, F, nf), centre;
    max_radius_error_and_centre(V, nv, R, &rerr, &centre);
    fprintf(stderr, "area spread %.4f -> %.4f, vertex mean %.2e -> %.2e\n", before, after, centre0, centre);
    CHECK(after < 0.6 * before);
    CHECK(rerr < 1e-12);
    CHECK(centre <= centre0 + 1e-3 * R);
    /* more rounds spread further, and a half step (omega 0.5) less than a full one */
    free(V), free(F);
    make_icosphere(3, R, origin, &V, &nv, &F, &nf);
    jitter(V, nv, R, 0.04);
    double *W = malloc((size_t)nv * 3 * sizeof *W);
    memcpy(W, V, (size_t)nv * 3 * sizeof *W);
    CHECK_OK(geo_sphere_lloyd_relax(V, nv, F, nf, 1, 1.0, R, &err), &err);
    CHECK_OK(geo_sphere_lloyd_relax(W, nv, F, nf, 1, 0.5, R, &err), &err);
    CHECK(area_spread(V, F, nf) < area_spread(W, F, nf));
    CHECK(area_spread(W, F, nf) < before);
    free(V), free(F), free(W);
}

static void the_regular_icosahedron_should_be_a_fixed_point(void) {
    double *V;
    int32_t *F;
    int nv, nf;
    const double origin[3] = {0, 0, 0};
    make_icosphere(0, 1.0, origin, &V, &nv, &F, &nf);
    double *V0 = malloc((size_t)nv * 3 * sizeof *V0);
    memcpy(V0, V, (size_t)nv * 3 * sizeof *V0);
    uf_error err = {0};
    CHECK_OK(geo_sphere_lloyd_relax(V, nv, F, nf, 5, 1.0, 1.0, &err), &err);
    double d = 0;
    for (int k = 0; k < 3 * nv; k++) d = fmax(d, fabs(V[k] - V0[k]));
    CHECK(d < 1e-12);
    free(V), free(F), free(V0);
}

static void bad_input_should_be_refused(void) {
    double V[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int32_t F[3] = {0, 1, 3};
    uf_error err = {0};
    CHECK_INT(geo_sphere_lloyd_relax(V, 3, F, 1, 1, 1.0, 1.0, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "out of range") != NULL);
    int32_t G[3] = {0, 1, 2};
    uf_error_clear(&err);
    CHECK_INT(geo_sphere_lloyd_relax(V, 3, G, 1, 1, NAN, 1.0, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_INT(geo_sphere_lloyd_relax(V, 3, G, 1, 1, 1.0, 0.0, &err), UF_EINVAL);
    uf_error_clear(&err);
    CHECK_OK(geo_sphere_lloyd_relax(V, 3, G, 1, 0, 1.0, 1.0, &err), &err); /* no rounds: nothing to do */
    CHECK(V[0] == 1 && V[4] == 1 && V[8] == 1);
}

int main(void) {
    UF_RUN(relaxation_should_spread_jittered_vertices_on_the_sphere);
    UF_RUN(the_regular_icosahedron_should_be_a_fixed_point);
    UF_RUN(bad_input_should_be_refused);
    return uf_test_done();
}
