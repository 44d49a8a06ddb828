/* engine/crate_actions.c: the crate's retrospective part — a CreateAction per computation
 * (its id the stage's cache key, so a hit points to the action of the run that created its
 * outputs), a ControlAction per executed step, the workflow run, the engine's
 * OrganizeAction and the engine's traces (see crate.h). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engine/crate_internal.h"
#include "engine/fs.h"

#define COMPLETED "http://schema.org/CompletedActionStatus"
#define FAILED "http://schema.org/FailedActionStatus"

typedef struct acts {
    crate_ctx *c;
    cJSON *wfe, *run, *org;
    const cJSON **stages;      /* n, by position */
    size_t n;
    uf_strmap by_id;           /* stage id → position */
    char run_id[64], org_id[64];
    char *agent;               /* the person of metadata.agent, or NULL */
    char errors[1024];         /* the workflow run's error text */
} acts;

static const char *id_of(const cJSON *e) { return cg_id(e); }

/* A parameter or metric value: scalars and flat lists as they are, anything nested (which
 * JSON-LD would flatten) as its JSON text; null gives no value. */
static void pv_value(crate_ctx *c, cJSON *pv, const cJSON *v) {
    if (!v || cJSON_IsNull(v)) return;
    int nested = cJSON_IsObject(v);
    const cJSON *x;
    if (cJSON_IsArray(v)) cJSON_ArrayForEach(x, v) nested |= cJSON_IsArray(x) || cJSON_IsObject(x) || cJSON_IsNull(x);
    if (!nested) { cg_value(c, pv, "value", v); return; }
    char *t = cJSON_PrintUnformatted(v);
    if (t) cg_str(c, pv, "value", t);
    else cg_oom(c);
    free(t);
}

static cJSON *property(crate_ctx *c, const char *id, const char *name, const cJSON *v, const char *fp) {
    cJSON *pv = cg_entity(c, id, "PropertyValue", NULL);
    cg_str(c, pv, "name", name);
    pv_value(c, pv, v);
    if (fp) cg_ref(c, pv, "exampleOfWork", fp);
    return pv;
}

static void status(crate_ctx *c, cJSON *a, int ok, const char *error) {
    cg_ref(c, a, "actionStatus", ok ? COMPLETED : FAILED);
    if (!ok && error && error[0]) cg_str(c, a, "error", error);
}

static void times(crate_ctx *c, cJSON *a, const cJSON *s) {
    const char *start = cg_s(s, "start");
    const cJSON *wall = cJSON_GetObjectItemCaseSensitive(s, "wall_s");
    char end[40];
    if (!start) return;
    cg_str(c, a, "startTime", start);
    if (cJSON_IsNumber(wall) && cg_time_plus(start, wall->valuedouble, end) == 0) cg_str(c, a, "endTime", end);
}

/* A workflow-level FormalParameter (#input/<stage>.<param>, #output/<stage>.<port>). */
static const char *wf_param(acts *A, char *id, size_t n, const char *kind, const char *stage, const char *name) {
    snprintf(id, n, "#%s/%s.%s", kind, stage, name);
    int made;
    cJSON *p = cg_entity(A->c, id, "FormalParameter", &made);
    if (made) {
        char text[600];
        snprintf(text, sizeof text, "%s.%s", stage, name);
        cg_str(A->c, p, "name", text);
        cg_str(A->c, p, "additionalType", "File");
        snprintf(text, sizeof text, kind[0] == 'i' ? "the input file of parameter '%s' of stage '%s'"
                                                   : "output '%s' of stage '%s', published in the results folder",
                 name, stage);
        cg_str(A->c, p, "description", text);
        cg_refs(A->c, A->wfe, kind[0] == 'i' ? "input" : "output", id, 1); /* just made */
    }
    return id;
}

/* The input files (params of format input-file) of stage s into action a's object. */
static void input_files(acts *A, const cJSON *s, cJSON *a, const char *tid) {
    crate_ctx *c = A->c;
    const cJSON *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(s, "input_files")) {
        const char *path = cg_s(f, "path"), *slash = path ? strrchr(path, '/') : NULL;
        if (!path || path[0] != '/') continue;
        cJSON *e = cg_outside_file(c, path, cg_s(f, "sha256"), "inputs", slash + 1);
        if (!e) return;
        char fp[700], wfp[700];
        snprintf(fp, sizeof fp, "%s/param/%s", tid, f->string);
        cg_refs(c, e, "exampleOfWork", fp, 0);
        cg_refs(c, e, "exampleOfWork", wf_param(A, wfp, sizeof wfp, "input", cg_s(s, "id"), f->string), 0);
        cg_refs(c, a, "object", id_of(e), 0);
        cg_refs(c, A->run, "object", id_of(e), 0);
    }
}

/* The published files of output `port` of the stage with id `id` (the upstream of an input). */
static const cJSON *published(const acts *A, const char *id, size_t n_id, const char *port) {
    char key[512];
    size_t i;
    snprintf(key, sizeof key, "%.*s", (int)n_id, id);
    if (!uf_strmap_get(&A->by_id, key, &i)) return NULL;
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(A->stages[i], "outputs"), port);
    return cJSON_GetObjectItemCaseSensitive(o, "published");
}

/* An output the run did not publish: a contextual entity for the cache's artifact (not a
 * member of the crate), so the stage still has its result and its consumers their object. */
static cJSON *artifact(acts *A, const char *hex, const char *stage, const char *port) {
    char id[100], text[900];
    snprintf(id, sizeof id, "#artifact/%.64s", hex ? hex : "");
    int made;
    cJSON *e = cg_entity(A->c, id, "CreativeWork", &made);
    if (e && made) {
        snprintf(text, sizeof text, "%s.%s", stage, port);
        cg_str(A->c, e, "name", text);
        snprintf(text, sizeof text, "output '%s' of stage '%s' in the stage's own format, kept in the cache (see "
                 "'unwrapflow show WORKFLOW %s'; 'run --publish-all' publishes it)", port, stage, stage);
        cg_str(A->c, e, "description", text);
        cg_str(A->c, e, "sha256", hex ? hex : "");
    }
    return e;
}

static void inputs(acts *A, const cJSON *s, cJSON *a, const char *tid) {
    const cJSON *in, *p;
    cJSON_ArrayForEach(in, cJSON_GetObjectItemCaseSensitive(s, "inputs")) {
        const char *from = cg_s(in, "from"), *dot = from ? strchr(from, '.') : NULL;
        if (!dot) continue;
        char fp[700];
        snprintf(fp, sizeof fp, "%s/in/%s", tid, in->string);
        const cJSON *pub = published(A, from, (size_t)(dot - from), dot + 1);
        cJSON_ArrayForEach(p, pub) {
            cJSON *e = cJSON_IsString(p) ? cg_result_file(A->c, p->valuestring) : NULL;
            if (!e) continue;
            cg_refs(A->c, e, "exampleOfWork", fp, 0);
            cg_refs(A->c, a, "object", id_of(e), 0);
        }
        if (!cJSON_GetArraySize(pub) && cg_s(in, "sha256")) {
            char up[256];
            snprintf(up, sizeof up, "%.*s", (int)(dot - from), from);
            cJSON *e = artifact(A, cg_s(in, "sha256"), up, dot + 1);
            if (e) cg_refs(A->c, e, "exampleOfWork", fp, 0), cg_refs(A->c, a, "object", id_of(e), 0);
        }
    }
}

static void params(acts *A, const cJSON *s, cJSON *a, const char *aid, const char *tid) {
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(s, "input_files"), *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(s, "params")) {
        if (cJSON_GetObjectItemCaseSensitive(files, p->string)) continue; /* the file stands for it */
        char id[900], fp[700];
        snprintf(id, sizeof id, "%s/param/%s", aid, p->string);
        snprintf(fp, sizeof fp, "%s/param/%s", tid, p->string);
        property(A->c, id, p->string, p, fp);
        cg_refs(A->c, a, "object", id, 0);
    }
}

static void outputs(acts *A, const cJSON *s, cJSON *a, const char *aid, const char *tid) {
    crate_ctx *c = A->c;
    const char *sid = cg_s(s, "id");
    const cJSON *o, *p;
    cJSON_ArrayForEach(o, cJSON_GetObjectItemCaseSensitive(s, "outputs")) {
        char fp[700], wfp[700], text[900];
        snprintf(fp, sizeof fp, "%s/out/%s", tid, o->string);
        wf_param(A, wfp, sizeof wfp, "output", sid, o->string);
        const char *object_hex = cg_s(o, "sha256");
        cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(o, "published")) {
            cJSON *e = cJSON_IsString(p) ? cg_result_file(c, p->valuestring) : NULL;
            if (!e) return;
            cg_refs(c, e, "exampleOfWork", fp, 0);
            cg_refs(c, e, "exampleOfWork", wfp, 0);
            const char *hex = cg_s(e, "sha256");
            snprintf(text, sizeof text, "output '%s' of stage '%s'%s", o->string, sid,
                     hex && object_hex && strcmp(hex, object_hex) ? ", converted from the stage's own format" : "");
            if (!cJSON_GetObjectItemCaseSensitive(e, "description")) cg_str(c, e, "description", text);
            if (hex && object_hex && strcmp(hex, object_hex) && !cJSON_GetObjectItemCaseSensitive(e, "isBasedOn")) {
                cJSON *art = artifact(A, object_hex, sid, o->string); /* both hashes: the file's and the artifact's */
                if (art) cg_ref(c, e, "isBasedOn", id_of(art));
            }
            cg_refs(c, a, "result", id_of(e), 1); /* a published path belongs to one output */
            cg_refs(c, A->run, "result", id_of(e), 1);
        }
        if (!cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "published")) && object_hex) {
            cJSON *e = artifact(A, object_hex, sid, o->string);
            if (e) cg_refs(c, e, "exampleOfWork", fp, 0), cg_refs(c, a, "result", id_of(e), 1);
        }
    }
    cJSON_ArrayForEach(o, cJSON_GetObjectItemCaseSensitive(s, "metrics")) {
        char *enc = cg_uri_path(o->string), id[1000];
        if (!enc) { cg_oom(c); return; }
        snprintf(id, sizeof id, "%s/metric/%s", aid, enc);
        free(enc);
        cJSON *pv = property(c, id, o->string, o, NULL);
        cg_str(c, pv, "description", "a metric the stage reported");
        cg_refs(c, a, "result", id, 0);
    }
}

/* The stage's CreateAction (made once per cache key) and its step's ControlAction. */
static void stage(acts *A, const cJSON *s) {
    crate_ctx *c = A->c;
    const char *sid = cg_s(s, "id"), *fn = cg_s(s, "stage"), *cache = cg_s(s, "cache"), *key = cg_s(s, "key");
    if (!sid || !fn || !cache) return;
    int hit = !strcmp(cache, "hit"), ok = hit || !strcmp(cache, "miss"), failed = !strcmp(cache, "failed");
    if (!ok && !failed) return; /* skipped or not run: a step without an execution */
    char aid[200], tid[300], text[2048];
    if (key) snprintf(aid, sizeof aid, "#action/%s", key);
    else snprintf(aid, sizeof aid, "#action/%s/failed", sid);
    snprintf(tid, sizeof tid, "#tool/%s", fn);
    int made;
    cJSON *a = cg_entity(c, aid, "CreateAction", &made);
    if (made) {
        const cJSON *ver = cJSON_GetObjectItemCaseSensitive(s, "version");
        snprintf(text, sizeof text, "Run of stage '%s' (%s version %d)", sid, fn, cJSON_IsNumber(ver) ? (int)ver->valuedouble : 0);
        cg_str(c, a, "name", text);
        size_t k = 0;
        const char *reason = cg_s(s, "reason");
        if (hit) k += (size_t)snprintf(text + k, sizeof text - k, "computed by an earlier run; this run restored its outputs from the cache");
        else k += (size_t)snprintf(text + k, sizeof text - k, "ran because: %s", reason && reason[0] ? reason : "no cached result");
        const cJSON *w;
        cJSON_ArrayForEach(w, cJSON_GetObjectItemCaseSensitive(s, "warnings"))
            if (cJSON_IsString(w) && k < sizeof text) k += (size_t)snprintf(text + k, sizeof text - k, "; warning: %s", w->valuestring);
        cg_str(c, a, "description", text);
        cg_ref(c, a, "instrument", tid);
        times(c, a, s);
        input_files(A, s, a, tid);
        inputs(A, s, a, tid);
        params(A, s, a, aid, tid);
        if (ok) outputs(A, s, a, aid, tid);
        status(c, a, ok, cg_s(s, "failure"));
        if (A->agent && !hit) cg_ref(c, a, "agent", A->agent);
        const cJSON *was = hit ? cJSON_GetObjectItemCaseSensitive(s, "agent") : NULL;
        if (cJSON_IsObject(was)) { /* who ran the earlier run, as its action records */
            char *pid = cg_person(c, was);
            if (pid) cg_ref(c, a, "agent", pid);
            free(pid);
        }
        cg_refs(c, c->root, "mentions", aid, 1);
    } else if (ok) { /* a second step with the same key: its files are the same action's results */
        outputs(A, s, a, aid, tid);
    }
    char cid[300], step[300];
    snprintf(cid, sizeof cid, "#control/%s", sid);
    snprintf(step, sizeof step, "#step/%s", sid);
    cJSON *ca = cg_entity(c, cid, "ControlAction", NULL);
    snprintf(text, sizeof text, "orchestrate stage '%s'%s", sid, hit ? " (reused from the cache)" : "");
    cg_str(c, ca, "name", text);
    if (hit) {
        const char *start = cg_s(s, "start");
        snprintf(text, sizeof text, "reused: the stage was not executed in this run; its outputs were restored from the "
                 "cache, where the execution '%s'%s%s stored them under key %s (same stage version, parameters and "
                 "input contents)", aid, start ? " of " : "", start ? start : "", key ? key : "");
        cg_str(c, ca, "description", text);
    }
    cg_ref(c, ca, "instrument", step);
    cg_ref(c, ca, "object", aid);
    status(c, ca, ok, cg_s(s, "failure"));
    if (A->agent) cg_ref(c, ca, "agent", A->agent);
    cg_refs(c, A->org, "object", cid, 1); /* one per stage id */
    if (failed) {
        size_t k = strlen(A->errors);
        if (k < sizeof A->errors)
            snprintf(A->errors + k, sizeof A->errors - k, "%sstage '%s' failed: %s", k ? "; " : "", sid,
                     cg_s(s, "failure") ? cg_s(s, "failure") : "");
    }
}

void cg_run_hex(const char *started, const char *wf_sha, const char *host, char out[17]) {
    char seed[600];
    snprintf(seed, sizeof seed, "%s|%s|%s", started ? started : "", wf_sha ? wf_sha : "", host ? host : "");
    uf_hash h;
    char hex[65];
    uf_hash_bytes(seed, strlen(seed), &h);
    uf_hash_hex(&h, hex);
    memcpy(out, hex, 16);
    out[16] = '\0';
}

/* "#run-<16 hex>" and "#engine-run-<16 hex>": the same provenance gives the same ids, and two
 * runs (other start, workflow or host) others. */
static void run_ids(acts *A) {
    const cJSON *wf = cJSON_GetObjectItemCaseSensitive(A->c->prov, "workflow");
    const cJSON *f0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(wf, "files"), 0);
    char hex[17];
    cg_run_hex(cg_s(A->c->prov, "started"), cg_s(f0, "sha256"),
               cg_s(cJSON_GetObjectItemCaseSensitive(A->c->prov, "host"), "hostname"), hex);
    snprintf(A->run_id, sizeof A->run_id, "#run-%s", hex);
    snprintf(A->org_id, sizeof A->org_id, "#engine-run-%s", hex);
}

static void run_and_engine(acts *A) {
    crate_ctx *c = A->c;
    const cJSON *prov = c->prov, *wf = cJSON_GetObjectItemCaseSensitive(prov, "workflow");
    const cJSON *host = cJSON_GetObjectItemCaseSensitive(prov, "host"), *engine = cJSON_GetObjectItemCaseSensitive(prov, "engine");
    char text[4096];
    A->run = cg_entity(c, A->run_id, "CreateAction", NULL);
    snprintf(text, sizeof text, "Run of workflow '%s'", cg_s(wf, "name") ? cg_s(wf, "name") : "");
    cg_str(c, A->run, "name", text);
    size_t k = 0;
    const cJSON *a;
    cJSON_ArrayForEach(a, cJSON_GetObjectItemCaseSensitive(prov, "command_line"))
        if (cJSON_IsString(a) && k < sizeof text) k += (size_t)snprintf(text + k, sizeof text - k, "%s%s", k ? " " : "", a->valuestring);
    if (!k) snprintf(text, sizeof text, "run through unwrapflow's library (no command line recorded)");
    cg_str(c, A->run, "description", text);
    cg_ref(c, A->run, "instrument", id_of(A->wfe));
    A->org = cg_entity(c, A->org_id, "OrganizeAction", NULL);
    snprintf(text, sizeof text, "Run of unwrapflow %s", cg_s(engine, "version") ? cg_s(engine, "version") : "");
    cg_str(c, A->org, "name", text);
    const cJSON *cores = cJSON_GetObjectItemCaseSensitive(host, "cores");
    snprintf(text, sizeof text, "unwrapflow %s (git commit %s) on host '%s': %s, CPU %s, %d cores; working directory "
             "'%s', cache '%s'", cg_s(engine, "version") ? cg_s(engine, "version") : "?",
             cg_s(engine, "commit") ? cg_s(engine, "commit") : "unknown", cg_s(host, "hostname") ? cg_s(host, "hostname") : "?",
             cg_s(host, "os") ? cg_s(host, "os") : "?", cg_s(host, "cpu") ? cg_s(host, "cpu") : "?",
             cJSON_IsNumber(cores) ? (int)cores->valuedouble : 0, cg_s(prov, "cwd") ? cg_s(prov, "cwd") : "",
             cg_s(wf, "cache") ? cg_s(wf, "cache") : "");
    cg_str(c, A->org, "description", text);
    cg_ref(c, A->org, "instrument", "#unwrapflow");
    cg_ref(c, A->org, "result", A->run_id);
    cg_refs(c, c->root, "mentions", A->run_id, 1);
}

static void close_runs(acts *A) {
    crate_ctx *c = A->c;
    const char *st = cg_s(c->prov, "status"), *started = cg_s(c->prov, "started"), *finished = cg_s(c->prov, "finished");
    int ok = st && !strcmp(st, "ok");
    const char *err = A->errors[0] ? A->errors : st && !strcmp(st, "cancelled") ? "the run was cancelled" : "the run did not complete";
    cJSON *both[2] = {A->run, A->org};
    for (int i = 0; i < 2; i++) {
        if (started && started[0]) cg_str(c, both[i], "startTime", started);
        if (finished && finished[0]) cg_str(c, both[i], "endTime", finished);
        status(c, both[i], ok, err);
        if (A->agent) cg_ref(c, both[i], "agent", A->agent);
    }
    const cJSON *v;
    cJSON_ArrayForEach(v, cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(c->prov, "workflow"), "vars")) {
        char id[600], fp[600];
        snprintf(id, sizeof id, "%s/var/%s", A->run_id, v->string);
        snprintf(fp, sizeof fp, "#var/%s", v->string);
        property(c, id, v->string, v, fp);
        cg_refs(c, A->run, "object", id, 0);
    }
}

/* provenance.json, and a report.html made from this very provenance (it says so in a
 * <meta name="unwrapflow-provenance-sha256"> line), as traces of the engine's run. */
static void traces(acts *A) {
    crate_ctx *c = A->c;
    cJSON *p = cg_trace_file(c, "provenance.json");
    if (!p) {
        if (!c->rc) cg_fail(c, UF_ERR(c->err, UF_EINVAL, NULL, "'%s' has no provenance.json", c->o->results_dir));
        return;
    }
    cg_str(c, p, "name", "provenance record of the run (unwrapflow-provenance/1)");
    cg_ref(c, p, "about", A->org_id);
    char path[PATH_MAX], want[160];
    snprintf(want, sizeof want, "<meta name=\"unwrapflow-provenance-sha256\" content=\"%s\">", cg_s(p, "sha256"));
    if (c->o->run_sentinels) { /* this run's own: spliced in by engine/crate_memo.c */
        cg_str(c, p, "sha256", UF_CRATE_MARK_PROV_SHA);
        cg_str(c, p, "contentSize", UF_CRATE_MARK_PROV_SIZE);
    }
    if (uf_fs_join_buf(path, sizeof path, c->o->results_dir, "report.html") != 0) return;
    FILE *f = fopen(path, "rb");
    char head[8192];
    size_t n = f ? fread(head, 1, sizeof head - 1, f) : 0;
    if (f) fclose(f);
    head[n] = '\0';
    if (!strstr(head, want)) return; /* none, or a report of another run */
    cJSON *r = cg_trace_file(c, "report.html");
    if (!r) return;
    cg_str(c, r, "name", "report of the run (unwrapflow report)");
    cg_ref(c, r, "about", A->run_id);
}

void cg_actions(crate_ctx *c, cJSON *wfe) {
    acts A = {.c = c, .wfe = wfe};
    const cJSON *stages = cJSON_GetObjectItemCaseSensitive(c->prov, "stages"), *s;
    size_t n = (size_t)cJSON_GetArraySize(stages);
    A.stages = calloc(n ? n : 1, sizeof *A.stages);
    if (!A.stages || uf_strmap_init(&A.by_id, n) != 0) { free(A.stages); cg_oom(c); return; }
    cJSON_ArrayForEach(s, stages) {
        A.stages[A.n] = s;
        if (cg_s(s, "id") && uf_strmap_put(&A.by_id, cg_s(s, "id"), A.n, NULL) < 0) cg_oom(c);
        A.n++;
    }
    const cJSON *agent = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(c->prov, "workflow"), "metadata"), "agent");
    if (agent) A.agent = cg_person(c, agent);
    run_ids(&A);
    run_and_engine(&A);
    for (size_t i = 0; i < A.n && !c->rc; i++) stage(&A, A.stages[i]);
    close_runs(&A);
    if (!c->rc) traces(&A);
    free(A.agent);
    free(A.stages);
    uf_strmap_free(&A.by_id);
}
