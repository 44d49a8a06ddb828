/* engine/show.h: `unwrapflow show` — where a stage's outputs are in the cache.
 *
 * After the planner decided, as for `status`, what each stage's key is now (uf_run with
 * show_stage set), lists the stage's outputs (or the one port) on `out`:
 *     "cmcf (conformalized_mean_curvature_flow), key 3f2a...:"
 *     "  iterations  record  1.2 MB  /path/.unwrapflow/objects/sha256/ab/cdef...  published: Step1_.../x.mat"
 *     "  measures    record  4.1 kB  /path/...  (not published: see run --publish-all)"
 *     "  space       volume  1.1 MB  float32 41x65x129x3  /path/...  (not published: ...)"
 *       (what the type's uf_format.describe says of the file, where it has one)
 * and with dir, copies each to dir/<port>.<canonical ext> (through publish.c's checks).
 * A stage without a cached result for the workflow as it is now is an error that says how to
 * compute it. */
#ifndef UF_ENGINE_SHOW_H
#define UF_ENGINE_SHOW_H

#include <stdio.h>

#include "base/error.h"
#include "engine/cache.h"
#include "engine/exec.h"
#include "engine/registry.h"
#include "engine/workflow.h"

int uf_show(const uf_workflow *wf, const uf_registry *reg, uf_cache *c, const uf_stage_result *res, const char *stage,
            const char *port, const char *dir, FILE *out, uf_error *err);

#endif
