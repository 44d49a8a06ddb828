/* tests/engine/workflow_fixture.c: fake stages and temporary workflow files for tests. */
#define _XOPEN_SOURCE 700
#include "tests/engine/workflow_fixture.h"

#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/error.h"
#include "tests/test.h"

static int no_run(uf_stage_ctx *sc, uf_error *err) {
    (void)sc, (void)err;
    return 0;
}

static const uf_port kMeshIn[] = {{"mesh", "mesh", 0, "a mesh"}, {NULL, NULL, 0, NULL}};
static const uf_port kMeshOut[] = {{"mesh", "mesh", 0, "a mesh"}, {NULL, NULL, 0, NULL}};
static const uf_port kCmcfOut[] = {{"mesh", "mesh", 0, "flowed mesh"}, {"record", "record", 0, "stats"},
                                   {NULL, NULL, 0, NULL}};
static const uf_port kMeasureIn[] = {{"mesh", "mesh", 0, "a mesh"}, {"volume", "volume", UF_PORT_OPTIONAL, "v"},
                                     {NULL, NULL, 0, NULL}};
static const uf_port kPropsOut[] = {{"props", "record", 0, "props"}, {NULL, NULL, 0, NULL}};
static const uf_port kVolIn[] = {{"volume", "volume", 0, "a volume"}, {NULL, NULL, 0, NULL}};
static const uf_port kVolOut[] = {{"volume", "volume", 0, "a volume"}, {NULL, NULL, 0, NULL}};
static const uf_port kBinOut[] = {{"binary", "volume", 0, "binary volume"}, {NULL, NULL, 0, NULL}};

static const uf_stage kStages[] = {
    {"conformalized_mean_curvature_flow", 1, "cMCF", kMeshIn, kCmcfOut, no_run},
    {"measure_props_trimesh", 1, "props", kMeasureIn, kPropsOut, no_run},
    {"read_mesh", 1, "read", NULL, kMeshOut, no_run},
    {"smooth_volume", 1, "smooth", kVolIn, kVolOut, no_run},
    {"voxelize_image_mesh_pts", 1, "voxelize", kMeshIn, kBinOut, no_run},
};

static const uf_schema_src kSchemas[] = {
    {"conformalized_mean_curvature_flow",
     "{\"type\":\"object\",\"properties\":{"
     "\"max_iter\":{\"type\":\"integer\",\"default\":50,\"minimum\":1,\"maximum\":1000,\"description\":\"iterations\"},"
     "\"delta\":{\"type\":\"number\",\"default\":1e-4,\"exclusiveMinimum\":0},"
     "\"conformalize\":{\"type\":\"boolean\",\"default\":true},"
     "\"solver\":{\"type\":\"string\",\"default\":\"cholmod\",\"enum\":[\"pardiso\",\"cholmod\"]},"
     "\"sigma\":{\"type\":[\"number\",\"null\"],\"default\":null},"
     "\"shape\":{\"type\":\"array\",\"items\":{\"type\":\"integer\",\"minimum\":0},\"default\":[1,2,3]}"
     "}}"},
    {"measure_props_trimesh", "{\"type\":\"object\",\"properties\":{}}"},
    {"read_mesh",
     "{\"type\":\"object\",\"properties\":{"
     "\"meshfile\":{\"type\":\"string\",\"format\":\"input-file\"},"
     "\"keep_largest_only\":{\"type\":\"boolean\",\"default\":true}},"
     "\"required\":[\"meshfile\"]}"},
    {"smooth_volume",
     "{\"type\":\"object\",\"properties\":{\"sigma\":{\"type\":\"number\",\"default\":1,\"minimum\":0}}}"},
    {"voxelize_image_mesh_pts",
     "{\"type\":\"object\",\"properties\":{\"pad\":{\"type\":\"integer\",\"default\":25,\"minimum\":0}}}"},
};

static const char *const kMeshExts[] = {"ply", "obj", "off", NULL};
static const char *const kVolExts[] = {"tif", NULL};
static const char *const kRecExts[] = {"mat", "json", NULL};
static const uf_format kFormats[] = {
    {"mesh", "ply", kMeshExts, NULL, 0, NULL},
    {"volume", "tif", kVolExts, NULL, 0, NULL},
    {"record", "mat", kRecExts, NULL, 0, NULL},
};

void wf_test_registry(uf_registry *out) {
    out->stages = kStages;
    out->n_stages = sizeof kStages / sizeof kStages[0];
    out->schemas = kSchemas;
    out->n_schemas = sizeof kSchemas / sizeof kSchemas[0];
    out->formats = kFormats;
    out->n_formats = sizeof kFormats / sizeof kFormats[0];
    out->load = NULL;
}

/* test-only: the folders to remove at the end */
static char *g_dirs[4096];
static int g_ndirs;

char *wf_tmpdir(void) {
    char *d = uf_test_tmpdir();
    if (d && g_ndirs < 4096) g_dirs[g_ndirs++] = strdup(d);
    return d;
}

char *wf_write(const char *dir, const char *name, const char *text) {
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    snprintf(path, n, "%s/%s", dir, name);
    for (char *s = path + strlen(dir) + 1; (s = strchr(s, '/')); s++) {
        *s = '\0';
        mkdir(path, 0755);
        *s = '/';
    }
    FILE *f = fopen(path, "wb");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
    return path;
}

static int rm_one(const char *p, const struct stat *st, int flag, struct FTW *ftw) {
    (void)st, (void)flag, (void)ftw;
    return remove(p);
}

void wf_cleanup(void) {
    for (int i = 0; i < g_ndirs; i++) {
        nftw(g_dirs[i], rm_one, 16, FTW_DEPTH | FTW_PHYS);
        free(g_dirs[i]);
    }
    g_ndirs = 0;
}

uf_workflow *wf_load_text(const char *yaml, const uf_load_opts *opts, uf_error *err, char **path) {
    uf_registry reg;
    wf_test_registry(&reg);
    char *dir = wf_tmpdir();
    free(wf_write(dir, "cell.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    char *p = wf_write(dir, "wf.yaml", yaml);
    free(dir);
    uf_error_clear(err);
    uf_workflow *wf = uf_workflow_load(p, opts, &reg, err);
    if (path) *path = p;
    else free(p);
    return wf;
}

char *wf_subst_path(const char *expected, const char *path) {
    const char *slash = strrchr(path, '/');
    size_t np = strlen(path), nd = slash ? (size_t)(slash - path) : 0;
    size_t cap = strlen(expected) + 1;
    for (const char *s = expected; (s = strchr(s, '{')); s++) cap += np;
    char *out = malloc(cap), *o = out;
    for (const char *s = expected; *s;) {
        if (strncmp(s, "{F}", 3) == 0) {
            memcpy(o, path, np), o += np, s += 3;
        } else if (strncmp(s, "{D}", 3) == 0) {
            memcpy(o, path, nd), o += nd, s += 3;
        } else {
            *o++ = *s++;
        }
    }
    *o = '\0';
    return out;
}

void wf_expect_error_(const char *file, int line, const char *yaml, const uf_load_opts *opts,
                      const char *expected) {
    uf_error err;
    char *path = NULL;
    uf_workflow *wf = wf_load_text(yaml, opts, &err, &path);
    if (wf) {
        uf_test_fail_(file, line, "expected the load to fail with:\n%s", expected);
        uf_workflow_free(wf);
        free(path);
        return;
    }
    char buf[4096];
    uf_error_format(&err, buf, sizeof buf);
    char *want = wf_subst_path(expected, path);
    if (strcmp(buf, want) != 0)
        uf_test_fail_(file, line, "error text:\n--- got\n%s--- expected\n%s---", buf, want);
    free(want);
    free(path);
}
