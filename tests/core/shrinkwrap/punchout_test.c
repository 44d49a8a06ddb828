/* tests/core/shrinkwrap/punchout_test.c: the punch-out kernels — quadric-fit principal curvatures on
 * a sphere and a cylinder against 1/R, triangle quality against its definition, the fan
 * stitch on spheres with holes (closed, χ = 2, oriented, V > 0), the short-loop clean-up on
 * a bow-tie, the voxel clean-up against scipy/skimage, and the detector + repair on a sphere
 * wrap spanning a dent of its reference. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "stages/core/base/face_measures.h"
#include "stages/core/curvature/curvature_measures.h"
#include "stages/core/mesh/hole_patch.h"
#include "stages/core/mesh/mesh_clean.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/shrinkwrap/punchout.h"
#include "stages/core/curvature/principal_curvature.h"
#include "tests/core/icosphere.h"
#include "tests/core/pycheck.h"
#include "tests/test.h"

static const double kC[3] = {40, 41, 42};

static void sphere(int level, double R, geo_mesh *m) {
    geo_mesh_init(m);
    make_icosphere(level, R, kC, &m->V, &m->nv, &m->F, &m->nf);
}

static void reverse_faces(geo_mesh *m) {
    for (int f = 0; f < m->nf; f++) {
        int32_t t = m->F[3 * f + 1];
        m->F[3 * f + 1] = m->F[3 * f + 2], m->F[3 * f + 2] = t;
    }
}

static void check_closed_sphere(const geo_mesh *m) {
    geo_edge_stats s;
    long long chi = 0;
    uf_error err = {0};
    CHECK_OK(geo_edge_stats_compute(m->F, m->nf, &s, &err), &err);
    CHECK(s.watertight);
    CHECK(s.winding_consistent);
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &chi, &err), &err);
    CHECK_INT(chi, 2);
    CHECK(geo_signed_volume(m->V, m->F, m->nf) > 0);
}

static void sphere_curvatures_should_be_one_over_r_and_follow_the_orientation(void) {
    const double R = 20;
    geo_mesh m;
    sphere(5, R, &m); /* edges ≈ 0.035 R: an 11-ring spans ≈ 0.4 rad, where the quadric
                         fit of the cap overshoots by a few per cent */
    double *k1 = malloc(sizeof *k1 * m.nv), *k2 = malloc(sizeof *k2 * m.nv);
    uf_error err = {0};
    for (int flip = 0; flip < 2; flip++) {
        for (int radius = 2; radius <= 11; radius += 9) {
            CHECK_OK(geo_principal_curvature(m.V, m.nv, m.F, m.nf, radius, k1, k2, &err), &err);
            double worst = 0;
            int ordered = 1;
            for (int i = 0; i < m.nv; i++) {
                double s = flip ? -1 : 1;
                worst = fmax(worst, fmax(fabs(s * k1[i] - 1 / R), fabs(s * k2[i] - 1 / R)));
                ordered &= k1[i] >= k2[i];
            }
            CHECK(worst < (radius == 2 ? 0.003 : 0.05) / R);
            CHECK(ordered);
        }
        reverse_faces(&m);
    }
    free(k1), free(k2);
    geo_mesh_free(&m);
}

/* the cMCF module's mean curvature (stored rings, Cholesky normal equations) is the same fit */
static void mean_of_principal_curvatures_should_match_the_cmcf_quadric_fit(void) {
    geo_mesh m;
    sphere(3, 7, &m);
    for (int i = 0; i < m.nv; i++) /* a bumpy, non-spherical surface */
        for (int d = 0; d < 3; d++) m.V[3 * i + d] += 0.4 * sin(1.7 * m.V[3 * i] + 0.3 * d) * cos(1.1 * m.V[3 * i + 1]);
    double *k1 = malloc(sizeof *k1 * m.nv), *k2 = malloc(sizeof *k2 * m.nv), *h = malloc(sizeof *h * m.nv);
    uf_error err = {0};
    geo_csc adj = {0};
    geo_krings rings = {0};
    for (int radius = 2; radius <= 5; radius += 3) {
        CHECK_OK(geo_principal_curvature(m.V, m.nv, m.F, m.nf, radius, k1, k2, &err), &err);
        CHECK_OK(geo_laplacian_pattern(m.nv, m.F, m.nf, &adj, &err), &err);
        CHECK_OK(geo_krings_build(&adj, radius, &rings, &err), &err);
        CHECK_OK(geo_mean_curvature_quadric(m.V, m.nv, m.F, m.nf, &adj, &rings, h, &err), &err);
        double worst = 0, scale = 0;
        for (int i = 0; i < m.nv; i++) {
            worst = fmax(worst, fabs(0.5 * (k1[i] + k2[i]) - h[i]));
            scale = fmax(scale, fabs(h[i]));
        }
        CHECK(worst < 1e-8 * scale);
        geo_krings_free(&rings);
        geo_csc_free(&adj);
    }
    free(k1), free(k2), free(h);
    geo_mesh_free(&m);
}

/* an open cylinder of radius R along x2, n around, h rows, faces outward */
static void cylinder(double R, int n, int h, geo_mesh *m) {
    uf_error err = {0};
    geo_mesh_init(m);
    CHECK_OK(geo_mesh_alloc(m, n * h, 2 * n * (h - 1), &err), &err);
    double dz = 2 * M_PI * R / n * 0.866;
    for (int r = 0; r < h; r++)
        for (int j = 0; j < n; j++) {
            double a = 2 * M_PI * (j + 0.5 * (r % 2)) / n;
            double *p = m->V + 3 * (r * n + j);
            p[0] = R * cos(a), p[1] = R * sin(a), p[2] = r * dz;
        }
    int f = 0;
    for (int r = 0; r + 1 < h; r++)
        for (int j = 0; j < n; j++) {
            int a = r * n + j, b = r * n + (j + 1) % n, c = (r + 1) * n + j, d = (r + 1) * n + (j + 1) % n;
            int32_t *t = m->F + 3 * f;
            if (r % 2 == 0) {
                t[0] = a, t[1] = b, t[2] = c, t[3] = b, t[4] = d, t[5] = c;
            } else {
                t[0] = a, t[1] = d, t[2] = c, t[3] = a, t[4] = b, t[5] = d;
            }
            f += 2;
        }
}

static void cylinder_curvatures_should_be_one_over_r_and_zero(void) {
    const double R = 10;
    const int n = 256, h = 60; /* an 11-ring spans ≈ 0.27 rad of the circle */
    geo_mesh m;
    cylinder(R, n, h, &m);
    double *k1 = malloc(sizeof *k1 * m.nv), *k2 = malloc(sizeof *k2 * m.nv);
    uf_error err = {0};
    CHECK_OK(geo_principal_curvature(m.V, m.nv, m.F, m.nf, 11, k1, k2, &err), &err);
    double w1 = 0, w2 = 0;
    for (int r = 15; r < h - 15; r++) /* rings that do not reach the rims */
        for (int j = 0; j < n; j++) {
            int i = r * n + j;
            w1 = fmax(w1, fabs(k1[i] - 1 / R)), w2 = fmax(w2, fabs(k2[i]));
        }
    CHECK(w1 < 0.02 / R);
    CHECK(w2 < 0.02 / R);
    free(k1), free(k2);
    geo_mesh_free(&m);
}

static void curvatures_should_not_depend_on_the_thread_count(void) {
#ifdef _OPENMP
    geo_mesh m;
    sphere(3, 7, &m);
    for (int i = 0; i < m.nv; i++) m.V[3 * i] += 0.3 * sin(2.1 * m.V[3 * i + 1]);
    double *a1 = malloc(sizeof *a1 * m.nv), *a2 = malloc(sizeof *a2 * m.nv);
    double *b1 = malloc(sizeof *b1 * m.nv), *b2 = malloc(sizeof *b2 * m.nv);
    uf_error err = {0};
    int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    CHECK_OK(geo_principal_curvature(m.V, m.nv, m.F, m.nf, 5, a1, a2, &err), &err);
    omp_set_num_threads(3);
    CHECK_OK(geo_principal_curvature(m.V, m.nv, m.F, m.nf, 5, b1, b2, &err), &err);
    omp_set_num_threads(nt);
    CHECK(memcmp(a1, b1, sizeof *a1 * m.nv) == 0 && memcmp(a2, b2, sizeof *a2 * m.nv) == 0);
    free(a1), free(a2), free(b1), free(b2);
    geo_mesh_free(&m);
#else
    uf_test_skip("built without OpenMP");
#endif
}

static void small_rings_should_get_zero_curvature(void) {
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int32_t F[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}; /* a tetrahedron: rings of 4 */
    double k1[4], k2[4];
    uf_error err = {0};
    CHECK_OK(geo_principal_curvature(V, 4, F, 4, 11, k1, k2, &err), &err);
    for (int i = 0; i < 4; i++) CHECK(k1[i] == 0 && k2[i] == 0);
}

static void triangle_quality_should_be_twice_inradius_over_circumradius(void) {
    const double h = sqrt(3) / 2;
    const double V[] = {0, 0, 0, 1, 0, 0, 0.5, h, 0, 0, 1, 0, 2, 0, 0, 5, 0.1, 0, 3, 7, 1};
    const int32_t F[] = {0, 1, 2, 0, 1, 3, 0, 1, 4, 0, 4, 5, 1, 5, 6};
    double q[5];
    geo_triangle_quality(V, F, 5, q);
    CHECK_NEAR(q[0], 1, 1e-14);
    CHECK_NEAR(q[2], 0, 0); /* collinear */
    for (int f = 1; f < 5; f++) {
        if (f == 2) continue;
        const double *p[3] = {V + 3 * F[3 * f], V + 3 * F[3 * f + 1], V + 3 * F[3 * f + 2]};
        double l[3], cr[3], e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            const double *a = p[k], *b = p[(k + 1) % 3];
            l[k] = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        }
        for (int d = 0; d < 3; d++) e1[d] = p[1][d] - p[0][d], e2[d] = p[2][d] - p[0][d];
        cr[0] = e1[1] * e2[2] - e1[2] * e2[1], cr[1] = e1[2] * e2[0] - e1[0] * e2[2], cr[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double A = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        double rin = 2 * A / (l[0] + l[1] + l[2]), Rc = l[0] * l[1] * l[2] / (4 * A);
        CHECK_NEAR(q[f], 2 * rin / Rc, 1e-12);
    }
}

/* removes the faces touching any vertex within distance r of vertex c */
static void cut_hole(geo_mesh *m, int c, double r) {
    int w = 0;
    const double *pc = m->V + 3 * c;
    for (int f = 0; f < m->nf; f++) {
        int near = 0;
        for (int j = 0; j < 3; j++) {
            const double *p = m->V + 3 * m->F[3 * f + j];
            double d = sqrt((p[0] - pc[0]) * (p[0] - pc[0]) + (p[1] - pc[1]) * (p[1] - pc[1]) + (p[2] - pc[2]) * (p[2] - pc[2]));
            near |= d < r;
        }
        if (!near) memmove(m->F + 3 * w++, m->F + 3 * f, 3 * sizeof *m->F);
    }
    m->nf = w;
}

static void fan_patch_should_close_k_holes_with_the_surface_orientation(void) {
    for (int k = 1; k <= 4; k++) {
        geo_mesh m;
        sphere(3, 10, &m);
        int nf0 = m.nf;
        for (int h = 0; h < k; h++) cut_hole(&m, h * 3, 1.5 + h); /* icosahedron vertices, well apart */
        CHECK(m.nf < nf0);
        CHECK(geo_boundary_edge_count(m.F, m.nf) > 0);
        int patched = 0;
        uf_error err = {0};
        CHECK_OK(geo_patch_holes_fanstitch(&m, 100, &patched, &err), &err);
        CHECK_INT(patched, k);
        CHECK_INT(geo_boundary_edge_count(m.F, m.nf), 0);
        CHECK_OK(geo_mesh_clean(&m, 1, 1, &err), &err);
        check_closed_sphere(&m);
        geo_mesh_free(&m);
    }
}

static void fan_patch_should_split_holes_at_a_pinched_vertex(void) {
    geo_mesh m;
    sphere(3, 10, &m);
    /* two holes sharing vertex 0 only: the faces at 0 alternate kept / removed */
    int32_t fan[16], nfan = 0;
    for (int f = 0; f < m.nf && nfan < 16; f++)
        if (m.F[3 * f] == 0 || m.F[3 * f + 1] == 0 || m.F[3 * f + 2] == 0) fan[nfan++] = f;
    CHECK_INT(nfan, 5);
    /* two faces of the fan that share vertex 0 only */
    int32_t a = fan[0], b = -1;
    for (int j = 1; j < 5 && b < 0; j++) {
        int shared = 0;
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) shared += m.F[3 * a + x] == m.F[3 * fan[j] + y];
        if (shared == 1) b = fan[j];
    }
    CHECK(b >= 0);
    char drop[4096] = {0};
    drop[a] = 1;
    if (b >= 0) drop[b] = 1;
    int w = 0;
    for (int f = 0; f < m.nf; f++)
        if (!drop[f]) memmove(m.F + 3 * w++, m.F + 3 * f, 3 * sizeof *m.F);
    m.nf = w;
    int patched = 0;
    uf_error err = {0};
    CHECK_OK(geo_patch_holes_fanstitch(&m, 10, &patched, &err), &err);
    CHECK_INT(patched, 2);
    geo_edge_stats s;
    CHECK_OK(geo_edge_stats_compute(m.F, m.nf, &s, &err), &err);
    CHECK(s.watertight && s.winding_consistent);
    geo_mesh_free(&m);
}

static void clean_loops_should_drop_the_faces_of_a_partial_bowtie_walk(void) {
    geo_mesh m;
    uf_error err = {0};
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, 5, 2, &err), &err);
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
    const int32_t F[] = {0, 1, 2, 0, 3, 4};
    memcpy(m.V, V, sizeof V), memcpy(m.F, F, sizeof F);
    int removed = 0;
    CHECK_OK(geo_clean_mesh_loops(&m, 3, &removed, &err), &err);
    CHECK_INT(removed, 1);
    CHECK_INT(m.nf, 1);
    CHECK(m.F[0] == 0 && m.F[1] == 1 && m.F[2] == 2);
    geo_mesh_free(&m);
}

/* the reference: the sphere with the cap above z = c + hz mirrored below the plane (a dent);
 * the wrap: the same sphere with the cap flattened onto the plane (a membrane over the dent).
 * The sphere is turned first so that no symmetry makes a fan triangle exactly flat. */
static void dented_pair(double R, double hz, geo_mesh *ref, geo_mesh *wrap) {
    sphere(4, R, ref);
    double ca = cos(0.3), sa = sin(0.3), cb = cos(0.7), sb = sin(0.7);
    for (int i = 0; i < ref->nv; i++) {
        double *p = ref->V + 3 * i, x = p[0] - kC[0], y = p[1] - kC[1], z = p[2] - kC[2];
        double x1 = ca * x - sa * y, y1 = sa * x + ca * y;        /* about x2 */
        double y2 = cb * y1 - sb * z, z2 = sb * y1 + cb * z;      /* about x0 */
        p[0] = x1 + kC[0], p[1] = y2 + kC[1], p[2] = z2 + kC[2];
    }
    uf_error err = {0};
    geo_mesh_init(wrap);
    CHECK_OK(geo_mesh_copy(wrap, ref, &err), &err);
    double plane = kC[2] + hz;
    for (int i = 0; i < ref->nv; i++) {
        double *z = ref->V + 3 * i + 2, *zw = wrap->V + 3 * i + 2;
        if (*z > plane) *z = 2 * plane - *z, *zw = plane;
    }
}

static void nearest_brute(const geo_mesh *a, const geo_mesh *ref, double *d) {
    for (int i = 0; i < a->nv; i++) {
        double best = INFINITY;
        for (int j = 0; j < ref->nv; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++) s += (a->V[3 * i + k] - ref->V[3 * j + k]) * (a->V[3 * i + k] - ref->V[3 * j + k]);
            best = fmin(best, s);
        }
        d[i] = sqrt(best);
    }
}

static void detector_should_punch_out_the_membrane_and_repair_a_sphere(void) {
    const double R = 20, hz = 12;
    geo_mesh ref, wrap, out;
    dented_pair(R, hz, &ref, &wrap);
    geo_mesh_init(&out);
    double *d = malloc(sizeof *d * wrap.nv);
    uint8_t *flag = malloc(wrap.nv);
    nearest_brute(&wrap, &ref, d);
    geo_punchout_opts p = geo_punchout_opts_default();
    geo_punchout_stats st;
    uf_error err = {0};
    CHECK_OK(geo_punchout_detect(&wrap, d, &p, flag, &st, &err), &err);
    CHECK(st.n_flagged > 50);
    int far_flagged = 0, deep_unflagged = 0, deep = 0;
    for (int i = 0; i < wrap.nv; i++) {
        double z = wrap.V[3 * i + 2] - kC[2];
        far_flagged += flag[i] && z < hz - 8; /* well below the membrane's rim */
        deep += d[i] > st.dist_threshold + 0.5; /* the membrane's middle */
        deep_unflagged += !flag[i] && d[i] > st.dist_threshold + 0.5;
    }
    CHECK_INT(far_flagged, 0);
    CHECK(deep > 50);
    CHECK(deep_unflagged <= deep / 20); /* near the fold an 11-ring sees H > 0.01: protected */
    geo_repair_stats rs;
    CHECK_OK(geo_punchout_repair(&wrap, flag, &out, &rs, &err), &err);
    CHECK(rs.faces_removed > 100);
    CHECK(rs.holes_patched >= 1);
    check_closed_sphere(&out);
    double zmax = -INFINITY;
    for (int i = 0; i < out.nv; i++) zmax = fmax(zmax, out.V[3 * i + 2] - kC[2]);
    CHECK(zmax <= hz + 1e-9);
    /* flipped faces: the orientation rule keeps the same protection, so the same flags */
    uint8_t *flag2 = malloc(wrap.nv);
    reverse_faces(&wrap);
    CHECK_OK(geo_punchout_detect(&wrap, d, &p, flag2, NULL, &err), &err);
    CHECK(memcmp(flag, flag2, wrap.nv) == 0);
    /* maxsize: the membrane's voxel region is larger than 20 voxels, so nothing is left */
    p.maxsize = 20;
    CHECK_OK(geo_punchout_detect(&wrap, d, &p, flag2, &st, &err), &err);
    CHECK_INT(st.n_flagged, 0);
    free(flag2);
    free(d), free(flag);
    geo_mesh_free(&ref), geo_mesh_free(&wrap), geo_mesh_free(&out);
}

/* step 7 as the spec lists it, in numpy/scipy/skimage, on random flagged clusters */
static void voxel_cleanup_should_equal_scipy_and_skimage(void) {
    if (!pycheck_available("punch-out voxels")) return;
    enum { N = 4000 };
    static double V[3 * N];
    static uint8_t flag[N], got[N], got_max[N], want[N], want_max[N];
    pyc_rng r = {12345};
    double c[6][4];
    for (int k = 0; k < 6; k++) {
        for (int d = 0; d < 3; d++) c[k][d] = 5 + 30 * pyc_uniform(&r);
        c[k][3] = 1.5 + 4 * pyc_uniform(&r);
    }
    for (int i = 0; i < N; i++) {
        for (int d = 0; d < 3; d++) V[3 * i + d] = -0.9 + 41 * pyc_uniform(&r);
        flag[i] = pyc_uniform(&r) < 0.01; /* isolated flags: small objects */
        for (int k = 0; k < 6; k++) {
            double s = 0;
            for (int d = 0; d < 3; d++) s += (V[3 * i + d] - c[k][d]) * (V[3 * i + d] - c[k][d]);
            flag[i] |= sqrt(s) < c[k][3];
        }
    }
    geo_punchout_opts p = geo_punchout_opts_default();
    uf_error err = {0};
    memcpy(got, flag, N);
    CHECK_OK(geo_punchout_voxels(V, N, &p, got, &err), &err);
    p.maxsize = 120;
    memcpy(got_max, flag, N);
    CHECK_OK(geo_punchout_voxels(V, N, &p, got_max, &err), &err);
    char *dir = pycheck_dir();
    CHECK_INT(pycheck_write(dir, "V.f64", V, sizeof V), 0);
    CHECK_INT(pycheck_write(dir, "flag.u8", flag, N), 0);
    const char *script =
        "import skimage.measure as meas\n"
        "V = np.fromfile('V.f64').reshape(-1, 3); fl = np.fromfile('flag.u8', dtype=np.uint8) > 0\n"
        "pad = 9; shape = V.max(axis=0).astype(np.int32) + 2 * pad\n"
        "vox = np.zeros(shape, dtype=bool); iv = V[fl].astype(np.int32) + pad\n"
        "vox[iv[:, 0], iv[:, 1], iv[:, 2]] = 1\n"
        "b = morph.ball(1)\n"
        "vox = ndi.binary_closing(vox, structure=b, iterations=1)\n"
        "vox = ndi.binary_fill_holes(vox)\n"
        "vox = ndi.binary_dilation(vox, structure=b, iterations=3)\n"
        "vox = ndi.binary_erosion(vox, structure=b, iterations=1)\n"
        "vox = morph.remove_small_objects(vox, min_size=10)\n"
        "ia = V.astype(np.int32) + pad\n"
        "vox[ia[:, 0], ia[:, 1], ia[:, 2]].astype(np.uint8).tofile('out.u8')\n"
        "lab = meas.label(vox); size = np.bincount(lab.ravel()); big = size > 120; big[0] = False\n"
        "vox2 = vox & ~big[lab]\n"
        "vox2[ia[:, 0], ia[:, 1], ia[:, 2]].astype(np.uint8).tofile('out_max.u8')\n";
    CHECK_INT(pycheck_run(dir, script), 0);
    CHECK_INT(pycheck_read(dir, "out.u8", want, N), 0);
    CHECK_INT(pycheck_read(dir, "out_max.u8", want_max, N), 0);
    int n = 0, nm = 0, diff = 0, diffm = 0;
    for (int i = 0; i < N; i++) n += want[i], nm += want_max[i], diff += got[i] != want[i], diffm += got_max[i] != want_max[i];
    CHECK(n > 100);
    CHECK(nm < n && nm > 0); /* some regions were over 120 voxels, some not */
    CHECK_INT(diff, 0);
    CHECK_INT(diffm, 0);
    pycheck_done(dir);
}

static void convex_vertices_should_be_protected_from_the_distance_rule(void) {
    geo_mesh m;
    sphere(4, 20, &m);
    double *d = malloc(sizeof *d * m.nv);
    uint8_t *flag = malloc(m.nv);
    for (int i = 0; i < m.nv; i++) d[i] = m.V[3 * i + 2] > kC[2] + 10 ? 50 : 0; /* far: a cap */
    geo_punchout_opts p = geo_punchout_opts_default();
    geo_punchout_stats st;
    uf_error err = {0};
    for (int flip = 0; flip < 2; flip++) {
        CHECK_OK(geo_punchout_detect(&m, d, &p, flag, &st, &err), &err);
        CHECK_INT(st.n_protected, m.nv); /* H = 1/20 > 0.01 everywhere, either orientation */
        CHECK_INT(st.n_flagged, 0);
        reverse_faces(&m);
    }
    free(d), free(flag);
    geo_mesh_free(&m);
}

static void empty_mesh_should_be_an_error(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    geo_punchout_opts p = geo_punchout_opts_default();
    uint8_t flag[1];
    double d[1] = {0};
    uf_error err = {0};
    CHECK(geo_punchout_detect(&m, d, &p, flag, NULL, &err) == UF_EINVAL);
    CHECK(strstr(err.msg, "empty") != NULL);
}

int main(void) {
    UF_RUN(sphere_curvatures_should_be_one_over_r_and_follow_the_orientation);
    UF_RUN(mean_of_principal_curvatures_should_match_the_cmcf_quadric_fit);
    UF_RUN(cylinder_curvatures_should_be_one_over_r_and_zero);
    UF_RUN(curvatures_should_not_depend_on_the_thread_count);
    UF_RUN(small_rings_should_get_zero_curvature);
    UF_RUN(triangle_quality_should_be_twice_inradius_over_circumradius);
    UF_RUN(fan_patch_should_close_k_holes_with_the_surface_orientation);
    UF_RUN(fan_patch_should_split_holes_at_a_pinched_vertex);
    UF_RUN(clean_loops_should_drop_the_faces_of_a_partial_bowtie_walk);
    UF_RUN(voxel_cleanup_should_equal_scipy_and_skimage);
    UF_RUN(detector_should_punch_out_the_membrane_and_repair_a_sphere);
    UF_RUN(convex_vertices_should_be_protected_from_the_distance_rule);
    UF_RUN(empty_mesh_should_be_an_error);
    return uf_test_done();
}
