/* tests/stages/remove_nonshrinkwrap_triangles_test.c: the stage punches a membrane that
 * spans a dent of the reference out of a sphere wrap and returns a closed, outward,
 * genus-0 surface below the membrane; a wrap already on its reference keeps every face;
 * empty inputs are clear errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "tests/core/icosphere.h"
#include "tests/core/mesh_checks.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_wrap[4096], g_ref[4096], g_sphere[4096], g_empty[4096];
static const double kC[3] = {40, 41, 42}, kR = 20, kH = 12;

static void write(const char *path, const geo_mesh *m) {
    uf_error err = {0};
    CHECK_OK(geo_mesh_write_ply(path, m, &err), &err);
}

/* the reference: a turned sphere with the cap above z = c + kH mirrored below the plane;
 * the wrap: the same sphere with the cap flattened onto the plane */
static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_wrap, sizeof g_wrap, "%s/wrap.ply", dir);
    snprintf(g_ref, sizeof g_ref, "%s/ref.ply", dir);
    snprintf(g_sphere, sizeof g_sphere, "%s/sphere.ply", dir);
    snprintf(g_empty, sizeof g_empty, "%s/empty.ply", dir);
    free(dir);
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(4, kR, kC, &m.V, &m.nv, &m.F, &m.nf);
    double ca = cos(0.3), sa = sin(0.3), cb = cos(0.7), sb = sin(0.7);
    for (int i = 0; i < m.nv; i++) {
        double *p = m.V + 3 * i, x = p[0] - kC[0], y = p[1] - kC[1], z = p[2] - kC[2];
        double x1 = ca * x - sa * y, y1 = sa * x + ca * y, y2 = cb * y1 - sb * z, z2 = sb * y1 + cb * z;
        p[0] = x1 + kC[0], p[1] = y2 + kC[1], p[2] = z2 + kC[2];
    }
    write(g_sphere, &m);
    double *z0 = malloc(sizeof *z0 * m.nv), plane = kC[2] + kH;
    for (int i = 0; i < m.nv; i++) z0[i] = m.V[3 * i + 2];
    for (int i = 0; i < m.nv; i++)
        if (z0[i] > plane) m.V[3 * i + 2] = plane;
    write(g_wrap, &m);
    for (int i = 0; i < m.nv; i++)
        if (z0[i] > plane) m.V[3 * i + 2] = 2 * plane - z0[i];
    write(g_ref, &m);
    free(z0);
    geo_mesh_free(&m);
    write(g_empty, &m);
}

static int run(const char *wrap, const char *ref, geo_mesh *out, uf_harness *h) {
    const char *in[] = {"mesh_in", wrap, "mesh_ref", ref, NULL};
    uf_harness_run(h, "remove_nonshrinkwrap_triangles", "{}", in);
    geo_mesh_init(out);
    if (h->rc == 0) uf_harness_read_mesh(h, "mesh", out);
    return h->rc;
}

static void membrane_over_a_dent_should_be_punched_out_and_patched(void) {
    geo_mesh out;
    uf_harness h;
    CHECK_OK(run(g_wrap, g_ref, &out, &h), &h.err);
    check_closed_mesh(&out, 2, 1);
    CHECK(uf_harness_metric(&h, "n_flagged") > 50);
    CHECK(uf_harness_metric(&h, "faces_removed") > 100);
    CHECK(uf_harness_metric(&h, "holes_patched") >= 1);
    CHECK_NEAR(uf_harness_metric(&h, "euler_number"), 2, 0);
    CHECK_NEAR(uf_harness_metric(&h, "n_vertices"), out.nv, 0);
    double zmax = -INFINITY;
    for (int i = 0; i < out.nv; i++) zmax = fmax(zmax, out.V[3 * i + 2] - kC[2]);
    CHECK(zmax <= kH + 1e-9);
    geo_mesh_free(&out);
    uf_harness_free(&h);
}

static void wrap_on_its_reference_should_keep_every_face(void) {
    geo_mesh in, out;
    geo_mesh_init(&in);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(g_sphere, &in, &err), &err);
    uf_harness h;
    CHECK_OK(run(g_sphere, g_sphere, &out, &h), &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "n_flagged"), 0, 0);
    CHECK_NEAR(uf_harness_metric(&h, "holes_patched"), 0, 0);
    CHECK_INT(out.nf, in.nf);
    check_closed_mesh(&out, 2, 1);
    geo_mesh_free(&in);
    geo_mesh_free(&out);
    uf_harness_free(&h);
}

/* nearest_k = 7: a vertex's distance is the mean over its 7 nearest reference vertices, so on
 * the wrap's own reference the threshold is max(max_dist_cutoff, mean + 2·std) of those
 * means (brute force here); more neighbours than the reference has is an error naming it. */
static void nearest_k_should_average_over_the_k_nearest_reference_vertices(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err = {0};
    CHECK_OK(geo_mesh_read_ply(g_sphere, &m, &err), &err);
    double *d = malloc(sizeof *d * m.nv), best[7], s = 0, s2 = 0;
    for (int i = 0; i < m.nv; i++) {
        for (int k = 0; k < 7; k++) best[k] = INFINITY;
        for (int j = 0; j < m.nv; j++) {
            double dx = m.V[3 * i] - m.V[3 * j], dy = m.V[3 * i + 1] - m.V[3 * j + 1], dz = m.V[3 * i + 2] - m.V[3 * j + 2];
            double q = sqrt(dx * dx + dy * dy + dz * dz);
            for (int k = 0; k < 7; k++)
                if (q < best[k]) { for (int l = 6; l > k; l--) best[l] = best[l - 1]; best[k] = q; break; }
        }
        d[i] = 0;
        for (int k = 0; k < 7; k++) d[i] += best[k] / 7;
        s += d[i];
    }
    double mean = s / m.nv;
    for (int i = 0; i < m.nv; i++) s2 += (d[i] - mean) * (d[i] - mean);
    double want = fmax(1.25, mean + 2 * sqrt(s2 / m.nv));
    uf_harness h;
    const char *in[] = {"mesh_in", g_sphere, "mesh_ref", g_sphere, NULL};
    uf_harness_run(&h, "remove_nonshrinkwrap_triangles", "{\"nearest_k\": 7}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK(want > 1.25); /* the neighbours' spacing, not the cutoff, sets it */
    CHECK_NEAR(uf_harness_metric(&h, "dist_threshold"), want, 1e-9 * want);
    uf_harness_free(&h);
    geo_mesh small; /* an icosahedron: 12 vertices */
    geo_mesh_init(&small);
    make_icosphere(0, kR, kC, &small.V, &small.nv, &small.F, &small.nf);
    char small_path[4200];
    snprintf(small_path, sizeof small_path, "%s.ico.ply", g_sphere);
    write(small_path, &small);
    geo_mesh_free(&small);
    const char *in2[] = {"mesh_in", g_wrap, "mesh_ref", small_path, NULL};
    uf_harness_run(&h, "remove_nonshrinkwrap_triangles", "{\"nearest_k\": 13}", in2);
    CHECK(h.rc == UF_EINVAL && strstr(h.err.msg, "nearest_k (13) is larger than mesh_ref's 12 vertices") != NULL);
    uf_harness_free(&h);
    free(d);
    geo_mesh_free(&m);
}

static void empty_inputs_should_be_clear_errors(void) {
    geo_mesh out;
    uf_harness h;
    CHECK(run(g_empty, g_ref, &out, &h) == UF_EINVAL);
    CHECK(strstr(h.err.msg, "mesh_in is empty") != NULL);
    uf_harness_free(&h);
    CHECK(run(g_wrap, g_empty, &out, &h) == UF_EINVAL);
    CHECK(strstr(h.err.msg, "mesh_ref has no vertices") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(membrane_over_a_dent_should_be_punched_out_and_patched);
    UF_RUN(wrap_on_its_reference_should_keep_every_face);
    UF_RUN(nearest_k_should_average_over_the_k_nearest_reference_vertices);
    UF_RUN(empty_inputs_should_be_clear_errors);
    return uf_test_done();
}
