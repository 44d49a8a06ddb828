/* stages/core/base/face_measures.h: per-face measures of a triangle mesh — doubled areas
 * three ways, the quality 2·r_in/R — and the area-weighted surface centroid.
 *
 * V nv×3 double row-major, F nf×3 int32 0-based (indices are not checked); outputs have nf
 * entries, caller-allocated.  The three doubled areas agree to rounding but not bit for bit:
 * each reproduces the arithmetic of the code a kernel follows, so a kernel keeps its own.
 * Pure functions: no allocation, no error.
 */
#ifndef UF_STAGES_CORE_BASE_FACE_MEASURES_H
#define UF_STAGES_CORE_BASE_FACE_MEASURES_H

#include <stdint.h>

/* libigl's doublearea for 3D: with r = v0−v2, s = v1−v2,
 * A2 = √(Σ_d (r_d s_{d+1} − r_{d+1} s_d)²), the terms summed in the order d = 0, 1, 2. */
void geo_doublearea(const double *V, const int32_t *F, int nf, double *A2);

/* |(v1−v0)×(v2−v0)| with the squares summed x² + y² + z² (numpy's norm of a cross
 * product, as the reference's distortion flows compute dblA). */
void geo_doublearea_cross(const double *V, const int32_t *F, int nf, double *A2);

/* Doubled area from the three edge lengths, Kahan's stable Heron: lengths sorted
 * descending a ≥ b ≥ c, A2 = ½·√((a+(b+c))(c−(a−b))(c+(a−b))(a+(b−c))); NaN → 0. */
double geo_doublearea_heron(double l0, double l1, double l2);

/* q_f = 2·r_in/R_circ = 8(s−a)(s−b)(s−c)/(abc), s the half perimeter, a, b, c the edge
 * lengths: 1 for an equilateral triangle, 0 for a degenerate one (also for a zero-length
 * edge, where the reference has NaN); negative rounding is clipped to 0. */
void geo_triangle_quality(const double *V, const int32_t *F, int nf, double *q);

/* The area-weighted surface centroid c = Σ A_f b_f / Σ A_f (b_f the barycentre, A_f from
 * r = v0−v2, s = v1−v2 as geo_doublearea but with the squares summed x² + y² + z²), NaN terms
 * skipped (nansum).  c[3]. */
void geo_surface_centroid(const double *V, const int32_t *F, int nf, double c[3]);

#endif
