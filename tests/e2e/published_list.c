/* tests/e2e/published_list.c: a results folder against its kept list (see published_list.h).
 * Test-only code: the file-scope pointers serve nftw's callback, which has no user pointer. */
#define _XOPEN_SOURCE 700 /* nftw */
#include "tests/e2e/published_list.h"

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

static const char *g_results; /* test-only: nftw's callback has no user pointer */
static entry g_found[MAX_FILES]; /* test-only, likewise */
static int g_nfound;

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

static const char *g_stem;

static void list_path(const char *ext, char *out, size_t n) {
    snprintf(out, n, "%s/tests/data/published/%s.%s", uf_test_source_dir(), g_stem, ext);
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
    fprintf(f, "# %s of workflows/bleb_cell.yaml on %s (tests/e2e/published_list.h)\n", what, g_stem);
    for (int i = 0; i < n; i++) fprintf(f, "%s  %s\n", e[i].hex, e[i].path);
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

void uf_check_published(const char *results, const char *stem) {
    g_results = results;
    g_stem = stem;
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
