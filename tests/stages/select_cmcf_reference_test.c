/* tests/stages/select_cmcf_reference_test.c: the seed's glue — ind = inds[0] (or 0, or the
 * `ind` parameter), cMCF_mesh_S = the input's faces and colours at Usteps[..., ind], the
 * measures record extended by ind and inds (int64), the Euler number metric, and an SVG
 * figure that is byte-identical across runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/core/cmcf_fixtures.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

enum { K = 12 };

typedef struct result {
    uf_harness h;
    geo_mesh mesh;
    geo_record *ms;
    char *svg;
} result;

/* the flow's fake iterations: slice k = (1 + k/10)·V */
static void run(result *R, const fx_mesh *fm, const int64_t *inds, int ni, int ind_param) {
    R->ms = NULL;
    R->svg = NULL;
    geo_mesh_init(&R->mesh);
    char *dir = uf_test_tmpdir(), p[4][4096];
    const char *names[4] = {"in.ply", "it.mat", "ms.mat", "inds.mat"};
    for (int k = 0; k < 4; k++) snprintf(p[k], sizeof p[k], "%s/%s", dir, names[k]);
    uf_error err;
    uf_error_clear(&err);
    geo_mesh m;
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, fm->nv, fm->nf, &err), &err);
    memcpy(m.V, fm->V, sizeof(double) * 3 * (size_t)fm->nv);
    memcpy(m.F, fm->F, sizeof(int32_t) * 3 * (size_t)fm->nf);
    m.rgba = malloc(4 * (size_t)fm->nv);
    for (int i = 0; i < 4 * fm->nv; i++) m.rgba[i] = (uint8_t)(i * 7);
    CHECK_OK(geo_mesh_write_ply(p[0], &m, &err), &err);
    size_t n = (size_t)fm->nv, dv[3] = {n, 3, K + 1};
    double *v = malloc(sizeof(double) * n * 3 * (K + 1)), g[K], c[3 * K];
    for (int k = 0; k <= K; k++)
        for (size_t i = 0; i < n; i++)
            for (int d = 0; d < 3; d++) v[3 * n * k + d * n + i] = (1 + k / 10.0) * fm->V[3 * i + d];
    for (int k = 0; k < K; k++) g[k] = 1e-3 / (k + 1), c[k] = c[K + k] = c[2 * K + k] = 0.1 * k;
    geo_record *it = geo_record_new(), *ms = geo_record_new(), *ir = geo_record_new();
    size_t dc[2] = {K, 3}, di[2] = {1, (size_t)ni};
    CHECK_OK(geo_record_add(it, "v", GEO_CLASS_DOUBLE, 3, dv, v, &err), &err);
    CHECK_OK(geo_record_add_row(ms, "gauss_curvature_iter", g, K, &err), &err);
    CHECK_OK(geo_record_add(ms, "canonical_c_all", GEO_CLASS_DOUBLE, 2, dc, c, &err), &err);
    CHECK_OK(geo_record_add_double(ms, "V0_max", 125.0, &err), &err);
    CHECK_OK(geo_record_add(ir, "inds", GEO_CLASS_INT64, 2, di, inds, &err), &err);
    CHECK_OK(geo_record_write_mat(p[1], it, &err), &err);
    CHECK_OK(geo_record_write_mat(p[2], ms, &err), &err);
    CHECK_OK(geo_record_write_mat(p[3], ir, &err), &err);
    geo_record_free(it), geo_record_free(ms), geo_record_free(ir);
    free(v);
    char params[64];
    if (ind_param >= 0) snprintf(params, sizeof params, "{\"ind\": %d}", ind_param);
    else snprintf(params, sizeof params, "{\"ind\": null}");
    const char *ins[] = {"mesh", p[0], "iterations", p[1], "measures", p[2], "inds", p[3], NULL};
    uf_harness_run(&R->h, "select_cmcf_reference", params, ins);
    if (!R->h.rc) {
        uf_harness_read_mesh(&R->h, "mesh", &R->mesh);
        R->ms = uf_harness_read_record(&R->h, "measures");
        R->svg = uf_harness_read_bytes(&R->h, "plot", NULL);
        /* the figure is the same bytes when drawn again */
        uf_harness again;
        CHECK_OK(uf_harness_run(&again, "select_cmcf_reference", params, ins), &again.err);
        CHECK(uf_harness_same_bytes(&R->h, &again, "plot"));
        uf_harness_free(&again);
        /* the mesh keeps the input's faces and colours */
        CHECK_INT(R->mesh.nf, m.nf);
        CHECK(R->mesh.rgba && !memcmp(R->mesh.rgba, m.rgba, 4 * (size_t)m.nv));
        CHECK(!memcmp(R->mesh.F, m.F, sizeof(int32_t) * 3 * (size_t)m.nf));
    }
    geo_mesh_free(&m);
    for (int k = 0; k < 4; k++) remove(p[k]);
    rmdir(dir);
    free(dir);
}

static void result_free(result *R) {
    geo_mesh_free(&R->mesh);
    geo_record_free(R->ms);
    free(R->svg);
    uf_harness_free(&R->h);
}

static void reference_mesh_is_iteration_inds0_with_measures_extended(void) {
    double c[3] = {50, 60, 70};
    fx_mesh fm = fx_icosphere(1, 10, c);
    int64_t inds[2] = {3, 9};
    result R;
    run(&R, &fm, inds, 2, -1);
    CHECK_INT(R.h.rc, 0);
    for (int i = 0; i < fm.nv && R.mesh.V; i++)
        for (int d = 0; d < 3; d++) CHECK_NEAR(R.mesh.V[3 * i + d], 1.3 * fm.V[3 * i + d], 1e-12);
    CHECK(R.ms && R.ms->n == 5);
    if (R.ms && R.ms->n == 5) {
        CHECK_STR(R.ms->fields[0].name, "gauss_curvature_iter");
        CHECK_STR(R.ms->fields[3].name, "ind");
        CHECK(R.ms->fields[3].cls == GEO_CLASS_INT64 && *(const int64_t *)R.ms->fields[3].data == 3);
        CHECK_STR(R.ms->fields[4].name, "inds");
        CHECK(R.ms->fields[4].cls == GEO_CLASS_INT64 && R.ms->fields[4].dims[1] == 2);
        CHECK(((const int64_t *)R.ms->fields[4].data)[1] == 9);
    }
    CHECK_NEAR(uf_harness_metric(&R.h, "ind"), 3, 0);
    CHECK_NEAR(uf_harness_metric(&R.h, "euler_number"), 2, 0);
    CHECK_NEAR(uf_harness_metric(&R.h, "genus0"), 1, 0);
    CHECK(R.svg && strstr(R.svg, "<svg") && strstr(R.svg, "<path"));
    result_free(&R);
    fx_free(&fm);
}

static void no_change_point_gives_iteration_zero_and_ind_overrides(void) {
    double c[3] = {50, 60, 70};
    fx_mesh fm = fx_torus(10, 6, 20, 5, c);
    result R;
    run(&R, &fm, NULL, 0, -1);
    CHECK_INT(R.h.rc, 0);
    for (int i = 0; i < fm.nv && R.mesh.V; i++) CHECK_NEAR(R.mesh.V[3 * i], fm.V[3 * i], 1e-12);
    CHECK_NEAR(uf_harness_metric(&R.h, "euler_number"), 0, 0);
    CHECK_NEAR(uf_harness_metric(&R.h, "genus0"), 0, 0);
    result_free(&R);
    int64_t inds[1] = {2};
    run(&R, &fm, inds, 1, 5);
    CHECK_INT(R.h.rc, 0);
    for (int i = 0; i < fm.nv && R.mesh.V; i++) CHECK_NEAR(R.mesh.V[3 * i], 1.5 * fm.V[3 * i], 1e-12);
    result_free(&R);
    run(&R, &fm, inds, 1, K + 1);
    CHECK(R.h.rc == UF_EINVAL);
    result_free(&R);
    fx_free(&fm);
}

int main(void) {
    UF_RUN(reference_mesh_is_iteration_inds0_with_measures_extended);
    UF_RUN(no_change_point_gives_iteration_zero_and_ind_overrides);
    return uf_test_done();
}
