/* stages/core/base/eig3.h: eigenvalues and eigenvectors of a symmetric 3×3 matrix, as
 * numpy.linalg.eigh: LAPACK's dsyevd('V', 'L'), so the eigenvector signs are LAPACK's.
 *
 * C, E row-major 3×3; only C's lower triangle is read.  Links LAPACK.
 */
#ifndef UF_STAGES_CORE_BASE_EIG3_H
#define UF_STAGES_CORE_BASE_EIG3_H

#include "base/error.h"

/* Eigenvalues ascending in lam[3], eigenvectors as the columns of E[9].  UF_ENUMERIC when
 * dsyevd fails. */
int geo_symmetric_eig3(const double C[9], double lam[3], double E[9], uf_error *err);

#endif
