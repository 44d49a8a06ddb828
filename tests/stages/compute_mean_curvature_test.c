/* tests/stages/compute_mean_curvature_test.c: sphere curvature for both orientations, the
 * radius parameter, the output names, and the blobby_vox oracle's H_Sref. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/stages/stage_harness.h"
#include "tests/stages/uv_fixtures.h"
#include "tests/test.h"

/* H of a level-4 icosphere (2562 vertices) of radius 2 (faces reversed when `flip`), with `params`. */
static double *sphere_H(int flip, const char *params, int *nv_out, const char *scalar) {
    const double o[3] = {1, 2, 3};
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(4, 2.0, o, &V, &nv, &F, &nf);
    if (flip)
        for (int f = 0; f < nf; f++) { int32_t t = F[3 * f + 1]; F[3 * f + 1] = F[3 * f + 2]; F[3 * f + 2] = t; }
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/s.ply", dir);
    CHECK_INT(uv_write_mesh(path, V, nv, F, nf, NULL, NULL, NULL), 0);
    const char *in[] = {"mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "compute_mean_curvature", params, in);
    CHECK_OK(h.rc, &h.err);
    double *H = NULL;
    geo_mesh m;
    geo_mesh_init(&m);
    if (!h.rc && !uf_harness_read_mesh(&h, "mesh", &m)) {
        const double *s = geo_mesh_scalar(&m, scalar);
        CHECK(s != NULL);
        if (s) H = malloc(sizeof *H * (size_t)nv), memcpy(H, s, sizeof *H * (size_t)nv);
        geo_record *r = uf_harness_read_record(&h, "H");
        const geo_field *f = r ? geo_record_get(r, "H") : NULL;
        CHECK(f && f->dims[0] == 1 && f->dims[1] == (size_t)nv);
        if (f && H) CHECK(!memcmp(f->data, H, sizeof *H * (size_t)nv));
        geo_record_free(r);
    }
    geo_mesh_free(&m);
    uf_harness_free(&h);
    remove(path);
    free(dir), free(V), free(F);
    *nv_out = nv;
    return H;
}

static void a_sphere_should_have_curvature_one_over_its_radius_either_way_round(void) {
    for (int flip = 0; flip < 2; flip++) {
        int nv;
        double *H = sphere_H(flip, "{}", &nv, "H_mean");
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; H && i < nv; i++) lo = fmin(lo, H[i]), hi = fmax(hi, H[i]);
        printf("  radius-2 sphere: H in [%.4f, %.4f]\n", lo, hi);
        CHECK(H && lo > 0.5 * 1.01 && hi < 0.5 * 1.04); /* the 5-ring fit is biased 2-3% high (spec: 0.511-0.514) */
        free(H);
    }
}

static void the_radius_should_change_the_fit_and_the_name_the_scalar(void) {
    int nv;
    double *H5 = sphere_H(0, "{\"scalar\": \"H_Sref\"}", &nv, "H_Sref");
    double *H1 = sphere_H(0, "{\"radius\": 1, \"scalar\": \"H_Sref\"}", &nv, "H_Sref");
    double d = 0;
    for (int i = 0; H1 && H5 && i < nv; i++) d = fmax(d, fabs(H1[i] - H5[i]));
    CHECK(H1 && H5 && d > 1e-6);
    for (int i = 0; H1 && i < nv; i++) CHECK_NEAR(H1[i], 0.5, 0.05);
    free(H1), free(H5);
}

/* A sphere of radius 2 voxels at 0.16 um per voxel is a sphere of radius 0.32 um: with
 * voxel_size its H in 1/um is 1/0.32 (within the fit's bias), and H_mean / w exactly. */
static void voxel_size_should_give_H_in_inverse_microns(void) {
    const double o[3] = {1, 2, 3}, w = 0.16;
    double *V;
    int32_t *F;
    int nv, nf;
    make_icosphere(4, 2.0, o, &V, &nv, &F, &nf);
    char *dir = uf_test_tmpdir(), path[4200];
    snprintf(path, sizeof path, "%s/s.ply", dir);
    CHECK_INT(uv_write_mesh(path, V, nv, F, nf, NULL, NULL, NULL), 0);
    const char *in[] = {"mesh", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "compute_mean_curvature", "{\"voxel_size\": 0.16}", in);
    CHECK_OK(h.rc, &h.err);
    double hv = uf_harness_metric(&h, "H_mean"), hu = uf_harness_metric(&h, "H_mean_um");
    printf("  R = 0.32 um: H_mean %.5f 1/voxel, %.5f 1/um (1/R = %.5f)\n", hv, hu, 1 / (2.0 * w));
    CHECK_NEAR(hu, hv / w, 1e-12 * fabs(hu));
    CHECK(hu > 1 / (2.0 * w) * 1.01 && hu < 1 / (2.0 * w) * 1.04); /* the 5-ring fit's 2-3 % bias */
    CHECK_NEAR(uf_harness_metric(&h, "voxel_size_um"), w, 0);
    uf_harness_free(&h);
    uf_harness_run(&h, "compute_mean_curvature", "{}", in);
    CHECK(isnan(uf_harness_metric(&h, "H_mean_um"))); /* no voxel size: no µm metric */
    uf_harness_free(&h);
    remove(path);
    free(dir), free(V), free(F);
}

static void the_oracle_H_Sref_should_be_reproduced(void) {
    uv_oracle o;
    if (!uv_oracle_load(&o)) { uf_test_skip("the blobby_vox oracle is absent"); return; }
    const char *in[] = {"mesh", o.sref_ply, NULL};
    uf_harness h;
    uf_harness_run(&h, "compute_mean_curvature", "{\"radius\": 5}", in);
    CHECK_OK(h.rc, &h.err);
    geo_record *r = h.rc ? NULL : uf_harness_read_record(&h, "H");
    const geo_field *f = r ? geo_record_get(r, "H") : NULL;
    if (f) {
        const double *H = f->data;
        double m = 0;
        for (int i = 0; i < o.nv; i++) m = fmax(m, fabs(H[i] - o.H_Sref[i]));
        printf("  H_Sref max |diff| vs oracle %.3g (1/voxel)\n", m);
        CHECK(m < 1e-9);
    }
    CHECK_NEAR(uf_harness_metric(&h, "nan_vertices"), 0, 0);
    geo_record_free(r);
    uf_harness_free(&h);
    uv_oracle_free(&o);
}

int main(void) {
    UF_RUN(a_sphere_should_have_curvature_one_over_its_radius_either_way_round);
    UF_RUN(the_radius_should_change_the_fit_and_the_name_the_scalar);
    UF_RUN(voxel_size_should_give_H_in_inverse_microns);
    UF_RUN(the_oracle_H_Sref_should_be_reproduced);
    return uf_test_done();
}
