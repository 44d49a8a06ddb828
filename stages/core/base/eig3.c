/* stages/core/base/eig3.c: the symmetric 3×3 eigenproblem by LAPACK's dsyevd (see eig3.h). */
#include "stages/core/base/eig3.h"

#include <stddef.h>

/* LAPACK (Fortran), with gfortran's hidden string lengths. */
extern void dsyevd_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
                    double *w, double *work, const int *lwork, int *iwork, const int *liwork,
                    int *info, size_t jobz_len, size_t uplo_len);

int geo_symmetric_eig3(const double C[9], double lam[3], double E[9], uf_error *err) {
    /* column-major copy; C is symmetric, so only the lower triangle matters ('L') */
    double a[9], work[64];
    int iwork[32], n = 3, lda = 3, lwork = 64, liwork = 32, info = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) a[c * 3 + r] = C[r * 3 + c];
    dsyevd_("V", "L", &n, a, &lda, lam, work, &lwork, iwork, &liwork, &info, 1, 1);
    if (info != 0) return UF_ERR(err, UF_ENUMERIC, NULL, "the 3x3 eigen-decomposition failed (dsyevd info %d)", info);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) E[r * 3 + c] = a[c * 3 + r];
    return 0;
}
