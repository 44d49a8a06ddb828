/* tests/stages/build_topography_space_from_Suv_test.c: the Step 5 stage on an analytic sphere —
 * the seed's record (shape, float32 map, uv_map, N_inside/N_outside/alpha_step), slice N_in
 * equal to S_uv, the metrics, an external field, and the reference's crash made an error. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/topo_fixture.h"
#include "tests/test.h"

static topo_fixture g_f;

static const char *k_params = "{\"pad_size\": 8, \"outer_pad_dist\": 1, \"inner_n_dists\": 6, \"inner_harmonic_ds\": 2}";

static void the_space_should_be_the_seeds_record(void) {
    const char *in[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, "outer_surf_pts", g_f.cell, NULL};
    uf_harness h;
    uf_harness_run(&h, "build_topography_space_from_Suv", k_params, in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_record *r = h.rc ? NULL : geo_record_read_mat(uf_harness_output(&h, "space"), &err);
    CHECK(r != NULL);
    if (r) {
        const geo_field *T = geo_record_get(r, "topographic_map"), *S = geo_record_get(r, "uv_map");
        const geo_field *ni = geo_record_get(r, "N_inside"), *no = geo_record_get(r, "N_outside");
        CHECK(T && S && ni && no && geo_record_get(r, "alpha_step"));
        CHECK_STR(r->fields[0].name, "topographic_map");
        const int N_in = (int)uf_harness_metric(&h, "N_in"), N_out = (int)uf_harness_metric(&h, "N_out");
        CHECK_INT(N_in, 6);
        CHECK(N_out > 3);
        CHECK(T->cls == GEO_CLASS_SINGLE && T->rank == 4);
        CHECK(T->dims[0] == (size_t)(N_in + N_out + 1) && T->dims[1] == TF_M && T->dims[2] == TF_N && T->dims[3] == 3);
        CHECK(ni->cls == GEO_CLASS_INT64 && ((int64_t *)ni->data)[0] == N_in && ((int64_t *)no->data)[0] == N_out);
        /* slice N_in, rows 1..M−2: S_uv (float32), column-major (d, u, v, c) */
        const float *t = T->data;
        const double *s = S->data;
        const size_t D = T->dims[0];
        double worst = 0;
        for (size_t u = 1; u + 1 < TF_M; u++)
            for (size_t v = 0; v + 1 < TF_N; v++)
                for (size_t c = 0; c < 3; c++)
                    worst = fmax(worst, fabs(t[N_in + D * (u + TF_M * (v + TF_N * c))] - s[u + TF_M * (v + TF_N * c)]));
        CHECK(worst < 1e-5);
        const double a = uf_harness_metric(&h, "alpha_step");
        CHECK_NEAR(a, TF_R * (sin(M_PI / (2 * (TF_M - 1))) + sin(M_PI / (TF_N - 1)) / tan(M_PI / (2 * (TF_M - 1))) / TF_M), 1e-12);
        CHECK(uf_harness_metric(&h, "harmonic") == 1 && uf_harness_metric(&h, "poisson_unknowns") > 0);
        CHECK(uf_harness_metric(&h, "hausdorff") > 1.9);
    }
    geo_record_free(r);
    uf_harness_free(&h);
}

static void a_null_inner_n_dists_should_be_an_error(void) {
    const char *in[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, "outer_surf_pts", g_f.cell, NULL};
    uf_harness h;
    uf_harness_run(&h, "build_topography_space_from_Suv", "{\"inner_n_dists\": null}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "'inner_n_dists' is null; give the number of inward steps");
    uf_harness_free(&h);
    const char *in2[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, NULL};
    uf_harness_run(&h, "build_topography_space_from_Suv", "{}", in2);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.msg, "'outer_n_dists' is null and no 'outer_surf_pts' were given to infer it");
    uf_harness_free(&h);
}

/* An inward radial unit field (3, S, S, S) as the external field: no padding, the same stack. */
static void an_external_field_should_replace_the_distance_field(void) {
    const size_t n = (size_t)TF_S * TF_S * TF_S;
    double *g = malloc(sizeof *g * 3 * n);
    for (int i = 0; i < TF_S; i++)
        for (int j = 0; j < TF_S; j++)
            for (int k = 0; k < TF_S; k++) {
                const double x = i - TF_C, y = j - TF_C, z = k - TF_C, r = sqrt(x * x + y * y + z * z) + 1e-300;
                const size_t e = (size_t)i + TF_S * ((size_t)j + TF_S * (size_t)k); /* column-major (c, i, j, k) */
                g[3 * e] = -x / r, g[3 * e + 1] = -y / r, g[3 * e + 2] = -z / r;
            }
    char path[4300];
    snprintf(path, sizeof path, "%s/field.mat", g_f.dir);
    geo_record *rec = geo_record_new();
    const size_t dims[4] = {3, TF_S, TF_S, TF_S};
    uf_error err = {0};
    CHECK_OK(geo_record_add(rec, "normals", GEO_CLASS_DOUBLE, 4, dims, g, &err), &err);
    CHECK_OK(geo_record_write_mat(path, rec, &err), &err);
    geo_record_free(rec), free(g);
    const char *in[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, "external_gradient_field", path, NULL};
    uf_harness h;
    uf_harness_run(&h, "build_topography_space_from_Suv",
                   "{\"outer_n_dists\": 3, \"inner_n_dists\": 2, \"inner_sdf_method\": \"edt\"}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_metric(&h, "harmonic") == 0 && uf_harness_metric(&h, "D") == 6);
    uf_harness_free(&h);
}

int main(void) {
    if (tf_write(&g_f)) return uf_test_done();
    UF_RUN(the_space_should_be_the_seeds_record);
    UF_RUN(a_null_inner_n_dists_should_be_an_error);
    UF_RUN(an_external_field_should_replace_the_distance_field);
    return uf_test_done();
}
