/* tests/core/io/mesh_io_test.c: the OBJ, OFF and PLY readers and writers.
 *
 * Fixtures are written by the tests themselves (hand-made bytes, with the PLY variants
 * serialised here independently of the writer) or are the real meshes in tests/data,
 * whose expected counts are taken from the files by a separate, simple scan. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/core/io/mesh_io.h"
#include "tests/test.h"

/* ---- helpers ---------------------------------------------------------------------------- */

static char *tmp_path(const char *name) {
    static char path[4096]; /* test-only */
    static char *dir;
    if (!dir) dir = uf_test_tmpdir();
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return path;
}

static const char *write_bytes(const char *name, const void *data, size_t n) {
    char *p = tmp_path(name);
    FILE *f = fopen(p, "wb");
    if (f) { fwrite(data, 1, n, f); fclose(f); }
    return p;
}

static const char *write_text(const char *name, const char *text) {
    return write_bytes(name, text, strlen(text));
}

static const char *data_path(const char *name) {
    static char p[4096];
    snprintf(p, sizeof p, "%s/tests/data/%s", uf_test_source_dir(), name);
    return p;
}

static int read_text(const char *name, const char *text, geo_mesh *m, uf_error *err) {
    uf_error_clear(err);
    geo_mesh_init(m);
    return geo_mesh_read(write_text(name, text), m, err);
}

#define CHECK_FACE(m, i, a, b, c) do { CHECK_INT((m).F[3 * (i)], a); CHECK_INT((m).F[3 * (i) + 1], b); \
    CHECK_INT((m).F[3 * (i) + 2], c); } while (0)

/* Expects a read to fail with UF_EINVAL at `line` (0: any) with `needle` in the message. */
static void expect_error(const char *name, const char *text, size_t n, int line, const char *needle) {
    uf_error err;
    uf_error_clear(&err);
    geo_mesh m;
    geo_mesh_init(&m);
    const char *p = write_bytes(name, text, n);
    int rc = geo_mesh_read(p, &m, &err);
    if (rc != UF_EINVAL) uf_test_fail_(__FILE__, __LINE__, "%s: expected UF_EINVAL, got %d (%s)", name, rc, err.msg);
    else {
        if (strcmp(err.where.file ? err.where.file : "", p) != 0)
            uf_test_fail_(__FILE__, __LINE__, "%s: error names '%s', not the file", name, err.where.file ? err.where.file : "");
        if (line && err.where.line != line)
            uf_test_fail_(__FILE__, __LINE__, "%s: error at line %d, expected %d (%s)", name, err.where.line, line, err.msg);
        if (needle && !strstr(err.msg, needle))
            uf_test_fail_(__FILE__, __LINE__, "%s: message '%s' lacks '%s'", name, err.msg, needle);
    }
    CHECK(m.nv == 0 && m.nf == 0 && m.V == NULL);
    geo_mesh_free(&m);
}
#define EXPECT_ERROR(name, text, line, needle) expect_error(name, text, strlen(text), line, needle)

/* ---- OBJ ---------------------------------------------------------------------------------- */

static void obj_quad_should_split_into_abc_and_cda(void) {
    geo_mesh m;
    uf_error err;
    CHECK_OK(read_text("q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", &m, &err), &err);
    CHECK_INT(m.nv, 4);
    CHECK_INT(m.nf, 2);
    CHECK_FACE(m, 0, 0, 1, 2);
    CHECK_FACE(m, 1, 2, 3, 0);
    geo_mesh_free(&m);
}

static void obj_pentagon_should_become_a_fan_from_its_first_corner(void) {
    geo_mesh m;
    uf_error err;
    CHECK_OK(read_text("p.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n", &m, &err), &err);
    CHECK_INT(m.nf, 3);
    CHECK_FACE(m, 0, 0, 1, 2);
    CHECK_FACE(m, 1, 0, 2, 3);
    CHECK_FACE(m, 2, 0, 3, 4);
    geo_mesh_free(&m);
}

static void obj_should_read_all_four_corner_forms(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                       "f 1 2 3\nf 1/1 2/2 4/3\nf 1//1 3//1 4//1\nf 2/2/1 3/3/1 4/1/1\n";
    CHECK_OK(read_text("forms.obj", text, &m, &err), &err);
    CHECK_INT(m.nv, 4);
    CHECK_INT(m.nf, 4);
    CHECK_FACE(m, 1, 0, 1, 3);
    CHECK_FACE(m, 2, 0, 2, 3);
    CHECK_FACE(m, 3, 1, 2, 3);
    geo_mesh_free(&m);
}

static void obj_negative_indices_should_count_back_from_the_last_vertex_above(void) {
    geo_mesh m;
    uf_error err;
    /* −1 −2 −3 on line 4 are vertices 3 2 1; after two more vertices −1 is vertex 5 (index 3
     * once the unreferenced vertex 4 is dropped) */
    const char *text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nv 1 1 1\nf -1 -3/1 -4//2\n";
    CHECK_OK(read_text("neg.obj", text, &m, &err), &err);
    CHECK_INT(m.nf, 2);
    CHECK_FACE(m, 0, 0, 1, 2);
    CHECK_FACE(m, 1, 3, 2, 1);
    CHECK_NEAR(m.V[9], 1, 0);
    geo_mesh_free(&m);
}

static void obj_should_keep_only_referenced_vertices_in_file_order(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "v 9 9 9\nv 0 0 0\nv 8 8 8\nv 1 0 0\nv 0 1 0\nf 5 2 4\n";
    CHECK_OK(read_text("unref.obj", text, &m, &err), &err);
    CHECK_INT(m.nv, 3);
    CHECK_NEAR(m.V[0], 0, 0);
    CHECK_NEAR(m.V[3], 1, 0);
    CHECK_NEAR(m.V[7], 1, 0);
    CHECK_FACE(m, 0, 2, 0, 1);
    geo_mesh_free(&m);
}

static void obj_duplicated_vertex_should_not_be_merged(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\nf 1 3 4\n";
    CHECK_OK(read_text("dup.obj", text, &m, &err), &err);
    CHECK_INT(m.nv, 4);
    CHECK_FACE(m, 1, 0, 2, 3);
    geo_mesh_free(&m);
}

static void obj_should_accept_comments_crlf_and_continuations(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "# a comment\r\nv 0 0 0\r\nv 1 \\\r\n0 0\r\n\r\no thing\r\ng g1\r\nusemtl m\r\n"
                       "s off\r\nv 0 1 0\r\nf 1 2 \\\n3\r\n";
    CHECK_OK(read_text("crlf.obj", text, &m, &err), &err);
    CHECK_INT(m.nv, 3);
    CHECK_INT(m.nf, 1);
    CHECK_NEAR(m.V[3], 1, 0);
    CHECK_NEAR(m.V[4], 0, 0);
    CHECK_FACE(m, 0, 0, 1, 2);
    geo_mesh_free(&m);
}

static void obj_colours_should_round_like_trimesh_to_rgba(void) {
    geo_mesh m;
    uf_error err;
    /* 0.36862745 = 94/255 printed with %.8f: floor(255·c) would give 93 */
    const char *text = "v 0 0 0 0.36862745 0.00392157 1\nv 1 0 0 0 0.5 0.25\nv 0 1 0 1 1 1\nf 1 2 3\n";
    CHECK_OK(read_text("col.obj", text, &m, &err), &err);
    CHECK(m.rgba != NULL);
    if (m.rgba) {
        CHECK_INT(m.rgba[0], 94);
        CHECK_INT(m.rgba[1], 1);
        CHECK_INT(m.rgba[2], 255);
        CHECK_INT(m.rgba[3], 255);
        CHECK_INT(m.rgba[5], 128); /* 127.5 rounds half to even */
        CHECK_INT(m.rgba[6], 64);  /* 63.75 */
    }
    geo_mesh_free(&m);
    CHECK_OK(read_text("col4.obj", "v 0 0 0 1\nv 1 0 0 0 0 0\nv 0 1 0 1 1 1\nf 1 2 3\n", &m, &err), &err);
    CHECK(m.rgba == NULL); /* one v line without a colour: no colours at all */
    geo_mesh_free(&m);
}

static void obj_bad_input_should_fail_with_file_and_line(void) {
    EXPECT_ERROR("e1.obj", "v 0 0 0\nv 1 0\nf 1 2 3\n", 2, "2 numbers");
    EXPECT_ERROR("e2.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", 2, "non-finite");
    EXPECT_ERROR("e3.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", 2, "non-finite");
    EXPECT_ERROR("e4.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n", 5, "out of range");
    EXPECT_ERROR("e5.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "at least 3");
    EXPECT_ERROR("e6.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "index 0");
    EXPECT_ERROR("e7.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", 4, "before the first");
    EXPECT_ERROR("e8.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4, "malformed");
    EXPECT_ERROR("e9.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/4/5/6\n", 4, "malformed");
    EXPECT_ERROR("e10.obj", "v 0 0 0\nv 1 0 zz\n", 2, "expected a number");
    EXPECT_ERROR("e11.obj", "", 0, "empty");
    EXPECT_ERROR("e12.obj", "v 0 0 0 2 0 0\nv 1 0 0 300 0 0\nv 0 1 0 0 0 0\nf 1 2 3\n", 0, "colours");
    EXPECT_ERROR("e13.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", 4, "out of range");
    /* an index past 2^63 is malformed, not an overflow (found by fuzz_obj) */
    EXPECT_ERROR("e14.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4111111111111111111111\n", 4, "malformed");
}

static void obj_writer_should_match_trimesh_export_text(void) {
    geo_mesh m;
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(&m);
    CHECK_OK(geo_mesh_alloc(&m, 3, 1, &err), &err);
    double V[9] = {1.5, -0.0, 2.0 / 3.0, 123.456789012, 0, 1e-9, -7, 8, 9};
    int32_t F[3] = {2, 0, 1};
    memcpy(m.V, V, sizeof V);
    memcpy(m.F, F, sizeof F);
    const char *p = tmp_path("w.obj");
    CHECK_OK(geo_mesh_write_obj(p, &m, &err), &err);
    char *got = uf_test_read_file(p, NULL);
    CHECK_STR(got, "# https://github.com/mikedh/trimesh\n"
                   "v 1.50000000 -0.00000000 0.66666667\n"
                   "v 123.45678901 0.00000000 0.00000000\n"
                   "v -7.00000000 8.00000000 9.00000000\n"
                   "f 3 1 2\n\n");
    free(got);
    m.rgba = calloc(12, 1);
    m.rgba[0] = 94; m.rgba[1] = 1; m.rgba[2] = 255;
    CHECK_OK(geo_mesh_write_obj(p, &m, &err), &err);
    got = uf_test_read_file(p, NULL);
    CHECK(got && strstr(got, "v 1.50000000 -0.00000000 0.66666667 0.36862745 0.00392157 1.00000000\n"));
    free(got);
    geo_mesh_free(&m);
}

/* ---- OFF ---------------------------------------------------------------------------------- */

static void off_should_read_coff_polygons_and_comments(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "# made by hand\nCOFF 5 2 0 # counts on the keyword line\n"
                       "0 0 0 255 0 0 255\n1 0 0 0 255 0 128\n1 1 0 0 0 255 255\n0 1 0 10 20 30 40\n"
                       "# a comment between vertices\n9 9 9 1 2 3 4\n4 0 1 2 3\n3 3 2 4 200 0 0\n";
    CHECK_OK(read_text("c.off", text, &m, &err), &err);
    CHECK_INT(m.nv, 5); /* the OFF reader keeps every vertex */
    CHECK_INT(m.nf, 3);
    CHECK_FACE(m, 0, 0, 1, 2);
    CHECK_FACE(m, 1, 2, 3, 0);
    CHECK_FACE(m, 2, 3, 2, 4);
    CHECK(m.rgba && m.rgba[4] == 0 && m.rgba[5] == 255 && m.rgba[7] == 128 && m.rgba[15] == 40);
    geo_mesh_free(&m);
}

static void off_bad_input_should_fail_with_file_and_line(void) {
    EXPECT_ERROR("b1.off", "OFF\n1000000000000 1 0\n0 0 0\n", 2, "1000000000000");
    EXPECT_ERROR("b2.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 4\n", 7, "out of range");
    EXPECT_ERROR("b3.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 6, "at least 3");
    EXPECT_ERROR("b4.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", 4, "non-finite");
    EXPECT_ERROR("b5.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 0, "after 1 of 2 faces");
    EXPECT_ERROR("b6.off", "NOTOFF\n3 1 0\n", 1, "expected 'OFF'");
    EXPECT_ERROR("b7.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", 6, "2 of its 3");
    EXPECT_ERROR("b8.off", "OFF\n2000000000 0 0\n", 2, "more than");
    EXPECT_ERROR("b9.off", "# only a comment\n", 0, "only comments");
    EXPECT_ERROR("b11.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 099999999999999999999999 2\n", 6, "expected a vertex index");
    char garbage[512];
    for (int i = 0; i < 512; i++) garbage[i] = (char)((i * 7919 + 13) % 256);
    expect_error("b10.off", garbage, sizeof garbage, 0, NULL);
    expect_error("b10.obj", garbage, sizeof garbage, 0, NULL);
    expect_error("b10.ply", garbage, sizeof garbage, 0, NULL);
}

static int cmp_ll(const void *a, const void *b) {
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

/* Independent scan of an OFF file: counts and χ = V_referenced − E + F by brute force. */
static void off_counts(const char *path, int *nv, int *nf, long *chi) {
    size_t n;
    char *s = uf_test_read_file(path, &n);
    char *save, *line = strtok_r(s, "\n", &save);
    int state = 0, v = 0, f = 0, iv = 0, jf = 0;
    int (*faces)[3] = NULL;
    while (line) {
        char *h = strchr(line, '#');
        if (h) *h = 0;
        int a, b, c, k;
        if (strspn(line, " \t\r") == strlen(line)) { line = strtok_r(NULL, "\n", &save); continue; }
        if (state == 0) state = 1;
        else if (state == 1) { sscanf(line, "%d %d", &v, &f); faces = calloc((size_t)f, sizeof *faces); state = 2; }
        else if (state == 2 && iv < v) iv++;
        else if (jf < f && sscanf(line, "%d %d %d %d", &k, &a, &b, &c) == 4) {
            faces[jf][0] = a; faces[jf][1] = b; faces[jf][2] = c; jf++;
        }
        line = strtok_r(NULL, "\n", &save);
    }
    char *used = calloc((size_t)v, 1);
    long nref = 0, ne = 0;
    long long *keys = malloc((size_t)f * 3 * sizeof *keys);
    for (int i = 0; i < f; i++)
        for (int j = 0; j < 3; j++) {
            int a = faces[i][j], b = faces[i][(j + 1) % 3];
            if (!used[a]) { used[a] = 1; nref++; }
            keys[3 * i + j] = a < b ? (long long)a * v + b : (long long)b * v + a;
        }
    qsort(keys, (size_t)f * 3, sizeof *keys, cmp_ll);
    for (long i = 0; i < 3L * f; i++) ne += i == 0 || keys[i] != keys[i - 1];
    *nv = v;
    *nf = f;
    *chi = nref - ne + f;
    free(keys); free(used); free(faces); free(s);
}

static void off_real_meshes_should_have_their_header_counts_and_triangles(void) {
    static const char *const kFiles[] = {"sphere966.off", "handle.off", "knot.off", "blobby_3cc.off"};
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++) {
        int nv, nf;
        long chi;
        off_counts(data_path(kFiles[i]), &nv, &nf, &chi);
        geo_mesh m;
        geo_mesh_init(&m);
        uf_error err;
        uf_error_clear(&err);
        CHECK_OK(geo_mesh_read(data_path(kFiles[i]), &m, &err), &err);
        CHECK_INT(m.nv, nv);
        CHECK_INT(m.nf, nf);
        CHECK_OK(geo_mesh_check(&m, &err), &err);
        geo_mesh_free(&m);
    }
}

/* ---- PLY ---------------------------------------------------------------------------------- */

typedef struct bytes { unsigned char b[4096]; size_t n; } bytes;

static void put(bytes *o, const void *p, size_t n, int big) {
    for (size_t i = 0; i < n; i++) o->b[o->n + i] = ((const unsigned char *)p)[big ? n - 1 - i : i];
    o->n += n;
}

static void put_str(bytes *o, const char *s) { memcpy(o->b + o->n, s, strlen(s)); o->n += strlen(s); }

/* A tetrahedron with a quad: float or double coordinates, uchar colours, int indices of
 * the given type and byte order, and an extra element "edge" in the middle. */
static void make_ply_counted(bytes *o, int big, int dbl, const char *itype, int int_count) {
    static const double V[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    o->n = 0;
    char hdr[1024];
    snprintf(hdr, sizeof hdr, "ply\nformat %s 1.0\ncomment test\nelement vertex 5\nproperty %s x\nproperty %s y\n"
             "property %s z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
             "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
             "element face 3\nproperty list %s %s vertex_indices\nproperty uchar flags\nend_header\n",
             big ? "binary_big_endian" : "binary_little_endian", dbl ? "double" : "float", dbl ? "double" : "float",
             dbl ? "double" : "float", int_count ? "int" : "uchar", itype);
    put_str(o, hdr);
    for (int i = 0; i < 5; i++) {
        for (int a = 0; a < 3; a++) {
            if (dbl) put(o, &V[i][a], 8, big);
            else { float f = (float)V[i][a]; put(o, &f, 4, big); }
        }
        unsigned char c[3] = {(unsigned char)(10 * i), (unsigned char)(20 * i), 255};
        put(o, c, 1, 0); put(o, c + 1, 1, 0); put(o, c + 2, 1, 0);
        float q = 0.5f * (float)i;
        put(o, &q, 4, big);
    }
    int32_t e[2] = {0, 1};
    put(o, &e[0], 4, big); put(o, &e[1], 4, big);
    static const int faces[3][4] = {{0, 1, 2, -1}, {0, 1, 3, -1}, {1, 2, 3, 4}};
    for (int i = 0; i < 3; i++) {
        unsigned char k = faces[i][3] < 0 ? 3 : 4;
        if (int_count) { int32_t k32 = k; put(o, &k32, 4, big); }
        else put(o, &k, 1, 0);
        for (int j = 0; j < k; j++) {
            if (strcmp(itype, "uchar") == 0) { unsigned char u = (unsigned char)faces[i][j]; put(o, &u, 1, 0); }
            else { int32_t v = faces[i][j]; put(o, &v, 4, big); }
        }
        unsigned char flag = 7;
        put(o, &flag, 1, 0);
    }
}

static void make_ply(bytes *o, int big, int dbl, const char *itype) {
    make_ply_counted(o, big, dbl, itype, 0);
}

static void check_ply_tetra(const geo_mesh *m) {
    CHECK_INT(m->nv, 5);
    CHECK_INT(m->nf, 4);
    CHECK_NEAR(m->V[3 * 4 + 2], 1, 0);
    CHECK_NEAR(m->V[3 * 1 + 0], 1, 0);
    CHECK_FACE(*m, 2, 1, 2, 3);
    CHECK_FACE(*m, 3, 3, 4, 1);
    CHECK(m->rgba && m->rgba[4 * 3] == 30 && m->rgba[4 * 3 + 1] == 60 && m->rgba[4 * 3 + 3] == 255);
    const double *q = geo_mesh_scalar(m, "quality");
    CHECK(q && q[3] == 1.5);
}

static void ply_binary_should_read_both_endiannesses_and_index_types(void) {
    static const char *const kTypes[] = {"int", "uint", "int32", "uint32", "uchar"};
    for (int big = 0; big < 2; big++)
        for (int dbl = 0; dbl < 2; dbl++)
            for (size_t t = 0; t < sizeof kTypes / sizeof kTypes[0]; t++) {
                bytes o;
                make_ply(&o, big, dbl, kTypes[t]);
                geo_mesh m;
                geo_mesh_init(&m);
                uf_error err;
                uf_error_clear(&err);
                CHECK_OK(geo_mesh_read(write_bytes("b.ply", o.b, o.n), &m, &err), &err);
                check_ply_tetra(&m);
                geo_mesh_free(&m);
                make_ply_counted(&o, big, dbl, kTypes[t], 1); /* list int int */
                CHECK_OK(geo_mesh_read(write_bytes("c.ply", o.b, o.n), &m, &err), &err);
                check_ply_tetra(&m);
                geo_mesh_free(&m);
            }
}

static void ply_ascii_should_read_crlf_and_float_colours(void) {
    geo_mesh m;
    uf_error err;
    const char *text = "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
                       "property float z\r\nproperty float red\r\nproperty float green\r\nproperty float blue\r\n"
                       "element face 1\r\nproperty list uchar int vertex_index\r\nend_header\r\n"
                       "0 0 0 0.36862745 0 1\r\n1 0 0 0 0 0\r\n0 1 0 1 1 1\r\n3 0 1 2\r\n";
    CHECK_OK(read_text("a.ply", text, &m, &err), &err);
    CHECK_INT(m.nv, 3);
    CHECK_INT(m.nf, 1);
    CHECK(m.rgba && m.rgba[0] == 94 && m.rgba[2] == 255);
    geo_mesh_free(&m);
}

static void ply_bad_input_should_fail_with_line_or_byte(void) {
    EXPECT_ERROR("p1.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nend_header\n", 3, "1000000000000");
    EXPECT_ERROR("p2.ply", "ply\nformat ascii 1.0\nelement vertex 100000\nproperty float x\nproperty float y\n"
                 "property float z\nend_header\n0 0 0\n", 3, "only");
    EXPECT_ERROR("p3.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 13, "out of range");
    EXPECT_ERROR("p4.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", 11, "non-finite");
    EXPECT_ERROR("p5.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 13, "at least 3");
    EXPECT_ERROR("p6.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n", 3, "'x'");
    EXPECT_ERROR("p7.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", 2, "unknown PLY format");
    EXPECT_ERROR("p8.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", 0, "end_header");
    EXPECT_ERROR("p9.ply", "plyx\n", 1, "not a PLY");
    bytes o;
    make_ply(&o, 0, 1, "int");
    expect_error("p10.ply", (const char *)o.b, o.n - 5, 0, "truncated at byte");
    /* the face list count claims 200 corners in a file with a few bytes left */
    make_ply(&o, 0, 0, "int");
    o.b[o.n - 18] = 200;
    expect_error("p11.ply", (const char *)o.b, o.n, 0, NULL);
}

/* ---- round trips ---------------------------------------------------------------------------- */

static void make_mesh(geo_mesh *m, int coloured) {
    uf_error err;
    uf_error_clear(&err);
    geo_mesh_init(m);
    geo_mesh_alloc(m, 40, 60, &err);
    for (int i = 0; i < 120; i++) m->V[i] = sin(1.3 * i) * 100.0 + 1e-7 * i;
    for (int f = 0; f < 60; f++) {
        m->F[3 * f] = f % 40;
        m->F[3 * f + 1] = (f + 1) % 40;
        m->F[3 * f + 2] = (f + 7) % 40;
    }
    if (coloured) {
        m->rgba = malloc(160);
        for (int i = 0; i < 160; i++) m->rgba[i] = (uint8_t)(i % 4 == 3 ? 255 : (i * 37) % 256);
    }
    double s[40];
    for (int i = 0; i < 40; i++) s[i] = cos(i) / 3.0;
    geo_mesh_set_scalar(m, "H", s, &err);
}

static void ply_write_then_read_should_give_back_the_same_mesh_and_bytes(void) {
    geo_mesh a, b;
    make_mesh(&a, 1);
    geo_mesh_init(&b);
    uf_error err;
    uf_error_clear(&err);
    const char *p = tmp_path("rt.ply");
    CHECK_OK(geo_mesh_write_ply(p, &a, &err), &err);
    CHECK_OK(geo_mesh_read(p, &b, &err), &err);
    CHECK_INT(b.nv, a.nv);
    CHECK_INT(b.nf, a.nf);
    CHECK(memcmp(a.V, b.V, 120 * sizeof(double)) == 0);
    CHECK(memcmp(a.F, b.F, 180 * sizeof(int32_t)) == 0);
    CHECK(b.rgba && memcmp(a.rgba, b.rgba, 160) == 0);
    CHECK(b.n_scalars == 1 && geo_mesh_scalar(&b, "H") && memcmp(geo_mesh_scalar(&b, "H"), a.scalars[0], 40 * sizeof(double)) == 0);
    size_t n1, n2;
    char *s1 = uf_test_read_file(p, &n1);
    CHECK_OK(geo_mesh_write_ply(tmp_path("rt2.ply"), &b, &err), &err);
    char *s2 = uf_test_read_file(tmp_path("rt2.ply"), &n2);
    CHECK(n1 == n2 && memcmp(s1, s2, n1) == 0);
    CHECK_INT(n1, strlen(s1) + 40 * (24 + 4 + 8) + 60 * 13); /* header text, then exactly the rows */
    free(s1); free(s2);
    geo_mesh_free(&a);
    geo_mesh_free(&b);
}

static void obj_and_off_write_then_read_should_give_back_the_mesh(void) {
    for (int coloured = 0; coloured < 2; coloured++) {
        geo_mesh a, b;
        make_mesh(&a, coloured);
        geo_mesh_init(&b);
        uf_error err;
        uf_error_clear(&err);
        char po[4096], pf[4096];
        snprintf(po, sizeof po, "%s", tmp_path("rt.obj"));
        snprintf(pf, sizeof pf, "%s", tmp_path("rt.off"));
        CHECK_OK(geo_mesh_write_obj(po, &a, &err), &err);
        CHECK_OK(geo_mesh_read(po, &b, &err), &err);
        CHECK_INT(b.nv, a.nv); /* every vertex is referenced by make_mesh's faces */
        if (b.nv != a.nv) { geo_mesh_free(&a); geo_mesh_free(&b); return; }
        CHECK(memcmp(a.F, b.F, 180 * sizeof(int32_t)) == 0);
        for (int i = 0; i < 120; i++) CHECK_NEAR(b.V[i], a.V[i], 5.0001e-9);
        for (int i = 0; coloured && i < 160; i++) CHECK_INT(b.rgba[i], a.rgba[i]);
        CHECK(coloured == (b.rgba != NULL));
        CHECK_OK(geo_mesh_write_off(pf, &a, &err), &err);
        CHECK_OK(geo_mesh_read(pf, &b, &err), &err);
        CHECK(b.nv == a.nv && memcmp(a.V, b.V, 120 * sizeof(double)) == 0);
        CHECK(memcmp(a.F, b.F, 180 * sizeof(int32_t)) == 0);
        for (int i = 0; coloured && i < 160; i++) CHECK_INT(b.rgba[i], a.rgba[i]);
        geo_mesh_free(&a);
        geo_mesh_free(&b);
    }
}

static void obj_real_mesh_should_have_its_line_counts_and_first_vertex(void) {
    const char *p = data_path("lamellipodia_protrusion_01.obj");
    size_t n;
    char *s = uf_test_read_file(p, &n);
    int nv = 0, nf = 0;
    double x0[6] = {0};
    for (char *q = s; q && *q; q = strchr(q, '\n') ? strchr(q, '\n') + 1 : NULL) {
        if (q[0] == 'v' && q[1] == ' ' && nv++ == 0)
            sscanf(q + 2, "%lf %lf %lf %lf %lf %lf", &x0[0], &x0[1], &x0[2], &x0[3], &x0[4], &x0[5]);
        if (q[0] == 'f' && q[1] == ' ') nf++;
    }
    free(s);
    geo_mesh m;
    geo_mesh_init(&m);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_read(p, &m, &err), &err);
    CHECK_INT(m.nv, nv);
    CHECK_INT(m.nf, nf);
    CHECK_NEAR(m.V[0], x0[0], 0);
    CHECK_NEAR(m.V[2], x0[2], 0);
    CHECK(m.rgba && m.rgba[0] == (int)nearbyint(255 * x0[3]) && m.rgba[2] == (int)nearbyint(255 * x0[5]));
    geo_mesh_free(&m);
}

static void publish_conversion_should_write_each_format_from_the_canonical_ply(void) {
    geo_mesh a, b;
    make_mesh(&a, 1);
    geo_mesh_init(&b);
    uf_error err;
    uf_error_clear(&err);
    char src[4096], obj[4096], direct[4096];
    snprintf(src, sizeof src, "%s", tmp_path("canon.ply"));
    snprintf(obj, sizeof obj, "%s", tmp_path("pub.obj"));
    snprintf(direct, sizeof direct, "%s", tmp_path("direct.obj"));
    CHECK_OK(geo_mesh_write_ply(src, &a, &err), &err);
    CHECK_OK(uf_convert_mesh(src, obj, "obj", &err), &err);
    CHECK_OK(geo_mesh_write_obj(direct, &a, &err), &err);
    size_t n1, n2;
    char *s1 = uf_test_read_file(obj, &n1), *s2 = uf_test_read_file(direct, &n2);
    CHECK(s1 && s2 && n1 == n2 && memcmp(s1, s2, n1) == 0);
    free(s1);
    free(s2);
    CHECK_OK(uf_convert_mesh(src, tmp_path("pub.off"), "off", &err), &err);
    CHECK_OK(geo_mesh_read(tmp_path("pub.off"), &b, &err), &err);
    CHECK(b.nv == a.nv && memcmp(a.V, b.V, 120 * sizeof(double)) == 0);
    CHECK_INT(uf_convert_mesh(src, tmp_path("pub.stl"), "stl", &err), UF_EINVAL);
    CHECK(strstr(err.msg, "'.stl'") != NULL);
    geo_mesh_free(&a);
    geo_mesh_free(&b);
}

static void mesh_check_should_catch_bad_indices_values_and_names(void) {
    geo_mesh m;
    make_mesh(&m, 0);
    uf_error err;
    uf_error_clear(&err);
    CHECK_OK(geo_mesh_check(&m, &err), &err);
    m.F[7] = 40;
    CHECK_INT(geo_mesh_check(&m, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "face 2") != NULL);
    m.F[7] = 3;
    m.V[5] = NAN;
    uf_error_clear(&err);
    CHECK_INT(geo_mesh_write_ply(tmp_path("nan.ply"), &m, &err), UF_EINVAL);
    CHECK(strstr(err.msg, "vertex 1") != NULL);
    m.V[5] = 0;
    double s[40] = {0};
    uf_error_clear(&err);
    CHECK_INT(geo_mesh_set_scalar(&m, "mean curvature", s, &err), UF_EINVAL);
    s[0] = 7;
    CHECK_OK(geo_mesh_set_scalar(&m, "H", s, &err), &err); /* replaces */
    CHECK_INT(m.n_scalars, 1);
    CHECK_NEAR(geo_mesh_scalar(&m, "H")[0], 7, 0);
    CHECK(geo_mesh_scalar(&m, "K") == NULL);
    geo_mesh_free(&m);
    geo_mesh_free(&m); /* twice: free leaves an empty mesh */
    geo_mesh_free(NULL);
}

static void read_should_refuse_unknown_extensions(void) {
    EXPECT_ERROR("x.stl", "solid x\n", 0, "extension");
}

int main(void) {
    UF_RUN(obj_quad_should_split_into_abc_and_cda);
    UF_RUN(obj_pentagon_should_become_a_fan_from_its_first_corner);
    UF_RUN(obj_should_read_all_four_corner_forms);
    UF_RUN(obj_negative_indices_should_count_back_from_the_last_vertex_above);
    UF_RUN(obj_should_keep_only_referenced_vertices_in_file_order);
    UF_RUN(obj_duplicated_vertex_should_not_be_merged);
    UF_RUN(obj_should_accept_comments_crlf_and_continuations);
    UF_RUN(obj_colours_should_round_like_trimesh_to_rgba);
    UF_RUN(obj_bad_input_should_fail_with_file_and_line);
    UF_RUN(obj_writer_should_match_trimesh_export_text);
    UF_RUN(obj_real_mesh_should_have_its_line_counts_and_first_vertex);
    UF_RUN(off_should_read_coff_polygons_and_comments);
    UF_RUN(off_bad_input_should_fail_with_file_and_line);
    UF_RUN(off_real_meshes_should_have_their_header_counts_and_triangles);
    UF_RUN(ply_binary_should_read_both_endiannesses_and_index_types);
    UF_RUN(ply_ascii_should_read_crlf_and_float_colours);
    UF_RUN(ply_bad_input_should_fail_with_line_or_byte);
    UF_RUN(ply_write_then_read_should_give_back_the_same_mesh_and_bytes);
    UF_RUN(obj_and_off_write_then_read_should_give_back_the_mesh);
    UF_RUN(publish_conversion_should_write_each_format_from_the_canonical_ply);
    UF_RUN(mesh_check_should_catch_bad_indices_values_and_names);
    UF_RUN(read_should_refuse_unknown_extensions);
    return uf_test_done();
}
