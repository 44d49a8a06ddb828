/* stages/lazy.c: the executable's registry, with the stages' code loaded on demand (see
 * lazy.h).
 *
 * The module is found next to the executable (/proc/self/exe), or in ../lib/unwrapflow/
 * for an installed layout, and opened with dlopen each time code is wanted: the loader
 * keeps one copy and counts references, so only the first call costs.  Every answer from it
 * is checked against the generated tables (same stage and format at the same index, same
 * library names), so a module from another build fails with a clear error, not a wrong call.
 *
 * The library-version memo, <cache>/state/libraries.tsv, one record per line:
 *     unwrapflow libraries v1
 *     E <LD_LIBRARY_PATH or -> <LD_PRELOAD or ->
 *     F <dev> <ino> <size> <mtime_ns> <path>     every file loaded when the versions were asked
 *     V <name> <version>                         in the order of uf_lazy_libs
 * (fields separated by tabs).  It is used only when every F line still matches a stat of
 * its path and E matches the environment; it is rewritten whenever the versions are asked.
 */
#define _GNU_SOURCE /* dl_iterate_phdr */
#include "stages/lazy.h"

#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/fs.h"

struct cJSON;

#define MODULE_NAME "libunwrapflow_stages.so"
#define MEMO_HEADER "unwrapflow libraries v1"

extern const uf_schema_src uf_embedded_schemas[];
extern const size_t uf_embedded_schemas_count;

/* The module's path beside the executable, else in ../lib/unwrapflow; 0 or -1. */
static int module_path(char *out, size_t n) {
    char exe[PATH_MAX];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k <= 0) return -1;
    exe[k] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash) return -1;
    *slash = '\0';
    static const char *const kWhere[] = {"/" MODULE_NAME, "/../lib/unwrapflow/" MODULE_NAME};
    for (size_t i = 0; i < 2; i++) {
        if ((size_t)snprintf(out, n, "%s%s", exe, kWhere[i]) >= n) return -1;
        if (access(out, R_OK) == 0) return 0;
    }
    snprintf(out, n, "%s/%s", exe, MODULE_NAME); /* for the message */
    return -1;
}

/* The module's tables, loaded if need be; 0, or an error. */
static int tables(uf_module_tables *t, uf_error *err) {
    char path[PATH_MAX + 64];
    if (module_path(path, sizeof path) != 0) {
        UF_ERR(err, UF_EIO, NULL, "the stages' code '%s' is missing", path);
        uf_error_hint(err, "build the target unwrapflow_stages (make) or reinstall unwrapflow");
        return UF_EIO;
    }
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) return UF_ERR(err, UF_EIO, NULL, "cannot load the stages' code '%s': %s", path, dlerror());
    void (*get)(uf_module_tables *) = NULL;
    void *sym = dlsym(h, "uf_module_tables_get");
    memcpy(&get, &sym, sizeof get); /* ISO C has no object-to-function pointer cast */
    if (!get) return UF_ERR(err, UF_EIO, NULL, "'%s' is not unwrapflow's stage module: %s", path, dlerror());
    memset(t, 0, sizeof *t);
    get(t);
    int same = t->reg.n_stages == uf_lazy_n_stages && t->reg.n_formats == uf_lazy_n_formats && t->libs.n == uf_lazy_n_libs;
    for (size_t i = 0; same && i < uf_lazy_n_stages; i++)
        same = strcmp(t->reg.stages[i].name, uf_lazy_stages[i].name) == 0 && t->reg.stages[i].version == uf_lazy_stages[i].version;
    for (size_t i = 0; same && i < uf_lazy_n_formats; i++) same = strcmp(t->reg.formats[i].type, uf_lazy_formats[i].type) == 0;
    for (size_t i = 0; same && i < uf_lazy_n_libs; i++) same = strcmp(t->libs.libs[i].name, uf_lazy_libs[i].name) == 0;
    if (!same) {
        UF_ERR(err, UF_EIO, NULL, "the stages' code '%s' is from another build of unwrapflow", path);
        uf_error_hint(err, "rebuild (make) so that the executable and its stage module match");
        return UF_EIO;
    }
    return 0;
}

int uf_lazy_run(size_t i, uf_stage_ctx *sc, uf_error *err) {
    uf_module_tables t;
    int rc = tables(&t, err);
    return rc ? rc : t.reg.stages[i].run(sc, err);
}

int uf_lazy_convert(size_t i, const char *src, const char *dst, const char *ext, uf_error *err) {
    uf_module_tables t;
    int rc = tables(&t, err);
    if (rc) return rc;
    if (!t.reg.formats[i].convert) return UF_ERR(err, UF_EINVAL, NULL, "no conversion of %s to .%s", t.reg.formats[i].type, ext);
    return t.reg.formats[i].convert(src, dst, ext, err);
}

int uf_lazy_describe(size_t i, const char *path, char *out, size_t n, uf_error *err) {
    uf_module_tables t;
    int rc = tables(&t, err);
    if (rc) return rc;
    if (!t.reg.formats[i].describe) return UF_ERR(err, UF_EINVAL, NULL, "no description of a %s", t.reg.formats[i].type);
    return t.reg.formats[i].describe(path, out, n, err);
}

void uf_lazy_lib_version(size_t i, char *buf, size_t n) {
    uf_module_tables t;
    uf_error e;
    uf_error_clear(&e);
    if (tables(&t, &e) == 0 && t.libs.libs[i].get) t.libs.libs[i].get(buf, n);
    else snprintf(buf, n, "unknown (%s)", e.msg);
}

static int lazy_figures(const struct cJSON *prov, const char *results_dir, uf_figures *out, uf_error *err) {
    uf_module_tables t;
    int rc = tables(&t, err);
    memset(out, 0, sizeof *out);
    return rc ? rc : t.kit && t.kit->figures ? t.kit->figures(prov, results_dir, out, err) : 0;
}

static int lazy_zip(const char *path, const uf_zip_entry *entries, size_t n, long long mtime, uf_error *err) {
    uf_module_tables t;
    int rc = tables(&t, err);
    if (rc) return rc;
    if (!t.kit || !t.kit->zip) return UF_ERR(err, UF_ENOTBUILT, NULL, "the stages' code has no zip writer");
    return t.kit->zip(path, entries, n, mtime, err);
}

const uf_report_kit *uf_lazy_report_kit(void) {
    static const uf_report_kit kKit = {lazy_figures, lazy_zip};
    return &kKit;
}

static int lazy_load(uf_error *err) {
    uf_module_tables t;
    return tables(&t, err);
}

/* ---- the library-version memo ---- */

static const char *env_or_dash(const char *name) {
    const char *v = getenv(name);
    return v && v[0] ? v : "-";
}

static int clean(const char *s) { return !strpbrk(s, "\t\n"); }

/* 1 when the memo in state_dir holds the versions of the files loadable now (texts filled). */
static int memo_read(const char *state_dir, char (*texts)[128], size_t n) {
    char path[4200];
    snprintf(path, sizeof path, "%s/libraries.tsv", state_dir);
    size_t len = 0;
    int enoent = 0;
    uf_error e;
    uf_error_clear(&e);
    char *text = uf_fs_read_all(path, &len, &enoent, &e);
    if (!text) return 0;
    int ok = 0, env = 0;
    size_t nv = 0;
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    if (!line || strcmp(line, MEMO_HEADER) != 0) goto done;
    char (*got)[128] = calloc(n ? n : 1, sizeof *got);
    if (!got) goto done;
    ok = 1;
    while (ok && (line = strtok_r(NULL, "\n", &save)) != NULL) {
        char *f[6], *s2 = NULL;
        size_t k = 0;
        for (char *p = strtok_r(line, "\t", &s2); p && k < 6; p = strtok_r(NULL, "\t", &s2)) f[k++] = p;
        struct stat sb;
        if (k == 3 && strcmp(f[0], "E") == 0) {
            env = strcmp(f[1], env_or_dash("LD_LIBRARY_PATH")) == 0 && strcmp(f[2], env_or_dash("LD_PRELOAD")) == 0;
            ok = env;
        } else if (k == 6 && strcmp(f[0], "F") == 0) {
            long long mt = stat(f[5], &sb) == 0 ? (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec : -1;
            ok = mt >= 0 && strtoull(f[1], NULL, 10) == (unsigned long long)sb.st_dev &&
                 strtoull(f[2], NULL, 10) == (unsigned long long)sb.st_ino &&
                 strtoll(f[3], NULL, 10) == (long long)sb.st_size && strtoll(f[4], NULL, 10) == mt;
        } else if (k == 3 && strcmp(f[0], "V") == 0) {
            ok = nv < n && strcmp(f[1], uf_lazy_libs[nv].name) == 0;
            if (ok) snprintf(got[nv++], sizeof got[0], "%s", f[2]);
        } else {
            ok = 0;
        }
    }
    ok = ok && env && nv == n;
    if (ok) memcpy(texts, got, n * sizeof *got);
    free(got);
done:
    free(text);
    return ok;
}

typedef struct files { char *p; size_t n, cap; int bad; } files;

static void add(files *b, const char *s) {
    size_t k = strlen(s);
    if (b->bad || b->n + k + 1 > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 8192;
        while (cap < b->n + k + 1) cap *= 2;
        char *p = b->bad ? NULL : realloc(b->p, cap);
        if (!p) { b->bad = 1; return; }
        b->p = p, b->cap = cap;
    }
    memcpy(b->p + b->n, s, k + 1);
    b->n += k;
}

static void add_file(files *b, const char *path) {
    struct stat sb;
    char line[PATH_MAX + 128];
    if (!path || !path[0] || !clean(path) || stat(path, &sb) != 0) return;
    snprintf(line, sizeof line, "F\t%llu\t%llu\t%lld\t%lld\t%s\n", (unsigned long long)sb.st_dev,
             (unsigned long long)sb.st_ino, (long long)sb.st_size,
             (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec, path);
    add(b, line);
}

static int loaded_file(struct dl_phdr_info *info, size_t size, void *ctx) {
    (void)size;
    add_file(ctx, info->dlpi_name); /* the executable's own entry has no name */
    return 0;
}

static void memo_write(const char *state_dir, char (*texts)[128], size_t n) {
    const char *lp = env_or_dash("LD_LIBRARY_PATH"), *pre = env_or_dash("LD_PRELOAD");
    if (!clean(lp) || !clean(pre)) return;
    files b = {0};
    add(&b, MEMO_HEADER "\nE\t");
    add(&b, lp);
    add(&b, "\t");
    add(&b, pre);
    add(&b, "\n");
    char exe[PATH_MAX];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k > 0) exe[k] = '\0', add_file(&b, exe);
    add_file(&b, "/etc/ld.so.cache");
    dl_iterate_phdr(loaded_file, &b);
    for (size_t i = 0; i < n; i++) {
        if (!clean(texts[i])) { b.bad = 1; break; }
        add(&b, "V\t");
        add(&b, uf_lazy_libs[i].name);
        add(&b, "\t");
        add(&b, texts[i]);
        add(&b, "\n");
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/libraries.tsv", state_dir);
    uf_error ignored;
    uf_error_clear(&ignored);
    if (!b.bad) (void)uf_fs_write_atomic(path, NULL, b.p, b.n, 0644, 0, &ignored); /* best effort */
    free(b.p);
}

static void ask_all(const char *state_dir, char (*texts)[128], size_t n) {
    if (n != uf_lazy_n_libs || (state_dir && memo_read(state_dir, texts, n))) return;
    uf_module_tables t;
    uf_error e;
    uf_error_clear(&e);
    if (tables(&t, &e) != 0) {
        for (size_t i = 0; i < n; i++) snprintf(texts[i], sizeof texts[i], "unknown (%.100s)", e.msg);
        return;
    }
    for (size_t i = 0; i < n; i++)
        if (t.libs.libs[i].get) t.libs.libs[i].get(texts[i], sizeof texts[i]);
    if (state_dir) memo_write(state_dir, texts, n);
}

void uf_lazy_registry(uf_registry *out) {
    out->stages = uf_lazy_stages;
    out->n_stages = uf_lazy_n_stages;
    out->schemas = uf_embedded_schemas;
    out->n_schemas = uf_embedded_schemas_count;
    out->formats = uf_lazy_formats;
    out->n_formats = uf_lazy_n_formats;
    out->load = lazy_load;
}

void uf_lazy_lib_versions(uf_lib_versions *out) {
    out->libs = uf_lazy_libs;
    out->n = uf_lazy_n_libs;
    out->ask_all = ask_all;
}
