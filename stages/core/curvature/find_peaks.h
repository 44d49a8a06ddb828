/* stages/core/curvature/find_peaks.h: scipy.signal.find_peaks (height and distance only) and the
 * curve-minus-moving-average peak search of u-Unwrap3D's find_all_curvature_cutoff_index.
 *
 * geo_find_peaks semantics (scipy 1.10):
 *   1. local maxima: x[i−1] < x[i] and the next sample different from x[i] is smaller; a
 *      flat peak [left, right] is reported at ⌊(left+right)/2⌋; index 0 and n−1 are never
 *      peaks, nor is a plateau that runs into the last sample; NaN compares false.
 *   2. height: keep x[p] ≥ height (pass −INFINITY for none).
 *   3. distance d (≥ 1; pass 1 for none): visiting peaks by descending x[p] (ties: the
 *      larger index first, what numpy's argsort gives for up to 16 peaks), each kept peak
 *      removes the others closer than ⌈d⌉ samples.
 * Output indices ascending.
 */
#ifndef UF_STAGES_CORE_CURVATURE_FIND_PEAKS_H
#define UF_STAGES_CORE_CURVATURE_FIND_PEAKS_H

#include "base/error.h"

/* peaks: room for n/2+1 indices; *npeaks receives the count. */
int geo_find_peaks(const double *x, int n, double height, double distance, int *peaks,
                   int *npeaks, uf_error *err);

typedef enum geo_avg { GEO_AVG_NANMEAN = 0, GEO_AVG_NANMEDIAN } geo_avg;

/* Moving average of x over windows of `winsize` samples on numpy 'reflect' padding by
 * winsize/2 on both sides (edge sample not repeated; periodic for long pads):
 * out[i] = avg(padded[i .. i+winsize−1]); NaNs ignored, NaN when a window is all NaN. */
int geo_moving_average_reflect(const double *x, int n, int winsize, geo_avg avg, double *out,
                               uf_error *err);

/* find_all_curvature_cutoff_index: r = | (absval ? |x| : x) − moving_average(x) |, then
 * geo_find_peaks(r, min_peak_height, min_peak_distance).  residual (n, may be NULL)
 * receives r.  peaks as for geo_find_peaks. */
int geo_curvature_cutoff_indices(const double *x, int n, geo_avg avg, int absval, int winsize,
                                 double min_peak_height, double min_peak_distance, int *peaks,
                                 int *npeaks, double *residual, uf_error *err);

#endif
