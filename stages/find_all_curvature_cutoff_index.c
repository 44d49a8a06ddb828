/* stages/find_all_curvature_cutoff_index.c: meshtools.find_all_curvature_cutoff_index —
 * the change points of a convergence curve: peaks of |curve − moving average|.
 *
 * Reads the input record's `gauss_curvature_iter` (the flow's ⟨|K|⟩ curve, 1×K), computes
 * the moving `avg_fnc` over `winsize` samples on numpy-'reflect' padding, and finds the
 * peaks of the absolute residual with scipy.signal.find_peaks semantics (height ≥
 * min_peak_height, distance min_peak_distance); stages/core/curvature/find_peaks.h has the details.
 * Index k of the result means the mesh after k+1 flow steps (the flow measures the curve after
 * each step); the seed's glue (select_cmcf_reference) uses it as Usteps[..., k] all the same.
 *
 * Output `inds`: a record with inds (1×n int64, ascending) and residual (1×K double).
 * Metrics: n_peaks, first (−1 when none).
 */
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/curvature/find_peaks.h"
#include "stages/stages.h"

/* The curve as doubles (any real class), or an error naming what is wrong. */
static double *read_curve(const geo_record *r, size_t *n, uf_error *err) {
    const geo_field *f = geo_record_get(r, "gauss_curvature_iter");
    if (!f) return UF_ERR(err, UF_EINVAL, NULL, "the input record has no field 'gauss_curvature_iter'"), NULL;
    if (f->cls != GEO_CLASS_DOUBLE)
        return UF_ERR(err, UF_EINVAL, NULL, "'gauss_curvature_iter' must be double"), NULL;
    size_t c = 1;
    for (int k = 0; k < f->rank; k++) c *= f->dims[k];
    double *x = malloc(sizeof *x * (c ? c : 1));
    if (!x) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a curve of %zu", c), NULL;
    memcpy(x, f->data, sizeof *x * c);
    *n = c;
    return x;
}

int find_all_curvature_cutoff_index_run(uf_stage_ctx *sc, uf_error *err) {
    /* ---- inputs ---- */
    const char *avg = uf_param_string(sc, "avg_fnc");
    int absval = uf_param_bool(sc, "absval");
    long long winsize = uf_param_int(sc, "winsize");
    double height = uf_param_number(sc, "min_peak_height"), dist = uf_param_number(sc, "min_peak_distance");
    geo_avg a = avg && !strcmp(avg, "nanmedian") ? GEO_AVG_NANMEDIAN : GEO_AVG_NANMEAN;
    size_t n = 0;
    double *x = NULL, *res = NULL;
    int *peaks = NULL, np = 0, rc = 0;
    geo_record *in = uf_read_record_input(sc, "measures", err), *out = geo_record_new();
    if (!in || !out) rc = err->code ? err->code : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!rc && !(x = read_curve(in, &n, err))) rc = err->code;
    if (!rc && n > 0x3fffffff) rc = UF_ERR(err, UF_EINVAL, NULL, "the curve has %zu samples", n);
    if (!rc && winsize > 0x3fffffff) rc = UF_ERR(err, UF_EINVAL, NULL, "'winsize' %lld is too large", winsize);
    /* ---- compute ---- */
    if (!rc) {
        peaks = malloc(sizeof *peaks * (n / 2 + 2));
        res = malloc(sizeof *res * (n + 1));
        if (!peaks || !res) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a curve of %zu", n);
    }
    if (!rc)
        rc = geo_curvature_cutoff_indices(x, (int)n, a, absval, (int)winsize, height, dist, peaks, &np, res, err);
    /* ---- outputs ---- */
    if (!rc) {
        int64_t *p64 = malloc(sizeof *p64 * (size_t)(np + 1));
        size_t dims[2] = {1, (size_t)np};
        if (!p64) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        for (int k = 0; !rc && k < np; k++) p64[k] = peaks[k];
        if (!rc) rc = geo_record_add(out, "inds", GEO_CLASS_INT64, 2, dims, p64, err);
        if (!rc) rc = geo_record_add_row(out, "residual", res, n, err);
        free(p64);
    }
    if (!rc) rc = uf_write_record_output(sc, "inds", out, err);
    if (!rc) {
        uf_metric_number(sc, "n_peaks", np);
        uf_metric_number(sc, "first", np ? peaks[0] : -1);
    }
    free(x), free(res), free(peaks);
    geo_record_free(in);
    geo_record_free(out);
    return rc;
}
