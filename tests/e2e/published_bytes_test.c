/* tests/e2e/published_bytes_test.c: the seed workflow's published bytes and cache keys, held
 * to a kept list (tests/data/published/blobby_vox.sha256 and .keys).
 *
 * A refactor (a moved kernel, a new build flag, a generated table) must not change what a user
 * gets: every published file of workflows/bleb_cell.yaml on the oracle's blobby_vox mesh has
 * the SHA-256 in the list, no file is published that the list does not name, and every stage's
 * cache key is the listed one (so old caches still hit).  Two files are listed with '-' for a
 * hash: the conformal and equiareal records hold per-iteration wall times (iteration_seconds),
 * so only their presence is checked.
 *
 * When a change is meant to change outputs (a stage's version bump, a fix), regenerate the
 * lists with UF_UPDATE_PUBLISHED=1 and say so in the commit:
 *     UF_UPDATE_PUBLISHED=1 ctest -R published_bytes_test */
#define _XOPEN_SOURCE 700 /* nftw */
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "engine/fs.h"
#include "engine/hash.h"
#include "tests/test.h"

enum { MAX_FILES = 256 };

typedef struct entry {
    char path[512];
    char hex[65];
} entry;

static char g_tmp[4096], g_results[4200], g_cache[4200], g_mesh[4096];
static entry g_found[MAX_FILES]; /* test-only: nftw's callback has no user pointer */
static int g_nfound;

static int run_cli(void) {
    char cmd[24576];
    snprintf(cmd, sizeof cmd, "'%s/unwrapflow' run '%s/workflows/bleb_cell.yaml' --var meshfile='%s' --results '%s' --cache '%s' >'%s/log' 2>&1",
             getenv("UF_BINARY_DIR") ? getenv("UF_BINARY_DIR") : ".", uf_test_source_dir(), g_mesh, g_results,
             g_cache, g_tmp);
    return system(cmd);
}

static int collect(const char *path, const struct stat *st, int type, struct FTW *ftw) {
    (void)st, (void)ftw;
    if (type != FTW_F) return 0;
    const char *rel = path + strlen(g_results) + 1;
    /* what the engine writes about the run (provenance, crate, report), not a stage's output */
    if (!strcmp(rel, "provenance.json") || !strcmp(rel, "ro-crate-metadata.json") || !strcmp(rel, "report.html")) return 0;
    if (g_nfound == MAX_FILES) return 1;
    entry *e = &g_found[g_nfound++];
    snprintf(e->path, sizeof e->path, "%s", rel);
    uf_hash h;
    uf_error err = {0};
    if (uf_hash_file(path, &h, &err) != 0) snprintf(e->hex, sizeof e->hex, "unreadable");
    else uf_hash_hex(&h, e->hex);
    return 0;
}

static int by_path(const void *a, const void *b) { return strcmp(((const entry *)a)->path, ((const entry *)b)->path); }

static void list_path(const char *ext, char *out, size_t n) {
    snprintf(out, n, "%s/tests/data/published/blobby_vox.%s", uf_test_source_dir(), ext);
}

/* The kept list: "<hex>  <path>" lines (sha256sum's form; '-' for a file whose bytes hold
 * timings) into out[]; returns the count, -1 when the list cannot be read. */
static int read_list(const char *ext, entry *out, int max) {
    char path[4300];
    list_path(ext, path, sizeof path);
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[1024];
    int n = 0;
    while (n < max && fgets(line, sizeof line, f)) {
        char hex[65], rel[512];
        if (line[0] == '#' || sscanf(line, "%64s %511s", hex, rel) != 2) continue;
        snprintf(out[n].hex, sizeof out[n].hex, "%s", hex);
        snprintf(out[n].path, sizeof out[n].path, "%s", rel);
        n++;
    }
    fclose(f);
    return n;
}

/* The stages' keys from provenance.json as "<key>  <stage id>" entries. */
static int read_keys(entry *out, int max) {
    char path[4300];
    snprintf(path, sizeof path, "%s/provenance.json", g_results);
    uf_error err = {0};
    char *text = uf_fs_read_all(path, NULL, NULL, &err);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    int n = 0;
    const cJSON *st;
    cJSON_ArrayForEach(st, cJSON_GetObjectItemCaseSensitive(doc, "stages")) {
        const cJSON *id = cJSON_GetObjectItemCaseSensitive(st, "id"), *key = cJSON_GetObjectItemCaseSensitive(st, "key");
        if (n == max || !cJSON_IsString(id) || !cJSON_IsString(key)) continue;
        snprintf(out[n].path, sizeof out[n].path, "%s", id->valuestring);
        snprintf(out[n].hex, sizeof out[n].hex, "%s", key->valuestring);
        n++;
    }
    cJSON_Delete(doc);
    return n;
}

static void write_list(const char *ext, const entry *e, int n, const char *what) {
    char path[4300];
    list_path(ext, path, sizeof path);
    FILE *f = fopen(path, "w");
    if (!f) { uf_test_fail_(__FILE__, __LINE__, "cannot write %s", path); return; }
    fprintf(f, "# %s of workflows/bleb_cell.yaml on blobby_vox (tests/e2e/published_bytes_test.c)\n", what);
    for (int i = 0; i < n; i++) {
        int timed = strstr(e[i].path, "conformal/record.mat") || strstr(e[i].path, "equiareal/record.mat");
        fprintf(f, "%s  %s\n", timed ? "-" : e[i].hex, e[i].path);
    }
    fclose(f);
}

/* Every entry of `want` is in `got` with the same hash ('-': present), and nothing else is. */
static void compare(const char *what, const entry *want, int nw, const entry *got, int ng) {
    for (int i = 0; i < nw; i++) {
        int j = 0;
        while (j < ng && strcmp(got[j].path, want[i].path) != 0) j++;
        if (j == ng) uf_test_fail_(__FILE__, __LINE__, "%s: '%s' is missing", what, want[i].path);
        else if (strcmp(want[i].hex, "-") != 0 && strcmp(want[i].hex, got[j].hex) != 0)
            uf_test_fail_(__FILE__, __LINE__, "%s: '%s' is %s, the list says %s", what, want[i].path, got[j].hex,
                          want[i].hex);
    }
    for (int j = 0; j < ng; j++) {
        int i = 0;
        while (i < nw && strcmp(got[j].path, want[i].path) != 0) i++;
        if (i == nw) uf_test_fail_(__FILE__, __LINE__, "%s: '%s' is not in the list", what, got[j].path);
    }
}

static void seed_workflow_should_publish_the_listed_bytes_under_the_listed_keys(void) {
    int rc = run_cli();
    CHECK_INT(rc, 0);
    g_nfound = 0;
    CHECK_INT(nftw(g_results, collect, 16, FTW_PHYS), 0);
    qsort(g_found, (size_t)g_nfound, sizeof *g_found, by_path);
    static entry keys[MAX_FILES], want[MAX_FILES];
    int nk = read_keys(keys, MAX_FILES);
    CHECK(nk > 20);
    if (getenv("UF_UPDATE_PUBLISHED")) {
        write_list("sha256", g_found, g_nfound, "SHA-256 of every published file");
        write_list("keys", keys, nk, "the cache key of every stage");
        uf_test_skip("UF_UPDATE_PUBLISHED: the lists were rewritten, nothing compared");
        return;
    }
    int nw = read_list("sha256", want, MAX_FILES);
    CHECK(nw > 20);
    compare("published files", want, nw, g_found, g_nfound);
    nw = read_list("keys", want, MAX_FILES);
    CHECK_INT(nw, nk);
    compare("stage keys", want, nw, keys, nk);
}

int main(void) {
    char *t = uf_test_tmpdir();
    snprintf(g_tmp, sizeof g_tmp, "%s", t);
    free(t);
    snprintf(g_results, sizeof g_results, "%s/results", g_tmp);
    snprintf(g_cache, sizeof g_cache, "%s/cache", g_tmp);
    snprintf(g_mesh, sizeof g_mesh, "%s/reference/oracle/blobby_vox/blobby_vox.obj", uf_test_shared_dir());
    struct stat st;
    if (stat(g_mesh, &st) != 0) {
        uf_test_skip("the oracle mesh is not there (shared/reference/oracle)");
        return uf_test_done();
    }
    UF_RUN(seed_workflow_should_publish_the_listed_bytes_under_the_listed_keys);
    char cmd[8300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", g_tmp);
    return uf_test_done();
}
