/* tests/core/plot/curve_plot_test.c: the convergence figure — an SVG with the same bytes when
 * drawn twice in one process, labels present, NaN samples skipped; re-rendering the SVG's
 * embedded numbers gives exactly the PNG drawn directly; a foreign SVG is rejected. */
#include "stages/core/plot/curve_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/test.h"

static void svg_is_deterministic_and_png_round_trips(void) {
    double x[30], y[30], marks[2] = {6, 20};
    for (int k = 0; k < 30; k++) x[k] = k + 1, y[k] = 1e-3 * exp(-k / 5.0);
    y[12] = NAN;
    geo_curve_plot p = {x, y, 30, marks, 2, 0, 30, "Iteration Number", "Abs. Gaussian Curvature", 360, 360};
    char *dir = uf_test_tmpdir(), a[4096], b[4096], pa[4096], pb[4096];
    snprintf(a, sizeof a, "%s/a.svg", dir), snprintf(b, sizeof b, "%s/b.svg", dir);
    snprintf(pa, sizeof pa, "%s/a.png", dir), snprintf(pb, sizeof pb, "%s/b.png", dir);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_curve_plot_svg(a, &p, &err), &err);
    CHECK_OK(geo_curve_plot_svg(b, &p, &err), &err);
    size_t na, nb;
    char *sa = uf_test_read_file(a, &na), *sb = uf_test_read_file(b, &nb);
    CHECK(sa && sb && na > 1000 && na == nb && !memcmp(sa, sb, na));
    CHECK(sa && strstr(sa, "<svg") && strstr(sa, "unwrapflow-curve-plot"));
    CHECK_OK(geo_curve_plot_png(pa, &p, 2.0, &err), &err);
    CHECK_OK(geo_curve_plot_svg_to_png(a, pb, 2.0, &err), &err);
    char *qa = uf_test_read_file(pa, &na), *qb = uf_test_read_file(pb, &nb);
    CHECK(qa && qb && na > 1000 && na == nb && !memcmp(qa, qb, na));
    CHECK(qa && !memcmp(qa, "\x89PNG", 4));
    free(sa), free(sb), free(qa), free(qb);
    FILE *f = fopen(b, "w");
    fputs("<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n", f);
    fclose(f);
    CHECK(geo_curve_plot_svg_to_png(b, pb, 1.0, &err) == UF_EINVAL);
    remove(a), remove(b), remove(pa), remove(pb), rmdir(dir);
    free(dir);
}

/* Degenerate curves (issue 16: a tetrahedron's cMCF curve is constant up to round-off, and the
 * tick loop never advanced): each gives a plot, at once, with a bounded number of ticks. */
static void degenerate_ranges_give_a_plot(void) {
    enum { N = 12 };
    double x[N], flat[N], zero[N], inf[N], nan_[N], huge[N], tiny[N];
    for (int k = 0; k < N; k++) {
        x[k] = k;
        flat[k] = 1.0 + (k % 3) * 2.220446049250313e-16; /* 1 and its next doubles */
        zero[k] = 0, inf[k] = k == 4 ? INFINITY : k == 7 ? -INFINITY : 2.0 + k;
        nan_[k] = NAN, huge[k] = k % 2 ? 1e300 : -1e300, tiny[k] = 4.9e-324 * (k % 2);
    }
    const double *ys[] = {flat, zero, inf, nan_, huge, tiny};
    const double xlim[][2] = {{0, N}, {5, 5}, {1e20, 1e20 + 1}, {0, INFINITY}, {NAN, NAN}};
    char *dir = uf_test_tmpdir(), path[4096], png[4096];
    snprintf(path, sizeof path, "%s/d.svg", dir), snprintf(png, sizeof png, "%s/d.png", dir);
    double mark = 3;
    for (size_t i = 0; i < sizeof ys / sizeof ys[0]; i++)
        for (size_t j = 0; j < sizeof xlim / sizeof xlim[0]; j++) {
            geo_curve_plot p = {x, ys[i], N, &mark, 1, xlim[j][0], xlim[j][1], "x", "y", 360, 360};
            uf_error err;
            uf_error_clear(&err);
            CHECK_OK(geo_curve_plot_svg(path, &p, &err), &err);
            CHECK_OK(geo_curve_plot_png(png, &p, 1.0, &err), &err);
            size_t n;
            char *s = uf_test_read_file(path, &n);
            int ticks = 0; /* text glyph runs: at most two axes of 64 ticks plus two labels */
            for (const char *q = s; q && (q = strstr(q, "<g style=\"fill:rgb(0%,0%,0%)")); q++) ticks++;
            CHECK(s && n > 500 && ticks <= 130);
            if (ticks > 130) fprintf(stderr, "curve %zu, x limits %zu: %d text runs\n", i, j, ticks);
            free(s);
        }
    remove(path), remove(png), rmdir(dir);
    free(dir);
}

int main(void) {
    UF_RUN(svg_is_deterministic_and_png_round_trips);
    UF_RUN(degenerate_ranges_give_a_plot);
    return uf_test_done();
}
