/* stages/glue/params.c: parameter conversions shared by the stages (see params.h). */
#include "stages/glue/params.h"

int uf_param_count(const uf_stage_ctx *sc, const char *name, int max) {
    long long v = uf_param_int(sc, name);
    return v > max ? max : v < 0 ? 0 : (int)v;
}
