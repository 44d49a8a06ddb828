/* tests/e2e/oracle_step0_test.c: Step 0 against u-Unwrap3D's own outputs (shared/reference/
 * oracle/): read_mesh(keep_largest_only) → voxelize_image_mesh_pts(pad 25, dilate 2, erode 2) →
 * compute_mean_curvature_from_binary(smooth_gradient 3, invert_H false), on the two public
 * meshes.  The oracle stores the binary as numpy.packbits of mesh_S_binary (the seed's
 * transposed (2,1,0) array, C order) and surf_H per vertex. */
#include <math.h>
#include <stdlib.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static void compare(const char *name) {
    char obj[4096], bin[4096], hmat[4096], vmat[4096];
    const char *sh = uf_test_shared_dir();
    snprintf(obj, sizeof obj, "%s/reference/oracle/%s/%s.obj", sh, name, name);
    snprintf(bin, sizeof bin, "%s/reference/oracle/%s/step0_mesh_S_binary.mat", sh, name);
    snprintf(hmat, sizeof hmat, "%s/reference/oracle/%s/step0_surf_H.mat", sh, name);
    snprintf(vmat, sizeof vmat, "%s/reference/oracle/%s/step0_input_mesh.mat", sh, name);
    uf_error err = {0};
    geo_record *ob = geo_record_read_mat(bin, &err), *oh = geo_record_read_mat(hmat, &err),
               *ov = geo_record_read_mat(vmat, &err);
    if (!ob || !oh || !ov) {
        uf_test_skip("oracle files not found (shared/reference/oracle)");
        geo_record_free(ob); geo_record_free(oh); geo_record_free(ov);
        return;
    }
    char params[4200];
    snprintf(params, sizeof params, "{\"meshfile\": \"%s\", \"keep_largest_only\": true}", obj);
    uf_harness rm, vx, cu;
    uf_harness_run(&rm, "read_mesh", params, NULL);
    CHECK_OK(rm.rc, &rm.err);
    const char *in_vx[] = {"mesh", uf_harness_output(&rm, "mesh"), NULL};
    uf_harness_run(&vx, "voxelize_image_mesh_pts", "{\"pad\": 25, \"dilate_ksize\": 2, \"erode_ksize\": 2}", in_vx);
    CHECK_OK(vx.rc, &vx.err);
    const char *in_cu[] = {"mesh", uf_harness_output(&rm, "mesh"), "binary", uf_harness_output(&vx, "binary"), NULL};
    uf_harness_run(&cu, "compute_mean_curvature_from_binary",
                   "{\"smooth_gradient\": 3, \"eps\": 1e-12, \"invert_H\": false, \"return_H_img\": false}", in_cu);
    CHECK_OK(cu.rc, &cu.err);

    /* vertices in the same order as the reference's read_mesh */
    geo_mesh m;
    uf_harness_read_mesh(&cu, "mesh", &m);
    const geo_field *fv = geo_record_get(ov, "vertices");
    CHECK(fv && (int)fv->dims[0] == m.nv);
    double dv = 0;
    for (int i = 0; fv && i < m.nv && (int)fv->dims[0] == m.nv; i++)
        for (int d = 0; d < 3; d++) dv = fmax(dv, fabs(m.V[3 * i + d] - ((double *)fv->data)[i + (size_t)m.nv * d]));
    CHECK(dv == 0);

    /* the binary, voxel for voxel */
    geo_volume img;
    uf_harness_read_volume(&vx, "binary_image", &img);
    const geo_field *fs = geo_record_get(ob, "shape"), *fb = geo_record_get(ob, "binary");
    size_t diff = 0, n = geo_volume_count(&img), ones = 0;
    if (fs && fb && img.data) {
        const int64_t *shape = fs->data;
        for (int d = 0; d < 3; d++) CHECK_INT(img.dims[d], shape[d]);
        const uint8_t *bits = fb->data, *v = img.data;
        for (size_t i = 0; i < n; i++) {
            int ref = (bits[i / 8] >> (7 - i % 8)) & 1;
            diff += ref != (v[i] != 0);
            ones += ref;
        }
    }
    fprintf(stderr, "  %s: binary %zu of %zu voxels differ (%zu foreground)\n", name, diff, n, ones);
    CHECK_INT(diff, 0);

    /* surf_H: correlation and largest difference */
    const double *h = geo_mesh_scalar(&m, "H");
    const geo_field *fh = geo_record_get(oh, "surf_H");
    if (h && fh && (int)fh->dims[1] == m.nv) {
        const double *r = fh->data;
        double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, dmax = 0;
        for (int i = 0; i < m.nv; i++) {
            sa += h[i]; sb += r[i]; saa += h[i] * h[i]; sbb += r[i] * r[i]; sab += h[i] * r[i];
            dmax = fmax(dmax, fabs(h[i] - r[i]));
        }
        double N = m.nv, cov = sab - sa * sb / N, corr = cov / sqrt((saa - sa * sa / N) * (sbb - sb * sb / N));
        fprintf(stderr, "  %s: surf_H correlation %.12f, max |ΔH| %.3g\n", name, corr, dmax);
        CHECK(corr >= 0.999);
        CHECK(dmax < 1e-9);
    } else {
        CHECK(!"surf_H missing or of another length");
    }
    geo_volume_free(&img);
    geo_mesh_free(&m);
    uf_harness_free(&rm); uf_harness_free(&vx); uf_harness_free(&cu);
    geo_record_free(ob); geo_record_free(oh); geo_record_free(ov);
}

static void blobby_should_match_the_reference_step0(void) { compare("blobby_vox"); }
static void knot_should_match_the_reference_step0(void) { compare("knot_vox"); }

int main(void) {
    UF_RUN(blobby_should_match_the_reference_step0);
    UF_RUN(knot_should_match_the_reference_step0);
    return uf_test_done();
}
