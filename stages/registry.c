/* stages/registry.c: the built-in registry: the stage table, the embedded schemas and the
 * artifact formats.
 *
 * The table is generated from schemas/<name>.json (stages/table_gen.c writes it into the
 * build folder with stages/stages.h): a stage is registered by its schema, and is given one
 * only when it is finished, every parameter in it working.  tests/stages/registry_test.c
 * checks the conventions: every stage has its stage file, its test and a README entry, every
 * stage file a schema, every port a known artifact type (docs/adding-a-stage.md). */
#include "engine/registry.h"

#include "stages/glue/artifact.h"
#include "stages/stages.h"

extern const uf_schema_src uf_embedded_schemas[];
extern const size_t uf_embedded_schemas_count;

void uf_builtin_registry(uf_registry *out) {
    size_t nf = 0;
    out->stages = uf_builtin_stages;
    out->n_stages = uf_builtin_n_stages;
    out->schemas = uf_embedded_schemas;
    out->n_schemas = uf_embedded_schemas_count;
    out->formats = uf_artifact_formats(&nf);
    out->n_formats = nf;
    out->load = NULL;
}
