/* engine/batch.c: uf_batch (see batch.h) — the datasets, their workflows, the joint run,
 * then each dataset's publish and provenance through uf_run's executor hook. */
#include "engine/batch.h"

#include <errno.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/batch_internal.h"
#include "engine/clock.h"
#include "engine/exec_child.h"
#include "engine/fs.h"
#include "engine/lexpath.h"
#include "engine/run.h"

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

static int is_yaml(const char *p) {
    size_t n = strlen(p);
    return (n > 5 && !strcmp(p + n - 5, ".yaml")) || (n > 4 && !strcmp(p + n - 4, ".yml"));
}

/* The file name without folder and extension. */
static char *stem_of(const char *path) {
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    char *s = strndup(base, n);
    for (char *p = s; p && *p; p++)
        if (*p == '/' || *p == ' ' || (unsigned char)*p < 0x20) *p = '_';
    return s;
}

static int add_dataset(uf_batch_run *b, size_t *cap, const char *workflow, const char *var, const char *file,
                       uf_error *err) {
    if (b->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 8;
        uf_dataset *d = realloc(b->ds, nc * sizeof *d);
        if (!d) return oom(err);
        b->ds = d, *cap = nc;
    }
    uf_dataset *d = &b->ds[b->n];
    memset(d, 0, sizeof *d);
    const uf_batch_opts *o = b->o;
    d->workflow = strdup(workflow);
    d->name = stem_of(file ? file : workflow);
    d->vars = calloc(o->n_vars + 2, sizeof *d->vars);
    if (!d->workflow || !d->name || !d->vars) return oom(err);
    b->n++;
    for (size_t i = 0; i < o->n_vars; i++) d->vars[d->n_vars++] = o->vars[i];
    if (var) { /* the file as an absolute path: a var's relative path would resolve against the workflow */
        char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, file) : NULL;
        free(cwd);
        if (!abs) return oom(err);
        file = abs;
        size_t n = strlen(var) + strlen(file) + 2;
        if (!(d->var_item = malloc(n))) return oom(err);
        snprintf(d->var_item, n, "%s=%s", var, file);
        d->vars[d->n_vars++] = d->var_item;
        free(abs);
        file = d->var_item + strlen(var) + 1;
    }
    /* unique names: a second "cell" becomes "cell_2" */
    for (size_t k = 0, again = 1; again; k++) {
        again = 0;
        for (size_t j = 0; j + 1 < b->n; j++)
            if (!strcmp(b->ds[j].name, d->name)) again = 1;
        if (!again) break;
        char *stem = stem_of(file ? file : workflow), *nn = malloc(strlen(stem) + 24);
        if (!nn) { free(stem); return oom(err); }
        sprintf(nn, "%s_%zu", stem, k + 2);
        free(stem);
        free(d->name);
        d->name = nn;
    }
    return 0;
}

/* DATASET arguments and --var-from into b->ds. */
static int resolve_datasets(uf_batch_run *b, uf_error *err) {
    const uf_batch_opts *o = b->o;
    size_t cap = 0;
    char var[128] = "";
    const char *pattern = NULL;
    if (o->var_from) {
        const char *eq = strchr(o->var_from, '=');
        size_t n = eq ? (size_t)(eq - o->var_from) : strlen(o->var_from);
        if (n == 0 || n >= sizeof var) {
            UF_ERR(err, UF_EINVAL, NULL, "--var-from '%s' needs a var name: NAME=GLOB", o->var_from);
            uf_error_hint(err, "e.g. --var-from meshfile='cells/*.obj'");
            return UF_EINVAL;
        }
        memcpy(var, o->var_from, n);
        var[n] = '\0';
        pattern = eq ? eq + 1 : NULL;
    }
    for (size_t i = 0; i < o->n_datasets; i++) {
        const char *a = o->datasets[i];
        int rc;
        if (is_yaml(a)) rc = add_dataset(b, &cap, a, NULL, NULL, err);
        else if (!var[0]) {
            UF_ERR(err, UF_EINVAL, NULL, "dataset '%s' is not a workflow file (.yaml), and no var takes it", a);
            uf_error_hint(err, "name the var it is for: --var-from NAME (e.g. --var-from meshfile)");
            return UF_EINVAL;
        } else if (access(a, R_OK) != 0) {
            return UF_ERR(err, UF_EINVAL, NULL, "dataset '%s': %s", a, strerror(errno));
        } else rc = add_dataset(b, &cap, o->workflow, var, a, err);
        if (rc) return rc;
    }
    if (pattern) {
        glob_t g;
        int gr = glob(pattern, 0, NULL, &g);
        if (gr == GLOB_NOMATCH || (gr == 0 && g.gl_pathc == 0)) {
            if (gr == 0) globfree(&g);
            UF_ERR(err, UF_EINVAL, NULL, "--var-from %s: no file matches '%s'", var, pattern);
            uf_error_hint(err, "quote the pattern so the shell leaves it to unwrapflow: --var-from %s='cells/*.obj'", var);
            return UF_EINVAL;
        }
        if (gr != 0) return UF_ERR(err, UF_EIO, NULL, "--var-from: cannot expand '%s'", pattern);
        int rc = 0;
        for (size_t i = 0; !rc && i < g.gl_pathc; i++) rc = add_dataset(b, &cap, o->workflow, var, g.gl_pathv[i], err);
        globfree(&g);
        if (rc) return rc;
    }
    if (b->n == 0) return add_dataset(b, &cap, o->workflow, NULL, NULL, err); /* the base alone */
    return 0;
}

static char *resolve_cache(const uf_batch_opts *o) {
    const char *env = getenv("UNWRAPFLOW_CACHE");
    if (o->cache_dir) return strdup(o->cache_dir);
    if (env && env[0]) return strdup(env);
    char *cwd = uf_path_cwd(), *abs = cwd ? uf_path_absolute(cwd, o->workflow) : NULL;
    char *dir = abs ? uf_path_dirname(abs) : NULL, *cache = dir ? uf_fs_join(dir, ".unwrapflow") : NULL;
    free(cwd), free(abs), free(dir);
    return cache;
}

static uf_workflow *load_one(uf_batch_run *b, uf_dataset *d, uf_error *err) {
    const uf_batch_opts *o = b->o;
    char *memo = uf_fs_join(b->cache_dir, "state/yaml");
    uf_load_opts lo = {o->sets, o->n_sets, d->vars, d->n_vars, d->results, memo};
    uf_workflow *wf = uf_workflow_load(d->workflow, &lo, b->reg, err);
    free(memo);
    return wf;
}

/* Loads every dataset's workflow; a dataset file must extend the base; results folders are
 * made distinct. */
static int load_all(uf_batch_run *b, uf_error *err) {
    const uf_batch_opts *o = b->o;
    char *cwd = uf_path_cwd(), *base = cwd ? uf_path_absolute(cwd, o->workflow) : NULL;
    free(cwd);
    if (!base) return oom(err);
    int rc = 0;
    for (size_t i = 0; !rc && i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        if (o->results_dir && b->n == 1) d->results = strdup(o->results_dir);
        if (!(d->wf = load_one(b, d, err))) { rc = err->code ? err->code : UF_EINVAL; break; }
        int extends = 0;
        for (size_t f = 0; f < d->wf->n_files; f++) extends |= !strcmp(d->wf->files[f].path, base);
        if (!extends) {
            rc = UF_ERR(err, UF_EINVAL, NULL, "dataset '%s' does not extend the workflow '%s'", d->workflow, o->workflow);
            uf_error_hint(err, "a dataset file starts with 'extends: <path of %s>' and sets its own vars or params",
                          o->workflow);
        }
    }
    for (size_t i = 0; !rc && i < b->n; i++) { /* a shared results folder: one subfolder each */
        int shared = 0;
        for (size_t j = 0; j < b->n; j++)
            shared |= j != i && !strcmp(b->ds[i].wf->results_dir, b->ds[j].wf->results_dir);
        if (!shared || b->ds[i].results) continue;
        b->ds[i].results = uf_fs_join(b->ds[i].wf->results_dir, b->ds[i].name);
        if (!b->ds[i].results) { rc = oom(err); break; }
    }
    for (size_t i = 0; !rc && i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        if (!d->results || (d->wf && !strcmp(d->results, d->wf->results_dir))) continue;
        uf_workflow_free(d->wf);
        if (!(d->wf = load_one(b, d, err))) rc = err->code ? err->code : UF_EINVAL;
    }
    free(base);
    if (rc && err->where.file) err->where.file = err->file;
    return rc;
}

/* --target and --force, per dataset (by its own stage ids), into the merged results. */
static int select_stages(uf_batch_run *b, uf_error *err) {
    const uf_batch_opts *o = b->o;
    for (size_t i = 0; i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        uf_stage_result *r = uf_exec_results_new(d->wf);
        if (!r) return oom(err);
        int rc = uf_exec_select(d->wf, r, o->targets, o->n_targets, o->forces, o->n_forces, o->force_all, err);
        for (size_t k = 0; !rc && k < d->wf->n_stages; k++) {
            b->res[d->first + k].needed = r[k].needed;
            b->res[d->first + k].forced = r[k].forced;
        }
        uf_exec_results_free(r, d->wf->n_stages);
        if (rc) return rc;
    }
    return 0;
}

/* Runs the merged workflow: locally on b->jobs workers, or as Slurm jobs. */
static int run_joint(uf_batch_run *b, uf_error *err) {
    const uf_batch_opts *o = b->o;
    uf_progress_sink ps;
    uf_progress_init(&ps, o->log, o->log_tty);
    if (!o->single) ps.summary = uf_batch_summary, ps.summary_ctx = b;
    uf_exec_opts eo = {0};
    eo.jobs = b->jobs;
    eo.reg = b->reg;
    eo.progress = &ps;
    eo.cancel_grace = o->cancel_grace;
    eo.priority = b->priority;
    eo.mem_mb = b->mem_mb;
    eo.mem_budget_mb = b->mem_budget_mb;
    if (o->slurm) return uf_slurm_run(b, &eo, err);
    return uf_exec_run(b->c, &b->merged, b->res, &eo, err);
}

/* uf_run's executor for one dataset: its stages' results, copied from the joint run. */
typedef struct copy_ctx {
    uf_batch_run *b;
    uf_dataset *d;
    int cancelled;
} copy_ctx;

static int copy_results(void *ctx, uf_cache *c, const uf_workflow *wf, uf_stage_result *res, const uf_exec_opts *eo,
                        uf_error *err) {
    (void)c, (void)eo;
    copy_ctx *x = ctx;
    const uf_workflow *own = x->d->wf;
    if (wf->n_stages != own->n_stages)
        return UF_ERR(err, UF_EINTERNAL, NULL, "dataset '%s' changed while the batch ran", x->d->name);
    int failed = 0, cancelled = 0;
    for (size_t k = 0; k < wf->n_stages; k++) {
        const uf_wf_stage *st = &wf->stages[k];
        uf_stage_result *dst = &res[k], *src = &x->b->res[x->d->first + k];
        if (strcmp(st->id, own->stages[k].id) != 0)
            return UF_ERR(err, UF_EINTERNAL, NULL, "dataset '%s' changed while the batch ran", x->d->name);
        if (!dst->needed) continue;
        dst->outcome = src->outcome;
        dst->key_known = src->key_known;
        dst->key = src->key;
        memcpy(dst->in_hashes, src->in_hashes, st->n_inputs * sizeof *dst->in_hashes);
        memcpy(dst->file_hashes, src->file_hashes, st->n_file_params * sizeof *dst->file_hashes);
        memcpy(dst->out_hashes, src->out_hashes, dst->n_outputs * sizeof *dst->out_hashes);
        memcpy(dst->out_present, src->out_present, dst->n_outputs);
        snprintf(dst->reason, UF_REASON_MAX, "%s", src->reason);
        snprintf(dst->failure, UF_FAILURE_MAX, "%s", src->failure);
        cJSON_Delete(dst->metrics);
        cJSON_Delete(dst->warnings);
        dst->metrics = src->metrics ? cJSON_Duplicate(src->metrics, 1) : cJSON_CreateObject();
        dst->warnings = src->warnings ? cJSON_Duplicate(src->warnings, 1) : cJSON_CreateArray();
        dst->executor = src->executor ? cJSON_Duplicate(src->executor, 1) : NULL;
        memcpy(dst->start, src->start, sizeof dst->start);
        dst->wall_s = src->wall_s, dst->cpu_s = src->cpu_s, dst->peak_rss_kb = src->peak_rss_kb;
        if (dst->outcome == UF_OUT_PENDING) { /* never reached: the batch was cancelled */
            dst->outcome = UF_OUT_SKIPPED;
            snprintf(dst->failure, UF_FAILURE_MAX, "cancelled");
        }
        failed |= dst->outcome == UF_OUT_FAILED;
        cancelled |= dst->outcome == UF_OUT_SKIPPED && !strcmp(dst->failure, "cancelled");
    }
    if (cancelled && x->cancelled) return UF_ERR(err, UF_ECANCEL, NULL, "cancelled");
    return failed ? UF_ESTAGE : 0;
}

/* Each dataset as `unwrapflow run` would finish it: publish, plan state, provenance. */
static void finish_datasets(uf_batch_run *b, int cancelled) {
    const uf_batch_opts *o = b->o;
    for (size_t i = 0; i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        copy_ctx x = {b, d, cancelled};
        uf_run_opts ro = {0};
        ro.workflow = d->workflow;
        ro.sets = o->sets, ro.n_sets = o->n_sets;
        ro.vars = d->vars, ro.n_vars = d->n_vars;
        ro.targets = o->targets, ro.n_targets = o->n_targets;
        ro.forces = o->forces, ro.n_forces = o->n_forces;
        ro.force_all = o->force_all;
        ro.jobs = 1;
        ro.cache_dir = b->cache_dir;
        ro.results_dir = d->results ? d->results : d->wf->results_dir; /* its own plan state (uf_pstate_name) */
        ro.argc = o->argc, ro.argv = o->argv;
        ro.libs = o->libs;
        ro.report = o->report;
        ro.kit = o->kit;
        ro.publish_all = o->publish_all;
        ro.overwrite = o->overwrite;
        ro.notes = o->log, ro.notes_prefix = d->name; /* "kept 'PATH'" and the like, per dataset */
        ro.executor = copy_results;
        ro.executor_ctx = &x;
        uf_error e;
        uf_error_clear(&e);
        int rc = uf_run(&ro, b->reg, &e);
        d->status = rc == 0 ? "ok" : rc == UF_ECANCEL ? "cancelled" : "failed";
        if (rc && !d->error[0]) uf_error_one_line(&e, d->error, sizeof d->error);
    }
}

static void batch_free(uf_batch_run *b) {
    if (b->res) uf_exec_results_free(b->res, b->merged.n_stages);
    uf_batch_merge_free(b);
    for (size_t i = 0; i < b->n; i++) {
        uf_dataset *d = &b->ds[i];
        free(d->name), free(d->workflow), free(d->vars), free(d->var_item), free(d->results);
        uf_workflow_free(d->wf);
    }
    free(b->ds);
    uf_cache_close(b->c);
    free(b->cache_dir);
    free(b->expect_s), free(b->priority), free(b->mem_mb);
}

int uf_batch(const uf_batch_opts *o, const uf_registry *reg, size_t *n_failed, uf_error *err) {
    uf_batch_run b = {.o = o, .reg = reg, .t0 = uf_mono_now()};
    *n_failed = 0;
    int rc = resolve_datasets(&b, err);
    if (!rc && o->results_dir && b.n > 1) {
        rc = UF_ERR(err, UF_EINVAL, NULL, "--results names one folder, but the batch has %zu datasets", b.n);
        uf_error_hint(err, "each dataset gets the results folder its workflow names; use --summary DIR for batch.csv");
    }
    if (!rc && !(b.cache_dir = resolve_cache(o))) rc = oom(err);
    if (!rc) rc = load_all(&b, err);
    if (!rc && !(b.c = uf_cache_open(b.cache_dir, err))) rc = err->code;
    if (!rc) {
        const char *durable = getenv("UNWRAPFLOW_DURABLE");
        if (durable && !strcmp(durable, "0")) uf_cache_set_durable(b.c, 0);
    }
    if (!rc) rc = uf_batch_merge(&b, err);
    if (!rc && !(b.res = uf_exec_results_new(&b.merged))) rc = oom(err);
    if (!rc) rc = select_stages(&b, err);
    if (!rc) rc = uf_batch_schedule(&b, err);
    if (rc) { batch_free(&b); return rc; }
    uf_error xe;
    uf_error_clear(&xe);
    int xrc = run_joint(&b, &xe);
    if (xrc && xrc != UF_ESTAGE && xrc != UF_ECANCEL) { /* an engine error: nothing to publish */
        *err = xe;
        batch_free(&b);
        return xrc;
    }
    uf_batch_record_times(&b);
    uf_batch_tally(&b);
    finish_datasets(&b, xrc == UF_ECANCEL);
    for (size_t i = 0; i < b.n; i++) *n_failed += strcmp(b.ds[i].status, "ok") != 0;
    rc = 0;
    if (o->single && b.n == 1 && strcmp(b.ds[0].status, "ok") != 0)
        rc = UF_ERR(err, xrc == UF_ECANCEL ? UF_ECANCEL : UF_ESTAGE, NULL, "%s", b.ds[0].error);
    else if (!o->single) rc = uf_batch_write_table(&b, err);
    if (!rc && xrc == UF_ECANCEL) rc = UF_ERR(err, UF_ECANCEL, NULL, "%s", xe.msg);
    batch_free(&b);
    return rc;
}
