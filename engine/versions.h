/* engine/versions.h: versions of the libraries a run used, asked at run time.
 *
 * The engine asks libyaml, cJSON and libcrypto itself.  Libraries only stages link
 * (CHOLMOD, CGAL, libtiff, matio) are asked through a table the caller hands in — the
 * stages side fills it (stages/ knows those libraries; the engine must not link them) and
 * the CLI passes it to uf_main_with_versions.  Each entry writes its version text into a
 * buffer; the table is static const and each getter pure, so no state is shared. */
#ifndef UF_ENGINE_VERSIONS_H
#define UF_ENGINE_VERSIONS_H

#include <stddef.h>

struct cJSON;

typedef struct uf_lib_version {
    const char *name;                      /* "CHOLMOD", "CGAL", "libtiff", "matio" */
    void (*get)(char *buf, size_t n);      /* writes e.g. "5.12.0"; always NUL-terminates */
} uf_lib_version;

typedef struct uf_lib_versions {
    const uf_lib_version *libs;            /* borrowed; n entries */
    size_t n;
    /* Optional: asks all n at once, texts[i] for libs[i] (each NUL-terminated).  state_dir
     * is the run's cache state folder, where the asker may remember the answers for as long
     * as the library files stay the same (stages/lazy.c), or NULL.  When NULL, each get()
     * is called. */
    void (*ask_all)(const char *state_dir, char (*texts)[128], size_t n);
} uf_lib_versions;

/* The engine's version ("0.1.0") and git commit ("abc1234…" or "unknown"). */
const char *uf_engine_version(void);
const char *uf_engine_commit(void);
/* The home page the build was configured with (-DUF_HOME_PAGE=https://...), or NULL: the
 * project records none of its own, so by default there is none. */
const char *uf_engine_home_page(void);

/* The u-Unwrap3D the stages follow (their names, arguments and results): its name, release,
 * the git commit of DanuserLab/u-unwrap3D the stages were written and checked against, and
 * its home page. */
typedef struct uf_reference_version { const char *name, *version, *commit, *url; } uf_reference_version;
const uf_reference_version *uf_reference(void);
/* "GCC 12.2.0" (the compiler that built the engine; the stages are built by the same). */
const char *uf_compiler_version(void);

/* An object {name: version} of the compiler, libyaml, cJSON, OpenSSL and then every entry of `extra`
 * (may be NULL), in that order; state_dir as for ask_all (may be NULL).  Caller frees
 * with cJSON_Delete. */
struct cJSON *uf_versions_json(const uf_lib_versions *extra, const char *state_dir);

#endif
