/* engine/versions.c: the engine's own version and those of the libraries it links,
 * asked of each library at run time (see versions.h). */
#include "engine/versions.h"

#include <stdio.h>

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

cJSON *uf_versions_json(const uf_lib_versions *extra) {
    cJSON *v = cJSON_CreateObject();
    if (!v) return NULL;
    cJSON_AddStringToObject(v, "libyaml", yaml_get_version_string());
    cJSON_AddStringToObject(v, "cJSON", cJSON_Version());
    cJSON_AddStringToObject(v, "OpenSSL", OpenSSL_version(OPENSSL_VERSION));
    for (size_t i = 0; extra && i < extra->n; i++) {
        char buf[128] = "unknown";
        if (extra->libs[i].get) extra->libs[i].get(buf, sizeof buf);
        buf[sizeof buf - 1] = '\0';
        cJSON_AddStringToObject(v, extra->libs[i].name, buf);
    }
    return v;
}
