/* engine/provenance.c: builds and writes provenance.json (see provenance.h). */
#include "engine/provenance.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/publish.h"

static void cpu_model(char *out, size_t n) {
    snprintf(out, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) != 0 && strncmp(line, "Model", 5) != 0) continue;
        char *colon = strchr(line, ':');
        if (!colon) continue;
        colon++;
        while (*colon == ' ' || *colon == '\t') colon++;
        colon[strcspn(colon, "\r\n")] = '\0';
        snprintf(out, n, "%s", colon);
        break;
    }
    fclose(f);
}

cJSON *uf_provenance_host(void) {
    cJSON *h = cJSON_CreateObject();
    char host[256] = "unknown", cpu[256], os[600] = "unknown";
    gethostname(host, sizeof host - 1);
    host[sizeof host - 1] = '\0';
    struct utsname u;
    if (uname(&u) == 0) snprintf(os, sizeof os, "%s %s %s", u.sysname, u.release, u.machine);
    cpu_model(cpu, sizeof cpu);
    cJSON_AddStringToObject(h, "hostname", host);
    cJSON_AddStringToObject(h, "os", os);
    cJSON_AddStringToObject(h, "cpu", cpu);
    cJSON_AddNumberToObject(h, "cores", (double)sysconf(_SC_NPROCESSORS_ONLN));
    return h;
}

static void add_hash(cJSON *o, const char *name, const uf_hash *h) {
    char hex[65];
    uf_hash_hex(h, hex);
    cJSON_AddStringToObject(o, name, hex);
}

static const char *cache_word(uf_outcome o) {
    switch (o) {
    case UF_OUT_CACHED: return "hit";
    case UF_OUT_RAN: return "miss";
    case UF_OUT_FAILED: return "failed";
    case UF_OUT_SKIPPED: return "skipped";
    default: return "not run";
    }
}

static cJSON *stage_json(const uf_workflow *wf, const uf_wf_stage *st, const uf_stage_result *r) {
    cJSON *s = cJSON_CreateObject();
    cJSON_AddStringToObject(s, "id", st->id);
    cJSON_AddStringToObject(s, "stage", st->def->name);
    cJSON_AddNumberToObject(s, "version", st->def->version);
    if (r->key_known) add_hash(s, "key", &r->key);
    else cJSON_AddNullToObject(s, "key");
    cJSON_AddStringToObject(s, "cache", cache_word(r->outcome));
    cJSON_AddStringToObject(s, "reason", r->outcome == UF_OUT_CACHED ? "" : r->reason);
    cJSON_AddStringToObject(s, "failure", r->failure);
    cJSON_AddItemToObject(s, "params", cJSON_Duplicate(st->params, 1));
    cJSON *files = cJSON_AddObjectToObject(s, "input_files");
    for (size_t i = 0; i < st->n_file_params; i++) {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(st->params, st->file_params[i]);
        if (!cJSON_IsString(p)) continue;
        cJSON *f = cJSON_AddObjectToObject(files, st->file_params[i]);
        cJSON_AddStringToObject(f, "path", p->valuestring);
        if (r->key_known) add_hash(f, "sha256", &r->file_hashes[i]);
    }
    cJSON *ins = cJSON_AddObjectToObject(s, "inputs");
    for (size_t i = 0; i < st->n_inputs; i++) {
        cJSON *in = cJSON_AddObjectToObject(ins, st->inputs[i].port);
        char from[512];
        snprintf(from, sizeof from, "%s.%s", st->inputs[i].from_stage, st->inputs[i].from_port);
        cJSON_AddStringToObject(in, "from", from);
        if (r->key_known) add_hash(in, "sha256", &r->in_hashes[i]);
    }
    cJSON *outs = cJSON_AddObjectToObject(s, "outputs");
    for (size_t k = 0; k < r->n_outputs; k++) {
        if (!r->out_present[k]) continue;
        cJSON *o = cJSON_AddObjectToObject(outs, st->def->outputs[k].name);
        add_hash(o, "sha256", &r->out_hashes[k]);
        /* every published copy, as absolute paths (empty when not published) */
        cJSON *pub = cJSON_AddArrayToObject(o, "published");
        for (const char *p = r->published[k]; p && *p;) {
            const char *nl = strchr(p, '\n');
            size_t len = nl ? (size_t)(nl - p) : strlen(p);
            char full[PATH_MAX + 512];
            snprintf(full, sizeof full, "%s/%.*s", wf->results_dir, (int)len, p);
            cJSON_AddItemToArray(pub, cJSON_CreateString(full));
            p = nl ? nl + 1 : p + len;
        }
    }
    int computed = r->outcome == UF_OUT_CACHED || r->outcome == UF_OUT_RAN || r->outcome == UF_OUT_FAILED;
    if (computed && r->start[0]) cJSON_AddStringToObject(s, "start", r->start);
    else cJSON_AddNullToObject(s, "start");
    cJSON_AddNumberToObject(s, "wall_s", computed ? r->wall_s : 0);
    cJSON_AddNumberToObject(s, "cpu_s", computed ? r->cpu_s : 0);
    cJSON_AddNumberToObject(s, "peak_rss_kb", computed ? (double)r->peak_rss_kb : 0);
    cJSON_AddItemToObject(s, "metrics", r->metrics ? cJSON_Duplicate(r->metrics, 1) : cJSON_CreateObject());
    cJSON_AddItemToObject(s, "warnings", r->warnings ? cJSON_Duplicate(r->warnings, 1) : cJSON_CreateArray());
    return s;
}

cJSON *uf_provenance_build(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info) {
    cJSON *p = cJSON_CreateObject();
    if (!p) return NULL;
    cJSON_AddStringToObject(p, "format", "unwrapflow-provenance/1");
    cJSON *eng = cJSON_AddObjectToObject(p, "engine");
    cJSON_AddStringToObject(eng, "name", "unwrapflow");
    cJSON_AddStringToObject(eng, "version", uf_engine_version());
    cJSON_AddStringToObject(eng, "commit", uf_engine_commit());
    cJSON_AddItemToObject(p, "libraries", uf_versions_json(info->libs));
    cJSON_AddItemToObject(p, "host", uf_provenance_host());
    cJSON *argv = cJSON_AddArrayToObject(p, "command_line");
    for (int i = 0; i < info->argc; i++) cJSON_AddItemToArray(argv, cJSON_CreateString(info->argv[i]));
    char cwd[PATH_MAX];
    cJSON_AddStringToObject(p, "cwd", getcwd(cwd, sizeof cwd) ? cwd : "");
    cJSON_AddStringToObject(p, "started", info->started ? info->started : "");
    cJSON_AddStringToObject(p, "finished", info->finished ? info->finished : "");
    cJSON_AddStringToObject(p, "status", info->status ? info->status : "");
    cJSON *w = cJSON_AddObjectToObject(p, "workflow");
    cJSON_AddStringToObject(w, "name", wf->name ? wf->name : "");
    cJSON_AddStringToObject(w, "description", wf->description ? wf->description : "");
    cJSON_AddStringToObject(w, "path", wf->path);
    cJSON *files = cJSON_AddArrayToObject(w, "files");
    for (size_t i = 0; i < wf->n_files; i++) {
        cJSON *f = cJSON_CreateObject();
        cJSON_AddStringToObject(f, "path", wf->files[i].path);
        uf_hash h;
        memcpy(h.b, wf->files[i].sha256, sizeof h.b);
        add_hash(f, "sha256", &h);
        cJSON_AddItemToArray(files, f);
    }
    cJSON_AddItemToObject(w, "vars", wf->vars ? cJSON_Duplicate(wf->vars, 1) : cJSON_CreateObject());
    cJSON *ov = cJSON_AddArrayToObject(w, "overrides");
    for (size_t i = 0; i < wf->n_overrides; i++) cJSON_AddItemToArray(ov, cJSON_CreateString(wf->overrides[i]));
    cJSON_AddStringToObject(w, "results", wf->results_dir);
    cJSON_AddStringToObject(w, "cache", info->cache_dir ? info->cache_dir : "");
    cJSON *stages = cJSON_AddArrayToObject(p, "stages");
    for (size_t k = 0; k < wf->n_stages; k++) {
        size_t i = wf->order[k];
        if (!res[i].needed) continue;
        cJSON_AddItemToArray(stages, stage_json(wf, &wf->stages[i], &res[i]));
    }
    return p;
}

int uf_provenance_write(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info,
                        uf_error *err) {
    cJSON *p = uf_provenance_build(wf, res, info);
    char *text = p ? cJSON_Print(p) : NULL;
    cJSON_Delete(p);
    if (!text) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the provenance");
    size_t n = strlen(text);
    text[n] = '\0';
    char *withnl = realloc(text, n + 2);
    if (!withnl) { free(text); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the provenance"); }
    withnl[n] = '\n';
    withnl[n + 1] = '\0';
    int rc = uf_publish_bytes(wf->results_dir, "provenance.json", withnl, n + 1, err);
    free(withnl);
    return rc;
}
