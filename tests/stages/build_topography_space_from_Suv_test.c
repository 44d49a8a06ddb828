/* tests/stages/build_topography_space_from_Suv_test.c: the Step 5 stage on an analytic sphere —
 * the space as a D x M x N volume of float32 (x, y, z) triples, the record (N_inside, N_outside,
 * alpha_step), slice N_in equal to S_uv, the metrics, the seed's .mat made by savemat from them
 * byte for byte as the seed's layout, an external field, and the reference's crash made an error. */
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "tests/stages/stage_harness.h"
#include "tests/stages/topo_fixture.h"
#include "tests/test.h"

static topo_fixture g_f;

static const char *k_params = "{\"pad_size\": 8, \"outer_pad_dist\": 1, \"inner_n_dists\": 6, \"inner_harmonic_ds\": 2}";

/* The seed's topographic_volume_space.mat, built here from the stage's two outputs and S_uv
 * field by field as scipy's savemat of {topographic_map: float32 D x M x N x 3, uv_map, N_inside,
 * N_outside, alpha_step} lays them out (column-major), independently of the savemat stage. */
static geo_record *seeds_record(const geo_volume *T, const geo_volume *S, const geo_record *rec) {
    const size_t D = T->dims[0], M = T->dims[1], N = T->dims[2];
    float *t = malloc(sizeof *t * D * M * N * 3);
    double *s = malloc(sizeof *s * M * N * 3);
    for (size_t d = 0; d < D; d++)
        for (size_t u = 0; u < M; u++)
            for (size_t v = 0; v < N; v++)
                for (size_t c = 0; c < 3; c++)
                    t[d + D * (u + M * (v + N * c))] = ((const float *)T->data)[((d * M + u) * N + v) * 3 + c];
    for (size_t u = 0; u < M; u++)
        for (size_t v = 0; v < N; v++)
            for (size_t c = 0; c < 3; c++) s[u + M * (v + N * c)] = ((const double *)S->data)[(u * N + v) * 3 + c];
    geo_record *r = geo_record_new();
    uf_error err = {0};
    const size_t td[4] = {D, M, N, 3}, sd[3] = {M, N, 3};
    CHECK_OK(geo_record_add(r, "topographic_map", GEO_CLASS_SINGLE, 4, td, t, &err), &err);
    CHECK_OK(geo_record_add(r, "uv_map", GEO_CLASS_DOUBLE, 3, sd, s, &err), &err);
    for (size_t i = 0; i < rec->n; i++) {
        const geo_field *f = &rec->fields[i];
        CHECK_OK(geo_record_add(r, f->name, f->cls, f->rank, f->dims, f->data, &err), &err);
    }
    free(t), free(s);
    return r;
}

static void the_space_should_be_a_volume_of_triples_and_the_record_the_seeds(void) {
    const char *in[] = {"Sref_uv", g_f.uv, "Sref_binary", g_f.binary, "outer_surf_pts", g_f.cell, NULL};
    uf_harness h;
    uf_harness_run(&h, "build_topography_space_from_Suv", k_params, in);
    CHECK_OK(h.rc, &h.err);
    uf_error err = {0};
    geo_volume T, S;
    geo_volume_init(&T), geo_volume_init(&S);
    CHECK_OK(geo_volume_read_tiff(g_f.uv, &S, &err), &err);
    geo_record *rec = h.rc ? NULL : geo_record_read_mat(uf_harness_output(&h, "record"), &err);
    CHECK(rec != NULL);
    if (rec && !uf_harness_read_volume(&h, "space", &T)) {
        const int N_in = (int)uf_harness_metric(&h, "N_in"), N_out = (int)uf_harness_metric(&h, "N_out");
        CHECK_INT(N_in, 6);
        CHECK(N_out > 3);
        CHECK(T.dtype == GEO_F32 && geo_volume_components(&T) == 3 && !T.calibrated);
        CHECK(T.dims[0] == (size_t)(N_in + N_out + 1) && T.dims[1] == TF_M && T.dims[2] == TF_N);
        char shape[64];
        snprintf(shape, sizeof shape, "%zux%dx%dx3", T.dims[0], TF_M, TF_N);
        CHECK_STR(uf_harness_metric_string(&h, "shape"), shape);
        /* the record: the seed's three names and classes, the metrics' values */
        const geo_field *ni = geo_record_get(rec, "N_inside"), *no = geo_record_get(rec, "N_outside"),
                        *al = geo_record_get(rec, "alpha_step");
        CHECK(rec->n == 3 && ni && no && al && !strcmp(rec->fields[0].name, "N_inside"));
        CHECK(ni && ni->cls == GEO_CLASS_INT64 && ((int64_t *)ni->data)[0] == N_in);
        CHECK(no && no->cls == GEO_CLASS_INT64 && ((int64_t *)no->data)[0] == N_out);
        CHECK(al && al->cls == GEO_CLASS_DOUBLE && ((double *)al->data)[0] == uf_harness_metric(&h, "alpha_step"));
        /* slice N_in, rows 1..M−2: S_uv (float32) */
        const float *t = T.data;
        const double *s = S.data;
        double worst = 0;
        for (size_t u = 1; u + 1 < TF_M; u++)
            for (size_t v = 0; v + 1 < TF_N; v++)
                for (size_t c = 0; c < 3; c++)
                    worst = fmax(worst, fabs(t[(((size_t)N_in * TF_M + u) * TF_N + v) * 3 + c] - s[(u * TF_N + v) * 3 + c]));
        CHECK(worst < 1e-5);
        const double a = uf_harness_metric(&h, "alpha_step");
        CHECK_NEAR(a, TF_R * (sin(M_PI / (2 * (TF_M - 1))) + sin(M_PI / (TF_N - 1)) / tan(M_PI / (2 * (TF_M - 1))) / TF_M), 1e-12);
        CHECK(uf_harness_metric(&h, "harmonic") == 1 && uf_harness_metric(&h, "poisson_unknowns") > 0);
        CHECK(uf_harness_metric(&h, "hausdorff") > 1.9);

        /* the seed's .mat, as the workflow makes it (savemat of space, S_uv and the record): the
         * bytes of the record built here from the same values in the seed's order */
        const char *in2[] = {"va", uf_harness_output(&h, "space"), "vb", g_f.uv, "a", uf_harness_output(&h, "record"), NULL};
        uf_harness m;
        uf_harness_run(&m, "savemat", "{\"rename\": [\"va=topographic_map\", \"vb=uv_map\"]}", in2);
        CHECK_OK(m.rc, &m.err);
        geo_record *want = seeds_record(&T, &S, rec);
        char path[4400];
        snprintf(path, sizeof path, "%s/want.mat", g_f.dir);
        CHECK_OK(geo_record_write_mat(path, want, &err), &err);
        size_t nw = 0, ng = 0;
        char *w = uf_test_read_file(path, &nw), *g = uf_harness_read_bytes(&m, "record", &ng);
        CHECK(w && g && nw == ng && !memcmp(w, g, nw));
        free(w), free(g);
        geo_record_free(want);
        uf_harness_free(&m);
    }
    geo_record_free(rec);
    geo_volume_free(&T), geo_volume_free(&S);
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
    UF_RUN(the_space_should_be_a_volume_of_triples_and_the_record_the_seeds);
    UF_RUN(a_null_inner_n_dists_should_be_an_error);
    UF_RUN(an_external_field_should_replace_the_distance_field);
    return uf_test_done();
}
