/* stages/core/sparse/intrinsic_mass.c: intrinsic Delaunay lumped mass on a halfedge structure of
 * implicit faces (halfedge h = corner h%3 of face h/3, from that corner to the next).
 *
 * A flip of halfedge h (a→b in face A = (a,b,c)) with twin t (b→a in face B = (b,a,d))
 * replaces edge a–b by c–d: A becomes (b,c,d), B becomes (c,a,d).  The new length comes from
 * the diamond laid flat: a at the origin, b on the x axis, c above and d below at heights
 * dblA/l_ab (Kahan's Heron), x by the law of cosines.
 */
#include "stages/core/sparse/intrinsic_mass.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"

struct geo_intrinsic {
    int nv, nh;
    int32_t *vert0, *twin0; /* the input's connectivity */
    int32_t *vert, *twin;   /* the working copy, flipped */
    double *len;            /* nh lengths (equal on twins) */
    int32_t *stack;         /* nh + 4 */
};

static int nxt(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
static int prv(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

typedef struct hkey { int32_t lo, hi, h; } hkey;

static int cmp_key(const void *x, const void *y) {
    const hkey *a = x, *b = y;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->h > b->h) - (a->h < b->h);
}

void geo_intrinsic_free(geo_intrinsic *g) {
    if (!g) return;
    free(g->vert0), free(g->twin0), free(g->vert), free(g->twin), free(g->len), free(g->stack);
    free(g);
}

geo_intrinsic *geo_intrinsic_new(const int32_t *F, int nf, int nv, uf_error *err) {
    geo_intrinsic *g = calloc(1, sizeof *g);
    int nh = 3 * nf;
    hkey *k = malloc(sizeof *k * (size_t)(nh ? nh : 1));
    if (g) {
        g->nv = nv, g->nh = nh;
        g->vert0 = malloc(sizeof(int32_t) * (size_t)nh), g->twin0 = malloc(sizeof(int32_t) * (size_t)nh);
        g->vert = malloc(sizeof(int32_t) * (size_t)nh), g->twin = malloc(sizeof(int32_t) * (size_t)nh);
        g->len = malloc(sizeof(double) * (size_t)nh), g->stack = malloc(sizeof(int32_t) * (size_t)(nh + 4));
    }
    if (!g || !k || !g->vert0 || !g->twin0 || !g->vert || !g->twin || !g->len || !g->stack) {
        free(k), geo_intrinsic_free(g);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf);
        return NULL;
    }
    for (int h = 0; h < nh; h++) {
        int a = F[h], b = F[nxt(h)];
        if (a < 0 || a >= nv || a == b) {
            free(k), geo_intrinsic_free(g);
            UF_ERR(err, UF_EINVAL, NULL, "face %d has a bad or repeated vertex index", h / 3);
            return NULL;
        }
        g->vert0[h] = a;
        k[h].lo = a < b ? a : b, k[h].hi = a < b ? b : a, k[h].h = h;
    }
    qsort(k, (size_t)nh, sizeof *k, cmp_key);
    int bad = -1;
    for (int q = 0; q < nh && bad < 0; q += 2) {
        int ok = q + 1 < nh && k[q + 1].lo == k[q].lo && k[q + 1].hi == k[q].hi &&
                 (q + 2 >= nh || k[q + 2].lo != k[q].lo || k[q + 2].hi != k[q].hi) &&
                 g->vert0[k[q].h] != g->vert0[k[q + 1].h];
        if (!ok) bad = q;
        else g->twin0[k[q].h] = k[q + 1].h, g->twin0[k[q + 1].h] = k[q].h;
    }
    if (bad >= 0) {
        UF_ERR(err, UF_EINVAL, NULL, "edge %d-%d is not shared by exactly two consistently oriented faces",
               (int)k[bad].lo, (int)k[bad].hi);
        free(k), geo_intrinsic_free(g);
        return NULL;
    }
    free(k);
    return g;
}

static double half_cot(const geo_intrinsic *g, int h) {
    double lij = g->len[h], ljk = g->len[nxt(h)], lki = g->len[prv(h)];
    return (ljk * ljk + lki * lki - lij * lij) / (4.0 * geo_doublearea_heron(lij, ljk, lki));
}

/* flips the edge of h; −1 (nothing changed) when a new triangle would be numerically flat */
static int flip(geo_intrinsic *g, int h) {
    int t = g->twin[h], h1 = nxt(h), h2 = prv(h), t1 = nxt(t), t2 = prv(t);
    int vc = g->vert[h2], vd = g->vert[t2];
    double lab = g->len[h], lbc = g->len[h1], lca = g->len[h2], lad = g->len[t1], ldb = g->len[t2];
    double cx = (lab * lab + lca * lca - lbc * lbc) / (2 * lab), cy = geo_doublearea_heron(lab, lbc, lca) / lab;
    double dx = (lab * lab + lad * lad - ldb * ldb) / (2 * lab), dy = -geo_doublearea_heron(lab, lad, ldb) / lab;
    double lcd = hypot(cx - dx, cy - dy);
    double a1 = geo_doublearea_heron(lbc, lcd, ldb), a2 = geo_doublearea_heron(lca, lad, lcd);
    if (!(a1 > 1e-12 * (lbc + lcd + ldb) * (lbc + lcd + ldb)) || !(a2 > 1e-12 * (lca + lad + lcd) * (lca + lad + lcd)))
        return -1;
    /* A = (b→c, c→d, d→b) in slots A0..A2; B = (c→a, a→d, d→c) in slots B0..B2 */
    int A = 3 * (h / 3), B = 3 * (t / 3);
    int from[4] = {h1, t2, h2, t1}, to[4] = {A, A + 2, B, B + 1}, vv[4], tw[4];
    double ll[4];
    for (int q = 0; q < 4; q++) vv[q] = g->vert[from[q]], tw[q] = g->twin[from[q]], ll[q] = g->len[from[q]];
    for (int q = 0; q < 4; q++)
        for (int r = 0; r < 4; r++)
            if (tw[q] == from[r]) {
                tw[q] = to[r];
                break;
            }
    for (int q = 0; q < 4; q++) g->vert[to[q]] = vv[q], g->twin[to[q]] = tw[q], g->len[to[q]] = ll[q];
    for (int q = 0; q < 4; q++) g->twin[tw[q]] = to[q];
    g->vert[A + 1] = vc, g->twin[A + 1] = B + 2, g->len[A + 1] = lcd;
    g->vert[B + 2] = vd, g->twin[B + 2] = A + 1, g->len[B + 2] = lcd;
    return 0;
}

/* Lawson: every edge once (ascending slot), then the four outer edges after each flip. */
static long flip_to_delaunay(geo_intrinsic *g) {
    long top = 0, flips = 0, cap = g->nh + 4, guard = 200L * g->nh + 1000;
    for (int h = g->nh - 1; h >= 0; h--)
        if (h < g->twin[h]) g->stack[top++] = h;
    while (top > 0 && guard-- > 0) {
        int h = g->stack[--top], t = g->twin[h];
        if (h / 3 == t / 3) continue;
        if (!(half_cot(g, h) + half_cot(g, t) < -1e-6) || flip(g, h)) continue;
        flips++;
        if (top + 4 > cap) { /* more pending entries than halfedges: grow */
            int32_t *s = realloc(g->stack, sizeof *s * (size_t)(2 * cap));
            if (!s) return -1;
            g->stack = s, cap *= 2;
        }
        int A = 3 * (h / 3), B = 3 * (t / 3);
        g->stack[top++] = A, g->stack[top++] = A + 2, g->stack[top++] = B, g->stack[top++] = B + 1;
    }
    return flips;
}

int geo_intrinsic_delaunay_mass(geo_intrinsic *g, const double *V, double mollify_factor, double *M, long *flips,
                                uf_error *err) {
    if (!(mollify_factor >= 0)) return UF_ERR(err, UF_EINVAL, NULL, "'mollify_factor' must be >= 0, got %g", mollify_factor);
    memcpy(g->vert, g->vert0, sizeof(int32_t) * (size_t)g->nh);
    memcpy(g->twin, g->twin0, sizeof(int32_t) * (size_t)g->nh);
    double sum = 0;
    for (int h = 0; h < g->nh; h++) {
        const double *p = V + 3 * (size_t)g->vert[h], *q = V + 3 * (size_t)g->vert[nxt(h)];
        double d0 = q[0] - p[0], d1 = q[1] - p[1], d2 = q[2] - p[2];
        g->len[h] = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        sum += g->len[h];
    }
    /* mean over unique edges = mean over halfedges (each edge twice); ε as P14 */
    double delta = g->nh ? mollify_factor * sum / g->nh : 0, eps = 0;
    for (int f = 0; f < g->nh / 3; f++)
        for (int k = 0; k < 3; k++) {
            const double *l = g->len + 3 * f;
            eps = fmax(eps, l[k] - l[(k + 1) % 3] - l[(k + 2) % 3] + delta);
        }
    if (eps > 0)
        for (int h = 0; h < g->nh; h++) g->len[h] += eps;
    long n = flip_to_delaunay(g);
    if (n < 0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the flip stack");
    if (flips) *flips = n;
    memset(M, 0, sizeof *M * (size_t)g->nv);
    for (int h = 0; h < g->nh; h += 3) {
        double A = 0.5 * geo_doublearea_heron(g->len[h], g->len[h + 1], g->len[h + 2]);
        for (int k = 0; k < 3; k++) M[g->vert[h + k]] += A / 3.0;
    }
    return 0;
}
