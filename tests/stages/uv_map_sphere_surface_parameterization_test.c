/* tests/stages/uv_map_sphere_surface_parameterization_test.c: the seed's call on the
 * blobby_vox oracle (grid 256 x 230, h_opt, S_uv, the uv curvature colours), the seed's
 * uv_mapping_params.mat assembled with savemat, the width rules, labels and bad inputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stages/glue/artifact.h"
#include "stages/core/io/tiff_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"
#include "tests/test.h"

static const char kSeed[] = "{\"uv_grid_size\": 256, \"optimize_aspect_ratio\": true, \"aspect_ratio_method\": "
                            "\"length_ratio\", \"length_ratio_avg_fn\": \"nanmedian\", \"h_opt\": null, "
                            "\"surface_measurements_scalars\": [\"rgb\", \"H\"]}";

static void the_seed_call_should_reproduce_the_oracle(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) { uf_test_skip("the blobby_vox oracle is absent"); return; }
    const char *in[] = {"sphere_mesh", o.sphere_rot_ply, "surface_mesh", o.sref_ply, NULL};
    uf_harness h;
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization", kSeed, in);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "h_opt"), 0.8950940039348656, 2e-5);
    CHECK_NEAR(uf_harness_metric(&h, "uv_columns"), 230, 0);
    char p4[1024];
    sf_oracle_path(p4, sizeof p4, "step4_uv.mat");
    size_t n, d[3];
    double *Suv = ox_read(p4, "S_uv", &n, d), *HS = ox_read(p4, "uv_H_S", &n, d);
    uf_error err = {0};
    geo_record *orc = geo_record_read_mat(p4, &err);
    const geo_field *col = orc ? geo_record_get(orc, "uv_H_color") : NULL;
    geo_volume uv, sc, img;
    geo_volume_init(&uv), geo_volume_init(&sc), geo_volume_init(&img);
    if (!h.rc && Suv && HS && col && !uf_harness_read_volume(&h, "uv_map", &uv) &&
        !uf_harness_read_volume(&h, "uv_scalars", &sc) &&
        !geo_image_read_tiff(uf_harness_output(&h, "image"), &img, &err)) {
        const int M = 256, W = 230;
        CHECK(uv.dims[0] == 256 && uv.dims[1] == 230 && uv.dims[2] == 3);
        CHECK(sc.dims[0] == 256 && sc.dims[1] == 230 && sc.dims[2] == 4);
        CHECK(img.dims[0] == 256 && img.dims[1] == 230 && img.dims[2] == 4); /* rgb + H: 4 channels */
        const double *S = uv.data, *X = sc.data;
        const uint8_t *I = img.data, *C = col->data;
        size_t off = 0, coloff = 0, near_int = 0;
        int maxdc = 0;
        double ms = 0, mh = 0;
        for (int i = 0; i < M; i++)
            for (int j = 0; j < W; j++) {
                size_t k = (size_t)i * W + j, cm = (size_t)i + (size_t)M * (size_t)j;
                double e = 0;
                for (int c = 0; c < 3; c++) e = fmax(e, fabs(S[3 * k + c] - Suv[cm + (size_t)M * W * c]));
                ms = fmax(ms, e), off += e > 1e-9;
                mh = fmax(mh, fabs(X[4 * k + 3] - HS[cm]));
                for (int c = 0; c < 3; c++) {
                    int dc = abs((int)I[4 * k + c] - (int)C[cm + (size_t)M * W * c]);
                    double x = X[4 * k + c];
                    coloff += dc != 0, maxdc = dc > maxdc ? dc : maxdc;
                    near_int += dc != 0 && fabs(x - floor(x + 0.5)) < 1e-9;
                }
            }
        printf("  S_uv: %zu of %d pixels differ (max %.3g voxels); uv_H_S max |diff| %.3g; uv_H_color: %zu of %d values "
               "differ (max %d, %zu at an interpolated value within 1e-9 of an integer)\n",
               off, M * W, ms, mh, coloff, 3 * M * W, maxdc, near_int);
        CHECK(off <= 10 && ms < 0.01);
        CHECK(mh < 1e-3);
        /* the colours truncate an interpolation of equal integer corners: where the exact value is
         * an integer, round-off (an ulp in the grid's sin/cos) decides between v and v - 1 */
        CHECK(maxdc <= 1);
        CHECK_INT(near_int, coloff);
        CHECK(coloff < (size_t)(0.05 * 3 * M * W));
    }
    geo_volume_free(&uv), geo_volume_free(&sc), geo_volume_free(&img);
    geo_record_free(orc);
    free(Suv), free(HS);
    /* the seed's uv_mapping_params.mat: savemat(a = match, b = rotation, c = weights) */
    const char *m = uf_harness_output(&h, "match");
    char rot[4300];
    snprintf(rot, sizeof rot, "%s/rotation.mat", o.dir);
    const char *in2[] = {"sphere_mesh", o.sphere_ply, "weights", o.weights_mat, NULL};
    uf_harness h2, h3;
    uf_harness_run(&h2, "optimize_sphere_rotation_from_weights", "{}", in2);
    CHECK_OK(h2.rc, &h2.err);
    const char *in3[] = {"a", m, "b", uf_harness_output(&h2, "rotation"), "c", o.weights_mat, NULL};
    uf_harness_run(&h3, "savemat", "{}", in3);
    CHECK_OK(h3.rc, &h3.err);
    geo_record *r = h3.rc ? NULL : uf_harness_read_record(&h3, "record");
    const char *want[] = {"uv_map", "uv_mesh_match_tri_inds", "uv_mesh_match_barycenter_weights", "rot_matrix",
                          "extra_rotate_bool", "equiareal_vertices", "equiareal_faces", "weights", "weights_proj"};
    CHECK(r && r->n == 9);
    for (size_t k = 0; r && k < r->n && k < 9; k++) CHECK_STR(r->fields[k].name, want[k]);
    if (r && r->n == 9) CHECK_INT(r->fields[0].cls, GEO_CLASS_SINGLE);
    geo_record_free(r);
    uf_harness_free(&h3), uf_harness_free(&h2), uf_harness_free(&h);
    uv_oracle_free(&o);
}

/* A unit icosphere mapped onto itself, as a test mesh with a label and a constant scalar. */
static void unit_sphere_files(char *path, size_t n, int with_label) {
    const double o[3] = {0, 0, 0};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(3, 1.0, o, &V, &nv, &F, &nf);
    double *lab = malloc(sizeof *lab * (size_t)nv), *one = malloc(sizeof *one * (size_t)nv);
    for (int i = 0; i < nv; i++) lab[i] = with_label ? (V[3 * i + 2] > 0 ? 7 : 3) : 0.5, one[i] = 2.5;
    const char *names[] = {"lab", "one", NULL};
    const double *vals[] = {lab, one};
    char *dir = uf_test_tmpdir();
    snprintf(path, n, "%s/u.ply", dir);
    CHECK_INT(uv_write_mesh(path, V, nv, F, nf, NULL, names, vals), 0);
    free(dir), free(V), free(F), free(lab), free(one);
}

static void widths_should_follow_h_opt_and_the_switch(void) {
    char path[4200];
    unit_sphere_files(path, sizeof path, 1);
    const char *in[] = {"sphere_mesh", path, "surface_mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization", "{\"uv_grid_size\": 64, \"h_opt\": 1.797}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "uv_columns"), 2 * ((int)(1.797 * 64) + 1) / 2 * 1.0, 0);
    CHECK_NEAR(uf_harness_metric(&h, "h_opt"), 1.797, 0);
    uf_harness_free(&h);
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization",
                   "{\"uv_grid_size\": 64, \"optimize_aspect_ratio\": false, \"surface_measurements_scalars\": [\"one\"], "
                   "\"surface_measurements_labels\": [\"lab\"]}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK_NEAR(uf_harness_metric(&h, "uv_columns"), 128, 0);
    CHECK(isnan(uf_harness_metric(&h, "h_opt")));
    geo_volume s, l;
    geo_volume_init(&s), geo_volume_init(&l);
    if (!h.rc && !uf_harness_read_volume(&h, "uv_scalars", &s) &&
        !uf_harness_read_volume(&h, "uv_labels", &l)) {
        CHECK(l.dtype == GEO_F32 && l.channels_last && s.dtype == GEO_F64 && s.channels_last); /* labels < 2^24 */
        CHECK(s.dims[0] == 64 && s.dims[1] == 128 && s.dims[2] == 1);
        const double *x = s.data;
        const float *y = l.data;
        double m = 0;
        int bad = 0;
        for (size_t k = 0; k < 64 * 128; k++) {
            m = fmax(m, fabs(x[k] - 2.5));
            int row = (int)(k / 128); /* rows above the equator are north (z > 0) */
            if (row < 26) bad += y[k] != 3; /* faces near the equator carry both labels */
            if (row > 37) bad += y[k] != 7;
        }
        CHECK(m < 1e-12);
        CHECK_INT(bad, 0);
    }
    geo_volume_free(&s), geo_volume_free(&l);
    uf_harness_free(&h);
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization", "{\"uv_grid_size\": 64, \"aspect_ratio_method\": \"beltrami\"}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_metric(&h, "h_opt") > 0.1 && uf_harness_metric(&h, "h_opt") < 5);
    uf_harness_free(&h);
    remove(path);
}

static void bad_inputs_should_be_errors(void) {
    char path[4200];
    unit_sphere_files(path, sizeof path, 0);
    const char *in[] = {"sphere_mesh", path, "surface_mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization", "{\"surface_measurements_scalars\": [\"rgb\"]}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "'surface_measurements_scalars' asks for 'rgb' but the surface mesh has no vertex colours");
    uf_harness_free(&h);
    uf_harness_run(&h, "uv_map_sphere_surface_parameterization",
                   "{\"uv_grid_size\": 16, \"surface_measurements_labels\": [\"lab\"]}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "label value '0.5' at vertex 0 is not an integer");
    uf_harness_free(&h);
    remove(path);
}

/* Issue 15: the rotated sphere is written with reversed faces (outward after the mirror);
 * matched in the surface's corner order, its uv map and match are the same bytes as the
 * inside-out sphere's, the seed's. */
static void a_reversed_sphere_should_give_the_same_bytes(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) {
        uf_test_skip("the blobby_vox oracle is absent");
        return;
    }
    int32_t *R = malloc(sizeof *R * 3 * (size_t)o.nf);
    for (int f = 0; R && f < o.nf; f++)
        R[3 * f] = o.F[3 * f + 2], R[3 * f + 1] = o.F[3 * f + 1], R[3 * f + 2] = o.F[3 * f];
    char rev[4300];
    snprintf(rev, sizeof rev, "%s/sphere_rot_reversed.ply", o.dir);
    CHECK_INT(R ? uv_write_mesh(rev, o.sphere_rot, o.nv, R, o.nf, NULL, NULL, NULL) : -1, 0);
    uf_harness a, b;
    uf_harness_run(&a, "uv_map_sphere_surface_parameterization", kSeed,
                   (const char *const[]){"sphere_mesh", o.sphere_rot_ply, "surface_mesh", o.sref_ply, NULL});
    uf_harness_run(&b, "uv_map_sphere_surface_parameterization", kSeed,
                   (const char *const[]){"sphere_mesh", rev, "surface_mesh", o.sref_ply, NULL});
    CHECK_OK(a.rc, &a.err);
    CHECK_OK(b.rc, &b.err);
    CHECK(uf_harness_same_bytes(&a, &b, "uv_map"));
    CHECK(uf_harness_same_bytes(&a, &b, "match"));
    CHECK(uf_harness_same_bytes(&a, &b, "image"));
    uf_harness_free(&a), uf_harness_free(&b);
    free(R);
    uv_oracle_free(&o);
}

int main(void) {
    UF_RUN(the_seed_call_should_reproduce_the_oracle);
    UF_RUN(widths_should_follow_h_opt_and_the_switch);
    UF_RUN(bad_inputs_should_be_errors);
    UF_RUN(a_reversed_sphere_should_give_the_same_bytes);
    return uf_test_done();
}
