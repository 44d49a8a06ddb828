/* tests/core/mesh/mesh_topology_test.c: topology, properties, split/fill_holes and clean-up.
 *
 * Analytic meshes built here (icosahedron, torus, cube, tetrahedron, bipyramid) with
 * known Euler numbers and orientation, the §1/§8/§11/§13 verification lists, the real
 * meshes in tests/data, and a scipy cross-check of the components when /usr/bin/python3
 * has scipy. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_repair.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/test.h"

/* ---- analytic meshes ------------------------------------------------------------------------ */

static void set_mesh(geo_mesh *m, const double *V, int nv, const int32_t *F, int nf) {
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(m);
    geo_mesh_alloc(m, nv, nf, &err);
    memcpy(m->V, V, (size_t)nv * 3 * sizeof *V);
    memcpy(m->F, F, (size_t)nf * 3 * sizeof *F);
}

/* The icosahedron, outward winding, centred at c. */
static void icosphere(geo_mesh *m, double cx) {
    const double t = (1 + sqrt(5.0)) / 2;
    double V[36] = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                    0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
    static const int32_t F[60] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                                  11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                                  3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int i = 0; i < 12; i++) V[3 * i] += cx;
    set_mesh(m, V, 12, F, 20);
}

/* A torus of n×k quads split into triangles, outward winding. */
static void torus(geo_mesh *m, int n, int k, double cx) {
    double *V = malloc((size_t)n * k * 3 * sizeof *V);
    int32_t *F = malloc((size_t)n * k * 6 * sizeof *F);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < k; j++) {
            double u = 2 * M_PI * i / n, v = 2 * M_PI * j / k;
            double *x = V + 3 * (i * k + j);
            x[0] = (2 + 0.5 * cos(v)) * cos(u) + cx;
            x[1] = (2 + 0.5 * cos(v)) * sin(u);
            x[2] = 0.5 * sin(v);
            int a = i * k + j, b = ((i + 1) % n) * k + j, c = ((i + 1) % n) * k + (j + 1) % k, d = i * k + (j + 1) % k;
            int32_t *f = F + 6 * (i * k + j);
            f[0] = a; f[1] = b; f[2] = c; f[3] = a; f[4] = c; f[5] = d;
        }
    set_mesh(m, V, n * k, F, 2 * n * k);
    free(V);
    free(F);
}

/* Concatenates b into a (vertex indices shifted). */
static void append(geo_mesh *a, const geo_mesh *b) {
    geo_mesh c;
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(&c);
    geo_mesh_alloc(&c, a->nv + b->nv, a->nf + b->nf, &err);
    memcpy(c.V, a->V, (size_t)a->nv * 3 * sizeof(double));
    memcpy(c.V + 3 * a->nv, b->V, (size_t)b->nv * 3 * sizeof(double));
    memcpy(c.F, a->F, (size_t)a->nf * 3 * sizeof(int32_t));
    for (int i = 0; i < 3 * b->nf; i++) c.F[3 * a->nf + i] = b->F[i] + a->nv;
    geo_mesh_free(a);
    *a = c;
}

static void reverse_all(geo_mesh *m) {
    for (int f = 0; f < m->nf; f++) { int32_t t = m->F[3 * f]; m->F[3 * f] = m->F[3 * f + 2]; m->F[3 * f + 2] = t; }
}

static void remove_face(geo_mesh *m, int f) {
    memmove(m->F + 3 * f, m->F + 3 * (f + 1), (size_t)(m->nf - f - 1) * 3 * sizeof(int32_t));
    m->nf--;
}

static geo_mesh_props props_of(const geo_mesh *m) {
    geo_mesh_props p;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_props_measure(m, &p, &err), &err);
    return p;
}

static long long euler_of(const geo_mesh *m) {
    long long chi = -999;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &chi, &err), &err);
    return chi;
}

/* Face f of a has the same corners (as a set) as some face of b. */
static int has_face_set(const geo_mesh *b, const int32_t *f) {
    for (int g = 0; g < b->nf; g++) {
        int hit = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) hit += f[i] == b->F[3 * g + j];
        if (hit == 3) return 1;
    }
    return 0;
}

/* ---- §8 Euler numbers, §11 properties ------------------------------------------------------- */

static void euler_numbers_should_match_the_reference_list(void) {
    geo_mesh a, b;
    icosphere(&a, 0);
    CHECK_INT(euler_of(&a), 2);
    icosphere(&b, 10);
    append(&a, &b);
    CHECK_INT(euler_of(&a), 4); /* two disjoint icospheres */
    geo_mesh_free(&a);
    icosphere(&a, 0);
    remove_face(&a, 7);
    CHECK_INT(euler_of(&a), 1); /* a disk */
    geo_mesh_free(&a);
    geo_mesh_free(&b);
    torus(&a, 12, 8, 0);
    CHECK_INT(euler_of(&a), 0);
    icosphere(&b, 10);
    append(&a, &b);
    CHECK_INT(euler_of(&a), 2); /* sphere + torus */
    geo_mesh_free(&a);
    geo_mesh_free(&b);
}

static void icosphere_props_should_be_all_true_with_genus_zero(void) {
    geo_mesh m;
    icosphere(&m, 0);
    geo_mesh_props p = props_of(&m);
    CHECK(p.convex && p.volume && p.watertight && p.orientability);
    CHECK_INT(p.euler_number, 2);
    CHECK_NEAR(p.genus, 0.0, 0);
    double vol = geo_signed_volume(m.V, m.F, m.nf);
    CHECK_NEAR(vol, 5.0 / 12.0 * (3 + sqrt(5.0)) * 8, 1e-9); /* edge 2: (5/12)(3+√5)a³ */
    geo_mesh_free(&m);
}

static void reversed_icosphere_should_lose_volume_until_cleaned(void) {
    geo_mesh m;
    icosphere(&m, 0);
    reverse_all(&m);
    geo_mesh_props p = props_of(&m);
    CHECK(!p.volume && p.watertight && p.orientability);
    CHECK(!p.convex); /* projections are all positive when the normals point inward */
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_clean(&m, 1, 1, &err), &err);
    p = props_of(&m);
    CHECK(p.volume && p.convex);
    CHECK(geo_signed_volume(m.V, m.F, m.nf) > 0);
    geo_mesh_free(&m);
}

static void torus_should_have_genus_one_and_not_be_convex(void) {
    geo_mesh m;
    torus(&m, 16, 9, 0);
    geo_mesh_props p = props_of(&m);
    CHECK(!p.convex && p.volume && p.watertight && p.orientability);
    CHECK_INT(p.euler_number, 0);
    CHECK_NEAR(p.genus, 1.0, 0);
    geo_mesh_free(&m);
}

static void cube_should_be_convex_until_a_corner_is_pushed_in(void) {
    static const double V[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    static const int32_t F[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                  1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    geo_mesh m;
    set_mesh(&m, V, 8, F, 12);
    geo_mesh_props p = props_of(&m);
    CHECK(p.convex && p.volume);
    CHECK_NEAR(geo_signed_volume(m.V, m.F, m.nf), 1.0, 1e-15);
    m.V[3 * 6 + 0] = m.V[3 * 6 + 1] = m.V[3 * 6 + 2] = 0.7; /* corner (1,1,1) pushed inside */
    p = props_of(&m);
    CHECK(!p.convex && p.volume && p.watertight);
    geo_mesh_free(&m);
}

static void non_manifold_edge_should_break_watertightness_and_adjacency(void) {
    /* three triangles on the edge (0,1) */
    static const double V[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0};
    static const int32_t F[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    geo_mesh m;
    set_mesh(&m, V, 5, F, 3);
    int32_t *pairs, *edges;
    int np;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_face_adjacency(m.F, m.nf, &pairs, &edges, &np, &err), &err);
    CHECK_INT(np, 0);
    int32_t label[3];
    int nc;
    CHECK_OK(geo_face_components(m.F, m.nf, label, &nc, &err), &err);
    CHECK_INT(nc, 3);
    geo_edge_stats st;
    CHECK_OK(geo_edge_stats_compute(m.F, m.nf, &st, &err), &err);
    CHECK(!st.watertight);
    CHECK_INT(st.n_unique, 7);
    geo_mesh_free(&m);
}

static void vertex_touching_tetrahedra_should_be_one_body_but_two_components(void) {
    static const double V[21] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1};
    static const int32_t F[24] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6};
    geo_mesh m;
    set_mesh(&m, V, 7, F, 8);
    uf_error err;
    uf_error_clear(&err);
    int bodies, nc;
    int32_t label[8];
    CHECK_OK(geo_body_count(m.F, m.nf, m.nv, &bodies, &err), &err);
    CHECK_OK(geo_face_components(m.F, m.nf, label, &nc, &err), &err);
    CHECK_INT(bodies, 1);
    CHECK_INT(nc, 2);
    CHECK(label[0] == 0 && label[3] == 0 && label[4] == 1 && label[7] == 1);
    geo_mesh_free(&m);
}

/* ---- §1/§13.1 split, largest component, fill_holes -------------------------------------------- */

static void tetra_and_bipyramid(geo_mesh *m, int bipyramid_first) {
    static const double T[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const int32_t TF[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    static const double B[15] = {5, 0, 0, 6, 0, 0, 5, 1, 0, 5.3, 0.3, 1, 5.3, 0.3, -1};
    static const int32_t BF[18] = {0, 1, 3, 1, 2, 3, 2, 0, 3, 1, 0, 4, 2, 1, 4, 0, 2, 4};
    geo_mesh b;
    if (bipyramid_first) { set_mesh(m, B, 5, BF, 6); set_mesh(&b, T, 4, TF, 4); }
    else { set_mesh(m, T, 4, TF, 4); set_mesh(&b, B, 5, BF, 6); }
    append(m, &b);
    geo_mesh_free(&b);
}

static void largest_component_should_be_the_bipyramid(void) {
    for (int order = 0; order < 2; order++) {
        geo_mesh m, out;
        tetra_and_bipyramid(&m, order);
        geo_mesh_init(&out);
        uf_error err;
        uf_error_clear(&err);
        int nc;
        CHECK_OK(geo_mesh_largest_component(&m, &out, &nc, &err), &err);
        CHECK_INT(nc, 2);
        CHECK_INT(out.nv, 5);
        CHECK_INT(out.nf, 6);
        CHECK(out.V[0] >= 5);
        geo_mesh_props p = props_of(&out);
        CHECK(p.watertight && p.volume && p.euler_number == 2);
        geo_mesh_free(&m);
        geo_mesh_free(&out);
    }
}

static void equal_components_should_give_the_one_with_face_zero(void) {
    geo_mesh a, b, out;
    icosphere(&a, 10);
    icosphere(&b, 0);
    append(&a, &b);
    geo_mesh_init(&out);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_largest_component(&a, &out, NULL, &err), &err);
    CHECK_INT(out.nv, 12);
    CHECK(out.V[0] > 5); /* the first icosphere, shifted by 10 */
    for (int i = 0; i < 3 * out.nf; i++) CHECK_INT(out.F[i], a.F[i]); /* faces in ascending original order */
    geo_mesh_free(&a);
    geo_mesh_free(&b);
    geo_mesh_free(&out);
}

static void removed_triangle_should_be_refilled_with_matching_winding(void) {
    for (int f = 0; f < 20; f += 7) {
        geo_mesh full, m, out;
        icosphere(&full, 0);
        icosphere(&m, 0);
        remove_face(&m, f);
        geo_mesh_init(&out);
        uf_error err;
        uf_error_clear(&err);
        CHECK_OK(geo_mesh_largest_component(&m, &out, NULL, &err), &err);
        CHECK_INT(out.nf, 20);
        geo_mesh_props p = props_of(&out);
        CHECK(p.watertight && p.orientability && p.volume);
        CHECK_INT(p.euler_number, 2);
        CHECK(has_face_set(&out, full.F + 3 * f));
        geo_mesh_free(&full);
        geo_mesh_free(&m);
        geo_mesh_free(&out);
    }
}

static void quad_hole_should_get_two_triangles(void) {
    geo_mesh m, out;
    torus(&m, 10, 6, 0);
    remove_face(&m, 13); /* the two triangles of one grid quad: faces 12 and 13 */
    remove_face(&m, 12);
    geo_mesh_init(&out);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_largest_component(&m, &out, NULL, &err), &err);
    CHECK_INT(out.nf, 120);
    geo_mesh_props p = props_of(&out);
    CHECK(p.watertight && p.orientability && p.volume);
    CHECK_INT(p.euler_number, 0);
    geo_mesh_free(&m);
    geo_mesh_free(&out);
    /* a hole of five edges stays open */
    icosphere(&m, 0);
    for (int f = 19; f >= 0; f--) {
        const int32_t *t = m.F + 3 * f;
        if (t[0] == 0 || t[1] == 0 || t[2] == 0) remove_face(&m, f);
    }
    CHECK_INT(m.nf, 15);
    int added = -1;
    CHECK_OK(geo_mesh_fill_holes(&m, &added, &err), &err);
    CHECK_INT(added, 0);
    geo_mesh_free(&m);
}

/* ---- §13.2 clean ------------------------------------------------------------------------------ */

static void validate_should_drop_duplicate_and_degenerate_faces_and_fix_winding(void) {
    geo_mesh m;
    icosphere(&m, 0);
    uf_error err;
    uf_error_clear(&err);
    int32_t extra[9] = {5, 0, 11, 0, 0, 1, 3, 3, 3}; /* a rotated duplicate of face 0, two degenerate */
    int32_t *F = realloc(m.F, 29 * 3 * sizeof *F);
    m.F = F;
    memcpy(m.F + 60, extra, sizeof extra);
    m.nf = 23;
    for (int f = 2; f < 20; f += 5) { int32_t t = m.F[3 * f]; m.F[3 * f] = m.F[3 * f + 1]; m.F[3 * f + 1] = t; }
    CHECK(!props_of(&m).orientability);
    CHECK_OK(geo_mesh_clean(&m, 0, 1, &err), &err);
    CHECK_INT(m.nf, 20);
    geo_mesh_props p = props_of(&m);
    CHECK(p.watertight && p.orientability && p.volume && p.convex);
    geo_mesh_free(&m);
}

static void process_should_merge_coincident_vertices_and_drop_unreferenced(void) {
    geo_mesh ico, m;
    icosphere(&ico, 0);
    uf_error err;
    uf_error_clear(&err);
    /* every face with its own three vertices (+ a tiny offset that rounds away) and a stray vertex */
    geo_mesh_init(&m);
    geo_mesh_alloc(&m, 61, 20, &err);
    m.rgba = calloc(61 * 4, 1);
    for (int f = 0; f < 20; f++)
        for (int j = 0; j < 3; j++) {
            for (int a = 0; a < 3; a++) m.V[3 * (3 * f + j) + a] = ico.V[3 * ico.F[3 * f + j] + a] + 1e-10 * j;
            m.F[3 * f + j] = 3 * f + j;
            m.rgba[4 * (3 * f + j)] = (uint8_t)ico.F[3 * f + j];
        }
    m.V[180] = 100;
    CHECK_INT(euler_of(&m), 20 * 3 - 60 + 20);
    CHECK_OK(geo_mesh_clean(&m, 1, 0, &err), &err);
    CHECK_INT(m.nv, 12);
    CHECK_INT(m.nf, 20);
    CHECK_INT(euler_of(&m), 2);
    CHECK(props_of(&m).watertight);
    /* vertices come in order of first reference; each keeps its first occurrence's colour */
    for (int f = 0; f < 20; f++)
        for (int j = 0; j < 3; j++) CHECK_INT(m.rgba[4 * m.F[3 * f + j]], ico.F[3 * f + j]);
    geo_mesh_free(&ico);
    geo_mesh_free(&m);
}

static void clean_with_both_flags_off_should_change_nothing(void) {
    geo_mesh m;
    icosphere(&m, 0);
    reverse_all(&m);
    int32_t before[60];
    memcpy(before, m.F, sizeof before);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_clean(&m, 0, 0, &err), &err);
    CHECK(memcmp(before, m.F, sizeof before) == 0);
    geo_mesh_free(&m);
}

/* ---- real meshes -------------------------------------------------------------------------------- */

static void read_data(const char *name, geo_mesh *m) {
    char p[4096];
    snprintf(p, sizeof p, "%s/tests/data/%s", uf_test_source_dir(), name);
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(m);
    CHECK_OK(geo_mesh_read(p, m, &err), &err);
}

/* χ by brute force: distinct edges counted with a quadratic scan over an edge list. */
static long long brute_euler(const geo_mesh *m) {
    int ne = 0;
    int32_t (*E)[2] = malloc((size_t)m->nf * 3 * sizeof *E);
    char *used = calloc((size_t)m->nv, 1);
    long long nref = 0;
    for (int f = 0; f < m->nf; f++)
        for (int j = 0; j < 3; j++) {
            int32_t a = m->F[3 * f + j], b = m->F[3 * f + (j + 1) % 3], lo = a < b ? a : b, hi = a < b ? b : a;
            if (!used[a]) { used[a] = 1; nref++; }
            int dup = 0;
            for (int k = 0; k < ne && !dup; k++) dup = E[k][0] == lo && E[k][1] == hi;
            if (!dup) { E[ne][0] = lo; E[ne][1] = hi; ne++; }
        }
    free(E);
    free(used);
    return nref - ne + m->nf;
}

static void real_meshes_should_have_their_euler_numbers(void) {
    static const struct { const char *name; int chi; } kCases[] = {
        {"sphere966.off", 2}, {"knot.off", 0}, {"handle.off", -1}, {"blobby_3cc.off", -1}};
    for (size_t i = 0; i < sizeof kCases / sizeof kCases[0]; i++) {
        geo_mesh m;
        read_data(kCases[i].name, &m);
        long long chi = euler_of(&m);
        CHECK_INT(chi, brute_euler(&m));
        if (kCases[i].chi >= 0) CHECK_INT(chi, kCases[i].chi);
        geo_mesh_free(&m);
    }
    geo_mesh m;
    read_data("knot.off", &m);
    geo_mesh_props p = props_of(&m);
    CHECK(p.watertight && p.orientability && !p.convex);
    CHECK_NEAR(p.genus, 1.0, 0);
    geo_mesh_free(&m);
}

static void blobby_3cc_should_split_into_three_components_like_scipy(void) {
    geo_mesh m, out;
    read_data("blobby_3cc.off", &m);
    geo_mesh_init(&out);
    uf_error err;
    uf_error_clear(&err);
    int nc;
    CHECK_OK(geo_mesh_largest_component(&m, &out, &nc, &err), &err);
    CHECK_INT(nc, 3);
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "/usr/bin/python3 -c \""
             "import numpy as np\n"
             "from scipy.sparse import coo_matrix\n"
             "from scipy.sparse.csgraph import connected_components as cc\n"
             "L=[l.split('#')[0].split() for l in open('%s/tests/data/blobby_3cc.off')]\n"
             "L=[l for l in L if l]\n"
             "nv,nf=int(L[1][0]),int(L[1][1])\n"
             "F=np.array([[int(x) for x in l[1:4]] for l in L[2+nv:2+nv+nf]])\n"
             "e=np.sort(np.concatenate([F[:,[0,1]],F[:,[1,2]],F[:,[2,0]]]),axis=1)\n"
             "fi=np.tile(np.arange(nf),3)\n"
             "u,inv,c=np.unique(e,axis=0,return_inverse=True,return_counts=True)\n"
             "inv=inv.ravel()\n"
             "o=np.argsort(inv,kind='stable');g=inv[o]\n"
             "s=np.nonzero(c[g]==2)[0].reshape(-1,2)\n"
             "a=fi[o][s]\n"
             "n,lab=cc(coo_matrix((np.ones(len(a)),(a[:,0],a[:,1])),shape=(nf,nf)),directed=False)\n"
             "print(n,max(len(np.unique(F[lab==k])) for k in range(n)))\" 2>/dev/null",
             uf_test_source_dir());
    FILE *p = popen(cmd, "r");
    int pn = -1, pmax = -1;
    if (!p || fscanf(p, "%d %d", &pn, &pmax) != 2) uf_test_skip("no numpy/scipy in /usr/bin/python3");
    else {
        CHECK_INT(nc, pn);
        CHECK_INT(out.nv, pmax);
    }
    if (p) pclose(p);
    geo_edge_stats st;
    CHECK_OK(geo_edge_stats_compute(out.F, out.nf, &st, &err), &err);
    CHECK_INT(euler_of(&out), brute_euler(&out));
    geo_mesh_free(&m);
    geo_mesh_free(&out);
}


/* ---- fill_holes against trimesh's algorithm run with the real networkx -------------------------- */

typedef struct epair { int32_t a, b; } epair;

static int cmp_epair(const void *pa, const void *pb) {
    const epair *x = pa, *y = pb;
    return x->a != y->a ? (x->a > y->a) - (x->a < y->a) : (x->b > y->b) - (x->b < y->b);
}

/* Open boundary edges of m, sorted pairs, sorted; returns the count. */
static int open_edges(const geo_mesh *m, epair *out) {
    int n = 0, ne = 3 * m->nf;
    epair *e = malloc((size_t)ne * sizeof *e);
    for (int i = 0; i < ne; i++) {
        int32_t a = m->F[i], b = m->F[i % 3 == 2 ? i - 2 : i + 1];
        e[i] = a < b ? (epair){a, b} : (epair){b, a};
    }
    qsort(e, (size_t)ne, sizeof *e, cmp_epair);
    for (int i = 0; i < ne;) {
        int j = i;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) j++;
        if (j - i == 1) out[n++] = e[i];
        i = j;
    }
    free(e);
    return n;
}

/* Compares geo_mesh_fill_holes on each of meshes[0..n-1] with the Python reference, run
 * once for all of them. */
static void fill_holes_should_agree_with_networkx_on(const geo_mesh *meshes, int n) {
    static char *dir;
    if (!dir) dir = uf_test_tmpdir();
    char cmd[16384];
    int len = snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/core/mesh/fill_holes_ref.py", uf_test_source_dir());
    uf_error err;
    uf_error_clear(&err);
    for (int i = 0; i < n; i++) {
        char off[4096];
        snprintf(off, sizeof off, "%s/fill%d.off", dir, i);
        CHECK_OK(geo_mesh_write_off(off, &meshes[i], &err), &err);
        len += snprintf(cmd + len, sizeof cmd - (size_t)len, " %s", off);
    }
    snprintf(cmd + len, sizeof cmd - (size_t)len, " 2>/dev/null");
    FILE *p = popen(cmd, "r");
    for (int i = 0; p && i < n; i++) {
        const geo_mesh *m = &meshes[i];
        int added_py = -1, npy = 0, a, b;
        if (fscanf(p, "%d", &added_py) != 1) {
            uf_test_skip("no numpy/networkx in /usr/bin/python3");
            break;
        }
        epair *py = malloc((size_t)m->nf * 3 * sizeof *py), *c = malloc((size_t)m->nf * 3 * sizeof *c);
        while (fscanf(p, "%d %d", &a, &b) == 2) py[npy++] = (epair){a, b};
        char end[8];
        if (fscanf(p, "%7s", end) != 1 || strcmp(end, "end") != 0) uf_test_fail_(__FILE__, __LINE__, "mesh %d: bad reference output", i);
        geo_mesh f;
        geo_mesh_init(&f);
        CHECK_OK(geo_mesh_copy(&f, m, &err), &err);
        int added = -1;
        CHECK_OK(geo_mesh_fill_holes(&f, &added, &err), &err);
        int nc = open_edges(&f, c);
        if (added != added_py || nc != npy)
            uf_test_fail_(__FILE__, __LINE__, "mesh %d: added %d faces (networkx %d), %d open edges (networkx %d)",
                          i, added, added_py, nc, npy);
        else
            for (int k = 0; k < nc; k++)
                if (c[k].a != py[k].a || c[k].b != py[k].b) {
                    uf_test_fail_(__FILE__, __LINE__, "mesh %d: open edge %d is (%d,%d), networkx (%d,%d)", i, k,
                                  c[k].a, c[k].b, py[k].a, py[k].b);
                    break;
                }
        geo_edge_stats st;
        CHECK_OK(geo_edge_stats_compute(f.F, f.nf, &st, &err), &err);
        if (!nc) CHECK(st.watertight && st.winding_consistent);
        free(py);
        free(c);
        geo_mesh_free(&f);
    }
    if (p) pclose(p);
}

static void fill_holes_should_close_what_trimesh_closes(void) {
    geo_mesh meshes[5], m;
    int n = 0;
    torus(&meshes[n], 12, 8, 0);
    static const int kDrop[] = {83, 82, 81, 80, 41, 40, 21, 20, 5}; /* descending: 6-edge hole, quad, quad, triangle */
    for (size_t i = 0; i < sizeof kDrop / sizeof kDrop[0]; i++) remove_face(&meshes[n], kDrop[i]);
    n++;
    /* two triangle holes sharing one vertex (a bow-tie in the boundary graph) and a
     * five-edge hole next to them */
    torus(&meshes[n], 12, 8, 0);
    static const int kDrop2[] = {106, 105, 104, 54, 36};
    for (size_t i = 0; i < sizeof kDrop2 / sizeof kDrop2[0]; i++) remove_face(&meshes[n], kDrop2[i]);
    n++;
    read_data("blobby_3cc.off", &m);
    int32_t *label = malloc((size_t)m.nf * sizeof *label), *sel = malloc((size_t)m.nf * sizeof *sel);
    int nc = 0;
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_face_components(m.F, m.nf, label, &nc, &err), &err);
    for (int c = 0; c < nc && n < 5; c++) {
        int k = 0;
        for (int f = 0; f < m.nf; f++)
            if (label[f] == c) sel[k++] = f;
        geo_mesh_init(&meshes[n]);
        CHECK_OK(geo_mesh_submesh(&m, sel, k, &meshes[n], &err), &err);
        n++;
    }
    fill_holes_should_agree_with_networkx_on(meshes, n);
    for (int i = 0; i < n; i++) geo_mesh_free(&meshes[i]);
    free(label);
    free(sel);
    geo_mesh_free(&m);
}

int main(void) {
    UF_RUN(euler_numbers_should_match_the_reference_list);
    UF_RUN(icosphere_props_should_be_all_true_with_genus_zero);
    UF_RUN(reversed_icosphere_should_lose_volume_until_cleaned);
    UF_RUN(torus_should_have_genus_one_and_not_be_convex);
    UF_RUN(cube_should_be_convex_until_a_corner_is_pushed_in);
    UF_RUN(non_manifold_edge_should_break_watertightness_and_adjacency);
    UF_RUN(vertex_touching_tetrahedra_should_be_one_body_but_two_components);
    UF_RUN(largest_component_should_be_the_bipyramid);
    UF_RUN(equal_components_should_give_the_one_with_face_zero);
    UF_RUN(removed_triangle_should_be_refilled_with_matching_winding);
    UF_RUN(quad_hole_should_get_two_triangles);
    UF_RUN(validate_should_drop_duplicate_and_degenerate_faces_and_fix_winding);
    UF_RUN(process_should_merge_coincident_vertices_and_drop_unreferenced);
    UF_RUN(clean_with_both_flags_off_should_change_nothing);
    UF_RUN(real_meshes_should_have_their_euler_numbers);
    UF_RUN(blobby_3cc_should_split_into_three_components_like_scipy);
    UF_RUN(fill_holes_should_close_what_trimesh_closes);
    return uf_test_done();
}
