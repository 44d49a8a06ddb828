/* engine/registry.c: look-ups in a uf_registry (stages are sorted: binary search). */
#include "engine/registry.h"

#include <stdlib.h>
#include <string.h>

static int cmp_stage(const void *key, const void *elem) {
    return strcmp((const char *)key, ((const uf_stage *)elem)->name);
}

const uf_stage *uf_registry_stage(const uf_registry *reg, const char *name) {
    if (!reg || !name || !reg->n_stages) return NULL;
    return bsearch(name, reg->stages, reg->n_stages, sizeof reg->stages[0], cmp_stage);
}

const char *uf_registry_schema(const uf_registry *reg, const char *stage_name) {
    if (!reg || !stage_name) return NULL;
    for (size_t i = 0; i < reg->n_schemas; i++)
        if (strcmp(reg->schemas[i].name, stage_name) == 0) return reg->schemas[i].json;
    return NULL;
}

const uf_format *uf_registry_format(const uf_registry *reg, const char *type) {
    if (!reg || !type) return NULL;
    for (size_t i = 0; i < reg->n_formats; i++)
        if (strcmp(reg->formats[i].type, type) == 0) return &reg->formats[i];
    return NULL;
}
