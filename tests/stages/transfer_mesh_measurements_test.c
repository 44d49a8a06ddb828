/* tests/stages/transfer_mesh_measurements_test.c: a linear function moves exactly between two
 * samplings of one surface (points on it and points off it along face normals, away from
 * the closest-point region boundaries), the source's own vertices get their own values,
 * labels go by the matched face's corner majority, and the outputs' shapes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/remesh/upsample.h"
#include "tests/core/icosphere.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

static char g_src[4096], g_tgt[4096];
static const double kC[3] = {20, 21, 22}, kG[3] = {0.7, -1.3, 2.1}, kB = 5.5, kPush = 0.3;
static geo_mesh g_source, g_target; /* kept for the expected values */

static double linear(const double *x) { return kG[0] * x[0] + kG[1] * x[1] + kG[2] * x[2] + kB; }

static void unit_normal(const geo_mesh *m, int f, double n[3]) {
    const double *a = m->V + 3 * m->F[3 * f], *b = m->V + 3 * m->F[3 * f + 1], *c = m->V + 3 * m->F[3 * f + 2];
    double u[3], v[3];
    for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++) n[k] /= l;
}

static void setup(void) {
    char *dir = uf_test_tmpdir();
    snprintf(g_src, sizeof g_src, "%s/source.ply", dir);
    snprintf(g_tgt, sizeof g_tgt, "%s/target.ply", dir);
    free(dir);
    uf_error err = {0};
    geo_mesh_init(&g_source);
    geo_mesh_init(&g_target);
    make_icosphere(2, 10, kC, &g_source.V, &g_source.nv, &g_source.F, &g_source.nf);
    double *s = malloc((size_t)g_source.nv * sizeof *s), *lab = malloc((size_t)g_source.nv * sizeof *lab);
    for (int i = 0; i < g_source.nv; i++) s[i] = linear(g_source.V + 3 * i), lab[i] = (double)((i * 7) % 5);
    CHECK_OK(geo_mesh_set_scalar(&g_source, "s", s, &err), &err);
    CHECK_OK(geo_mesh_set_scalar(&g_source, "region", lab, &err), &err);
    CHECK_OK(geo_mesh_write_ply(g_src, &g_source, &err), &err);
    /* target: the source's vertices, plus each face centre pushed out along its normal */
    CHECK_OK(geo_upsample(g_source.V, g_source.nv, g_source.F, g_source.nf, GEO_UPSAMPLE_BARYCENTER, &g_target.V,
                          &g_target.nv, &g_target.F, &g_target.nf, &err), &err);
    for (int f = 0; f < g_source.nf; f++) {
        double n[3];
        unit_normal(&g_source, f, n);
        for (int k = 0; k < 3; k++) g_target.V[3 * (g_source.nv + f) + k] += kPush * n[k];
    }
    CHECK_OK(geo_mesh_write_ply(g_tgt, &g_target, &err), &err);
    free(s);
    free(lab);
}

static void linear_function_should_transfer_exactly_through_closest_points(void) {
    const char *in[] = {"source", g_src, "target", g_tgt, NULL};
    uf_harness h;
    uf_harness_run(&h, "transfer_mesh_measurements", "{\"labels\": [\"region\"]}", in);
    CHECK_OK(h.rc, &h.err);
    geo_mesh m;
    uf_harness_read_mesh(&h, "mesh", &m);
    const double *s = geo_mesh_scalar(&m, "s"), *lab = geo_mesh_scalar(&m, "region");
    CHECK(s && lab && m.nv == g_target.nv);
    geo_record *r = uf_harness_read_record(&h, "match_params");
    const geo_field *tri = r ? geo_record_get(r, "tri_id") : NULL, *bc = r ? geo_record_get(r, "barycentric") : NULL;
    CHECK(tri && bc && tri->dims[1] == (size_t)m.nv && bc->dims[0] == (size_t)m.nv && bc->dims[1] == 3);
    if (s && lab && tri && bc) {
        int nv0 = g_source.nv;
        double worst_own = 0, worst_pushed = 0, worst_bc = 0;
        int face_ok = 1, label_ok = 1;
        const int64_t *t = tri->data;
        const double *b = bc->data;
        for (int i = 0; i < nv0; i++) worst_own = fmax(worst_own, fabs(s[i] - linear(g_source.V + 3 * i)));
        for (int f = 0; f < g_source.nf; f++) {
            int i = nv0 + f;
            double n[3], q[3];
            unit_normal(&g_source, f, n);
            for (int k = 0; k < 3; k++) q[k] = m.V[3 * i + k] - kPush * n[k];
            worst_pushed = fmax(worst_pushed, fabs(s[i] - linear(q)));
            face_ok &= t[i] == f;
            for (int k = 0; k < 3; k++) worst_bc = fmax(worst_bc, fabs(b[(size_t)k * m.nv + i] - 1.0 / 3));
            /* label: majority of the face's corner labels, else the smallest */
            double c0 = geo_mesh_scalar(&g_source, "region")[g_source.F[3 * f]];
            double c1 = geo_mesh_scalar(&g_source, "region")[g_source.F[3 * f + 1]];
            double c2 = geo_mesh_scalar(&g_source, "region")[g_source.F[3 * f + 2]];
            double want = (c0 == c1 || c0 == c2) ? c0 : (c1 == c2 ? c1 : fmin(c0, fmin(c1, c2)));
            label_ok &= lab[i] == want;
        }
        CHECK(worst_own < 1e-12 * 100);
        CHECK(worst_pushed < 1e-9);
        CHECK(worst_bc < 1e-9);
        CHECK(face_ok);
        CHECK(label_ok);
        CHECK_NEAR(uf_harness_metric(&h, "max_distance"), kPush, 1e-9);
    }
    geo_record *ts = uf_harness_read_record(&h, "target_scalars");
    CHECK(ts && geo_record_get(ts, "s") && !geo_record_get(ts, "region"));
    geo_record *tl = uf_harness_read_record(&h, "target_labels");
    CHECK(tl && geo_record_get(tl, "region"));
    geo_record_free(ts);
    geo_record_free(tl);
    geo_record_free(r);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void no_labels_and_unknown_names_should_behave_as_documented(void) {
    const char *in[] = {"source", g_src, "target", g_tgt, NULL};
    uf_harness h;
    uf_harness_run(&h, "transfer_mesh_measurements", "{\"scalars\": [\"s\"]}", in);
    CHECK_OK(h.rc, &h.err);
    CHECK(uf_harness_output(&h, "target_labels") == NULL);
    CHECK(uf_harness_output(&h, "target_scalars") != NULL);
    uf_harness_free(&h);
    uf_harness_run(&h, "transfer_mesh_measurements", "{\"scalars\": [\"H\"]}", in);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "'H'") != NULL);
    uf_harness_free(&h);
}

int main(void) {
    setup();
    UF_RUN(linear_function_should_transfer_exactly_through_closest_points);
    UF_RUN(no_labels_and_unknown_names_should_behave_as_documented);
    geo_mesh_free(&g_source);
    geo_mesh_free(&g_target);
    return uf_test_done();
}
