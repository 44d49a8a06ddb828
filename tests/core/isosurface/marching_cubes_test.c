/* tests/core/isosurface/marching_cubes_test.c: the Lewiner marching cubes kernel.
 *
 * Topology on inputs full of ambiguities (random 0/1 volumes, white noise, smooth random
 * fields): every edge in exactly two faces with opposite directions (watertight, consistently
 * wound), every vertex's faces one fan (manifold); Euler numbers of a ball, a solid torus and
 * two balls; the volume of a sphere; the winding convention; the case tables equal their
 * generator; and skimage's marching_cubes on the same random inputs: the same vertex set and
 * face count (skipped when /usr/bin/python3 lacks skimage).
 */
#include "stages/core/isosurface/marching_cubes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/volume/gaussian.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

typedef struct topo {
    int ok_edges;     /* every undirected edge twice, once per direction */
    int ok_fans;      /* every vertex: one fan */
    int euler;        /* V - E + F over referenced vertices */
    int components;
    double volume;    /* signed */
} topo;

typedef struct dedge { int32_t a, b; } dedge;

static int cmp_dedge(const void *x, const void *y) {
    const dedge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

static int find(int *par, int i) {
    while (par[i] != i) i = par[i] = par[par[i]];
    return i;
}

static topo analyse(const double *V, int nv, const int32_t *F, int nf) {
    topo t = {1, 1, 0, 0, 0.0};
    dedge *d = malloc(sizeof(dedge) * (size_t)(3 * nf + 1));
    for (int f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) d[3 * f + k] = (dedge){F[3 * f + k], F[3 * f + (k + 1) % 3]};
    qsort(d, (size_t)(3 * nf), sizeof(dedge), cmp_dedge);
    for (int i = 0; i < 3 * nf; i++) {
        if (i > 0 && d[i].a == d[i - 1].a && d[i].b == d[i - 1].b) t.ok_edges = 0; /* twice the same way */
        dedge r = {d[i].b, d[i].a};
        if (!bsearch(&r, d, (size_t)(3 * nf), sizeof(dedge), cmp_dedge)) t.ok_edges = 0; /* boundary */
    }
    int n_edges = 3 * nf / 2;
    /* fans: for vertex v the faces (v,a,b) map a -> b; one cycle through all of them */
    int *deg = calloc((size_t)nv + 1, sizeof(int)), *start = calloc((size_t)nv + 2, sizeof(int));
    for (int i = 0; i < 3 * nf; i++) deg[F[i]]++;
    for (int v = 0; v < nv; v++) start[v + 1] = start[v] + deg[v];
    int *fill = calloc((size_t)nv + 1, sizeof(int));
    int32_t *na = malloc(sizeof(int32_t) * (size_t)(3 * nf + 1)), *nb = malloc(sizeof(int32_t) * (size_t)(3 * nf + 1));
    for (int f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++) {
            int v = F[3 * f + k], s = start[v] + fill[v]++;
            na[s] = F[3 * f + (k + 1) % 3];
            nb[s] = F[3 * f + (k + 2) % 3];
        }
    int used = 0;
    for (int v = 0; v < nv && t.ok_edges; v++) {
        if (!deg[v]) continue;
        used++;
        int s0 = start[v], n = deg[v], steps = 0, cur = na[s0];
        do {
            int j = s0;
            while (j < s0 + n && na[j] != cur) j++;
            if (j == s0 + n) { t.ok_fans = 0; break; }
            cur = nb[j];
            steps++;
        } while (cur != na[s0] && steps <= n);
        if (steps != n) t.ok_fans = 0;
    }
    if (!t.ok_edges) for (int v = 0; v < nv; v++) used += deg[v] > 0;
    t.euler = used - n_edges + nf;
    int *par = malloc(sizeof(int) * (size_t)(nv + 1));
    for (int v = 0; v < nv; v++) par[v] = v;
    for (int f = 0; f < nf; f++) {
        par[find(par, F[3 * f])] = find(par, F[3 * f + 1]);
        par[find(par, F[3 * f + 1])] = find(par, F[3 * f + 2]);
    }
    for (int v = 0; v < nv; v++) t.components += deg[v] && find(par, v) == v;
    for (int f = 0; f < nf; f++) {
        const double *a = V + 3 * F[3 * f], *b = V + 3 * F[3 * f + 1], *c = V + 3 * F[3 * f + 2];
        t.volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                     a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    free(d); free(deg); free(start); free(fill); free(na); free(nb); free(par);
    return t;
}

static topo run_mc(const float *vol, const size_t dims[3], double level, int outward, int *nv_out, int *nf_out) {
    geo_mc_opts o = geo_mc_opts_default();
    o.level = level;
    o.outward = outward;
    double *V; int32_t *F; int nv, nf;
    uf_error err; uf_error_clear(&err);
    CHECK_OK(geo_marching_cubes(vol, GEO_F32, dims, &o, &V, &nv, &F, &nf, &err), &err);
    topo t = analyse(V, nv, F, nf);
    if (nv_out) *nv_out = nv;
    if (nf_out) *nf_out = nf;
    free(V); free(F);
    return t;
}

/* A random volume with a border of zeros so every surface closes. */
static float *random_volume(pyc_rng *r, const size_t dims[3], int kind) {
    size_t n = dims[0] * dims[1] * dims[2];
    float *v = calloc(n, sizeof(float));
    for (size_t i = 1; i + 1 < dims[0]; i++)
        for (size_t j = 1; j + 1 < dims[1]; j++)
            for (size_t k = 1; k + 1 < dims[2]; k++) {
                double u = pyc_uniform(r);
                v[(i * dims[1] + j) * dims[2] + k] = kind == 0 ? (u < 0.5 ? 1.0f : 0.0f) : (float)u;
            }
    return v;
}

static void random_binary_volumes_should_give_closed_manifold_surfaces(void) {
    pyc_rng r = {42};
    for (int s = 0; s < 60; s++) {
        size_t dims[3] = {3 + pyc_next(&r) % 30, 3 + pyc_next(&r) % 30, 3 + pyc_next(&r) % 30};
        if (s < 3) dims[0] = dims[1] = dims[2] = 32;
        float *v = random_volume(&r, dims, 0);
        int nf;
        topo t = run_mc(v, dims, 0.5, 0, NULL, &nf);
        CHECK(t.ok_edges);
        CHECK(t.ok_fans);
        CHECK(t.volume < 0);
        CHECK(nf > 0 || dims[0] * dims[1] * dims[2] < 30);
        free(v);
    }
}

static void white_noise_should_give_closed_manifold_surfaces_at_any_level(void) {
    pyc_rng r = {7};
    for (int s = 0; s < 40; s++) {
        size_t dims[3] = {3 + pyc_next(&r) % 20, 3 + pyc_next(&r) % 20, 3 + pyc_next(&r) % 20};
        float *v = random_volume(&r, dims, 1);
        double level = 0.05 + 0.9 * pyc_uniform(&r);
        topo t = run_mc(v, dims, level, 0, NULL, NULL);
        CHECK(t.ok_edges);
        CHECK(t.ok_fans);
        free(v);
    }
}

/* f = R - |x - c| sampled on a grid (a sphere at level 0), or a torus / two balls. */
static float *shape(const size_t dims[3], int which, double R) {
    float *v = malloc(sizeof(float) * dims[0] * dims[1] * dims[2]);
    double c[3] = {dims[0] / 2.0 + 0.13, dims[1] / 2.0 - 0.21, dims[2] / 2.0 + 0.07};
    for (size_t i = 0; i < dims[0]; i++)
        for (size_t j = 0; j < dims[1]; j++)
            for (size_t k = 0; k < dims[2]; k++) {
                double x = i - c[0], y = j - c[1], z = k - c[2], f;
                if (which == 0) {
                    f = R - sqrt(x * x + y * y + z * z);
                } else if (which == 1) { /* torus around axis 0: major R, minor R/3 */
                    double q = sqrt(y * y + z * z) - R;
                    f = R / 3 - sqrt(q * q + x * x);
                } else { /* two balls of radius R/2 */
                    double a = R / 2 - sqrt((x - R) * (x - R) + y * y + z * z);
                    double b = R / 2 - sqrt((x + R) * (x + R) + y * y + z * z);
                    f = a > b ? a : b;
                }
                v[(i * dims[1] + j) * dims[2] + k] = (float)f;
            }
    return v;
}

static void simple_shapes_should_have_their_euler_numbers(void) {
    size_t dims[3] = {40, 44, 42};
    int expect_chi[3] = {2, 0, 4}, expect_comp[3] = {1, 1, 2};
    for (int w = 0; w < 3; w++) {
        float *v = shape(dims, w, 12.0);
        topo t = run_mc(v, dims, 0.0, 0, NULL, NULL);
        CHECK(t.ok_edges && t.ok_fans);
        CHECK_INT(t.euler, expect_chi[w]);
        CHECK_INT(t.components, expect_comp[w]);
        /* the same shapes thresholded to 0/1 */
        for (size_t i = 0; i < dims[0] * dims[1] * dims[2]; i++) v[i] = v[i] > 0 ? 1.0f : 0.0f;
        t = run_mc(v, dims, 0.5, 0, NULL, NULL);
        CHECK(t.ok_edges && t.ok_fans);
        CHECK_INT(t.euler, expect_chi[w]);
        CHECK_INT(t.components, expect_comp[w]);
        free(v);
    }
}

static void sphere_volume_should_be_within_one_percent(void) {
    for (double R = 10; R <= 22; R += 4) {
        size_t dims[3] = {(size_t)(2 * R + 6), (size_t)(2 * R + 7), (size_t)(2 * R + 6)};
        float *v = shape(dims, 0, R);
        topo t = run_mc(v, dims, 0.0, 1, NULL, NULL);
        double exact = 4.0 / 3.0 * M_PI * R * R * R;
        CHECK_NEAR(t.volume / exact, 1.0, 0.01);
        CHECK_INT(t.euler, 2);
        free(v);
    }
}

static void winding_should_point_into_bright_objects_unless_outward(void) {
    size_t dims[3] = {20, 20, 20};
    float *v = shape(dims, 0, 6.0);
    topo in = run_mc(v, dims, 0.0, 0, NULL, NULL), out = run_mc(v, dims, 0.0, 1, NULL, NULL);
    CHECK(in.volume < 0);
    CHECK_NEAR(out.volume, -in.volume, 1e-9);
    double *V; int32_t *F, *G; int nv, nf;
    geo_mc_opts o = geo_mc_opts_default();
    o.level = 0.0;
    uf_error err; uf_error_clear(&err);
    CHECK_OK(geo_marching_cubes(v, GEO_F32, dims, &o, &V, &nv, &F, &nf, &err), &err);
    G = malloc(sizeof(int32_t) * 3 * (size_t)nf);
    memcpy(G, F, sizeof(int32_t) * 3 * (size_t)nf);
    geo_mc_flip_faces(G, nf);
    CHECK_NEAR(analyse(V, nv, G, nf).volume, out.volume, 1e-9);
    free(V); free(F); free(G); free(v);
}

/* The spec's verification case (step0-1 §9): ball |x - (20.3,19.7,20.1)| <= 10 in 40³,
 * presmoothed as marching_cubes_mesh_binary does (σ = 1, mode nearest, / max), level 0.5:
 * skimage gives 1868 vertices, 3732 faces, χ = 2, signed volume -4038.75. */
static void spec_ball_should_give_the_spec_counts_and_volume(void) {
    size_t dims[3] = {40, 40, 40}, n = 40 * 40 * 40;
    double *b = malloc(n * sizeof(double)), *g = malloc(n * sizeof(double)), mx = 0;
    for (size_t i = 0; i < 40; i++)
        for (size_t j = 0; j < 40; j++)
            for (size_t k = 0; k < 40; k++) {
                double x = i - 20.3, y = j - 19.7, z = k - 20.1;
                b[(i * 40 + j) * 40 + k] = x * x + y * y + z * z <= 100 ? 1.0 : 0.0;
            }
    const double sigma[3] = {1, 1, 1};
    uf_error err; uf_error_clear(&err);
    CHECK_OK(geo_gaussian_filter(b, dims, sigma, GEO_BOUNDARY_NEAREST, 0, 4.0, g, &err), &err);
    for (size_t i = 0; i < n; i++) mx = fmax(mx, g[i]);
    for (size_t i = 0; i < n; i++) g[i] /= mx;
    double *V; int32_t *F; int nv, nf;
    geo_mc_opts o = geo_mc_opts_default();
    CHECK_OK(geo_marching_cubes(g, GEO_F64, dims, &o, &V, &nv, &F, &nf, &err), &err);
    CHECK_INT(nv, 1868);
    CHECK_INT(nf, 3732);
    topo t = analyse(V, nv, F, nf);
    CHECK_INT(t.euler, 2);
    CHECK(t.ok_edges && t.ok_fans);
    /* our tilings choose other diagonals in some quads: the volume differs in the 4th digit */
    CHECK_NEAR(t.volume, -4038.75, 0.5);
    free(V); free(F); free(b); free(g);
}

static void spacing_and_dtype_should_scale_and_convert(void) {
    size_t dims[3] = {12, 13, 14};
    uint8_t *b = calloc(dims[0] * dims[1] * dims[2], 1);
    float *f = calloc(dims[0] * dims[1] * dims[2], sizeof(float));
    for (size_t i = 3; i < 9; i++)
        for (size_t j = 4; j < 8; j++)
            for (size_t k = 2; k < 11; k++) b[(i * dims[1] + j) * dims[2] + k] = 1, f[(i * dims[1] + j) * dims[2] + k] = 1.0f;
    geo_mc_opts o = geo_mc_opts_default();
    double *V1, *V2; int32_t *F1, *F2; int nv1, nf1, nv2, nf2;
    uf_error err; uf_error_clear(&err);
    CHECK_OK(geo_marching_cubes(f, GEO_F32, dims, &o, &V1, &nv1, &F1, &nf1, &err), &err);
    o.spacing[0] = 0.5; o.spacing[1] = 2.0; o.spacing[2] = 0.16;
    CHECK_OK(geo_marching_cubes(b, GEO_U8, dims, &o, &V2, &nv2, &F2, &nf2, &err), &err);
    CHECK_INT(nv1, nv2);
    CHECK_INT(nf1, nf2);
    int same = nf1 == nf2 && !memcmp(F1, F2, sizeof(int32_t) * 3 * (size_t)nf1), close = 1;
    for (int i = 0; i < nv1 && i < nv2; i++)
        for (int k = 0; k < 3; k++) close &= fabs(V1[3 * i + k] * o.spacing[k] - V2[3 * i + k]) < 1e-12;
    CHECK(same);
    CHECK(close);
    /* box 6x4x9 voxels: the level-0.5 surface of a 0/1 box has its corners cut */
    CHECK(analyse(V1, nv1, F1, nf1).volume < 0);
    free(V1); free(V2); free(F1); free(F2); free(b); free(f);
}

static void bad_inputs_should_be_clear_errors(void) {
    float v[8] = {0};
    size_t dims[3] = {1, 2, 4};
    geo_mc_opts o = geo_mc_opts_default();
    double *V; int32_t *F; int nv, nf;
    uf_error err; uf_error_clear(&err);
    CHECK(geo_marching_cubes(v, GEO_F32, dims, &o, &V, &nv, &F, &nf, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "at least 2") != NULL);
    CHECK(V == NULL && F == NULL && nv == 0 && nf == 0);
    size_t d2[3] = {2, 2, 2};
    uf_error_clear(&err);
    CHECK_OK(geo_marching_cubes(v, GEO_F32, d2, &o, &V, &nv, &F, &nf, &err), &err);
    CHECK(nv == 0 && nf == 0);
    free(V); free(F);
}

static void tables_should_equal_the_generator_output(void) {
    if (!pycheck_available("marching cubes tables")) return;
    char *dir = pycheck_dir();
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s/tests/tools/mc_tables_gen.py' > '%s/gen.c' && cmp -s '%s/gen.c' '%s/stages/core/isosurface/marching_cubes_tables.c'",
             uf_test_source_dir(), dir, dir, uf_test_source_dir());
    CHECK_INT(system(cmd), 0);
    pycheck_done(dir);
}

static int cmp_vert(const void *x, const void *y) {
    const double *a = x, *b = y;
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* Cross-checks with skimage: the cases are written first and run in one Python process. */
typedef struct sk_case {
    float *vol;
    size_t dims[3];
    double level;
    int drop_degenerate; /* skimage's allow_degenerate=False, our geo_mc_remove_degenerate */
    const char *what;
} sk_case;

/* Our vertex set (sorted, 1e-6) and face count against skimage's, for each case. */
static int compare_with_skimage(const sk_case *cs, int n) {
    char *dir = pycheck_dir();
    char name[64];
    for (int c = 0; c < n; c++) {
        int32_t hdr[4] = {(int32_t)cs[c].dims[0], (int32_t)cs[c].dims[1], (int32_t)cs[c].dims[2], cs[c].drop_degenerate};
        snprintf(name, sizeof name, "hdr%d.raw", c);
        pycheck_write(dir, name, hdr, sizeof hdr);
        snprintf(name, sizeof name, "lv%d.raw", c);
        pycheck_write(dir, name, &cs[c].level, sizeof(double));
        snprintf(name, sizeof name, "vol%d.raw", c);
        pycheck_write(dir, name, cs[c].vol, cs[c].dims[0] * cs[c].dims[1] * cs[c].dims[2] * sizeof(float));
    }
    char script[1024];
    snprintf(script, sizeof script,
        "from skimage.measure import marching_cubes\n"
        "for c in range(%d):\n"
        "    h = np.fromfile('hdr%%d.raw' %% c, np.int32); v = np.fromfile('vol%%d.raw' %% c, np.float32).reshape(h[:3])\n"
        "    lv = np.fromfile('lv%%d.raw' %% c, np.float64)[0]\n"
        "    V, F, _, _ = marching_cubes(v, lv, method='lewiner', allow_degenerate=not h[3])\n"
        "    np.array([len(V), len(F)], np.int32).tofile('counts%%d.raw' %% c)\n"
        "    V.astype(np.float64).tofile('verts%%d.raw' %% c)\n", n);
    int rc = pycheck_run(dir, script), bad = 0;
    CHECK_INT(rc, 0);
    for (int c = 0; c < n && rc == 0; c++) {
        int32_t counts[2] = {0, 0};
        snprintf(name, sizeof name, "counts%d.raw", c);
        pycheck_read(dir, name, counts, sizeof counts);
        double *S = malloc(sizeof(double) * 3 * (size_t)(counts[0] + 1));
        snprintf(name, sizeof name, "verts%d.raw", c);
        pycheck_read(dir, name, S, sizeof(double) * 3 * (size_t)counts[0]);
        geo_mc_opts o = geo_mc_opts_default();
        o.level = cs[c].level;
        o.skimage_compat = 1;
        double *V; int32_t *F; int nv, nf;
        uf_error err; uf_error_clear(&err);
        CHECK_OK(geo_marching_cubes(cs[c].vol, GEO_F32, cs[c].dims, &o, &V, &nv, &F, &nf, &err), &err);
        if (cs[c].drop_degenerate) CHECK_OK(geo_mc_remove_degenerate(V, &nv, F, &nf, &err), &err);
        qsort(S, (size_t)counts[0], 3 * sizeof(double), cmp_vert);
        qsort(V, (size_t)nv, 3 * sizeof(double), cmp_vert);
        int sv = nv == counts[0];
        for (int i = 0; i < nv && sv; i++)
            for (int k = 0; k < 3; k++)
                if (fabs(V[3 * i + k] - S[3 * i + k]) > 1e-6) sv = 0;
        int sf = nf == counts[1];
        if (!sv || !sf) {
            bad++;
            fprintf(stderr, "  %s (%zux%zux%zu, level %.3f): vertices %s (%d vs %d), faces %d vs %d\n", cs[c].what,
                    cs[c].dims[0], cs[c].dims[1], cs[c].dims[2], cs[c].level, sv ? "same" : "differ", nv, counts[0], nf, counts[1]);
        }
        free(S); free(V); free(F);
    }
    pycheck_done(dir);
    return bad;
}

static void random_inputs_should_match_skimage_vertices_and_face_count(void) {
    if (!pycheck_available("marching cubes vs skimage")) return;
    pyc_rng r = {2024};
    enum { N = 24 };
    sk_case cs[N + 2];
    static const char *const kinds[3] = {"white noise", "smoothed noise", "0/1 at 0.5"};
    for (int s = 0; s < N; s++) {
        size_t *dims = cs[s].dims;
        dims[0] = 4 + pyc_next(&r) % 29, dims[1] = 4 + pyc_next(&r) % 29, dims[2] = 4 + pyc_next(&r) % 29;
        int kind = s % 3;
        float *v = random_volume(&r, dims, kind == 2 ? 0 : 1);
        if (kind == 1) { /* box-smoothed along each axis: a smooth random field */
            size_t st[3] = {dims[1] * dims[2], dims[2], 1}, n = dims[0] * dims[1] * dims[2];
            float *w = malloc(sizeof(float) * n);
            for (int ax = 0; ax < 3; ax++) {
                memcpy(w, v, sizeof(float) * n);
                for (size_t i = 0; i < n; i++) {
                    size_t c = (i / st[ax]) % dims[ax];
                    float a = c > 0 ? w[i - st[ax]] : w[i], b = c + 1 < dims[ax] ? w[i + st[ax]] : w[i];
                    v[i] = (a + 2 * w[i] + b) / 4;
                }
            }
            free(w);
        }
        cs[s].vol = v;
        cs[s].level = kind == 2 ? 0.5 : (kind == 0 ? 0.2 + 0.6 * pyc_uniform(&r) : 0.3 + 0.1 * pyc_uniform(&r));
        cs[s].drop_degenerate = 0;
        cs[s].what = kinds[kind];
    }
    /* values 0, 1, 2 at level 1: corners exactly at the level, where only skimage_compat
     * follows Lewiner's cube-by-cube choice, and degenerate faces to drop */
    for (int s = N; s < N + 2; s++) {
        size_t *dims = cs[s].dims;
        dims[0] = 14, dims[1] = 15, dims[2] = 16;
        float *v = calloc(dims[0] * dims[1] * dims[2], sizeof(float));
        for (size_t i = 1; i + 1 < dims[0]; i++)
            for (size_t j = 1; j + 1 < dims[1]; j++)
                for (size_t k = 1; k + 1 < dims[2]; k++) v[(i * dims[1] + j) * dims[2] + k] = (float)(pyc_next(&r) % 3);
        cs[s].vol = v;
        cs[s].level = 1.0;
        cs[s].drop_degenerate = s == N + 1;
        cs[s].what = s == N ? "integers at level 1" : "integers at level 1, allow_degenerate=False";
        topo t = run_mc(v, dims, 1.0, 0, NULL, NULL); /* the default stays manifold there */
        CHECK(t.ok_edges && t.ok_fans);
    }
    CHECK_INT(compare_with_skimage(cs, N + 2), 0);
    for (int s = 0; s < N + 2; s++) free(cs[s].vol);
}

int main(void) {
    UF_RUN(random_binary_volumes_should_give_closed_manifold_surfaces);
    UF_RUN(white_noise_should_give_closed_manifold_surfaces_at_any_level);
    UF_RUN(simple_shapes_should_have_their_euler_numbers);
    UF_RUN(sphere_volume_should_be_within_one_percent);
    UF_RUN(winding_should_point_into_bright_objects_unless_outward);
    UF_RUN(spec_ball_should_give_the_spec_counts_and_volume);
    UF_RUN(spacing_and_dtype_should_scale_and_convert);
    UF_RUN(bad_inputs_should_be_clear_errors);
    UF_RUN(tables_should_equal_the_generator_output);
    UF_RUN(random_inputs_should_match_skimage_vertices_and_face_count);
    return uf_test_done();
}
