/* stages/core/sparse/laplacian.c: cotangent Laplacian and barycentric mass (libigl 2.5.0 semantics).
 *
 * The pattern is built once from the faces (each edge both ways plus the diagonal, columns
 * sorted); the values are then summed face by face, locating each entry by binary search
 * in its column, so that a rebuild on new positions (plain MCF) reuses the pattern.
 */
#include "stages/core/sparse/laplacian.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"

static int cmp_int(const void *a, const void *b) {
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

int geo_laplacian_pattern(int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err) {
    geo_csc_free(out);
    if (nv < 0 || nf < 0) return UF_ERR(err, UF_EINVAL, NULL, "negative mesh size");
    for (long k = 0; k < 3L * nf; k++)
        if (F[k] < 0 || F[k] >= nv)
            return UF_ERR(err, UF_EINVAL, NULL, "face %ld has vertex index %d out of range [0, %d)",
                          k / 3, (int)F[k], nv);
    /* column j receives: itself, and both ends of every face edge at j (duplicates merged) */
    int *cnt = calloc((size_t)nv + 1, sizeof *cnt);
    int *tmp = malloc(sizeof *tmp * ((size_t)nv + 6u * (size_t)nf + 1));
    if (!cnt || !tmp) {
        free(cnt);
        free(tmp);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Laplacian of %d vertices", nv);
    }
    for (int j = 0; j < nv; j++) cnt[j + 1] = 1;
    for (int f = 0; f < nf; f++)
        for (int c = 0; c < 3; c++) cnt[F[3 * f + c] + 1] += 2;
    for (int j = 0; j < nv; j++) cnt[j + 1] += cnt[j];
    int *fill = malloc(sizeof *fill * ((size_t)nv + 1));
    if (!fill) {
        free(cnt);
        free(tmp);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Laplacian of %d vertices", nv);
    }
    memcpy(fill, cnt, sizeof *fill * (size_t)nv);
    for (int j = 0; j < nv; j++) tmp[fill[j]++] = j;
    for (int f = 0; f < nf; f++)
        for (int c = 0; c < 3; c++) {
            int a = F[3 * f + c], b = F[3 * f + (c + 1) % 3], d = F[3 * f + (c + 2) % 3];
            tmp[fill[a]++] = b;
            tmp[fill[a]++] = d;
        }
    /* sort and dedupe each column in place, compacting */
    int w = 0;
    out->p = malloc(sizeof *out->p * ((size_t)nv + 1));
    if (!out->p) {
        free(cnt), free(tmp), free(fill);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Laplacian of %d vertices", nv);
    }
    out->p[0] = 0;
    for (int j = 0; j < nv; j++) {
        int b = cnt[j], e = cnt[j + 1];
        qsort(tmp + b, (size_t)(e - b), sizeof *tmp, cmp_int);
        for (int k = b; k < e; k++)
            if (k == b || tmp[k] != tmp[k - 1]) tmp[w++] = tmp[k];
        out->p[j + 1] = w;
    }
    free(cnt);
    free(fill);
    out->n = nv;
    out->i = malloc(sizeof *out->i * ((size_t)w + 1));
    out->x = calloc((size_t)w + 1, sizeof *out->x);
    if (!out->i || !out->x) {
        free(tmp);
        geo_csc_free(out);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a Laplacian of %d vertices", nv);
    }
    memcpy(out->i, tmp, sizeof *out->i * (size_t)w);
    free(tmp);
    return 0;
}

/* position of row r in column j (it must be there) */
static int locate(const geo_csc *A, int r, int j) {
    int lo = A->p[j], hi = A->p[j + 1] - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (A->i[mid] < r) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static double dist2(const double *p, const double *q) {
    double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    return dx * dx + dy * dy + dz * dz;
}

/* Per face, squared lengths l2[e] of the edge opposite corner e, and doubled area A2:
 *   C_e = (l2[e+1] + l2[e+2] − l2[e]) / (4·A2) = ½ cot(angle at corner e);
 * edge e joins corners (e+1, e+2); L_sd += C_e, L_ds += C_e, L_ss −= C_e, L_dd −= C_e. */
void geo_cotmatrix_values(const double *V, const int32_t *F, int nf, geo_csc *L) {
    memset(L->x, 0, sizeof *L->x * (size_t)L->p[L->n]);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        double l2[3];
        for (int e = 0; e < 3; e++) l2[e] = dist2(V + 3 * t[(e + 1) % 3], V + 3 * t[(e + 2) % 3]);
        double A2 = geo_doublearea_heron(sqrt(l2[0]), sqrt(l2[1]), sqrt(l2[2]));
        for (int e = 0; e < 3; e++) {
            double C = (l2[(e + 1) % 3] + l2[(e + 2) % 3] - l2[e]) / (4.0 * A2);
            int s = t[(e + 1) % 3], d = t[(e + 2) % 3];
            L->x[locate(L, s, d)] += C;
            L->x[locate(L, d, s)] += C;
            L->x[locate(L, s, s)] -= C;
            L->x[locate(L, d, d)] -= C;
        }
    }
}

int geo_cotmatrix(const double *V, int nv, const int32_t *F, int nf, geo_csc *out, uf_error *err) {
    int rc = geo_laplacian_pattern(nv, F, nf, out, err);
    if (rc) return rc;
    geo_cotmatrix_values(V, F, nf, out);
    return 0;
}

void geo_massmatrix_barycentric(const double *V, int nv, const int32_t *F, int nf, double *M) {
    for (int j = 0; j < nv; j++) M[j] = 0.0;
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        double A2 = geo_doublearea_heron(sqrt(dist2(V + 3 * t[1], V + 3 * t[2])),
                                         sqrt(dist2(V + 3 * t[2], V + 3 * t[0])),
                                         sqrt(dist2(V + 3 * t[0], V + 3 * t[1])));
        for (int c = 0; c < 3; c++) M[t[c]] += A2 / 6.0;
    }
}
