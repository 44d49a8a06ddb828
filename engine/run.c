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
#include "engine/crate.h"
#include "engine/exec.h"
#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/plan.h"
#include "engine/planstate.h"
#include "engine/prefetch.h"
#include "engine/progress.h"
#include "engine/provenance.h"
#include "engine/publish.h"
#include "engine/published.h"
#include "engine/report.h"
#include "engine/schedule.h"
#include "engine/show.h"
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
    size_t nfail = 0, nbad = 0;
    char names[256] = "";
    size_t k = 0;
    for (size_t i = 0; i < wf->n_stages; i++) {
        if (res[i].outcome != UF_OUT_FAILED) continue;
        nbad += res[i].bad_input != 0;
        if (k < sizeof names)
            k += (size_t)snprintf(names + k, sizeof names - k, "%s'%s'", nfail ? ", " : "", wf->stages[i].id);
        nfail++;
    }
    if (!nfail) return 0;
    if (nbad == nfail) /* only unusable input files: a usage error, exit 2 */
        return UF_ERR(err, UF_EBADINPUT, NULL, "%zu stage%s could not use %s input: %s", nfail,
                      nfail == 1 ? "" : "s", nfail == 1 ? "its" : "their", names);
    return UF_ERR(err, UF_ESTAGE, NULL, "%zu stage%s failed: %s", nfail, nfail == 1 ? "" : "s", names);
}

/* What one run holds from the load to the end, on uf_run's stack. */
typedef struct run_ctx {
    const uf_run_opts *o;
    const uf_registry *reg;
    char *cache_dir;
    uf_prefetch *pf;
    char pf_name[160];    /* the plan state the prefetch thread reads ("" when none) */
    char *results_abs;    /* --results made absolute (NULL: none given; uf_pstate_name) */
    char state_name[160]; /* the plan state of the loaded workflow */
    uf_workflow *wf;
    uf_cache *c;
    const uf_pstate *prev;
    uf_pstate *own;       /* the state when the prefetch thread could not read it */
    uf_stage_result *res;
    cJSON *memo;          /* the published copies' stats, for the plan state */
    struct timespec started; /* CLOCK_REALTIME at the start (what dead runs left is older) */
} run_ctx;

/* The cache folder: --cache, $UNWRAPFLOW_CACHE, or .unwrapflow next to the workflow (at
 * abs_wf, NULL when unknown); NULL when out of memory or unknown. */
static char *resolve_cache(const uf_run_opts *o, const char *abs_wf) {
    const char *env = getenv("UNWRAPFLOW_CACHE");
    if (o->cache_dir) return strdup(o->cache_dir);
    if (env && env[0]) return strdup(env);
    char *dir = abs_wf ? uf_path_dirname(abs_wf) : NULL;
    char *cache_dir = dir ? uf_fs_join(dir, ".unwrapflow") : NULL;
    free(dir);
    return cache_dir;
}

/* Resolves the cache folder, starts the thread that reads the plan state meanwhile, and
 * loads the workflow (its parsed YAML memoised in the cache); NULL with err filled. */
static uf_workflow *load(run_ctx *R, uf_error *err) {
    const uf_run_opts *o = R->o;
    /* the workflow's absolute path, once, as the loader makes wf->path */
    char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, o->workflow) : NULL;
    R->results_abs = o->results_dir && cwd ? uf_path_absolute(cwd, o->results_dir) : NULL;
    free(cwd);
    char *memo_dir = NULL;
    R->cache_dir = resolve_cache(o, abs);
    if (R->cache_dir) {
        memo_dir = uf_fs_join(R->cache_dir, "state/yaml");
        if (abs) {
            uf_pstate_name(abs, R->results_abs, R->pf_name, sizeof R->pf_name);
            if (uf_prefetch_worth(R->cache_dir, R->pf_name)) R->pf = uf_prefetch_start(R->cache_dir, R->pf_name);
        }
    }
    free(abs);
    uf_load_opts lo = {o->sets, o->n_sets, o->vars, o->n_vars, o->results_dir, memo_dir};
    R->wf = uf_workflow_load(o->workflow, &lo, R->reg, err);
    free(memo_dir);
    return R->wf;
}

static int open_cache(run_ctx *R, uf_error *err) {
    if (!R->cache_dir) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    if (!(R->c = uf_cache_open(R->cache_dir, err))) return err->code;
    const char *durable = getenv("UNWRAPFLOW_DURABLE"); /* "0": no fsync (scratch caches, benchmarks) */
    if (durable && strcmp(durable, "0") == 0) uf_cache_set_durable(R->c, 0);
    return 0;
}

/* The previous run's plan state: the prefetch thread's, or read here. */
static int load_prev_state(run_ctx *R, uf_error *err) {
    uf_pstate_name(R->wf->path, R->results_abs, R->state_name, sizeof R->state_name);
    if (strcmp(R->state_name, R->pf_name) != 0) { /* not the file the thread read (never, as wf->path is made) */
        uf_prefetch_stop(R->pf);
        R->pf = NULL;
    }
    if ((R->prev = uf_prefetch_state(R->pf))) {
        uf_cache_set_known(R->c, uf_prefetch_known, R->pf);
        return 0;
    }
    /* read here (a damaged line is dropped: its stage is explained from scratch) */
    if (!(R->prev = R->own = uf_pstate_load(uf_cache_dir(R->c), R->state_name, err))) return err->code;
    return 0;
}

/* The results, with --target and --force applied. */
static int select_stages(run_ctx *R, uf_error *err) {
    const uf_run_opts *o = R->o;
    if (o->show_stage && uf_workflow_find(R->wf, o->show_stage) < 0) /* its words, not --target's */
        return uf_show(R->wf, R->reg, R->c, NULL, o->show_stage, NULL, NULL, o->out, err);
    if (!(R->res = uf_exec_results_new(R->wf))) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    return uf_exec_select(R->wf, R->res, o->targets, o->n_targets, o->forces, o->n_forces, o->force_all, err);
}

/* The stages the run needs and what their previous computations took (the plan state's
 * wall time by stage id, whatever its key was then), for "k of N" and the ETA. */
static void plan_progress(const run_ctx *R, uf_progress_sink *ps) {
    const uf_workflow *wf = R->wf;
    const char **ids = calloc(wf->n_stages + 1, sizeof *ids);
    double *prev = calloc(wf->n_stages + 1, sizeof *prev);
    size_t n = 0;
    for (size_t i = 0; ids && prev && i < wf->n_stages; i++) {
        if (!R->res[i].needed) continue;
        const uf_pstate_entry *e = uf_pstate_find(R->prev, wf->stages[i].id);
        ids[n] = wf->stages[i].id;
        prev[n++] = e ? e->wall_s : -1;
    }
    if (ids && prev) (void)uf_progress_plan(ps, n, ids, prev, R->o->jobs); /* out of memory: no counter */
    free(ids);
    free(prev);
}

/* Decides (dry run, status) or runs the stages; xe gets the executor's error. */
static int execute(run_ctx *R, uf_error *xe) {
    const uf_run_opts *o = R->o;
    uf_progress_sink ps;
    uf_progress_init(&ps, (o->dry_run || o->status) && !o->explain ? NULL : o->log, o->log_tty);
    if (ps.f && !o->dry_run && !o->status) plan_progress(R, &ps);
    fork_prep fp = {R->pf, R->reg, 0};
    uf_exec_opts eo = {o->jobs, o->dry_run || o->status, o->explain, R->prev, R->reg, &ps, o->cancel_grace,
                       before_fork, &fp, o->heap_tuned, NULL, NULL, 0};
    uf_error_clear(xe);
    if (o->executor && !eo.dry_run) return o->executor(o->executor_ctx, R->c, R->wf, R->res, &eo, xe);
    /* more than one job: longest remaining chain first, within the memory budget (schedule.h) */
    double *priority = NULL, *mem = NULL;
    if (o->jobs > 1 && !eo.dry_run) {
        priority = calloc(R->wf->n_stages + 1, sizeof *priority);
        mem = calloc(R->wf->n_stages + 1, sizeof *mem);
        if (!priority || !mem || uf_schedule_plan(R->wf, R->reg, R->prev, priority, mem, xe) != 0) {
            free(priority);
            free(mem);
            return UF_ERR(xe, UF_ENOMEM, NULL, "out of memory");
        }
        eo.priority = priority, eo.mem_mb = mem;
        eo.mem_budget_mb = o->mem_budget_mb > 0 ? o->mem_budget_mb : uf_schedule_machine_mem_mb();
    }
    int rc = uf_exec_run(R->c, R->wf, R->res, &eo, xe);
    free(priority);
    free(mem);
    return rc;
}

static void print_published(void *ctx, uf_pub_state state, const char *rel) {
    FILE *out = ctx;
    if (state == UF_PUB_MODIFIED)
        fprintf(out, "  modified    %s (changed since it was published: run keeps it, run --overwrite replaces it)\n", rel);
    else if (state == UF_PUB_MISSING) fprintf(out, "  missing     %s (run publishes it again)\n", rel);
    else fprintf(out, "  left over   %s (published by an earlier run; the workflow no longer publishes it)\n", rel);
}

/* Dry run and status: the plan on o->out; an engine error, else the stages that cannot run. */
static int report_plan(const run_ctx *R, int xrc, const uf_error *xe, uf_error *err) {
    print_plan(R->o->out, R->wf, R->res);
    if (R->o->status && R->o->out) {
        uf_error ignored;
        uf_error_clear(&ignored);
        uf_pub_review(R->wf, R->reg, R->prev, R->o->publish_all, 0, print_published, R->o->out, &ignored);
    }
    if (xrc && xrc != UF_ESTAGE) { *err = *xe; return xrc; }
    return summarise(R->wf, R->res, err);
}

/* Publishes what finished into the results folder (R->memo: the copies' stats). */
static int publish(run_ctx *R, uf_error *pe) {
    R->memo = cJSON_CreateObject();
    uf_error_clear(pe);
    /* the prefetched stats of the published copies are a snapshot from before the stages:
     * good only when none ran */
    int ran = 0;
    for (size_t i = 0; i < R->wf->n_stages; i++)
        ran |= R->res[i].outcome == UF_OUT_RAN || R->res[i].outcome == UF_OUT_FAILED;
    char stamp[32];
    struct tm tm;
    gmtime_r(&R->started.tv_sec, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H-%M-%SZ", &tm); /* no ':' in a folder name (Windows shares) */
    cJSON *notes = cJSON_CreateArray();
    uf_publish_ctl ctl = {R->o->publish_all, R->o->overwrite, stamp, notes};
    int rc = R->memo ? uf_publish_all(R->wf, R->reg, R->c, R->res, R->prev, R->memo, ran ? NULL : R->pf, &R->started, &ctl, pe)
                     : UF_ERR(pe, UF_ENOMEM, NULL, "out of memory");
    FILE *nf = R->o->log ? R->o->log : R->o->notes;
    const char *pre = R->o->notes_prefix ? R->o->notes_prefix : "";
    for (const cJSON *n = notes ? notes->child : NULL; nf && n; n = n->next)
        fprintf(nf, "note: %s%s%s\n", pre, *pre ? ": " : "", n->valuestring);
    cJSON_Delete(notes);
    return rc;
}

/* Collects the keys of the stages that have outputs (gc's roots) and marks hits as used for
 * gc: once a day for keys the previous run had too, always for run-cache hits on older
 * actions (a no-op rerun then costs no write per stage).  Returns how many keys. */
static size_t touch_hits(const run_ctx *R, uf_hash *keys, int touch_all, uf_error *we) {
    size_t nk = 0;
    for (size_t i = 0; keys && i < R->wf->n_stages; i++) {
        const uf_stage_result *r = &R->res[i];
        if (r->outcome != UF_OUT_CACHED && r->outcome != UF_OUT_RAN) continue;
        keys[nk++] = r->key;
        if (r->outcome != UF_OUT_CACHED) continue;
        const uf_pstate_entry *e = uf_pstate_find(R->prev, R->wf->stages[i].id);
        if (touch_all || !e || !uf_hash_equal(&e->key, &r->key)) uf_cache_touch_action(R->c, &r->key, we);
    }
    return nk;
}

/* Touches the hits, rewrites the run record and the plan state when they changed, and
 * writes the file-hash memo back; errors here do not fail the run. */
static void record_run(run_ctx *R) {
    const uf_workflow *wf = R->wf;
    uf_error we;
    uf_error_clear(&we);
    long today = (long)(time(NULL) / 86400);
    int touch_all = uf_pstate_touched_day(R->prev) != today;
    uf_hash *keys = calloc(wf->n_stages + 1, sizeof *keys);
    size_t nk = touch_hits(R, keys, touch_all, &we);
    int dirty = touch_all || !uf_pstate_loaded(R->prev) || uf_pstate_changed(R->prev, wf, R->res, R->memo);
    /* the run record (gc's roots) changes only when a key or the set of stages does */
    long rec = uf_pstate_recorded(R->prev);
    int record = dirty || nk != wf->n_stages || rec < 0 || (size_t)rec != nk;
    char wf_id[96];
    uf_plan_workflow_id(wf, wf_id, sizeof wf_id);
    if (keys && record) uf_cache_record_run(R->c, wf_id, keys, nk, &we);
    if (dirty || record) uf_pstate_write(R->c, R->state_name, R->prev, wf, R->res, R->memo, today, (long)nk, &we);
    free(keys);
    uf_cache_flush_memo(R->c, &we);
}

static int memo_hash(void *cache, const char *path, uf_hash *out, uf_error *err) {
    return uf_cache_hash_input_file(cache, path, out, err);
}

/* provenance.json, then what is built from it: ro-crate-metadata.json (its files hashed
 * through the cache's memo, so an unchanged file is not read again) and, with --report,
 * report.html (engine/crate.h, engine/report.h). */
static int write_provenance(const run_ctx *R, const char *started, const char *status, uf_error *ve) {
    char finished[32];
    uf_utc_now_iso(finished);
    uf_prov_info info = {R->o->argc, R->o->argv, uf_cache_dir(R->c), started, finished, status, R->o->libs, 0};
    uf_error_clear(ve);
    int rc = uf_provenance_write(R->wf, R->res, &info, ve);
    if (!rc && R->o->report) {
        uf_report_opts ro = {.results_a = R->wf->results_dir, .reg = R->reg, .kit = R->o->kit, .hash = memo_hash,
                             .hash_ctx = R->c};
        rc = uf_report_write(&ro, ve);
    }
    if (!rc) rc = uf_crate_write(R->wf->results_dir, R->reg, memo_hash, R->c, R->c, ve);
    uf_error we;
    uf_error_clear(&we);
    uf_cache_flush_memo(R->c, &we); /* the hashes of the files new since record_run's flush */
    return rc;
}

/* The run's status, most telling error first: the executor's own (not a stage's), the
 * failed stages, then publishing, then the provenance. */
static int pick_error(const run_ctx *R, int xrc, const uf_error *xe, int prc, const uf_error *pe, int vrc,
                      const uf_error *ve, uf_error *err) {
    if (xrc && xrc != UF_ESTAGE) { *err = *xe; return xrc; }
    if (xrc == UF_ESTAGE) return summarise(R->wf, R->res, err);
    if (prc) { *err = *pe; return prc; }
    if (vrc) { *err = *ve; return vrc; }
    return 0;
}

/* After a real run: publish and record what finished, even after a failure or a cancel,
 * then the provenance. */
static int publish_and_record(run_ctx *R, const char *started, int xrc, const uf_error *xe, uf_error *err) {
    uf_error pe, ve;
    uf_fs_held held; /* a signal from here on waits for the folder to be whole (engine/fs.h) */
    uf_fs_hold_signals(&held);
    int prc = publish(R, &pe);
    record_run(R);
    const char *status = xrc == UF_ECANCEL ? "cancelled" : xrc || prc ? "failed" : "ok";
    int vrc = write_provenance(R, started, status, &ve);
    uf_fs_release_signals(&held);
    return pick_error(R, xrc, xe, prc, &pe, vrc, &ve, err);
}

static void run_free(run_ctx *R) {
    if (R->c) uf_cache_set_known(R->c, NULL, NULL);
    uf_prefetch_stop(R->pf); /* after the last use of prev */
    uf_pstate_free(R->own);
    cJSON_Delete(R->memo);
    uf_exec_results_free(R->res, R->wf->n_stages);
    uf_cache_close(R->c);
    free(R->cache_dir);
    free(R->results_abs);
    uf_workflow_free(R->wf);
}

int uf_run(const uf_run_opts *o, const uf_registry *reg, uf_error *err) {
    char started[32];
    uf_utc_now_iso(started);
    run_ctx R = {.o = o, .reg = reg};
    clock_gettime(CLOCK_REALTIME, &R.started);
    if (!load(&R, err)) {
        uf_prefetch_stop(R.pf);
        free(R.cache_dir);
        return err->code ? err->code : UF_EINVAL;
    }
    uf_prefetch_results_dir(R.pf, R.wf->results_dir);
    int rc = open_cache(&R, err);
    if (!rc) rc = load_prev_state(&R, err);
    if (!rc) rc = select_stages(&R, err);
    if (!rc) {
        uf_error xe;
        int xrc = execute(&R, &xe);
        if (o->show_stage) rc = xrc && xrc != UF_ESTAGE ? (*err = xe, xrc)
                                : uf_show(R.wf, reg, R.c, R.res, o->show_stage, o->show_port, o->show_dir, o->out, err);
        else if (o->dry_run || o->status) rc = report_plan(&R, xrc, &xe, err);
        else rc = publish_and_record(&R, started, xrc, &xe, err);
    }
    if (err->code != UF_OK && err->where.file) err->where.file = err->file; /* the workflow goes next */
    run_free(&R);
    return rc;
}
