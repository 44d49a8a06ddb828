/* stages/registry.c: the one sorted table of stages.
 *
 * A stage is listed here only when it is finished: every parameter in its schema works.
 * tests/stages/registry_test.c checks the table is sorted and unique, that every stage has
 * schemas/<name>.json, tests/stages/<name>_test.c and a CMake entry, and that every schema
 * has a stage. */
#include "engine/registry.h"

#include <string.h>

#include "stages/core/artifact.h"
#include "stages/stages.h"

extern const uf_schema_src uf_embedded_schemas[];
extern const size_t uf_embedded_schemas_count;

static const uf_stage kStages[] = {
    /* {name, version, summary, inputs, outputs, run} — keep sorted by name */
    {NULL, 0, NULL, NULL, NULL, NULL},
};

void uf_builtin_registry(uf_registry *out) {
    size_t nf = 0;
    out->stages = kStages;
    out->n_stages = sizeof kStages / sizeof kStages[0] - 1; /* less the sentinel row */
    out->schemas = uf_embedded_schemas;
    out->n_schemas = uf_embedded_schemas_count;
    out->formats = uf_artifact_formats(&nf);
    out->n_formats = nf;
}
