/* tests/stages/read_mesh_test.c: the read_mesh stage through its run function and a real
 * stage context (engine/stagectx.h): params, the canonical PLY output and the metrics.
 * Expected values come from the meshes' construction (§1 verification list) or from the
 * files' own headers. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/stagectx.h"
#include "stages/core/io/mat_io.h"
#include "stages/core/io/mesh_io.h"
#include "stages/core/mesh/mesh_topology.h"
#include "stages/stages.h"
#include "tests/test.h"

static const uf_stage kStage = {"read_mesh", 1, "test", read_mesh_inputs, read_mesh_outputs, read_mesh_run};

typedef struct run_result {
    int rc;
    uf_error err;
    geo_mesh mesh;
    double n_vertices, n_faces, n_components;
} run_result;

static char *g_dir; /* test-only */

static const char *path_in(const char *name) {
    static char ring[8][4096]; /* a few live paths at once */
    static int next;
    char *p = ring[next++ % 8];
    if (!g_dir) g_dir = uf_test_tmpdir();
    snprintf(p, sizeof ring[0], "%s/%s", g_dir, name);
    return p;
}

static const char *write_text(const char *name, const char *text) {
    const char *p = path_in(name);
    FILE *f = fopen(p, "wb");
    if (f) { fputs(text, f); fclose(f); }
    return p;
}

static double metric(const uf_stage_ctx *sc, const char *name) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(sc->metrics, name);
    return cJSON_IsNumber(v) ? v->valuedouble : -1;
}

static run_result run(const char *meshfile_arg, int keep_largest, int process, int validate) {
    char meshfile[4096]; /* path_in's buffer is reused below */
    snprintf(meshfile, sizeof meshfile, "%s", meshfile_arg);
    run_result r;
    memset(&r, 0, sizeof r);
    geo_mesh_init(&r.mesh);
    cJSON *params = cJSON_CreateObject();
    cJSON_AddStringToObject(params, "meshfile", meshfile);
    cJSON_AddBoolToObject(params, "keep_largest_only", keep_largest);
    cJSON_AddBoolToObject(params, "process", process);
    cJSON_AddBoolToObject(params, "validate", validate);
    char out[4096];
    snprintf(out, sizeof out, "%s", path_in("out.ply"));
    remove(out);
    char *outs[1] = {out};
    uf_stage_ctx sc;
    CHECK_OK(uf_stage_ctx_init(&sc, &kStage, params, NULL, outs, NULL, -1, &r.err), &r.err);
    r.rc = read_mesh_run(&sc, &r.err);
    if (r.rc == 0) {
        uf_error e2;
        uf_error_clear(&e2);
        CHECK_OK(geo_mesh_read_ply(out, &r.mesh, &e2), &e2);
        r.n_vertices = metric(&sc, "n_vertices");
        r.n_faces = metric(&sc, "n_faces");
        r.n_components = metric(&sc, "n_components");
    }
    uf_stage_ctx_free(&sc);
    cJSON_Delete(params);
    return r;
}

static const char kTetraBipyramid[] =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    "v 5 0 0\nv 6 0 0\nv 5 1 0\nv 5.3 0.3 1\nv 5.3 0.3 -1\n"
    "f 5 6 8\nf 6 7 8\nf 7 5 8\nf 6 5 9\nf 7 6 9\nf 5 7 9\n";

static void keep_largest_only_should_return_the_bipyramid(void) {
    run_result r = run(write_text("tb.obj", kTetraBipyramid), 1, 0, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nv, 5);
    CHECK_INT(r.mesh.nf, 6);
    CHECK(r.mesh.nv == 5 && r.mesh.V[0] == 5);
    CHECK_NEAR(r.n_vertices, 5, 0);
    CHECK_NEAR(r.n_faces, 6, 0);
    CHECK_NEAR(r.n_components, 2, 0);
    geo_mesh_free(&r.mesh);
    r = run(path_in("tb.obj"), 0, 0, 0); /* the default keeps everything */
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nv, 9);
    CHECK_INT(r.mesh.nf, 10);
    CHECK_NEAR(r.n_components, 2, 0);
    geo_mesh_free(&r.mesh);
}

static void process_should_merge_the_duplicated_vertex_that_the_default_keeps(void) {
    /* a square of two triangles whose shared corner (1,0,0) is written twice */
    const char *p = write_text("dup.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 4 5 3\n");
    run_result r = run(p, 0, 0, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nv, 5);
    CHECK_NEAR(r.n_components, 2, 0); /* no shared edge until the vertices are merged */
    geo_mesh_free(&r.mesh);
    r = run(p, 0, 1, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nv, 4);
    CHECK_NEAR(r.n_components, 1, 0);
    geo_mesh_free(&r.mesh);
}

static void validate_should_orient_an_inside_out_tetrahedron_outward(void) {
    const char *p = write_text("inv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\nf 2 4 3\n");
    run_result r = run(p, 0, 0, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nf, 5);
    CHECK(geo_signed_volume(r.mesh.V, r.mesh.F, r.mesh.nf) < 0);
    geo_mesh_free(&r.mesh);
    r = run(p, 0, 0, 1);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nf, 4); /* the duplicate face is gone */
    CHECK_NEAR(geo_signed_volume(r.mesh.V, r.mesh.F, r.mesh.nf), 1.0 / 6.0, 1e-15);
    geo_mesh_free(&r.mesh);
}

static void real_mesh_should_keep_its_header_counts_and_components(void) {
    char p[4096];
    snprintf(p, sizeof p, "%s/tests/data/blobby_3cc.off", uf_test_source_dir());
    FILE *f = fopen(p, "r");
    char kw[16] = "";
    int nv = -1, nf = -1;
    if (!f || fscanf(f, "%15s %d %d", kw, &nv, &nf) != 3) uf_test_fail_(__FILE__, __LINE__, "cannot read %s", p);
    if (f) fclose(f);
    run_result r = run(p, 0, 0, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK_INT(r.mesh.nv, nv);
    CHECK_INT(r.mesh.nf, nf);
    CHECK_NEAR(r.n_components, 3, 0);
    geo_mesh_free(&r.mesh);
    r = run(p, 1, 0, 0);
    CHECK_OK(r.rc, &r.err);
    CHECK(r.mesh.nv < nv && r.mesh.nv > nv / 3);
    geo_mesh_free(&r.mesh);
}

static void bad_file_should_fail_with_its_name_and_line(void) {
    char p[4096];
    snprintf(p, sizeof p, "%s", write_text("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"));
    run_result r = run(p, 1, 0, 0);
    CHECK_INT(r.rc, UF_EINVAL);
    CHECK_STR(r.err.where.file, p);
    CHECK_INT(r.err.where.line, 4);
    r = run(write_text("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), 0, 0, 0);
    CHECK_INT(r.rc, UF_EINVAL);
    CHECK(strstr(r.err.msg, "no faces") != NULL);
    r = run(path_in("missing.obj"), 0, 0, 0);
    CHECK_INT(r.rc, UF_EIO);
}

/* A face rotated so that its smallest corner comes first (orientation kept). */
typedef struct tri { int64_t v[3]; } tri;

static tri rotated(int64_t a, int64_t b, int64_t c) {
    if (a <= b && a <= c) return (tri){{a, b, c}};
    if (b <= a && b <= c) return (tri){{b, c, a}};
    return (tri){{c, a, b}};
}

static int cmp_tri(const void *pa, const void *pb) {
    const tri *x = pa, *y = pb;
    for (int j = 0; j < 3; j++)
        if (x->v[j] != y->v[j]) return x->v[j] < y->v[j] ? -1 : 1;
    return 0;
}

static void output_should_match_u_unwrap3d_oracle_on(const char *name) {
    char obj[4096], mat[4096];
    snprintf(obj, sizeof obj, "%s/reference/oracle/%s/%s.obj", uf_test_shared_dir(), name, name);
    snprintf(mat, sizeof mat, "%s/reference/oracle/%s/step0_input_mesh.mat", uf_test_shared_dir(), name);
    FILE *f = fopen(mat, "rb");
    if (!f) { uf_test_skip("no oracle files in the shared folder"); return; }
    fclose(f);
    uf_error err;
    uf_error_clear(&err);
    geo_record *ref = geo_record_read_mat(mat, &err);
    CHECK(ref != NULL);
    if (!ref) return;
    const geo_field *V = geo_record_get(ref, "vertices"), *F = geo_record_get(ref, "faces");
    run_result r = run(obj, 1, 0, 0); /* the seed's read_mesh(meshfile, keep_largest_only=True) */
    CHECK_OK(r.rc, &r.err);
    CHECK(V && F && V->cls == GEO_CLASS_DOUBLE && F->cls == GEO_CLASS_INT64);
    if (r.rc || !V || !F || V->cls != GEO_CLASS_DOUBLE || F->cls != GEO_CLASS_INT64) { geo_record_free(ref); return; }
    size_t nv = V->dims[0], nf = F->dims[0];
    CHECK_INT(r.mesh.nv, nv);
    CHECK_INT(r.mesh.nf, nf);
    if ((size_t)r.mesh.nv == nv && (size_t)r.mesh.nf == nf) {
        const double *rv = V->data;
        size_t same = 0;
        for (size_t i = 0; i < nv; i++)
            for (int j = 0; j < 3; j++) same += r.mesh.V[3 * i + j] == rv[i + nv * j]; /* MAT is column-major */
        CHECK_INT(same, 3 * nv); /* the same vertices, bit for bit, in the same order */
        tri *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        const int64_t *rf = F->data;
        for (size_t i = 0; i < nf; i++) {
            a[i] = rotated(r.mesh.F[3 * i], r.mesh.F[3 * i + 1], r.mesh.F[3 * i + 2]);
            b[i] = rotated(rf[i], rf[i + nf], rf[i + 2 * nf]);
        }
        qsort(a, nf, sizeof *a, cmp_tri);
        qsort(b, nf, sizeof *b, cmp_tri);
        CHECK(memcmp(a, b, nf * sizeof *a) == 0); /* the same oriented faces, in another order */
        free(a);
        free(b);
    }
    geo_record_free(ref);
    geo_mesh_free(&r.mesh);
}

static void output_should_match_u_unwrap3d_on_blobby_and_knot(void) {
    output_should_match_u_unwrap3d_oracle_on("blobby_vox");
    output_should_match_u_unwrap3d_oracle_on("knot_vox");
}

int main(void) {
    UF_RUN(keep_largest_only_should_return_the_bipyramid);
    UF_RUN(process_should_merge_the_duplicated_vertex_that_the_default_keeps);
    UF_RUN(validate_should_orient_an_inside_out_tetrahedron_outward);
    UF_RUN(real_mesh_should_keep_its_header_counts_and_components);
    UF_RUN(bad_file_should_fail_with_its_name_and_line);
    UF_RUN(output_should_match_u_unwrap3d_on_blobby_and_knot);
    return uf_test_done();
}
