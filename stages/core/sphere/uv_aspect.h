/* stages/core/sphere/uv_aspect.h: the Beltrami-coefficient aspect ratio of a uv map
 * (unzip.beltrami_coeff_uv_opt with its skimage resize and scipy fminbound: the 'beltrami'
 * aspect ratio of uv_map_sphere_surface_parameterization).
 *
 * S is an M×n×3 map, row-major (i, j, xyz).  For a candidate h:
 *   1. resize every channel to M × w, w = int(h·M), as skimage.transform.resize 0.19 with
 *      preserve_range: when w < n, first a Gaussian along the columns (scipy.ndimage
 *      gaussian_filter, σ = (n/w − 1)/2, truncate 4, 'mirror' boundary), then linear
 *      interpolation at x = (j + ½)·n/w − ½ (ndimage.zoom, grid_mode, 'mirror'); rows are
 *      kept (factor 1);
 *   2. per pixel, with numpy.gradient central differences (one-sided at the edges, unit
 *      spacing): S_r = ∂S/∂row, S_c = ∂S/∂col, E = |S_r|², G = |S_c|², F = S_r·S_c,
 *      μ = (E − G + 2iF)/(E + G + 2√(EG − F²) + 1e-12);
 *   3. score(h) = nanmean |μ|² (NaN where EG − F² < 0 by rounding).
 * h_opt minimises the score over [lo, hi] by scipy.optimize.fminbound's bounded Brent
 * search (xatol 1e-5, at most 500 evaluations).  The score is piecewise constant in h
 * (w is an integer), so the search follows fminbound's sequence of trial points.
 */
#ifndef UF_STAGES_CORE_SPHERE_UV_ASPECT_H
#define UF_STAGES_CORE_SPHERE_UV_ASPECT_H

#include "base/error.h"

/* out: M×w×3 (step 1). */
void geo_uv_resize_width(const double *S, int M, int n, int w, double *out);
/* Step 2–3 on an M×w×3 map (M, w ≥ 2); NaN when every pixel is NaN. */
double geo_uv_beltrami_score(const double *S, int M, int w);
/* fminbound of the score over [lo, hi]; *h_opt and the number of evaluations (may be NULL). */
int geo_uv_beltrami_opt(const double *S, int M, int n, double lo, double hi, double *h_opt,
                        int *n_evals, uf_error *err);

#endif
