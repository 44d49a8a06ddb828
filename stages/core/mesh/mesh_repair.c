/* stages/core/mesh/mesh_repair.c: sub-meshes, the largest component, fill_holes.
 *
 * fill_holes follows trimesh 4.x step by step, including the networkx cycle basis it
 * relies on, because which diagonal closes a 4-hole depends on the order the cycle is
 * found in.  The clean-up (validate/process) is in mesh_clean.c.
 */
#include "stages/core/mesh/mesh_repair.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"
#include "stages/core/mesh/mesh_topology.h"

int geo_mesh_submesh(const geo_mesh *m, const int32_t *faces, int n, geo_mesh *out, uf_error *err) {
    geo_mesh_free(out);
    int32_t *map = malloc((size_t)(m->nv ? m->nv : 1) * sizeof *map);
    if (!map) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", m->nv);
    for (int i = 0; i < m->nv; i++) map[i] = -1;
    for (int f = 0; f < n; f++)
        for (int j = 0; j < 3; j++) map[m->F[3 * (size_t)faces[f] + j]] = 0;
    int nv = 0;
    for (int i = 0; i < m->nv; i++)
        if (map[i] == 0) map[i] = nv++;
    int rc = geo_mesh_alloc(out, nv, n, err);
    if (!rc && m->rgba) {
        out->rgba = malloc((size_t)(nv ? nv : 1) * 4);
        if (!out->rgba) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex colours");
    }
    double *tmp = rc ? NULL : malloc((size_t)(nv ? nv : 1) * sizeof *tmp);
    if (!rc && !tmp) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for vertex scalars");
    if (!rc) {
        for (int i = 0; i < m->nv; i++) {
            if (map[i] < 0) continue;
            memcpy(out->V + 3 * (size_t)map[i], m->V + 3 * (size_t)i, 3 * sizeof *m->V);
            if (out->rgba) memcpy(out->rgba + 4 * (size_t)map[i], m->rgba + 4 * (size_t)i, 4);
        }
        for (int f = 0; f < n; f++)
            for (int j = 0; j < 3; j++) out->F[3 * (size_t)f + j] = map[m->F[3 * (size_t)faces[f] + j]];
    }
    for (int s = 0; !rc && s < m->n_scalars; s++) {
        for (int i = 0; i < m->nv; i++)
            if (map[i] >= 0) tmp[map[i]] = m->scalars[s][i];
        rc = geo_mesh_set_scalar(out, m->scalar_names[s], tmp, err);
    }
    free(tmp);
    free(map);
    if (rc) geo_mesh_free(out);
    return rc;
}

/* ---- the boundary graph and its networkx cycle basis -------------------------------------- */

typedef struct bgraph {
    int n;                 /* nodes, in order of first appearance */
    int32_t *vertex;       /* node → mesh vertex */
    int32_t *start, *nbr;  /* CSR adjacency in edge-insertion order */
    int32_t *eid;          /* the boundary edge behind each adjacency entry */
} bgraph;

typedef struct iset { int32_t *v; int n, cap; } iset; /* a small set as an array */

static int iset_has(const iset *s, int32_t x) {
    for (int i = 0; i < s->n; i++)
        if (s->v[i] == x) return 1;
    return 0;
}

static int iset_add(iset *s, int32_t x) {
    if (iset_has(s, x)) return 0;
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 4;
        int32_t *v = realloc(s->v, (size_t)cap * sizeof *v);
        if (!v) return -1;
        s->v = v;
        s->cap = cap;
    }
    s->v[s->n++] = x;
    return 0;
}

/* Appends each 3- or 4-cycle (as nodes) of nx.cycle_basis(g) to cyc (4 slots a cycle,
 * cyc[4i+3] = -1 for a triangle).  Returns the count, or -1 when out of memory. */
static int cycle_basis_34(const bgraph *g, int32_t *cyc, int max_cycles) {
    int ncyc = 0, bad = 0;
    char *gone = calloc((size_t)g->n + 1, 1), *seen = calloc((size_t)g->n + 1, 1);
    int32_t *pred = malloc(((size_t)g->n + 1) * sizeof *pred), *stack = malloc(((size_t)g->n + 1) * sizeof *stack);
    int32_t *reached = malloc(((size_t)g->n + 1) * sizeof *reached), *path = malloc(((size_t)g->n + 2) * sizeof *path);
    iset *used = calloc((size_t)g->n + 1, sizeof *used);
    if (!gone || !seen || !pred || !stack || !reached || !path || !used) bad = 1;
    for (int last = g->n - 1; !bad && last >= 0; last--) {
        if (gone[last]) continue;
        int32_t root = last; /* gnodes.popitem(): the last node still unvisited */
        int sp = 0, nr = 0;
        stack[sp++] = root;
        pred[root] = root;
        seen[root] = 1;
        reached[nr++] = root;
        while (sp && !bad) {
            int32_t z = stack[--sp];
            for (int32_t k = g->start[z]; k < g->start[z + 1] && !bad; k++) {
                int32_t nb = g->nbr[k];
                if (!seen[nb]) {
                    pred[nb] = z;
                    stack[sp++] = nb;
                    seen[nb] = 1;
                    reached[nr++] = nb;
                    bad = iset_add(&used[nb], z) != 0;
                } else if (nb == z) {
                    /* a self loop: a 1-cycle, never a hole to fill */
                } else if (!iset_has(&used[z], nb)) {
                    int len = 0;
                    path[len++] = nb;
                    path[len++] = z;
                    int32_t p = pred[z];
                    while (!iset_has(&used[nb], p) && len <= g->n) {
                        path[len++] = p;
                        p = pred[p];
                    }
                    path[len++] = p;
                    if ((len == 3 || len == 4) && ncyc < max_cycles) {
                        for (int j = 0; j < 4; j++) cyc[4 * ncyc + j] = j < len ? path[j] : -1;
                        ncyc++;
                    }
                    bad = iset_add(&used[nb], z) != 0;
                }
            }
        }
        for (int i = 0; i < nr; i++) gone[reached[i]] = 1;
    }
    for (int i = 0; used && i < g->n; i++) free(used[i].v);
    free(used); free(gone); free(seen); free(pred); free(stack); free(reached); free(path);
    return bad ? -1 : ncyc;
}

/* The boundary edges (face edges of a group of one) as directed pairs, in trimesh's
 * group_rows order: ascending by (max, min) of the pair. */
static int boundary_edges(const geo_mesh *m, int32_t **be, int *nb, uf_error *err);

static int build_graph(const geo_mesh *m, const int32_t *be, int nb, bgraph *g, uf_error *err) {
    memset(g, 0, sizeof *g);
    int32_t *node = malloc((size_t)m->nv * sizeof *node);
    int32_t *deg = calloc((size_t)nb * 2 + 1, sizeof *deg);
    g->vertex = malloc(((size_t)nb * 2 + 1) * sizeof *g->vertex);
    g->start = calloc((size_t)nb * 2 + 2, sizeof *g->start);
    g->nbr = malloc(((size_t)nb * 2 + 1) * sizeof *g->nbr);
    g->eid = malloc(((size_t)nb * 2 + 1) * sizeof *g->eid);
    if (!node || !deg || !g->vertex || !g->start || !g->nbr || !g->eid) {
        free(node); free(deg);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary graph");
    }
    for (int i = 0; i < m->nv; i++) node[i] = -1;
    int32_t *ends = malloc(((size_t)nb * 2 + 1) * sizeof *ends);
    if (!ends) { free(node); free(deg); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the boundary graph"); }
    for (int e = 0; e < nb; e++)
        for (int j = 0; j < 2; j++) {
            int32_t v = be[2 * e + j];
            if (node[v] < 0) { node[v] = g->n; g->vertex[g->n++] = v; }
            ends[2 * e + j] = node[v];
        }
    for (int e = 0; e < nb; e++) {
        deg[ends[2 * e]]++;
        if (ends[2 * e + 1] != ends[2 * e]) deg[ends[2 * e + 1]]++;
    }
    for (int i = 0; i < g->n; i++) g->start[i + 1] = g->start[i] + deg[i];
    memset(deg, 0, (size_t)g->n * sizeof *deg);
    for (int e = 0; e < nb; e++) {
        int32_t u = ends[2 * e], w = ends[2 * e + 1];
        g->nbr[g->start[u] + deg[u]] = w;
        g->eid[g->start[u] + deg[u]++] = e;
        if (u == w) continue;
        g->nbr[g->start[w] + deg[w]] = u;
        g->eid[g->start[w] + deg[w]++] = e;
    }
    free(ends);
    free(node);
    free(deg);
    return 0;
}

static void graph_free(bgraph *g) {
    free(g->vertex); free(g->start); free(g->nbr); free(g->eid);
    memset(g, 0, sizeof *g);
}

static int32_t edge_between(const bgraph *g, int32_t u, int32_t w) {
    for (int32_t k = g->start[u]; k < g->start[u + 1]; k++)
        if (g->nbr[k] == w) return g->eid[k];
    return -1;
}

int geo_mesh_fill_holes(geo_mesh *m, int *added, uf_error *err) {
    *added = 0;
    geo_edge_stats st;
    int rc = geo_edge_stats_compute(m->F, m->nf, &st, err);
    if (rc || m->nf < 3 || st.watertight) return rc;
    int32_t *be;
    int nb;
    rc = boundary_edges(m, &be, &nb, err);
    if (rc || nb < 3) { free(be); return rc; }
    bgraph g;
    rc = build_graph(m, be, nb, &g, err);
    int32_t *cyc = rc ? NULL : malloc((size_t)nb * 4 * sizeof *cyc);
    if (!rc && !cyc) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for holes");
    int ncyc = rc ? 0 : cycle_basis_34(&g, cyc, nb);
    if (ncyc < 0) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the cycle basis");
        ncyc = 0;
    }
    /* hole_to_faces: (h0,h1,h2); a quad (h0,h1,h2), (h2,h3,h0); each new face reversed
     * unless its first vertex ends the boundary edge along its first side */
    int32_t *nf = rc ? NULL : malloc(((size_t)ncyc * 2 + 1) * 3 * sizeof *nf);
    if (!rc && !nf) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for new faces");
    int n_new = 0;
    for (int c = 0; !rc && c < ncyc; c++) {
        const int32_t *h = cyc + 4 * c;
        int32_t tri[2][3] = {{h[0], h[1], h[2]}, {h[2], h[3], h[0]}};
        for (int t = 0; t < (h[3] < 0 ? 1 : 2); t++) {
            int32_t e = edge_between(&g, tri[t][0], tri[t][1]);
            int32_t a = g.vertex[tri[t][0]], b = g.vertex[tri[t][1]], d = g.vertex[tri[t][2]];
            int keep = e >= 0 && a == be[2 * e + 1];
            int32_t *f = nf + 3 * n_new;
            f[0] = keep ? a : d;
            f[1] = b;
            f[2] = keep ? d : a;
            double n[3], *p0 = m->V + 3 * (size_t)f[0], *p1 = m->V + 3 * (size_t)f[1], *p2 = m->V + 3 * (size_t)f[2];
            double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
            geo_vec3_cross(u, w, n);
            if (geo_vec3_norm(n) > 1e-13) n_new++; /* zero-area faces dropped */
        }
    }
    if (!rc && n_new) {
        if ((long long)m->nf + n_new > GEO_MESH_MAX_ELEMS) rc = UF_ERR(err, UF_ENOMEM, NULL, "too many faces");
        int32_t *F = rc ? NULL : realloc(m->F, ((size_t)m->nf + (size_t)n_new) * 3 * sizeof *F);
        if (!rc && !F) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for new faces");
        if (!rc) {
            memcpy(F + 3 * (size_t)m->nf, nf, (size_t)n_new * 3 * sizeof *F);
            m->F = F;
            m->nf += n_new;
            *added = n_new;
        }
    }
    free(nf);
    free(cyc);
    graph_free(&g);
    free(be);
    return rc;
}

typedef struct keyed { uint64_t key; int32_t from, to; } keyed;

static int cmp_keyed(const void *pa, const void *pb) {
    const keyed *a = pa, *b = pb;
    return (a->key > b->key) - (a->key < b->key);
}

static int boundary_edges(const geo_mesh *m, int32_t **be, int *nb, uf_error *err) {
    size_t n = (size_t)m->nf * 3;
    keyed *e = malloc((n ? n : 1) * sizeof *e);
    *be = malloc((n ? n : 1) * 2 * sizeof **be);
    *nb = 0;
    if (!e || !*be) { free(e); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for boundary edges"); }
    for (size_t i = 0; i < n; i++) {
        uint32_t a = (uint32_t)m->F[i], b = (uint32_t)m->F[i % 3 == 2 ? i - 2 : i + 1];
        /* trimesh's hashable_rows packs the sorted pair as min | max << 32 */
        e[i].key = a < b ? ((uint64_t)b << 32) | a : ((uint64_t)a << 32) | b;
        e[i].from = (int32_t)a;
        e[i].to = (int32_t)b;
    }
    qsort(e, n, sizeof *e, cmp_keyed);
    for (size_t i = 0; i < n;) {
        size_t j = i;
        while (j < n && e[j].key == e[i].key) j++;
        if (j - i == 1) {
            (*be)[2 * *nb] = e[i].from;
            (*be)[2 * *nb + 1] = e[i].to;
            (*nb)++;
        }
        i = j;
    }
    free(e);
    return 0;
}

/* ---- split and the largest component ------------------------------------------------------- */

int geo_mesh_largest_component(const geo_mesh *m, geo_mesh *out, int *n_components, uf_error *err) {
    geo_mesh_free(out);
    if (m->nf == 0) return UF_ERR(err, UF_EINVAL, NULL, "the mesh has no faces to split");
    int32_t *label = malloc((size_t)m->nf * sizeof *label);
    int32_t *sel = malloc((size_t)m->nf * sizeof *sel);
    int nc = 0, rc = 0;
    if (!label || !sel) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    if (!rc) rc = geo_face_components(m->F, m->nf, label, &nc, err);
    int *count = rc ? NULL : calloc((size_t)nc, sizeof *count);
    if (!rc && !count) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d components", nc);
    if (!rc) {
        /* vertices per component: faces bucketed by label (a counting sort, ascending
         * within a component), then each vertex counted once per component by stamping */
        int32_t *first = calloc((size_t)nc + 1, sizeof *first), *order = malloc((size_t)m->nf * sizeof *order);
        int32_t *stamp = malloc((size_t)(m->nv ? m->nv : 1) * sizeof *stamp);
        if (!first || !order || !stamp) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
        for (int f = 0; !rc && f < m->nf; f++) first[label[f] + 1]++;
        for (int c = 0; !rc && c < nc; c++) first[c + 1] += first[c];
        for (int f = 0; !rc && f < m->nf; f++) order[first[label[f]]++] = f;
        for (int i = 0; !rc && i < m->nv; i++) stamp[i] = -1;
        for (int i = 0; !rc && i < m->nf; i++) {
            int32_t f = order[i], c = label[f];
            for (int j = 0; j < 3; j++) {
                int32_t v = m->F[3 * (size_t)f + j];
                if (stamp[v] != c) { stamp[v] = c; count[c]++; }
            }
        }
        free(first);
        free(order);
        free(stamp);
    }
    if (!rc) {
        int best = 0;
        for (int c = 1; c < nc; c++)
            if (count[c] > count[best]) best = c; /* strictly greater: the first wins ties */
        int nsel = 0;
        for (int f = 0; f < m->nf; f++)
            if (label[f] == best) sel[nsel++] = f;
        rc = geo_mesh_submesh(m, sel, nsel, out, err);
        int added;
        if (!rc) rc = geo_mesh_fill_holes(out, &added, err);
    }
    if (n_components) *n_components = nc;
    free(count);
    free(sel);
    free(label);
    if (rc) geo_mesh_free(out);
    return rc;
}

int geo_mesh_largest_watertight(const geo_mesh *m, geo_mesh *out, int *n_components, int *n_watertight,
                                uf_error *err) {
    size_t nf = (size_t)m->nf, nv = (size_t)m->nv;
    int nc = 0, nw = 0, best = -1, best_nv = 0;
    int32_t *label = malloc((nf ? nf : 1) * sizeof *label), *order = malloc((nf ? nf : 1) * sizeof *order);
    int32_t *sub = malloc(3 * (nf ? nf : 1) * sizeof *sub);
    int *start = NULL, *cursor = NULL, *stamp = calloc(nv ? nv : 1, sizeof *stamp);
    int rc = label && order && sub && stamp ? 0 : UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the components");
    if (!rc) rc = geo_face_components(m->F, m->nf, label, &nc, err);
    if (!rc && (!(start = calloc((size_t)nc + 1, sizeof *start)) || !(cursor = malloc(((size_t)nc + 1) * sizeof *cursor))))
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for the components");
    if (!rc) { /* faces grouped by component, ascending within each (counting sort) */
        for (size_t f = 0; f < nf; f++) start[label[f] + 1]++;
        for (int c = 0; c < nc; c++) start[c + 1] += start[c];
        memcpy(cursor, start, (size_t)nc * sizeof *cursor);
        for (size_t f = 0; f < nf; f++) order[cursor[label[f]]++] = (int32_t)f;
    }
    for (int c = 0; !rc && c < nc; c++) {
        int a = start[c], b = start[c + 1], cnv = 0;
        if (b - a < 4) continue;
        for (int k = a; k < b; k++) memcpy(sub + 3 * (size_t)(k - a), m->F + 3 * (size_t)order[k], 3 * sizeof *sub);
        geo_edge_stats es;
        if ((rc = geo_edge_stats_compute(sub, b - a, &es, err)) != 0) break;
        if (!es.watertight) continue;
        nw++;
        for (int k = 0; k < 3 * (b - a); k++)
            if (stamp[sub[k]] != c + 1) stamp[sub[k]] = c + 1, cnv++;
        if (cnv > best_nv) best = c, best_nv = cnv;
    }
    if (!rc && best < 0)
        rc = UF_ERR(err, UF_ENUMERIC, NULL, "the alpha wrap has no watertight component (%d components)", nc);
    if (!rc) rc = geo_mesh_submesh(m, order + start[best], start[best + 1] - start[best], out, err);
    if (n_components) *n_components = nc;
    if (n_watertight) *n_watertight = nw;
    free(label), free(order), free(sub), free(start), free(cursor), free(stamp);
    return rc;
}
