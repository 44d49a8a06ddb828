/* stages/core/shrinkwrap/attract_field.h: u-Unwrap3D's edge_attract_gradient_vector — the unit vector
 * field that pulls a surface onto the boundary of a binary volume.
 *
 * On a binary B (X×Y×Z, C order, voxel (i,j,k) centred at coordinate (i,j,k)):
 *   sdf   = EDT_B − 1 inside B, −EDT_¬B outside (boundary voxels 0, increasing inward);
 *   G     = numpy.gradient(sdf) (central differences, one-sided at the ends, unit spacing);
 *   G_k  ← Gaussian(σ = smooth_sigma, radius int(4σ+0.5), mode reflect) per component;
 *   G    ← G / (|G| + 1e-12);
 *   if use_GVF: GVF_iterations rounds of the reference's GVF_diffuse3D (mirror boundary with
 *     its index quirks, c ← c + 6μ·Δc − (c − F_c)·|F|², renormalise);
 *   field = −G on B, +G off B (inward outside, outward inside: the attractor is ∂B);
 *   if renormalize: field ← field / (|field| + 1e-20) (shrinkwrap_genus0_basic's extra step).
 * Output layout: field[((i·Y + j)·Z + k)·3 + c], c = component along axis c (interleaved, so
 * one trilinear lookup reads all three).  Pure function; no state.
 *
 * Every step runs in the reference's floating-point order (norms as sqrt((x²+y²)+z²), the
 * Laplacian as scipy's (Δ0+Δ1)+Δ2 of x·(−2)+(lo+hi), c + (μ·6)·Δc − (c−F)·m2), so with
 * smooth_sigma 0 the field equals numpy/scipy's bit for bit; with smoothing it differs by
 * ≲ 1e-14 because the Gaussian weights can differ by an ulp (gaussian.h).  Tested against
 * a numpy/scipy transcription of the steps above to 1e-10.
 * Memory: one planar u,v,w set (3·N doubles) and the mirrored boundary (~2(XY+YZ+XZ)·40
 * bytes) besides the outputs; field doubles as scratch during the run.  On Linux the planar
 * set and the whole 2 MiB pages of field get transparent-huge-page advice (a hint only).
 * OpenMP over slabs; every voxel is computed by one thread, so the result does not depend
 * on the thread count.
 */
#ifndef UF_STAGES_CORE_SHRINKWRAP_ATTRACT_FIELD_H
#define UF_STAGES_CORE_SHRINKWRAP_ATTRACT_FIELD_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

typedef struct geo_attract_field_opts {
    int use_GVF;          /* default 1 */
    double GVF_mu;        /* default 0.01 */
    int GVF_iterations;   /* default 10 (the seed passes 15) */
    double smooth_sigma;  /* smooth_gradient; default 1 */
    int renormalize;      /* default 1 (shrinkwrap); attract_surface_mesh uses 0 */
    /* optional hooks: progress in [0,1]; cancelled → stop with UF_ECANCEL */
    void (*progress)(void *user, double fraction);
    int (*cancelled)(void *user);
    void *user;
} geo_attract_field_opts;

/* The reference's defaults, as above (hooks NULL). */
geo_attract_field_opts geo_attract_field_opts_default(void);

/* Computes the field of binary (bytes, non-zero = foreground, dims[0]·dims[1]·dims[2], C
 * order) into field (caller-allocated, 3·N doubles, layout above); sdf (N doubles, the sdf
 * of step 1) may be NULL; o NULL = defaults.  smooth_sigma 0 skips the smoothing (the
 * reference's smooth_gradient=None).  Every axis needs ≥ 2 voxels (numpy.gradient) and, with
 * GVF rounds, ≥ 4 (the mirror reads index 2 and n−3; the reference is ill-defined below).
 * Returns 0; UF_EINVAL for a zero or too short dim, a binary without foreground or
 * background, bad options (sigma or μ negative / not finite, negative rounds); UF_ENOMEM;
 * UF_ECANCEL (checked between steps and GVF rounds).  On error field and sdf are unspecified. */
int geo_attract_field(const uint8_t *binary, const size_t dims[3], const geo_attract_field_opts *o, double *field,
                      double *sdf, uf_error *err);

/* Trilinear interpolation of an interleaved 3-component field at n points P (n×3, voxel
 * coordinates): out (n×3, caller-allocated, not aliasing P).  scipy RegularGridInterpolator
 * semantics on the grid 0..d−1 with bounds_error=False, fill_value=0 (map_intensity_interp3),
 * with the same corner order and weight products as interp3.h, so bit-identical to scipy:
 * a point with any coordinate outside [0, d−1] gets (0,0,0); the boundary is inside.
 * Deviation: a NaN coordinate also gives (0,0,0) (scipy returns NaN). */
void geo_field_sample(const double *field, const size_t dims[3], const double *P, size_t n, double *out);

#endif
