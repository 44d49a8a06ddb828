/* engine/crate_graph.c: the crate's @graph and its file entities (see crate_internal.h). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "engine/crate_internal.h"
#include "engine/fs.h"

/* ---- the graph ---- */

int cg_oom(crate_ctx *c) {
    if (!c->rc) c->rc = UF_ERR(c->err, UF_ENOMEM, NULL, "out of memory building the crate");
    return c->rc;
}

int cg_fail(crate_ctx *c, int rc) {
    if (!c->rc) c->rc = rc;
    return c->rc;
}

cJSON *cg_find(crate_ctx *c, const char *id) {
    size_t i;
    return uf_strmap_get(&c->ids, id, &i) ? c->ents[i] : NULL;
}

cJSON *cg_entity(crate_ctx *c, const char *id, const char *type, int *created) {
    if (created) *created = 0;
    cJSON *e = cg_find(c, id);
    if (e || c->rc) return e;
    if (c->n == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 256;
        cJSON **ne = realloc(c->ents, cap * sizeof *ne);
        if (!ne) { cg_oom(c); return NULL; }
        c->ents = ne, c->cap = cap;
    }
    e = cJSON_CreateObject();
    cJSON *idv = e ? cJSON_AddStringToObject(e, "@id", id) : NULL;
    if (!idv || (type && !cJSON_AddStringToObject(e, "@type", type)) || !cJSON_AddItemToArray(c->graph, e)) {
        cJSON_Delete(e);
        cg_oom(c);
        return NULL;
    }
    c->ents[c->n] = e;
    if (uf_strmap_put(&c->ids, idv->valuestring, c->n, NULL) < 0) { cg_oom(c); return NULL; }
    c->n++;
    if (created) *created = 1;
    return e;
}

const char *cg_id(const cJSON *e) {
    const cJSON *id = e ? cJSON_GetObjectItemCaseSensitive(e, "@id") : NULL;
    return cJSON_IsString(id) ? id->valuestring : "";
}

static void put(crate_ctx *c, cJSON *e, const char *key, cJSON *v) {
    if (!e) { cJSON_Delete(v); return; } /* out of memory already (c->rc says so) */
    if (!v) { cg_oom(c); return; }
    if (cJSON_GetObjectItemCaseSensitive(e, key)) cJSON_ReplaceItemInObjectCaseSensitive(e, key, v);
    else if (!cJSON_AddItemToObject(e, key, v)) { cJSON_Delete(v); cg_oom(c); }
}

void cg_types(crate_ctx *c, cJSON *e, const char *const *types, size_t n) {
    cJSON *a = cJSON_CreateArray();
    for (size_t i = 0; a && i < n; i++) cJSON_AddItemToArray(a, cJSON_CreateString(types[i]));
    put(c, e, "@type", a);
}

void cg_str(crate_ctx *c, cJSON *e, const char *key, const char *v) { put(c, e, key, cJSON_CreateString(v)); }

static cJSON *ref(const char *id) {
    cJSON *r = cJSON_CreateObject();
    if (r && !cJSON_AddStringToObject(r, "@id", id)) { cJSON_Delete(r); r = NULL; }
    return r;
}

void cg_ref(crate_ctx *c, cJSON *e, const char *key, const char *id) { put(c, e, key, ref(id)); }

void cg_refs(crate_ctx *c, cJSON *e, const char *key, const char *id, int unique) {
    if (!e) return;
    cJSON *a = cJSON_GetObjectItemCaseSensitive(e, key);
    if (!a) {
        if (!(a = cJSON_AddArrayToObject(e, key))) { cg_oom(c); return; }
    } else if (!unique) {
        for (const cJSON *r = a->child; r; r = r->next) {
            const cJSON *rid = cJSON_GetObjectItemCaseSensitive(r, "@id");
            if (cJSON_IsString(rid) && strcmp(rid->valuestring, id) == 0) return;
        }
    }
    cJSON *r = ref(id);
    if (!r || !cJSON_AddItemToArray(a, r)) { cJSON_Delete(r); cg_oom(c); }
}

void cg_value(crate_ctx *c, cJSON *e, const char *key, const cJSON *v) { put(c, e, key, cJSON_Duplicate(v, 1)); }

/* ---- text ---- */

char *cg_uri_path(const char *path) {
    static const char kKeep[] = "-._~!$&'()*+,;=:@/";
    size_t n = strlen(path);
    char *o = malloc(3 * n + 1), *q = o;
    if (!o) return NULL;
    for (const unsigned char *p = (const unsigned char *)path; *p; p++) {
        if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || strchr(kKeep, *p)) *q++ = (char)*p;
        else q += sprintf(q, "%%%02X", *p);
    }
    *q = '\0';
    return o;
}

char *cg_file_uri(const char *abs) {
    char *p = cg_uri_path(abs), *u = p ? malloc(strlen(p) + 8) : NULL;
    if (u) sprintf(u, "file://%s", p);
    free(p);
    return u;
}

const char *cg_media_type(const char *name) {
    static const struct { const char *ext, *type; } kTypes[] = {
        {"obj", "model/obj"},        {"tif", "image/tiff"},       {"tiff", "image/tiff"},
        {"png", "image/png"},        {"svg", "image/svg+xml"},    {"json", "application/json"},
        {"yaml", "application/yaml"}, {"yml", "application/yaml"}, {"html", "text/html"},
        {"txt", "text/plain"},       {"md", "text/markdown"},     {"mat", "application/x-matlab-data"},
    };
    const char *slash = strrchr(name, '/'), *dot = strrchr(slash ? slash : name, '.');
    for (size_t i = 0; dot && i < sizeof kTypes / sizeof kTypes[0]; i++)
        if (strcmp(dot + 1, kTypes[i].ext) == 0) return kTypes[i].type;
    return NULL;
}

int cg_time_plus(const char *start, double seconds, char out[40]) {
    struct tm tm = {0};
    int ms = 0;
    if (!start || sscanf(start, "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                         &tm.tm_min, &tm.tm_sec, &ms) != 7)
        return -1;
    tm.tm_year -= 1900, tm.tm_mon -= 1;
    long long t = (long long)timegm(&tm) * 1000 + ms + (long long)(seconds * 1000.0 + 0.5);
    time_t s = (time_t)(t / 1000);
    struct tm e;
    if (!gmtime_r(&s, &e)) return -1;
    char buf[128];
    snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", e.tm_year + 1900, e.tm_mon + 1, e.tm_mday, e.tm_hour,
             e.tm_min, e.tm_sec, (int)(t % 1000));
    if (strlen(buf) >= 40) return -1;
    memcpy(out, buf, strlen(buf) + 1);
    return 0;
}

/* ---- files ---- */

static int add_member(crate_ctx *c, const char *rel, const char *src, const char *data, size_t n) {
    uf_crate *o = c->out;
    if (o->n_members == c->members_cap) { /* geometric: one realloc per member was O(n^2) */
        size_t cap = c->members_cap ? 2 * c->members_cap : 64;
        uf_crate_member *nm = realloc(o->members, cap * sizeof *nm);
        if (!nm) return cg_oom(c);
        o->members = nm, c->members_cap = cap;
    }
    uf_crate_member *m = o->members + o->n_members;
    memset(m, 0, sizeof *m);
    m->rel = strdup(rel);
    m->src = src ? strdup(src) : NULL;
    m->data = data, m->n = n;
    if (!m->rel || (src && !m->src)) { free(m->rel); free(m->src); return cg_oom(c); }
    o->n_members++;
    return 0;
}

/* Notes a hashed file in out->hashed (what the crate memo checks on a no-op rerun). */
static void note_hashed(crate_ctx *c, const char *path, const uf_hash *h) {
    uf_crate *o = c->out;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (!strcmp(base, "provenance.json") || !strcmp(base, "report.html")) {
        char dir[PATH_MAX];
        if (uf_fs_join_buf(dir, sizeof dir, c->o->results_dir, base) == 0 && !strcmp(dir, path)) return;
    }
    if (o->n_hashed == o->hashed_cap) {
        size_t cap = o->hashed_cap ? 2 * o->hashed_cap : 64;
        char **np = realloc(o->hashed, cap * sizeof *np);
        if (np) o->hashed = np;
        uf_hash *nh = np ? realloc(o->hashed_h, cap * sizeof *nh) : NULL;
        if (nh) o->hashed_h = nh;
        if (!np || !nh) {
            cg_oom(c);
            return;
        }
        o->hashed_cap = cap;
    }
    if (!(o->hashed[o->n_hashed] = strdup(path))) {
        cg_oom(c);
        return;
    }
    o->hashed_h[o->n_hashed++] = *h;
}

static int hash_of(crate_ctx *c, const char *path, uf_hash *h) {
    uf_error e;
    uf_error_clear(&e);
    int rc = c->o->hash ? c->o->hash(c->o->hash_ctx, path, h, &e) : uf_hash_file(path, h, &e);
    if (rc && !c->rc) { *c->err = e; c->rc = rc; }
    if (!rc) note_hashed(c, path, h);
    return rc;
}

/* sha256 and contentSize of the file at path on entity e; 0 or an error (missing file). */
static int describe(crate_ctx *c, cJSON *e, const char *path, const char *shown, uf_hash *h) {
    struct stat sb;
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        int en = errno;
        return cg_fail(c, UF_ERR(c->err, UF_EIO, NULL, "'%s' is listed in provenance.json but %s", shown,
                                 en == ENOENT ? "is missing" : "is not a readable file"));
    }
    if (hash_of(c, path, h)) return c->rc;
    char hex[65], size[32];
    uf_hash_hex(h, hex);
    snprintf(size, sizeof size, "%lld", (long long)sb.st_size);
    cg_str(c, e, "contentSize", size);
    cg_str(c, e, "sha256", hex);
    const char *type = cg_media_type(shown);
    if (type) cg_str(c, e, "encodingFormat", type);
    return 0;
}

cJSON *cg_result_file(crate_ctx *c, const char *published) {
    size_t np = strlen(c->prov_results);
    const char *rel = published;
    if (strncmp(published, c->prov_results, np) == 0 && published[np] == '/') rel = published + np + 1;
    char *id = cg_uri_path(rel), path[PATH_MAX];
    if (!id) { cg_oom(c); return NULL; }
    int made;
    cJSON *e = cg_entity(c, id, "File", &made);
    free(id);
    if (!e || !made) return e;
    const char *slash = strrchr(rel, '/');
    cg_str(c, e, "name", slash ? slash + 1 : rel);
    uf_hash h;
    if (uf_fs_join_buf(path, sizeof path, c->o->results_dir, rel) != 0 || describe(c, e, path, rel, &h)) {
        if (!c->rc) cg_oom(c);
        return NULL;
    }
    cg_refs(c, c->root, "hasPart", cg_id(e), 1);
    return add_member(c, rel, path, NULL, 0) ? NULL : e;
}

/* A name under dir/ no other member has: name, else 2-name, 3-name, ... */
static void free_name(crate_ctx *c, const char *dir, const char *name, char *out, size_t n) {
    for (int k = 1;; k++) {
        if (k == 1) snprintf(out, n, "%s/%s", dir, name);
        else snprintf(out, n, "%s/%d-%s", dir, k, name);
        size_t i = 0;
        while (i < c->out->n_members && strcmp(c->out->members[i].rel, out) != 0) i++;
        if (i == c->out->n_members) return;
    }
}

cJSON *cg_outside_file(crate_ctx *c, const char *abs, const char *hex, const char *dir, const char *name) {
    /* the same file read twice (by two stages, or a workflow file also read as input) is
     * one entity: in place found by its URI, packed through c->copies (URI → id) */
    char *uri = cg_file_uri(abs);
    if (!uri) { cg_oom(c); return NULL; }
    const cJSON *seen = c->o->packed ? cJSON_GetObjectItemCaseSensitive(c->copies, uri) : NULL;
    cJSON *e = cg_find(c, cJSON_IsString(seen) ? seen->valuestring : uri);
    if (e) { free(uri); return e; }
    char rel[PATH_MAX];
    if (c->o->packed) free_name(c, dir, name, rel, sizeof rel);
    char *id = c->o->packed ? cg_uri_path(rel) : strdup(uri);
    if (!id) { free(uri); cg_oom(c); return NULL; }
    e = cg_entity(c, id, "File", NULL);
    if (!e) { free(id), free(uri); return NULL; }
    const char *slash = strrchr(abs, '/');
    cg_str(c, e, "name", slash ? slash + 1 : abs);
    uf_hash h, want;
    int rc = describe(c, e, abs, abs, &h);
    if (!rc && hex && (uf_hash_from_hex(hex, &want) != 0 || !uf_hash_equal(&h, &want))) {
        if (c->o->packed)
            rc = cg_fail(c, UF_ERR(c->err, UF_EINVAL, NULL, "'%s' has changed since the run (its sha256 is no longer "
                                   "the one in provenance.json)", abs));
        else { /* in place: say what the run read, not what is there now */
            cg_str(c, e, "sha256", hex);
            cJSON_DeleteItemFromObjectCaseSensitive(e, "contentSize");
        }
    }
    if (!rc && c->o->packed) {
        cg_str(c, e, "alternateName", abs);
        if (!cJSON_AddStringToObject(c->copies, uri, id)) rc = cg_oom(c);
        if (!rc) rc = add_member(c, rel, abs, NULL, 0);
    }
    if (!rc) cg_refs(c, c->root, "hasPart", id, 1);
    free(id);
    free(uri);
    return rc ? NULL : e;
}

cJSON *cg_trace_file(crate_ctx *c, const char *rel) {
    char path[PATH_MAX];
    struct stat sb;
    if (uf_fs_join_buf(path, sizeof path, c->o->results_dir, rel) != 0 || stat(path, &sb) != 0) return NULL;
    cJSON *e = cg_entity(c, rel, "File", NULL);
    uf_hash h;
    if (!e) return NULL;
    cg_str(c, e, "name", rel);
    if (describe(c, e, path, rel, &h)) return NULL;
    cg_refs(c, c->root, "hasPart", rel, 0);
    return add_member(c, rel, path, NULL, 0) ? NULL : e;
}

cJSON *cg_memory_file(crate_ctx *c, const char *rel, const char *data, size_t n) {
    cJSON *e = cg_entity(c, rel, "File", NULL);
    if (!e) return NULL;
    uf_hash h;
    char hex[65], size[32];
    uf_hash_bytes(data, n, &h);
    uf_hash_hex(&h, hex);
    snprintf(size, sizeof size, "%zu", n);
    cg_str(c, e, "name", rel);
    cg_str(c, e, "contentSize", size);
    cg_str(c, e, "sha256", hex);
    const char *type = cg_media_type(rel);
    if (type) cg_str(c, e, "encodingFormat", type);
    cg_refs(c, c->root, "hasPart", rel, 0);
    return add_member(c, rel, NULL, data, n) ? NULL : e;
}
