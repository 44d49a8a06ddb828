/* stages/versions.c: the versions of the libraries only stages link, asked at run time, for
 * `unwrapflow --version` and the provenance (the engine asks libyaml, cJSON and OpenSSL
 * itself; see engine/versions.h). */
#include "stages/versions.h"

#include <cairo.h>
#include <cholmod.h>
#include <matio.h>
#include <stdio.h>
#include <tiffio.h>

#include "stages/cgal/cgal_shim.h"


static void cholmod_v(char *buf, size_t n) {
    int v[3] = {0, 0, 0};
    cholmod_version(v);
    snprintf(buf, n, "%d.%d.%d", v[0], v[1], v[2]);
}

static void suitesparse_v(char *buf, size_t n) {
    int v[3] = {0, 0, 0};
    SuiteSparse_version(v);
    snprintf(buf, n, "%d.%d.%d", v[0], v[1], v[2]);
}

static void tiff_v(char *buf, size_t n) {
    /* "LIBTIFF, Version 4.5.0\nCopyright ..." → "4.5.0" */
    const char *s = TIFFGetVersion(), *p = s;
    while (*p && !(*p >= '0' && *p <= '9')) p++;
    size_t k = 0;
    while (p[k] && p[k] != '\n' && k + 1 < n) { buf[k] = p[k]; k++; }
    buf[k] = '\0';
}

static void matio_v(char *buf, size_t n) {
    int a = 0, b = 0, c = 0;
    Mat_GetLibraryVersion(&a, &b, &c);
    snprintf(buf, n, "%d.%d.%d", a, b, c);
}

static void cairo_v(char *buf, size_t n) { snprintf(buf, n, "%s", cairo_version_string()); }

static void cgal_v(char *buf, size_t n) { snprintf(buf, n, "%s", geo_cgal_version()); }

static const uf_lib_version kLibs[] = {
    {"SuiteSparse", suitesparse_v}, {"CHOLMOD", cholmod_v}, {"CGAL", cgal_v},
    {"libtiff", tiff_v},            {"matio", matio_v},     {"cairo", cairo_v},
};

void uf_stage_lib_versions(uf_lib_versions *out) {
    out->libs = kLibs;
    out->n = sizeof kLibs / sizeof kLibs[0];
    out->ask_all = NULL;
}
