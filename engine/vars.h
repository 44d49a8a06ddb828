/* engine/vars.h: a workflow's `vars:` and their `${name}` substitution.
 *
 * Vars come from the merged `vars:` mapping and the --var NAME=VALUE overrides (which win).
 * A var's value is a scalar or a flat list of scalars (voxel_size: [z, y, x]) and may itself
 * use other vars; a cycle is an error naming its vars.  A list passes only whole ("${v}"
 * takes the list) or as ${v:min} / ${v:max}, its smallest / largest number (of a number
 * var: the number itself), typed as that number when the scalar is exactly the reference.  In any other scalar, `${name}` is replaced by the var's text and `$${` stands for
 * a literal `${`.  A scalar that is exactly one `${name}` takes the var's value *and type*
 * (`pad: "${pad}"` with `pad: 25` is the integer 25); a scalar mixing text and references
 * is typed after substitution as it was written (plain: by the core schema; quoted: a
 * string).  Unknown vars are errors at the reference, with the closest name as a hint.
 */
#ifndef UF_ENGINE_VARS_H
#define UF_ENGINE_VARS_H

#include <stddef.h>

#include "base/error.h"
#include "engine/yaml_doc.h"

struct cJSON;
typedef struct uf_vars uf_vars;

/* Builds and resolves the vars of `map` (a mapping, or NULL for none) with the overrides
 * "NAME=VALUE" (n_overrides; each recorded as origin "--var NAME=VALUE").  Nodes are
 * substituted in place; new text comes from `arena`.  Caller frees with uf_vars_free;
 * NULL with err set on a non-scalar value, a bad name, an unknown var or a cycle. */
uf_vars *uf_vars_new(uf_ynode *map, const char *const *overrides, size_t n_overrides,
                     uf_arena *arena, uf_error *err);
void uf_vars_free(uf_vars *v);

/* Replaces the ${...} in every scalar value under `node` (keys are left alone). */
int uf_vars_substitute(const uf_vars *v, uf_ynode *node, uf_arena *arena, uf_error *err);

/* The resolved vars as a JSON object in definition order (file vars first, then new
 * override vars), values typed; caller frees with cJSON_Delete.  NULL: no memory. */
struct cJSON *uf_vars_json(const uf_vars *v);

#endif
