/* engine/slurm.c: the Slurm executor of a batch (see slurm.h): plan, submit job arrays, poll,
 * cancel, and decide every stage again from the cache at the end. */
#include "engine/slurm.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/batch_internal.h"
#include "engine/clock.h"
#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/resources.h"
#include "engine/slurm_internal.h"

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

/* The dataset's own id of merged stage m. */
static const char *own_id(const uf_batch_run *b, size_t m) {
    const uf_dataset *d = &b->ds[uf_batch_dataset_of(b, m)];
    return d->wf->stages[m - d->first].id;
}

static int needs_job(const uf_stage_result *r) {
    return r->needed && (r->outcome == UF_OUT_WOULD_RUN || r->outcome == UF_OUT_WOULD_MAYBE);
}

static sl_group *group_of(sl_run *S, const char *id) {
    for (size_t g = 0; g < S->n_groups; g++)
        if (!strcmp(S->groups[g].id, id)) return &S->groups[g];
    return NULL;
}

/* One group per stage id that must run somewhere; a task per dataset; the groups it reads. */
static int build_groups(sl_run *S, uf_error *err) {
    uf_batch_run *b = S->b;
    const uf_workflow *m = &b->merged;
    S->groups = calloc(m->n_stages + 1, sizeof *S->groups);
    S->task_of = calloc(m->n_stages + 1, sizeof *S->task_of);
    if (!S->groups || !S->task_of) return oom(err);
    for (size_t k = 0; k < m->n_stages; k++) {
        size_t i = m->order[k];
        S->task_of[i] = NULL;
        if (!needs_job(&b->res[i])) continue;
        sl_group *g = group_of(S, own_id(b, i));
        if (!g) {
            g = &S->groups[S->n_groups++];
            g->id = own_id(b, i);
            g->stage = m->stages[i].def->name;
            g->tasks = calloc(b->n + 1, sizeof *g->tasks);
            g->ups = calloc(m->n_stages + 1, sizeof *g->ups);
            if (!g->tasks || !g->ups) return oom(err);
        }
        sl_task *t = &g->tasks[g->n_tasks++];
        t->ds = uf_batch_dataset_of(b, i);
        t->m = i;
        t->group = g;
        S->task_of[i] = t;
        const uf_dataset *d = &b->ds[t->ds];
        uf_resources r;
        uf_resources_merge(&m->stages[i].resources, &d->wf->resources, b->mem_mb[i] > 0 ? b->mem_mb[i] : 0, &r);
        if (g->n_tasks == 1) g->res = r;
        g->res.mem_mb = fmax(g->res.mem_mb, r.mem_mb);
        for (size_t q = 0; q < m->stages[i].n_inputs; q++) {
            size_t u = (size_t)m->stages[i].inputs[q].from_index;
            if (!needs_job(&b->res[u])) continue;
            sl_group *ug = group_of(S, own_id(b, u));
            size_t ui = (size_t)(ug - S->groups), have = 0;
            for (size_t z = 0; z < g->n_ups; z++) have |= g->ups[z] == ui;
            if (!have) g->ups[g->n_ups++] = ui;
        }
    }
    return 0;
}

/* The description each task's job reads (slurm_job.c). */
static int write_descs(sl_run *S, uf_error *err) {
    uf_batch_run *b = S->b;
    const uf_batch_opts *o = b->o;
    for (size_t g = 0; g < S->n_groups; g++)
        for (size_t k = 0; k < S->groups[g].n_tasks; k++) {
            sl_task *t = &S->groups[g].tasks[k];
            const uf_dataset *d = &b->ds[t->ds];
            cJSON *j = cJSON_CreateObject();
            if (!j) return oom(err);
            cJSON_AddStringToObject(j, "workflow", d->wf->path);
            cJSON *sets = cJSON_AddArrayToObject(j, "sets"), *vars = cJSON_AddArrayToObject(j, "vars");
            for (size_t q = 0; q < o->n_sets; q++) cJSON_AddItemToArray(sets, cJSON_CreateString(o->sets[q]));
            for (size_t q = 0; q < d->n_vars; q++) cJSON_AddItemToArray(vars, cJSON_CreateString(d->vars[q]));
            if (d->results) cJSON_AddStringToObject(j, "results", d->wf->results_dir);
            cJSON_AddStringToObject(j, "cache", S->cache_abs);
            cJSON_AddStringToObject(j, "stage", S->groups[g].id);
            cJSON_AddBoolToObject(j, "force", b->res[t->m].forced);
            char path[4096];
            snprintf(path, sizeof path, "%s/status/%s.%zu.json", S->dir, S->groups[g].id, t->ds);
            cJSON_AddStringToObject(j, "status", path);
            snprintf(path, sizeof path, "%s/desc/%s.%zu.json", S->dir, S->groups[g].id, t->ds);
            char *text = cJSON_Print(j);
            cJSON_Delete(j);
            int rc = text ? uf_fs_write_atomic(path, NULL, text, strlen(text), 0644, 0, err) : oom(err);
            free(text);
            if (rc) return rc;
        }
    return 0;
}

/* <cache>/slurm/<UTC time>-<pid>/{desc,status,log}: on the shared file system with the cache. */
static int make_dirs(sl_run *S, uf_error *err) {
    char *cwd = uf_path_cwd();
    S->cache_abs = cwd ? uf_path_absolute(cwd, S->b->cache_dir) : NULL;
    S->cwd = cwd;
    if (!S->cache_abs) return oom(err);
    char stamp[32], dir[4096];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    snprintf(dir, sizeof dir, "%s/slurm/%s-%ld", S->cache_abs, stamp, (long)getpid());
    if (!(S->dir = strdup(dir))) return oom(err);
    static const char *const kSub[] = {"desc", "status", "log"};
    for (size_t i = 0; i < 3; i++) {
        char sub[4200];
        snprintf(sub, sizeof sub, "%s/%s", dir, kSub[i]);
        int rc = uf_fs_mkdir_p(sub, 0777, err);
        if (rc) return rc;
    }
    return 0;
}

/* Says what the plan found: hits and stages that cannot run. */
static void say_plan(sl_run *S) {
    uf_batch_run *b = S->b;
    uf_progress_sink *p = S->eo->progress;
    if (!p) return;
    for (size_t k = 0; k < b->merged.n_stages; k++) {
        size_t i = b->merged.order[k];
        const uf_stage_result *r = &b->res[i];
        const uf_wf_stage *st = &b->merged.stages[i];
        if (!r->needed) continue;
        if (r->outcome == UF_OUT_CACHED) uf_progress_cached(p, st->id, st->def->name);
        else if (r->outcome == UF_OUT_FAILED) uf_progress_failed(p, st->id, r->failure);
        else if (r->outcome == UF_OUT_SKIPPED) uf_progress_skipped(p, st->id, r->failure);
    }
    uf_progress_flush(p);
}

/* Every stage decided again from the cache; then what the jobs said: ran (with their job
 * and node), failed, cancelled, or skipped after an upstream failure. */
static int redecide(sl_run *S, uf_error *err) {
    uf_batch_run *b = S->b;
    const uf_workflow *m = &b->merged;
    uf_stage_result *fresh = uf_exec_results_new(m);
    if (!fresh) return oom(err);
    for (size_t i = 0; i < m->n_stages; i++) fresh[i].needed = b->res[i].needed;
    uf_exec_opts eo = *S->eo;
    eo.dry_run = 1, eo.progress = NULL;
    int rc = uf_exec_run(b->c, m, fresh, &eo, err);
    if (rc && rc != UF_ESTAGE) { uf_exec_results_free(fresh, m->n_stages); return rc; }
    int failed = 0;
    for (size_t k = 0; k < m->n_stages; k++) {
        size_t i = m->order[k];
        uf_stage_result *r = &fresh[i];
        const sl_task *t = S->task_of[i];
        if (!r->needed) continue;
        const char *culprit = NULL;
        for (size_t q = 0; q < m->stages[i].n_inputs && !culprit; q++) {
            const uf_stage_result *u = &fresh[m->stages[i].inputs[q].from_index];
            if (u->outcome == UF_OUT_FAILED || u->outcome == UF_OUT_SKIPPED) culprit = m->stages[i].inputs[q].from_stage;
        }
        if (t && t->state == T_OK && r->outcome == UF_OUT_CACHED) {
            if (t->ran) {
                r->outcome = UF_OUT_RAN;
                snprintf(r->reason, UF_REASON_MAX, "%s", t->reason[0] ? t->reason : b->res[i].reason);
            }
            r->executor = cJSON_CreateObject();
            cJSON_AddStringToObject(r->executor, "name", "slurm");
            cJSON_AddStringToObject(r->executor, "job_id", t->job);
            cJSON_AddStringToObject(r->executor, "node", t->node);
        } else if (t && t->state == T_FAILED) {
            r->outcome = UF_OUT_FAILED;
            snprintf(r->failure, UF_FAILURE_MAX, "%s", t->failure);
            r->executor = cJSON_CreateObject();
            cJSON_AddStringToObject(r->executor, "name", "slurm");
            cJSON_AddStringToObject(r->executor, "job_id", t->job);
            cJSON_AddStringToObject(r->executor, "node", t->node);
            failed = 1;
        } else if (culprit && r->outcome != UF_OUT_CACHED) {
            r->outcome = UF_OUT_SKIPPED;
            snprintf(r->failure, UF_FAILURE_MAX, "upstream '%s' failed", culprit);
        } else if (r->outcome == UF_OUT_WOULD_RUN || r->outcome == UF_OUT_WOULD_MAYBE || (t && r->outcome != UF_OUT_CACHED)) {
            r->outcome = S->cancelled ? UF_OUT_SKIPPED : UF_OUT_FAILED;
            snprintf(r->failure, UF_FAILURE_MAX, "%s", S->cancelled ? "cancelled" : t && t->failure[0] ? t->failure
                                                                    : "its job ended, but the cache has no result for it");
            failed |= !S->cancelled;
        } else if (r->outcome == UF_OUT_FAILED) {
            failed = 1;
        }
    }
    uf_exec_results_free(b->res, m->n_stages);
    b->res = fresh;
    if (S->cancelled) return UF_ERR(err, UF_ECANCEL, NULL, "cancelled (%s): the Slurm jobs of this run were cancelled",
                                    S->cancel_sig == SIGTERM ? "SIGTERM" : S->cancel_sig == SIGHUP ? "SIGHUP" : "SIGINT");
    return failed ? UF_ESTAGE : 0;
}

static void sl_free(sl_run *S) {
    for (size_t g = 0; g < S->n_groups; g++) free(S->groups[g].tasks), free(S->groups[g].ups);
    free(S->groups);
    free(S->task_of);
    free(S->dir);
    free(S->cache_abs);
    free(S->cwd);
    if (S->sfd >= 0) close(S->sfd);
}

int uf_slurm_run(uf_batch_run *b, const uf_exec_opts *eo, uf_error *err) {
    static const char *const kNeed[] = {"sbatch", "squeue", "scancel"};
    for (size_t i = 0; i < 3; i++)
        if (!uf_slurm_have(kNeed[i])) {
            UF_ERR(err, UF_EINVAL, NULL, "--executor slurm: '%s' is not on PATH", kNeed[i]);
            uf_error_hint(err, "run on a Slurm login node, or install slurm-client (and point SLURM_CONF at the cluster)");
            return UF_EINVAL;
        }
    /* the jobs serialise on the keys' flock(2)s: a file system where a lock does not exclude
     * a second holder (or flock fails, as on NFS without lockd) would let two nodes compute
     * the same key at once */
    uf_hash probe;
    memset(&probe, 0xa5, sizeof probe);
    int f1 = -1, f2 = -1;
    uf_error le;
    uf_error_clear(&le);
    int got = uf_cache_lock(b->c, &probe, &f1, &le) == 0 ? uf_cache_trylock(b->c, &probe, &f2, &le) : -1;
    uf_cache_unlock(b->c, f1);
    uf_cache_unlock(b->c, f2);
    if (got != 0) {
        UF_ERR(err, UF_EIO, NULL, "--executor slurm: file locks do not work in the cache '%s'%s%s", b->cache_dir,
               got < 0 ? ": " : " (a second lock of a held one succeeded)", got < 0 ? le.msg : "");
        uf_error_hint(err, "put the cache (--cache) on a file system with working flock(2) across nodes: "
                           "docs/batch-and-slurm.md lists them (NFS needs its lock service)");
        return UF_EIO;
    }
    sl_run S = {.b = b, .eo = eo, .sfd = -1};
    uf_exec_opts plan = *eo;
    plan.dry_run = 1, plan.progress = NULL;
    int rc = uf_exec_run(b->c, &b->merged, b->res, &plan, err);
    if (rc && rc != UF_ESTAGE) return rc;
    say_plan(&S);
    rc = build_groups(&S, err);
    if (!rc && S.n_groups) rc = make_dirs(&S, err);
    if (!rc && S.n_groups) rc = write_descs(&S, err);
    if (!rc && S.n_groups) {
        for (size_t i = 0; i < b->merged.n_stages; i++)
            if (S.task_of[i]) b->res[i].outcome = UF_OUT_PENDING, b->res[i].start[0] = '\0';
        rc = sl_loop(&S, err);
    }
    if (!rc) rc = redecide(&S, err);
    if (S.dir && !S.any_failed && !S.cancelled) { /* every job's log is of no more use */
        uf_error ignored;
        uf_error_clear(&ignored);
        uf_fs_remove_tree(S.dir, &ignored);
    } else if (S.dir && eo->progress && eo->progress->f) {
        uf_progress_flush(eo->progress);
        fprintf(eo->progress->f, "  the jobs' logs: %s/log\n", S.dir);
    }
    sl_free(&S);
    return rc;
}
