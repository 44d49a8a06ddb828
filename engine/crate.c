/* engine/crate.c: the crate's prospective part — descriptor, root, profiles, people, the
 * workflow and its parameters, the engine, the stage functions and the steps — and the
 * build's entry points (see crate.h; the actions are in engine/crate_actions.c). */
#include "engine/crate.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <cjson/cJSON.h>

#include "engine/crate_internal.h"
#include "engine/fs.h"
#include "engine/publish.h"

const char *cg_s(const cJSON *o, const char *key) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* ---- descriptor, root, profiles ---- */

static const struct { const char *id, *name, *version; } kSpec = {"https://w3id.org/ro/crate/1.1", "RO-Crate", "1.1"};
static const struct {
    const char *id, *name, *version;
} kBioschemas = {"https://bioschemas.org/profiles/ComputationalWorkflow/1.0-RELEASE",
                 "Bioschemas ComputationalWorkflow profile", "1.0-RELEASE"};
/* The home pages of the libraries the provenance names (a name not here gets none). */
static const struct {
    const char *name, *url;
} kLibraryUrls[] = {
    {"BLAS", "https://www.netlib.org/blas/"},
    {"CGAL", "https://www.cgal.org/"},
    {"CHOLMOD", "https://github.com/DrTimothyAldenDavis/SuiteSparse"},
    {"GMP", "https://gmplib.org/"},
    {"HDF5", "https://www.hdfgroup.org/solutions/hdf5/"},
    {"LAPACK", "https://www.netlib.org/lapack/"},
    {"METIS", "https://github.com/KarypisLab/METIS"},
    {"MPFR", "https://www.mpfr.org/"},
    {"OpenBLAS", "https://www.openblas.net/"},
    {"OpenMP", "https://www.openmp.org/"},
    {"OpenSSL", "https://www.openssl.org/"},
    {"SuiteSparse", "https://github.com/DrTimothyAldenDavis/SuiteSparse"},
    {"cJSON", "https://github.com/DaveGamble/cJSON"},
    {"cairo", "https://www.cairographics.org/"},
    {"gcc", "https://gcc.gnu.org/"},
    {"libpng", "http://www.libpng.org/pub/png/libpng.html"},
    {"libtiff", "https://libtiff.gitlab.io/libtiff/"},
    {"libyaml", "https://pyyaml.org/wiki/LibYAML"},
    {"libzip", "https://libzip.org/"},
    {"matio", "https://github.com/tbeu/matio"},
    {"zlib", "https://zlib.net/"},
};
static const struct { const char *id, *name, *version; } kProfiles[] = {
    {"https://w3id.org/ro/wfrun/process/0.5", "Process Run Crate", "0.5"},
    {"https://w3id.org/ro/wfrun/workflow/0.5", "Workflow Run Crate", "0.5"},
    {"https://w3id.org/ro/wfrun/provenance/0.5", "Provenance Run Crate", "0.5"},
    {"https://w3id.org/workflowhub/workflow-ro-crate/1.0", "Workflow RO-Crate", "1.0"},
};

static void descriptor_and_root(crate_ctx *c, const cJSON *wf) {
    cJSON *d = cg_entity(c, "ro-crate-metadata.json", "CreativeWork", NULL);
    cg_ref(c, d, "about", "./");
    cg_refs(c, d, "conformsTo", "https://w3id.org/ro/crate/1.1", 1);
    cg_refs(c, d, "conformsTo", "https://w3id.org/workflowhub/workflow-ro-crate/1.0", 1);
    cJSON *r = c->root = cg_entity(c, "./", "Dataset", NULL);
    const char *name = cg_s(wf, "name"), *desc = cg_s(wf, "description");
    cg_str(c, r, "name", name && name[0] ? name : "unwrapflow results");
    char text[600];
    if (desc && desc[0]) snprintf(text, sizeof text, "%s", desc);
    else snprintf(text, sizeof text, "Results of the unwrapflow workflow '%s'", name ? name : "");
    cg_str(c, r, "description", text);
    const char *when = cg_s(c->prov, "finished");
    if (!when || !when[0]) when = cg_s(c->prov, "started");
    if (when && when[0]) cg_str(c, r, "datePublished", when);
    for (size_t i = 0; i < sizeof kProfiles / sizeof kProfiles[0]; i++) cg_refs(c, r, "conformsTo", kProfiles[i].id, 1);
    cJSON *spec = cg_entity(c, kSpec.id, "CreativeWork", NULL);
    cg_str(c, spec, "name", kSpec.name);
    cg_str(c, spec, "version", kSpec.version);
    for (size_t i = 0; i < sizeof kProfiles / sizeof kProfiles[0]; i++) {
        cJSON *p = cg_entity(c, kProfiles[i].id, "CreativeWork", NULL);
        cg_str(c, p, "name", kProfiles[i].name);
        cg_str(c, p, "version", kProfiles[i].version);
    }
}

/* ---- people and the licence, from the workflow's metadata block ---- */

char *cg_person(crate_ctx *c, const cJSON *p) {
    const char *name = cg_s(p, "name"), *orcid = cg_s(p, "orcid"), *aff = cg_s(p, "affiliation"), *mail = cg_s(p, "email");
    char *enc = cg_uri_path(name ? name : ""), *id = enc ? malloc(strlen(enc) + 40) : NULL;
    if (!id) { free(enc); cg_oom(c); return NULL; }
    if (orcid) sprintf(id, "https://orcid.org/%s", orcid);
    else sprintf(id, "#person/%s", enc);
    int made;
    cJSON *e = cg_entity(c, id, "Person", &made);
    if (made) {
        cg_str(c, e, "name", name ? name : "");
        if (mail) cg_str(c, e, "email", mail);
        if (aff) {
            char *ae = cg_uri_path(aff), *aid = ae ? malloc(strlen(ae) + 16) : NULL;
            if (aid) {
                sprintf(aid, "#organization/%s", ae);
                cJSON *o = cg_entity(c, aid, "Organization", NULL);
                cg_str(c, o, "name", aff);
                cg_ref(c, e, "affiliation", aid);
            } else cg_oom(c);
            free(ae), free(aid);
        }
    }
    free(enc);
    return id;
}

/* license, authors, keywords, url, version of the metadata on the root and the workflow. */
static void metadata(crate_ctx *c, const cJSON *md, cJSON *wfe) {
    const char *lic = cg_s(md, "license");
    if (lic) {
        char id[1200];
        int url = strncmp(lic, "http://", 7) == 0 || strncmp(lic, "https://", 8) == 0;
        snprintf(id, sizeof id, url ? "%s" : "https://spdx.org/licenses/%s", lic);
        cJSON *l = cg_entity(c, id, "CreativeWork", NULL);
        cg_str(c, l, "name", lic);
        if (!url) cg_str(c, l, "identifier", lic);
        cg_ref(c, c->root, "license", id);
        cg_ref(c, wfe, "license", id);
        c->out->has_license = 1;
    }
    const cJSON *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(md, "authors")) {
        char *id = cg_person(c, p);
        if (!id) continue;
        cg_refs(c, c->root, "author", id, 0);
        cg_refs(c, wfe, "author", id, 0);
        cg_refs(c, wfe, "creator", id, 0);
        free(id);
    }
    const cJSON *kw = cJSON_GetObjectItemCaseSensitive(md, "keywords");
    if (cJSON_IsArray(kw) && kw->child) {
        cg_value(c, c->root, "keywords", kw);
        cg_value(c, wfe, "keywords", kw);
    }
    if (cg_s(md, "url")) cg_str(c, wfe, "url", cg_s(md, "url"));
    if (cg_s(md, "version")) cg_str(c, wfe, "version", cg_s(md, "version"));
    if (cg_s(md, "date_created")) cg_str(c, wfe, "dateCreated", cg_s(md, "date_created"));
    const cJSON *pub = cJSON_GetObjectItemCaseSensitive(md, "publisher");
    char *pid = pub ? cg_person(c, pub) : NULL;
    if (pid) cg_ref(c, wfe, "sdPublisher", pid);
    /* Bioschemas ComputationalWorkflow 1.0-RELEASE: its minimum properties, all known (the
     * workflow always has name, input, output and programmingLanguage) */
    if (lic && cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(md, "authors")) > 0 && cg_s(md, "url") &&
        cg_s(md, "version") && cg_s(md, "date_created") && pid) {
        cg_refs(c, wfe, "conformsTo", kBioschemas.id, 1);
        cJSON *prof = cg_entity(c, kBioschemas.id, "CreativeWork", NULL);
        cg_str(c, prof, "name", kBioschemas.name);
        cg_str(c, prof, "version", kBioschemas.version);
    }
    free(pid);
}

/* ---- the workflow file ---- */

/* packed: the deepest folder holding every workflow file, so that each is stored at its
 * path relative to it and `extends:` paths still resolve inside the crate */
static void common_folder(crate_ctx *c, const cJSON *files) {
    c->common_dir[0] = '\0';
    const cJSON *f;
    cJSON_ArrayForEach(f, files) {
        const char *p = cg_s(f, "path");
        if (!p) continue;
        if (!c->common_dir[0]) {
            snprintf(c->common_dir, sizeof c->common_dir, "%s", p);
            char *s = strrchr(c->common_dir, '/');
            if (s) *s = '\0';
            continue;
        }
        size_t n = strlen(c->common_dir);
        while (n && !(strncmp(p, c->common_dir, n) == 0 && p[n] == '/')) {
            char *s = strrchr(c->common_dir, '/');
            n = s ? (size_t)(s - c->common_dir) : 0;
            c->common_dir[n] = '\0';
        }
    }
}

static const char *rel_to_common(const crate_ctx *c, const char *path) {
    size_t n = strlen(c->common_dir);
    return strncmp(path, c->common_dir, n) == 0 && path[n] == '/' ? path + n + 1 : strrchr(path, '/') + 1;
}

static cJSON *workflow(crate_ctx *c, const cJSON *wf) {
    const cJSON *files = cJSON_GetObjectItemCaseSensitive(wf, "files"), *f;
    common_folder(c, files);
    cJSON *main = NULL;
    cJSON_ArrayForEach(f, files) {
        const char *p = cg_s(f, "path");
        if (!p || p[0] != '/') continue;
        cJSON *e = cg_outside_file(c, p, cg_s(f, "sha256"), "workflow", rel_to_common(c, p));
        if (!e) return NULL;
        if (!main) main = e;
        else cg_refs(c, main, "isBasedOn", cg_id(e), 0);
    }
    if (!main) {
        cg_fail(c, UF_ERR(c->err, UF_EINVAL, NULL, "provenance.json names no workflow file"));
        return NULL;
    }
    static const char *const kTypes[] = {"File", "SoftwareSourceCode", "ComputationalWorkflow", "HowTo"};
    cg_types(c, main, kTypes, 4);
    const char *name = cg_s(wf, "name"), *desc = cg_s(wf, "description");
    cg_str(c, main, "name", name ? name : "");
    if (desc && desc[0]) cg_str(c, main, "description", desc);
    cg_ref(c, main, "programmingLanguage", "#unwrapflow-workflow");
    cJSON *lang = cg_entity(c, "#unwrapflow-workflow", "ComputerLanguage", NULL);
    cg_str(c, lang, "name", "unwrapflow workflow");
    cg_str(c, lang, "description", "YAML file listing stages named after u-Unwrap3D's functions, with their parameters "
                                   "and connections (unwrapflow's docs/workflow-format.md)");
    cg_ref(c, c->root, "mainEntity", cg_id(main));
    return main;
}

/* schema.org type of a JSON value, for additionalType */
static const char *value_type(const cJSON *v) {
    if (cJSON_IsBool(v)) return "Boolean";
    if (cJSON_IsNumber(v)) return v->valuedouble == (double)(long long)v->valuedouble ? "Integer" : "Float";
    if (cJSON_IsString(v)) return "Text";
    if (cJSON_IsArray(v) && v->child && !cJSON_IsArray(v->child) && !cJSON_IsObject(v->child)) return value_type(v->child);
    return "DataType";
}

static cJSON *formal(crate_ctx *c, const char *id, const char *name, const char *type) {
    int made;
    cJSON *p = cg_entity(c, id, "FormalParameter", &made);
    if (made) {
        cg_str(c, p, "name", name);
        cg_str(c, p, "additionalType", type);
    }
    return p;
}

/* The workflow's vars (FormalParameter #var/<name>). */
static void var_params(crate_ctx *c, cJSON *wfe, const cJSON *vars) {
    const cJSON *v;
    cJSON_ArrayForEach(v, vars) {
        char id[512];
        snprintf(id, sizeof id, "#var/%s", v->string);
        cJSON *p = formal(c, id, v->string, value_type(v));
        if (cJSON_IsArray(v)) cg_str(c, p, "multipleValues", "True");
        cg_str(c, p, "description", "a var of the workflow file (`vars:`; `--var` on the command line)");
        cg_refs(c, wfe, "input", id, 0);
    }
}

/* ---- the stage functions ---- */

/* schema property → additionalType */
static const char *schema_type(const cJSON *prop, int *multi) {
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(prop, "type");
    const char *fmt = cg_s(prop, "format");
    *multi = 0;
    if (cJSON_IsArray(t)) { /* ["number", "null"]: the first that is not null */
        const cJSON *x;
        cJSON_ArrayForEach(x, t) if (cJSON_IsString(x) && strcmp(x->valuestring, "null") != 0) { t = x; break; }
    }
    const char *s = cJSON_IsString(t) ? t->valuestring : "";
    if (!strcmp(s, "array")) {
        int inner;
        *multi = 1;
        return schema_type(cJSON_GetObjectItemCaseSensitive(prop, "items"), &inner);
    }
    if (!strcmp(s, "integer")) return "Integer";
    if (!strcmp(s, "number")) return "Float";
    if (!strcmp(s, "boolean")) return "Boolean";
    if (!strcmp(s, "string")) return fmt && !strcmp(fmt, "input-file") ? "File" : "Text";
    return "DataType";
}

static void port_params(crate_ctx *c, cJSON *tool, const char *tid, const char *dir, const uf_port *ports) {
    for (size_t i = 0; ports && ports[i].name; i++) {
        char id[600];
        snprintf(id, sizeof id, "%s/%s/%s", tid, dir, ports[i].name);
        cJSON *p = formal(c, id, ports[i].name, "File");
        char text[400];
        snprintf(text, sizeof text, "%s%s (a %s)", ports[i].flags & UF_PORT_OPTIONAL ? "optional: " : "",
                 ports[i].summary ? ports[i].summary : ports[i].name, ports[i].type);
        cg_str(c, p, "description", text);
        if (dir[0] == 'i') cg_str(c, p, "valueRequired", ports[i].flags & UF_PORT_OPTIONAL ? "False" : "True");
        cg_refs(c, tool, dir[0] == 'i' ? "input" : "output", id, 0);
    }
}

static void schema_params(crate_ctx *c, cJSON *tool, const char *tid, const char *schema_text, const cJSON *params) {
    cJSON *s = schema_text ? cJSON_Parse(schema_text) : NULL;
    const cJSON *props = cJSON_GetObjectItemCaseSensitive(s, "properties"), *req = cJSON_GetObjectItemCaseSensitive(s, "required");
    const cJSON *pr, *list = props ? props : params;
    cJSON_ArrayForEach(pr, list) {
        char id[600];
        snprintf(id, sizeof id, "%s/param/%s", tid, pr->string);
        int multi = 0;
        cJSON *p = formal(c, id, pr->string, props ? schema_type(pr, &multi) : value_type(pr));
        if (multi || (!props && cJSON_IsArray(pr))) cg_str(c, p, "multipleValues", "True");
        if (props) {
            const char *d = cg_s(pr, "description");
            if (d) cg_str(c, p, "description", d);
            const cJSON *def = cJSON_GetObjectItemCaseSensitive(pr, "default");
            char *dt = def && !cJSON_IsNull(def) ? (cJSON_IsString(def) ? strdup(def->valuestring) : cJSON_PrintUnformatted(def)) : NULL;
            if (dt) cg_str(c, p, "defaultValue", dt);
            free(dt);
            int required = 0;
            const cJSON *r;
            cJSON_ArrayForEach(r, req) required |= cJSON_IsString(r) && !strcmp(r->valuestring, pr->string);
            cg_str(c, p, "valueRequired", required ? "True" : "False");
        }
        cg_refs(c, tool, "input", id, 0);
    }
    cJSON_Delete(s);
}

/* The tool of stage s (#tool/<stage function>), made on first use. */
static void tool(crate_ctx *c, const cJSON *s, cJSON *wfe) {
    const char *fn = cg_s(s, "stage");
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(s, "version");
    char tid[300], v[32];
    snprintf(tid, sizeof tid, "#tool/%s", fn ? fn : "unknown");
    int made;
    cJSON *t = cg_entity(c, tid, "SoftwareApplication", &made);
    if (!made) return;
    cg_str(c, t, "name", fn ? fn : "unknown");
    snprintf(v, sizeof v, "%d", cJSON_IsNumber(ver) ? (int)ver->valuedouble : 0);
    cg_str(c, t, "softwareVersion", v);
    cg_ref(c, t, "isPartOf", "#unwrapflow");
    const char *home = cg_s(cJSON_GetObjectItemCaseSensitive(c->prov, "engine"), "url");
    if (home) cg_str(c, t, "url", home); /* a stage is documented where unwrapflow is */
    const uf_stage *def = c->o->reg && fn ? uf_registry_stage(c->o->reg, fn) : NULL;
    char text[600];
    snprintf(text, sizeof text, "%s%sa stage of unwrapflow (version %s of the stage)", def && def->summary ? def->summary : "",
             def && def->summary ? "; " : "", v);
    cg_str(c, t, "description", text);
    if (def) port_params(c, t, tid, "in", def->inputs);
    schema_params(c, t, tid, def ? uf_registry_schema(c->o->reg, fn) : NULL, cJSON_GetObjectItemCaseSensitive(s, "params"));
    if (def) port_params(c, t, tid, "out", def->outputs);
    else {
        const cJSON *o;
        cJSON_ArrayForEach(o, cJSON_GetObjectItemCaseSensitive(s, "outputs")) {
            char id[600];
            snprintf(id, sizeof id, "%s/out/%s", tid, o->string);
            formal(c, id, o->string, "File");
            cg_refs(c, t, "output", id, 0);
        }
    }
    cg_refs(c, wfe, "hasPart", tid, 0);
}

static void engine(crate_ctx *c) {
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(c->prov, "engine"), *libs = cJSON_GetObjectItemCaseSensitive(c->prov, "libraries");
    cJSON *u = cg_entity(c, "#unwrapflow", "SoftwareApplication", NULL);
    cg_str(c, u, "name", "unwrapflow");
    const char *v = cg_s(e, "version"), *commit = cg_s(e, "commit");
    if (v) cg_str(c, u, "softwareVersion", v);
    char text[400];
    snprintf(text, sizeof text, "the workflow engine that ran the u-Unwrap3D pipeline (git commit %s)", commit ? commit : "unknown");
    cg_str(c, u, "description", text);
    if (cg_s(e, "url")) cg_str(c, u, "url", cg_s(e, "url")); /* the build's home page, if it names one */
    const cJSON *l;
    cJSON_ArrayForEach(l, libs) {
        char id[300];
        snprintf(id, sizeof id, "#library/%s", l->string);
        cJSON *le = cg_entity(c, id, "SoftwareApplication", NULL);
        cg_str(c, le, "name", l->string);
        if (cJSON_IsString(l)) cg_str(c, le, "softwareVersion", l->valuestring);
        for (size_t i = 0; i < sizeof kLibraryUrls / sizeof kLibraryUrls[0]; i++)
            if (!strcasecmp(l->string, kLibraryUrls[i].name)) cg_str(c, le, "url", kLibraryUrls[i].url);
        if (!strcmp(l->string, "compiler") && cJSON_IsString(l)) /* "GCC 12.2.0" or "Clang 14.0.6 ..." */
            cg_str(c, le, "url", !strncmp(l->valuestring, "Clang", 5) ? "https://clang.llvm.org/" : "https://gcc.gnu.org/");
        cg_refs(c, u, "softwareRequirements", id, 0);
    }
}

/* Steps: #step/<id>, positions in the provenance's (topological) order, the connections of
 * their inputs. */
static void steps(crate_ctx *c, const cJSON *stages, cJSON *wfe) {
    const cJSON *s;
    int pos = 0;
    size_t n = (size_t)cJSON_GetArraySize(stages), k = 0, at;
    const cJSON **list = calloc(n ? n : 1, sizeof *list);
    uf_strmap by_id;
    if (!list || uf_strmap_init(&by_id, n) != 0) { free(list); cg_oom(c); return; }
    cJSON_ArrayForEach(s, stages) {
        if (cg_s(s, "id") && uf_strmap_put(&by_id, cg_s(s, "id"), k, NULL) < 0) cg_oom(c);
        list[k++] = s;
    }
    cJSON_ArrayForEach(s, stages) {
        const char *id = cg_s(s, "id"), *fn = cg_s(s, "stage");
        if (!id || !fn) continue;
        tool(c, s, wfe);
        char sid[300], tid[300];
        snprintf(sid, sizeof sid, "#step/%s", id);
        snprintf(tid, sizeof tid, "#tool/%s", fn);
        cJSON *st = cg_entity(c, sid, "HowToStep", NULL);
        cg_str(c, st, "name", id);
        if (st && !cJSON_AddNumberToObject(st, "position", pos)) cg_oom(c);
        pos++;
        cg_ref(c, st, "workExample", tid);
        cg_refs(c, wfe, "step", sid, 1); /* stage ids are unique */
        const cJSON *in;
        cJSON_ArrayForEach(in, cJSON_GetObjectItemCaseSensitive(s, "inputs")) {
            const char *from = cg_s(in, "from"), *dot = from ? strchr(from, '.') : NULL;
            char uid[256];
            snprintf(uid, sizeof uid, "%.*s", dot ? (int)(dot - from) : 0, dot ? from : "");
            const cJSON *up = dot && uf_strmap_get(&by_id, uid, &at) ? list[at] : NULL;
            if (!up || !cg_s(up, "stage")) continue;
            char cid[700], src[700], dst[700];
            snprintf(cid, sizeof cid, "#connection/%s/%s", id, in->string);
            snprintf(src, sizeof src, "#tool/%s/out/%s", cg_s(up, "stage"), dot + 1);
            snprintf(dst, sizeof dst, "#tool/%s/in/%s", fn, in->string);
            cJSON *pc = cg_entity(c, cid, "ParameterConnection", NULL);
            cg_ref(c, pc, "sourceParameter", src);
            cg_ref(c, pc, "targetParameter", dst);
            cg_refs(c, st, "connection", cid, 0);
        }
    }
    uf_strmap_free(&by_id);
    free(list);
}

/* ---- the build ---- */

int uf_crate_build(const cJSON *prov, const uf_crate_opts *o, uf_crate *out, uf_error *err) {
    memset(out, 0, sizeof *out);
    crate_ctx c = {.prov = prov, .o = o, .out = out, .err = err};
    const cJSON *wf = cJSON_GetObjectItemCaseSensitive(prov, "workflow");
    c.prov_results = cg_s(wf, "results") ? cg_s(wf, "results") : "";
    if (!cJSON_IsObject(wf) || !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(prov, "stages")))
        return UF_ERR(err, UF_EINVAL, NULL, "provenance.json has no workflow or no stages");
    if (!(c.graph = cJSON_CreateArray()) || !(c.copies = cJSON_CreateObject()) || uf_strmap_init(&c.ids, 1024) != 0) {
        cJSON_Delete(c.graph);
        cJSON_Delete(c.copies);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory building the crate");
    }
    descriptor_and_root(&c, wf);
    cJSON *wfe = workflow(&c, wf);
    if (wfe) {
        metadata(&c, cJSON_GetObjectItemCaseSensitive(wf, "metadata"), wfe);
        var_params(&c, wfe, cJSON_GetObjectItemCaseSensitive(wf, "vars"));
        engine(&c);
        steps(&c, cJSON_GetObjectItemCaseSensitive(prov, "stages"), wfe);
        cg_actions(&c, wfe);
    }
    if (!c.rc && o->packed && o->readme) {
        cJSON *r = cg_memory_file(&c, "README.md", o->readme, strlen(o->readme));
        if (r) cg_ref(&c, r, "about", "./");
    }
    cJSON *doc = c.rc ? NULL : cJSON_CreateObject(), *ctx = doc ? cJSON_AddArrayToObject(doc, "@context") : NULL;
    if (ctx) {
        cJSON_AddItemToArray(ctx, cJSON_CreateString("https://w3id.org/ro/crate/1.1/context"));
        cJSON_AddItemToArray(ctx, cJSON_CreateString("https://w3id.org/ro/terms/workflow-run/context"));
        cJSON_AddItemToObject(doc, "@graph", c.graph);
        c.graph = NULL;
    }
    char *text = ctx ? cJSON_Print(doc) : NULL;
    if (!c.rc && text) { /* with the final newline */
        size_t n = strlen(text);
        if ((out->json = malloc(n + 2))) memcpy(out->json, text, n), memcpy(out->json + n, "\n", 2);
    }
    free(text);
    if (!c.rc && !out->json) cg_oom(&c);
    cJSON_Delete(doc);
    cJSON_Delete(c.graph);
    cJSON_Delete(c.copies);
    free(c.ents);
    uf_strmap_free(&c.ids);
    if (c.rc) uf_crate_free(out);
    return c.rc;
}

void uf_crate_free(uf_crate *c) {
    if (!c) return;
    free(c->json);
    for (size_t i = 0; i < c->n_hashed; i++) free(c->hashed[i]);
    free(c->hashed), free(c->hashed_h);
    for (size_t i = 0; i < c->n_members; i++) free(c->members[i].rel), free(c->members[i].src);
    free(c->members);
    memset(c, 0, sizeof *c);
}

cJSON *uf_crate_read_provenance(const char *results_dir, uf_error *err) {
    char path[PATH_MAX];
    if (uf_fs_join_buf(path, sizeof path, results_dir, "provenance.json") != 0) {
        UF_ERR(err, UF_EINVAL, NULL, "results folder path too long: '%s'", results_dir);
        return NULL;
    }
    int enoent = 0;
    size_t n = 0;
    char *text = uf_fs_read_all(path, &n, &enoent, err);
    if (!text) {
        if (enoent) {
            uf_error_clear(err);
            UF_ERR(err, UF_EINVAL, NULL, "'%s' has no provenance.json: not a results folder of unwrapflow", results_dir);
        }
        return NULL;
    }
    cJSON *doc = cJSON_ParseWithLength(text, n);
    free(text);
    const char *fmt = doc ? cg_s(doc, "format") : NULL;
    if (!fmt || strcmp(fmt, "unwrapflow-provenance/1") != 0) {
        cJSON_Delete(doc);
        UF_ERR(err, UF_EINVAL, NULL, "'%s' is not an unwrapflow provenance record (unwrapflow-provenance/1)", path);
        return NULL;
    }
    return doc;
}
