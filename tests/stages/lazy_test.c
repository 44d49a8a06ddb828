/* tests/stages/lazy_test.c: the executable's registry with the stages' code on demand
 * (stages/lazy.c): its generated tables say exactly what the linked registry says; a
 * workflow run on it, through the module, publishes the same bytes and the same library
 * versions as a run on the linked registry; and the library-version memo is used only
 * while the files and the environment it names are unchanged. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/run.h"
#include "stages/lazy.h"
#include "stages/versions.h"
#include "tests/engine/run_helpers.h"
#include "tests/test.h"

static int same_str(const char *a, const char *b) { return (!a && !b) || (a && b && strcmp(a, b) == 0); }

static int same_ports(const uf_port *a, const uf_port *b) {
    if (!a || !b) return a == b;
    for (; a->name || b->name; a++, b++)
        if (!same_str(a->name, b->name) || !same_str(a->type, b->type) || a->flags != b->flags || !same_str(a->summary, b->summary))
            return 0;
    return 1;
}

static void lazy_tables_equal_the_linked_registry(void) {
    uf_registry lazy, linked;
    uf_lazy_registry(&lazy);
    uf_builtin_registry(&linked);
    CHECK_INT(lazy.n_stages, linked.n_stages);
    for (size_t i = 0; i < lazy.n_stages && i < linked.n_stages; i++) {
        const uf_stage *a = &lazy.stages[i], *b = &linked.stages[i];
        CHECK_STR(a->name, b->name);
        CHECK_INT(a->version, b->version);
        CHECK_STR(a->summary, b->summary);
        CHECK(same_ports(a->inputs, b->inputs));
        CHECK(same_ports(a->outputs, b->outputs));
        CHECK(a->run != NULL && a->run != b->run);
    }
    CHECK_INT(lazy.n_formats, linked.n_formats);
    for (size_t i = 0; i < lazy.n_formats && i < linked.n_formats; i++) {
        const uf_format *a = &lazy.formats[i], *b = &linked.formats[i];
        CHECK_STR(a->type, b->type);
        CHECK_STR(a->canonical_ext, b->canonical_ext);
        CHECK((a->convert == NULL) == (b->convert == NULL));
        CHECK((a->describe == NULL) == (b->describe == NULL));
        size_t k = 0;
        for (; b->publish_exts && b->publish_exts[k]; k++) CHECK(a->publish_exts && same_str(a->publish_exts[k], b->publish_exts[k]));
        CHECK(!b->publish_exts || !a->publish_exts[k]);
    }
    CHECK_INT(lazy.n_schemas, linked.n_schemas);
    CHECK(lazy.load != NULL && linked.load == NULL);
    uf_lib_versions lv, bv;
    uf_lazy_lib_versions(&lv);
    uf_stage_lib_versions(&bv);
    CHECK_INT(lv.n, bv.n);
    for (size_t i = 0; i < lv.n && i < bv.n; i++) CHECK_STR(lv.libs[i].name, bv.libs[i].name);
}

/* Runs the two-stage workflow in dir with registry reg and versions libs, cache and results
 * under dir/<tag>; returns uf_run's status. */
static int run_wf(const char *dir, const char *tag, const uf_registry *reg, const uf_lib_versions *libs) {
    char wf[4300], cache[4300], res[4300];
    th_path(wf, sizeof wf, dir, "wf.yaml");
    snprintf(cache, sizeof cache, "%s/%s/cache", dir, tag);
    snprintf(res, sizeof res, "%s/%s/res", dir, tag);
    uf_run_opts o = {0};
    o.workflow = wf;
    o.cache_dir = cache;
    o.results_dir = res;
    o.libs = libs;
    o.jobs = 1;
    uf_error err;
    uf_error_clear(&err);
    int rc = uf_run(&o, reg, &err);
    if (rc) {
        char buf[2048];
        uf_error_format(&err, buf, sizeof buf);
        fprintf(stderr, "%s", buf);
    }
    return rc;
}

static char *read_rel(const char *dir, const char *rel) {
    char p[4400];
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    return th_read(p);
}

static cJSON *libraries_of(const char *dir, const char *tag) {
    char rel[64];
    snprintf(rel, sizeof rel, "%s/res/provenance.json", tag);
    char *text = read_rel(dir, rel);
    cJSON *p = text ? cJSON_Parse(text) : NULL;
    free(text);
    cJSON *libs = cJSON_DetachItemFromObject(p, "libraries");
    cJSON_Delete(p);
    return libs;
}

static void lazy_run_matches_the_linked_run(void) {
    char *dir = uf_test_tmpdir(), wf[4300], text[8192];
    const char *src = getenv("UF_SOURCE_DIR");
    th_path(wf, sizeof wf, dir, "wf.yaml");
    snprintf(text, sizeof text,
             "name: lazy\nstages:\n"
             "  surface:\n    run: read_mesh\n    params: {meshfile: %s/tests/data/sphere966.off}\n"
             "    publish: {mesh: surface.obj}\n"
             "  props:\n    run: measure_props_trimesh\n    inputs: {mesh: surface.mesh}\n"
             "    publish: {props: props.json}\n",
             src ? src : ".");
    th_write(wf, text);
    uf_registry lazy, linked;
    uf_lib_versions lv, bv;
    uf_lazy_registry(&lazy);
    uf_lazy_lib_versions(&lv);
    uf_builtin_registry(&linked);
    uf_stage_lib_versions(&bv);
    CHECK_INT(run_wf(dir, "lazy", &lazy, &lv), 0);
    CHECK_INT(run_wf(dir, "linked", &linked, &bv), 0);
    static const char *const kFiles[] = {"res/surface.obj", "res/props.json"};
    for (size_t i = 0; i < 2; i++) {
        char a[128], b[128];
        snprintf(a, sizeof a, "lazy/%s", kFiles[i]);
        snprintf(b, sizeof b, "linked/%s", kFiles[i]);
        char *x = read_rel(dir, a), *y = read_rel(dir, b);
        CHECK(x && y && strlen(x) > 100 && strcmp(x, y) == 0);
        free(x), free(y);
    }
    cJSON *la = libraries_of(dir, "lazy"), *lb = libraries_of(dir, "linked");
    CHECK(la && lb && cJSON_Compare(la, lb, 1));
    CHECK(cJSON_GetObjectItem(la, "CHOLMOD") && strncmp(cJSON_GetObjectItem(la, "CHOLMOD")->valuestring, "unknown", 7) != 0);
    cJSON_Delete(la), cJSON_Delete(lb);
    CHECK_INT(th_remove_dir(dir), 0);
}

static void lazy_versions_memo_holds_while_files_stay_the_same(void) {
    char *dir = uf_test_tmpdir(), memo[4300];
    th_path(memo, sizeof memo, dir, "libraries.tsv");
    uf_lib_versions lv, bv;
    uf_lazy_lib_versions(&lv);
    uf_stage_lib_versions(&bv);
    char (*t)[128] = calloc(lv.n, sizeof *t), want[128];
    CHECK(t != NULL);
    lv.ask_all(dir, t, lv.n); /* asks the libraries, writes the memo */
    for (size_t i = 0; i < lv.n; i++) {
        bv.libs[i].get(want, sizeof want);
        CHECK_STR(t[i], want);
    }
    char *m = th_read(memo);
    CHECK(m && strncmp(m, "unwrapflow libraries v1\n", 24) == 0 && strstr(m, "libunwrapflow_stages.so") &&
          strstr(m, "libcholmod") && strstr(m, "/etc/ld.so.cache"));
    /* the memo is what answers while it holds: a doctored answer comes back */
    char *v = m ? strstr(m, "\nV\tCHOLMOD\t") : NULL;
    CHECK(v != NULL);
    if (v) {
        char *end = strchr(v + 11, '\n');
        size_t tail = end ? strlen(end) : 0;
        char doctored[16384];
        snprintf(doctored, sizeof doctored, "%.*sV\tCHOLMOD\t9.9.9%s", (int)(v + 1 - m), m, end ? end : "");
        CHECK(tail < sizeof doctored);
        th_write(memo, doctored);
        memset(t, 0, lv.n * sizeof *t);
        lv.ask_all(dir, t, lv.n);
        size_t k = 0;
        while (k < lv.n && strcmp(lv.libs[k].name, "CHOLMOD") != 0) k++;
        CHECK(k < lv.n && strcmp(t[k], "9.9.9") == 0);
        /* a changed loader environment, or a changed file, asks again */
        setenv("LD_LIBRARY_PATH", "/nowhere", 1);
        lv.ask_all(dir, t, lv.n);
        bv.libs[k].get(want, sizeof want);
        CHECK(k < lv.n && strcmp(t[k], want) == 0);
        unsetenv("LD_LIBRARY_PATH");
        th_write(memo, doctored);
        char *f = strstr(doctored, "\nF\t");
        CHECK(f != NULL);
        if (f) f[3] = f[3] == '9' ? '8' : '9'; /* another device number for the first file */
        th_write(memo, doctored);
        lv.ask_all(dir, t, lv.n);
        CHECK(k < lv.n && strcmp(t[k], want) == 0);
    }
    free(m);
    free(t);
    CHECK_INT(th_remove_dir(dir), 0);
}

/* `unwrapflow --version` names every library the program and the stages' module link
 * (readelf's NEEDED entries), and the ones reached through them that a methods section
 * names (BLAS, METIS), each with a version. */
static void version_lists_every_linked_library(void) {
    static const struct { const char *soname, *entry; } kMap[] = {
        {"libcholmod.so", "CHOLMOD"}, {"libumfpack.so", "SuiteSparse"}, {"libsuitesparseconfig.so", "SuiteSparse"},
        {"libmpfr.so", "MPFR"},       {"libgmp.so", "GMP"},             {"libyaml-0.so", "libyaml"},
        {"libcrypto.so", "OpenSSL"},  {"liblapack.so", "LAPACK"},       {"libtiff.so", "libtiff"},
        {"libmatio.so", "matio"},     {"libgomp.so", "OpenMP"},         {"libcairo.so", "cairo"},
        {"libpng16.so", "libpng"},    {"libzip.so", "libzip"},          {"libcjson.so", "cJSON"},
        {"libstdc++.so", "compiler"}, {"libgcc_s.so", "compiler"},      {"libm.so", "compiler"},
        {"libc.so", "compiler"},      {"ld-linux", "compiler"},         {"libblas.so", "BLAS"},
        {"libmetis.so", "METIS"},     {"libz.so", "zlib"},              {"libhdf5", "HDF5"},
        {"libgmpxx.so", "GMP"}, /* GMP's C++ classes, which a Debug build of CGAL links */
        /* the sanitizers' runtimes (-DUF_SANITIZE=ON) are the compiler's */
        {"libasan.so", "compiler"},   {"libubsan.so", "compiler"},      {"libtsan.so", "compiler"}};
    const char *bin = getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".";
    char cmd[4400], line[1024];
    snprintf(cmd, sizeof cmd, "'%s/unwrapflow' --version", bin);
    FILE *p = popen(cmd, "r");
    static char text[16384];
    size_t n = p ? fread(text, 1, sizeof text - 1, p) : 0;
    text[n] = '\0';
    CHECK(p && pclose(p) == 0);
    CHECK(strstr(text, "follows u-Unwrap3D 1.0.1 (commit 496a468dcd47") != NULL);
    /* the NEEDED libraries of both files, plus what a methods section names */
    snprintf(cmd, sizeof cmd, "(readelf -d '%s/unwrapflow'; readelf -d '%s/libunwrapflow_stages.so') | "
                              "sed -n 's/.*Shared library: \\[\\(.*\\)\\]/\\1/p'; echo libblas.so.3; echo libmetis.so.5",
             bin, bin);
    p = popen(cmd, "r");
    int seen = 0;
    while (p && fgets(line, sizeof line, p)) {
        line[strcspn(line, "\n")] = '\0';
        const char *entry = NULL;
        for (size_t i = 0; i < sizeof kMap / sizeof kMap[0] && !entry; i++)
            if (!strncmp(line, kMap[i].soname, strlen(kMap[i].soname))) entry = kMap[i].entry;
        if (!entry) { uf_test_fail_(__FILE__, __LINE__, "%s is linked, and --version has no entry for it", line); continue; }
        char want[64];
        snprintf(want, sizeof want, "\n  %s ", entry);
        const char *at = strstr(text, want);
        if (!at) { uf_test_fail_(__FILE__, __LINE__, "--version does not list %s (for %s)", entry, line); continue; }
        at += strlen(want);
        while (*at == ' ') at++;
        if (!(*at >= '0' && *at <= '9') && strncmp(at, "GCC ", 4) && strncmp(at, "OpenSSL ", 8))
            uf_test_fail_(__FILE__, __LINE__, "--version gives %s no version: '%.40s'", entry, at);
        seen++;
    }
    if (p) pclose(p);
    CHECK(seen >= 20);
}

int main(void) {
    UF_RUN(lazy_tables_equal_the_linked_registry);
    UF_RUN(lazy_run_matches_the_linked_run);
    UF_RUN(lazy_versions_memo_holds_while_files_stay_the_same);
    UF_RUN(version_lists_every_linked_library);
    return uf_test_done();
}
