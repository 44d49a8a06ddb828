/* tests/core/sphere_fixtures.h: shared fixtures of the Step 2/3 tests — the blobby_vox
 * oracle's S_ref (the chosen cMCF mesh) and its Tutte / relaxation outputs, ellipsoid
 * icospheres, and small row-major helpers.  Header-only (static functions). */
#ifndef UF_TESTS_CORE_SPHERE_FIXTURES_H
#define UF_TESTS_CORE_SPHERE_FIXTURES_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/core/cmcf_oracle.h"
#include "tests/core/icosphere.h"
#include "tests/test.h"

/* A MAT variable stored n×3 (column-major) as a row-major n×3 double array. */
static inline double *sf_read_rows(const char *path, const char *name, int *n) {
    size_t cnt, d[3];
    double *x = ox_read(path, name, &cnt, d);
    if (!x || d[1] != 3) { free(x); return NULL; }
    double *y = malloc(sizeof *y * cnt);
    for (size_t i = 0; i < d[0]; i++)
        for (int k = 0; k < 3; k++) y[3 * i + k] = x[k * d[0] + i];
    free(x);
    *n = (int)d[0];
    return y;
}

static inline int32_t *sf_read_faces(const char *path, int *nf) {
    double *x = sf_read_rows(path, "faces", nf);
    if (!x) return NULL;
    int32_t *F = malloc(sizeof *F * 3 * (size_t)*nf);
    for (int k = 0; k < 3 * *nf; k++) F[k] = (int32_t)x[k];
    free(x);
    return F;
}

static inline void sf_oracle_path(char *out, size_t n, const char *file) {
    snprintf(out, n, "%s/reference/oracle/blobby_vox/%s", uf_test_shared_dir(), file);
}

/* S_ref of blobby_vox (cMCF_vertices, faces); 0 when the oracle is absent. */
static inline int sf_load_sref(double **V, int *nv, int32_t **F, int *nf) {
    char p[1024];
    sf_oracle_path(p, sizeof p, "step1_cMCF.mat");
    *V = sf_read_rows(p, "cMCF_vertices", nv);
    *F = *V ? sf_read_faces(p, nf) : NULL;
    if (!*F) { free(*V); *V = NULL; return 0; }
    return 1;
}

/* A level-`levels` icosphere scaled per axis by (a, b, c). */
static inline void sf_ellipsoid(int levels, double a, double b, double c, double **V, int *nv, int32_t **F, int *nf) {
    const double o[3] = {0, 0, 0};
    make_icosphere(levels, 1.0, o, V, nv, F, nf);
    for (int i = 0; i < *nv; i++) (*V)[3 * i] *= a, (*V)[3 * i + 1] *= b, (*V)[3 * i + 2] *= c;
}

static inline double sf_max_abs_diff(const double *a, const double *b, size_t n) {
    double m = 0;
    for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k] - b[k]));
    return m;
}

#endif
