/* engine/slurm_job.c: `unwrapflow _job DESCRIPTION.json`, one stage in a Slurm job.
 *
 * The description (written by the engine, slurm.c) names the dataset's workflow file, the
 * --set and --var it was loaded with, its results folder, the cache and the stage id.  The
 * job loads the workflow as the engine did, opens the cache and runs the local executor with
 * the stage as its only target: every ancestor is a hit (their jobs ran before this one),
 * the stage itself is a hit when another job or run computed its key meanwhile (it exits at
 * once), else it runs under its key's lock and its outputs and action go into the cache.
 * Nothing is published and no plan state is written: the engine does both at the end.  The
 * status file, written atomically (temporary name, rename), says what happened:
 *     {"state": "ran"|"cached"|"failed"|"cancelled", "reason", "failure", "key", "node",
 *      "job_id", "wall_s"}
 * SIGTERM (scancel, a time limit) cancels the stage as SIGINT cancels a run: its child is
 * stopped, nothing half-written enters the cache, the key's lock is released. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/exec.h"
#include "engine/fs.h"
#include "engine/planstate.h"
#include "engine/progress.h"
#include "engine/slurm.h"
#include "engine/workflow.h"

static const char **strings(const cJSON *arr, size_t *n) {
    *n = (size_t)cJSON_GetArraySize(arr);
    const char **v = calloc(*n + 1, sizeof *v);
    size_t k = 0;
    for (const cJSON *e = arr ? arr->child : NULL; v && e; e = e->next)
        if (cJSON_IsString(e)) v[k++] = e->valuestring;
    *n = k;
    return v;
}

static const char *str(const cJSON *o, const char *k) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static void write_status(const char *path, const char *state, const char *reason, const char *failure,
                         const uf_hash *key, double wall) {
    cJSON *s = cJSON_CreateObject();
    char host[256] = "", hex[65] = "";
    gethostname(host, sizeof host - 1);
    if (key) uf_hash_hex(key, hex);
    const char *job = getenv("SLURM_JOB_ID"), *aj = getenv("SLURM_ARRAY_JOB_ID"), *at = getenv("SLURM_ARRAY_TASK_ID");
    char jid[64];
    if (aj && at) snprintf(jid, sizeof jid, "%s_%s", aj, at);
    else snprintf(jid, sizeof jid, "%s", job ? job : "");
    cJSON_AddStringToObject(s, "state", state);
    cJSON_AddStringToObject(s, "reason", reason ? reason : "");
    cJSON_AddStringToObject(s, "failure", failure ? failure : "");
    cJSON_AddStringToObject(s, "key", hex);
    cJSON_AddStringToObject(s, "node", host);
    cJSON_AddStringToObject(s, "job_id", jid);
    cJSON_AddNumberToObject(s, "wall_s", wall);
    char *text = cJSON_Print(s);
    uf_error e;
    uf_error_clear(&e);
    if (text && uf_fs_write_atomic(path, NULL, text, strlen(text), 0644, 0, &e) != 0)
        fprintf(stderr, "unwrapflow _job: cannot write the status file: %s\n", e.msg);
    free(text);
    cJSON_Delete(s);
}

int uf_slurm_job_main(const char *desc_path, const uf_registry *reg, const uf_lib_versions *libs) {
    (void)libs;
    uf_error err;
    uf_error_clear(&err);
    size_t n = 0;
    int enoent = 0;
    char *text = uf_fs_read_all(desc_path, &n, &enoent, &err);
    cJSON *d = text ? cJSON_ParseWithLength(text, n) : NULL;
    free(text);
    const char *wf_path = str(d, "workflow"), *cache_dir = str(d, "cache"), *stage = str(d, "stage");
    const char *status = str(d, "status"), *results = str(d, "results");
    if (!wf_path || !cache_dir || !stage || !status) {
        fprintf(stderr, "unwrapflow _job: '%s' is not a job description\n", desc_path);
        cJSON_Delete(d);
        return 2;
    }
    size_t n_sets = 0, n_vars = 0;
    const char **sets = strings(cJSON_GetObjectItemCaseSensitive(d, "sets"), &n_sets);
    const char **vars = strings(cJSON_GetObjectItemCaseSensitive(d, "vars"), &n_vars);
    int force = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(d, "force"));
    char *memo = uf_fs_join(cache_dir, "state/yaml");
    uf_load_opts lo = {sets, n_sets, vars, n_vars, results, memo};
    uf_workflow *wf = uf_workflow_load(wf_path, &lo, reg, &err);
    free(memo);
    uf_cache *c = wf ? uf_cache_open(cache_dir, &err) : NULL;
    int rc = c ? 0 : err.code ? err.code : UF_EINVAL;
    const char *durable = getenv("UNWRAPFLOW_DURABLE");
    if (c && durable && !strcmp(durable, "0")) uf_cache_set_durable(c, 0);
    uf_stage_result *res = !rc ? uf_exec_results_new(wf) : NULL;
    if (!rc && !res) rc = UF_ERR(&err, UF_ENOMEM, NULL, "out of memory");
    const char *targets[1] = {stage};
    if (!rc) rc = uf_exec_select(wf, res, targets, 1, targets, force ? 1 : 0, 0, &err);
    char pname[200];
    uf_pstate *ps = NULL;
    if (!rc) { /* the explanation a local run would give, from the same plan state */
        uf_pstate_name(wf->path, NULL, pname, sizeof pname); /* explanations only */
        ps = uf_pstate_load(cache_dir, pname, &err);
    }
    int exit_status = 1;
    if (!rc) {
        uf_progress_sink p;
        uf_progress_init(&p, stderr, 0);
        uf_exec_opts eo = {0};
        eo.jobs = 1;
        eo.reg = reg;
        eo.progress = &p;
        eo.prev_state = ps;
        int xrc = uf_exec_run(c, wf, res, &eo, &err);
        long i = uf_workflow_find(wf, stage);
        const uf_stage_result *r = &res[i];
        const char *state = r->outcome == UF_OUT_RAN ? "ran" : r->outcome == UF_OUT_CACHED ? "cached"
                          : xrc == UF_ECANCEL ? "cancelled" : "failed";
        const char *failure = r->failure[0] ? r->failure : xrc && xrc != UF_ESTAGE ? err.msg : "";
        if (r->outcome == UF_OUT_SKIPPED && xrc != UF_ECANCEL) { /* an ancestor failed here */
            for (size_t k = 0; k < wf->n_stages; k++)
                if (res[k].outcome == UF_OUT_FAILED) { failure = res[k].failure; break; }
        }
        write_status(status, state, r->reason, failure, r->key_known ? &r->key : NULL, r->wall_s);
        exit_status = r->outcome == UF_OUT_RAN || r->outcome == UF_OUT_CACHED ? 0 : 1;
        uf_error me;
        uf_error_clear(&me);
        uf_cache_flush_memo(c, &me);
    } else {
        char line[2048];
        uf_error_format(&err, line, sizeof line);
        fprintf(stderr, "unwrapflow _job: %s\n", line);
        write_status(status, "failed", "", err.msg, NULL, 0);
    }
    uf_pstate_free(ps);
    if (res) uf_exec_results_free(res, wf->n_stages);
    uf_cache_close(c);
    uf_workflow_free(wf);
    free(sets);
    free(vars);
    cJSON_Delete(d);
    return exit_status;
}
