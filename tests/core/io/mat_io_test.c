/* tests/core/io/mat_io_test.c: MAT v5 records: round trips, deterministic bytes, scipy reading
 * what we write, our reading what scipy wrote (the oracle files), and the .json form. */
#include "stages/core/io/mat_io.h"

#include <matio.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include "stages/core/io/record_json.h"
#include "stages/glue/artifact.h"
#include "tests/test.h"

static int have_python(const char *module) {
    char cmd[256];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 -c 'import %s' >/dev/null 2>&1", module);
    return system(cmd) == 0;
}

static char *path_in(const char *dir, const char *name) {
    char *p = malloc(strlen(dir) + strlen(name) + 2);
    sprintf(p, "%s/%s", dir, name);
    return p;
}

/* Every class, an N-d array (0..23 in column-major order), an empty array, a nested struct,
 * a non-ASCII string. */
static geo_record *sample_record(void) {
    uf_error err = {0};
    geo_record *r = geo_record_new();
    double a[24];
    for (int i = 0; i < 24; i++) a[i] = i + 0.5;
    const size_t d3[3] = {2, 3, 4}, d2[2] = {2, 3}, e[2] = {1, 0};
    geo_record_add(r, "nd", GEO_CLASS_DOUBLE, 3, d3, a, &err);
    float s[6] = {0.1f, -2, 3, 4, 5, 6};
    geo_record_add(r, "single", GEO_CLASS_SINGLE, 2, d2, s, &err);
    int8_t i8[6] = {-128, -1, 0, 1, 2, 127};
    geo_record_add(r, "i8", GEO_CLASS_INT8, 2, d2, i8, &err);
    uint8_t u8[6] = {0, 1, 2, 3, 254, 255};
    geo_record_add(r, "u8", GEO_CLASS_UINT8, 2, d2, u8, &err);
    int16_t i16[6] = {-32768, -1, 0, 1, 2, 32767};
    geo_record_add(r, "i16", GEO_CLASS_INT16, 2, d2, i16, &err);
    uint16_t u16[6] = {0, 1, 2, 3, 4, 65535};
    geo_record_add(r, "u16", GEO_CLASS_UINT16, 2, d2, u16, &err);
    int32_t i32[6] = {INT32_MIN, -1, 0, 1, 2, INT32_MAX};
    geo_record_add(r, "i32", GEO_CLASS_INT32, 2, d2, i32, &err);
    uint32_t u32[6] = {0, 1, 2, 3, 4, UINT32_MAX};
    geo_record_add(r, "u32", GEO_CLASS_UINT32, 2, d2, u32, &err);
    int64_t i64[6] = {INT64_MIN, -1, 0, 1, 2, INT64_MAX};
    geo_record_add(r, "i64", GEO_CLASS_INT64, 2, d2, i64, &err);
    uint64_t u64[6] = {0, 1, 2, 3, 4, UINT64_MAX};
    geo_record_add(r, "u64", GEO_CLASS_UINT64, 2, d2, u64, &err);
    uint8_t l[6] = {1, 0, 1, 1, 0, 0};
    geo_record_add(r, "logical", GEO_CLASS_LOGICAL, 2, d2, l, &err);
    geo_record_add(r, "empty", GEO_CLASS_INT64, 2, e, NULL, &err);
    geo_record_add_string(r, "name", "bleb_cell", &err);
    geo_record_add_string(r, "unit", "\xc2\xb5m \xe2\x86\x92 x", &err);
    geo_record_add_double(r, "voxel_size", 0.16, &err);
    geo_record *sub = geo_record_new(), *subsub = geo_record_new();
    geo_record_add_int64(subsub, "ind", 6, &err);
    geo_record_add_struct(sub, "inner", subsub, &err);
    geo_record_add_logical(sub, "ok", 1, &err);
    geo_record_add_struct(r, "meta", sub, &err);
    CHECK_INT(err.code, 0);
    CHECK_INT(r->n, 16);
    return r;
}

static int fields_equal(const geo_field *a, const geo_field *b);

static int records_equal(const geo_record *a, const geo_record *b) {
    if (a->n != b->n) return 0;
    for (size_t i = 0; i < a->n; i++)
        if (!fields_equal(&a->fields[i], &b->fields[i])) return 0;
    return 1;
}

static int fields_equal(const geo_field *a, const geo_field *b) {
    if (strcmp(a->name, b->name) || a->cls != b->cls || a->rank != b->rank) {
        fprintf(stderr, "field '%s' vs '%s': class %d/%d rank %d/%d\n", a->name, b->name,
                (int)a->cls, (int)b->cls, a->rank, b->rank);
        return 0;
    }
    for (int k = 0; k < a->rank; k++)
        if (a->dims[k] != b->dims[k]) return 0;
    if (a->cls == GEO_CLASS_STRUCT) return records_equal(a->sub, b->sub);
    if (a->cls == GEO_CLASS_CHAR) return !strcmp(a->data, b->data);
    size_t n = 0;
    geo_field_count(a, &n, NULL);
    return !n || !memcmp(a->data, b->data, n * geo_class_size(a->cls));
}

static void every_class_should_round_trip_exactly(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "r.mat");
    uf_error err = {0};
    geo_record *r = sample_record();
    CHECK_OK(geo_record_write_mat(p, r, &err), &err);
    geo_record *back = geo_record_read_mat(p, &err);
    CHECK_OK(back ? 0 : err.code, &err);
    if (back) CHECK(records_equal(r, back));
    if (back) CHECK_STR(geo_record_get(back, "unit")->data, "\xc2\xb5m \xe2\x86\x92 x");
    geo_record_free(back);
    /* a character outside the BMP (a UTF-16 surrogate pair) and the empty string */
    geo_record_add_string(r, "emoji", "a\xf0\x9f\x98\x80" "b", &err);
    geo_record_add_string(r, "none", "", &err);
    CHECK_OK(geo_record_write_mat(p, r, &err), &err);
    back = geo_record_read_mat(p, &err);
    CHECK_OK(back ? 0 : err.code, &err);
    if (back) CHECK_STR(geo_record_get(back, "emoji")->data, "a\xf0\x9f\x98\x80" "b");
    if (back) CHECK_STR(geo_record_get(back, "none")->data, "");
    geo_record_free(back);
    geo_record_free(r);
    free(p);
    free(dir);
}

static void two_writes_should_give_identical_bytes_with_a_dateless_header(void) {
    char *dir = uf_test_tmpdir(), *p1 = path_in(dir, "a.mat"), *p2 = path_in(dir, "b.mat");
    uf_error err = {0};
    geo_record *r = sample_record();
    CHECK_OK(geo_record_write_mat(p1, r, &err), &err);
    CHECK_OK(geo_record_write_mat(p2, r, &err), &err);
    size_t n1 = 0, n2 = 0;
    char *b1 = uf_test_read_file(p1, &n1), *b2 = uf_test_read_file(p2, &n2);
    CHECK(b1 && b2 && n1 == n2 && n1 > 128 && !memcmp(b1, b2, n1));
    if (b1 && n1 > 128) {
        const char *want = "MATLAB 5.0 MAT-file, written by unwrapflow";
        CHECK(!memcmp(b1, want, strlen(want)));
        for (size_t i = strlen(want); i < 116; i++) CHECK(b1[i] == 0 || b1[i] == ' ');
        CHECK(b1[124] == 0x00 && b1[125] == 0x01 && b1[126] == 'I' && b1[127] == 'M');
    }
    free(b1);
    free(b2);
    geo_record_free(r);
    free(p1);
    free(p2);
    free(dir);
}

static const char kScipyCheck[] =
    "import sys, numpy as np, scipy.io as sio\n"
    "d = sio.loadmat(sys.argv[1])\n"
    "def eq(k, want, dt):\n"
    "    a = d[k]\n"
    "    if a.dtype != np.dtype(dt) or a.shape != np.shape(want) or not np.array_equal(a, want):\n"
    "        print('mismatch', k, a.dtype, a.shape, a); sys.exit(1)\n"
    "eq('nd', (np.arange(24) + 0.5).reshape((2, 3, 4), order='F'), 'f8')\n"
    "eq('single', np.array([0.1, -2, 3, 4, 5, 6], 'f4').reshape((2, 3), order='F'), 'f4')\n"
    "for k, dt in [('i8','i1'),('u8','u1'),('i16','i2'),('u16','u2'),('i32','i4'),('u32','u4'),('i64','i8'),('u64','u8')]:\n"
    "    info = np.iinfo(dt)\n"
    "    lo = [info.min, -1, 0, 1, 2, info.max] if info.min < 0 else [0, 1, 2, 3, 4, info.max]\n"
    "    if k == 'u8': lo = [0, 1, 2, 3, 254, 255]\n"
    "    eq(k, np.array(lo, dt).reshape((2, 3), order='F'), dt)\n"
    "eq('logical', np.array([1, 0, 1, 1, 0, 0], 'u1').reshape((2, 3), order='F'), 'u1')  # scipy keeps logical as uint8\n"
    "eq('empty', np.zeros((1, 0), 'i8'), 'i8')\n"
    "eq('voxel_size', np.array([[0.16]]), 'f8')\n"
    "if d['name'][0] != 'bleb_cell': print('name', d['name']); sys.exit(1)\n"
    "u = sio.loadmat(sys.argv[1], uint16_codec='utf-16-le')['unit']\n"
    "if u[0] != '\\u00b5m \\u2192 x': print('unit', u); sys.exit(1)\n"
    "m = d['meta'][0, 0]\n"
    "if m['ok'][0, 0] != 1 or m['inner'][0, 0]['ind'][0, 0] != 6 or m['inner'][0, 0]['ind'].dtype != np.int64:\n"
    "    print('meta', m); sys.exit(1)\n"
    "if list(k for k in d if not k.startswith('__')) != ['nd','single','i8','u8','i16','u16','i32','u32','i64','u64','logical','empty','name','unit','voxel_size','meta']:\n"
    "    print('order', list(d)); sys.exit(1)\n";

static void scipy_loadmat_should_read_back_shapes_classes_and_values(void) {
    if (!have_python("scipy.io")) { uf_test_skip("/usr/bin/python3 with scipy not found"); return; }
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "r.mat"), *py = path_in(dir, "check.py");
    uf_error err = {0};
    geo_record *r = sample_record();
    CHECK_OK(geo_record_write_mat(p, r, &err), &err);
    FILE *f = fopen(py, "w");
    fputs(kScipyCheck, f);
    fclose(f);
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s", py, p);
    CHECK_INT(system(cmd), 0);
    geo_record_free(r);
    free(p);
    free(py);
    free(dir);
}

/* The oracle's files were written by scipy.io.savemat in u-Unwrap3D's run. */
static void oracle_files_written_by_scipy_should_read_with_their_shapes(void) {
    char path[4096];
    uf_error err = {0};
    snprintf(path, sizeof path, "%s/reference/oracle/blobby_vox/step0_surf_H.mat", uf_test_shared_dir());
    geo_record *h = geo_record_read_mat(path, &err);
    if (!h && err.code == UF_EIO) { uf_test_skip("oracle files not found"); return; }
    CHECK_OK(h ? 0 : err.code, &err);
    const geo_field *f = h ? geo_record_get(h, "surf_H") : NULL;
    CHECK(f && f->cls == GEO_CLASS_DOUBLE && f->rank == 2 && f->dims[0] == 1 && f->dims[1] == 2027);
    geo_record_free(h);

    snprintf(path, sizeof path, "%s/reference/oracle/blobby_vox/step1_cMCF.mat", uf_test_shared_dir());
    geo_record *c = geo_record_read_mat(path, &err);
    CHECK_OK(c ? 0 : err.code, &err);
    if (!c) return;
    const geo_field *u = geo_record_get(c, "Usteps"), *fa = geo_record_get(c, "faces"),
                    *ind = geo_record_get(c, "ind"), *inds = geo_record_get(c, "inds"),
                    *v = geo_record_get(c, "cMCF_vertices");
    CHECK(u && u->cls == GEO_CLASS_DOUBLE && u->rank == 3 && u->dims[0] == 2027 &&
          u->dims[1] == 3 && u->dims[2] == 51);
    CHECK(fa && fa->cls == GEO_CLASS_INT64 && fa->dims[0] == 4050 && fa->dims[1] == 3);
    CHECK(ind && ind->cls == GEO_CLASS_INT64 && ind->dims[0] == 1 && ind->dims[1] == 1);
    CHECK(inds && inds->cls == GEO_CLASS_INT64 && inds->dims[0] == 1 && inds->dims[1] == 4);
    CHECK(v && v->dims[0] == 2027 && v->dims[1] == 3);
    if (u && fa && ind && v && u->rank == 3) {
        /* column-major layout: cMCF_vertices[i,j] == Usteps[i,j,ind] element for element */
        const int64_t k = ((const int64_t *)ind->data)[0];
        const double *U = u->data, *V = v->data;
        int bad = 0;
        for (size_t j = 0; j < 3; j++)
            for (size_t i = 0; i < 2027; i++)
                bad += V[i + 2027 * j] != U[i + 2027 * (j + 3 * (size_t)k)];
        CHECK_INT(bad, 0);
        const int64_t *F = fa->data;
        int64_t lo = F[0], hi = F[0];
        for (size_t i = 0; i < 4050 * 3; i++) { lo = F[i] < lo ? F[i] : lo; hi = F[i] > hi ? F[i] : hi; }
        CHECK_INT(lo, 0);
        CHECK_INT(hi, 2026);
    }
    geo_record_free(c);
}

/* Every MAT file of the oracle (N-d doubles, uint8 images, int64 rows) reads, and the two
 * meshes' per-vertex rows have their vertex counts. */
static void every_oracle_file_should_read(void) {
    static const char *const kFiles[] = {
        "blobby_vox/MCF_convergence_measures.mat", "blobby_vox/step0_input_mesh.mat",
        "blobby_vox/step0_mesh_S_binary.mat", "blobby_vox/step1_Sref_binary.mat",
        "blobby_vox/step2_tutte.mat", "blobby_vox/step3_area_relax.mat", "blobby_vox/step4_uv.mat",
        "knot_vox/MCF_convergence_measures.mat", "knot_vox/step0_input_mesh.mat",
        "knot_vox/step0_mesh_S_binary.mat", "knot_vox/step0_surf_H.mat", "knot_vox/step1_cMCF.mat"};
    char path[4096];
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++) {
        uf_error err = {0};
        snprintf(path, sizeof path, "%s/reference/oracle/%s", uf_test_shared_dir(), kFiles[i]);
        geo_record *r = geo_record_read_mat(path, &err);
        if (!r && err.code == UF_EIO) { uf_test_skip("oracle files not found"); return; }
        if (!r) uf_test_fail_(__FILE__, __LINE__, "%s: %s", kFiles[i], err.msg);
        if (r && !strcmp(kFiles[i], "knot_vox/step0_surf_H.mat")) {
            const geo_field *f = geo_record_get(r, "surf_H");
            CHECK(f && f->dims[0] == 1 && f->dims[1] == 2080);
        }
        if (r && !strcmp(kFiles[i], "blobby_vox/step4_uv.mat")) {
            const geo_field *f = geo_record_get(r, "uv_H_color");
            CHECK(f && f->cls == GEO_CLASS_UINT8 && f->rank == 3 && f->dims[0] == 256 &&
                  f->dims[1] == 230 && f->dims[2] == 3);
        }
        geo_record_free(r);
    }
}

static void bad_files_should_fail_with_clear_errors(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "junk.mat"), *q = path_in(dir, "none.mat");
    uf_error err = {0};
    CHECK(geo_record_read_mat(q, &err) == NULL);
    CHECK_INT(err.code, UF_EIO);
    CHECK(strstr(err.msg, "none.mat") != NULL);
    FILE *f = fopen(p, "w");
    fputs("this is not a mat file at all, but it is long enough to have a header ......."
          "..................................................................", f);
    fclose(f);
    uf_error_clear(&err);
    CHECK(geo_record_read_mat(p, &err) == NULL);
    CHECK(err.code == UF_EINVAL);
    uf_error_clear(&err);
    geo_record *r = geo_record_new();
    CHECK(geo_record_write_mat("/nonexistent-dir/x.mat", r, &err) == UF_EIO);
    geo_record_free(r);
    free(p);
    free(q);
    free(dir);
}

/* The files matio choked on (its v4 fallback allocating what a header field says, an 8 GiB
 * Mat_GetDir, a v5 file it read for minutes; found by fuzz_mat) are refused before matio, at
 * once, with the file named. */
static void files_matio_choked_on_should_be_refused_first(void) {
    static const char *const kFiles[] = {"matio-getdir-oom.mat", "matio-v4-fallback-oom.mat",
                                         "matio-v4-fallback-timeout.mat", "matio-v5-timeout.mat"};
    for (size_t i = 0; i < sizeof kFiles / sizeof kFiles[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/tests/fuzz/corpus/mat/%s", uf_test_source_dir(), kFiles[i]);
        uf_error err = {0};
        geo_record *r = geo_record_read_mat(path, &err);
        CHECK(r == NULL);
        CHECK_INT(err.code, UF_EINVAL);
        CHECK(strstr(err.msg, kFiles[i]) != NULL);
        geo_record_free(r);
    }
}

/* One double scalar x = 2.5 as a v5 file in the given byte order (big: 'MI'), by hand. */
static void write_scalar_file(const char *path, int big) {
    uint8_t b[128 + 64];
    memset(b, ' ', 116);
    memcpy(b, "MATLAB 5.0 MAT-file", 19);
    memset(b + 116, 0, 12);
    uint32_t words[] = {14, 56, 6, 8, 6, 0, 5, 8, 1, 1, (1u << 16) | 1};
    uint8_t *q = b + 128;
    for (size_t k = 0; k < sizeof words / sizeof words[0]; k++, q += 4) {
        uint32_t w = big ? __builtin_bswap32(words[k]) : words[k];
        memcpy(q, &w, 4);
    }
    memcpy(q, "x\0\0\0", 4), q += 4;
    uint32_t t[2] = {9, 8};
    for (int k = 0; k < 2; k++, q += 4) {
        uint32_t w = big ? __builtin_bswap32(t[k]) : t[k];
        memcpy(q, &w, 4);
    }
    double x = 2.5;
    uint64_t u;
    memcpy(&u, &x, 8);
    if (big) u = __builtin_bswap64(u);
    memcpy(q, &u, 8);
    uint16_t ver = big ? 0x0001 : 0x0100;
    memcpy(b + 124, &ver, 2);
    memcpy(b + 126, big ? "MI" : "IM", 2);
    FILE *f = fopen(path, "wb");
    fwrite(b, 1, sizeof b, f);
    fclose(f);
}

/* The check accepts what matio reads: both byte orders, compressed variables (matio writes
 * them as MATLAB's default -v7 does), and every truncation of a valid file is an error or a
 * record of the variables that remain, never a crash. */
static void valid_files_should_pass_the_check_and_truncations_fail_cleanly(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "s.mat"), *z = path_in(dir, "z.mat"), *t = path_in(dir, "t.mat");
    for (int big = 0; big <= 1; big++) {
        write_scalar_file(p, big);
        uf_error err = {0};
        geo_record *r = geo_record_read_mat(p, &err);
        CHECK_OK(r ? 0 : err.code, &err);
        const geo_field *x = r ? geo_record_get(r, "x") : NULL;
        CHECK(x && x->cls == GEO_CLASS_DOUBLE && ((const double *)x->data)[0] == 2.5);
        geo_record_free(r);
    }
    mat_t *mat = Mat_CreateVer(z, "MATLAB 5.0 MAT-file", MAT_FT_MAT5);
    double a[6] = {1, 2, 3, 4, 5, 6};
    size_t d[2] = {2, 3}, d1[2] = {1, 1};
    matvar_t *v = Mat_VarCreate("a", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d, a, 0);
    const char *fields[] = {"k", NULL};
    matvar_t *st = Mat_VarCreateStruct2("meta", 2, d1, fields);
    double k = 7;
    Mat_VarSetStructFieldByName(st, "k", 0, Mat_VarCreate("k", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d1, &k, 0));
    CHECK_INT(Mat_VarWrite(mat, v, MAT_COMPRESSION_ZLIB), 0);
    CHECK_INT(Mat_VarWrite(mat, st, MAT_COMPRESSION_ZLIB), 0);
    Mat_VarFree(v), Mat_VarFree(st), Mat_Close(mat);
    uf_error err = {0};
    geo_record *r = geo_record_read_mat(z, &err);
    CHECK_OK(r ? 0 : err.code, &err);
    const geo_field *fa = r ? geo_record_get(r, "a") : NULL, *fm = r ? geo_record_get(r, "meta") : NULL;
    CHECK(fa && fa->dims[0] == 2 && fa->dims[1] == 3 && !memcmp(fa->data, a, sizeof a));
    const geo_field *fk = fm && fm->cls == GEO_CLASS_STRUCT ? geo_record_get(fm->sub, "k") : NULL;
    CHECK(fk && ((const double *)fk->data)[0] == 7);
    geo_record_free(r);
    /* every truncation of the compressed file and of a file of every class we write */
    geo_record *sample = sample_record();
    CHECK_OK(geo_record_write_mat(p, sample, &err), &err);
    geo_record_free(sample);
    const char *srcs[] = {z, p};
    for (int s = 0; s < 2; s++) {
        size_t n = 0;
        char *bytes = uf_test_read_file(srcs[s], &n);
        int crashed = 0;
        for (size_t len = 0; bytes && len < n; len += len < 256 ? 1 : 7) {
            FILE *f = fopen(t, "wb");
            fwrite(bytes, 1, len, f);
            fclose(f);
            uf_error_clear(&err);
            geo_record *q = geo_record_read_mat(t, &err);
            crashed += !q && !(err.code < 0 && err.msg[0]);
            geo_record_free(q);
        }
        CHECK_INT(crashed, 0);
        free(bytes);
    }
    remove(p), remove(z), remove(t);
    free(p), free(z), free(t), rmdir(dir), free(dir);
}

static const char kJsonCheck[] =
    "import sys, json, math\n"
    "d = json.load(open(sys.argv[1]))\n"
    "want = {'h': 0.1, 'row': [1, 2.5, None, -1e-300], 'mat': [[1, 3, 5], [2, 4, 6]],\n"
    "        'f': 0.1, 'n': -9007199254740993, 'flag': True, 's': 'a \"q\" \\\\ \\n \\u00b5',\n"
    "        'empty': [], 'sub': {'x': 3, 'inner': {}}}\n"
    "if d != want or list(d) != list(want): print(d); sys.exit(1)\n";

static void json_should_squeeze_nest_row_major_and_keep_field_order(void) {
    char *dir = uf_test_tmpdir(), *p = path_in(dir, "r.json"), *py = path_in(dir, "c.py");
    uf_error err = {0};
    geo_record *r = geo_record_new();
    geo_record_add_double(r, "h", 0.1, &err);
    const double row[4] = {1, 2.5, NAN, -1e-300};
    geo_record_add_row(r, "row", row, 4, &err);
    const double m[6] = {1, 2, 3, 4, 5, 6};
    const size_t d2[2] = {2, 3}, one[2] = {1, 1}, e[2] = {0, 3};
    geo_record_add(r, "mat", GEO_CLASS_DOUBLE, 2, d2, m, &err);
    const float f = 0.1f;
    geo_record_add(r, "f", GEO_CLASS_SINGLE, 2, one, &f, &err);
    geo_record_add_int64(r, "n", -9007199254740993LL, &err);
    geo_record_add_logical(r, "flag", 1, &err);
    geo_record_add_string(r, "s", "a \"q\" \\ \n \xc2\xb5", &err);
    geo_record_add(r, "empty", GEO_CLASS_DOUBLE, 2, e, NULL, &err);
    geo_record *sub = geo_record_new();
    geo_record_add_double(sub, "x", 3, &err);
    geo_record_add_struct(sub, "inner", geo_record_new(), &err);
    geo_record_add_struct(r, "sub", sub, &err);
    CHECK_OK(geo_record_write_json(p, r, &err), &err);
    size_t n = 0;
    char *txt = uf_test_read_file(p, &n);
    CHECK(txt && strstr(txt, "\"h\": 0.1,") && strstr(txt, "\"f\": 0.1,"));
    CHECK(txt && strstr(txt, "[1, 2.5, null, -1e-300]"));
    free(txt);
    if (have_python("json")) {
        FILE *fp = fopen(py, "w");
        fputs(kJsonCheck, fp);
        fclose(fp);
        char cmd[8192];
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s", py, p);
        CHECK_INT(system(cmd), 0);
    } else {
        uf_test_skip("/usr/bin/python3 not found: json checked by text only");
    }
    geo_record_free(r);
    free(p);
    free(py);
    free(dir);
}

/* Publishing a record as .json reads the MAT file and writes the JSON form of the same
 * record: compared byte for byte with geo_record_write_json on the original. */
static void publishing_a_record_as_json_should_match_the_direct_json(void) {
    char *dir = uf_test_tmpdir(), *m = path_in(dir, "r.mat"), *j1 = path_in(dir, "a.json"),
         *j2 = path_in(dir, "b.json");
    uf_error err = {0};
    geo_record *r = sample_record();
    CHECK_OK(geo_record_write_mat(m, r, &err), &err);
    CHECK_OK(geo_record_write_json(j1, r, &err), &err);
    CHECK_OK(uf_convert_record(m, j2, "json", &err), &err);
    size_t n1 = 0, n2 = 0;
    char *b1 = uf_test_read_file(j1, &n1), *b2 = uf_test_read_file(j2, &n2);
    CHECK(b1 && b2 && n1 == n2 && n1 > 100 && !memcmp(b1, b2, n1));
    CHECK(b1 && strstr(b1, "\"nd\": [\n    [\n      [0.5, 6.5, 12.5, 18.5]") != NULL);
    free(b1);
    free(b2);
    CHECK_INT(uf_convert_record(m, j2, "csv", &err), UF_EINVAL);
    geo_record_free(r);
    free(m);
    free(j1);
    free(j2);
    free(dir);
}

int main(void) {
    UF_RUN(every_class_should_round_trip_exactly);
    UF_RUN(two_writes_should_give_identical_bytes_with_a_dateless_header);
    UF_RUN(scipy_loadmat_should_read_back_shapes_classes_and_values);
    UF_RUN(oracle_files_written_by_scipy_should_read_with_their_shapes);
    UF_RUN(every_oracle_file_should_read);
    UF_RUN(bad_files_should_fail_with_clear_errors);
    UF_RUN(files_matio_choked_on_should_be_refused_first);
    UF_RUN(valid_files_should_pass_the_check_and_truncations_fail_cleanly);
    UF_RUN(json_should_squeeze_nest_row_major_and_keep_field_order);
    UF_RUN(publishing_a_record_as_json_should_match_the_direct_json);
    return uf_test_done();
}
