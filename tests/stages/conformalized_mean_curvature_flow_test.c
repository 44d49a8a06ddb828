/* tests/stages/conformalized_mean_curvature_flow_test.c: the stage through its run function
 * and a real stage context on the oracle's input meshes (read from their .obj, faces in
 * file order): the two MAT records as the seed saves them (names, order, classes, shapes),
 * agreement with u-Unwrap3D's iterations (1e-6 relative) and measures, every `solver`
 * value, the metrics, and a flow of zero iterations. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/stagectx.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/stages.h"
#include "tests/core/cmcf_oracle.h"
#include "tests/test.h"

#include <unistd.h>

static const uf_stage kStage = {"conformalized_mean_curvature_flow", 1, "test",
                                conformalized_mean_curvature_flow_inputs,
                                conformalized_mean_curvature_flow_outputs,
                                conformalized_mean_curvature_flow_run};

typedef struct outcome {
    int rc;
    geo_record *it, *ms;
    cJSON *metrics;
} outcome;

static outcome run(const char *mesh_ply, int max_iter, const char *solver, char *dir) {
    outcome o = {0, NULL, NULL, NULL};
    uf_error err;
    uf_error_clear(&err);
    char p_it[4096], p_ms[4096];
    snprintf(p_it, sizeof p_it, "%s/it.mat", dir);
    snprintf(p_ms, sizeof p_ms, "%s/ms.mat", dir);
    remove(p_it), remove(p_ms);
    cJSON *params = cJSON_CreateObject();
    cJSON_AddNumberToObject(params, "max_iter", max_iter);
    cJSON_AddNumberToObject(params, "delta", 1e-4);
    cJSON_AddBoolToObject(params, "rescale_output", 1);
    cJSON_AddBoolToObject(params, "conformalize", 1);
    cJSON_AddBoolToObject(params, "robust_L", 0);
    cJSON_AddNumberToObject(params, "mollify_factor", 1e-5);
    cJSON_AddStringToObject(params, "solver", solver);
    const char *ins[1] = {mesh_ply};
    char *outs[2] = {p_it, p_ms};
    uf_stage_ctx sc;
    CHECK_OK(uf_stage_ctx_init(&sc, &kStage, params, ins, outs, NULL, -1, &err), &err);
    o.rc = conformalized_mean_curvature_flow_run(&sc, &err);
    if (!o.rc) {
        o.it = geo_record_read_mat(p_it, &err);
        o.ms = geo_record_read_mat(p_ms, &err);
        CHECK(o.it && o.ms);
        o.metrics = cJSON_Duplicate(sc.metrics, 1);
    }
    uf_stage_ctx_free(&sc);
    cJSON_Delete(params);
    return o;
}

static void outcome_free(outcome *o) {
    geo_record_free(o->it), geo_record_free(o->ms);
    cJSON_Delete(o->metrics);
}

static const geo_field *get(const geo_record *r, size_t i, const char *name, geo_class cls) {
    if (!r || i >= r->n || strcmp(r->fields[i].name, name) || r->fields[i].cls != cls) {
        uf_test_fail_(__FILE__, __LINE__, "field %zu is not '%s' of class %d", i, name, (int)cls);
        return NULL;
    }
    return &r->fields[i];
}

/* reads the oracle .obj, writes it as the canonical PLY input; returns nv (0: skipped) */
static int prepare(const char *name, char *dir, char *ply, size_t n) {
    char obj[4096];
    snprintf(obj, sizeof obj, "%s/reference/oracle/%s/%s.obj", uf_test_shared_dir(), name, name);
    snprintf(ply, n, "%s/%s.ply", dir, name);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err;
    uf_error_clear(&err);
    if (geo_mesh_read(obj, &m, &err)) {
        uf_test_skip(obj);
        return 0;
    }
    CHECK_OK(geo_mesh_write_ply(ply, &m, &err), &err);
    int nv = m.nv;
    geo_mesh_free(&m);
    return nv;
}

static void check_against_oracle(const char *name, const char *solver) {
    char *dir = uf_test_tmpdir(), ply[4096], mat[4096];
    int nv = prepare(name, dir, ply, sizeof ply);
    if (!nv) {
        free(dir);
        return;
    }
    outcome o = run(ply, 50, solver, dir);
    CHECK_INT(o.rc, 0);
    snprintf(mat, sizeof mat, "%s/reference/oracle/%s/step1_cMCF.mat", uf_test_shared_dir(), name);
    size_t n = 0, d[3];
    double *U = ox_read(mat, "Usteps", &n, d);
    const geo_field *v = get(o.it, 0, "v", GEO_CLASS_DOUBLE), *f = get(o.it, 1, "f", GEO_CLASS_INT64);
    CHECK(v && v->rank == 3 && v->dims[0] == (size_t)nv && v->dims[1] == 3 && v->dims[2] == 51);
    CHECK(f && f->rank == 2 && f->dims[1] == 3);
    if (v && U && n == (size_t)nv * 3 * 51)
        for (int k = 0; k <= 50; k++) {
            double num = 0, den = 0;
            for (size_t i = 0; i < 3 * (size_t)nv; i++) {
                size_t q = 3 * (size_t)nv * k + i;
                num = fmax(num, fabs(((const double *)v->data)[q] - U[q])), den = fmax(den, fabs(U[q]));
            }
            CHECK(num <= 1e-6 * den);
        }
    const char *names[] = {"mean_curvature_iter", "max_curvature_iter", "gauss_curvature_iter",
                           "canonical_c_all", "canonical_area_all", "flow_d_all", "V0_max"};
    for (int q = 0; q < 7; q++) {
        const geo_field *mf = get(o.ms, (size_t)q, names[q], GEO_CLASS_DOUBLE);
        size_t nr = 0, dr[3];
        double *ref = ox_read(mat, names[q], &nr, dr);
        CHECK(mf && ref && mf->rank == 2 && mf->dims[0] == dr[0] && mf->dims[1] == dr[1]);
        for (size_t k = 0; mf && ref && k < nr; k++)
            CHECK_NEAR(((const double *)mf->data)[k], ref[k], 1e-8 * fabs(ref[k]) + 1e-12);
        free(ref);
    }
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(o.metrics, "solver");
    CHECK(cJSON_IsString(s) && strstr(s->valuestring, solver) && strstr(s->valuestring, "cholmod"));
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o.metrics, "iterations");
    CHECK(cJSON_IsNumber(it) && it->valuedouble == 50);
    free(U);
    outcome_free(&o);
    remove(ply);
    rmdir(dir);
    free(dir);
}

static void iterations_and_measures_match_the_reference_on_blobby(void) {
    check_against_oracle("blobby_vox", "pardiso");
}

static void iterations_and_measures_match_the_reference_on_the_knot_with_cg(void) {
    check_against_oracle("knot_vox", "cholmod-pcg");
}

static void every_solver_name_runs_and_zero_iterations_keep_the_input(void) {
    char *dir = uf_test_tmpdir(), ply[4096];
    int nv = prepare("blobby_vox", dir, ply, sizeof ply);
    if (!nv) {
        free(dir);
        return;
    }
    const char *solvers[] = {"scipy", "cholmod", "cholmod-pcg"};
    for (int k = 0; k < 3; k++) {
        outcome o = run(ply, 2, solvers[k], dir);
        CHECK_INT(o.rc, 0);
        const geo_field *v = get(o.it, 0, "v", GEO_CLASS_DOUBLE);
        CHECK(v && v->dims[2] == 3);
        outcome_free(&o);
    }
    outcome o = run(ply, 0, "pardiso", dir);
    CHECK_INT(o.rc, 0);
    const geo_field *v = get(o.it, 0, "v", GEO_CLASS_DOUBLE), *g = get(o.ms, 2, "gauss_curvature_iter", GEO_CLASS_DOUBLE);
    CHECK(v && v->dims[2] == 1);
    CHECK(g && g->dims[1] == 0);
    outcome_free(&o);
    o = run(ply, 1, "mkl", dir);
    CHECK(o.rc == UF_EINVAL);
    outcome_free(&o);
    remove(ply);
    rmdir(dir);
    free(dir);
}

int main(void) {
    UF_RUN(iterations_and_measures_match_the_reference_on_blobby);
    UF_RUN(iterations_and_measures_match_the_reference_on_the_knot_with_cg);
    UF_RUN(every_solver_name_runs_and_zero_iterations_keep_the_input);
    return uf_test_done();
}
