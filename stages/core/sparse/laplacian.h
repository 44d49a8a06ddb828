/* stages/core/sparse/laplacian.h: the cotangent Laplacian and the barycentric mass matrix of a
 * triangle mesh, with libigl 2.5.0's conventions (cotmatrix, massmatrix BARYCENTRIC), as
 * sparse matrices in compressed-column arrays (csc.h).  The doubled areas they use are in
 * stages/core/base/face_measures.h.
 *
 * Conventions (those of u-Unwrap3D's cMCF, which calls libigl):
 *   V  nv×3 double row-major;  F  nf×3 int32 row-major, 0-based.
 *   L  nv×nv, symmetric, L_ij = ½(cot α_ij + cot β_ij) over the faces sharing edge ij,
 *      L_ii = −Σ_{j≠i} L_ij: negative semi-definite, L·1 = 0.  Edge weights come from the
 *      squared edge lengths and the Kahan/Heron doubled area, so a degenerate face (zero
 *      area) gives ±inf/NaN entries exactly as libigl does; check with geo_csc_finite.
 *   M  nv diagonal entries, M_ii = Σ_{f∋i} A2_f/6 (one third of the incident areas), A2
 *      from Kahan/Heron; an unreferenced vertex gets 0.
 * Units: L is scale-free; M has units of length².
 */
#ifndef UF_STAGES_CORE_SPARSE_LAPLACIAN_H
#define UF_STAGES_CORE_SPARSE_LAPLACIAN_H

#include <stdint.h>

#include "base/error.h"
#include "stages/core/sparse/csc.h"

/* The pattern of the cotangent Laplacian (every mesh edge both ways, plus the diagonal),
 * with zero values.  Fails on an index out of range. */
int geo_laplacian_pattern(int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err);

/* Cotangent Laplacian of (V, F) into *out (freed first). */
int geo_cotmatrix(const double *V, int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err);

/* Refills the values of a matrix made by geo_cotmatrix or geo_laplacian_pattern on the
 * same F (the pattern is unchanged); for plain MCF, which rebuilds L every step. */
void geo_cotmatrix_values(const double *V, const int32_t *F, int nf, geo_csc *L);

/* Barycentric lumped mass: M[0..nv-1] as above. */
void geo_massmatrix_barycentric(const double *V, int nv, const int32_t *F, int nf, double *M);

#endif
