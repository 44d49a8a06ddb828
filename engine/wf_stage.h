/* engine/wf_stage.h: one entry of `stages:` → a uf_wf_stage (internal to the loader).
 *
 * Checks a stage's keys, its `run:` against the registry, its params against the stage's
 * schema (compiled once per stage type and kept in the builder), the syntax of its input
 * references (the graph checks what they point at), its publish entries and timeout.
 * Nodes have had their ${vars} substituted already.
 */
#ifndef UF_ENGINE_WF_STAGE_H
#define UF_ENGINE_WF_STAGE_H

#include <stddef.h>

#include "base/error.h"
#include "engine/registry.h"
#include "engine/strmap.h"
#include "engine/workflow.h"
#include "engine/yaml_doc.h"

struct uf_schema;

typedef struct uf_stage_builder {
    const uf_registry *reg;
    uf_arena *arena;            /* the workflow's: strings and arrays of the stages */
    const char *dir;            /* the workflow folder, for input-file params */
    struct uf_schema **schemas; /* reg->n_stages slots, compiled on first use */
    uf_strmap published;        /* normalised publish path → stage index */
    const uf_workflow *wf;      /* for stage ids in messages */
} uf_stage_builder;

int uf_stage_builder_init(uf_stage_builder *b, const uf_registry *reg, uf_arena *arena,
                          const char *dir, const uf_workflow *wf, size_t n_stages, uf_error *err);
void uf_stage_builder_free(uf_stage_builder *b);

/* Fills `st` (the index-th stage) from the pair key: value; 0 or UF_E* with err set. */
int uf_wf_stage_build(uf_stage_builder *b, uf_wf_stage *st, size_t index, const uf_ynode *key,
                      const uf_ynode *value, uf_error *err);

/* Sets a hint "did you mean 'x'?" for `word` among `cands` (n), else, when `list` is set
 * and there are few candidates, "expected one of 'a', 'b'".  Returns UF_EINVAL. */
int uf_hint_closest(uf_error *err, const char *word, const char *const *cands, size_t n, int list);

#endif
