/* stages/core/remesh/acvd.c: pyacvd 0.2.10's clustering and dual mesh, from its algorithm.
 *
 * The move test (minimise): for an edge (a, b) with clusters A ≠ B,
 *   e_A = |γ_A + c_b|²/(ρ_A + w_b) + |γ_B − c_b|²/(ρ_B − w_b)   (b moves into A)
 *   e_B = |γ_A − c_a|²/(ρ_A − w_a) + |γ_B + c_a|²/(ρ_B + w_a)   (a moves into B)
 * against E_A + E_B; with both clusters larger than one vertex the larger of e_A, e_B is
 * taken if it is strictly larger than the other and than E_A + E_B; otherwise only the
 * move out of the larger-than-one cluster is considered.  Quirks kept: a cluster seed that
 * finds no free vertex grows from the previous front's first vertex; the disconnected-piece
 * scan stops at the last vertex; statistics are not recomputed after freeing vertices.
 */
#include "stages/core/remesh/acvd.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"

typedef struct acvd {
    int nv, ne, k;
    int *start, *cnt;   /* neighbour lists: nb[start[i] .. start[i]+cnt[i]) */
    int32_t *nb;
    int32_t *edges;     /* ne×2 */
    double *w, *c;      /* vertex weights and weighted points (nv×3) */
    int32_t *cl;        /* clusters */
    double *rho, *gam, *en; /* cluster mass, moment (k×3), energy */
    int *count;
    unsigned char *mod1, *mod2;
} acvd;

geo_acvd_opts geo_acvd_opts_default(void) { return (geo_acvd_opts){100, 10}; }

static void acvd_free(acvd *a) {
    free(a->start); free(a->cnt); free(a->nb); free(a->edges); free(a->w); free(a->c);
    free(a->rho); free(a->gam); free(a->en); free(a->count); free(a->mod1); free(a->mod2);
}

static int build(acvd *a, const double *V, int nv, const int32_t *F, int nf, uf_error *err) {
    size_t n3 = 3 * (size_t)nf;
    a->nv = nv;
    a->start = calloc((size_t)nv + 1, sizeof *a->start);
    a->cnt = calloc((size_t)nv + 1, sizeof *a->cnt);
    a->nb = malloc((2 * n3 + 1) * sizeof *a->nb);
    a->edges = malloc((2 * n3 + 2) * sizeof *a->edges);
    a->w = calloc((size_t)nv + 1, sizeof *a->w);
    a->c = malloc(3 * ((size_t)nv + 1) * sizeof *a->c);
    if (!a->start || !a->cnt || !a->nb || !a->edges || !a->w || !a->c)
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the clustering of %d vertices", nv);
    /* capacity: 2 per incident face (a vertex's distinct neighbours) */
    for (size_t i = 0; i < n3; i++) a->start[F[i] + 1] += 2;
    for (int i = 0; i < nv; i++) a->start[i + 1] += a->start[i];
    for (int f = 0; f < nf; f++)
        for (int j = 0; j < 3; j++) {
            int32_t p = F[3 * f + j], q = F[3 * f + (j + 1) % 3];
            const int32_t *l = a->nb + a->start[p];
            int found = 0;
            for (int s = 0; s < a->cnt[p] && !found; s++) found = l[s] == q;
            if (found) continue;
            a->nb[a->start[p] + a->cnt[p]++] = q;
            a->nb[a->start[q] + a->cnt[q]++] = p;
        }
    a->ne = 0;
    for (int i = 0; i < nv; i++)
        for (int s = 0; s < a->cnt[i]; s++) {
            int32_t j = a->nb[a->start[i] + s];
            if (j > i) {
                a->edges[2 * a->ne] = i;
                a->edges[2 * a->ne + 1] = j;
                a->ne++;
            }
        }
    for (int f = 0; f < nf; f++) {
        const double *p0 = V + 3 * F[3 * f], *p1 = V + 3 * F[3 * f + 1], *p2 = V + 3 * F[3 * f + 2];
        double e0[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e1[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double x[3];
        geo_vec3_cross(e0, e1, x);
        double area = 0.5 * geo_vec3_norm(x);
        for (int j = 0; j < 3; j++) a->w[F[3 * f + j]] += area;
    }
    for (int i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) a->c[3 * i + k] = a->w[i] * V[3 * i + k];
    return 0;
}

static void init_clusters(acvd *a, int32_t *items) {
    int nv = a->nv, k = a->k, lst = 0;
    int32_t *it[2] = {items, items + nv};
    double remain = 0;
    for (int i = 0; i < nv; i++) remain += a->w[i];
    double ct = remain / k;
    for (int i = 0; i < k; i++) {
        double target = remain - ct * (k - i - 1), area = 0;
        int inew = 0;
        for (int j = lst; j < nv; j++)
            if (a->cl[j] == -1) {
                area += a->w[j];
                it[0][0] = j;
                a->cl[j] = i;
                lst = j;
                break;
            }
        int c = 1;
        while (c) {
            int cprev = c, iold = inew;
            inew = 1 - inew;
            c = 0;
            for (int j = 0; j < cprev; j++) {
                int32_t v = it[iold][j];
                for (int s = 0; s < a->cnt[v]; s++) {
                    int32_t u = a->nb[a->start[v] + s];
                    if (a->cl[u] == -1 && a->w[u] + area < target) {
                        area += a->w[u];
                        a->cl[u] = i;
                        it[inew][c++] = u;
                    }
                }
            }
        }
        remain -= area;
    }
}

static void grow_null(acvd *a) {
    int changed = 1;
    while (changed) {
        changed = 0;
        for (int e = 0; e < a->ne; e++) {
            int32_t p = a->edges[2 * e], q = a->edges[2 * e + 1], A = a->cl[p], B = a->cl[q];
            if (A == -1 && B != -1) a->cl[p] = B, changed++;
            else if (B == -1 && A != -1) a->cl[q] = A, changed++;
        }
    }
}

static void nulls_to_zero(acvd *a) {
    for (int i = 0; i < a->nv; i++)
        if (a->cl[i] == -1) a->cl[i] = 0;
}

static double e_with(const acvd *a, int C, int v, double s) {
    const double *g = a->gam + 3 * C, *c = a->c + 3 * v;
    double x = g[0] + s * c[0], y = g[1] + s * c[1], z = g[2] + s * c[2];
    return (x * x + y * y + z * z) / (a->rho[C] + s * a->w[v]);
}

/* Moves vertex v from cluster From to To with the new energies. */
static void move(acvd *a, int v, int From, int To, double eFrom, double eTo) {
    a->mod2[From] = a->mod2[To] = 1;
    a->cl[v] = To;
    a->count[From]--;
    a->count[To]++;
    a->rho[To] += a->w[v];
    a->rho[From] -= a->w[v];
    for (int k = 0; k < 3; k++) a->gam[3 * To + k] += a->c[3 * v + k], a->gam[3 * From + k] -= a->c[3 * v + k];
    a->en[From] = eFrom;
    a->en[To] = eTo;
}

static void minimize(acvd *a, int maxiter) {
    int k = a->k, changed = 1;
    for (int i = 0; i < k; i++) a->mod2[i] = 1;
    for (int iter = 0; changed > 0 && iter < maxiter; iter++) {
        for (int i = 0; i < k; i++) a->mod1[i] = a->mod2[i], a->mod2[i] = 0;
        changed = 0;
        for (int e = 0; e < a->ne; e++) {
            int32_t p = a->edges[2 * e], q = a->edges[2 * e + 1], A = a->cl[p], B = a->cl[q];
            if (A == B || !(a->mod1[A] || a->mod1[B])) continue;
            double eorig = a->en[A] + a->en[B];
            if (a->count[A] > 1 && a->count[B] > 1) {
                double eAwB = e_with(a, A, q, 1), eBnB = e_with(a, B, q, -1), eA = eAwB + eBnB;
                double eAnA = e_with(a, A, p, -1), eBwA = e_with(a, B, p, 1), eB = eAnA + eBwA;
                if (eA > eorig && eA > eB) move(a, q, B, A, eBnB, eAwB), changed++;
                else if (eB > eorig && eB > eA) move(a, p, A, B, eAnA, eBwA), changed++;
            } else if (a->count[A] > 1) {
                double eAnA = e_with(a, A, p, -1), eBwA = e_with(a, B, p, 1);
                if (eAnA + eBwA > eorig) move(a, p, A, B, eAnA, eBwA), changed++;
            } else if (a->count[B] > 1) {
                double eAwB = e_with(a, A, q, 1), eBnB = e_with(a, B, q, -1);
                if (eAwB + eBnB > eorig) move(a, q, B, A, eBnB, eAwB), changed++;
            }
        }
    }
}

/* pyacvd's null_disconnected; front is 2·nv, flags nv + k bytes.  Returns the count freed. */
static int null_disconnected(acvd *a, int32_t *front, unsigned char *flags) {
    int nv = a->nv, k = a->k, checked = 0, lst = 0;
    unsigned char *visited = flags, *vclus = flags + nv;
    memset(flags, 0, (size_t)nv + (size_t)k);
    int32_t *fr[2] = {front, front + nv};
    while (checked < k) {
        int i, seed = -1;
        for (i = lst; i < nv; i++)
            if (!visited[i] && !vclus[a->cl[i]]) {
                seed = i;
                lst = i;
                checked++;
                break;
            }
        if (i >= nv - 1 || seed < 0) break; /* the scan stops at the last vertex (pyacvd) */
        int cur = a->cl[seed], inew = 0, c = 1;
        visited[seed] = 1;
        vclus[cur] = 1;
        fr[0][0] = seed;
        while (c > 0) {
            int cprev = c, iold = inew;
            inew = 1 - inew;
            c = 0;
            for (int j = 0; j < cprev; j++) {
                int32_t v = fr[iold][j];
                for (int s = 0; s < a->cnt[v]; s++) {
                    int32_t u = a->nb[a->start[v] + s];
                    if (a->cl[u] == cur && !visited[u]) fr[inew][c++] = u, visited[u] = 1;
                }
            }
        }
    }
    int nd = 0;
    for (int i = 0; i < nv; i++)
        if (!visited[i]) a->cl[i] = -1, nd++;
    return nd;
}

static int renumber(int32_t *cl, int nv, int k, int32_t *ref) {
    for (int i = 0; i < k; i++) ref[i] = -1;
    int c = 0;
    for (int i = 0; i < nv; i++) {
        if (ref[cl[i]] < 0) ref[cl[i]] = c++;
        cl[i] = ref[cl[i]];
    }
    return c;
}

int geo_acvd_cluster(const double *V, int nv, const int32_t *F, int nf, int k, const geo_acvd_opts *opts,
                     int32_t *clusters, int *n_clusters, int *disconnected, uf_error *err) {
    geo_acvd_opts o = opts ? *opts : geo_acvd_opts_default();
    *n_clusters = 0;
    if (disconnected) *disconnected = 0;
    if (k < 1 || k > nv) return UF_ERR(err, UF_EINVAL, NULL, "cannot make '%d' clusters of %d vertices", k, nv);
    acvd a;
    memset(&a, 0, sizeof a);
    a.k = k;
    a.cl = clusters;
    int32_t *scratch = malloc(2 * (size_t)nv * sizeof *scratch);
    unsigned char *flags = malloc((size_t)nv + (size_t)k);
    a.rho = calloc((size_t)k, sizeof *a.rho);
    a.gam = calloc(3 * (size_t)k, sizeof *a.gam);
    a.en = malloc((size_t)k * sizeof *a.en);
    a.count = calloc((size_t)k, sizeof *a.count);
    a.mod1 = malloc((size_t)k);
    a.mod2 = malloc((size_t)k);
    int rc = build(&a, V, nv, F, nf, err);
    if (!rc && (!scratch || !flags || !a.rho || !a.gam || !a.en || !a.count || !a.mod1 || !a.mod2))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d clusters", k);
    if (rc) goto done;
    for (int i = 0; i < nv; i++) clusters[i] = -1;
    init_clusters(&a, scratch);
    grow_null(&a);
    nulls_to_zero(&a);
    for (int i = 0; i < nv; i++) {
        int C = clusters[i];
        a.rho[C] += a.w[i];
        for (int j = 0; j < 3; j++) a.gam[3 * C + j] += a.c[3 * i + j];
        a.count[C]++;
    }
    for (int C = 0; C < k; C++) {
        const double *g = a.gam + 3 * C;
        a.en[C] = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) / a.rho[C];
    }
    minimize(&a, o.maxiter);
    int nd = null_disconnected(&a, scratch, flags);
    for (int it = 0; nd && it < o.iso_try; it++) {
        grow_null(&a);
        minimize(&a, o.maxiter);
        nulls_to_zero(&a);
        nd = null_disconnected(&a, scratch, flags);
        if (nd) {
            grow_null(&a);
            nulls_to_zero(&a);
        }
    }
    nulls_to_zero(&a); /* only with iso_try = 0 (pyacvd would index out of range) */
    *n_clusters = renumber(clusters, nv, k, scratch);
    if (disconnected) *disconnected = nd > 0;
done:
    acvd_free(&a);
    free(scratch);
    free(flags);
    return rc;
}

static void normalize3(double *v) {
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0) v[0] /= n, v[1] /= n, v[2] /= n;
}

static void face_normal(const double *V, const int32_t *t, double n[3]) {
    const double *p0 = V + 3 * t[0], *p1 = V + 3 * t[1], *p2 = V + 3 * t[2];
    double e0[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double e1[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    geo_vec3_cross(e0, e1, n);
}

static int cmp_row_bytes(const void *pa, const void *pb) { return memcmp(pa, pb, 3 * sizeof(int32_t)); }

int geo_acvd_create_mesh(const double *V, int nv, const int32_t *F, int nf, const int32_t *clusters,
                         int n_clusters, double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err) {
    *Vo = NULL;
    *Fo = NULL;
    *nvo = *nfo = 0;
    int k = n_clusters;
    double *w = calloc((size_t)nv + 1, sizeof *w), *pn = calloc(3 * ((size_t)nv + 1), sizeof *pn);
    double *cw = calloc((size_t)k + 1, sizeof *cw), *cn = calloc(3 * ((size_t)k + 1), sizeof *cn);
    double *P = calloc(3 * ((size_t)k + 1), sizeof *P);
    int32_t *T = malloc(3 * ((size_t)nf + 1) * sizeof *T);
    if (!w || !pn || !cw || !cn || !P || !T) {
        free(w); free(pn); free(cw); free(cn); free(P); free(T);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the mesh of %d clusters", k);
    }
    for (int f = 0; f < nf; f++) {
        double n[3];
        face_normal(V, F + 3 * f, n);
        double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        normalize3(n);
        for (int j = 0; j < 3; j++) {
            int32_t v = F[3 * f + j];
            w[v] += area;
            for (int q = 0; q < 3; q++) pn[3 * v + q] += n[q];
        }
    }
    for (int i = 0; i < nv; i++) {
        int C = clusters[i];
        normalize3(pn + 3 * i);
        cw[C] += w[i];
        for (int q = 0; q < 3; q++) P[3 * C + q] += V[3 * i + q] * w[i], cn[3 * C + q] += pn[3 * i + q] * w[i];
    }
    for (int C = 0; C < k; C++) {
        double d = cw[C] == 0 ? 1 : cw[C];
        for (int q = 0; q < 3; q++) P[3 * C + q] /= d;
        normalize3(cn + 3 * C);
    }
    int m = 0;
    for (int f = 0; f < nf; f++) {
        int32_t a = clusters[F[3 * f]], b = clusters[F[3 * f + 1]], c = clusters[F[3 * f + 2]];
        if (a == b || b == c || a == c) continue;
        int32_t t;
        if (a > b) t = a, a = b, b = t;
        if (b > c) t = b, b = c, c = t;
        if (a > b) t = a, a = b, b = t;
        T[3 * m] = a, T[3 * m + 1] = b, T[3 * m + 2] = c;
        m++;
    }
    qsort(T, (size_t)m, 3 * sizeof *T, cmp_row_bytes);
    int u = 0;
    for (int i = 0; i < m; i++)
        if (!u || memcmp(T + 3 * i, T + 3 * (u - 1), 3 * sizeof *T)) memmove(T + 3 * u++, T + 3 * i, 3 * sizeof *T);
    for (int i = 0; i < u; i++) {
        int32_t *t = T + 3 * i;
        double s[3], n[3];
        for (int q = 0; q < 3; q++) s[q] = cn[3 * t[0] + q] + cn[3 * t[1] + q] + cn[3 * t[2] + q];
        double sn = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        face_normal(P, t, n);
        if ((s[0] * n[0] + s[1] * n[1] + s[2] * n[2]) / sn < 0) {
            int32_t x = t[0];
            t[0] = t[2];
            t[2] = x;
        }
    }
    free(w); free(pn); free(cw); free(cn);
    *Vo = P;
    *nvo = k;
    *Fo = T;
    *nfo = u;
    return 0;
}
