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

int uf_param_voxel_size(const uf_stage_ctx *sc, const char *name, double zyx[3]) {
    if (uf_param_is_null(sc, name)) return 0;
    const cJSON *j = uf_param_json(sc, name);
    if (cJSON_IsArray(j)) {
        for (int k = 0; k < 3; k++) zyx[k] = uf_param_array_number(sc, name, (size_t)k);
        return 1;
    }
    zyx[0] = zyx[1] = zyx[2] = uf_param_number(sc, name);
    return 1;
}
