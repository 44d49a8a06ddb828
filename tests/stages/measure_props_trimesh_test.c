/* tests/stages/measure_props_trimesh_test.c: the measure_props_trimesh stage on the stage
 * harness: the MAT record (keys, order, classes), the metrics, and the clean / main_component
 * parameters on meshes of known topology. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_in[4096]; /* test-only: the input of the current run, in a folder made by main */

typedef struct props { int convex, volume, watertight, orientability; long long euler; double genus; int ok; } props;

/* The icosahedron (outward) shifted by cx, optionally inside out. */
static void add_icosphere(geo_mesh *m, double cx, int reversed) {
    const double t = (1 + sqrt(5.0)) / 2;
    const double V[36] = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                          0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
    static const int32_t F[60] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                                  11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                                  3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    int nv = m->nv, nf = m->nf;
    m->V = realloc(m->V, (size_t)(nv + 12) * 3 * sizeof *m->V);
    m->F = realloc(m->F, (size_t)(nf + 20) * 3 * sizeof *m->F);
    for (int i = 0; i < 36; i++) m->V[3 * nv + i] = V[i] + (i % 3 == 0 ? cx : 0);
    for (int f = 0; f < 20; f++)
        for (int j = 0; j < 3; j++) m->F[3 * (nf + f) + j] = nv + F[3 * f + (reversed ? 2 - j : j)];
    m->nv += 12;
    m->nf += 20;
}

/* A torus of 20×10 quads (200 vertices) shifted by cx. */
static void add_torus(geo_mesh *m, double cx) {
    int n = 20, k = 10, nv = m->nv, nf = m->nf;
    m->V = realloc(m->V, (size_t)(nv + n * k) * 3 * sizeof *m->V);
    m->F = realloc(m->F, (size_t)(nf + 2 * n * k) * 3 * sizeof *m->F);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < k; j++) {
            double u = 2 * M_PI * i / n, v = 2 * M_PI * j / k, *x = m->V + 3 * (nv + i * k + j);
            x[0] = (2 + 0.5 * cos(v)) * cos(u) + cx;
            x[1] = (2 + 0.5 * cos(v)) * sin(u);
            x[2] = 0.5 * sin(v);
            int a = i * k + j, b = ((i + 1) % n) * k + j, c = ((i + 1) % n) * k + (j + 1) % k, d = i * k + (j + 1) % k;
            int32_t *f = m->F + 3 * (nf + 2 * (i * k + j));
            f[0] = nv + a; f[1] = nv + b; f[2] = nv + c; f[3] = nv + a; f[4] = nv + c; f[5] = nv + d;
        }
    m->nv += n * k;
    m->nf += 2 * n * k;
}

static int field_logical(const geo_record *r, size_t i, const char *name) {
    if (i >= r->n || strcmp(r->fields[i].name, name) != 0 || r->fields[i].cls != GEO_CLASS_LOGICAL) {
        uf_test_fail_(__FILE__, __LINE__, "field %zu is not logical '%s'", i, name);
        return -1;
    }
    return *(const uint8_t *)r->fields[i].data;
}

static props run(const geo_mesh *m, int main_component, int clean) {
    props p;
    memset(&p, 0, sizeof p);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_write_ply(g_in, m, &err), &err);
    char params[128];
    snprintf(params, sizeof params, "{\"main_component\": %s, \"clean\": %s}", main_component ? "true" : "false",
             clean ? "true" : "false");
    uf_harness h;
    int rc = uf_harness_run(&h, "measure_props_trimesh", params, (const char *const[]){"mesh", g_in, NULL});
    CHECK_OK(rc, &h.err);
    geo_record *r = rc ? NULL : uf_harness_read_record(&h, "props");
    if (r) {
        CHECK_INT(r->n, 6);
        p.convex = field_logical(r, 0, "convex");
        p.volume = field_logical(r, 1, "volume");
        p.watertight = field_logical(r, 2, "watertight");
        p.orientability = field_logical(r, 3, "orientability");
        CHECK(r->n > 5 && strcmp(r->fields[4].name, "euler_number") == 0 && r->fields[4].cls == GEO_CLASS_INT64);
        CHECK(r->n > 5 && strcmp(r->fields[5].name, "genus") == 0 && r->fields[5].cls == GEO_CLASS_DOUBLE);
        if (r->n > 5) {
            p.euler = *(const int64_t *)r->fields[4].data;
            p.genus = *(const double *)r->fields[5].data;
        }
        p.ok = 1;
        /* the metrics say the same */
        const cJSON *metrics = uf_harness_metrics(&h);
        const cJSON *mv = cJSON_GetObjectItemCaseSensitive(metrics, "volume");
        const cJSON *me = cJSON_GetObjectItemCaseSensitive(metrics, "euler_number");
        const cJSON *mg = cJSON_GetObjectItemCaseSensitive(metrics, "genus");
        CHECK(cJSON_IsBool(mv) && cJSON_IsTrue(mv) == p.volume);
        CHECK(cJSON_IsNumber(me) && me->valuedouble == (double)p.euler);
        CHECK(cJSON_IsNumber(mg) && mg->valuedouble == p.genus);
        CHECK(cJSON_GetArraySize(metrics) == 8); /* and area, enclosed_volume (in voxels: no voxel_size) */
    } else
        uf_test_fail_(__FILE__, __LINE__, "cannot read the props record: %s", h.err.msg);
    geo_record_free(r);
    uf_harness_free(&h);
    return p;
}

static void icosphere_should_report_a_convex_genus_zero_volume(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    add_icosphere(&m, 0, 0);
    props p = run(&m, 1, 1);
    CHECK(p.ok && p.convex && p.volume && p.watertight && p.orientability);
    CHECK_INT(p.euler, 2);
    CHECK_NEAR(p.genus, 0.0, 0);
    geo_mesh_free(&m);
}

static void reversed_icosphere_should_be_a_volume_only_after_clean(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    add_icosphere(&m, 0, 1);
    props p = run(&m, 1, 0);
    CHECK(p.ok && !p.volume && p.watertight && p.orientability);
    p = run(&m, 1, 1);
    CHECK(p.ok && p.volume && p.convex);
    geo_mesh_free(&m);
}

static void torus_should_have_genus_one(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    add_torus(&m, 0);
    props p = run(&m, 1, 1);
    CHECK(p.ok && !p.convex && p.volume && p.watertight && p.orientability);
    CHECK_INT(p.euler, 0);
    CHECK_NEAR(p.genus, 1.0, 0);
    geo_mesh_free(&m);
}

static void main_component_should_choose_between_the_torus_and_the_whole(void) {
    geo_mesh m;
    geo_mesh_init(&m);
    add_icosphere(&m, 0, 0);
    add_torus(&m, 10); /* more vertices: the main component */
    props p = run(&m, 1, 1);
    CHECK_INT(p.euler, 0);
    CHECK_NEAR(p.genus, 1.0, 0);
    p = run(&m, 0, 1);
    CHECK_INT(p.euler, 2); /* 2 + 0 */
    CHECK(p.watertight && p.volume && !p.convex);
    CHECK_NEAR(p.genus, 0.0, 0);
    geo_mesh_free(&m);
}

static void real_knot_should_be_a_genus_one_volume(void) {
    char path[4096];
    snprintf(path, sizeof path, "%s/tests/data/knot.off", uf_test_source_dir());
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_read(path, &m, &err), &err);
    props p = run(&m, 1, 1);
    CHECK(p.ok && p.watertight && p.orientability && p.volume && !p.convex);
    CHECK_INT(p.euler, 0);
    CHECK_NEAR(p.genus, 1.0, 0);
    geo_mesh_free(&m);
}

int main(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_in, sizeof g_in, "%s/in.ply", dir);
    free(dir);
    UF_RUN(icosphere_should_report_a_convex_genus_zero_volume);
    UF_RUN(reversed_icosphere_should_be_a_volume_only_after_clean);
    UF_RUN(torus_should_have_genus_one);
    UF_RUN(main_component_should_choose_between_the_torus_and_the_whole);
    UF_RUN(real_knot_should_be_a_genus_one_volume);
    return uf_test_done();
}
