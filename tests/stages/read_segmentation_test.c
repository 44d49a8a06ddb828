/* tests/stages/read_segmentation_test.c: a segmented stack in, the cell out in mesh axis
 * order with its voxel size; the bad files each refused with UF_EBADINPUT and a message
 * naming the file and what to change; and through marching_cubes_mesh_binary, an
 * anisotropic stack measures in µm as the isotropic one does (the sphere's curvature is
 * 1/R µm⁻¹, the ellipsoid's area and volume agree within 1 %). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char *tmp_path(const char *dir, const char *name) {
    char *p = malloc(strlen(dir) + strlen(name) + 2);
    sprintf(p, "%s/%s", dir, name);
    return p;
}

/* A (z, y, x) = (6, 7, 8) uint16 stack: label 2 a 2×3×4 box at (1,2,3), label 3 a single
 * voxel at (5,6,7); spacing [0.5, 0.16, 0.2] when `cal`. */
static void write_labels(const char *path, int cal) {
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    CHECK_OK(geo_volume_alloc(&v, 6, 7, 8, GEO_U16, &err), &err);
    uint16_t *d = v.data;
    for (int z = 1; z < 3; z++)
        for (int y = 2; y < 5; y++)
            for (int x = 3; x < 7; x++) d[(z * 7 + y) * 8 + x] = 2;
    d[(5 * 7 + 6) * 8 + 7] = 3;
    if (cal) geo_volume_set_spacing(&v, (const double[3]){0.5, 0.16, 0.2});
    CHECK_OK(geo_volume_write_tiff(path, &v, &err), &err);
    geo_volume_free(&v);
}

static void a_label_should_come_out_transposed_and_calibrated(void) {
    char *dir = uf_test_tmpdir(), *p = tmp_path(dir, "labels.tif");
    write_labels(p, 1);
    char params[512];
    snprintf(params, sizeof params, "{\"imgfile\": \"%s\", \"label\": 2}", p);
    uf_harness h;
    uf_harness_run(&h, "read_segmentation", params, NULL);
    CHECK_OK(h.rc, &h.err);
    geo_volume b;
    if (!h.rc && !uf_harness_read_volume(&h, "binary", &b)) {
        CHECK(b.dims[0] == 8 && b.dims[1] == 7 && b.dims[2] == 6 && b.dtype == GEO_U8); /* [x, y, z] */
        CHECK(b.calibrated && b.spacing[0] == 0.2 && b.spacing[1] == 0.16 && b.spacing[2] == 0.5);
        const uint8_t *m = b.data;
        size_t n = 0;
        for (size_t i = 0; i < geo_volume_count(&b); i++) n += m[i];
        CHECK_INT((long)n, 24);
        CHECK(m[(3 * 7 + 2) * 6 + 1] == 1 && m[(7 * 7 + 6) * 6 + 5] == 0); /* (x,y,z) = (3,2,1) in, label 3 out */
    }
    geo_volume_free(&b);
    CHECK_NEAR(uf_harness_metric(&h, "n_voxels"), 24, 0);
    CHECK(!strcmp(uf_harness_metric_string(&h, "spacing_source"), "file"));
    CHECK_NEAR(uf_harness_metric(&h, "anisotropy"), 0.5 / 0.16, 1e-12);
    uf_harness_free(&h);
    /* every non-zero voxel, then only the largest component; voxel_size wins over the tags */
    snprintf(params, sizeof params, "{\"imgfile\": \"%s\", \"largest_component\": true, \"voxel_size\": [1, 1, 1]}", p);
    uf_harness_run(&h, "read_segmentation", params, NULL);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "n_voxels"), 24, 0);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 2, 0);
    CHECK_INT(uf_harness_warned(&h, "replaces the file's [0.5, 0.16, 0.2]"), 1);
    uf_harness_free(&h);
    snprintf(params, sizeof params, "{\"imgfile\": \"%s\"}", p);
    uf_harness_run(&h, "read_segmentation", params, NULL);
    CHECK_NEAR(uf_harness_metric(&h, "n_voxels"), 25, 0);
    uf_harness_free(&h);
    free(p);
    free(dir);
}

/* Runs the stage on `file` with extra params; expects UF_EBADINPUT and every fragment. */
static void expect_bad(const char *file, const char *extra, const char *frag1, const char *frag2) {
    char params[1024];
    snprintf(params, sizeof params, "{\"imgfile\": \"%s\"%s%s}", file, extra ? ", " : "", extra ? extra : "");
    uf_harness h;
    uf_harness_run(&h, "read_segmentation", params, NULL);
    CHECK_INT(h.rc, UF_EBADINPUT);
    CHECK(strstr(h.err.msg, file) != NULL);
    if (!strstr(h.err.msg, frag1) || (frag2 && !strstr(h.err.msg, frag2)))
        uf_test_fail_(__FILE__, __LINE__, "message '%s' lacks '%s' / '%s'", h.err.msg, frag1, frag2 ? frag2 : "");
    CHECK(strchr(h.err.msg, '\n') == NULL); /* one line */
    uf_harness_free(&h);
}

static void bad_stacks_should_say_what_to_change(void) {
    char *dir = uf_test_tmpdir();
    uf_error err = {0};
    geo_volume v;
    geo_volume_init(&v);
    char *one = tmp_path(dir, "one.tif"), *empty = tmp_path(dir, "empty.tif"), *flt = tmp_path(dir, "float.tif");
    char *nocal = tmp_path(dir, "nocal.tif"), *lab = tmp_path(dir, "labels.tif"), *junk = tmp_path(dir, "junk.tif");
    CHECK_OK(geo_volume_alloc(&v, 1, 4, 4, GEO_U8, &err), &err);
    ((uint8_t *)v.data)[5] = 1;
    CHECK_OK(geo_volume_write_tiff(one, &v, &err), &err);
    CHECK_OK(geo_volume_alloc(&v, 3, 4, 4, GEO_U8, &err), &err);
    geo_volume_set_spacing(&v, (const double[3]){1, 1, 1});
    CHECK_OK(geo_volume_write_tiff(empty, &v, &err), &err);
    CHECK_OK(geo_volume_alloc(&v, 3, 4, 4, GEO_F32, &err), &err);
    geo_volume_set_spacing(&v, (const double[3]){1, 1, 1});
    CHECK_OK(geo_volume_write_tiff(flt, &v, &err), &err);
    geo_volume_free(&v);
    write_labels(nocal, 0);
    write_labels(lab, 1);
    FILE *f = fopen(junk, "w");
    fputs("not a tiff at all", f);
    fclose(f);
    expect_bad(one, NULL, "is a single 2-D image, not a 3-D stack", "give a multi-page TIFF");
    expect_bad(empty, NULL, "has no foreground (every voxel is 0)", NULL);
    expect_bad(flt, NULL, "holds float32 samples", "uint8 or uint16");
    expect_bad(nocal, NULL, "does not say its voxel size along z,y,x", "give voxel_size: [z, y, x] in um");
    expect_bad(lab, "\"label\": 9", "label 9 is not in", "its largest label is 3");
    expect_bad(junk, NULL, "is not a TIFF file libtiff can read", NULL);
    free(one), free(empty), free(flt), free(nocal), free(lab), free(junk);
    free(dir);
}

/* ---- physical units through marching_cubes_mesh_binary ------------------------------------ */

typedef struct measured { double area_um2, volume_um3, mean_H_um, working; } measured;

/* synthetic_cell (a smooth ellipsoid, no blebs) sampled at stack [z, y, x] µm → read →
 * marching cubes on the working grid → props (µm², µm³) and the binary curvature (µm⁻¹) on a
 * voxelization of the mesh at the working voxel size. */
static measured measure(const double radii[3], const double stack[3], double vs) {
    measured r = {NAN, NAN, NAN, NAN};
    char params[1024];
    uf_harness cell, seg, mc, props, vox, curv;
    snprintf(params, sizeof params,
             "{\"body_radii\": [%g, %g, %g], \"n_blebs\": 0, \"n_filopodia\": 0, \"n_handles\": 0, \"voxel_size\": %g, "
             "\"padding\": 6, \"stack_voxel_size\": [%g, %g, %g]}",
             radii[0], radii[1], radii[2], vs, stack[0], stack[1], stack[2]);
    uf_harness_run(&cell, "synthetic_cell", params, NULL);
    CHECK_OK(cell.rc, &cell.err);
    snprintf(params, sizeof params, "{\"imgfile\": \"%s\"}", cell.rc ? "none" : uf_harness_output(&cell, "stack"));
    uf_harness_run(&seg, "read_segmentation", params, NULL);
    CHECK_OK(seg.rc, &seg.err);
    uf_harness_run(&mc, "marching_cubes_mesh_binary",
                   "{\"presmooth\": 1.0, \"contourlevel\": 0.5, \"remesh\": false, \"min_mesh_size\": null}",
                   (const char *const[]){"binary", uf_harness_output(&seg, "binary"), NULL});
    CHECK_OK(mc.rc, &mc.err);
    r.working = uf_harness_metric(&mc, "working_voxel_size");
    snprintf(params, sizeof params, "{\"voxel_size\": %.17g}", r.working);
    uf_harness_run(&props, "measure_props_trimesh", params, (const char *const[]){"mesh", uf_harness_output(&mc, "mesh"), NULL});
    CHECK_OK(props.rc, &props.err);
    r.area_um2 = uf_harness_metric(&props, "area_um2");
    r.volume_um3 = uf_harness_metric(&props, "volume_um3");
    snprintf(params, sizeof params, "{\"pad\": 10, \"voxel_size\": %.17g}", r.working);
    uf_harness_run(&vox, "voxelize_image_mesh_pts", params, (const char *const[]){"mesh", uf_harness_output(&mc, "mesh"), NULL});
    CHECK_OK(vox.rc, &vox.err);
    uf_harness_run(&curv, "compute_mean_curvature_from_binary", "{\"smooth_gradient\": 3}",
                   (const char *const[]){"mesh", uf_harness_output(&mc, "mesh"), "binary", uf_harness_output(&vox, "binary"), NULL});
    CHECK_OK(curv.rc, &curv.err);
    r.mean_H_um = uf_harness_metric(&curv, "mean_H_um");
    uf_harness_free(&curv), uf_harness_free(&vox), uf_harness_free(&props);
    uf_harness_free(&mc), uf_harness_free(&seg), uf_harness_free(&cell);
    return r;
}

static void a_sphere_should_measure_1_over_R_in_inverse_um(void) {
    const double R = 25, vs = 0.16, Rum = R * vs; /* 4 µm */
    measured m = measure((const double[3]){R, R, R}, (const double[3]){vs, vs, vs}, vs);
    fprintf(stderr, "  sphere R = %g um: |mean H| = %.4f 1/um (1/R = %.4f), area %.2f um2 (%.2f), volume %.2f um3 (%.2f)\n",
            Rum, fabs(m.mean_H_um), 1 / Rum, m.area_um2, 4 * M_PI * Rum * Rum, m.volume_um3, 4.0 / 3 * M_PI * Rum * Rum * Rum);
    CHECK_NEAR(m.working, vs, 1e-15);
    CHECK_NEAR(fabs(m.mean_H_um), 1 / Rum, 0.03 / Rum); /* 3 %: smoothing and the voxel grid */
    CHECK_NEAR(m.area_um2, 4 * M_PI * Rum * Rum, 0.02 * 4 * M_PI * Rum * Rum);
}

static void an_anisotropic_stack_should_measure_as_the_isotropic_one(void) {
    const double radii[3] = {38, 30, 24}, vs = 0.16; /* semi-axes 6.1, 4.8, 3.8 µm */
    measured iso = measure(radii, (const double[3]){vs, vs, vs}, vs);
    measured an = measure(radii, (const double[3]){0.5, vs, vs}, vs);
    fprintf(stderr, "  ellipsoid: area %.3f vs %.3f um2 (%.2f %%), volume %.3f vs %.3f um3 (%.2f %%), mean H %.4f vs %.4f 1/um\n",
            an.area_um2, iso.area_um2, 100 * (an.area_um2 / iso.area_um2 - 1), an.volume_um3, iso.volume_um3,
            100 * (an.volume_um3 / iso.volume_um3 - 1), an.mean_H_um, iso.mean_H_um);
    CHECK_NEAR(an.working, vs, 1e-15); /* the finest axis */
    CHECK_NEAR(an.area_um2 / iso.area_um2, 1, 0.01);
    CHECK_NEAR(an.volume_um3 / iso.volume_um3, 1, 0.01);
    /* the mean of H over an ellipsoid's vertices lies between 1/a and 1/c: both runs near the
     * isotropic value, within what the sphere test allows */
    CHECK_NEAR(an.mean_H_um, iso.mean_H_um, 0.03 * fabs(iso.mean_H_um));
    const double a = radii[0] * vs, c = radii[2] * vs, area = 4 * M_PI * pow((pow(a * radii[1] * vs, 1.6) +
                     pow(a * c, 1.6) + pow(radii[1] * vs * c, 1.6)) / 3, 1 / 1.6); /* Knud Thomsen, ±1.06 % */
    CHECK_NEAR(iso.area_um2, area, 0.03 * area);
    CHECK_NEAR(iso.volume_um3, 4.0 / 3 * M_PI * a * radii[1] * vs * c, 0.02 * 4.0 / 3 * M_PI * a * radii[1] * vs * c);
    CHECK(fabs(iso.mean_H_um) > 1 / a && fabs(iso.mean_H_um) < 1 / c);
}

int main(void) {
    UF_RUN(a_label_should_come_out_transposed_and_calibrated);
    UF_RUN(bad_stacks_should_say_what_to_change);
    UF_RUN(a_sphere_should_measure_1_over_R_in_inverse_um);
    UF_RUN(an_anisotropic_stack_should_measure_as_the_isotropic_one);
    return uf_test_done();
}
