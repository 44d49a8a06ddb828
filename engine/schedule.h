/* engine/schedule.h: the order and memory needs `run -j N` schedules a workflow's stages by.
 *
 * A stage's expected time is what the same stage id took when it last ran (the plan state's
 * wall time), else 1 s; its priority is its bottom level, the longest expected path from its
 * start to the end of the workflow, so among the stages waiting for a job slot the heads of
 * the longest chains start first (HLFET list scheduling; batch orders its merged workflow by
 * the same functions: batch_plan.c).
 * A stage's memory need is its `resources: mem` (stage over workflow over schema,
 * resources.h), else the peak memory it had when it last ran, else 0 (not counted).
 */
#ifndef UF_ENGINE_SCHEDULE_H
#define UF_ENGINE_SCHEDULE_H

#include "base/error.h"
#include "engine/planstate.h"
#include "engine/registry.h"
#include "engine/resources.h"
#include "engine/workflow.h"

/* Per stage of wf (parallel to wf->stages), in caller-owned arrays of wf->n_stages:
 * priority[i] (s) and mem_mb[i] (MB); prev may be NULL (no earlier run).  UF_ENOMEM
 * (err filled) when out of memory, else 0. */
int uf_schedule_plan(const uf_workflow *wf, const uf_registry *reg, const uf_pstate *prev, double *priority,
                     double *mem_mb, uf_error *err);

/* priority[i] = the bottom level of stage i: expect_s[i] plus the largest bottom level among
 * its consumers (wf's inputs give the edges, wf->order the topological order).  No memory. */
void uf_schedule_bottom_levels(const uf_workflow *wf, const double *expect_s, double *priority);

/* The `resources: mem` of stage st (stage over wf_resources over its schema), in MB (0: none
 * given).  cache, done: caller-owned arrays of reg->n_stages + 1, zeroed once, so each
 * schema is read once per stage type. */
double uf_schedule_declared_mem(const uf_wf_stage *st, const uf_resources *wf_resources, const uf_registry *reg,
                                double *cache, signed char *done);

/* The machine's physical memory in MB (0 when unknown): the default memory budget. */
double uf_schedule_machine_mem_mb(void);

/* The number of online cores (at least 1): the default number of jobs. */
int uf_schedule_cores(void);

#endif
