/* stages/core/remesh/upsample.c: midpoint (inplane), Loop and false-barycentric subdivision with
 * libigl's vertex and face order.
 *
 * The edge twins come from sorting the 3·nf face edges by their undirected key; a group of
 * exactly two is a twin pair (libigl's triangle_triangle_adjacency on a manifold mesh).
 * Edge ids then follow the scan order of upsample.h.  Loop weights are applied to the old
 * positions (S·V with libigl's S), so the result does not depend on evaluation order.
 */
#include "stages/core/remesh/upsample.h"

#include <stdlib.h>
#include <string.h>

typedef struct fedge {
    int64_t key; /* min·2^31 + max */
    int32_t fe;  /* 3·face + j */
} fedge;

static int cmp_fedge(const void *pa, const void *pb) {
    const fedge *a = pa, *b = pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return (a->fe > b->fe) - (a->fe < b->fe);
}

int geo_upsample_method_parse(const char *name, geo_upsample_method *out, uf_error *err) {
    static const char *const names[] = {"inplane", "loop", "barycenter"};
    for (int i = 0; i < 3; i++)
        if (name && !strcmp(name, names[i])) {
            *out = (geo_upsample_method)i;
            return 0;
        }
    return UF_ERR(err, UF_EINVAL, NULL, "unknown upsample method '%s' (expected 'inplane', 'loop' or 'barycenter')",
                  name ? name : "(null)");
}

/* twin[3f+j] = 3g+k of the neighbouring face edge, or -1. */
static int edge_twins(const int32_t *F, int nf, int32_t *twin, uf_error *err) {
    size_t n = 3 * (size_t)nf;
    fedge *e = malloc((n ? n : 1) * sizeof *e);
    if (!e) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu face edges", n);
    for (size_t i = 0; i < n; i++) {
        int32_t a = F[i], b = F[i - i % 3 + (i % 3 + 1) % 3];
        int32_t lo = a < b ? a : b, hi = a < b ? b : a;
        e[i].key = ((int64_t)lo << 31) | hi;
        e[i].fe = (int32_t)i;
        twin[i] = -1;
    }
    qsort(e, n, sizeof *e, cmp_fedge);
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && e[j].key == e[i].key) j++;
        if (j - i == 2) {
            twin[e[i].fe] = e[i + 1].fe;
            twin[e[i + 1].fe] = e[i].fe;
        }
        i = j;
    }
    free(e);
    return 0;
}

static int alloc_out(int nv, int nf, double **Vo, int32_t **Fo, uf_error *err) {
    *Vo = malloc((nv ? (size_t)nv : 1) * 3 * sizeof **Vo);
    *Fo = malloc((nf ? (size_t)nf : 1) * 3 * sizeof **Fo);
    if (!*Vo || !*Fo) {
        free(*Vo);
        free(*Fo);
        *Vo = NULL;
        *Fo = NULL;
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a subdivided mesh of %d vertices", nv);
    }
    return 0;
}

static int barycentric(const double *V, int nv, const int32_t *F, int nf, double **Vo, int *nvo, int32_t **Fo,
                       int *nfo, uf_error *err) {
    if ((long long)nv + nf > 0x3fffffff || 3LL * nf > 0x3fffffff)
        return UF_ERR(err, UF_ENOMEM, NULL, "subdividing %d faces would exceed the mesh size limit", nf);
    int rc = alloc_out(nv + nf, 3 * nf, Vo, Fo, err);
    if (rc) return rc;
    memcpy(*Vo, V, (size_t)nv * 3 * sizeof *V);
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        double *g = *Vo + 3 * ((size_t)nv + f);
        for (int k = 0; k < 3; k++) g[k] = (V[3 * t[0] + k] + V[3 * t[1] + k] + V[3 * t[2] + k]) / 3.0;
        int32_t c = nv + f, *o = *Fo + 9 * (size_t)f;
        int32_t rows[9] = {t[0], t[1], c, t[1], t[2], c, t[2], t[0], c};
        memcpy(o, rows, sizeof rows);
    }
    *nvo = nv + nf;
    *nfo = 3 * nf;
    return 0;
}

/* Loop's new positions of the old vertices (into W, nv×3), from the old positions V. */
static int loop_even(const double *V, int nv, const int32_t *F, int nf, const int32_t *twin, double *W,
                     uf_error *err) {
    int *val = calloc((size_t)nv + 1, sizeof *val), *nb = malloc(2 * ((size_t)nv + 1) * sizeof *nb);
    double *sum = calloc(3 * ((size_t)nv + 1), sizeof *sum);
    if (!val || !nb || !sum) {
        free(val); free(nb); free(sum);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for loop subdivision");
    }
    for (size_t i = 0; i < 2 * (size_t)nv; i++) nb[i] = -1;
    /* valence and neighbour sums over unique undirected edges: count each edge from the face
     * edge that owns it (no twin, or the lower index of the pair) */
    for (size_t i = 0; i < 3 * (size_t)nf; i++) {
        int32_t a = F[i], b = F[i - i % 3 + (i % 3 + 1) % 3];
        if (twin[i] >= 0 && twin[i] < (int32_t)i) continue;
        val[a]++, val[b]++;
        for (int k = 0; k < 3; k++) sum[3 * a + k] += V[3 * b + k], sum[3 * b + k] += V[3 * a + k];
        if (twin[i] < 0) { /* boundary edge: remember up to two boundary neighbours */
            int32_t p[2] = {a, b};
            for (int s = 0; s < 2; s++) {
                int32_t u = p[s], w = p[1 - s];
                if (nb[2 * u] < 0) nb[2 * u] = w;
                else if (nb[2 * u + 1] < 0) nb[2 * u + 1] = w;
            }
        }
    }
    for (int v = 0; v < nv; v++) {
        double *w = W + 3 * v;
        const double *x = V + 3 * v;
        if (nb[2 * v] >= 0) {
            int32_t b1 = nb[2 * v], b2 = nb[2 * v + 1] >= 0 ? nb[2 * v + 1] : nb[2 * v];
            for (int k = 0; k < 3; k++) w[k] = 0.75 * x[k] + 0.125 * V[3 * b1 + k] + 0.125 * V[3 * b2 + k];
        } else if (val[v] > 0) {
            double n = val[v], beta = val[v] == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
            for (int k = 0; k < 3; k++) w[k] = (1.0 - n * beta) * x[k] + beta * sum[3 * v + k];
        } else {
            memcpy(w, x, 3 * sizeof *x);
        }
    }
    free(val); free(nb); free(sum);
    return 0;
}

int geo_upsample(const double *V, int nv, const int32_t *F, int nf, geo_upsample_method method, double **Vo,
                 int *nvo, int32_t **Fo, int *nfo, uf_error *err) {
    *Vo = NULL;
    *Fo = NULL;
    *nvo = *nfo = 0;
    if (method == GEO_UPSAMPLE_BARYCENTER) return barycentric(V, nv, F, nf, Vo, nvo, Fo, nfo, err);
    if (4LL * nf > 0x3fffffff || (long long)nv + 3LL * nf > 0x3fffffff)
        return UF_ERR(err, UF_ENOMEM, NULL, "subdividing %d faces would exceed the mesh size limit", nf);
    size_t n = 3 * (size_t)nf;
    int32_t *twin = malloc((n ? n : 1) * sizeof *twin), *id = malloc((n ? n : 1) * sizeof *id);
    if (!twin || !id) {
        free(twin); free(id);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu face edges", n);
    }
    int rc = edge_twins(F, nf, twin, err);
    int ne = 0;
    if (!rc) {
        for (size_t i = 0; i < n; i++) id[i] = -1;
        for (size_t i = 0; i < n; i++)
            if (id[i] < 0) {
                id[i] = ne;
                if (twin[i] >= 0) id[twin[i]] = ne;
                ne++;
            }
        rc = alloc_out(nv + ne, 4 * nf, Vo, Fo, err);
    }
    if (!rc && method == GEO_UPSAMPLE_LOOP) rc = loop_even(V, nv, F, nf, twin, *Vo, err);
    else if (!rc) memcpy(*Vo, V, (size_t)nv * 3 * sizeof *V);
    if (rc) {
        free(*Vo); free(*Fo);
        *Vo = NULL; *Fo = NULL;
        free(twin); free(id);
        return rc;
    }
    double *W = *Vo;
    for (size_t i = 0; i < n; i++) {
        if (twin[i] >= 0 && twin[i] < (int32_t)i) continue; /* written from its twin */
        size_t f = i / 3, j = i % 3;
        int32_t a = F[i], b = F[3 * f + (j + 1) % 3];
        double *m = W + 3 * ((size_t)nv + id[i]);
        if (method == GEO_UPSAMPLE_LOOP && twin[i] >= 0) {
            size_t g = (size_t)twin[i] / 3, k = (size_t)twin[i] % 3;
            int32_t c = F[3 * f + (j + 2) % 3], d = F[3 * g + (k + 2) % 3];
            for (int q = 0; q < 3; q++)
                m[q] = 0.375 * (V[3 * a + q] + V[3 * b + q]) + 0.125 * (V[3 * c + q] + V[3 * d + q]);
        } else {
            for (int q = 0; q < 3; q++) m[q] = 0.5 * V[3 * a + q] + 0.5 * V[3 * b + q];
        }
    }
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        int32_t m0 = nv + id[3 * f], m1 = nv + id[3 * f + 1], m2 = nv + id[3 * f + 2];
        int32_t rows[12] = {t[0], m0, m2, t[1], m1, m0, m0, m1, m2, m1, t[2], m2};
        memcpy(*Fo + 12 * (size_t)f, rows, sizeof rows);
    }
    *nvo = nv + ne;
    *nfo = 4 * nf;
    free(twin);
    free(id);
    return 0;
}
