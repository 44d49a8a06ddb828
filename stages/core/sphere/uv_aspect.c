/* stages/core/sphere/uv_aspect.c: resize + Beltrami score + bounded Brent search (uv_aspect.h). */
#include "stages/core/sphere/uv_aspect.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/fminbound.h"

/* ndimage 'mirror' extension: … c b | a b c d | c b … */
static int mirror(int k, int n) {
    if (n == 1) return 0;
    int period = 2 * (n - 1);
    k %= period;
    if (k < 0) k += period;
    return k < n ? k : period - k;
}

void geo_uv_resize_width(const double *S, int M, int n, int w, double *out) {
    double factor = (double)n / (double)w;
    double sigma = w < n ? fmax(0.0, (factor - 1.0) / 2.0) : 0.0;
    int rad = sigma > 1e-15 ? (int)(4.0 * sigma + 0.5) : 0;
    double *kern = malloc(sizeof *kern * (size_t)(2 * rad + 1));
    double *line = malloc(sizeof *line * (size_t)n);
    if (!kern || !line) { /* tiny; callers size-check first */
        free(kern), free(line);
        for (size_t k = 0; k < (size_t)M * (size_t)w * 3; k++) out[k] = NAN;
        return;
    }
    double ks = 0;
    for (int t = -rad; t <= rad; t++) ks += kern[t + rad] = exp(-0.5 * (double)t * t / (sigma * sigma + (rad == 0)));
    for (int t = 0; t <= 2 * rad; t++) kern[t] /= ks;
    for (int i = 0; i < M; i++)
        for (int ch = 0; ch < 3; ch++) {
            const double *src = S + (size_t)i * (size_t)n * 3 + (size_t)ch;
            for (int j = 0; j < n; j++) {
                double s = 0;
                if (rad == 0) s = src[3 * (size_t)j];
                else
                    for (int t = -rad; t <= rad; t++) s += kern[t + rad] * src[3 * (size_t)mirror(j + t, n)];
                line[j] = s;
            }
            for (int j = 0; j < w; j++) {
                double x = ((double)j + 0.5) * factor - 0.5, x0 = floor(x), fr = x - x0;
                int a = mirror((int)x0, n), b = mirror((int)x0 + 1, n);
                out[((size_t)i * (size_t)w + (size_t)j) * 3 + (size_t)ch] = (1.0 - fr) * line[a] + fr * line[b];
            }
        }
    free(kern), free(line);
}

/* numpy.gradient of S along rows (dr = 1, 0) or columns at (i, j), channel c. */
static double grad(const double *S, int M, int w, int i, int j, int c, int along_rows) {
#define AT(r, q) S[((size_t)(r) * (size_t)w + (size_t)(q)) * 3 + (size_t)c]
    if (along_rows) {
        if (i == 0) return AT(1, j) - AT(0, j);
        if (i == M - 1) return AT(M - 1, j) - AT(M - 2, j);
        return (AT(i + 1, j) - AT(i - 1, j)) / 2.0;
    }
    if (j == 0) return AT(i, 1) - AT(i, 0);
    if (j == w - 1) return AT(i, w - 1) - AT(i, w - 2);
    return (AT(i, j + 1) - AT(i, j - 1)) / 2.0;
#undef AT
}

double geo_uv_beltrami_score(const double *S, int M, int w) {
    double sum = 0;
    long cnt = 0;
    for (int i = 0; i < M; i++)
        for (int j = 0; j < w; j++) {
            double r[3], q[3];
            for (int c = 0; c < 3; c++) r[c] = grad(S, M, w, i, j, c, 1), q[c] = grad(S, M, w, i, j, c, 0);
            double E = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], G = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
            double Fm = r[0] * q[0] + r[1] * q[1] + r[2] * q[2];
            double den = E + G + 2.0 * sqrt(E * G - Fm * Fm) + 1e-12;
            double re = (E - G) / den, im = 2.0 * Fm / den, a = hypot(re, im), m2 = a * a;
            if (!isnan(m2)) sum += m2, cnt++;
        }
    return cnt ? sum / (double)cnt : NAN;
}

typedef struct score_ctx { const double *S; int M, n; double *buf; } score_ctx;

static double score_at(double h, void *vctx) {
    score_ctx *c = vctx;
    int w = (int)(h * c->M);
    if (w < 2) return INFINITY;
    geo_uv_resize_width(c->S, c->M, c->n, w, c->buf);
    return geo_uv_beltrami_score(c->buf, c->M, w);
}

int geo_uv_beltrami_opt(const double *S, int M, int n, double lo, double hi, double *h_opt,
                        int *n_evals, uf_error *err) {
    if (!(lo > 0 && hi > lo) || M < 2 || n < 2)
        return UF_ERR(err, UF_EINVAL, NULL, "the beltrami search needs 0 < lo < hi and a map of at least 2x2");
    double wmax = hi * M + 1;
    if (wmax > 1e7) return UF_ERR(err, UF_EINVAL, NULL, "the beltrami search range '%g' is too wide", hi);
    score_ctx c = {S, M, n, malloc(sizeof(double) * 3 * (size_t)M * (size_t)wmax)};
    if (!c.buf) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the resized uv map");
    *h_opt = geo_fminbound(score_at, &c, lo, hi, 1e-5, 500, n_evals);
    free(c.buf);
    return 0;
}
