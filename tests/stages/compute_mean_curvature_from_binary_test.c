/* tests/stages/compute_mean_curvature_from_binary_test.c: H at vertices of a voxelised sphere,
 * the invert_H sign, the optional volumes, and 0 outside the grid. */
#include <math.h>
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "stages/core/isosurface/voxelize.h"
#include "tests/core/icosphere.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_mesh[4096], g_binary[4096];
static const double kR = 20;

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_mesh, sizeof g_mesh, "%s/sphere.ply", dir);
    snprintf(g_binary, sizeof g_binary, "%s/binary.tif", dir);
    free(dir);
    const double c[3] = {45, 47, 49};
    geo_mesh m;
    geo_mesh_init(&m);
    make_icosphere(4, kR, c, &m.V, &m.nv, &m.F, &m.nf);
    /* one vertex far outside the grid: H must be 0 there (fill_value 0) */
    m.V[0] = -5;
    geo_voxelize_opts o = geo_voxelize_opts_default();
    o.pad = 25; o.dilate_ksize = 2; o.erode_ksize = 2;
    geo_volume b;
    geo_volume_init(&b);
    uint8_t *data = NULL;
    uf_error err = {0};
    m.V[0] = c[0] - kR; /* keep the voxelisation on the true sphere */
    CHECK_OK(geo_voxelize_mesh(m.V, m.nv, m.F, m.nf, &o, &data, b.dims, NULL, &err), &err);
    b.data = data;
    b.dtype = GEO_U8;
    CHECK_OK(geo_volume_write_tiff(g_binary, &b, &err), &err);
    m.V[0] = -5;
    CHECK_OK(geo_mesh_write_ply(g_mesh, &m, &err), &err);
    geo_volume_free(&b);
    geo_mesh_free(&m);
}

static void sphere_should_have_H_one_over_R_and_invert_should_negate(void) {
    const char *in[] = {"mesh", g_mesh, "binary", g_binary, NULL};
    uf_harness a, b;
    uf_harness_run(&a, "compute_mean_curvature_from_binary",
                   "{\"smooth_gradient\": 3, \"eps\": 1e-12, \"invert_H\": false, \"return_H_img\": false}", in);
    uf_harness_run(&b, "compute_mean_curvature_from_binary", "{\"invert_H\": true, \"return_H_img\": false}", in);
    CHECK_OK(a.rc, &a.err);
    CHECK_OK(b.rc, &b.err);
    geo_mesh ma, mb;
    uf_harness_read_mesh(&a, "mesh", &ma);
    uf_harness_read_mesh(&b, "mesh", &mb);
    const double *ha = geo_mesh_scalar(&ma, "H"), *hb = geo_mesh_scalar(&mb, "H");
    CHECK(ha && hb);
    if (ha && hb) {
        double mean = 0;
        for (int i = 1; i < ma.nv; i++) mean += ha[i] / (ma.nv - 1);
        CHECK_NEAR(mean * kR, 1, 0.03);
        CHECK(ha[0] == 0); /* outside the grid */
        int same = 1;
        for (int i = 0; i < ma.nv; i++) same &= hb[i] == -ha[i];
        CHECK(same);
    }
    geo_record *r = uf_harness_read_record(&a, "surf_H");
    const geo_field *f = r ? geo_record_get(r, "surf_H") : NULL;
    CHECK(f && f->dims[0] == 1 && (int)f->dims[1] == ma.nv);
    CHECK(uf_harness_output(&a, "H_img") == NULL);
    geo_record_free(r);
    geo_mesh_free(&ma);
    geo_mesh_free(&mb);
    uf_harness_free(&a);
    uf_harness_free(&b);
}

static void return_H_img_should_write_the_volumes(void) {
    const char *in[] = {"mesh", g_mesh, "binary", g_binary, NULL};
    uf_harness h;
    uf_harness_run(&h, "compute_mean_curvature_from_binary", "{\"invert_H\": false}", in);
    CHECK_OK(h.rc, &h.err);
    geo_volume H, sdf;
    uf_harness_read_volume(&h, "H_img", &H);
    uf_harness_read_volume(&h, "sdf", &sdf);
    CHECK(H.dtype == GEO_F64 && sdf.dtype == GEO_F64);
    /* the centre is inside: sdf > 0 there; a corner is outside: sdf < 0 */
    if (sdf.data) {
        const double *s = sdf.data;
        size_t n1 = sdf.dims[1], n2 = sdf.dims[2];
        CHECK(s[(45 * n1 + 47) * n2 + 49] > 0);
        CHECK(s[0] < 0);
    }
    geo_record *r = uf_harness_read_record(&h, "normals");
    const geo_field *f = r ? geo_record_get(r, "normals") : NULL;
    CHECK(f && f->rank == 4 && f->dims[0] == 3 && f->dims[1] == H.dims[0] && f->dims[3] == H.dims[2]);
    geo_record_free(r);
    geo_volume_free(&H);
    geo_volume_free(&sdf);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(sphere_should_have_H_one_over_R_and_invert_should_negate);
    UF_RUN(return_H_img_should_write_the_volumes);
    return uf_test_done();
}
