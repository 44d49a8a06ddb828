/* stages/core/mesh/mesh_clean.c: geo_mesh_clean, trimesh's Trimesh(V, F, process, validate).
 *
 * The order is trimesh 4.x's Trimesh.process(validate): (validate) unique ∧ non-degenerate
 * faces, fix_winding, fix_inversion; then remove non-finite vertices and merge vertices.
 * Both steps run when either flag is set, as trimesh's constructor calls process() for
 * `process or validate`.
 */
#include "stages/core/mesh/mesh_clean.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/base/vec3.h"
#include "stages/core/mesh/mesh_topology.h"

/* Keeps face f where keep[f]; face order is kept. */
static void keep_faces(geo_mesh *m, const char *keep) {
    int n = 0;
    for (int f = 0; f < m->nf; f++)
        if (keep[f]) {
            memmove(m->F + 3 * (size_t)n, m->F + 3 * (size_t)f, 3 * sizeof *m->F);
            n++;
        }
    m->nf = n;
}

typedef struct tri_key { int32_t v[3]; int32_t face; } tri_key;

static int cmp_tri_key(const void *pa, const void *pb) {
    const tri_key *a = pa, *b = pb;
    for (int j = 0; j < 3; j++)
        if (a->v[j] != b->v[j]) return a->v[j] < b->v[j] ? -1 : 1;
    return (a->face > b->face) - (a->face < b->face);
}

/* unique_faces ∧ nondegenerate_faces (trimesh's validate). */
static int drop_duplicate_and_degenerate(geo_mesh *m, uf_error *err) {
    char *keep = calloc((size_t)m->nf, 1);
    tri_key *k = malloc((size_t)m->nf * sizeof *k);
    if (!keep || !k) { free(keep); free(k); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf); }
    for (int f = 0; f < m->nf; f++) {
        int32_t a = m->F[3 * f], b = m->F[3 * f + 1], c = m->F[3 * f + 2], t;
        if (a > b) { t = a; a = b; b = t; }
        if (b > c) { t = b; b = c; c = t; }
        if (a > b) { t = a; a = b; b = t; }
        k[f] = (tri_key){{a, b, c}, f};
    }
    qsort(k, (size_t)m->nf, sizeof *k, cmp_tri_key);
    for (int i = 0; i < m->nf; i++)
        if (i == 0 || memcmp(k[i].v, k[i - 1].v, sizeof k[i].v) != 0)
            keep[k[i].face] = 1; /* the first (lowest) face of each sorted-corner triple */
    /* heights of the triangle over its sides a = v1−v0 and b = v2−v0: |a×b|/|a|, |a×b|/|b| */
    for (int f = 0; f < m->nf; f++) {
        const double *p0 = m->V + 3 * (size_t)m->F[3 * f], *p1 = m->V + 3 * (size_t)m->F[3 * f + 1],
                     *p2 = m->V + 3 * (size_t)m->F[3 * f + 2];
        double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double c[3];
        geo_vec3_cross(a, b, c);
        double cr = geo_vec3_norm(c), la = geo_vec3_norm(a), lb = geo_vec3_norm(b);
        double ha = la > 0 ? cr / la : 0, hb = lb > 0 ? cr / lb : 0;
        if (!(ha > 1e-8 && hb > 1e-8)) keep[f] = 0;
    }
    keep_faces(m, keep);
    free(keep);
    free(k);
    return 0;
}

static void reverse_face(int32_t *f) {
    int32_t t = f[0];
    f[0] = f[2];
    f[2] = t;
}

/* fix_winding: breadth-first over the face adjacency from the lowest face of each
 * component; a child whose shared edge (the lowest, if several) runs the same way as in
 * its parent is reversed. */
static int fix_winding(geo_mesh *m, uf_error *err) {
    int32_t *pairs, *edges;
    int np;
    int rc = geo_face_adjacency(m->F, m->nf, &pairs, &edges, &np, err);
    if (rc) return rc;
    int32_t *start = calloc((size_t)m->nf + 1, sizeof *start), *nbr = malloc(((size_t)np * 2 + 1) * sizeof *nbr);
    int32_t *queue = malloc((size_t)m->nf * sizeof *queue), *fill = calloc((size_t)m->nf + 1, sizeof *fill);
    char *seen = calloc((size_t)m->nf, 1);
    if (!start || !nbr || !queue || !fill || !seen) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for fix_winding");
    for (int i = 0; !rc && i < np; i++) { start[pairs[2 * i] + 1]++; start[pairs[2 * i + 1] + 1]++; }
    for (int f = 0; !rc && f < m->nf; f++) start[f + 1] += start[f];
    for (int i = 0; !rc && i < np; i++)
        for (int j = 0; j < 2; j++) {
            int32_t a = pairs[2 * i + j], b = pairs[2 * i + 1 - j];
            nbr[start[a] + fill[a]++] = b;
        }
    for (int f = 0; !rc && f < m->nf; f++) { /* neighbours ascending */
        int32_t *s = nbr + start[f];
        int n = start[f + 1] - start[f];
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && s[j - 1] > s[j]; j--) { int32_t t = s[j]; s[j] = s[j - 1]; s[j - 1] = t; }
    }
    for (int root = 0; !rc && root < m->nf; root++) {
        if (seen[root] || start[root] == start[root + 1]) continue;
        int head = 0, tail = 0;
        queue[tail++] = root;
        seen[root] = 1;
        while (head < tail) {
            int32_t p = queue[head++];
            for (int32_t k = start[p]; k < start[p + 1]; k++) {
                int32_t c = nbr[k];
                if (seen[c]) continue;
                seen[c] = 1;
                queue[tail++] = c;
                const int32_t *P = m->F + 3 * (size_t)p;
                int32_t *C = m->F + 3 * (size_t)c;
                uint64_t best = UINT64_MAX;
                int same = 0;
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        int32_t a0 = P[i], a1 = P[(i + 1) % 3], b0 = C[j], b1 = C[(j + 1) % 3];
                        if (!((a0 == b0 && a1 == b1) || (a0 == b1 && a1 == b0))) continue;
                        uint32_t lo = (uint32_t)(a0 < a1 ? a0 : a1), hi = (uint32_t)(a0 < a1 ? a1 : a0);
                        uint64_t key = ((uint64_t)hi << 32) | lo; /* trimesh's row hash order */
                        if (key < best) { best = key; same = a0 == b0; }
                    }
                if (same) reverse_face(C);
            }
        }
    }
    free(start); free(nbr); free(queue); free(fill); free(seen);
    free(pairs); free(edges);
    return rc;
}

/* fix_inversion on a watertight mesh: outward normals (positive signed volume). */
static int fix_inversion(geo_mesh *m, uf_error *err) {
    int bodies, rc = geo_body_count(m->F, m->nf, m->nv, &bodies, err);
    if (rc) return rc;
    int32_t *label = malloc((size_t)m->nf * sizeof *label);
    int nc = 1;
    if (!label) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    if (bodies > 1) rc = geo_face_components(m->F, m->nf, label, &nc, err);
    double *vol = rc ? NULL : calloc((size_t)nc, sizeof *vol);
    if (!rc && !vol) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d components", nc);
    if (!rc && (bodies <= 1 || nc == 1)) {
        if (geo_signed_volume(m->V, m->F, m->nf) < 0)
            for (int f = 0; f < m->nf; f++) reverse_face(m->F + 3 * (size_t)f);
    } else if (!rc) {
        for (int f = 0; f < m->nf; f++) vol[label[f]] += geo_signed_volume(m->V, m->F + 3 * (size_t)f, 1);
        for (int f = 0; f < m->nf; f++)
            if (vol[label[f]] < 0) reverse_face(m->F + 3 * (size_t)f);
    }
    free(vol);
    free(label);
    return rc;
}

/* Keeps vertex i as new index map[i] (≥ 0) or drops it (−1); faces are remapped, and those
 * touching a dropped vertex removed.  Vertex data follows the first vertex mapped to an
 * index (map must be non-decreasing over the kept vertices' first occurrences). */
static int remap_vertices(geo_mesh *m, const int32_t *map, int nv_new, uf_error *err) {
    char *keep = malloc((size_t)(m->nf ? m->nf : 1));
    if (!keep) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    for (int f = 0; f < m->nf; f++) {
        keep[f] = 1;
        for (int j = 0; j < 3; j++) {
            int32_t *v = m->F + 3 * (size_t)f + j;
            if (map[*v] < 0) keep[f] = 0;
            else *v = map[*v];
        }
    }
    keep_faces(m, keep);
    free(keep);
    char *done = calloc((size_t)(nv_new ? nv_new : 1), 1);
    if (!done) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", nv_new);
    for (int i = 0; i < m->nv; i++) {
        int32_t t = map[i];
        if (t < 0 || done[t]) continue;
        done[t] = 1; /* t ≤ i: compacting in place never overwrites an unread vertex */
        memmove(m->V + 3 * (size_t)t, m->V + 3 * (size_t)i, 3 * sizeof *m->V);
        if (m->rgba) memmove(m->rgba + 4 * (size_t)t, m->rgba + 4 * (size_t)i, 4);
        for (int s = 0; s < m->n_scalars; s++) m->scalars[s][t] = m->scalars[s][i];
    }
    free(done);
    m->nv = nv_new;
    return 0;
}

typedef struct vkey { double k[3]; int32_t v; } vkey;

static int cmp_vkey(const void *pa, const void *pb) {
    const vkey *a = pa, *b = pb;
    for (int j = 0; j < 3; j++)
        if (a->k[j] != b->k[j]) return a->k[j] < b->k[j] ? -1 : 1;
    return (a->v > b->v) - (a->v < b->v);
}

/* remove_infinite_values, then merge_vertices (digits 8, no normals, referenced only). */
static int process_vertices(geo_mesh *m, uf_error *err) {
    int32_t *map = malloc((size_t)m->nv * sizeof *map);
    vkey *k = malloc((size_t)m->nv * sizeof *k);
    char *ref = calloc((size_t)m->nv, 1);
    int rc = 0, n = 0, nk = 0;
    if (!map || !k || !ref) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", m->nv); goto done; }
    for (int i = 0; i < m->nv; i++) {
        const double *x = m->V + 3 * (size_t)i;
        map[i] = isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) ? n++ : -1;
    }
    if (n < m->nv && (rc = remap_vertices(m, map, n, err))) goto done;
    /* merge: key round(v·1e8) (half to even, as numpy), first occurrence of each key kept */
    for (int i = 0; i < 3 * m->nf; i++) ref[m->F[i]] = 1;
    for (int i = 0; i < m->nv; i++) {
        if (m->nf && !ref[i]) continue;
        for (int j = 0; j < 3; j++) k[nk].k[j] = nearbyint(m->V[3 * (size_t)i + j] * 1e8) + 0.0; /* −0 → +0 */
        k[nk++].v = i;
    }
    qsort(k, (size_t)nk, sizeof *k, cmp_vkey);
    for (int i = 0; i < m->nv; i++) map[i] = -1;
    for (int i = 0; i < nk; i++) {
        int first = i == 0 || memcmp(k[i].k, k[i - 1].k, sizeof k[i].k) != 0;
        map[k[i].v] = first ? k[i].v : map[k[i - 1].v]; /* the group's first vertex */
    }
    n = 0;
    for (int i = 0; i < m->nv; i++) /* renumber the representatives in vertex order */
        if (map[i] == i) map[i] = n++;
        else if (map[i] >= 0) map[i] = map[map[i]];
    rc = remap_vertices(m, map, n, err);
done:
    free(map);
    free(k);
    free(ref);
    return rc;
}

int geo_mesh_clean(geo_mesh *m, int process, int validate, uf_error *err) {
    if (!(process || validate) || m->nv == 0 || m->nf == 0) return 0;
    int rc = 0;
    if (validate) {
        rc = drop_duplicate_and_degenerate(m, err);
        geo_edge_stats st;
        if (!rc) rc = geo_edge_stats_compute(m->F, m->nf, &st, err);
        if (!rc && !st.winding_consistent && m->nf) rc = fix_winding(m, err);
        if (!rc) rc = geo_edge_stats_compute(m->F, m->nf, &st, err);
        if (!rc && st.watertight) rc = fix_inversion(m, err);
    }
    if (!rc) rc = process_vertices(m, err);
    return rc;
}
