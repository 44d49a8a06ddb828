/* tests/stages/read_mesh_test.c: the read_mesh stage on the stage harness: params, the
 * canonical PLY output and the metrics.  Expected values come from the meshes' construction
 * (§1 verification list) or from the files' own headers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/core/mesh/mesh_topology.h"
#include "tests/stages/stage_harness.h"
#include "tests/test.h"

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

/* Runs read_mesh on `meshfile` into h (free with uf_harness_free) and, when it succeeds, reads
 * its mesh into m (always initialised; free with geo_mesh_free). */
static void run(uf_harness *h, geo_mesh *m, const char *meshfile, int keep_largest, int process, int validate) {
    char params[4400];
    snprintf(params, sizeof params, "{\"meshfile\": \"%s\", \"keep_largest_only\": %s, \"process\": %s, \"validate\": %s}",
             meshfile, keep_largest ? "true" : "false", process ? "true" : "false", validate ? "true" : "false");
    uf_harness_run(h, "read_mesh", params, NULL);
    geo_mesh_init(m);
    if (h->rc == 0) uf_harness_read_mesh(h, "mesh", m);
}

static const char kTetraBipyramid[] =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    "v 5 0 0\nv 6 0 0\nv 5 1 0\nv 5.3 0.3 1\nv 5.3 0.3 -1\n"
    "f 5 6 8\nf 6 7 8\nf 7 5 8\nf 6 5 9\nf 7 6 9\nf 5 7 9\n";

static void keep_largest_only_should_return_the_bipyramid(void) {
    uf_harness h;
    geo_mesh m;
    run(&h, &m, write_text("tb.obj", kTetraBipyramid), 1, 0, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nv, 5);
    CHECK_INT(m.nf, 6);
    CHECK(m.nv == 5 && m.V[0] == 5);
    CHECK_NEAR(uf_harness_metric(&h, "n_vertices"), 5, 0);
    CHECK_NEAR(uf_harness_metric(&h, "n_faces"), 6, 0);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 2, 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    run(&h, &m, path_in("tb.obj"), 0, 0, 0); /* the default keeps everything */
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nv, 9);
    CHECK_INT(m.nf, 10);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 2, 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void process_should_merge_the_duplicated_vertex_that_the_default_keeps(void) {
    /* a square of two triangles whose shared corner (1,0,0) is written twice */
    const char *p = write_text("dup.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 4 5 3\n");
    uf_harness h;
    geo_mesh m;
    run(&h, &m, p, 0, 0, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nv, 5);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 2, 0); /* no shared edge until the vertices are merged */
    geo_mesh_free(&m);
    uf_harness_free(&h);
    run(&h, &m, p, 0, 1, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nv, 4);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 1, 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void validate_should_orient_an_inside_out_tetrahedron_outward(void) {
    const char *p = write_text("inv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\nf 2 4 3\n");
    uf_harness h;
    geo_mesh m;
    run(&h, &m, p, 0, 0, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nf, 5);
    CHECK(geo_signed_volume(m.V, m.F, m.nf) < 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    run(&h, &m, p, 0, 0, 1);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nf, 4); /* the duplicate face is gone */
    CHECK_NEAR(geo_signed_volume(m.V, m.F, m.nf), 1.0 / 6.0, 1e-15);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void real_mesh_should_keep_its_header_counts_and_components(void) {
    char p[4096];
    snprintf(p, sizeof p, "%s/tests/data/blobby_3cc.off", uf_test_source_dir());
    FILE *f = fopen(p, "r");
    char kw[16] = "";
    int nv = -1, nf = -1;
    if (!f || fscanf(f, "%15s %d %d", kw, &nv, &nf) != 3) uf_test_fail_(__FILE__, __LINE__, "cannot read %s", p);
    if (f) fclose(f);
    uf_harness h;
    geo_mesh m;
    run(&h, &m, p, 0, 0, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK_INT(m.nv, nv);
    CHECK_INT(m.nf, nf);
    CHECK_NEAR(uf_harness_metric(&h, "n_components"), 3, 0);
    geo_mesh_free(&m);
    uf_harness_free(&h);
    run(&h, &m, p, 1, 0, 0);
    CHECK_OK(h.rc, &h.err);
    CHECK(m.nv < nv && m.nv > nv / 3);
    geo_mesh_free(&m);
    uf_harness_free(&h);
}

static void bad_file_should_fail_with_its_name_and_line(void) {
    char p[4096];
    snprintf(p, sizeof p, "%s", write_text("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"));
    uf_harness h;
    geo_mesh m;
    run(&h, &m, p, 1, 0, 0);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK_STR(h.err.where.file, p);
    CHECK_INT(h.err.where.line, 4);
    uf_harness_free(&h);
    run(&h, &m, write_text("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), 0, 0, 0);
    CHECK_INT(h.rc, UF_EINVAL);
    CHECK(strstr(h.err.msg, "no faces") != NULL);
    uf_harness_free(&h);
    run(&h, &m, path_in("missing.obj"), 0, 0, 0);
    CHECK_INT(h.rc, UF_EIO);
    uf_harness_free(&h);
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
    uf_harness h;
    geo_mesh m;
    run(&h, &m, obj, 1, 0, 0); /* the seed's read_mesh(meshfile, keep_largest_only=True) */
    CHECK_OK(h.rc, &h.err);
    CHECK(V && F && V->cls == GEO_CLASS_DOUBLE && F->cls == GEO_CLASS_INT64);
    if (h.rc || !V || !F || V->cls != GEO_CLASS_DOUBLE || F->cls != GEO_CLASS_INT64) {
        geo_record_free(ref);
        geo_mesh_free(&m);
        uf_harness_free(&h);
        return;
    }
    size_t nv = V->dims[0], nf = F->dims[0];
    CHECK_INT(m.nv, nv);
    CHECK_INT(m.nf, nf);
    if ((size_t)m.nv == nv && (size_t)m.nf == nf) {
        const double *rv = V->data;
        size_t same = 0;
        for (size_t i = 0; i < nv; i++)
            for (int j = 0; j < 3; j++) same += m.V[3 * i + j] == rv[i + nv * j]; /* MAT is column-major */
        CHECK_INT(same, 3 * nv); /* the same vertices, bit for bit, in the same order */
        tri *a = malloc(nf * sizeof *a), *b = malloc(nf * sizeof *b);
        const int64_t *rf = F->data;
        for (size_t i = 0; i < nf; i++) {
            a[i] = rotated(m.F[3 * i], m.F[3 * i + 1], m.F[3 * i + 2]);
            b[i] = rotated(rf[i], rf[i + nf], rf[i + 2 * nf]);
        }
        qsort(a, nf, sizeof *a, cmp_tri);
        qsort(b, nf, sizeof *b, cmp_tri);
        CHECK(memcmp(a, b, nf * sizeof *a) == 0); /* the same oriented faces, in another order */
        free(a);
        free(b);
    }
    geo_record_free(ref);
    geo_mesh_free(&m);
    uf_harness_free(&h);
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
