/* engine/schedule.c: see schedule.h.  Used by `run` and by batch (batch_plan.c).
 *
 * Bottom levels: with e(i) the expected time of stage i and C(i) its consumers,
 *     b(i) = e(i) + max_{j in C(i)} b(j)      (0 for the max over no consumer),
 * computed in one pass over the reverse topological order, which sees every consumer of a
 * stage before the stage. */
#include "engine/schedule.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/resources.h"

double uf_schedule_machine_mem_mb(void) {
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size / 1048576.0 : 0;
}

int uf_schedule_cores(void) {
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    return cores > 0 ? (int)(cores < 1024 ? cores : 1024) : 1;
}

void uf_schedule_bottom_levels(const uf_workflow *wf, const double *expect_s, double *priority) {
    for (size_t i = 0; i < wf->n_stages; i++) priority[i] = 0;
    /* reverse topological order: every consumer of a stage is final before the stage */
    for (size_t k = wf->n_stages; k-- > 0;) {
        size_t i = wf->order[k];
        priority[i] += expect_s[i];
        for (size_t q = 0; q < wf->stages[i].n_inputs; q++) {
            size_t u = (size_t)wf->stages[i].inputs[q].from_index;
            priority[u] = fmax(priority[u], priority[i]);
        }
    }
}

double uf_schedule_declared_mem(const uf_wf_stage *st, const uf_resources *wf_resources, const uf_registry *reg,
                                double *cache, signed char *done) {
    size_t ns = reg ? reg->n_stages : 0, si = reg && st->def ? (size_t)(st->def - reg->stages) : ns;
    double smem = 0;
    if (cache && done && si < ns) { /* the schema's default need, read once per stage type */
        if (!done[si]) {
            cache[si] = uf_resources_schema_mem(uf_registry_schema(reg, st->def->name));
            done[si] = 1;
        }
        smem = cache[si];
    }
    uf_resources r;
    uf_resources_merge(&st->resources, wf_resources, smem, &r);
    return r.mem_mb;
}

int uf_schedule_plan(const uf_workflow *wf, const uf_registry *reg, const uf_pstate *prev, double *priority,
                     double *mem_mb, uf_error *err) {
    size_t n = wf->n_stages, ns = reg ? reg->n_stages : 0;
    double *schema_mem = calloc(ns + 1, sizeof *schema_mem), *expect = calloc(n + 1, sizeof *expect);
    signed char *schema_done = calloc(ns + 1, 1);
    if (!schema_mem || !schema_done || !expect) {
        free(schema_mem), free(schema_done), free(expect);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        const uf_wf_stage *st = &wf->stages[i];
        const uf_pstate_entry *pe = uf_pstate_find(prev, st->id);
        expect[i] = pe && pe->wall_s > 0 ? pe->wall_s : 1.0;
        double declared = uf_schedule_declared_mem(st, &wf->resources, reg, schema_mem, schema_done);
        mem_mb[i] = declared > 0 ? declared : pe && pe->peak_rss_kb > 0 ? (double)pe->peak_rss_kb / 1024.0 : 0;
    }
    uf_schedule_bottom_levels(wf, expect, priority);
    free(schema_mem), free(schema_done), free(expect);
    return 0;
}
