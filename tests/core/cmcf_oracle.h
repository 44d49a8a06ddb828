/* tests/core/cmcf_oracle.h: reading u-Unwrap3D's oracle MAT files (matio) for the cMCF
 * tests: a named variable as doubles (any numeric class), with its dims. */
#ifndef UF_TESTS_CORE_CMCF_ORACLE_H
#define UF_TESTS_CORE_CMCF_ORACLE_H

#include <math.h>
#include <matio.h>
#include <stdlib.h>
#include <string.h>

/* Returns a malloc'd array of the variable's elements as double (column-major), count in
 * *n and dims in d[0..2] (1 when absent); NULL when the file or variable is missing. */
static inline double *ox_read(const char *path, const char *name, size_t *n, size_t d[3]) {
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat) return NULL;
    matvar_t *v = Mat_VarRead(mat, name);
    double *out = NULL;
    if (v) {
        size_t cnt = 1;
        d[0] = d[1] = d[2] = 1;
        for (int k = 0; k < v->rank; k++) cnt *= v->dims[k], d[k < 3 ? k : 2] = v->dims[k];
        out = malloc(sizeof *out * (cnt ? cnt : 1));
        for (size_t i = 0; i < cnt; i++) {
            switch (v->data_type) {
            case MAT_T_DOUBLE: out[i] = ((const double *)v->data)[i]; break;
            case MAT_T_INT64: out[i] = (double)((const long long *)v->data)[i]; break;
            case MAT_T_INT32: out[i] = ((const int *)v->data)[i]; break;
            default: out[i] = NAN;
            }
        }
        *n = cnt;
        Mat_VarFree(v);
    }
    Mat_Close(mat);
    return out;
}

#endif
