/* stages/core/topography/uv_smooth.c: spherical padding and separable box smoothing of a uv grid
 * of vectors (see uv_smooth.h).
 *
 * The padded grid is materialised once per call (its rows are read 2w+1 times), the row pass
 * runs only on the columns the column pass reads, and the column pass only on the central
 * block: the kept samples never see an array boundary, as in the reference (pad 3w > w).
 */
#include "stages/core/topography/uv_smooth.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct geo_topo_uv_smoother {
    int M, N, w, p, antipodal;
    int PM, PN;     /* padded sizes M + 2p, N + 2p */
    double *ext;    /* PM × PN × 3 */
    double *rows;   /* M × (N + 2w) × 3: the row pass on the central rows */
};

geo_topo_uv_smoother *geo_topo_uv_smoother_new(int M, int N, int w, int antipodal, uf_error *err) {
    if (M < 2 || N < 2) {
        UF_ERR(err, UF_EINVAL, NULL, "the uv grid must be at least 2x2, got %dx%d", M, N);
        return NULL;
    }
    if (w < 0 || (long)3 * w > N || (long)3 * w + 1 > M) {
        UF_ERR(err, UF_EINVAL, NULL,
               "smoothing half-window '%d' is too wide for a %dx%d uv grid (needs 3*w <= %d and 3*w + 1 <= %d)", w, M,
               N, N, M);
        return NULL;
    }
    geo_topo_uv_smoother *s = calloc(1, sizeof *s);
    if (!s) goto nomem;
    *s = (geo_topo_uv_smoother){M, N, w, 3 * w, antipodal != 0, M + 6 * w, N + 6 * w, NULL, NULL};
    s->ext = malloc(sizeof *s->ext * 3 * (size_t)s->PM * (size_t)s->PN);
    s->rows = malloc(sizeof *s->rows * 3 * (size_t)M * (size_t)(N + 2 * w));
    if (!s->ext || !s->rows) goto nomem;
    return s;
nomem:
    geo_topo_uv_smoother_free(s);
    UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the uv smoothing of a %dx%d grid", M, N);
    return NULL;
}

void geo_topo_uv_smoother_free(geo_topo_uv_smoother *s) {
    if (!s) return;
    free(s->ext);
    free(s->rows);
    free(s);
}

static inline int mod(int a, int n) {
    int r = a % n;
    return r < 0 ? r + n : r;
}

/* One padded row rp: its source row and whether the columns run reversed (a pole crossing). */
static void row_source(const geo_topo_uv_smoother *s, int rp, int *r, int *flip) {
    const int p = s->p, M = s->M;
    if (rp < p) *r = p - rp, *flip = 1;
    else if (rp >= p + M) *r = M - 2 - (rp - p - M), *flip = 1;
    else *r = rp - p, *flip = 0;
}

/* The reference's padding: period N, pole rows read at column N−1−c. */
static void pad_reference(const geo_topo_uv_smoother *s, const double *x, double *ext) {
    const int p = s->p, N = s->N, PN = s->PN;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (int rp = 0; rp < s->PM; rp++) {
        int r, flip;
        row_source(s, rp, &r, &flip);
        for (int cp = 0; cp < PN; cp++) {
            const int c = mod((flip ? PN - 1 - cp : cp) - p, N);
            memcpy(ext + 3 * ((size_t)rp * PN + cp), x + 3 * ((size_t)r * N + c), 3 * sizeof *x);
        }
    }
}

/* The option: period N−1, pole rows read half a turn away (interpolated for odd N−1). */
static void pad_antipodal(const geo_topo_uv_smoother *s, const double *x, double *ext) {
    const int p = s->p, N = s->N, PN = s->PN, T = N - 1;
    const double half = 0.5 * T;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (int rp = 0; rp < s->PM; rp++) {
        int r, flip;
        row_source(s, rp, &r, &flip);
        const double *row = x + 3 * (size_t)r * N;
        for (int cp = 0; cp < PN; cp++) {
            double *e = ext + 3 * ((size_t)rp * PN + cp);
            const int c = cp - p;
            if (!flip) {
                const int cs = (c >= 0 && c <= N - 1) ? c : mod(c, T);
                memcpy(e, row + 3 * cs, 3 * sizeof *x);
                continue;
            }
            double q = fmod((double)c + half, (double)T);
            if (q < 0) q += T;
            const int i0 = (int)floor(q);
            const double f = q - i0;
            for (int k = 0; k < 3; k++) e[k] = (1.0 - f) * row[3 * i0 + k] + f * row[3 * (i0 + 1) + k];
        }
    }
}

void geo_topo_uv_pad(const geo_topo_uv_smoother *s, const double *x, double *ext) {
    if (s->antipodal) pad_antipodal(s, x, ext);
    else pad_reference(s, x, ext);
}

void geo_topo_uv_smooth(geo_topo_uv_smoother *s, const double *x, double *out) {
    const int M = s->M, N = s->N, w = s->w, p = s->p, PN = s->PN, RW = N + 2 * w;
    if (w == 0) {
        if (out != x) memcpy(out, x, sizeof *x * 3 * (size_t)M * N);
        return;
    }
    const double b = 1.0 / (double)(2 * w + 1);
    geo_topo_uv_pad(s, x, s->ext);
    /* along axis 0: central rows, the columns p−w .. p+N+w−1 */
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (int r = 0; r < M; r++)
        for (int c = 0; c < RW; c++)
            for (int k = 0; k < 3; k++) {
                const double *e = s->ext + 3 * ((size_t)(r + p) * PN + (c + p - w)) + k;
                const size_t step = 3 * (size_t)PN;
                double y = e[0] * b;
                for (int j = w; j >= 1; j--) y += (e[-(ptrdiff_t)(j * step)] + e[j * step]) * b;
                s->rows[3 * ((size_t)r * RW + c) + k] = y;
            }
    /* along axis 1: the central block */
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (int r = 0; r < M; r++)
        for (int c = 0; c < N; c++)
            for (int k = 0; k < 3; k++) {
                const double *e = s->rows + 3 * ((size_t)r * RW + (c + w)) + k;
                double y = e[0] * b;
                for (int j = w; j >= 1; j--) y += (e[-3 * j] + e[3 * j]) * b;
                out[3 * ((size_t)r * N + c) + k] = y;
            }
}
