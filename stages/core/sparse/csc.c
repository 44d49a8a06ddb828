/* stages/core/sparse/csc.c: the compressed-column matrix (see csc.h). */
#include "stages/core/sparse/csc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void geo_csc_free(geo_csc *A) {
    if (!A) return;
    free(A->p);
    free(A->i);
    free(A->x);
    memset(A, 0, sizeof *A);
}

void geo_csc_mul(const geo_csc *A, const double *x, double *y) {
    for (int r = 0; r < A->n; r++) y[r] = 0.0;
    for (int j = 0; j < A->n; j++)
        for (int k = A->p[j]; k < A->p[j + 1]; k++) y[A->i[k]] += A->x[k] * x[j];
}

int geo_csc_finite(const geo_csc *A) {
    for (int k = 0; k < A->p[A->n]; k++)
        if (!isfinite(A->x[k])) return 0;
    return 1;
}
