/* tests/engine/provenance_test.c: the provenance writer (engine/provenance.c) on a workflow
 * big enough for its second thread: the document it lays out in two halves is the one it
 * lays out on one thread, byte for byte, wherever in the order the listed stages lie, and
 * it is valid JSON listing exactly the needed stages in order. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/exec.h"
#include "engine/provenance.h"
#include "engine/workflow.h"
#include "tests/engine/run_helpers.h"
#include "tests/engine/test_stages.h"
#include "tests/test.h"

enum { N = 1201 }; /* over the writer's 1000, and odd: the halves differ in length */

/* Short chains of t_count stages (s0 -> s1, s2 -> s3 -> s4, s5 -> s6 -> s7, ...), so that a
 * target's needed stages are a few neighbours of it. */
static char *workflow_text(const char *dir) {
    size_t cap = (size_t)N * 160 + 256, n = 0;
    char *t = malloc(cap);
    n += (size_t)snprintf(t + n, cap - n, "name: big\nresults: res\nstages:\n");
    for (int i = 0; i < N; i++) {
        n += (size_t)snprintf(t + n, cap - n, "  s%d:\n    run: t_count\n", i);
        if (i % 3 != 2 && i > 0) n += (size_t)snprintf(t + n, cap - n, "    inputs: {in: s%d.out}\n", i - 1);
        n += (size_t)snprintf(t + n, cap - n, "    params: {counter: %s/count, tag: \"t%d\\t\\\"q\\\"\", value: %g}\n",
                              dir, i, 0.25 * i);
    }
    return t;
}

/* Some results of every kind the writer distinguishes: hits with their metrics as the plan
 * state keeps them (text), misses with a tree, a failure, published copies. */
static void fill_results(const uf_workflow *wf, uf_stage_result *res) {
    for (size_t i = 0; i < wf->n_stages; i++) {
        uf_stage_result *r = &res[i];
        switch (i % 4) {
        case 0:
            r->outcome = UF_OUT_CACHED;
            r->metrics_json = "{\"value\":0.5,\"tag\":\"x\"}", r->metrics_len = strlen(r->metrics_json);
            r->warnings_json = "[\"w\"]", r->warnings_len = strlen(r->warnings_json);
            break;
        case 1:
            r->outcome = UF_OUT_RAN;
            r->metrics = cJSON_CreateObject();
            cJSON_AddNumberToObject(r->metrics, "value", 1e-4 * (double)i);
            r->warnings = cJSON_CreateArray();
            break;
        case 2: r->outcome = UF_OUT_FAILED; snprintf(r->failure, UF_FAILURE_MAX, "exit status %zu", i); break;
        default: r->outcome = UF_OUT_SKIPPED; break;
        }
        if (r->outcome == UF_OUT_CACHED || r->outcome == UF_OUT_RAN) {
            r->key_known = 1;
            for (size_t k = 0; k < r->n_outputs; k++) r->out_present[k] = 1, r->out_hashes[k].b[0] = (unsigned char)i;
            snprintf(r->start, sizeof r->start, "2026-12-21T19:00:%02zuZ", i % 60);
            r->wall_s = 0.001 * (double)i, r->cpu_s = 0.0005 * (double)i, r->peak_rss_kb = (long)i;
        }
        if (r->outcome == UF_OUT_RAN) snprintf(r->reason, UF_REASON_MAX, "no cached result");
    }
}

/* Lays the document out both ways for the stages `targets` select (all when n_targets is
 * 0); checks they agree and list exactly the needed stages in order; returns how many
 * stages were listed. */
static int both_ways_agree(const uf_workflow *wf, uf_stage_result *res, const char *const *targets,
                           size_t n_targets) {
    uf_error err;
    uf_error_clear(&err);
    CHECK_INT(uf_exec_select(wf, res, targets, n_targets, NULL, 0, 0, &err), 0);
    char *argv[] = {"unwrapflow", "run", "big.yaml"};
    uf_prov_info info = {.argc = 3, .argv = argv, .cache_dir = "/c", .started = "s", .finished = "f", .status = "ok"};
    char *two = uf_provenance_text(wf, res, &info);
    info.one_thread = 1;
    char *one = uf_provenance_text(wf, res, &info);
    CHECK(two && one && strlen(one) > 1000);
    CHECK_STR(two, one);
    cJSON *doc = two ? cJSON_Parse(two) : NULL;
    CHECK(doc != NULL);
    const cJSON *stages = cJSON_GetObjectItemCaseSensitive(doc, "stages");
    const cJSON *s = stages ? stages->child : NULL;
    int listed = 0;
    for (size_t k = 0; k < wf->n_stages; k++) {
        size_t i = wf->order[k];
        if (!res[i].needed) continue;
        const cJSON *id = cJSON_GetObjectItemCaseSensitive(s, "id");
        CHECK(cJSON_IsString(id) && strcmp(id->valuestring, wf->stages[i].id) == 0);
        s = s ? s->next : NULL;
        listed++;
    }
    CHECK(s == NULL); /* nothing else */
    CHECK_INT(cJSON_GetArraySize(stages), listed);
    cJSON_Delete(doc);
    free(one);
    free(two);
    return listed;
}

static void two_halves_give_the_bytes_of_one_thread(void) {
    char *dir = uf_test_tmpdir(), path[4200];
    th_path(path, sizeof path, dir, "big.yaml");
    char *text = workflow_text(dir);
    th_write(path, text);
    free(text);
    uf_registry reg;
    uf_test_registry(&reg, 1);
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = uf_workflow_load(path, NULL, &reg, &err);
    CHECK(wf != NULL);
    if (!wf) { fprintf(stderr, "%s\n", err.msg); return; }
    CHECK_INT(wf->n_stages, N);
    uf_stage_result *res = uf_exec_results_new(wf);
    fill_results(wf, res);
    /* ids of every stage from s200 on, and of every stage before s1050 */
    static char ids[N][8];
    const char *late[N], *early[N];
    size_t n_late = 0, n_early = 0;
    for (int i = 0; i < N; i++) {
        snprintf(ids[i], sizeof ids[i], "s%d", i);
        if (i >= 200) late[n_late++] = ids[i];
        if (i < 1050) early[n_early++] = ids[i];
    }
    CHECK_INT(both_ways_agree(wf, res, NULL, 0), N);                 /* every stage */
    CHECK_INT(both_ways_agree(wf, res, late, n_late), N - 200);     /* none of the first 200 (s200 starts a chain) */
    CHECK_INT(both_ways_agree(wf, res, early, n_early), 1050);      /* none of the last 151 */
    const char *few[] = {"s601"};
    CHECK_INT(both_ways_agree(wf, res, few, 1), 3);                 /* s599..s601, one thread */
    uf_exec_results_free(res, wf->n_stages);
    uf_workflow_free(wf);
    th_remove_dir(dir);
}

int main(void) {
    UF_RUN(two_halves_give_the_bytes_of_one_thread);
    return uf_test_done();
}
