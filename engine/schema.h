/* engine/schema.h: a stage's parameter schema, compiled, and params checked against it.
 *
 * The schema language is a JSON Schema subset (docs/workflow-format.md):
 *     {"type": "object",
 *      "properties": {"delta": {"type": "number", "default": 1e-4, "exclusiveMinimum": 0,
 *                               "description": "step size"}, ...},
 *      "required": ["meshfile"]}
 * with property keywords type ("integer" "number" "boolean" "string" "array" "null", or a
 * list of them), default, minimum, maximum, exclusiveMinimum, exclusiveMaximum, enum,
 * items (for arrays; a property schema), minItems, maxItems, description, and format
 * ("input-file": the value is a path to a file the stage reads).  Properties not listed
 * are errors (additionalProperties false is implied).
 *
 * Validation goes from YAML nodes (which know where they are written) straight to the
 * cJSON params the stage reads, so every message points at the offending value.
 */
#ifndef UF_ENGINE_SCHEMA_H
#define UF_ENGINE_SCHEMA_H

#include <stddef.h>

#include "base/error.h"
#include "engine/yaml_doc.h"

struct cJSON;
typedef struct uf_schema uf_schema;

/* Compiles the schema text of stage `stage_name`; caller frees with uf_schema_free.  NULL
 * with err set (UF_EINTERNAL: the schema is part of the program) when the text is not
 * valid JSON or uses a keyword or type outside the subset. */
uf_schema *uf_schema_compile(const char *stage_name, const char *json, uf_error *err);
void uf_schema_free(uf_schema *s);

/* Number of properties and the i-th name, in schema order (borrowed). */
size_t uf_schema_count(const uf_schema *s);
const char *uf_schema_name(const uf_schema *s, size_t i);

/* Index of property `name`, or -1. */
long uf_schema_find(const uf_schema *s, const char *name);

/* Whether property i has "format": "input-file". */
int uf_schema_is_input_file(const uf_schema *s, size_t i);

/* Checks `params` (a mapping node, or NULL for none) and returns the params object: every
 * property in schema order, given values converted, the rest from defaults (null when a
 * property has neither; required ones must be given).  Input-file values are made absolute
 * against `dir` and must name regular files.  `at` is where to report missing required
 * params (the stage's key).  Caller frees with cJSON_Delete; NULL with err set. */
struct cJSON *uf_schema_apply(const uf_schema *s, const uf_ynode *params, const uf_ynode *at,
                              const char *dir, uf_error *err);

#endif
