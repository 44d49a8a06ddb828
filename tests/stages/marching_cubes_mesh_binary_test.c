/* tests/stages/marching_cubes_mesh_binary_test.c: marching cubes + remesh on balls, a torus
 * and the synthetic cell with a handle — watertight, manifold, outward, the expected Euler
 * number, min_mesh_size met — plus the spec's ball numbers, both remesh methods' meaning of
 * remesh_samples, component filtering, the border closing and errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/core/remesh/surface_remesh.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static const char *const kNone[] = {NULL};
static char g_ball[4096], g_torus[4096], g_two[4096], g_cut[4096], g_empty[4096];

typedef double (*shape_fn)(double, double, double);

static double ball(double x, double y, double z) {
    return sqrt((x - 20.3) * (x - 20.3) + (y - 19.7) * (y - 19.7) + (z - 20.1) * (z - 20.1)) - 10;
}
static double torus(double x, double y, double z) {
    double q = sqrt((x - 24) * (x - 24) + (y - 24) * (y - 24)) - 12;
    return sqrt(q * q + (z - 15) * (z - 15)) - 5;
}
static double two_balls(double x, double y, double z) {
    double a = sqrt((x - 12) * (x - 12) + (y - 12) * (y - 12) + (z - 12) * (z - 12)) - 7;
    double b = sqrt((x - 30) * (x - 30) + (y - 12) * (y - 12) + (z - 12) * (z - 12)) - 5;
    return fmin(a, b);
}
static double cut_ball(double x, double y, double z) { /* reaches the x0 = 0 face */
    return sqrt((x - 2) * (x - 2) + (y - 15) * (y - 15) + (z - 15) * (z - 15)) - 9;
}
static double nothing(double x, double y, double z) { (void)x; (void)y; (void)z; return 1; }

static void write_shape(const char *path, size_t n0, size_t n1, size_t n2, shape_fn f) {
    geo_volume v;
    geo_volume_init(&v);
    uf_error err = {0};
    CHECK_OK(geo_volume_alloc(&v, n0, n1, n2, GEO_U8, &err), &err);
    uint8_t *d = v.data;
    for (size_t i = 0; i < n0; i++)
        for (size_t j = 0; j < n1; j++)
            for (size_t k = 0; k < n2; k++) d[(i * n1 + j) * n2 + k] = f((double)i, (double)j, (double)k) <= 0;
    CHECK_OK(geo_volume_write_tiff(path, &v, &err), &err);
    geo_volume_free(&v);
}

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_ball, sizeof g_ball, "%s/ball.tif", dir);
    snprintf(g_torus, sizeof g_torus, "%s/torus.tif", dir);
    snprintf(g_two, sizeof g_two, "%s/two.tif", dir);
    snprintf(g_cut, sizeof g_cut, "%s/cut.tif", dir);
    snprintf(g_empty, sizeof g_empty, "%s/empty.tif", dir);
    free(dir);
    write_shape(g_ball, 40, 40, 40, ball);
    write_shape(g_torus, 48, 48, 30, torus);
    write_shape(g_two, 44, 24, 24, two_balls);
    write_shape(g_cut, 24, 30, 30, cut_ball);
    write_shape(g_empty, 8, 8, 8, nothing);
}

/* Runs the stage on `binary` and reads its mesh into m; returns the harness status. */
static int run(const char *binary, const char *params, geo_mesh *m, uf_harness *h) {
    const char *in[] = {"binary", binary, NULL};
    uf_harness_run(h, "marching_cubes_mesh_binary", params, in);
    geo_mesh_init(m);
    if (h->rc == 0) uf_harness_read_mesh(h, "mesh", m);
    return h->rc;
}

/* Closed, manifold (every edge in two faces, consistently wound), outward, Euler chi. */
static void check_surface(const geo_mesh *m, long long chi) {
    geo_edge_stats s;
    long long e = 0;
    uf_error err = {0};
    CHECK(m->nf > 0);
    CHECK_OK(geo_edge_stats_compute(m->F, m->nf, &s, &err), &err);
    CHECK(s.watertight);
    CHECK(s.winding_consistent);
    CHECK_OK(geo_euler_number(m->F, m->nf, m->nv, &e, &err), &err);
    CHECK_INT(e, chi);
    CHECK(geo_signed_volume(m->V, m->F, m->nf) > 0);
}

static void ball_should_give_the_spec_marching_cubes_numbers(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_ball, "{\"min_mesh_size\": null}", &m, &h), &h.err);
    check_surface(&m, 2);
    CHECK_INT(m.nv, 1868);
    CHECK_INT(m.nf, 3732);
    CHECK_NEAR(geo_signed_volume(m.V, m.F, m.nf), 4038.75, 1.0); /* flipped outward by validate */
    /* skimage gives 0.9545; our Lewiner tilings pick other diagonals in some cubes
     * (marching_cubes.h), same vertices, slightly shorter edges */
    CHECK_NEAR(geo_avg_edge_length(m.V, m.F, m.nf), 0.9545, 0.015);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void cgal_remesh_should_divide_the_edge_and_upsample_to_min_mesh_size(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_ball, "{\"remesh\": true, \"remesh_method\": \"CGAL\", \"remesh_samples\": 0.25, "
                         "\"predecimate\": false, \"min_mesh_size\": 2000}", &m, &h), &h.err);
    check_surface(&m, 2);
    CHECK(m.nv >= 2000);
    /* the remesh had ≈ 1868/16..1868/19 vertices (L ≈ 3.8 voxels); r inplane rounds of a
     * closed genus-0 mesh give 4^r V0 − 2(4^r − 1) vertices, and r is the first that
     * reaches 2000 */
    int rounds = (int)uf_harness_metric(&h, "upsample_rounds"), p = 1 << (2 * rounds);
    CHECK(rounds >= 1);
    int v0 = (m.nv + 2 * (p - 1)) / p;
    CHECK_INT(p * v0 - 2 * (p - 1), m.nv);
    CHECK((p / 4) * v0 - 2 * (p / 4 - 1) < 2000);
    CHECK(v0 > 1868 / 24 && v0 < 1868 / 12);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void torus_should_keep_genus_one_through_the_remesh(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_torus, "{\"remesh\": true, \"remesh_method\": \"CGAL\", \"remesh_samples\": 0.5, "
                          "\"min_mesh_size\": 3000}", &m, &h), &h.err);
    check_surface(&m, 0);
    CHECK(m.nv >= 3000);
    /* vertices stay near the torus surface (projection onto the marching-cubes surface) */
    double worst = 0;
    for (int i = 0; i < m.nv; i++) worst = fmax(worst, fabs(torus(m.V[3 * i], m.V[3 * i + 1], m.V[3 * i + 2])));
    CHECK(worst < 1.0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void synthetic_cell_with_a_handle_should_give_euler_zero(void) {
    uf_harness c;
    uf_harness_run(&c, "synthetic_cell",
                   "{\"body_radii\": [16, 14, 13], \"n_blebs\": 4, \"bleb_radius\": [3, 5], \"n_handles\": 1, "
                   "\"handle_radius\": 4, \"padding\": 6, \"seed\": 3}", kNone);
    CHECK_OK(c.rc, &c.err);
    if (c.rc) {
        uf_harness_free(&c);
        return;
    }
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(uf_harness_output(&c, "binary"), "{\"remesh\": true, \"remesh_method\": \"CGAL\", \"remesh_samples\": 0.5, "
                                                   "\"min_mesh_size\": 4000}", &m, &h), &h.err);
    if (h.rc == 0) {
        check_surface(&m, 0);
        CHECK(m.nv >= 4000);
    }
    geo_mesh_free(&m);
    uf_harness_free(&h);
    uf_harness_free(&c);
}

static void pyacvd_should_keep_about_remesh_samples_squared_of_the_vertices(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_ball, "{\"remesh\": true, \"remesh_method\": \"pyacvd\", \"remesh_samples\": 0.5, "
                         "\"predecimate\": false, \"min_mesh_size\": null}", &m, &h), &h.err);
    check_surface(&m, 2);
    CHECK(m.nv > 0.2 * 1868 && m.nv <= 0.25 * 1868 + 1);
    geo_mesh_free(&m);
    uf_harness_free(&h); /* the harness is reused below */
    CHECK_OK(run(g_ball, "{\"remesh\": true, \"remesh_samples\": 0.5, \"predecimate\": true, \"min_mesh_size\": 600, "
                         "\"upsamplemethod\": \"loop\"}", &m, &h), &h.err);
    check_surface(&m, 2);
    CHECK(m.nv >= 600);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void components_should_be_filtered_as_asked(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_two, "{\"min_mesh_size\": null}", &m, &h), &h.err);
    check_surface(&m, 2); /* the larger ball only */
    geo_mesh_free(&m);
    uf_harness_free(&h); /* the harness is reused below */
    CHECK_OK(run(g_two, "{\"min_mesh_size\": null, \"keep_largest_only\": false}", &m, &h), &h.err);
    check_surface(&m, 4);
    geo_mesh_free(&m);
    uf_harness_free(&h); /* the harness is reused below */
    /* min_mesh_size met by the largest component: returned as it is, both balls */
    CHECK_OK(run(g_two, "{\"min_mesh_size\": 100, \"keep_largest_only\": false, \"upsamplemethod\": \"barycenter\"}", &m, &h),
             &h.err);
    check_surface(&m, 4);
    CHECK_INT(uf_harness_metric(&h, "upsample_rounds"), 0);
    geo_mesh_free(&m);
    uf_harness_free(&h); /* the harness is reused below */
    /* not met: the largest only, subdivided (barycenter: V + F per round) */
    CHECK_OK(run(g_two, "{\"min_mesh_size\": 5000, \"keep_largest_only\": false, \"upsamplemethod\": \"barycenter\"}", &m, &h),
             &h.err);
    check_surface(&m, 2);
    CHECK(m.nv >= 5000);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void object_at_the_border_should_be_closed_unless_asked_not_to(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_OK(run(g_cut, "{\"min_mesh_size\": null, \"remesh\": true, \"remesh_method\": \"CGAL\"}", &m, &h), &h.err);
    check_surface(&m, 2);
    double lo = 1e9;
    for (int i = 0; i < m.nv; i++) lo = fmin(lo, m.V[3 * i]);
    CHECK(lo >= -1.0 && lo < 0.5); /* closed just outside the first voxel layer */
    geo_mesh_free(&m);
    uf_harness_free(&h); /* the harness is reused below */
    CHECK_OK(run(g_cut, "{\"min_mesh_size\": null, \"close_at_border\": false}", &m, &h), &h.err);
    geo_edge_stats s;
    uf_error err = {0};
    CHECK_OK(geo_edge_stats_compute(m.F, m.nf, &s, &err), &err);
    CHECK(!s.watertight);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

/* Random 0/1 volumes (noisy, many components, voxels touching along edges only, zero-area
 * marching-cubes triangles, sheets touching at points): every output is closed, manifold
 * (CGAL's halfedge builder accepts it for the remesh) and outward. */
static void random_binaries_should_give_closed_manifold_outward_surfaces(void) {
    const char *const params[] = {
        "{\"presmooth\": null, \"min_mesh_size\": null}",
        "{\"presmooth\": null, \"min_mesh_size\": null, \"remesh\": true, \"remesh_method\": \"CGAL\"}",
        "{\"presmooth\": 0.7, \"min_mesh_size\": null, \"remesh\": true, \"remesh_method\": \"CGAL\", \"keep_largest_only\": false}",
        "{\"presmooth\": 1.0, \"min_mesh_size\": 500, \"remesh\": true, \"remesh_method\": \"pyacvd\"}",
    };
    char *dir = uf_test_tmpdir();
    char path[4096];
    snprintf(path, sizeof path, "%s/random.tif", dir);
    free(dir);
    uint64_t st = 99;
    for (int trial = 0; trial < 8; trial++) {
        geo_volume v;
        geo_volume_init(&v);
        uf_error err = {0};
        CHECK_OK(geo_volume_alloc(&v, 14, 15, 16, GEO_U8, &err), &err);
        uint8_t *d = v.data;
        double p = 0.35 + 0.05 * (trial % 4);
        for (size_t i = 0; i < 14 * 15 * 16; i++) {
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            d[i] = (double)(st >> 11) * 0x1.0p-53 < p;
        }
        CHECK_OK(geo_volume_write_tiff(path, &v, &err), &err);
        geo_volume_free(&v);
        geo_mesh m;
        uf_harness h;
        if (run(path, params[trial % 4], &m, &h) == 0) {
            geo_edge_stats s;
            CHECK_OK(geo_edge_stats_compute(m.F, m.nf, &s, &err), &err);
            /* ACVD's dual mesh (pyacvd) can leave holes where several clusters meet irregularly
             * (as the reference's, spec step1b §4.7); on this noise it is only held to a
             * consistent, outward winding */
            int acvd = strstr(params[trial % 4], "pyacvd") != NULL;
            if (!(m.nf > 0 && (s.watertight || acvd) && s.winding_consistent && geo_signed_volume(m.V, m.F, m.nf) > 0))
                uf_test_fail_(__FILE__, __LINE__, "trial %d (%s): nf %d watertight %d winding %d volume %g", trial,
                              params[trial % 4], m.nf, s.watertight, s.winding_consistent,
                              geo_signed_volume(m.V, m.F, m.nf));
        } else {
            uf_test_fail_(__FILE__, __LINE__, "trial %d (%s): %s", trial, params[trial % 4], h.err.msg);
        }
        geo_mesh_free(&m);
        uf_harness_free(&h);
    }
}

static void bad_levels_and_empty_volumes_should_be_errors(void) {
    geo_mesh m;
    uf_harness h;
    CHECK_INT(run(g_ball, "{\"contourlevel\": 2}", &m, &h), UF_EINVAL);
    CHECK(strstr(h.err.msg, "contourlevel") != NULL);
    uf_harness_free(&h);
    CHECK_INT(run(g_empty, "{}", &m, &h), UF_EINVAL);
    uf_harness_free(&h);
    CHECK_INT(run(g_empty, "{\"presmooth\": null}", &m, &h), UF_EINVAL);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(ball_should_give_the_spec_marching_cubes_numbers);
    UF_RUN(cgal_remesh_should_divide_the_edge_and_upsample_to_min_mesh_size);
    UF_RUN(torus_should_keep_genus_one_through_the_remesh);
    UF_RUN(synthetic_cell_with_a_handle_should_give_euler_zero);
    UF_RUN(pyacvd_should_keep_about_remesh_samples_squared_of_the_vertices);
    UF_RUN(components_should_be_filtered_as_asked);
    UF_RUN(object_at_the_border_should_be_closed_unless_asked_not_to);
    UF_RUN(random_binaries_should_give_closed_manifold_outward_surfaces);
    UF_RUN(bad_levels_and_empty_volumes_should_be_errors);
    return uf_test_done();
}
