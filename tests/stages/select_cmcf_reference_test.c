/* tests/stages/select_cmcf_reference_test.c: the seed's glue — ind = inds[0] (or 0, or the
 * `ind` parameter), cMCF_mesh_S = the input's faces and colours at Usteps[..., ind], the
 * measures record extended by ind and inds (int64), the Euler number metric, and an SVG
 * figure that is byte-identical across runs. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/stagectx.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/stages.h"
#include "tests/core/cmcf_fixtures.h"
#include "tests/test.h"

static const uf_stage kStage = {"select_cmcf_reference", 1, "test", select_cmcf_reference_inputs,
                                select_cmcf_reference_outputs, select_cmcf_reference_run};

enum { K = 12 };

typedef struct result {
    int rc;
    geo_mesh mesh;
    geo_record *ms;
    cJSON *metrics;
    char *svg;
    long svg_len;
} result;

static char *slurp(const char *p, long *n) {
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)*n + 1);
    if (fread(s, 1, (size_t)*n, f) != (size_t)*n) *n = -1;
    s[*n > 0 ? *n : 0] = 0;
    fclose(f);
    return s;
}

/* the flow's fake iterations: slice k = (1 + k/10)·V */
static result run(const fx_mesh *fm, const int64_t *inds, int ni, int ind_param) {
    result R;
    memset(&R, 0, sizeof R);
    geo_mesh_init(&R.mesh);
    char *dir = uf_test_tmpdir(), p[7][4096];
    const char *names[7] = {"in.ply", "it.mat", "ms.mat", "inds.mat", "out.ply", "out.mat", "out.svg"};
    for (int k = 0; k < 7; k++) snprintf(p[k], sizeof p[k], "%s/%s", dir, names[k]);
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
    cJSON *params = cJSON_CreateObject();
    if (ind_param >= 0) cJSON_AddNumberToObject(params, "ind", ind_param);
    else cJSON_AddNullToObject(params, "ind");
    const char *ins[4] = {p[0], p[1], p[2], p[3]};
    char *outs[3] = {p[4], p[5], p[6]};
    uf_stage_ctx sc;
    CHECK_OK(uf_stage_ctx_init(&sc, &kStage, params, ins, outs, NULL, -1, &err), &err);
    R.rc = select_cmcf_reference_run(&sc, &err);
    if (!R.rc) {
        CHECK_OK(geo_mesh_read_ply(p[4], &R.mesh, &err), &err);
        R.ms = geo_record_read_mat(p[5], &err);
        R.metrics = cJSON_Duplicate(sc.metrics, 1);
        R.svg = slurp(p[6], &R.svg_len);
        /* the figure is the same bytes when drawn again */
        uf_stage_ctx sc2;
        CHECK_OK(uf_stage_ctx_init(&sc2, &kStage, params, ins, outs, NULL, -1, &err), &err);
        CHECK_OK(select_cmcf_reference_run(&sc2, &err), &err);
        long n2 = 0;
        char *again = slurp(p[6], &n2);
        CHECK(again && n2 == R.svg_len && !memcmp(again, R.svg, (size_t)n2));
        free(again);
        uf_stage_ctx_free(&sc2);
        /* the mesh keeps the input's faces and colours */
        CHECK_INT(R.mesh.nf, m.nf);
        CHECK(R.mesh.rgba && !memcmp(R.mesh.rgba, m.rgba, 4 * (size_t)m.nv));
        CHECK(!memcmp(R.mesh.F, m.F, sizeof(int32_t) * 3 * (size_t)m.nf));
    }
    uf_stage_ctx_free(&sc);
    cJSON_Delete(params);
    geo_mesh_free(&m);
    for (int k = 0; k < 7; k++) remove(p[k]);
    rmdir(dir);
    free(dir);
    return R;
}

static void result_free(result *R) {
    geo_mesh_free(&R->mesh);
    geo_record_free(R->ms);
    cJSON_Delete(R->metrics);
    free(R->svg);
}

static double metric(const result *R, const char *name) {
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(R->metrics, name);
    return cJSON_IsNumber(m) ? m->valuedouble : cJSON_IsBool(m) ? cJSON_IsTrue(m) : NAN;
}

static void reference_mesh_is_iteration_inds0_with_measures_extended(void) {
    double c[3] = {50, 60, 70};
    fx_mesh fm = fx_icosphere(1, 10, c);
    int64_t inds[2] = {3, 9};
    result R = run(&fm, inds, 2, -1);
    CHECK_INT(R.rc, 0);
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
    CHECK_NEAR(metric(&R, "ind"), 3, 0);
    CHECK_NEAR(metric(&R, "euler_number"), 2, 0);
    CHECK_NEAR(metric(&R, "genus0"), 1, 0);
    CHECK(R.svg && strstr(R.svg, "<svg") && strstr(R.svg, "<path"));
    result_free(&R);
    fx_free(&fm);
}

static void no_change_point_gives_iteration_zero_and_ind_overrides(void) {
    double c[3] = {50, 60, 70};
    fx_mesh fm = fx_torus(10, 6, 20, 5, c);
    result R = run(&fm, NULL, 0, -1);
    CHECK_INT(R.rc, 0);
    for (int i = 0; i < fm.nv && R.mesh.V; i++) CHECK_NEAR(R.mesh.V[3 * i], fm.V[3 * i], 1e-12);
    CHECK_NEAR(metric(&R, "euler_number"), 0, 0);
    CHECK_NEAR(metric(&R, "genus0"), 0, 0);
    result_free(&R);
    int64_t inds[1] = {2};
    R = run(&fm, inds, 1, 5);
    CHECK_INT(R.rc, 0);
    for (int i = 0; i < fm.nv && R.mesh.V; i++) CHECK_NEAR(R.mesh.V[3 * i], 1.5 * fm.V[3 * i], 1e-12);
    result_free(&R);
    R = run(&fm, inds, 1, K + 1);
    CHECK(R.rc == UF_EINVAL);
    result_free(&R);
    fx_free(&fm);
}

int main(void) {
    UF_RUN(reference_mesh_is_iteration_inds0_with_measures_extended);
    UF_RUN(no_change_point_gives_iteration_zero_and_ind_overrides);
    return uf_test_done();
}
