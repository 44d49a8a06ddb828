/* stages/glue/params.c: parameter conversions shared by the stages (see params.h). */
#include "stages/glue/params.h"

#include <cjson/cJSON.h>
#include <stdlib.h>

int uf_param_count(const uf_stage_ctx *sc, const char *name, int max) {
    long long v = uf_param_int(sc, name);
    return v > max ? max : v < 0 ? 0 : (int)v;
}

void uf_param_unused(uf_stage_ctx *sc, const char *name, const char *default_json) {
    const cJSON *v = uf_param_json(sc, name);
    cJSON *d = cJSON_Parse(default_json);
    if (v && d && !cJSON_Compare(v, d, 1)) {
        char *t = cJSON_PrintUnformatted(v);
        uf_warn(sc, "'%s' is set to '%s' but has no effect: the reference accepts it and does not use it", name,
                t ? t : "?");
        free(t);
    }
    cJSON_Delete(d);
}
