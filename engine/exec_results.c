/* engine/exec_results.c: the executor's per-stage results (one block per kind of array, see
 * exec.h) and the --target / --force selection over them. */
#include "engine/exec.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/stagectx.h"

uf_stage_result *uf_exec_results_new(const uf_workflow *wf) {
    /* one block for all the per-stage arrays: hashes first (alignment), then flags */
    size_t n = wf->n_stages, n_hash = 0, n_out = 0;
    for (size_t i = 0; i < n; i++) {
        size_t no = uf_port_count(wf->stages[i].def->outputs);
        n_hash += wf->stages[i].n_inputs + wf->stages[i].n_file_params + no;
        n_out += no;
    }
    uf_stage_result *res = calloc(n ? n : 1, sizeof *res);
    uf_hash *hashes = calloc(n_hash + 1, sizeof *hashes);
    char **pub = calloc(n_out + 1, sizeof *pub);
    unsigned char *present = calloc(n_out + 1, 1);
    char *reasons = calloc(n ? n : 1, UF_REASON_MAX), *failures = calloc(n ? n : 1, UF_FAILURE_MAX);
    if (!res || !hashes || !pub || !present || !reasons || !failures) {
        free(res);
        free(hashes);
        free(pub);
        free(present);
        free(reasons);
        free(failures);
        return NULL;
    }
    res[0].reason = reasons; /* also when n == 0: res[0] holds every block's start */
    res[0].failure = failures;
    for (size_t i = 0; i < n; i++) {
        const uf_wf_stage *st = &wf->stages[i];
        uf_stage_result *r = &res[i];
        r->needed = 1;
        r->n_outputs = uf_port_count(st->def->outputs);
        r->in_hashes = hashes;
        r->file_hashes = hashes + st->n_inputs;
        r->out_hashes = hashes + st->n_inputs + st->n_file_params;
        hashes += st->n_inputs + st->n_file_params + r->n_outputs;
        r->out_present = present;
        present += r->n_outputs;
        r->published = pub;
        pub += r->n_outputs;
        r->reason = reasons + i * UF_REASON_MAX;
        r->failure = failures + i * UF_FAILURE_MAX;
    }
    /* res[0] (or the empty result when n == 0) holds the blocks' starts for the free */
    if (n == 0) {
        res[0].in_hashes = hashes;
        res[0].out_present = present;
        res[0].published = pub;
    }
    return res;
}

void uf_exec_results_free(uf_stage_result *res, size_t n) {
    if (!res) return;
    for (size_t i = 0; i < n; i++) {
        uf_stage_result *r = &res[i];
        for (size_t k = 0; k < r->n_outputs; k++) free(r->published[k]);
        cJSON_Delete(r->metrics);
        cJSON_Delete(r->warnings);
        cJSON_Delete(r->executor);
        free(r->agent);
    }
    free(res[0].in_hashes);
    free(res[0].out_present);
    free(res[0].published);
    free(res[0].reason);
    free(res[0].failure);
    free(res);
}

static long find_or_hint(const uf_workflow *wf, const char *id, const char *what, uf_error *err) {
    long i = uf_workflow_find(wf, id);
    if (i >= 0) return i;
    UF_ERR(err, UF_EINVAL, NULL, "unknown stage id '%s' for %s", id, what);
    if (wf->n_stages) {
        /* the closest id by common prefix length, then file order */
        size_t best = 0, best_len = 0;
        for (size_t k = 0; k < wf->n_stages; k++) {
            size_t l = 0;
            while (id[l] && id[l] == wf->stages[k].id[l]) l++;
            if (l > best_len) { best = k; best_len = l; }
        }
        uf_error_hint(err, "the workflow's stages are '%s'%s; did you mean '%s'?", wf->stages[0].id,
                      wf->n_stages > 1 ? ", ..." : "", wf->stages[best].id);
    }
    return -1;
}

int uf_exec_select(const uf_workflow *wf, uf_stage_result *res, const char *const *targets,
                   size_t n_targets, const char *const *forces, size_t n_forces, int force_all,
                   uf_error *err) {
    for (size_t i = 0; i < wf->n_stages; i++) {
        res[i].needed = n_targets == 0;
        res[i].forced = force_all;
    }
    for (size_t t = 0; t < n_targets; t++) {
        long i = find_or_hint(wf, targets[t], "--target", err);
        if (i < 0) return UF_EINVAL;
        res[i].needed = 1;
    }
    /* close over ancestors: reverse topological order sees every consumer first */
    for (size_t k = wf->n_stages; k-- > 0;) {
        size_t i = wf->order[k];
        if (!res[i].needed) continue;
        for (size_t e = 0; e < wf->stages[i].n_inputs; e++) res[wf->stages[i].inputs[e].from_index].needed = 1;
    }
    for (size_t f = 0; f < n_forces; f++) {
        long i = find_or_hint(wf, forces[f], "--force", err);
        if (i < 0) return UF_EINVAL;
        res[i].forced = 1;
    }
    return 0;
}
