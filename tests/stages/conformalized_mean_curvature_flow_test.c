/* tests/stages/conformalized_mean_curvature_flow_test.c: the stage on the stage harness on the
 * oracle's input meshes (read from their .obj, faces in file order): the two MAT records as
 * the seed saves them (names, order, classes, shapes), agreement with u-Unwrap3D's
 * iterations (1e-6 relative) and measures, every `solver` value, the metrics, and a flow of
 * zero iterations. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/core/cmcf_oracle.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

typedef struct outcome {
    uf_harness h;
    geo_record *it, *ms;
} outcome;

static void run(outcome *o, const char *mesh_ply, int max_iter, const char *solver) {
    char params[512];
    snprintf(params, sizeof params, "{\"max_iter\": %d, \"delta\": 1e-4, \"rescale_output\": true, \"conformalize\": true, "
             "\"robust_L\": false, \"mollify_factor\": 1e-5, \"solver\": \"%s\"}", max_iter, solver);
    uf_harness_run(&o->h, "conformalized_mean_curvature_flow", params, (const char *const[]){"mesh", mesh_ply, NULL});
    o->it = o->ms = NULL;
    if (!o->h.rc) {
        o->it = uf_harness_read_record(&o->h, "iterations");
        o->ms = uf_harness_read_record(&o->h, "measures");
        CHECK(o->it && o->ms);
    }
}

static void outcome_free(outcome *o) {
    geo_record_free(o->it), geo_record_free(o->ms);
    uf_harness_free(&o->h);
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
    outcome o;
    run(&o, ply, 50, solver);
    CHECK_INT(o.h.rc, 0);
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
    const char *s = uf_harness_metric_string(&o.h, "solver");
    CHECK(s && strstr(s, solver) && strstr(s, "cholmod"));
    CHECK(uf_harness_metric(&o.h, "iterations") == 50);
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
        outcome o;
        run(&o, ply, 2, solvers[k]);
        CHECK_INT(o.h.rc, 0);
        const geo_field *v = get(o.it, 0, "v", GEO_CLASS_DOUBLE);
        CHECK(v && v->dims[2] == 3);
        outcome_free(&o);
    }
    outcome o;
    run(&o, ply, 0, "pardiso");
    CHECK_INT(o.h.rc, 0);
    const geo_field *v = get(o.it, 0, "v", GEO_CLASS_DOUBLE), *g = get(o.ms, 2, "gauss_curvature_iter", GEO_CLASS_DOUBLE);
    CHECK(v && v->dims[2] == 1);
    CHECK(g && g->dims[1] == 0);
    outcome_free(&o);
    run(&o, ply, 1, "mkl");
    CHECK(o.h.rc == UF_EINVAL);
    outcome_free(&o);
    remove(ply);
    rmdir(dir);
    free(dir);
}

/* min_diff: documented by the reference, never read: accepted, the same outputs, one warning. */
static void min_diff_should_be_accepted_unused_and_warned_about(void) {
    char *dir = uf_test_tmpdir(), ply[4096];
    int nv = prepare("blobby_vox", dir, ply, sizeof ply);
    if (!nv) {
        free(dir);
        return;
    }
    outcome o;
    run(&o, ply, 0, "pardiso");
    CHECK_INT(o.h.rc, 0);
    CHECK_INT(uf_harness_warned(&o.h, "min_diff"), 0);
    outcome_free(&o);
    uf_harness h;
    uf_harness_run(&h, "conformalized_mean_curvature_flow", "{\"max_iter\": 0, \"min_diff\": 1e-6}",
                   (const char *const[]){"mesh", ply, NULL});
    CHECK_INT(h.rc, 0);
    CHECK_INT(uf_harness_warned(&h, "'min_diff' is set to '1e-06' but has no effect"), 1);
    uf_harness_free(&h);
    remove(ply);
    rmdir(dir);
    free(dir);
}

int main(void) {
    UF_RUN(min_diff_should_be_accepted_unused_and_warned_about);
    UF_RUN(iterations_and_measures_match_the_reference_on_blobby);
    UF_RUN(iterations_and_measures_match_the_reference_on_the_knot_with_cg);
    UF_RUN(every_solver_name_runs_and_zero_iterations_keep_the_input);
    return uf_test_done();
}
