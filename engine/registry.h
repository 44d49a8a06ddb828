/* engine/registry.h: the set of stages, schemas and artifact formats an engine run knows.
 *
 * The engine never reaches for a global table: the CLI hands it uf_builtin_registry()
 * (stages/registry.c), and engine tests hand it a registry of test-only stages. */
#ifndef UF_ENGINE_REGISTRY_H
#define UF_ENGINE_REGISTRY_H

#include <stddef.h>

#include "engine/stage.h"

/* A stage's schema: JSON text of the schemas/<name>.json form (see docs/workflow-format.md). */
typedef struct uf_schema_src {
    const char *name; /* stage name */
    const char *json; /* the schema text; static storage */
} uf_schema_src;

/* How one artifact type is stored and published. */
typedef struct uf_format {
    const char *type;              /* "mesh" */
    const char *canonical_ext;     /* "ply": the extension of the stored object's bytes */
    const char *const *publish_exts; /* NULL-terminated: extensions publish can write */
    /* Converts the canonical file `src` into `dst` in the format of extension `ext`
     * (without dot).  Called only for ext != canonical_ext, unless convert_canonical; NULL
     * when none are needed. */
    int (*convert)(const char *src, const char *dst, const char *ext, uf_error *err);
    /* 1: convert also publishes the canonical extension (a volume: float64, which ImageJ
     * cannot open, is published as float32; other volumes are copied by convert) */
    int convert_canonical;
    /* What the canonical file `path` holds, in a few words for `unwrapflow show` (a volume:
     * "float32 41x257x513x3"), into out (n bytes); NULL when the type has none. */
    int (*describe)(const char *path, char *out, size_t n, uf_error *err);
} uf_format;

typedef struct uf_registry {
    const uf_stage *stages;        /* sorted by name, unique */
    size_t n_stages;
    const uf_schema_src *schemas;  /* one per stage; any order */
    size_t n_schemas;
    const uf_format *formats;      /* one per artifact type */
    size_t n_formats;
    /* Makes the stages' code ready in this process (the executable loads it on demand,
     * stages/lazy.h); the engine calls it before it forks a stage, so that each child
     * inherits the loaded code.  NULL when the code is linked in. */
    int (*load)(uf_error *err);
} uf_registry;

/* Looks a stage (schema, format) up by name; NULL when absent. */
const uf_stage *uf_registry_stage(const uf_registry *reg, const char *name);
const char *uf_registry_schema(const uf_registry *reg, const char *stage_name);
const uf_format *uf_registry_format(const uf_registry *reg, const char *type);

/* Fills `out` with the built-in registry of all stages (stages/registry.c); the tables it
 * points to are static const. */
void uf_builtin_registry(uf_registry *out);

#endif
