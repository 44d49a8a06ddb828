/* stages/core/sparse/csc.h: geo_csc, the square sparse matrix of the discrete operators and
 * the solvers, in compressed columns (CHOLMOD's and UMFPACK's packed layout).
 *
 * A geo_csc owns its three arrays; geo_csc_free accepts NULL and re-zeroes the struct.
 */
#ifndef UF_STAGES_CORE_SPARSE_CSC_H
#define UF_STAGES_CORE_SPARSE_CSC_H

/* n×n sparse matrix, compressed columns: column j holds rows i[p[j] .. p[j+1]-1]
 * (ascending, no duplicates) with values x[...].  Both triangles are stored. */
typedef struct geo_csc {
    int n;
    int *p;     /* n+1 */
    int *i;     /* p[n] */
    double *x;  /* p[n] */
} geo_csc;

void geo_csc_free(geo_csc *A);
/* y = A·x for one dense vector of length n. */
void geo_csc_mul(const geo_csc *A, const double *x, double *y);
/* 1 when every stored value is finite. */
int geo_csc_finite(const geo_csc *A);

#endif
