/* tests/core/topography/topo_cmcf_test.c: the topographic cMCF (Step 7) — libigl's boundary loop,
 * the spec's height-field sheet flattening (boundary (u,v) fixed exactly, d flat in a few steps,
 * at the length-weighted boundary level), the reference's full non-symmetric system solved by
 * scipy, the robust variant, errors. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/topography/topo_cmcf.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

enum { GM = 41, GN = 61 };

/* The spec's sheet: d = 20 + 3 sin(u/4) cos(v/5) on a 41×61 grid, quads (a,b,c,d) → (a,b,c),
 * (c,d,a) with a = (u,v), b = (u+1,v), c = (u+1,v+1), d = (u,v+1). */
static void sheet(double *V, int32_t *F) {
    for (int u = 0; u < GM; u++)
        for (int v = 0; v < GN; v++) {
            double *p = V + 3 * (u * GN + v);
            p[0] = 20 + 3 * sin(u / 4.0) * cos(v / 5.0), p[1] = u, p[2] = v;
        }
    int f = 0;
    for (int u = 0; u + 1 < GM; u++)
        for (int v = 0; v + 1 < GN; v++) {
            const int32_t a = u * GN + v, b = (u + 1) * GN + v, c = b + 1, d = a + 1;
            int32_t *t = F + 6 * f++;
            t[0] = a, t[1] = b, t[2] = c, t[3] = c, t[4] = d, t[5] = a;
        }
}

static void the_boundary_loop_should_be_the_longest_walk(void) {
    double *V = malloc(sizeof *V * 3 * GM * GN);
    int32_t *F = malloc(sizeof *F * 6 * (GM - 1) * (GN - 1)), *loop;
    sheet(V, F);
    int n;
    uf_error err = {0};
    CHECK_OK(geo_topo_boundary_loop(F, 2 * (GM - 1) * (GN - 1), GM * GN, &loop, &n, &err), &err);
    CHECK_INT(n, 2 * (GM + GN) - 4);
    CHECK_INT(loop[0], 0); /* the lowest boundary vertex, then along its face's boundary edge */
    CHECK_INT(loop[1], GN);
    for (int t = 0; t < n; t++) { /* consecutive loop vertices are grid neighbours on the border */
        const int a = loop[t], b = loop[(t + 1) % n], du = abs(a / GN - b / GN), dv = abs(a % GN - b % GN);
        CHECK(du + dv == 1);
    }
    free(loop);
    /* a closed mesh has none */
    const int32_t tet[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    CHECK_OK(geo_topo_boundary_loop(tet, 4, 4, &loop, &n, &err), &err);
    CHECK(n == 0 && loop == NULL);
    free(V), free(F);
}

static double std_d(const geo_topo_cmcf_result *r, int k) {
    double s = 0, s2 = 0;
    for (int v = 0; v < r->nv; v++) {
        const double d = r->Usteps[(size_t)v + 3 * (size_t)r->nv * k];
        s += d, s2 += d * d;
    }
    s /= r->nv;
    return sqrt(fmax(0, s2 / r->nv - s * s));
}

static void the_sheet_should_flatten_with_its_boundary_fixed(void) {
    const int nv = GM * GN, nf = 2 * (GM - 1) * (GN - 1);
    double *V = malloc(sizeof *V * 3 * nv);
    int32_t *F = malloc(sizeof *F * 3 * nf);
    sheet(V, F);
    geo_topo_cmcf_opts o;
    o = geo_topo_cmcf_opts_default();
    o.max_iter = 3, o.delta = 1e4;
    geo_topo_cmcf_result r = {0};
    uf_error err = {0};
    CHECK_OK(geo_topo_cmcf(V, nv, F, nf, &o, &r, &err), &err);
    CHECK_INT(r.n_iter, 3);
    CHECK_INT(r.n_loop, 2 * (GM + GN) - 4);
    const double s1 = std_d(&r, 1), s2 = std_d(&r, 2), s3 = std_d(&r, 3);
    fprintf(stderr, "sheet: std d %.3g %.3g %.3g\n", s1, s2, s3);
    CHECK(s1 < 0.01 && s2 < 5e-4 && s3 < 5e-5);
    /* the border's (u, v) never move */
    int moved = 0;
    for (int k = 0; k <= 3; k++)
        for (int v = 0; v < nv; v++) {
            const int u = v / GN, c = v % GN;
            if (u && c && u < GM - 1 && c < GN - 1) continue;
            moved += r.Usteps[v + (size_t)nv * 1 + 3 * (size_t)nv * k] != u || r.Usteps[v + (size_t)nv * 2 + 3 * (size_t)nv * k] != c;
        }
    CHECK_INT(moved, 0);
    /* the level: the length-weighted boundary d, not the mean d */
    double mean = 0, lw = 0, ls = 0, level = 0;
    for (int v = 0; v < nv; v++) mean += V[3 * v] / nv, level += r.Usteps[v + 3 * (size_t)nv * 3] / nv;
    int32_t *loop;
    int n;
    CHECK_OK(geo_topo_boundary_loop(F, nf, nv, &loop, &n, &err), &err);
    for (int t = 0; t < n; t++) {
        const double *a = V + 3 * loop[t], *p = V + 3 * loop[(t + n - 1) % n], *q = V + 3 * loop[(t + 1) % n];
        const double w = sqrt(pow(a[0] - p[0], 2) + pow(a[1] - p[1], 2) + pow(a[2] - p[2], 2)) +
                         sqrt(pow(a[0] - q[0], 2) + pow(a[1] - q[1], 2) + pow(a[2] - q[2], 2));
        lw += w * a[0], ls += w;
    }
    fprintf(stderr, "sheet: flat at %.4f, length-weighted boundary d %.4f, mean d %.4f\n", level, lw / ls, mean);
    CHECK_NEAR(level, lw / ls, 0.02);
    CHECK(fabs(level - mean) > 0.1);
    CHECK(r.flow_d_all[0] > r.flow_d_all[1] && r.flow_d_all[1] > r.flow_d_all[2]);
    CHECK(r.canonical_area_all[2] < r.canonical_area_all[0] + 1e-9 && !isnan(r.mean_curvature_iter[2]));
    free(loop);
    /* the robust Laplacian (tufted cover across the boundary) flattens it too */
    o.robust_L = 1, o.measures = 0;
    geo_topo_cmcf_result_free(&r);
    CHECK_OK(geo_topo_cmcf(V, nv, F, nf, &o, &r, &err), &err);
    CHECK(std_d(&r, 3) < 1e-3 && isnan(r.mean_curvature_iter[0]));
    /* a closed mesh has no loop to hold */
    const int32_t tet[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
    const double P[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    CHECK(geo_topo_cmcf(P, 4, tet, 4, &o, &r, &err) == UF_EINVAL);
    geo_topo_cmcf_result_free(&r);
    free(V), free(F);
}

static void the_flow_should_equal_the_reference_full_system(void) {
    if (!pycheck_available("conformalized_mean_curvature_flow_topography")) return;
    const int nv = GM * GN, nf = 2 * (GM - 1) * (GN - 1), K = 2;
    double *V = malloc(sizeof *V * 3 * nv), *ref = malloc(sizeof *ref * 3 * nv * (K + 1));
    int32_t *F = malloc(sizeof *F * 3 * nf), *loop;
    sheet(V, F);
    int n;
    uf_error err = {0};
    CHECK_OK(geo_topo_boundary_loop(F, nf, nv, &loop, &n, &err), &err);
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "V.f8", V, sizeof *V * 3 * nv), 0);
    CHECK_INT(pycheck_write(dir, "F.i4", F, sizeof *F * 3 * nf), 0);
    CHECK_INT(pycheck_write(dir, "b.i4", loop, sizeof *loop * n), 0);
    /* §10 literally: libigl's cotmatrix and barycentric mass, the loop rows replaced, SuperLU */
    const char *script =
        "import scipy.sparse as sp, scipy.sparse.linalg as spl\n"
        "V = np.fromfile('V.f8').reshape(-1, 3); F = np.fromfile('F.i4', dtype=np.int32).reshape(-1, 3)\n"
        "b = np.fromfile('b.i4', dtype=np.int32); n = len(V); delta = 1e4\n"
        "def cot(V):\n"
        "    I = []; J = []; W = []\n"
        "    for k in range(3):\n"
        "        i, j, o = F[:, (k+1)%3], F[:, (k+2)%3], F[:, k]\n"
        "        e1 = V[i] - V[o]; e2 = V[j] - V[o]\n"
        "        c = (e1*e2).sum(1) / np.linalg.norm(np.cross(e1, e2), axis=1)\n"
        "        I += [i, j]; J += [j, i]; W += [0.5*c, 0.5*c]\n"
        "    L = sp.csr_matrix((np.hstack(W), (np.hstack(I), np.hstack(J))), shape=(n, n))\n"
        "    return (L - sp.diags(np.asarray(L.sum(1)).ravel())).tolil()\n"
        "def mass(U):\n"
        "    A = np.linalg.norm(np.cross(U[F[:,1]]-U[F[:,0]], U[F[:,2]]-U[F[:,0]]), axis=1) / 6.\n"
        "    m = np.zeros(n)\n"
        "    for k in range(3): np.add.at(m, F[:, k], A)\n"
        "    return sp.diags(m).tolil()\n"
        "E = np.vstack([b, np.hstack([b[1:], b[0]])]).T\n"
        "def Ab(U):\n"
        "    w = np.linalg.norm(U[E[:,0]] - U[E[:,1]], axis=1)\n"
        "    C = sp.csr_matrix((w, (E[:,0], E[:,1])), shape=(n, n)); return C + C.T\n"
        "A = Ab(V); Lb = (A - sp.diags(np.asarray(A.sum(1)).ravel())).tolil()\n"
        "L = cot(V); L[b] = Lb[b]; L = L.tocsr()\n"
        "U = V.copy(); m0 = np.nanmean(V[:, 0]); U[:, 0] -= m0; out = [U.copy()]\n"
        "for it in range(2):\n"
        "    M = mass(U); A = Ab(U); Mb = sp.diags(np.asarray(A.sum(1)).ravel()).tolil(); M[b] = Mb[b]; M = M.tocsr()\n"
        "    S = (M - delta*L).tocsc(); r = M.dot(U); bb = -delta*L.dot(U); r[b, 1:] += bb[b, 1:]\n"
        "    U = spl.spsolve(S, r); out.append(U.copy())\n"
        "out = np.array(out); out[:, :, 0] += m0; out.tofile('U.f8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "U.f8", ref, sizeof *ref * 3 * nv * (K + 1)), 0);
    geo_topo_cmcf_opts o;
    o = geo_topo_cmcf_opts_default();
    o.max_iter = K, o.delta = 1e4, o.measures = 0;
    geo_topo_cmcf_result r = {0};
    CHECK_OK(geo_topo_cmcf(V, nv, F, nf, &o, &r, &err), &err);
    double worst = 0;
    for (int k = 0; k <= K; k++)
        for (int v = 0; v < nv; v++)
            for (int c = 0; c < 3; c++)
                worst = fmax(worst, fabs(r.Usteps[v + (size_t)nv * c + 3 * (size_t)nv * k] - ref[3 * ((size_t)nv * k + v) + c]));
    fprintf(stderr, "sheet: max |U − U_scipy| %.3g\n", worst);
    CHECK(worst < 1e-8);
    geo_topo_cmcf_result_free(&r);
    pycheck_done(dir);
    free(V), free(ref), free(F), free(loop);
}

int main(void) {
    UF_RUN(the_boundary_loop_should_be_the_longest_walk);
    UF_RUN(the_sheet_should_flatten_with_its_boundary_fixed);
    UF_RUN(the_flow_should_equal_the_reference_full_system);
    return uf_test_done();
}
