/* engine/batch_plan.c: the batch's merged workflow and its schedule.
 *
 * The merged workflow is a view: its stages are shallow copies of the datasets' stages
 * (params, schema, publish entries borrowed from the datasets' loaded workflows), with ids
 * "<dataset>/<stage>" (the stage's own id when there is one dataset) and input edges shifted to the merged indices; its order is the
 * datasets' topological orders one after another.  It is never freed as a workflow.
 *
 * Priorities: a stage's expected time is what the same stage id took when it last ran
 * (the mean over the datasets of the last batch, kept in state/batch/times/<name>.json),
 * else what the base workflow's last `run` took (its plan state), else 1 s; its priority is
 * the longest expected path from its start to the end of its dataset (its "bottom level"),
 * so the stages heading the longest chains start first (HLFET list scheduling). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/batch_internal.h"
#include "engine/clock.h"
#include "engine/planstate.h"
#include "engine/resources.h"
#include "engine/schedule.h"

static int oom(uf_error *err) { return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }

int uf_batch_merge(uf_batch_run *b, uf_error *err) {
    size_t n = 0, ne = 0;
    for (size_t i = 0; i < b->n; i++) {
        b->ds[i].first = n;
        n += b->ds[i].wf->n_stages;
        for (size_t k = 0; k < b->ds[i].wf->n_stages; k++) ne += b->ds[i].wf->stages[k].n_inputs;
    }
    uf_workflow *m = &b->merged;
    const uf_workflow *base = b->ds[0].wf;
    m->path = base->path, m->dir = base->dir, m->name = base->name, m->description = base->description;
    m->results_dir = base->results_dir;
    m->stages = calloc(n + 1, sizeof *m->stages);
    m->order = calloc(n + 1, sizeof *m->order);
    uf_wf_input *edges = calloc(ne + 1, sizeof *edges);
    if (!m->stages || !m->order || !edges) { free(edges); return oom(err); }
    m->n_stages = n;
    size_t e = 0;
    for (size_t i = 0; i < b->n; i++) {
        const uf_dataset *d = &b->ds[i];
        for (size_t k = 0; k < d->wf->n_stages; k++) {
            uf_wf_stage *st = &m->stages[d->first + k];
            *st = d->wf->stages[k];
            size_t len = strlen(d->name) + strlen(st->id) + 2;
            char *id = malloc(len);
            if (!id) return oom(err);
            if (b->n == 1) snprintf(id, len, "%s", d->wf->stages[k].id); /* one dataset: the ids of a run */
            else snprintf(id, len, "%s/%s", d->name, d->wf->stages[k].id);
            st->id = id;
            st->inputs = edges + e;
            for (size_t q = 0; q < st->n_inputs; q++) {
                edges[e] = d->wf->stages[k].inputs[q];
                edges[e++].from_index += (int)d->first;
            }
            m->order[d->first + k] = d->first + d->wf->order[k];
        }
    }
    return 0;
}

void uf_batch_merge_free(uf_batch_run *b) {
    uf_workflow *m = &b->merged;
    for (size_t i = 0; m->stages && i < m->n_stages; i++) free(m->stages[i].id);
    if (m->stages && m->n_stages) free(m->stages[0].inputs);
    free(m->stages);
    free(m->order);
    memset(m, 0, sizeof *m);
}

size_t uf_batch_dataset_of(const uf_batch_run *b, size_t i) {
    size_t lo = 0, hi = b->n;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (b->ds[mid].first <= i) lo = mid;
        else hi = mid;
    }
    return lo;
}

static void times_name(const uf_batch_run *b, char *out, size_t n) {
    snprintf(out, n, "batch/times/%s.json", b->ds[0].wf->name);
}

/* The machine's memory in MB (the default budget). */
int uf_batch_schedule(uf_batch_run *b, uf_error *err) {
    const uf_workflow *m = &b->merged;
    size_t n = m->n_stages;
    b->expect_s = calloc(n + 1, sizeof *b->expect_s);
    b->priority = calloc(n + 1, sizeof *b->priority);
    b->mem_mb = calloc(n + 1, sizeof *b->mem_mb);
    if (!b->expect_s || !b->priority || !b->mem_mb) return oom(err);
    b->jobs = b->o->jobs > 0 ? b->o->jobs : uf_schedule_cores();
    b->mem_budget_mb = b->o->mem_budget_mb > 0 ? b->o->mem_budget_mb : uf_schedule_machine_mem_mb();
    char name[300];
    times_name(b, name, sizeof name);
    uf_error ignored;
    uf_error_clear(&ignored);
    cJSON *times = uf_cache_read_state(b->c, name, &ignored);
    char pname[200];
    uf_pstate_name(b->ds[0].wf->path, NULL, pname, sizeof pname); /* times only: any of its states will do */
    uf_pstate *ps = uf_pstate_load(b->cache_dir, pname, &ignored);
    double *schema_mem = calloc(b->reg->n_stages + 1, sizeof *schema_mem);
    signed char *schema_done = calloc(b->reg->n_stages + 1, 1);
    for (size_t i = 0; i < n; i++) {
        const uf_wf_stage *st = &m->stages[i];
        const uf_dataset *d = &b->ds[uf_batch_dataset_of(b, i)];
        const char *own_id = d->wf->stages[i - d->first].id;
        const cJSON *t = cJSON_GetObjectItemCaseSensitive(times, own_id);
        const uf_pstate_entry *pe = uf_pstate_find(ps, own_id);
        b->expect_s[i] = cJSON_IsNumber(t) ? t->valuedouble : pe && pe->wall_s > 0 ? pe->wall_s : 1.0;
        b->mem_mb[i] = uf_schedule_declared_mem(st, &d->wf->resources, b->reg, schema_mem, schema_done);
    }
    free(schema_mem);
    free(schema_done);
    uf_pstate_free(ps);
    cJSON_Delete(times);
    uf_schedule_bottom_levels(m, b->expect_s, b->priority);
    return 0;
}

void uf_batch_record_times(uf_batch_run *b) {
    const uf_workflow *m = &b->merged;
    char name[300];
    times_name(b, name, sizeof name);
    uf_error ignored;
    uf_error_clear(&ignored);
    cJSON *times = uf_cache_read_state(b->c, name, &ignored);
    if (!times) times = cJSON_CreateObject();
    cJSON *sum = cJSON_CreateObject();
    int any = 0;
    for (size_t i = 0; times && sum && i < m->n_stages; i++) {
        if (b->res[i].outcome != UF_OUT_RAN || !(b->res[i].wall_s > 0)) continue;
        const uf_dataset *d = &b->ds[uf_batch_dataset_of(b, i)];
        const char *id = d->wf->stages[i - d->first].id;
        cJSON *s = cJSON_GetObjectItemCaseSensitive(sum, id);
        if (!s) s = cJSON_AddArrayToObject(sum, id);
        cJSON_AddItemToArray(s, cJSON_CreateNumber(b->res[i].wall_s));
        any = 1;
    }
    for (const cJSON *s = sum ? sum->child : NULL; any && s; s = s->next) {
        double t = 0;
        int k = 0;
        for (const cJSON *v = s->child; v; v = v->next) t += v->valuedouble, k++;
        t = round(t / k * 1e3) / 1e3;
        if (cJSON_GetObjectItemCaseSensitive(times, s->string)) cJSON_ReplaceItemInObjectCaseSensitive(times, s->string, cJSON_CreateNumber(t));
        else cJSON_AddNumberToObject(times, s->string, t);
    }
    if (any) uf_cache_write_state(b->c, name, times, &ignored);
    cJSON_Delete(sum);
    cJSON_Delete(times);
}

static void fmt_dur(double s, char *out, size_t n) {
    if (s < 60) snprintf(out, n, "%.0fs", s);
    else if (s < 3600) snprintf(out, n, "%.0fm%02.0fs", floor(s / 60), fmod(s, 60));
    else snprintf(out, n, "%.0fh%02.0fm", floor(s / 3600), fmod(floor(s / 60), 60));
}

void uf_batch_summary(void *ctx, char *buf, size_t n) {
    const uf_batch_run *b = ctx;
    size_t done = 0, running = 0, failed = 0, left = 0;
    double remaining = 0;
    for (size_t i = 0; i < b->n; i++) {
        const uf_dataset *d = &b->ds[i];
        int any_fail = 0, any_run = 0, all_done = 1;
        for (size_t k = 0; k < d->wf->n_stages; k++) {
            const uf_stage_result *r = &b->res[d->first + k];
            if (!r->needed) continue;
            any_fail |= r->outcome == UF_OUT_FAILED;
            if (r->outcome == UF_OUT_PENDING) {
                all_done = 0;
                remaining += b->expect_s[d->first + k];
                any_run |= r->start[0] != '\0';
            }
        }
        if (any_fail) failed++;
        else if (all_done) done++;
        else if (any_run) running++;
        else left++;
    }
    char eta[32];
    fmt_dur(remaining / (b->jobs > 0 ? b->jobs : 1), eta, sizeof eta);
    snprintf(buf, n, "datasets: %zu done, %zu running, %zu failed, %zu left; ETA %s  |", done, running, failed, left, eta);
}
