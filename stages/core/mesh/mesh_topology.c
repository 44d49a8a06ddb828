/* stages/core/mesh/mesh_topology.c: edges, adjacency, components and the global properties
 * trimesh reports (watertight, winding, Euler number, bodies, volume, convexity).
 *
 * Everything starts from the 3·nf face edges sorted by their undirected key
 * k = (min << 32) | max, ties by face then corner (bucketed by vertex), so every result is
 * deterministic; the groups of equal keys are the undirected edges.  O(nf) time and memory.
 */
#include "stages/core/mesh/mesh_topology.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/dsu.h"
#include "stages/core/base/vec3.h"

typedef struct face_edge {
    uint64_t key;    /* (min << 32) | max */
    int32_t face;
    int32_t from;    /* the directed edge's first vertex */
} face_edge;

/* The face edges (3·nf) sorted by key, ties by face then corner; caller frees.
 * A counting sort by the smaller vertex (stable, so faces stay ascending within a bucket),
 * then a stable insertion sort of each bucket by the larger vertex: buckets hold the few
 * edges around one vertex, so this is O(nf) and touches memory in order. */
static face_edge *sorted_edges(const int32_t *F, int nf, uf_error *err) {
    size_t n = (size_t)nf * 3;
    int32_t nb = 0;
    for (size_t i = 0; i < n; i++)
        if (F[i] >= nb) nb = F[i] + 1;
    face_edge *e = malloc((n ? n : 1) * sizeof *e);
    size_t *start = calloc((size_t)nb + 1, sizeof *start);
    if (!e || !start) {
        free(e);
        free(start);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu face edges", n);
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        int32_t a = F[i], b = F[i % 3 == 2 ? i - 2 : i + 1];
        start[(a < b ? a : b) + 1]++;
    }
    for (int32_t v = 0; v < nb; v++) start[v + 1] += start[v];
    for (size_t i = 0; i < n; i++) {
        uint32_t a = (uint32_t)F[i], b = (uint32_t)F[i % 3 == 2 ? i - 2 : i + 1];
        face_edge *x = &e[start[a < b ? a : b]++];
        x->key = a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
        x->face = (int32_t)(i / 3);
        x->from = (int32_t)a;
    }
    /* start[v] now ends bucket v */
    for (int32_t v = 0; v < nb; v++) {
        size_t lo = v ? start[v - 1] : 0, hi = start[v];
        for (size_t i = lo + 1; i < hi; i++) {
            face_edge x = e[i];
            size_t j = i;
            for (; j > lo && e[j - 1].key > x.key; j--) e[j] = e[j - 1];
            e[j] = x;
        }
    }
    free(start);
    return e;
}

int geo_face_adjacency(const int32_t *F, int nf, int32_t **pairs, int32_t **edges, int *n, uf_error *err) {
    *pairs = *edges = NULL;
    *n = 0;
    face_edge *e = sorted_edges(F, nf, err);
    if (!e) return UF_ENOMEM;
    size_t ne = (size_t)nf * 3, np = 0;
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        while (j < ne && e[j].key == e[i].key) j++;
        if (j - i == 2 && e[i].face != e[i + 1].face) np++;
        i = j;
    }
    if (np) {
        *pairs = malloc(np * 2 * sizeof **pairs);
        *edges = malloc(np * 2 * sizeof **edges);
        if (!*pairs || !*edges) {
            free(*pairs); free(*edges); free(e);
            *pairs = *edges = NULL;
            return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu face pairs", np);
        }
    }
    size_t k = 0;
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        while (j < ne && e[j].key == e[i].key) j++;
        if (j - i == 2 && e[i].face != e[i + 1].face) {
            (*pairs)[2 * k] = e[i].face;   /* sorted by face within a key: a < b */
            (*pairs)[2 * k + 1] = e[i + 1].face;
            (*edges)[2 * k] = (int32_t)(e[i].key >> 32);
            (*edges)[2 * k + 1] = (int32_t)(e[i].key & 0xffffffffu);
            k++;
        }
        i = j;
    }
    free(e);
    *n = (int)np;
    return 0;
}

int geo_edge_stats_compute(const int32_t *F, int nf, geo_edge_stats *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    face_edge *e = sorted_edges(F, nf, err);
    if (!e) return UF_ENOMEM;
    size_t ne = (size_t)nf * 3;
    int consistent = 1;
    for (size_t i = 0; i < ne;) {
        size_t j = i;
        while (j < ne && e[j].key == e[i].key) j++;
        out->n_unique++;
        if (j - i == 2) {
            out->n_paired += 2;
            /* trimesh's test: the first edge ends where the second starts (for a
             * degenerate edge (u,u) this holds trivially) */
            int32_t lo = (int32_t)(e[i].key >> 32), hi = (int32_t)(e[i].key & 0xffffffffu);
            int32_t to = e[i].from == lo ? hi : lo;
            if (to != e[i + 1].from) consistent = 0;
        }
        i = j;
    }
    free(e);
    out->watertight = nf > 0 && out->n_paired == (long long)ne;
    out->winding_consistent = nf > 0 && consistent;
    return 0;
}

int geo_euler_number(const int32_t *F, int nf, int nv, long long *chi, uf_error *err) {
    geo_edge_stats st;
    int rc = geo_edge_stats_compute(F, nf, &st, err);
    if (rc) return rc;
    char *used = calloc((size_t)(nv ? nv : 1), 1);
    if (!used) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    long long nref = 0;
    for (size_t i = 0; i < (size_t)nf * 3; i++)
        if (!used[F[i]]) { used[F[i]] = 1; nref++; }
    free(used);
    *chi = nref - st.n_unique + nf;
    return 0;
}

int geo_body_count(const int32_t *F, int nf, int nv, int *count, uf_error *err) {
    int32_t *p = malloc((size_t)(nv ? nv : 1) * sizeof *p);
    if (!p) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv);
    geo_dsu_init(p, nv);
    for (int f = 0; f < nf; f++) {
        geo_dsu_union(p, F[3 * f], F[3 * f + 1]);
        geo_dsu_union(p, F[3 * f], F[3 * f + 2]);
    }
    int n = 0;
    for (int i = 0; i < nv; i++) n += geo_dsu_find(p, i) == i;
    free(p);
    *count = n;
    return 0;
}

double geo_signed_volume(const double *V, const int32_t *F, int nf) {
    double vol = 0;
    for (int f = 0; f < nf; f++) {
        const double *a = V + 3 * (size_t)F[3 * f], *b = V + 3 * (size_t)F[3 * f + 1], *c = V + 3 * (size_t)F[3 * f + 2];
        vol += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return vol / 6.0;
}

int geo_face_components(const int32_t *F, int nf, int32_t *labels, int *n_components, uf_error *err) {
    int32_t *pairs, *edges;
    int np;
    int rc = geo_face_adjacency(F, nf, &pairs, &edges, &np, err);
    if (rc) return rc;
    int32_t *p = malloc((size_t)(nf ? nf : 1) * sizeof *p);
    if (!p) { free(pairs); free(edges); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", nf); }
    geo_dsu_init(p, nf);
    for (int i = 0; i < np; i++) geo_dsu_union(p, pairs[2 * i], pairs[2 * i + 1]);
    /* roots are the smallest face of their set, so first-seen order = lowest-face order */
    int n = 0;
    for (int f = 0; f < nf; f++) {
        int32_t r = geo_dsu_find(p, f);
        labels[f] = r == f ? n++ : labels[r];
    }
    free(p);
    free(pairs);
    free(edges);
    *n_components = n;
    return 0;
}

/* n = (b − a)×(c − a) */
static void face_normal(const double *a, const double *b, const double *c, double *n) {
    double u[3], w[3];
    geo_vec3_sub(b, a, u), geo_vec3_sub(c, a, w);
    geo_vec3_cross(u, w, n);
}

/* The bounding-box diagonal of the referenced vertices (trimesh's mesh.scale). */
static double scale_of(const double *V, const int32_t *F, int nf) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < (size_t)nf * 3; i++)
        for (int a = 0; a < 3; a++) {
            double x = V[3 * (size_t)F[i] + a];
            if (x < lo[a]) lo[a] = x;
            if (x > hi[a]) hi[a] = x;
        }
    if (nf == 0) return 0;
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* is_convex given the mesh's edge statistics (computed once by the caller). */
static int is_convex_with(const double *V, int nv, const int32_t *F, int nf, const geo_edge_stats *st,
                          int *convex, uf_error *err) {
    *convex = 0;
    int bodies, rc = st->watertight ? geo_body_count(F, nf, nv, &bodies, err) : 0;
    if (rc || !st->watertight || bodies != 1) return rc;
    int32_t *pairs, *edges;
    int np;
    rc = geo_face_adjacency(F, nf, &pairs, &edges, &np, err);
    if (rc) return rc;
    /* projection of B's far corner onto A's unit normal, from the shared edge's first vertex:
     * positive means B bends outward past A's plane, i.e. a locally concave fold */
    double worst = -INFINITY;
    int any = 0;
    for (int i = 0; i < np; i++) {
        const int32_t *A = F + 3 * (size_t)pairs[2 * i], *B = F + 3 * (size_t)pairs[2 * i + 1];
        double nA[3], nB[3];
        face_normal(V + 3 * (size_t)A[0], V + 3 * (size_t)A[1], V + 3 * (size_t)A[2], nA);
        face_normal(V + 3 * (size_t)B[0], V + 3 * (size_t)B[1], V + 3 * (size_t)B[2], nB);
        double lA = geo_vec3_norm(nA), lB = geo_vec3_norm(nB);
        if (!(lA / 2 > 1e-13 && lB / 2 > 1e-13)) continue;
        int32_t u = edges[2 * i], w = edges[2 * i + 1], other = -1;
        for (int j = 0; j < 3; j++)
            if (B[j] != u && B[j] != w) other = B[j];
        if (other < 0) continue; /* cannot happen for a face of non-zero area */
        const double *o = V + 3 * (size_t)u, *x = V + 3 * (size_t)other;
        double d = ((x[0] - o[0]) * nA[0] + (x[1] - o[1]) * nA[1] + (x[2] - o[2]) * nA[2]) / lA;
        if (d > worst) worst = d;
        any = 1;
    }
    free(pairs);
    free(edges);
    *convex = any && worst < 1e-5 * scale_of(V, F, nf);
    return 0;
}

int geo_is_convex(const double *V, int nv, const int32_t *F, int nf, int *convex, uf_error *err) {
    geo_edge_stats st;
    int rc = geo_edge_stats_compute(F, nf, &st, err);
    if (rc) {
        *convex = 0;
        return rc;
    }
    return is_convex_with(V, nv, F, nf, &st, convex, err);
}

int geo_mesh_props_measure(const geo_mesh *m, geo_mesh_props *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    geo_edge_stats st;
    int rc = geo_edge_stats_compute(m->F, m->nf, &st, err);
    if (!rc) rc = is_convex_with(m->V, m->nv, m->F, m->nf, &st, &out->convex, err);
    if (rc) return rc;
    long long nref = 0;
    char *used = calloc((size_t)(m->nv ? m->nv : 1), 1);
    if (!used) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", m->nv);
    for (size_t i = 0; i < (size_t)m->nf * 3; i++)
        if (!used[m->F[i]]) { used[m->F[i]] = 1; nref++; }
    free(used);
    out->euler_number = nref - st.n_unique + m->nf; /* trimesh's euler_number, as geo_euler_number */
    out->watertight = st.watertight;
    out->orientability = st.winding_consistent;
    /* centre of mass of the solid: Σ_f det_f (v0+v1+v2) / (24 · volume), det_f = v0·(v1×v2) */
    double vol = geo_signed_volume(m->V, m->F, m->nf), c[3] = {0, 0, 0};
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->V + 3 * (size_t)m->F[3 * f], *b = m->V + 3 * (size_t)m->F[3 * f + 1],
                     *d = m->V + 3 * (size_t)m->F[3 * f + 2];
        double det = a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) + a[2] * (b[0] * d[1] - b[1] * d[0]);
        for (int k = 0; k < 3; k++) c[k] += det * (a[k] + b[k] + d[k]);
    }
    int finite = 1;
    for (int k = 0; k < 3; k++) finite &= isfinite(c[k] / (24.0 * vol));
    out->volume = st.watertight && st.winding_consistent && finite && vol > 0;
    double chi = (double)out->euler_number;
    out->genus = st.winding_consistent ? (2.0 - chi) / 2.0 : 2.0 - chi;
    return 0;
}
