/* stages/versions.c: the versions of the libraries only stages link, asked at run time, for
 * `unwrapflow --version` and the provenance (the engine asks libyaml, cJSON and OpenSSL
 * itself; see engine/versions.h).
 *
 * Libraries without a version call of their own, or reached only through another library
 * (BLAS and LAPACK through CHOLMOD and the eigen solver, METIS through CHOLMOD, GMP and MPFR
 * through CGAL, libpng through cairo and the PNG writer), are asked of the process: their
 * version calls looked up with dlsym (LAPACK's ilaver, MPFR's mpfr_get_version, GMP's
 * __gmp_version, libpng's png_get_libpng_ver, OpenBLAS's openblas_get_config) and the file
 * the dynamic loader actually mapped, whose real name carries the version and, for BLAS and
 * LAPACK under Debian's alternatives, the implementation (blas/, openblas-pthread/, ...). */
#define _GNU_SOURCE /* dl_iterate_phdr, RTLD_DEFAULT */
#include "stages/versions.h"

#include <cairo.h>
#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <stdlib.h>
#include <string.h>
#include <cholmod.h>
#include <matio.h>
#include <stdio.h>
#include <tiffio.h>
#include <zip.h>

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

/* The function `name` of the process (NULL when no loaded library has it) into *fp: POSIX
 * guarantees that a dlsym result converts to a function pointer; ISO C has no cast for it. */
#define SYM(fp, name)                                       \
    do {                                                    \
        void *sym_ = dlsym(RTLD_DEFAULT, (name));           \
        memcpy(&(fp), &sym_, sizeof(fp));                   \
    } while (0)

/* The real path of the mapped library whose file name starts with `stem` ("libblas.so"). */
typedef struct find_lib { const char *stem; char path[PATH_MAX]; } find_lib;

static int find_cb(struct dl_phdr_info *info, size_t size, void *ctx) {
    (void)size;
    find_lib *f = ctx;
    const char *name = info->dlpi_name, *base = name ? strrchr(name, '/') : NULL;
    base = base ? base + 1 : name;
    if (!base || strncmp(base, f->stem, strlen(f->stem)) != 0) return 0;
    if (!realpath(name, f->path)) snprintf(f->path, sizeof f->path, "%s", name);
    return 1;
}

/* "3.11.0 (reference, /usr/lib/.../blas/libblas.so.3.11.0)": the version the file name
 * carries after ".so.", the folder (Debian's alternatives) as the implementation. */
static void loaded_lib(const char *stem, const char *version, char *buf, size_t n) {
    find_lib f = {stem, ""};
    dl_iterate_phdr(find_cb, &f);
    if (!f.path[0]) { snprintf(buf, n, "%s", version ? version : "not loaded"); return; }
    const char *so = strstr(f.path, ".so."), *slash = strrchr(f.path, '/');
    char impl[64] = "";
    if (slash && slash > f.path) { /* the folder name: blas, lapack, openblas-pthread, atlas */
        const char *d = slash - 1;
        while (d > f.path && *d != '/') d--;
        snprintf(impl, sizeof impl, "%.*s", (int)(slash - d - 1), d + 1);
        if (!strcmp(impl, "blas") || !strcmp(impl, "lapack")) snprintf(impl, sizeof impl, "reference");
        else if (!strcmp(impl, "x86_64-linux-gnu") || !strcmp(impl, "lib") || !strcmp(impl, "lib64")) impl[0] = '\0';
    }
    snprintf(buf, n, "%s (%s%s%s)", version ? version : so ? so + 4 : "unknown", impl, impl[0] ? ", " : "", f.path);
}

static void blas_v(char *buf, size_t n) {
    const char *(*config)(void);
    SYM(config, "openblas_get_config");
    if (config) { /* "OpenBLAS 0.3.21 DYNAMIC_ARCH NO_AFFINITY Haswell MAX_THREADS=64" */
        char v[128];
        snprintf(v, sizeof v, "%s", config());
        loaded_lib("libopenblas", v, buf, n);
        return;
    }
    loaded_lib("libblas.so", NULL, buf, n);
}

static void lapack_v(char *buf, size_t n) {
    void (*ilaver)(int *, int *, int *);
    SYM(ilaver, "ilaver_");
    char v[64];
    int a = 0, b = 0, c = 0;
    if (ilaver) ilaver(&a, &b, &c), snprintf(v, sizeof v, "%d.%d.%d", a, b, c);
    loaded_lib("liblapack.so", ilaver ? v : NULL, buf, n);
}

static void metis_v(char *buf, size_t n) { loaded_lib("libmetis.so", NULL, buf, n); }

static void gmp_v(char *buf, size_t n) {
    const char *const *v = (const char *const *)dlsym(RTLD_DEFAULT, "__gmp_version");
    snprintf(buf, n, "%s", v && *v ? *v : "not loaded");
}

static void mpfr_v(char *buf, size_t n) {
    const char *(*v)(void);
    SYM(v, "mpfr_get_version");
    snprintf(buf, n, "%s", v ? v() : "not loaded");
}

static void png_v(char *buf, size_t n) {
    const char *(*v)(void *);
    SYM(v, "png_get_libpng_ver");
    snprintf(buf, n, "%s", v ? v(NULL) : "not loaded");
}

static void libzip_v(char *buf, size_t n) { snprintf(buf, n, "%s", zip_libzip_version()); } /* export-crate's */

static void zlib_v(char *buf, size_t n) {
    const char *(*v)(void);
    SYM(v, "zlibVersion");
    snprintf(buf, n, "%s", v ? v() : "not loaded");
}

static void hdf5_v(char *buf, size_t n) { /* matio's v7.3 (HDF5) files */
    int (*v)(unsigned *, unsigned *, unsigned *);
    SYM(v, "H5get_libversion");
    unsigned a = 0, b = 0, c = 0;
    if (v && v(&a, &b, &c) >= 0) snprintf(buf, n, "%u.%u.%u", a, b, c);
    else snprintf(buf, n, "not loaded");
}

#ifndef UF_OPENMP_VERSION
#define UF_OPENMP_VERSION ""
#endif
/* The OpenMP version the kernels were built for (CMake's OpenMP_C_VERSION) and the runtime. */
static void openmp_v(char *buf, size_t n) {
    find_lib f = {"libgomp.so", ""};
    dl_iterate_phdr(find_cb, &f);
    if (!UF_OPENMP_VERSION[0]) snprintf(buf, n, "not built with OpenMP");
    else snprintf(buf, n, "%s (%s)", UF_OPENMP_VERSION, f.path[0] ? f.path : "runtime not loaded");
}

static const uf_lib_version kLibs[] = {
    {"SuiteSparse", suitesparse_v}, {"CHOLMOD", cholmod_v}, {"METIS", metis_v},   {"BLAS", blas_v},
    {"LAPACK", lapack_v},           {"CGAL", cgal_v},       {"GMP", gmp_v},       {"MPFR", mpfr_v},
    {"libtiff", tiff_v},            {"matio", matio_v},     {"cairo", cairo_v},   {"libpng", png_v},
    {"OpenMP", openmp_v},           {"HDF5", hdf5_v},       {"zlib", zlib_v},     {"libzip", libzip_v},
};

void uf_stage_lib_versions(uf_lib_versions *out) {
    out->libs = kLibs;
    out->n = sizeof kLibs / sizeof kLibs[0];
    out->ask_all = NULL;
}
