/* stages/core/remesh/surface_remesh.c: remesh, decimate, component filter and upsample loop of the
 * marching-cubes pipeline, on geo_mesh (see surface_remesh.h). */
#include "stages/core/remesh/surface_remesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/cgal/cgal_shim.h"
#include "stages/core/base/dsu.h"
#include "stages/core/base/vec3.h"
#include "stages/core/remesh/acvd.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"

static int cmp_i64(const void *a, const void *b) {
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

double geo_avg_edge_length(const double *V, const int32_t *F, int nf) {
    size_t n = 3 * (size_t)nf;
    int64_t *k = malloc((n ? n : 1) * sizeof *k);
    if (!k) return NAN;
    for (size_t i = 0; i < n; i++) {
        int64_t a = F[i], b = F[i - i % 3 + (i % 3 + 1) % 3];
        k[i] = a < b ? (a << 31) | b : (b << 31) | a;
    }
    qsort(k, n, sizeof *k, cmp_i64);
    double sum = 0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (i && k[i] == k[i - 1]) continue;
        const double *p = V + 3 * (k[i] >> 31), *q = V + 3 * (k[i] & 0x7fffffff);
        sum += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
        m++;
    }
    free(k);
    return m ? sum / (double)m : 0;
}

/* Replaces m's geometry by (V, nv, F, nf), taking ownership; scalars and colours dropped. */
static void take(geo_mesh *m, double *V, int nv, int32_t *F, int nf) {
    geo_mesh_free(m);
    m->V = V;
    m->nv = nv;
    m->F = F;
    m->nf = nf;
}

int geo_mesh_keep_components(geo_mesh *m, int min_size, int by_vertices, uf_error *err) {
    int nc = 0, rc = 0;
    int32_t *lab = malloc(((size_t)m->nf + 1) * sizeof *lab), *faces = malloc(((size_t)m->nf + 1) * sizeof *faces);
    int *size = NULL, *stamp = NULL, *start = NULL;
    if (!lab || !faces) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for components"); goto done; }
    if ((rc = geo_face_components(m->F, m->nf, lab, &nc, err))) goto done;
    size = calloc((size_t)nc + 1, sizeof *size);
    start = calloc((size_t)nc + 2, sizeof *start);
    stamp = malloc(((size_t)m->nv + 1) * sizeof *stamp);
    if (!size || !start || !stamp) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for components"); goto done; }
    for (int i = 0; i < m->nv; i++) stamp[i] = -1;
    for (int f = 0; f < m->nf; f++) {
        if (!by_vertices) { size[lab[f]]++; continue; }
        for (int j = 0; j < 3; j++)
            if (stamp[m->F[3 * f + j]] != lab[f]) stamp[m->F[3 * f + j]] = lab[f], size[lab[f]]++;
    }
    /* a vertex shared by two components (a non-manifold pinch) counts in both; fine here */
    for (int f = 0; f < m->nf; f++) start[lab[f] + 1]++;
    for (int c = 0; c < nc; c++) start[c + 1] += start[c];
    int n = 0;
    for (int c = 0; c < nc; c++) if (size[c] >= min_size) n += start[c + 1] - start[c];
    int *pos = calloc((size_t)nc + 1, sizeof *pos);
    if (!pos) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory for components"); goto done; }
    for (int c = 0, acc = 0; c < nc; c++) { pos[c] = acc; if (size[c] >= min_size) acc += start[c + 1] - start[c]; }
    for (int f = 0; f < m->nf; f++) if (size[lab[f]] >= min_size) faces[pos[lab[f]]++] = f;
    free(pos);
    geo_mesh out;
    geo_mesh_init(&out);
    if (!(rc = geo_mesh_submesh(m, faces, n, &out, err))) {
        geo_mesh_free(m);
        *m = out;
    }
done:
    free(lab); free(faces); free(size); free(start); free(stamp);
    return rc;
}

static int degenerate(const double *V, const int32_t *t) {
    const double *p = V + 3 * t[0], *q = V + 3 * t[1], *r = V + 3 * t[2];
    double a[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, b[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    double c[3];
    geo_vec3_cross(a, b, c);
    double cn = geo_vec3_norm(c), an = geo_vec3_norm(a), bn = geo_vec3_norm(b);
    return !(an > 0 && bn > 0 && cn / an > 1e-8 && cn / bn > 1e-8);
}

typedef struct hedge { int64_t key; int32_t f; } hedge; /* key first: sorted with cmp_i64 */

static int64_t hkey(int32_t u, int32_t v) { return ((int64_t)u << 31) | v; }

/* The face holding directed edge u→v, if exactly one; else -1. */
static int32_t face_of(const hedge *h, size_t n, int32_t u, int32_t v) {
    int64_t k = hkey(u, v);
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (h[mid].key < k) lo = mid + 1;
        else hi = mid;
    }
    if (lo >= n || h[lo].key != k || (lo + 1 < n && h[lo + 1].key == k)) return -1;
    return h[lo].f;
}

int geo_mesh_flip_degenerate_faces(geo_mesh *m, int *n_flips, uf_error *err) {
    size_t n3 = 3 * (size_t)m->nf;
    hedge *h = malloc((n3 + 1) * sizeof *h);
    unsigned char *used = malloc((size_t)m->nf + 1);
    if (!h || !used) { free(h); free(used); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf); }
    int total = 0;
    for (int pass = 0, flips = 1; flips && pass < 32; pass++) {
        flips = 0;
        for (size_t c = 0; c < n3; c++) h[c].key = hkey(m->F[c], m->F[c - c % 3 + (c % 3 + 1) % 3]), h[c].f = (int32_t)(c / 3);
        qsort(h, n3, sizeof *h, cmp_i64);
        memset(used, 0, (size_t)m->nf);
        for (int f = 0; f < m->nf; f++) {
            int32_t *t = m->F + 3 * (size_t)f;
            if (used[f] || !degenerate(m->V, t)) continue;
            int j = 0;
            double best = -1;
            for (int k = 0; k < 3; k++) {
                const double *p = m->V + 3 * t[k], *q = m->V + 3 * t[(k + 1) % 3];
                double l = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
                if (l > best) best = l, j = k;
            }
            int32_t x = t[j], y = t[(j + 1) % 3], z = t[(j + 2) % 3];
            int32_t g = face_of(h, n3, y, x);
            if (g < 0 || g == f || used[g] || degenerate(m->V, m->F + 3 * (size_t)g)) continue;
            int32_t *u = m->F + 3 * (size_t)g, w = -1;
            for (int k = 0; k < 3; k++)
                if (u[k] != x && u[k] != y) w = u[k];
            if (w < 0 || w == z) continue;
            t[0] = y, t[1] = z, t[2] = w;
            u[0] = z, u[1] = x, u[2] = w;
            used[f] = used[g] = 1;
            flips++;
        }
        total += flips;
    }
    free(h);
    free(used);
    if (n_flips) *n_flips = total;
    return 0;
}

typedef struct vkey { double x, y, z; int32_t i; } vkey;

static int cmp_vkey(const void *pa, const void *pb) {
    const vkey *a = pa, *b = pb;
    if (a->x != b->x) return a->x < b->x ? -1 : 1;
    if (a->y != b->y) return a->y < b->y ? -1 : 1;
    if (a->z != b->z) return a->z < b->z ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

int geo_mesh_separate_coincident_vertices(geo_mesh *m, double step, int *n_moved, uf_error *err) {
    if (n_moved) *n_moved = 0;
    vkey *k = malloc(((size_t)m->nv + 1) * sizeof *k);
    unsigned char *dup = calloc((size_t)m->nv + 1, 1);
    double *sum = NULL;
    int *cnt = NULL, moved = 0;
    if (!k || !dup) { free(k); free(dup); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertices", m->nv); }
    for (int i = 0; i < m->nv; i++) k[i] = (vkey){m->V[3 * i], m->V[3 * i + 1], m->V[3 * i + 2], i};
    qsort(k, (size_t)m->nv, sizeof *k, cmp_vkey);
    for (int i = 1; i < m->nv; i++)
        if (k[i].x == k[i - 1].x && k[i].y == k[i - 1].y && k[i].z == k[i - 1].z) dup[k[i].i] = dup[k[i - 1].i] = 1, moved++;
    free(k);
    if (moved) {
        sum = calloc(3 * ((size_t)m->nv + 1), sizeof *sum);
        cnt = calloc((size_t)m->nv + 1, sizeof *cnt);
        if (!sum || !cnt) { free(sum); free(cnt); free(dup); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
        for (size_t c = 0; c < 3 * (size_t)m->nf; c++) {
            int32_t v = m->F[c];
            if (!dup[v]) continue;
            for (int d = 1; d < 3; d++) {
                int32_t u = m->F[c - c % 3 + (c % 3 + (size_t)d) % 3];
                for (int q = 0; q < 3; q++) sum[3 * (size_t)v + q] += m->V[3 * (size_t)u + q];
                cnt[v]++;
            }
        }
        moved = 0;
        for (int v = 0; v < m->nv; v++)
            if (dup[v] && cnt[v]) {
                for (int q = 0; q < 3; q++) m->V[3 * v + q] += step * (sum[3 * v + q] / cnt[v] - m->V[3 * v + q]);
                moved++;
            }
    }
    free(sum);
    free(cnt);
    free(dup);
    if (n_moved) *n_moved = moved;
    return 0;
}

/* Joins in par (a union-find over the corners c = 3f + j) the corners of one vertex whose
 * faces share an edge (the vertex and another) used by exactly two faces: each set is then
 * one fan of its vertex. */
static int join_fans(const geo_mesh *m, int32_t *par, uf_error *err) {
    size_t n3 = 3 * (size_t)m->nf;
    int64_t *key = malloc((2 * n3 + 1) * sizeof *key);
    if (!key) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    /* each face edge (a, b) of face f gives two corner keys: (edge, corner of a) and (edge, corner of b) */
    for (size_t c = 0; c < n3; c++) {
        size_t f = c / 3, j = c % 3, c2 = 3 * f + (j + 1) % 3;
        int64_t a = m->F[c], b = m->F[c2];
        int64_t e = a < b ? (a << 31) | b : (b << 31) | a;
        key[2 * c] = e;     /* sorted below with the corner indices packed alongside */
        key[2 * c + 1] = (int64_t)c;
    }
    /* sort edge records (edge key, face edge index) */
    typedef struct { int64_t e; int32_t c; } rec;
    rec *r = malloc((n3 + 1) * sizeof *r);
    if (!r) { free(key); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
    for (size_t c = 0; c < n3; c++) r[c].e = key[2 * c], r[c].c = (int32_t)c;
    free(key);
    qsort(r, n3, sizeof *r, cmp_i64); /* e is the first member: sorts by edge key */
    for (size_t i = 0; i < n3;) {
        size_t j = i;
        while (j < n3 && r[j].e == r[i].e) j++;
        if (j - i == 2) {
            /* face edges p (a→b in face fp) and q: join the corners at equal vertices */
            size_t p = (size_t)r[i].c, q = (size_t)r[i + 1].c;
            size_t fp = p / 3, fq = q / 3;
            for (int s = 0; s < 2; s++) {
                size_t cp = s ? 3 * fp + (p % 3 + 1) % 3 : p;
                for (int t = 0; t < 3; t++) {
                    size_t cq = 3 * fq + (size_t)t;
                    if (m->F[cq] == m->F[cp]) geo_dsu_union(par, (int32_t)cp, (int32_t)cq);
                }
            }
        }
        i = j;
    }
    free(r);
    return 0;
}

/* Room for `extra` more vertices in V, rgba and the scalars. */
static int grow_vertices(geo_mesh *m, int extra, uf_error *err) {
    if ((long long)m->nv + extra > GEO_MESH_MAX_ELEMS) return UF_ERR(err, UF_ENOMEM, NULL, "too many vertices");
    double *V = realloc(m->V, 3 * ((size_t)m->nv + extra) * sizeof *V);
    if (!V) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d vertex copies", extra);
    m->V = V;
    uint8_t *rgba = NULL;
    if (m->rgba && !(rgba = realloc(m->rgba, 4 * ((size_t)m->nv + extra))))
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (rgba) m->rgba = rgba;
    for (int s = 0; s < m->n_scalars; s++) {
        double *x = realloc(m->scalars[s], ((size_t)m->nv + extra) * sizeof *x);
        if (!x) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        m->scalars[s] = x;
    }
    return 0;
}

int geo_mesh_split_nonmanifold_vertices(geo_mesh *m, int *n_split, uf_error *err) {
    if (n_split) *n_split = 0;
    size_t n3 = 3 * (size_t)m->nf;
    int32_t *par = malloc((n3 + 1) * sizeof *par), *root_v = NULL, *copy = NULL;
    if (!par) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %d faces", m->nf);
    geo_dsu_init(par, (int32_t)n3);
    int rc = join_fans(m, par, err);
    if (rc) { free(par); return rc; }
    /* the first fan of each vertex keeps it; other fans get copies */
    root_v = malloc(((size_t)m->nv + 1) * sizeof *root_v);
    copy = malloc((n3 + 1) * sizeof *copy);
    if (!root_v || !copy) { free(par); free(root_v); free(copy); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
    for (int v = 0; v < m->nv; v++) root_v[v] = -1;
    for (size_t c = 0; c < n3; c++) copy[c] = -1;
    int extra = 0;
    for (size_t c = 0; c < n3; c++) {
        int32_t v = m->F[c], root = geo_dsu_find(par, (int32_t)c);
        if (root_v[v] < 0) root_v[v] = root;
        else if (root_v[v] != root && copy[root] < 0) copy[root] = m->nv + extra++;
    }
    if (extra && !(rc = grow_vertices(m, extra, err))) {
        for (size_t c = 0; c < n3; c++) {
            int32_t root = geo_dsu_find(par, (int32_t)c), v = m->F[c];
            if (copy[root] < 0 || copy[root] == v) continue;
            int32_t w = copy[root];
            if (w >= m->nv) { /* fill the copy once */
                memcpy(m->V + 3 * (size_t)w, m->V + 3 * (size_t)v, 3 * sizeof *m->V);
                if (m->rgba) memcpy(m->rgba + 4 * (size_t)w, m->rgba + 4 * (size_t)v, 4);
                for (int s = 0; s < m->n_scalars; s++) m->scalars[s][w] = m->scalars[s][v];
            }
            m->F[c] = w;
        }
        m->nv += extra;
    }
    if (!rc && n_split) *n_split = extra;
    free(par);
    free(root_v);
    free(copy);
    return rc;
}

int geo_mesh_decimate(geo_mesh *m, int target_faces, uf_error *err) {
    double *V;
    int32_t *F;
    int nv, nf;
    int rc = geo_cgal_simplify_edge_collapse(m->V, m->nv, m->F, m->nf, target_faces, &V, &nv, &F, &nf, err);
    if (!rc) take(m, V, nv, F, nf);
    return rc;
}

int geo_mesh_remesh_cgal(geo_mesh *m, double remesh_samples, int predecimate, uf_error *err) {
    if (!(remesh_samples > 0)) return UF_ERR(err, UF_EINVAL, NULL, "remesh_samples '%g' must be > 0", remesh_samples);
    int rc = 0;
    if (predecimate && m->nf > 0) {
        if ((rc = geo_mesh_decimate(m, (int)(0.9 * m->nf), err)) || (rc = geo_mesh_clean(m, 1, 1, err))) return rc;
    }
    double L = geo_avg_edge_length(m->V, m->F, m->nf) / remesh_samples;
    if (!(L > 0)) return UF_ERR(err, UF_EINVAL, NULL, "cannot remesh a mesh without edges");
    double *V;
    int32_t *F;
    int nv, nf;
    rc = geo_cgal_isotropic_remesh(m->V, m->nv, m->F, m->nf, L, 5, &V, &nv, &F, &nf, err);
    if (!rc) take(m, V, nv, F, nf);
    return rc;
}

/* One ACVD round to int(samples·nv) clusters, dual mesh cleaned (process + validate). */
static int acvd_round(geo_mesh *m, double samples, uf_error *err) {
    int k = (int)(samples * m->nv), nk = 0;
    if (k < 4) return UF_ERR(err, UF_EINVAL, NULL, "remesh_samples '%g' of %d vertices leaves %d clusters (< 4)", samples, m->nv, k);
    int32_t *cl = malloc((size_t)m->nv * sizeof *cl);
    if (!cl) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for clusters");
    double *V;
    int32_t *F;
    int nv, nf;
    int rc = geo_acvd_cluster(m->V, m->nv, m->F, m->nf, k, NULL, cl, &nk, NULL, err);
    if (!rc) rc = geo_acvd_create_mesh(m->V, m->nv, m->F, m->nf, cl, nk, &V, &nv, &F, &nf, err);
    free(cl);
    if (rc) return rc;
    take(m, V, nv, F, nf);
    return geo_mesh_clean(m, 1, 1, err);
}

int geo_mesh_remesh_pyacvd(geo_mesh *m, double remesh_samples, int predecimate, int min_comp_size, uf_error *err) {
    if (!(remesh_samples > 0 && remesh_samples <= 1))
        return UF_ERR(err, UF_EINVAL, NULL, "remesh_samples '%g' must be in (0, 1] for pyacvd", remesh_samples);
    int rc = 0;
    if (predecimate && m->nf > 0) {
        geo_mesh d;
        geo_mesh_init(&d);
        /* igl.decimate returns nothing on input it cannot take; the reference then skips it */
        if (!(rc = geo_mesh_copy(&d, m, err)) && !(rc = geo_mesh_decimate(&d, (int)(0.9 * m->nf), err))) {
            geo_mesh_free(m);
            *m = d;
            if ((rc = geo_mesh_clean(m, 1, 1, err)) || (rc = geo_mesh_keep_components(m, min_comp_size, 1, err)))
                return rc;
        } else {
            geo_mesh_free(&d);
            if (rc != UF_EINVAL) return rc;
            uf_error_clear(err);
            rc = 0;
        }
    }
    if ((rc = acvd_round(m, remesh_samples, err)) || (rc = acvd_round(m, remesh_samples, err))) return rc;
    geo_mesh out;
    geo_mesh_init(&out);
    if ((rc = geo_mesh_largest_component(m, &out, NULL, err))) return rc;
    geo_mesh_free(m);
    *m = out;
    return 0;
}

int geo_mesh_upsample_to_size(geo_mesh *m, int min_size, geo_upsample_method method, int *rounds, uf_error *err) {
    if (rounds) *rounds = 0;
    for (int r = 0;; r++) {
        geo_mesh big;
        geo_mesh_init(&big);
        int rc = geo_mesh_largest_component(m, &big, NULL, err);
        if (rc) return rc;
        if (big.nv >= min_size) {
            geo_mesh_free(&big);
            return 0;
        }
        if (r == 12 || big.nf == 0) {
            geo_mesh_free(&big);
            return UF_ERR(err, UF_EINVAL, NULL, "min_mesh_size '%d' not reached after %d subdivisions (%d vertices)",
                          min_size, r, big.nv);
        }
        double *V;
        int32_t *F;
        int nv, nf;
        rc = geo_upsample(big.V, big.nv, big.F, big.nf, method, &V, &nv, &F, &nf, err);
        geo_mesh_free(&big);
        if (rc) return rc;
        take(m, V, nv, F, nf);
        if (rounds) *rounds = r + 1;
    }
}
