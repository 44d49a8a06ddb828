/* stages/core/topography/np_sum.h: numpy's float64 sum of a 1-D array, so that means computed here
 * round as the reference's: pairwise summation (8 accumulators up to 128 elements, halving
 * above) within blocks of 8192 elements (the ufunc buffer), the blocks added in order.
 * Elements are a[k·stride], k = 0..n−1.  NaN-ignoring variants replace NaN by 0 and divide by
 * the count of the others, as numpy.nanmean. */
#ifndef UF_STAGES_CORE_TOPOGRAPHY_NP_SUM_H
#define UF_STAGES_CORE_TOPOGRAPHY_NP_SUM_H

#include <stddef.h>

double geo_topo_np_sum(const double *a, size_t n, size_t stride);
double geo_topo_np_mean(const double *a, size_t n, size_t stride);
/* NaN when every element is NaN (numpy warns and returns NaN). */
double geo_topo_np_nanmean(const double *a, size_t n, size_t stride);

#endif
