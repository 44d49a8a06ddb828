/* engine/run.c: uf_run (see run.h).
 *
 * The plan state kept for hits and explanations (state/plan/<workflow id>.tsv, see
 * planstate.h) is rewritten only when something in it changed, and the run record (gc's
 * roots) only when a key or the set of stages did, so a no-op rerun writes only the
 * provenance.  The plan state is read, and the file-system questions it implies are asked,
 * by a second thread while this one parses the workflow (prefetch.h). */
#include "engine/run.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/clock.h"
#include "engine/exec.h"
#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/plan.h"
#include "engine/planstate.h"
#include "engine/prefetch.h"
#include "engine/progress.h"
#include "engine/provenance.h"
#include "engine/publish.h"
#include "engine/workflow.h"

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

/* Before a stage forks: the look-ahead thread stops (a child inherits one thread), and the
 * stages' code is loaded once here rather than in every child (registry.h). */
typedef struct fork_prep {
    uf_prefetch *pf;
    const uf_registry *reg;
    int loaded;
} fork_prep;

static void before_fork(void *ctx) {
    fork_prep *f = ctx;
    uf_prefetch_quiesce(f->pf);
    if (!f->loaded && f->reg && f->reg->load) {
        uf_error e;
        uf_error_clear(&e);
        (void)f->reg->load(&e); /* on failure the child tries again and says why */
        f->loaded = 1;
    }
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
    uf_utc_now_iso(started);
    /* the cache folder: --cache, $UNWRAPFLOW_CACHE, or .unwrapflow next to the workflow */
    char *cache_dir = NULL, *memo_dir = NULL;
    const char *env = getenv("UNWRAPFLOW_CACHE");
    if (o->cache_dir) cache_dir = strdup(o->cache_dir);
    else if (env && env[0]) cache_dir = strdup(env);
    else {
        char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, o->workflow) : NULL;
        char *dir = abs ? uf_path_dirname(abs) : NULL;
        cache_dir = dir ? uf_fs_join(dir, ".unwrapflow") : NULL;
        free(cwd), free(abs), free(dir);
    }
    char state_name[160], pf_name[160] = "";
    uf_prefetch *pf = NULL;
    if (cache_dir) {
        memo_dir = uf_fs_join(cache_dir, "state/yaml");
        char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, o->workflow) : NULL; /* as the loader makes wf->path */
        if (abs) {
            uf_pstate_name(abs, pf_name, sizeof pf_name);
            if (uf_prefetch_worth(cache_dir, pf_name)) pf = uf_prefetch_start(cache_dir, pf_name);
        }
        free(cwd), free(abs);
    }
    uf_load_opts lo = {o->sets, o->n_sets, o->vars, o->n_vars, o->results_dir, memo_dir};
    uf_workflow *wf = uf_workflow_load(o->workflow, &lo, reg, err);
    free(memo_dir);
    if (!wf) {
        uf_prefetch_stop(pf);
        free(cache_dir);
        return err->code ? err->code : UF_EINVAL;
    }
    uf_prefetch_results_dir(pf, wf->results_dir);
    uf_cache *c = NULL;
    uf_stage_result *res = NULL;
    const uf_pstate *prev = NULL;
    uf_pstate *own = NULL; /* the state when the prefetch thread could not read it */
    cJSON *memo = NULL;
    int rc = 0;
    if (!cache_dir) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    if (!(c = uf_cache_open(cache_dir, err))) { rc = err->code; goto done; }
    const char *durable = getenv("UNWRAPFLOW_DURABLE"); /* "0": no fsync (scratch caches, benchmarks) */
    if (durable && strcmp(durable, "0") == 0) uf_cache_set_durable(c, 0);
    char wf_id[96];
    uf_pstate_name(wf->path, state_name, sizeof state_name);
    if (strcmp(state_name, pf_name) != 0) { /* not the file the thread read (never, as wf->path is made) */
        uf_prefetch_stop(pf);
        pf = NULL;
    }
    uf_plan_workflow_id(wf, wf_id, sizeof wf_id);
    if ((prev = uf_prefetch_state(pf))) {
        uf_cache_set_known(c, uf_prefetch_known, pf);
    } else if (!(prev = own = uf_pstate_load(uf_cache_dir(c), state_name, err))) { /* damaged: explain from scratch */
        rc = err->code;
        goto done;
    }
    if (!(res = uf_exec_results_new(wf))) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); goto done; }
    if ((rc = uf_exec_select(wf, res, o->targets, o->n_targets, o->forces, o->n_forces, o->force_all, err))) goto done;
    uf_progress_sink ps;
    uf_progress_init(&ps, (o->dry_run || o->status) && !o->explain ? NULL : o->log, o->log_tty);
    fork_prep fp = {pf, reg, 0};
    uf_exec_opts eo = {o->jobs, o->dry_run || o->status, o->explain, prev, reg, &ps, o->cancel_grace,
                       before_fork, &fp, o->heap_tuned};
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
    /* the prefetched stats of the published copies are a snapshot from before the stages:
     * good only when none ran */
    int ran = 0;
    for (size_t i = 0; i < wf->n_stages; i++) ran |= res[i].outcome == UF_OUT_RAN || res[i].outcome == UF_OUT_FAILED;
    int prc = memo ? uf_publish_all(wf, reg, c, res, prev, memo, ran ? NULL : pf, &pe)
                   : UF_ERR(&pe, UF_ENOMEM, NULL, "out of memory");
    /* mark hits as used for gc: once a day for keys the previous run had too, always for
     * run-cache hits on older actions (a no-op rerun then costs no write per stage) */
    uf_error we;
    uf_error_clear(&we);
    long today = (long)(time(NULL) / 86400);
    int touch_all = uf_pstate_touched_day(prev) != today;
    uf_hash *keys = calloc(wf->n_stages + 1, sizeof *keys);
    size_t nk = 0;
    for (size_t i = 0; keys && i < wf->n_stages; i++) {
        if (res[i].outcome != UF_OUT_CACHED && res[i].outcome != UF_OUT_RAN) continue;
        keys[nk++] = res[i].key;
        if (res[i].outcome != UF_OUT_CACHED) continue;
        const uf_pstate_entry *e = uf_pstate_find(prev, wf->stages[i].id);
        if (touch_all || !e || !uf_hash_equal(&e->key, &res[i].key)) uf_cache_touch_action(c, &res[i].key, &we);
    }
    int dirty = touch_all || !uf_pstate_loaded(prev) || uf_pstate_changed(prev, wf, res, memo);
    /* the run record (gc's roots) changes only when a key or the set of stages does */
    long rec = uf_pstate_recorded(prev);
    int record = dirty || nk != wf->n_stages || rec < 0 || (size_t)rec != nk;
    if (keys && record) uf_cache_record_run(c, wf_id, keys, nk, &we);
    if (dirty || record) uf_pstate_write(c, state_name, prev, wf, res, memo, today, (long)nk, &we);
    free(keys);
    uf_cache_flush_memo(c, &we);
    uf_utc_now_iso(finished);
    const char *status = xrc == UF_ECANCEL ? "cancelled" : xrc || prc ? "failed" : "ok";
    uf_prov_info info = {o->argc, o->argv, uf_cache_dir(c), started, finished, status, o->libs, 0};
    uf_error ve;
    uf_error_clear(&ve);
    int vrc = uf_provenance_write(wf, res, &info, &ve);
    if (xrc && xrc != UF_ESTAGE) { *err = xe; rc = xrc; }
    else if (xrc == UF_ESTAGE) rc = summarise(wf, res, err);
    else if (prc) { *err = pe; rc = prc; }
    else if (vrc) { *err = ve; rc = vrc; }
done:
    if (err->code != UF_OK && err->where.file) err->where.file = err->file;
    if (c) uf_cache_set_known(c, NULL, NULL);
    uf_prefetch_stop(pf); /* after the last use of prev */
    uf_pstate_free(own);
    cJSON_Delete(memo);
    uf_exec_results_free(res, wf->n_stages);
    uf_cache_close(c);
    free(cache_dir);
    uf_workflow_free(wf);
    return rc;
}
