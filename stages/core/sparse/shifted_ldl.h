/* stages/core/sparse/shifted_ldl.h: the complex symmetric LDLᵀ of a real symmetric matrix shifted by a
 * complex multiple of the identity, A = L − σI (σ = σr + i·σi, σi ≠ 0), without pivoting.
 *
 * Use: a real SPD system that factors into complex conjugate linear terms, e.g. the active
 * contour's S = β(L − σI)(L − σ̄I) with L the (1-ring) cotangent Laplacian: then
 *     S⁻¹b = Im((L − σI)⁻¹ b) / (β·σi)   for real b
 * (partial fractions: 1/((x−σ)(x−σ̄)) = Im(1/(x−σ))/σi for real x), one complex solve on
 * the pattern of L instead of a real one on the 2-ring pattern of L².
 * Stability: for −L ⪰ 0 and σr ≥ 0, σi ≠ 0, −A has a positive definite real part (or, for
 * σr = 0, imaginary part of fixed sign): complex symmetric LDLᵀ of such matrices needs no
 * pivoting (Higham, "Factorizing complex symmetric matrices with positive definite real and
 * imaginary parts", Math. Comp. 1998).  A zero or non-finite pivot is reported all the same.
 * Algorithm: Davis' up-looking LDL (elimination tree, row patterns by tree reach) on P·A·Pᵀ,
 * P a fill-reducing permutation given by the caller, complex arithmetic written out in
 * real and imaginary parts.  Deterministic: the factorisation is serial, the solve runs its
 * columns on OpenMP threads, each column the same serial computation.
 * Ownership: geo_shifted_ldl_new returns a factor the caller frees with
 * geo_shifted_ldl_free (accepts NULL); L and perm are only read.
 */
#ifndef UF_STAGES_CORE_SPARSE_SHIFTED_LDL_H
#define UF_STAGES_CORE_SPARSE_SHIFTED_LDL_H

#include "base/error.h"
#include "stages/core/sparse/csc.h"

typedef struct geo_shifted_ldl geo_shifted_ldl; /* opaque */

/* Factorises L − (sr + i·si)·I.  L: full symmetric CSC (both triangles, diagonal stored),
 * perm: n entries, perm[k] the k-th pivot (NULL: natural order).  NULL on failure with err
 * set: UF_ENUMERIC for a zero or non-finite pivot (names it), UF_EINVAL for a bad
 * permutation or a missing diagonal, UF_ENOMEM. */
geo_shifted_ldl *geo_shifted_ldl_new(const geo_csc *L, const int *perm, double sr, double si, uf_error *err);
void geo_shifted_ldl_free(geo_shifted_ldl *f);
/* X(:,c) = scale·Im((L − σI)⁻¹ B(:,c)) for real B (n×nrhs column-major); X may alias B. */
int geo_shifted_ldl_solve_im(const geo_shifted_ldl *f, const double *B, int nrhs, double scale, double *X,
                             uf_error *err);
/* The same X as geo_shifted_ldl_solve_im, bytes and all, on the calling thread only, the
 * columns in blocks of up to four solved in one pass over the factor (the solves read the
 * factor once per block instead of once per column: for a few right-hand sides, faster
 * than one thread per column, and no idle threads).  X may alias B. */
int geo_shifted_ldl_solve_im_fused(const geo_shifted_ldl *f, const double *B, int nrhs, double scale, double *X,
                                   uf_error *err);
/* Entries of the strict lower factor (for benchmarks). */
double geo_shifted_ldl_nnz(const geo_shifted_ldl *f);

#endif
