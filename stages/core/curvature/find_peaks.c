/* stages/core/curvature/find_peaks.c: scipy.signal.find_peaks (height, distance) and the moving-average
 * residual peak search of find_all_curvature_cutoff_index (see find_peaks.h). */
#include "stages/core/curvature/find_peaks.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int geo_find_peaks(const double *x, int n, double height, double distance, int *peaks,
                   int *npeaks, uf_error *err) {
    *npeaks = 0;
    if (!(distance >= 1)) return UF_ERR(err, UF_EINVAL, NULL, "'min_peak_distance' must be >= 1, got %g", distance);
    int np = 0;
    for (int i = 1; i < n - 1; i++) {
        if (!(x[i - 1] < x[i])) continue;
        int ahead = i + 1;
        while (ahead < n - 1 && x[ahead] == x[i]) ahead++;
        if (x[ahead] < x[i]) {
            peaks[np++] = (i + ahead - 1) / 2;
            i = ahead;
        }
    }
    int w = 0;
    for (int k = 0; k < np; k++)
        if (x[peaks[k]] >= height) peaks[w++] = peaks[k];
    np = w;
    if (np > 1 && distance > 1) {
        long d = (long)ceil(distance);
        int *order = malloc(sizeof *order * (size_t)np);
        char *keep = malloc((size_t)np);
        if (!order || !keep) {
            free(order), free(keep);
            return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d peaks", np);
        }
        /* stable insertion sort by ascending height; visit from the end */
        for (int k = 0; k < np; k++) {
            int j = k;
            while (j > 0 && x[peaks[order[j - 1]]] > x[peaks[k]]) order[j] = order[j - 1], j--;
            order[j] = k;
            keep[k] = 1;
        }
        for (int t = np - 1; t >= 0; t--) {
            int j = order[t];
            if (!keep[j]) continue;
            for (int k = j - 1; k >= 0 && peaks[j] - peaks[k] < d; k--) keep[k] = 0;
            for (int k = j + 1; k < np && peaks[k] - peaks[j] < d; k++) keep[k] = 0;
        }
        w = 0;
        for (int k = 0; k < np; k++)
            if (keep[k]) peaks[w++] = peaks[k];
        np = w;
        free(order), free(keep);
    }
    *npeaks = np;
    return 0;
}

/* numpy 'reflect' index for j in [−h, n−1+h]: period 2(n−1), edge not repeated */
static int reflect(int j, int n) {
    if (n == 1) return 0;
    int per = 2 * (n - 1);
    j %= per;
    if (j < 0) j += per;
    return j < n ? j : per - j;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int geo_moving_average_reflect(const double *x, int n, int winsize, geo_avg avg, double *out,
                               uf_error *err) {
    if (winsize < 1) return UF_ERR(err, UF_EINVAL, NULL, "'winsize' must be >= 1, got %d", winsize);
    if (n < 1) return 0;
    double *buf = malloc(sizeof *buf * (size_t)winsize);
    if (!buf) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a window of %d", winsize);
    int h = winsize / 2;
    for (int i = 0; i < n; i++) {
        int c = 0;
        for (int k = 0; k < winsize; k++) {
            double v = x[reflect(i - h + k, n)];
            if (!isnan(v)) buf[c++] = v;
        }
        if (!c) {
            out[i] = NAN;
        } else if (avg == GEO_AVG_NANMEAN) {
            double s = 0;
            for (int k = 0; k < c; k++) s += buf[k];
            out[i] = s / c;
        } else {
            qsort(buf, (size_t)c, sizeof *buf, cmp_double);
            out[i] = c % 2 ? buf[c / 2] : 0.5 * (buf[c / 2 - 1] + buf[c / 2]);
        }
    }
    free(buf);
    return 0;
}

int geo_curvature_cutoff_indices(const double *x, int n, geo_avg avg, int absval, int winsize,
                                 double min_peak_height, double min_peak_distance, int *peaks,
                                 int *npeaks, double *residual, uf_error *err) {
    *npeaks = 0;
    double *base = malloc(sizeof *base * (size_t)(n > 0 ? 2 * n : 1));
    if (!base) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a curve of %d", n);
    double *r = base + n;
    int rc = geo_moving_average_reflect(x, n, winsize, avg, base, err);
    if (!rc) {
        for (int i = 0; i < n; i++) r[i] = fabs((absval ? fabs(x[i]) : x[i]) - base[i]);
        if (residual) memcpy(residual, r, sizeof *r * (size_t)n);
        rc = geo_find_peaks(r, n, min_peak_height, min_peak_distance, peaks, npeaks, err);
    }
    free(base);
    return rc;
}
