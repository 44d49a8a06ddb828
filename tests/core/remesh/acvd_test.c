/* tests/core/remesh/acvd_test.c: ACVD clustering — connected clusters of near-equal area, local
 * optimality of the energy at convergence, determinism, and the dual mesh on a sphere. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/remesh/acvd.h"
#include "stages/core/mesh/mesh.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/core/icosphere.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static const double kC[3] = {3, -1, 2};

typedef struct sphere {
    double *V;
    int32_t *F;
    int nv, nf;
} sphere;

static double *vertex_weights(const sphere *s) {
    double *w = calloc((size_t)s->nv, sizeof *w);
    for (int f = 0; f < s->nf; f++) {
        const double *a = s->V + 3 * s->F[3 * f], *b = s->V + 3 * s->F[3 * f + 1], *c = s->V + 3 * s->F[3 * f + 2];
        double u[3], v[3];
        for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
        double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
        for (int j = 0; j < 3; j++) w[s->F[3 * f + j]] += 0.5 * sqrt(x * x + y * y + z * z);
    }
    return w;
}

/* Σ_C |Σ w x|² / Σ w */
static double total_energy(const sphere *s, const double *w, const int32_t *cl, int k) {
    double *g = calloc(4 * (size_t)k, sizeof *g), e = 0;
    for (int i = 0; i < s->nv; i++) {
        for (int q = 0; q < 3; q++) g[4 * cl[i] + q] += w[i] * s->V[3 * i + q];
        g[4 * cl[i] + 3] += w[i];
    }
    for (int c = 0; c < k; c++) e += (g[4 * c] * g[4 * c] + g[4 * c + 1] * g[4 * c + 1] + g[4 * c + 2] * g[4 * c + 2]) / g[4 * c + 3];
    free(g);
    return e;
}

static void clusters_should_be_connected_and_of_near_equal_area(void) {
    sphere s;
    make_icosphere(4, 10, kC, &s.V, &s.nv, &s.F, &s.nf);
    int32_t *cl = malloc((size_t)s.nv * sizeof *cl), *cl2 = malloc((size_t)s.nv * sizeof *cl2);
    int k = 0, k2 = 0, disc = 1;
    uf_error err = {0};
    CHECK_OK(geo_acvd_cluster(s.V, s.nv, s.F, s.nf, 400, NULL, cl, &k, &disc, &err), &err);
    CHECK(k > 380 && k <= 400);
    CHECK_INT(disc, 0);
    /* renumbered by first appearance: cluster of vertex 0 is 0, ids never jump */
    int maxseen = -1, ordered = 1;
    for (int i = 0; i < s.nv; i++) {
        ordered &= cl[i] <= maxseen + 1;
        if (cl[i] > maxseen) maxseen = cl[i];
    }
    CHECK(ordered && maxseen == k - 1);
    /* connected: a flood fill inside each cluster from its first vertex reaches all its vertices */
    int32_t *face_of = malloc((size_t)s.nf * sizeof *face_of);
    geo_mesh m;
    geo_mesh_init(&m);
    int nreached = 0;
    {
        unsigned char *seen = calloc((size_t)s.nv, 1), *cseen = calloc((size_t)k, 1);
        int32_t *stack = malloc((size_t)s.nv * sizeof *stack);
        for (int i = 0; i < s.nv; i++) {
            if (cseen[cl[i]]) continue;
            cseen[cl[i]] = 1;
            int top = 0;
            stack[top++] = i;
            seen[i] = 1;
            while (top) {
                int v = stack[--top];
                nreached++;
                for (int f = 0; f < s.nf; f++)
                    for (int j = 0; j < 3; j++)
                        if (s.F[3 * f + j] == v)
                            for (int d = 1; d < 3; d++) {
                                int u = s.F[3 * f + (j + d) % 3];
                                if (!seen[u] && cl[u] == cl[v]) seen[u] = 1, stack[top++] = u;
                            }
            }
        }
        free(seen);
        free(cseen);
        free(stack);
    }
    CHECK_INT(nreached, s.nv);
    /* areas: the coefficient of variation of the cluster masses is small */
    double *w = vertex_weights(&s), *rho = calloc((size_t)k, sizeof *rho), mean = 0, var = 0;
    for (int i = 0; i < s.nv; i++) rho[cl[i]] += w[i];
    for (int c = 0; c < k; c++) mean += rho[c] / k;
    for (int c = 0; c < k; c++) var += (rho[c] - mean) * (rho[c] - mean) / k;
    CHECK(sqrt(var) / mean < 0.25);
    /* local optimality: no single vertex move between neighbouring clusters gains energy */
    double e0 = total_energy(&s, w, cl, k), best_gain = 0;
    int *count = calloc((size_t)k, sizeof *count);
    for (int i = 0; i < s.nv; i++) count[cl[i]]++;
    for (int f = 0; f < s.nf; f += 7)
        for (int j = 0; j < 3; j++) {
            int a = s.F[3 * f + j], b = s.F[3 * f + (j + 1) % 3];
            if (cl[a] == cl[b] || count[cl[a]] < 2) continue;
            int old = cl[a];
            cl[a] = cl[b];
            double g = total_energy(&s, w, cl, k) - e0;
            cl[a] = old;
            if (g > best_gain) best_gain = g;
        }
    CHECK(best_gain <= 1e-9 * e0);
    /* deterministic */
    CHECK_OK(geo_acvd_cluster(s.V, s.nv, s.F, s.nf, 400, NULL, cl2, &k2, NULL, &err), &err);
    CHECK(k2 == k && memcmp(cl, cl2, (size_t)s.nv * sizeof *cl) == 0);
    CHECK_INT(geo_acvd_cluster(s.V, s.nv, s.F, s.nf, 0, NULL, cl2, &k2, NULL, &err), UF_EINVAL);
    free(w);
    free(rho);
    free(count);
    free(face_of);
    geo_mesh_free(&m);
    free(cl);
    free(cl2);
    free(s.V);
    free(s.F);
}

static void dual_mesh_should_be_a_closed_outward_sphere_after_cleaning(void) {
    sphere s;
    const double R = 10;
    make_icosphere(4, R, kC, &s.V, &s.nv, &s.F, &s.nf);
    int32_t *cl = malloc((size_t)s.nv * sizeof *cl);
    int k = 0;
    uf_error err = {0};
    CHECK_OK(geo_acvd_cluster(s.V, s.nv, s.F, s.nf, 600, NULL, cl, &k, NULL, &err), &err);
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_acvd_create_mesh(s.V, s.nv, s.F, s.nf, cl, k, &m.V, &m.nv, &m.F, &m.nf, &err), &err);
    CHECK_INT(m.nv, k);
    /* centroids lie inside the sphere, within O(h²κ) of it */
    double lo = 1e9, hi = 0;
    for (int i = 0; i < m.nv; i++) {
        double d = 0;
        for (int q = 0; q < 3; q++) d += (m.V[3 * i + q] - kC[q]) * (m.V[3 * i + q] - kC[q]);
        lo = fmin(lo, sqrt(d));
        hi = fmax(hi, sqrt(d));
    }
    CHECK(hi <= R && lo > 0.97 * R);
    /* the faces are already oriented outward by the cluster normals (before any clean-up) */
    CHECK(geo_signed_volume(m.V, m.F, m.nf) > 0);
    CHECK_OK(geo_mesh_clean(&m, 1, 1, &err), &err);
    geo_mesh_props p;
    CHECK_OK(geo_mesh_props_measure(&m, &p, &err), &err);
    CHECK(p.watertight && p.volume);
    CHECK_INT(p.euler_number, 2);
    CHECK(m.nv > 0.95 * k);
    geo_mesh_free(&m);
    free(cl);
    free(s.V);
    free(s.F);
}

/* A plain-Python transcription of pyacvd 0.2.10's cluster() (its Cython, loop for loop). */
static const char kPyacvd[] =
    "V = np.fromfile('V.bin').reshape(-1, 3); F = np.fromfile('F.bin', dtype=np.int32).reshape(-1, 3)\n"
    "k = int(np.fromfile('k.bin', dtype=np.int32)[0]); nv = len(V)\n"
    "area = [0.0] * nv\n"
    "for f in F:\n"
    "    a, b, c = V[f[0]], V[f[1]], V[f[2]]; e0 = b - a; e1 = c - a\n"
    "    c0 = e0[1]*e1[2] - e0[2]*e1[1]; c1 = e0[2]*e1[0] - e0[0]*e1[2]; c2 = e0[0]*e1[1] - e0[1]*e1[0]\n"
    "    ar = 0.5 * float(np.sqrt(c0*c0 + c1*c1 + c2*c2))\n"
    "    for p in f: area[p] += ar\n"
    "cent = [[area[i]*float(V[i][d]) for d in range(3)] for i in range(nv)]\n"
    "nb = [[] for _ in range(nv)]\n"
    "for f in F:\n"
    "    for j in range(3):\n"
    "        a = int(f[j]); b = int(f[(j + 1) % 3])\n"
    "        if b not in nb[a]: nb[a].append(b); nb[b].append(a)\n"
    "edges = [(i, j) for i in range(nv) for j in nb[i] if j > i]\n"
    "cl = [-1] * nv; items = [[0] * nv, [0] * nv]\n"
    "remain = 0.0\n"
    "for i in range(nv): remain += area[i]\n"
    "ct = remain / k; lst = 0\n"
    "for i in range(k):\n"
    "    t = remain - ct * (k - i - 1); car = 0.0; new = 0\n"
    "    for j in range(lst, nv):\n"
    "        if cl[j] == -1: car += area[j]; items[0][0] = j; cl[j] = i; lst = j; break\n"
    "    c = 1\n"
    "    while c:\n"
    "        cp = c; c = 0; old = new; new = 1 - new\n"
    "        for j in range(cp):\n"
    "            v = items[old][j]\n"
    "            for u in nb[v]:\n"
    "                if cl[u] == -1 and area[u] + car < t: car += area[u]; cl[u] = i; items[new][c] = u; c += 1\n"
    "    remain -= car\n"
    "def grow():\n"
    "    ch = 1\n"
    "    while ch:\n"
    "        ch = 0\n"
    "        for a, b in edges:\n"
    "            A = cl[a]; B = cl[b]\n"
    "            if A == -1 and B != -1: cl[a] = B; ch += 1\n"
    "            elif B == -1 and A != -1: cl[b] = A; ch += 1\n"
    "grow()\n"
    "cl = [0 if x == -1 else x for x in cl]\n"
    "rho = [0.0] * k; gam = [[0.0] * 3 for _ in range(k)]; cnt = [0] * k\n"
    "for i in range(nv):\n"
    "    rho[cl[i]] += area[i]; cnt[cl[i]] += 1\n"
    "    for d in range(3): gam[cl[i]][d] += cent[i][d]\n"
    "en = [(g[0]**2 + g[1]**2 + g[2]**2) / r for g, r in zip(gam, rho)]\n"
    "def ew(C, v, s): g = gam[C]; c = cent[v]; return ((g[0] + s*c[0])**2 + (g[1] + s*c[1])**2 + (g[2] + s*c[2])**2) / (rho[C] + s*area[v])\n"
    "def mv(v, Fr, To, eF, eT):\n"
    "    mod2[Fr] = mod2[To] = 1; cl[v] = To; cnt[Fr] -= 1; cnt[To] += 1; rho[To] += area[v]; rho[Fr] -= area[v]\n"
    "    for d in range(3): gam[To][d] += cent[v][d]; gam[Fr][d] -= cent[v][d]\n"
    "    en[Fr] = eF; en[To] = eT\n"
    "mod2 = [1] * k\n"
    "def minimize():\n"
    "    global mod2\n"
    "    mod2 = [1] * k; ch = 1; it = 0\n"
    "    while ch > 0 and it < 100:\n"
    "        mod1 = mod2; mod2 = [0] * k; ch = 0\n"
    "        for a, b in edges:\n"
    "            A = cl[a]; B = cl[b]\n"
    "            if A == B or not (mod1[A] or mod1[B]): continue\n"
    "            eo = en[A] + en[B]\n"
    "            if cnt[A] > 1 and cnt[B] > 1:\n"
    "                eAwB = ew(A, b, 1); eBnB = ew(B, b, -1); eA = eAwB + eBnB; eAnA = ew(A, a, -1); eBwA = ew(B, a, 1); eB = eAnA + eBwA\n"
    "                if eA > eo and eA > eB: mv(b, B, A, eBnB, eAwB); ch += 1\n"
    "                elif eB > eo and eB > eA: mv(a, A, B, eAnA, eBwA); ch += 1\n"
    "            elif cnt[A] > 1:\n"
    "                eAnA = ew(A, a, -1); eBwA = ew(B, a, 1)\n"
    "                if eAnA + eBwA > eo: mv(a, A, B, eAnA, eBwA); ch += 1\n"
    "            elif cnt[B] > 1:\n"
    "                eAwB = ew(A, b, 1); eBnB = ew(B, b, -1)\n"
    "                if eAwB + eBnB > eo: mv(b, B, A, eBnB, eAwB); ch += 1\n"
    "        it += 1\n"
    "minimize()\n"
    "ref = {}; out = []\n"
    "for x in cl:\n"
    "    if x not in ref: ref[x] = len(ref)\n"
    "    out.append(ref[x])\n"
    "np.array(out, dtype=np.int32).tofile('cl.bin')\n";

static void clustering_should_equal_a_python_transcription_of_pyacvd(void) {
    if (!pycheck_available("pyacvd transcription")) return;
    sphere s;
    make_icosphere(2, 6, kC, &s.V, &s.nv, &s.F, &s.nf);
    pyc_rng r = {7};
    for (int i = 0; i < 3 * s.nv; i++) s.V[i] += 0.15 * (pyc_uniform(&r) - 0.5); /* no symmetric ties */
    const int32_t k = 60;
    int32_t *cl = malloc((size_t)s.nv * sizeof *cl), *ref = malloc((size_t)s.nv * sizeof *ref);
    int nk = 0, disc = 1;
    uf_error err = {0};
    CHECK_OK(geo_acvd_cluster(s.V, s.nv, s.F, s.nf, k, NULL, cl, &nk, &disc, &err), &err);
    CHECK_INT(disc, 0); /* the transcription skips the disconnected-piece repair */
    char *dir = pycheck_dir();
    CHECK(!pycheck_write(dir, "V.bin", s.V, 3 * (size_t)s.nv * sizeof *s.V));
    CHECK(!pycheck_write(dir, "F.bin", s.F, 3 * (size_t)s.nf * sizeof *s.F));
    CHECK(!pycheck_write(dir, "k.bin", &k, sizeof k));
    CHECK_INT(pycheck_run(dir, kPyacvd), 0);
    CHECK(!pycheck_read(dir, "cl.bin", ref, (size_t)s.nv * sizeof *ref));
    int same = 0;
    for (int i = 0; i < s.nv; i++) same += cl[i] == ref[i];
    CHECK_INT(same, s.nv);
    pycheck_done(dir);
    free(cl);
    free(ref);
    free(s.V);
    free(s.F);
}

int main(void) {
    UF_RUN(clusters_should_be_connected_and_of_near_equal_area);
    UF_RUN(dual_mesh_should_be_a_closed_outward_sphere_after_cleaning);
    UF_RUN(clustering_should_equal_a_python_transcription_of_pyacvd);
    return uf_test_done();
}
