/* engine/plan.h: cache keys, cache look-ups and the reason a stage runs.
 *
 * A stage's key is the SHA-256 of the canonical JSON
 *     {"cache_format": UF_CACHE_FORMAT, "inputs": {port: object hash}, "params": {...},
 *      "stage": name, "version": n}
 * where params are the validated params (defaults filled) with every input-file param
 * replaced by "sha256:<hex>" of the file's content.  The key depends only on content, so an
 * upstream rerun with identical bytes hits downstream (early cutoff), and a param put back
 * to an earlier value finds the earlier action (run cache).  Moving, touching or renaming
 * an input file, or moving the workflow folder, keeps the key.
 *
 * Explanations compare with what the previous run of the same workflow recorded for the
 * same stage id (its plan state entry, planstate.h; see uf_plan_state_entry).
 */
#ifndef UF_ENGINE_PLAN_H
#define UF_ENGINE_PLAN_H

#include <stddef.h>

#include "engine/cache.h"
#include "base/error.h"
#include "engine/hash.h"
#include "engine/workflow.h"

struct cJSON;

#define UF_CACHE_FORMAT 1

/* Hashes st's input-file params into file_hashes (st->n_file_params entries; a null or
 * absent param gets an all-zero hash) and computes the key from in_hashes (parallel to
 * st->inputs).  Returns 0 or an error naming an unreadable input file. */
int uf_plan_key(uf_cache *c, const uf_wf_stage *st, const uf_hash *in_hashes,
                uf_hash *file_hashes, uf_hash *key, uf_error *err);

/* Looks key up: returns 1 on a hit (*action set, caller frees with cJSON_Delete) and 0 on a
 * miss.  On a miss, *objects_missing is 1 when an action exists but names an object no
 * longer in the store, or lacks a required output.  Negative on I/O error. */
int uf_plan_lookup(uf_cache *c, const uf_stage *def, const uf_hash *key,
                   struct cJSON **action, int *objects_missing, uf_error *err);

/* Output hash of `port` named by an action; 0, or -1 when it has none. */
int uf_plan_action_output(const struct cJSON *action, const char *port, uf_hash *out);

/* Why a stage that missed (or is forced) runs, into buf: "forced", "output object missing
 * from cache", "no cached result", or "; "-joined changes since `prev` (the stage's entry
 * in the previous run's state, may be NULL):
 *     stage version 1 → 2
 *     param 'delta' changed 1e-4 → 5e-4
 *     input file 'meshfile' changed
 *     input 'mesh' changed (from stage 'surface')
 */
void uf_plan_reason(const uf_wf_stage *st, const struct cJSON *prev, const uf_hash *file_hashes,
                    const uf_hash *in_hashes, int forced, int objects_missing,
                    char *buf, size_t n);

/* The state entry recording one stage's run (caller frees with cJSON_Delete):
 *     {"run": name, "version": n, "key": hex, "params": {...}, "files": {param: hex},
 *      "inputs": {port: hex}} */
struct cJSON *uf_plan_state_entry(const uf_wf_stage *st, const uf_hash *key,
                                  const uf_hash *file_hashes, const uf_hash *in_hashes);

/* The workflow's id "<name>-<12 hex of the SHA-256 of its absolute path>" (for
 * uf_cache_record_run and the plan state's file name). */
void uf_plan_workflow_id(const uf_workflow *wf, char *out, size_t n);

/* A JSON value as the user would write it in YAML: 1e-4, 0.5, 50, true, pardiso, [1, 2]. */
void uf_plan_format_value(const struct cJSON *v, char *buf, size_t n);

#endif
