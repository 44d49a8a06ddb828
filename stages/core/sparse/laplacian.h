/* stages/core/sparse/laplacian.h: the cotangent Laplacian and the barycentric mass matrix of a
 * triangle mesh, with libigl 2.5.0's conventions (cotmatrix, massmatrix BARYCENTRIC,
 * doublearea), as sparse matrices in compressed-column arrays.
 *
 * Conventions (reference step0-1 §6):
 *   V  nv×3 double row-major;  F  nf×3 int32 row-major, 0-based.
 *   L  nv×nv, symmetric, L_ij = ½(cot α_ij + cot β_ij) over the faces sharing edge ij,
 *      L_ii = −Σ_{j≠i} L_ij: negative semi-definite, L·1 = 0.  Edge weights come from the
 *      squared edge lengths and the Kahan/Heron doubled area, so a degenerate face (zero
 *      area) gives ±inf/NaN entries exactly as libigl does; check with geo_csc_finite.
 *   M  nv diagonal entries, M_ii = Σ_{f∋i} A2_f/6 (one third of the incident areas), A2
 *      from Kahan/Heron; an unreferenced vertex gets 0.
 * Units: L is scale-free; M has units of length².
 *
 * A geo_csc owns its three arrays; geo_csc_free accepts NULL and re-zeroes the struct.
 */
#ifndef UF_STAGES_CORE_SPARSE_LAPLACIAN_H
#define UF_STAGES_CORE_SPARSE_LAPLACIAN_H

#include <stdint.h>

#include "base/error.h"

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

/* The pattern of the cotangent Laplacian (every mesh edge both ways, plus the diagonal),
 * with zero values.  Fails on an index out of range. */
int geo_laplacian_pattern(int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err);

/* Cotangent Laplacian of (V, F) into *out (freed first). */
int geo_cotmatrix(const double *V, int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err);

/* Refills the values of a matrix made by geo_cotmatrix or geo_laplacian_pattern on the
 * same F (the pattern is unchanged); for plain MCF, which rebuilds L every step. */
void geo_cotmatrix_values(const double *V, const int32_t *F, int nf, geo_csc *L);

/* Doubled area from the three edge lengths, Kahan's stable Heron: lengths sorted
 * descending a ≥ b ≥ c, A2 = ½·√((a+(b+c))(c−(a−b))(c+(a−b))(a+(b−c))); NaN → 0. */
double geo_doublearea_heron(double l0, double l1, double l2);

/* Barycentric lumped mass: M[0..nv-1] as above. */
void geo_massmatrix_barycentric(const double *V, int nv, const int32_t *F, int nf, double *M);

/* Projected doubled area of each face (libigl doublearea for 3D): with r = v0−v2,
 * s = v1−v2, A2 = √(Σ_d (r_d s_{d+1} − r_{d+1} s_d)²).  A2[nf]. */
void geo_doublearea(const double *V, const int32_t *F, int nf, double *A2);

#endif
