/* stages/core/mesh/hole_patch.c: boundary loops, the short-loop clean-up and fan stitching.
 *
 * Both walks work on "face corners": corner (f, c) stands for the half-edge
 * F[f][c] → F[f][(c+1)%3].  One sort of the 3·nf corners by their undirected edge gives
 * each edge's face count (`mate` = −2 marks the boundary corners).
 * Filling a loop adds no boundary edge and removes only its own, so the other loops are
 * unchanged by it: all loops of one extraction are filled longest first (stable), which for
 * loops that share no vertex is what re-extracting after every fill (the reference) gives,
 * without repeating the O(nf log nf) work.
 */
#include "stages/core/mesh/hole_patch.h"

#include <stdlib.h>
#include <string.h>

typedef struct corner_key {
    int32_t a, b; /* min, max vertex */
    int32_t k;    /* 3·f + c */
} corner_key;

static int cmp_key(const void *pa, const void *pb) {
    const corner_key *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    if (x->b != y->b) return x->b < y->b ? -1 : 1;
    return (x->k > y->k) - (x->k < y->k);
}

/* mate[3nf]: −2 boundary (edge of one face), the other corner for a two-face edge, −1 else */
static int32_t *corner_mates(const int32_t *F, int nf) {
    size_t n = 3 * (size_t)nf;
    corner_key *e = malloc((n + 1) * sizeof *e);
    int32_t *mate = malloc((n + 1) * sizeof *mate);
    if (!e || !mate) {
        free(e), free(mate);
        return NULL;
    }
    for (size_t k = 0; k < n; k++) {
        int32_t u = F[k], w = F[k % 3 == 2 ? k - 2 : k + 1];
        e[k] = (corner_key){u < w ? u : w, u < w ? w : u, (int32_t)k};
    }
    qsort(e, n, sizeof *e, cmp_key);
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && e[j].a == e[i].a && e[j].b == e[i].b) j++;
        for (size_t t = i; t < j; t++) mate[e[t].k] = j - i == 1 ? -2 : -1;
        if (j - i == 2) mate[e[i].k] = e[i + 1].k, mate[e[i + 1].k] = e[i].k;
        i = j;
    }
    free(e);
    return mate;
}

static inline int32_t next_corner(int32_t k) { return k % 3 == 2 ? k - 2 : k + 1; }

long long geo_boundary_edge_count(const int32_t *F, int nf) {
    int32_t *mate = corner_mates(F, nf);
    if (!mate) return -1;
    long long n = 0;
    for (long k = 0; k < 3L * nf; k++) n += mate[k] == -2;
    free(mate);
    return n;
}

/* ---- clean_mesh_loops: libigl's vertex walk ----------------------------------------------- */

/* One pass: marks in `bad` the vertices of walks shorter than min_size; returns how many
 * walks were short, or −1 on out of memory. */
static int short_loops(const geo_mesh *m, const int32_t *mate, int min_size, char *bad) {
    int nv = m->nv, nf = m->nf, nshort = 0;
    int32_t *vf_ptr = calloc((size_t)nv + 1, sizeof *vf_ptr), *vf = malloc((3 * (size_t)nf + 1) * sizeof *vf);
    char *border = calloc((size_t)nv + 1, 1);
    int32_t *loop = malloc(((size_t)nv + 1) * sizeof *loop);
    if (!vf_ptr || !vf || !border || !loop) {
        free(vf_ptr), free(vf), free(border), free(loop);
        return -1;
    }
    for (long k = 0; k < 3L * nf; k++) {
        vf_ptr[m->F[k] + 1]++;
        if (mate[k] == -2) border[m->F[k]] = border[m->F[next_corner((int32_t)k)]] = 1;
    }
    for (int i = 0; i < nv; i++) vf_ptr[i + 1] += vf_ptr[i];
    int32_t *fill = malloc(((size_t)nv + 1) * sizeof *fill);
    if (!fill) {
        free(vf_ptr), free(vf), free(border), free(loop);
        return -1;
    }
    memcpy(fill, vf_ptr, (size_t)nv * sizeof *fill);
    for (long k = 0; k < 3L * nf; k++) vf[fill[m->F[k]]++] = (int32_t)k; /* corners, ascending face */
    free(fill);
    for (int s = 0; s < nv; s++) {
        if (!border[s]) continue; /* border[] = 1: unvisited boundary vertex */
        int len = 0;
        loop[len++] = s, border[s] = 0;
        for (;;) {
            int v = loop[len - 1], next = -1;
            for (int32_t t = vf_ptr[v]; t < vf_ptr[v + 1] && next < 0; t++) {
                int32_t k = vf[t], w = m->F[next_corner(k)];
                if (mate[k] == -2 && border[w]) next = w;
            }
            if (next < 0) break;
            loop[len++] = next, border[next] = 0;
        }
        if (len < min_size) {
            nshort++;
            for (int i = 0; i < len; i++) bad[loop[i]] = 1;
        }
    }
    free(vf_ptr), free(vf), free(border), free(loop);
    return nshort;
}

int geo_clean_mesh_loops(geo_mesh *m, int min_size, int *removed, uf_error *err) {
    if (min_size < 3) min_size = 3;
    *removed = 0;
    char *bad = malloc((size_t)m->nv + 1);
    if (!bad) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary loops");
    for (;;) {
        int32_t *mate = corner_mates(m->F, m->nf);
        memset(bad, 0, (size_t)m->nv + 1);
        int ns = mate ? short_loops(m, mate, min_size, bad) : -1;
        free(mate);
        if (ns < 0) {
            free(bad);
            return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary loops");
        }
        if (ns == 0) break;
        int w = 0;
        for (int f = 0; f < m->nf; f++) {
            const int32_t *t = m->F + 3 * (size_t)f;
            if (bad[t[0]] || bad[t[1]] || bad[t[2]]) continue;
            memmove(m->F + 3 * (size_t)w++, t, 3 * sizeof *t);
        }
        *removed += m->nf - w;
        m->nf = w;
    }
    free(bad);
    return 0;
}

/* ---- fan stitching ------------------------------------------------------------------------ */

typedef struct loops {
    int n, *ptr;    /* loop j is vert[ptr[j] .. ptr[j+1]-1] */
    int32_t *vert;
} loops;

static int cmp_by_start(const void *pa, const void *pb, const int32_t *F) {
    int32_t x = *(const int32_t *)pa, y = *(const int32_t *)pb;
    if (F[x] != F[y]) return F[x] < F[y] ? -1 : 1;
    return (x > y) - (x < y);
}

/* Sorts the boundary corners by (start vertex, corner): a bottom-up merge sort, since the
 * key needs F (qsort has no context argument). */
static void sort_corners(int32_t *c, int n, const int32_t *F) {
    int32_t *tmp = malloc(((size_t)n + 1) * sizeof *tmp);
    if (!tmp) { /* fall back to insertion sort */
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && cmp_by_start(c + j - 1, c + j, F) > 0; j--) {
                int32_t t = c[j]; c[j] = c[j - 1]; c[j - 1] = t;
            }
        return;
    }
    for (int w = 1; w < n; w *= 2)
        for (int lo = 0; lo < n; lo += 2 * w) {
            int mid = lo + w < n ? lo + w : n, hi = lo + 2 * w < n ? lo + 2 * w : n, i = lo, j = mid, o = lo;
            while (i < mid && j < hi) tmp[o++] = cmp_by_start(c + i, c + j, F) <= 0 ? c[i++] : c[j++];
            while (i < mid) tmp[o++] = c[i++];
            while (j < hi) tmp[o++] = c[j++];
            memcpy(c + lo, tmp + lo, (size_t)(hi - lo) * sizeof *c);
        }
    free(tmp);
}

/* Appends the closed walk w[0..n-1] to L as simple cycles: a vertex met again closes the
 * cycle since its previous visit (stack discipline); stk, at are scratch (at[] all −1). */
static void split_walk(loops *L, int *len, const int32_t *w, int n, int32_t *stk, int32_t *at) {
    int top = 0;
    for (int i = 0; i < n; i++) {
        int32_t v = w[i];
        if (at[v] >= 0) { /* stk[at[v]..top-1] closes back to v */
            int p = at[v];
            for (int k = p; k < top; k++) L->vert[(*len)++] = stk[k];
            L->ptr[++L->n] = *len;
            for (int k = p + 1; k < top; k++) at[stk[k]] = -1;
            top = p + 1;
        } else {
            at[v] = top, stk[top++] = v;
        }
    }
    for (int k = 0; k < top; k++) L->vert[(*len)++] = stk[k], at[stk[k]] = -1;
    if (top) L->ptr[++L->n] = *len;
}

/* All boundary loops as simple cycles; returns the number of boundary corners, or −1 on out
 * of memory.  The walk from the lowest unused boundary corner takes, at each vertex, the
 * lowest unused boundary corner leaving it; it ends back at its start (or, with an
 * inconsistent orientation, where no corner is left: an open walk). */
static long extract_loops(const geo_mesh *m, loops *L) {
    memset(L, 0, sizeof *L);
    int32_t *mate = corner_mates(m->F, m->nf);
    if (!mate) return -1;
    int nb = 0;
    for (long k = 0; k < 3L * m->nf; k++) nb += mate[k] == -2;
    int32_t *bc = malloc(((size_t)nb + 1) * sizeof *bc), *walk = malloc(((size_t)nb + 1) * sizeof *walk);
    int32_t *stk = malloc(((size_t)nb + 1) * sizeof *stk), *at = malloc(((size_t)m->nv + 1) * sizeof *at);
    int *vptr = calloc((size_t)m->nv + 2, sizeof *vptr);
    char *used = calloc((size_t)nb + 1, 1);
    L->ptr = malloc(((size_t)nb + 2) * sizeof *L->ptr);
    L->vert = malloc(((size_t)nb + 1) * sizeof *L->vert);
    if (!bc || !walk || !stk || !at || !vptr || !used || !L->ptr || !L->vert) {
        free(mate), free(bc), free(walk), free(stk), free(at), free(vptr), free(used), free(L->ptr), free(L->vert);
        memset(L, 0, sizeof *L);
        return -1;
    }
    nb = 0;
    for (long k = 0; k < 3L * m->nf; k++)
        if (mate[k] == -2) bc[nb++] = (int32_t)k;
    sort_corners(bc, nb, m->F);
    for (int i = 0; i < nb; i++) vptr[m->F[bc[i]] + 1]++;
    for (int v = 0; v <= m->nv; v++) vptr[v + 1] += vptr[v];
    for (int v = 0; v < m->nv; v++) at[v] = -1;
    int len = 0;
    L->ptr[0] = 0;
    for (int i0 = 0; i0 < nb; i0++) {
        if (used[i0]) continue;
        int32_t h = bc[i0], n = 0;
        used[i0] = 1, walk[n++] = m->F[h];
        for (;;) {
            int32_t b = m->F[next_corner(h)];
            if (b == m->F[bc[i0]]) break; /* closed */
            int t = vptr[b];
            while (t < vptr[b + 1] && used[t]) t++;
            if (t == vptr[b + 1]) break;  /* open walk */
            used[t] = 1, walk[n++] = b, h = bc[t];
        }
        split_walk(L, &len, walk, n, stk, at);
    }
    free(mate), free(bc), free(walk), free(stk), free(at), free(vptr), free(used);
    return nb;
}

static void loops_free(loops *L) {
    free(L->ptr), free(L->vert);
    memset(L, 0, sizeof *L);
}

/* Appends the fan over loop lv[0..n-1] with a vertex at its mean; arrays have room. */
static void fan_fill(geo_mesh *m, const int32_t *lv, int n) {
    double c[3] = {0, 0, 0};
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) c[d] += m->V[3 * (size_t)lv[i] + d];
    int32_t nw = m->nv++;
    for (int d = 0; d < 3; d++) m->V[3 * (size_t)nw + d] = c[d] / n;
    for (int i = 0; i < n; i++) {
        int32_t *t = m->F + 3 * (size_t)m->nf++;
        t[0] = nw, t[1] = lv[(i + 1) % n], t[2] = lv[i];
    }
}

static void drop_attributes(geo_mesh *m) {
    free(m->rgba);
    m->rgba = NULL;
    for (int s = 0; s < m->n_scalars; s++) free(m->scalar_names[s]), free(m->scalars[s]);
    free(m->scalar_names), free(m->scalars);
    m->scalar_names = NULL, m->scalars = NULL, m->n_scalars = 0;
}

static int cmp_len_desc(const void *pa, const void *pb) {
    const int *x = pa, *y = pb; /* (length, index) pairs: longest first, then lowest index */
    if (x[0] != y[0]) return x[0] > y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

int geo_patch_holes_fanstitch(geo_mesh *m, int max_fills, int *patched, uf_error *err) {
    *patched = 0;
    for (;;) {
        loops L;
        long nb = extract_loops(m, &L);
        if (nb < 0) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary loops");
        if (nb == 0) {
            loops_free(&L);
            return 0;
        }
        if (*patched + L.n > max_fills) {
            loops_free(&L);
            return UF_ERR(err, UF_ENUMERIC, NULL,
                          "hole patching did not converge: %ld boundary edges remain after %d fills (limit %d)",
                          nb, *patched, max_fills);
        }
        if ((long)m->nv + L.n > GEO_MESH_MAX_ELEMS || (long)m->nf + nb > GEO_MESH_MAX_ELEMS) {
            loops_free(&L);
            return UF_ERR(err, UF_ENOMEM, NULL, "the patched mesh would exceed %d elements", GEO_MESH_MAX_ELEMS);
        }
        int *order = malloc(2 * ((size_t)L.n + 1) * sizeof *order);
        double *V = realloc(m->V, 3 * ((size_t)m->nv + L.n + 1) * sizeof *V);
        if (V) m->V = V;
        int32_t *F = V ? realloc(m->F, 3 * ((size_t)m->nf + nb + 1) * sizeof *F) : NULL;
        if (F) m->F = F;
        if (!order || !V || !F) {
            free(order);
            loops_free(&L);
            return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for patching %d holes", L.n);
        }
        if (m->rgba || m->n_scalars) drop_attributes(m);
        for (int j = 0; j < L.n; j++) order[2 * j] = L.ptr[j + 1] - L.ptr[j], order[2 * j + 1] = j;
        qsort(order, (size_t)L.n, 2 * sizeof *order, cmp_len_desc);
        for (int j = 0; j < L.n; j++) {
            int id = order[2 * j + 1];
            fan_fill(m, L.vert + L.ptr[id], L.ptr[id + 1] - L.ptr[id]);
            (*patched)++;
        }
        free(order);
        loops_free(&L);
    }
}
