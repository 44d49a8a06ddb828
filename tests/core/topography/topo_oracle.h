/* tests/core/topography/topo_oracle.h: reading the u-Unwrap3D oracle's Step 4-6 MAT files
 * (shared/reference/oracle/<mesh>/) for the topography tests: a variable as doubles in C
 * order (matio gives MATLAB's column-major order), and np.packbits arrays unpacked. */
#ifndef UF_TESTS_CORE_TOPOGRAPHY_TOPO_ORACLE_H
#define UF_TESTS_CORE_TOPOGRAPHY_TOPO_ORACLE_H

#include <matio.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/test.h"

/* The oracle file's path into buf; 0 (and a skip message) when it is not there. */
static inline int to_path(char *buf, size_t size, const char *mesh, const char *file) {
    snprintf(buf, size, "%s/reference/oracle/%s/%s", uf_test_shared_dir(), mesh, file);
    FILE *f = fopen(buf, "rb");
    if (!f) {
        char msg[600];
        snprintf(msg, sizeof msg, "oracle file %s not found", buf);
        uf_test_skip(msg);
        return 0;
    }
    fclose(f);
    return 1;
}

/* Variable `name` as a malloc'd C-order double array; rank ≤ 4 into *rank, dims into d[4]
 * (MATLAB's dims, which are numpy's shape for savemat'ed arrays).  NULL when missing. */
static inline double *to_read(const char *path, const char *name, int *rank, size_t d[4]) {
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat) return NULL;
    matvar_t *v = Mat_VarRead(mat, name);
    double *out = NULL;
    if (v && v->rank <= 4) {
        size_t n = 1;
        *rank = v->rank;
        for (int k = 0; k < 4; k++) d[k] = k < v->rank ? v->dims[k] : 1;
        for (int k = 0; k < v->rank; k++) n *= v->dims[k];
        out = malloc(sizeof *out * (n ? n : 1));
        for (size_t f = 0; f < n; f++) { /* f: column-major index → C-order index */
            size_t rem = f, idx[4];
            for (int k = 0; k < 4; k++) idx[k] = rem % d[k], rem /= d[k];
            size_t c = ((idx[0] * d[1] + idx[1]) * d[2] + idx[2]) * d[3] + idx[3];
            double x;
            switch (v->data_type) {
            case MAT_T_DOUBLE: x = ((const double *)v->data)[f]; break;
            case MAT_T_SINGLE: x = ((const float *)v->data)[f]; break;
            case MAT_T_INT64: x = (double)((const int64_t *)v->data)[f]; break;
            case MAT_T_INT32: x = ((const int32_t *)v->data)[f]; break;
            case MAT_T_UINT8: x = ((const uint8_t *)v->data)[f]; break;
            default: x = NAN;
            }
            out[c] = x;
        }
    }
    if (v) Mat_VarFree(v);
    Mat_Close(mat);
    return out;
}

/* np.unpackbits of the first n bits of a packed byte array given as doubles. */
static inline uint8_t *to_unpack(const double *packed, size_t n) {
    uint8_t *b = malloc(n ? n : 1);
    for (size_t i = 0; i < n; i++) b[i] = ((unsigned)packed[i / 8] >> (7 - i % 8)) & 1u;
    return b;
}

#endif
