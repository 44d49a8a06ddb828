/* engine/run.c: uf_run (see run.h).
 *
 * The state kept for explanations (state/plan/<workflow id>.json) is
 *     {"stages": {id: plan state entry}, "published": {path: memo}}
 * and is rewritten only when something in it changed, so a no-op rerun writes only the
 * provenance and the run record. */
#include "engine/run.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/exec.h"
#include "engine/fs.h"
#include "engine/plan.h"
#include "engine/progress.h"
#include "engine/provenance.h"
#include "engine/publish.h"
#include "engine/workflow.h"

static void utc_iso(char out[32]) {
    struct timespec ts;
    struct tm tm;
    clock_gettime(CLOCK_REALTIME, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    size_t n = strftime(out, 32, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(out + n, 32 - n, ".%03dZ", (int)(ts.tv_nsec / 1000000L) % 1000);
}

static void print_plan(FILE *out, const uf_workflow *wf, const uf_stage_result *res) {
    if (!out) return;
    size_t up = 0, would = 0, maybe = 0, bad = 0;
    for (size_t k = 0; k < wf->n_stages; k++) {
        size_t i = wf->order[k];
        const uf_wf_stage *st = &wf->stages[i];
        const uf_stage_result *r = &res[i];
        if (!r->needed) continue;
        switch (r->outcome) {
        case UF_OUT_CACHED: fprintf(out, "  up to date  %s (%s)\n", st->id, st->def->name); up++; break;
        case UF_OUT_WOULD_RUN: fprintf(out, "  would run   %s (%s): %s\n", st->id, st->def->name, r->reason); would++; break;
        case UF_OUT_WOULD_MAYBE: fprintf(out, "  may run     %s (%s): %s\n", st->id, st->def->name, r->reason); maybe++; break;
        default: fprintf(out, "  cannot run  %s (%s): %s\n", st->id, st->def->name, r->failure); bad++; break;
        }
    }
    fprintf(out, "%zu up to date, %zu would run, %zu may run once upstream outputs exist", up, would, maybe);
    if (bad) fprintf(out, ", %zu cannot run", bad);
    fputc('\n', out);
}

/* A state entry for stage i: the plan's fields plus a mirror of its action (outputs,
 * metrics, warnings, timings), so the next no-op run need not read the action. */
static cJSON *entry_for(const uf_workflow *wf, const uf_stage_result *res, size_t i) {
    const uf_wf_stage *st = &wf->stages[i];
    const uf_stage_result *r = &res[i];
    cJSON *e = uf_plan_state_entry(st, &r->key, r->file_hashes, r->in_hashes);
    if (!e) return NULL;
    cJSON *outs = cJSON_AddObjectToObject(e, "outputs");
    for (size_t k = 0; k < r->n_outputs; k++) {
        if (!r->out_present[k]) continue;
        char hex[65];
        uf_hash_hex(&r->out_hashes[k], hex);
        cJSON_AddStringToObject(outs, st->def->outputs[k].name, hex);
    }
    cJSON_AddItemToObject(e, "metrics", r->metrics ? cJSON_Duplicate(r->metrics, 1) : cJSON_CreateObject());
    cJSON_AddItemToObject(e, "warnings", r->warnings ? cJSON_Duplicate(r->warnings, 1) : cJSON_CreateArray());
    cJSON_AddStringToObject(e, "start", r->start);
    cJSON_AddNumberToObject(e, "wall_s", r->wall_s);
    cJSON_AddNumberToObject(e, "cpu_s", r->cpu_s);
    cJSON_AddNumberToObject(e, "peak_rss_kb", (double)r->peak_rss_kb);
    return e;
}

/* The new plan state, moving entries out of `prev` (which is left empty): the previous
 * entries in their order, those of every stage that hit or ran replaced, new ones
 * appended; *dirty when anything differs.  Linear in the number of entries. */
static cJSON *next_state(const uf_workflow *wf, const uf_stage_result *res, cJSON *prev, const cJSON *memo,
                         int *dirty) {
    cJSON *s = cJSON_CreateObject(), *stages = cJSON_CreateObject(), *m = cJSON_CreateObject();
    cJSON *pstages = cJSON_GetObjectItemCaseSensitive(prev, "stages");
    cJSON *pmemo = cJSON_GetObjectItemCaseSensitive(prev, "published");
    unsigned char *added = calloc(wf->n_stages + 1, 1);
    uf_json_index mix, pix;
    if (!s || !stages || !m || !added || uf_json_index_build(memo, &mix) || uf_json_index_build(pmemo, &pix)) {
        cJSON_Delete(s);
        cJSON_Delete(stages);
        cJSON_Delete(m);
        free(added);
        return NULL;
    }
    *dirty |= !prev;
    for (cJSON *e = cJSON_IsObject(pstages) ? pstages->child : NULL, *next; e; e = next) {
        next = e->next;
        long i = uf_workflow_find(wf, e->string);
        const uf_stage_result *r = i >= 0 ? &res[i] : NULL;
        cJSON_DetachItemViaPointer(pstages, e);
        if (r && r->needed && (r->outcome == UF_OUT_CACHED || r->outcome == UF_OUT_RAN)) {
            const uf_wf_stage *st = &wf->stages[i];
            const cJSON *okey = cJSON_GetObjectItemCaseSensitive(e, "key");
            char hex[65];
            uf_hash_hex(&r->key, hex);
            added[i] = 1;
            if (!cJSON_IsString(okey) || strcmp(okey->valuestring, hex) != 0 || r->outcome == UF_OUT_RAN ||
                !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(e, "outputs")) ||
                !cJSON_Compare(cJSON_GetObjectItemCaseSensitive(e, "params"), st->params, 1)) {
                cJSON_Delete(e);
                e = entry_for(wf, res, (size_t)i);
                *dirty = 1;
            }
        }
        if (e) cJSON_AddItemToObject(stages, i >= 0 ? wf->stages[i].id : e->string, e);
    }
    for (size_t i = 0; i < wf->n_stages; i++) {
        const uf_stage_result *r = &res[i];
        if (added[i] || !r->needed || (r->outcome != UF_OUT_CACHED && r->outcome != UF_OUT_RAN)) continue;
        cJSON *e = entry_for(wf, res, i);
        if (e) cJSON_AddItemToObject(stages, wf->stages[i].id, e);
        *dirty = 1;
    }
    for (cJSON *e = cJSON_IsObject(pmemo) ? pmemo->child : NULL, *next; e; e = next) {
        next = e->next;
        const cJSON *now = uf_json_index_get(&mix, e->string);
        cJSON_DetachItemViaPointer(pmemo, e);
        if (now && cJSON_IsString(e) && strcmp(now->valuestring, e->valuestring) != 0) {
            cJSON_SetValuestring(e, now->valuestring);
            *dirty = 1;
        }
        cJSON_AddItemToObject(m, e->string, e);
    }
    for (const cJSON *e = memo ? memo->child : NULL; e; e = e->next) {
        if (uf_json_index_get(&pix, e->string)) continue;
        cJSON_AddStringToObject(m, e->string, e->valuestring);
        *dirty = 1;
    }
    uf_json_index_free(&mix);
    uf_json_index_free(&pix);
    free(added);
    cJSON_AddItemToObject(s, "stages", stages);
    cJSON_AddItemToObject(s, "published", m);
    return s;
}

static int summarise(const uf_workflow *wf, const uf_stage_result *res, uf_error *err) {
    size_t nfail = 0;
    char names[256] = "";
    size_t k = 0;
    for (size_t i = 0; i < wf->n_stages; i++) {
        if (res[i].outcome != UF_OUT_FAILED) continue;
        if (k < sizeof names)
            k += (size_t)snprintf(names + k, sizeof names - k, "%s'%s'", nfail ? ", " : "", wf->stages[i].id);
        nfail++;
    }
    if (!nfail) return 0;
    return UF_ERR(err, UF_ESTAGE, NULL, "%zu stage%s failed: %s", nfail, nfail == 1 ? "" : "s", names);
}

int uf_run(const uf_run_opts *o, const uf_registry *reg, uf_error *err) {
    char started[32], finished[32];
    utc_iso(started);
    uf_load_opts lo = {o->sets, o->n_sets, o->vars, o->n_vars, o->results_dir};
    uf_workflow *wf = uf_workflow_load(o->workflow, &lo, reg, err);
    if (!wf) return err->code ? err->code : UF_EINVAL;
    char *cache_dir = NULL;
    const char *env = getenv("UNWRAPFLOW_CACHE");
    if (o->cache_dir) cache_dir = strdup(o->cache_dir);
    else if (env && env[0]) cache_dir = strdup(env);
    else cache_dir = uf_fs_join(wf->dir, ".unwrapflow");
    uf_cache *c = NULL;
    uf_stage_result *res = NULL;
    cJSON *prev = NULL, *memo = NULL;
    uf_json_index six = {NULL, 0}, pix = {NULL, 0};
    int rc = 0;
    if (!cache_dir) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    if (!(c = uf_cache_open(cache_dir, err))) { rc = err->code; goto done; }
    const char *durable = getenv("UNWRAPFLOW_DURABLE"); /* "0": no fsync (scratch caches, benchmarks) */
    if (durable && strcmp(durable, "0") == 0) uf_cache_set_durable(c, 0);
    char state_name[160], wf_id[96];
    uf_plan_state_name(wf, state_name, sizeof state_name);
    uf_plan_workflow_id(wf, wf_id, sizeof wf_id);
    uf_error se;
    uf_error_clear(&se);
    prev = uf_cache_read_state(c, state_name, &se); /* unreadable state: explain from scratch */
    if (!(res = uf_exec_results_new(wf))) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    if ((rc = uf_exec_select(wf, res, o->targets, o->n_targets, o->forces, o->n_forces, o->force_all, err))) goto done;
    uf_progress_sink ps;
    uf_progress_init(&ps, (o->dry_run || o->status) && !o->explain ? NULL : o->log, o->log_tty);
    if (uf_json_index_build(cJSON_GetObjectItemCaseSensitive(prev, "stages"), &six) ||
        uf_json_index_build(cJSON_GetObjectItemCaseSensitive(prev, "published"), &pix)) {
        rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        goto done;
    }
    uf_exec_opts eo = {o->jobs, o->dry_run || o->status, o->explain, &six, reg, &ps, o->cancel_grace};
    uf_error xe;
    uf_error_clear(&xe);
    int xrc = uf_exec_run(c, wf, res, &eo, &xe);
    if (o->dry_run || o->status) {
        print_plan(o->out, wf, res);
        if (xrc && xrc != UF_ESTAGE) { *err = xe; rc = xrc; }
        else rc = summarise(wf, res, err);
        goto done;
    }
    /* publish and record what finished, even after a failure or a cancel */
    memo = cJSON_CreateObject();
    uf_error pe;
    uf_error_clear(&pe);
    int prc = uf_publish_all(wf, reg, c, res, &pix, memo, &pe);
    /* mark hits as used for gc: once a day for keys the previous run had too, always for
     * run-cache hits on older actions (a no-op rerun then costs no write per stage) */
    uf_error we;
    uf_error_clear(&we);
    long today = (long)(time(NULL) / 86400);
    const cJSON *td = cJSON_GetObjectItemCaseSensitive(prev, "touched_day");
    int touch_all = !cJSON_IsNumber(td) || (long)td->valuedouble != today;
    uf_hash *keys = calloc(wf->n_stages + 1, sizeof *keys);
    size_t nk = 0;
    for (size_t i = 0; keys && i < wf->n_stages; i++) {
        if (res[i].outcome != UF_OUT_CACHED && res[i].outcome != UF_OUT_RAN) continue;
        keys[nk++] = res[i].key;
        if (res[i].outcome != UF_OUT_CACHED) continue;
        const cJSON *pk = cJSON_GetObjectItemCaseSensitive(uf_json_index_get(&six, wf->stages[i].id), "key");
        char hex[65];
        uf_hash_hex(&res[i].key, hex);
        if (touch_all || !cJSON_IsString(pk) || strcmp(pk->valuestring, hex) != 0)
            uf_cache_touch_action(c, &res[i].key, &we);
    }
    int dirty = touch_all;
    cJSON *next = next_state(wf, res, prev, memo, &dirty);
    /* the run record (gc's roots) changes only when a key or the set of stages does */
    const cJSON *rec = cJSON_GetObjectItemCaseSensitive(prev, "recorded");
    int record = dirty || nk != wf->n_stages || !cJSON_IsNumber(rec) || (size_t)rec->valuedouble != nk;
    if (next) {
        cJSON_AddNumberToObject(next, "touched_day", (double)today);
        cJSON_AddNumberToObject(next, "recorded", (double)nk);
    }
    if (keys && record) uf_cache_record_run(c, wf_id, keys, nk, &we);
    if (next && (dirty || record)) uf_cache_write_state(c, state_name, next, &we);
    cJSON_Delete(next);
    free(keys);
    uf_cache_flush_memo(c, &we);
    utc_iso(finished);
    const char *status = xrc == UF_ECANCEL ? "cancelled" : xrc || prc ? "failed" : "ok";
    uf_prov_info info = {o->argc, o->argv, uf_cache_dir(c), started, finished, status, o->libs};
    uf_error ve;
    uf_error_clear(&ve);
    int vrc = uf_provenance_write(wf, res, &info, &ve);
    if (xrc && xrc != UF_ESTAGE) { *err = xe; rc = xrc; }
    else if (xrc == UF_ESTAGE) rc = summarise(wf, res, err);
    else if (prc) { *err = pe; rc = prc; }
    else if (vrc) { *err = ve; rc = vrc; }
done:
    uf_json_index_free(&six);
    uf_json_index_free(&pix);
    if (err->code != UF_OK && err->where.file) err->where.file = err->file;
    cJSON_Delete(prev);
    cJSON_Delete(memo);
    uf_exec_results_free(res, wf->n_stages);
    uf_cache_close(c);
    free(cache_dir);
    uf_workflow_free(wf);
    return rc;
}
