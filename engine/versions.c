/* engine/versions.c: the engine's own version and those of the libraries it links,
 * asked of each library at run time (see versions.h). */
#include "engine/versions.h"

#include <stdio.h>
#include <stdlib.h>

#include <cjson/cJSON.h>
#include <openssl/crypto.h>
#include <yaml.h>

#ifndef UF_VERSION
#define UF_VERSION "0.0.0"
#endif
#ifndef UF_GIT_COMMIT
#define UF_GIT_COMMIT "unknown"
#endif

const char *uf_engine_version(void) { return UF_VERSION; }
const char *uf_engine_commit(void) { return UF_GIT_COMMIT[0] ? UF_GIT_COMMIT : "unknown"; }

#ifndef UF_HOME_PAGE
#define UF_HOME_PAGE ""
#endif
const char *uf_engine_home_page(void) { return UF_HOME_PAGE[0] ? UF_HOME_PAGE : NULL; }

/* pyproject.toml's version at that commit; the reference docs (shared/reference) and the
 * oracle were made from it */
static const uf_reference_version kReference = {"u-Unwrap3D", "1.0.1", "496a468dcd47e76ea4d0873a3de12caa6d4b6f9c",
                                                "https://github.com/DanuserLab/u-unwrap3D"};
const uf_reference_version *uf_reference(void) { return &kReference; }

const char *uf_compiler_version(void) {
#if defined(__clang__)
    return "Clang " __clang_version__;
#elif defined(__GNUC__)
    return "GCC " __VERSION__;
#else
    return "unknown";
#endif
}

cJSON *uf_versions_json(const uf_lib_versions *extra, const char *state_dir) {
    cJSON *v = cJSON_CreateObject();
    if (!v) return NULL;
    cJSON_AddStringToObject(v, "compiler", uf_compiler_version());
    cJSON_AddStringToObject(v, "libyaml", yaml_get_version_string());
    cJSON_AddStringToObject(v, "cJSON", cJSON_Version());
    cJSON_AddStringToObject(v, "OpenSSL", OpenSSL_version(OPENSSL_VERSION));
    size_t n = extra ? extra->n : 0;
    char (*texts)[128] = n ? calloc(n, sizeof *texts) : NULL;
    if (n && !texts) { cJSON_Delete(v); return NULL; }
    for (size_t i = 0; i < n; i++) snprintf(texts[i], sizeof texts[i], "unknown");
    if (n && extra->ask_all) extra->ask_all(state_dir, texts, n);
    for (size_t i = 0; i < n; i++) {
        if (!extra->ask_all && extra->libs[i].get) extra->libs[i].get(texts[i], sizeof texts[i]);
        texts[i][sizeof texts[i] - 1] = '\0';
        cJSON_AddStringToObject(v, extra->libs[i].name, texts[i]);
    }
    free(texts);
    return v;
}
