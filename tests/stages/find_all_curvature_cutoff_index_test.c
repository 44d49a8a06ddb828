/* tests/stages/find_all_curvature_cutoff_index_test.c: the stage on the stage harness, on the
 * oracle's curves (change points exactly u-Unwrap3D's), on hand curves for avg_fnc and absval,
 * and its record (inds int64 1×n, residual 1×K) and metrics. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/core/cmcf_oracle.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

/* runs on curve x; returns the inds (count in *n, −1 on failure) and the residual in res */
static int run(const double *x, int n, const char *avg, int absval, int winsize, double *res, int *inds) {
    char *dir = uf_test_tmpdir(), pin[4096], params[512];
    snprintf(pin, sizeof pin, "%s/in.mat", dir);
    uf_error err;
    uf_error_clear(&err);
    geo_record *in = geo_record_new();
    CHECK_OK(geo_record_add_row(in, "gauss_curvature_iter", x, (size_t)n, &err), &err);
    CHECK_OK(geo_record_write_mat(pin, in, &err), &err);
    geo_record_free(in);
    snprintf(params, sizeof params, "{\"avg_fnc\": \"%s\", \"absval\": %s, \"winsize\": %d, \"min_peak_height\": 1e-7, "
             "\"min_peak_distance\": 5}", avg, absval ? "true" : "false", winsize);
    uf_harness h;
    int np = -1, rc = uf_harness_run(&h, "find_all_curvature_cutoff_index", params,
                                     (const char *const[]){"measures", pin, NULL});
    CHECK_OK(rc, &h.err);
    geo_record *out = rc ? NULL : uf_harness_read_record(&h, "inds");
    if (out) {
        CHECK_INT(out->n, 2);
        const geo_field *fi = geo_record_get(out, "inds"), *fr = geo_record_get(out, "residual");
        CHECK(fi && fi->cls == GEO_CLASS_INT64 && fi->rank == 2 && fi->dims[0] == 1);
        CHECK(fr && fr->cls == GEO_CLASS_DOUBLE && fr->dims[1] == (size_t)n);
        if (fi && fr) {
            np = (int)fi->dims[1];
            for (int k = 0; k < np; k++) inds[k] = (int)((const int64_t *)fi->data)[k];
            memcpy(res, fr->data, sizeof *res * (size_t)n);
        }
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(uf_harness_metrics(&h), "n_peaks");
        CHECK(cJSON_IsNumber(m) && m->valuedouble == np);
    }
    geo_record_free(out);
    uf_harness_free(&h);
    remove(pin), rmdir(dir);
    free(dir);
    return np;
}

static void change_points_equal_the_reference_on_the_oracle_curves(void) {
    const char *names[] = {"blobby_vox", "knot_vox"};
    for (int t = 0; t < 2; t++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/reference/oracle/%s/MCF_convergence_measures.mat", uf_test_shared_dir(), names[t]);
        size_t n = 0, ni = 0, d[3];
        double *g = ox_read(path, "gauss_curvature_iter", &n, d), *ref = ox_read(path, "inds", &ni, d);
        if (!g || !ref) {
            uf_test_skip(path);
            free(g), free(ref);
            continue;
        }
        double res[64];
        int inds[64], np = run(g, (int)n, "nanmean", 1, 15, res, inds);
        CHECK_INT(np, (int)ni);
        for (int k = 0; k < np && k < (int)ni; k++) CHECK_INT(inds[k], (int)ref[k]);
        free(g), free(ref);
    }
}

static void nanmedian_ignores_a_spike_that_nanmean_spreads(void) {
    double x[20], res[20];
    int inds[20];
    for (int k = 0; k < 20; k++) x[k] = 1.0;
    x[8] = 5.0;
    int np = run(x, 20, "nanmedian", 1, 3, res, inds);
    CHECK_INT(np, 1);
    CHECK_INT(inds[0], 8);
    CHECK_NEAR(res[7], 0.0, 0); /* median of (1, 1, 5) is 1 */
    CHECK_NEAR(res[8], 4.0, 0);
    np = run(x, 20, "nanmean", 1, 3, res, inds);
    CHECK_INT(np, 1);
    CHECK_NEAR(res[7], 4.0 / 3.0, 1e-15); /* mean of (1, 1, 5) */
}

static void absval_takes_the_curve_but_not_the_baseline_absolute(void) {
    double x[20], res[20];
    int inds[20];
    for (int k = 0; k < 20; k++) x[k] = -1.0;
    x[8] = -5.0;
    run(x, 20, "nanmedian", 0, 3, res, inds);
    CHECK_NEAR(res[0], 0.0, 0);
    run(x, 20, "nanmedian", 1, 3, res, inds);
    CHECK_NEAR(res[0], 2.0, 0); /* |x| − median(x) = 1 − (−1) */
}

int main(void) {
    UF_RUN(change_points_equal_the_reference_on_the_oracle_curves);
    UF_RUN(nanmedian_ignores_a_spike_that_nanmean_spreads);
    UF_RUN(absval_takes_the_curve_but_not_the_baseline_absolute);
    return uf_test_done();
}
