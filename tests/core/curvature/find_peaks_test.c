/* tests/core/curvature/find_peaks_test.c: scipy.signal.find_peaks semantics on hand cases (plateaus,
 * edges, height and distance), against scipy itself on random curves with many ties (when
 * /usr/bin/python3 has scipy), and the cutoff search on the reference's documented curves
 * and on the oracle's Gaussian-curvature curves. */
#include "stages/core/curvature/find_peaks.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "tests/core/cmcf_oracle.h"
#include "tests/test.h"

static int peaks_of(const double *x, int n, double h, double d, int *p) {
    int np = -1;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_find_peaks(x, n, h, d, p, &np, &err), &err);
    return np;
}

static void plateau_peak_is_reported_at_its_middle_rounded_down(void) {
    double x[] = {0, 1, 2, 2, 2, 2, 1, 0, 3, 3, 0};
    int p[8], np = peaks_of(x, 11, -INFINITY, 1, p);
    CHECK_INT(np, 2);
    CHECK_INT(p[0], 3); /* plateau 2..5 → ⌊7/2⌋ */
    CHECK_INT(p[1], 8); /* plateau 8..9 → 8 */
}

static void edges_and_plateaus_running_into_the_end_are_never_peaks(void) {
    double a[] = {5, 1, 0, 1, 5};
    int p[8];
    CHECK_INT(peaks_of(a, 5, -INFINITY, 1, p), 0);
    double b[] = {0, 1, 2, 2, 2};
    CHECK_INT(peaks_of(b, 5, -INFINITY, 1, p), 0);
    double c[] = {2, 2, 1, 0};
    CHECK_INT(peaks_of(c, 4, -INFINITY, 1, p), 0);
    double ramp[20], flat[20];
    for (int i = 0; i < 20; i++) ramp[i] = i, flat[i] = 1;
    CHECK_INT(peaks_of(ramp, 20, -INFINITY, 1, p), 0);
    CHECK_INT(peaks_of(flat, 20, -INFINITY, 1, p), 0);
}

static void height_is_inclusive_and_distance_keeps_the_highest(void) {
    double x[] = {0, 3, 0, 5, 0, 4, 0, 1, 0};
    int p[8], np = peaks_of(x, 9, 3, 1, p);
    CHECK_INT(np, 3); /* 1 (=3, inclusive), 3, 5 */
    np = peaks_of(x, 9, -INFINITY, 3, p);
    CHECK_INT(np, 2); /* 5 wins, removes 1 and... 3 removes 1 and 5 (|Δ| = 2 < 3); 7 stays */
    CHECK_INT(p[0], 3);
    CHECK_INT(p[1], 7);
    np = peaks_of(x, 9, -INFINITY, 2.5, p); /* ⌈2.5⌉ = 3 */
    CHECK_INT(np, 2);
    double t[] = {0, 2, 0, 2, 0}; /* a tie: the later index is visited first */
    np = peaks_of(t, 5, -INFINITY, 3, p);
    CHECK_INT(np, 1);
    CHECK_INT(p[0], 3);
    uf_error err;
    uf_error_clear(&err);
    CHECK(geo_find_peaks(t, 5, 0, 0.5, p, &np, &err) == UF_EINVAL);
}

/* 40 random curves with values in {0,1,2,3} (many plateaus and ties), all sent to one
 * python process; scipy's answers come back one line per curve */
static void random_curves_agree_with_scipy(void) {
    char *dir = uf_test_tmpdir(), script[1024];
    snprintf(script, sizeof script, "%s/peaks.py", dir);
    FILE *fp = fopen(script, "w");
    if (!fp) {
        free(dir);
        CHECK(0);
        return;
    }
    fprintf(fp, "import scipy.signal as s\ncases = [\n");
    double x[40][64], h[40], d[40];
    int n[40];
    unsigned seed = 12345;
    for (int t = 0; t < 40; t++) {
        n[t] = 5 + t, h[t] = t % 3 ? 1 : 2, d[t] = 1 + t % 4;
        fprintf(fp, "([");
        for (int i = 0; i < n[t]; i++) {
            seed = seed * 1103515245u + 12345u;
            x[t][i] = (double)((seed >> 16) % 4);
            fprintf(fp, "%g,", x[t][i]);
        }
        fprintf(fp, "], %g, %g),\n", h[t], d[t]);
    }
    fprintf(fp, "]\nfor v, h, d in cases: print(len(s.find_peaks(v, height=h, distance=d)[0]), "
                "*s.find_peaks(v, height=h, distance=d)[0])\n");
    fclose(fp);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s 2>/dev/null", script);
    fp = popen(cmd, "r");
    char line[1024];
    int t = 0;
    while (fp && t < 40 && fgets(line, sizeof line, fp)) {
        char *q = line, *e;
        int nr = (int)strtol(q, &e, 10), ref[64];
        q = e;
        for (int k = 0; k < nr && k < 64; k++) ref[k] = (int)strtol(q, &e, 10), q = e;
        int p[64], np = peaks_of(x[t], n[t], h[t], d[t], p);
        CHECK_INT(np, nr);
        for (int k = 0; k < np && k < nr; k++) CHECK_INT(p[k], ref[k]);
        t++;
    }
    if (fp) pclose(fp);
    remove(script);
    rmdir(dir);
    free(dir);
    if (t == 0) uf_test_skip("/usr/bin/python3 with scipy not available");
    else CHECK_INT(t, 40);
}

static void moving_average_pads_by_numpy_reflect(void) {
    double x[] = {1, 2, 3, 4, 5}, m[5];
    uf_error err;
    uf_error_clear(&err);
    /* winsize 7: padded 4 3 2 | 1 2 3 4 5 | 4 3 2; window 0 = 4 3 2 1 2 3 4 */
    CHECK_OK(geo_moving_average_reflect(x, 5, 7, GEO_AVG_NANMEAN, m, &err), &err);
    CHECK_NEAR(m[0], 19.0 / 7.0, 1e-15);
    CHECK_NEAR(m[4], (2 + 3 + 4 + 5 + 4 + 3 + 2) / 7.0, 1e-15);
    CHECK_OK(geo_moving_average_reflect(x, 5, 7, GEO_AVG_NANMEDIAN, m, &err), &err);
    CHECK_NEAR(m[0], 3.0, 0);
    double y[] = {1, NAN, 3};
    CHECK_OK(geo_moving_average_reflect(y, 3, 3, GEO_AVG_NANMEAN, m, &err), &err);
    CHECK_NEAR(m[1], 2.0, 0); /* NaN ignored: window 1 nan 3 */
    CHECK_NEAR(m[0], 1.0, 0); /* window nan 1 nan */
}

static int cutoff(const double *x, int n, int winsize, int *p) {
    int np = -1;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_curvature_cutoff_indices(x, n, GEO_AVG_NANMEAN, 1, winsize, 1e-7, 5, p, &np, NULL, &err), &err);
    return np;
}

static void cutoff_search_reproduces_the_reference_examples(void) {
    /* reference §7: the bleb-figure curve gives [6]; 1e-3·exp(−k/5) gives [7] / [5] */
    double x[50];
    double head[10] = {0.00363, 0.00176, 0.00108, 0.00080, 0.00066, 0.00060, 0.00055, 0.00051, 0.00049, 0.00046};
    for (int k = 0; k < 10; k++) x[k] = head[k];
    for (int k = 0; k < 40; k++) x[10 + k] = 0.00045 + (0.0003 - 0.00045) * k / 39.0;
    int p[32], np = cutoff(x, 50, 15, p);
    CHECK_INT(np, 1);
    CHECK_INT(p[0], 6);
    for (int k = 0; k < 50; k++) x[k] = 1e-3 * exp(-k / 5.0);
    np = cutoff(x, 50, 15, p);
    CHECK(np >= 1 && p[0] == 7);
    np = cutoff(x, 50, 11, p);
    CHECK(np >= 1 && p[0] == 5);
    for (int k = 0; k < 50; k++) x[k] = 0.25;
    CHECK_INT(cutoff(x, 50, 15, p), 0);
}

static void cutoff_search_matches_the_oracle_change_points(void) {
    const char *names[] = {"blobby_vox", "knot_vox"};
    for (int t = 0; t < 2; t++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/reference/oracle/%s/step1_cMCF.mat", uf_test_shared_dir(), names[t]);
        size_t n = 0, ni = 0, d[3];
        double *g = ox_read(path, "gauss_curvature_iter", &n, d);
        double *inds = ox_read(path, "inds", &ni, d);
        if (!g || !inds) {
            uf_test_skip(path);
            free(g), free(inds);
            continue;
        }
        int p[64], np = cutoff(g, (int)n, 15, p);
        CHECK_INT(np, (int)ni);
        for (int k = 0; k < np && k < (int)ni; k++) CHECK_INT(p[k], (int)inds[k]);
        free(g), free(inds);
    }
}

int main(void) {
    UF_RUN(plateau_peak_is_reported_at_its_middle_rounded_down);
    UF_RUN(edges_and_plateaus_running_into_the_end_are_never_peaks);
    UF_RUN(height_is_inclusive_and_distance_keeps_the_highest);
    UF_RUN(random_curves_agree_with_scipy);
    UF_RUN(moving_average_pads_by_numpy_reflect);
    UF_RUN(cutoff_search_reproduces_the_reference_examples);
    UF_RUN(cutoff_search_matches_the_oracle_change_points);
    return uf_test_done();
}
