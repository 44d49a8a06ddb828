/* stages/core/sparse/robust_laplacian.c: Sharp & Crane's tufted-cover intrinsic Delaunay Laplacian
 * (see robust_laplacian.h for the construction).
 *
 * The cover is a halfedge structure with implicit `next`: cover face c owns slots 3c..3c+2,
 * slot 3c+k runs from corner k to corner k+1 and stores its tail vertex, twin and intrinsic
 * length.  Face 2f is the front (a,b,c) of input face f, 2f+1 its back (a,c,b).  Around an
 * input edge {u<v} with faces f_1..f_k sorted by their angle about the axis u→v, the side
 * of f_i facing increasing angle (its halfedge running u→v) is glued to the side of f_{i+1}
 * facing decreasing angle (running v→u), cyclically; a boundary edge (k = 1) glues a face's
 * front to its own back.  Every glued pair thus runs in opposite directions and the cover
 * is a closed oriented surface.  Flips: the classic length-only flip of the diamond.
 */
#include "stages/core/sparse/robust_laplacian.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/face_measures.h"
#include "stages/core/base/vec3.h"

typedef struct cover {
    int nh;
    int *vert, *twin;
    double *len;
} cover;

static int nxt(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
static int prv(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

typedef struct edge_ref {
    int lo, hi, f, e;  /* input edge {lo<hi}; face f, corner e (edge e → e+1) */
    double theta;
} edge_ref;

static int cmp_ref(const void *a, const void *b) {
    const edge_ref *x = a, *y = b;
    if (x->lo != y->lo) return x->lo < y->lo ? -1 : 1;
    if (x->hi != y->hi) return x->hi < y->hi ? -1 : 1;
    if (x->theta != y->theta) return x->theta < y->theta ? -1 : 1;
    return (x->f > y->f) - (x->f < y->f);
}

/* angle of face f's third vertex about the axis lo→hi, measured from the first face of the
 * group (reference direction r0); set per group in build_cover */
static double angle_about(const double *V, int lo, int hi, int w, const double *r0) {
    double ax[3], d[3], b2[3];
    geo_vec3_sub(V + 3 * hi, V + 3 * lo, ax);
    double al = geo_vec3_norm(ax);
    if (al > 0) ax[0] /= al, ax[1] /= al, ax[2] /= al;
    geo_vec3_sub(V + 3 * w, V + 3 * lo, d);
    double t = geo_vec3_dot(d, ax);
    d[0] -= t * ax[0], d[1] -= t * ax[1], d[2] -= t * ax[2];
    geo_vec3_cross(ax, r0, b2);
    return atan2(geo_vec3_dot(d, b2), geo_vec3_dot(d, r0));
}

static int build_cover(const double *V, const int32_t *F, int nf, double eps, cover *c) {
    c->nh = 6 * nf;
    c->vert = malloc(sizeof *c->vert * (size_t)c->nh);
    c->twin = malloc(sizeof *c->twin * (size_t)c->nh);
    c->len = malloc(sizeof *c->len * (size_t)c->nh);
    edge_ref *R = malloc(sizeof *R * 3 * (size_t)nf);
    if (!c->vert || !c->twin || !c->len || !R) {
        free(R);
        return -1;
    }
    for (int f = 0; f < nf; f++) {
        const int32_t *t = F + 3 * f;
        int32_t back[3] = {t[0], t[2], t[1]};
        for (int k = 0; k < 3; k++) {
            c->vert[6 * f + k] = t[k], c->vert[6 * f + 3 + k] = back[k];
            double d[3];
            geo_vec3_sub(V + 3 * t[(k + 1) % 3], V + 3 * t[k], d);
            c->len[6 * f + k] = geo_vec3_norm(d) + eps;
            geo_vec3_sub(V + 3 * back[(k + 1) % 3], V + 3 * back[k], d);
            c->len[6 * f + 3 + k] = geo_vec3_norm(d) + eps;
            int a = t[k], b = t[(k + 1) % 3];
            R[3 * f + k] = (edge_ref){a < b ? a : b, a < b ? b : a, f, k, 0.0};
        }
    }
    /* group by edge first (theta 0), then assign angles within each group and re-sort */
    qsort(R, 3 * (size_t)nf, sizeof *R, cmp_ref);
    for (int s = 0, e; s < 3 * nf; s = e) {
        for (e = s + 1; e < 3 * nf && R[e].lo == R[s].lo && R[e].hi == R[s].hi; e++) {}
        if (e - s >= 3) {
            double ax[3], d[3], r0[3] = {0, 0, 0};
            geo_vec3_sub(V + 3 * R[s].hi, V + 3 * R[s].lo, ax);
            double al = geo_vec3_norm(ax);
            if (al > 0) ax[0] /= al, ax[1] /= al, ax[2] /= al;
            for (int g = s; g < e && geo_vec3_dot(r0, r0) == 0; g++) {
                int w = F[3 * R[g].f + (R[g].e + 2) % 3];
                geo_vec3_sub(V + 3 * w, V + 3 * R[g].lo, d);
                double tt = geo_vec3_dot(d, ax);
                for (int q = 0; q < 3; q++) r0[q] = d[q] - tt * ax[q];
            }
            double rl = geo_vec3_norm(r0);
            if (rl > 0) r0[0] /= rl, r0[1] /= rl, r0[2] /= rl;
            for (int g = s; g < e; g++)
                R[g].theta = angle_about(V, R[g].lo, R[g].hi, F[3 * R[g].f + (R[g].e + 2) % 3], r0);
            qsort(R + s, (size_t)(e - s), sizeof *R, cmp_ref);
        }
        /* glue: inc side of g (runs lo→hi) to dec side of g+1 (runs hi→lo) */
        for (int g = s; g < e; g++) {
            int gn = g + 1 < e ? g + 1 : s;
            int hf = 6 * R[g].f + R[g].e, hb = 6 * R[g].f + 3 + (2 - R[g].e);
            int inc = c->vert[hf] == R[g].lo ? hf : hb;
            int hf2 = 6 * R[gn].f + R[gn].e, hb2 = 6 * R[gn].f + 3 + (2 - R[gn].e);
            int dec = c->vert[hf2] == R[gn].lo ? hb2 : hf2;
            c->twin[inc] = dec, c->twin[dec] = inc;
        }
    }
    free(R);
    return 0;
}

static double heron2(double a, double b, double cc) { return geo_doublearea_heron(a, b, cc); }

/* ½ cot of the angle opposite halfedge h in its face */
static double half_cot(const cover *c, int h) {
    double lij = c->len[h], ljk = c->len[nxt(h)], lki = c->len[prv(h)];
    double A2 = heron2(lij, ljk, lki);
    return (ljk * ljk + lki * lki - lij * lij) / (4.0 * A2);
}

/* Flip the edge of h (i→j in face A = (i,j,k)) with twin t (j→i in face B = (j,i,l)) to
 * k–l: A becomes (j,k,l), B becomes (k,i,l).  The new length comes from laying out the
 * diamond in the plane: i at 0, j on the x axis, k above and l below at the heights
 * A2/l_ij (the accurate Kahan areas), x by the law of cosines.  Returns −1 without
 * flipping when a new triangle would be numerically flat (relative doubled area
 * < 1e-12): the cotan operator of the unflipped triangulation is still PSD. */
static int flip(cover *c, int h) {
    int t = c->twin[h];
    int h1 = nxt(h), h2 = prv(h), t1 = nxt(t), t2 = prv(t);
    int vk = c->vert[h2], vl = c->vert[t2];
    double lij = c->len[h], ljk = c->len[h1], lki = c->len[h2], lil = c->len[t1], llj = c->len[t2];
    double kx = (lij * lij + lki * lki - ljk * ljk) / (2 * lij), ky = heron2(lij, ljk, lki) / lij;
    double lx = (lij * lij + lil * lil - llj * llj) / (2 * lij), ly = -heron2(lij, lil, llj) / lij;
    double lkl = hypot(kx - lx, ky - ly);
    double a1 = heron2(ljk, lkl, llj), a2 = heron2(lki, lil, lkl);
    if (!(a1 > 1e-12 * (ljk + lkl + llj) * (ljk + lkl + llj)) ||
        !(a2 > 1e-12 * (lki + lil + lkl) * (lki + lil + lkl)))
        return -1;
    /* moved records: h1 → A0, t2 → A2, h2 → B0, t1 → B1; new edge A1 (k→l) / B2 (l→k) */
    int A = 3 * (h / 3), B = 3 * (t / 3);
    int from[4] = {h1, t2, h2, t1}, to[4] = {A, A + 2, B, B + 1};
    int vv[4], tw[4];
    double ll[4];
    for (int q = 0; q < 4; q++) vv[q] = c->vert[from[q]], tw[q] = c->twin[from[q]], ll[q] = c->len[from[q]];
    for (int q = 0; q < 4; q++) {
        for (int r = 0; r < 4; r++)
            if (tw[q] == from[r]) {
                tw[q] = to[r];
                break;
            }
    }
    for (int q = 0; q < 4; q++) c->vert[to[q]] = vv[q], c->twin[to[q]] = tw[q], c->len[to[q]] = ll[q];
    for (int q = 0; q < 4; q++) c->twin[tw[q]] = to[q];
    c->vert[A + 1] = vk, c->twin[A + 1] = B + 2, c->len[A + 1] = lkl;
    c->vert[B + 2] = vl, c->twin[B + 2] = A + 1, c->len[B + 2] = lkl;
    return 0;
}

/* Lawson's algorithm on lengths: every edge is checked once, and after each flip the four
 * outer edges of the diamond again; an edge is flipped when ½(cot α + cot β) < −1e-6
 * (geometry-central's delaunayEPS).  Stack entries are slots, re-read when popped. */
static long flip_to_delaunay(cover *c) {
    long cap = c->nh + 64, top = 0, flips = 0;
    int *stack = malloc(sizeof *stack * (size_t)cap);
    if (!stack) return -1;
    for (int h = c->nh - 1; h >= 0; h--)
        if (h < c->twin[h]) stack[top++] = h;
    long guard = 200L * c->nh + 1000;
    while (top > 0 && guard-- > 0) {
        int h = stack[--top], t = c->twin[h];
        if (h / 3 == t / 3) continue; /* both sides in one face: not flippable */
        if (!(half_cot(c, h) + half_cot(c, t) < -1e-6)) continue;
        if (flip(c, h)) continue;
        flips++;
        if (top + 4 > cap) {
            int *ns = realloc(stack, sizeof *ns * (size_t)(2 * cap));
            if (!ns) {
                free(stack);
                return -1;
            }
            stack = ns, cap *= 2;
        }
        int A = 3 * (h / 3), B = 3 * (t / 3);
        stack[top++] = A, stack[top++] = A + 2, stack[top++] = B, stack[top++] = B + 1;
    }
    free(stack);
    return flips;
}

static int check_input(int nv, const int32_t *F, int nf, double mollify_factor, uf_error *err) {
    if (!(mollify_factor >= 0)) return UF_ERR(err, UF_EINVAL, NULL, "'mollify_factor' must be >= 0, got %g", mollify_factor);
    for (long k = 0; k < 3L * nf; k++)
        if (F[k] < 0 || F[k] >= nv) return UF_ERR(err, UF_EINVAL, NULL, "face %ld has vertex index %d out of range", k / 3, (int)F[k]);
    for (int f = 0; f < nf; f++)
        if (F[3 * f] == F[3 * f + 1] || F[3 * f + 1] == F[3 * f + 2] || F[3 * f] == F[3 * f + 2])
            return UF_ERR(err, UF_EINVAL, NULL, "face %d repeats a vertex (%d %d %d)", f, (int)F[3 * f], (int)F[3 * f + 1], (int)F[3 * f + 2]);
    return 0;
}

/* Mollification: δ = factor × mean length of the unique edges (those of the pattern P);
 * ε = max(0, max over faces and corners of l_c − l_a − l_b + δ). */
static double mollify_epsilon(const double *V, int nv, const int32_t *F, int nf, const geo_csc *P,
                              double mollify_factor) {
    double sum = 0;
    long ne = 0;
    for (int j = 0; j < nv; j++)
        for (int k = P->p[j]; k < P->p[j + 1]; k++)
            if (P->i[k] > j) {
                double d[3];
                geo_vec3_sub(V + 3 * P->i[k], V + 3 * j, d);
                sum += geo_vec3_norm(d), ne++;
            }
    double delta = ne ? mollify_factor * sum / (double)ne : 0.0, eps = 0.0;
    for (int f = 0; f < nf; f++) {
        double l[3], d[3];
        for (int k = 0; k < 3; k++) {
            geo_vec3_sub(V + 3 * F[3 * f + (k + 1) % 3], V + 3 * F[3 * f + k], d);
            l[k] = geo_vec3_norm(d);
        }
        for (int k = 0; k < 3; k++) eps = fmax(eps, l[k] - l[(k + 1) % 3] - l[(k + 2) % 3] + delta);
    }
    return eps;
}

/* Position of row r in column col of Q (it must be there). */
static int entry_of(const geo_csc *Q, int r, int col) {
    int lo = Q->p[col], hi = Q->p[col + 1] - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (Q->i[mid] < r) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* Weights: each halfedge h (i→j) of the flipped cover adds ½·½cot(opposite angle) to L_ij
 * (halved: the cover counts every face twice); libigl sign: L_ij ≥ 0 off the diagonal,
 * L_ii = −Σ.  M: a third of each cover face's area, halved likewise. */
static void cover_weights(const cover *c, int nv, geo_csc *Q, double *M) {
    for (int j = 0; j < nv; j++) M[j] = 0.0;
    for (int h = 0; h < c->nh; h++) {
        int a = c->vert[h], b = c->vert[nxt(h)];
        double w = 0.5 * half_cot(c, h);
        for (int q = 0; q < 2; q++) Q->x[entry_of(Q, q ? b : a, q ? a : b)] += w;
        for (int q = 0; q < 2; q++) Q->x[entry_of(Q, q ? b : a, q ? b : a)] -= w;
        if (h % 3 == 0) {
            double A = 0.5 * heron2(c->len[h], c->len[h + 1], c->len[h + 2]);
            for (int k = 0; k < 3; k++) M[c->vert[h + k]] += 0.5 * A / 3.0;
        }
    }
}

int geo_robust_laplacian_stats(const double *V, int nv, const int32_t *F, int nf,
                               double mollify_factor, geo_csc *L, double *M,
                               geo_robust_stats *st, uf_error *err) {
    geo_csc_free(L);
    memset(st, 0, sizeof *st);
    int rc = check_input(nv, F, nf, mollify_factor, err);
    if (rc) return rc;
    geo_csc P = {0};
    if ((rc = geo_laplacian_pattern(nv, F, nf, &P, err))) return rc;
    double eps = mollify_epsilon(V, nv, F, nf, &P, mollify_factor);
    st->epsilon = eps;
    cover c = {0};
    if (build_cover(V, F, nf, eps, &c) || (st->flips = flip_to_delaunay(&c)) < 0) {
        free(c.vert), free(c.twin), free(c.len);
        geo_csc_free(&P);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the tufted cover of %d faces", nf);
    }
    /* pattern: P (mesh edges) ∪ the cover's edges, which may join non-adjacent vertices */
    int32_t *E = malloc(sizeof *E * 3 * (size_t)(2 * nf));
    for (int h = 0; E && h < c.nh; h++) E[h] = c.vert[h];
    geo_csc Q = {0};
    rc = E ? geo_laplacian_pattern(nv, E, 2 * nf, &Q, err) : UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    free(E);
    geo_csc_free(&P);
    if (rc) {
        free(c.vert), free(c.twin), free(c.len);
        return rc;
    }
    cover_weights(&c, nv, &Q, M);
    free(c.vert), free(c.twin), free(c.len);
    *L = Q;
    return 0;
}

int geo_robust_laplacian(const double *V, int nv, const int32_t *F, int nf, double mollify_factor,
                         geo_csc *L, double *M, uf_error *err) {
    geo_robust_stats st;
    return geo_robust_laplacian_stats(V, nv, F, nf, mollify_factor, L, M, &st, err);
}
