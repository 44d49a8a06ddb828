/* engine/provenance.c: writes provenance.json (see provenance.h). */
#include "engine/provenance.h"

#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/fs.h"
#include "engine/hash.h"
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
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    cJSON_AddNumberToObject(h, "memory_bytes", pages > 0 && page > 0 ? (double)pages * (double)page : 0);
    return h;
}

/* ---- a streaming writer of indented JSON ----
 * The document is written straight into one growing buffer, members in the order the
 * header lists them: a 5000-stage provenance is about 4 MB, and building it as a cJSON tree
 * and printing that cost ten times more than writing it (and most of a no-op rerun).
 * Layout: one member per line, indented by tabs; numbers in uf_json_number's canonical
 * form (locale-independent); empty containers as {} and []. */
typedef struct jw {
    char *p;
    size_t n, cap;
    int oom, depth, first; /* first: nothing written yet in the open container */
    int fd;                /* >= 0: flush to this file every 64 KiB (then p stays small) */
    const char *path;      /* of fd, for messages */
    uf_error *err;
    int io;                /* a write to fd failed (err says why) */
} jw;

/* Makes room for n more bytes (and the final NUL); 0 when out of memory or after an I/O
 * error.  Streaming keeps the buffer at 64 KiB: a 5000-stage provenance is 4 MB, and fresh
 * memory costs a page fault per 4 KiB (25-45 us each on this VM). */
/* Writes out what is buffered, when streaming to a file; 0 after an I/O error. */
static int flush(jw *w) {
    if (w->fd < 0 || w->n == 0) return !w->io;
    if (uf_fs_write_all(w->fd, w->p, w->n, w->path, w->err) != 0) { w->io = 1; return 0; }
    w->n = 0;
    return 1;
}

static int room_slow(jw *w, size_t n) {
    if (w->oom || w->io) return 0;
    if (w->n + n + 1 <= w->cap) return 1;
    if (w->fd >= 0 && w->n > 0) {
        if (!flush(w)) return 0;
        if (n + 1 <= w->cap) return 1;
    }
    size_t cap = w->cap ? w->cap : 1 << 16;
    while (cap < w->n + n + 1) cap *= 2;
    char *np = realloc(w->p, cap);
    if (!np) { w->oom = 1; return 0; }
    w->p = np;
    w->cap = cap;
    return 1;
}

/* The common case inline (a call per member cost a tenth of the writer): room in the
 * buffer and no error so far. */
static inline int room(jw *w, size_t n) {
    return (w->n + n + 1 <= w->cap && !w->oom && !w->io) || room_slow(w, n);
}

static void put(jw *w, const char *s, size_t n) {
    if (!room(w, n)) return;
    memcpy(w->p + w->n, s, n);
    w->n += n;
}

static int plain_byte(unsigned char c) { return c >= 0x20 && c != '"' && c != '\\'; }

/* How many of s's first n bytes need no escape, 8 at a time: a word has a byte below 0x20
 * when (x - 0x20..) & ~x & 0x80.. (exact as a yes/no), a '"' or '\\' when x XOR it has a
 * zero byte (the same test with 0x01..).  Provenance strings are mostly 64-digit hashes
 * and paths: this is a quarter of the byte loop's instructions. */
static size_t plain_prefix(const char *s, size_t n) {
    const uint64_t ones = 0x0101010101010101u, highs = 0x8080808080808080u;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t x, q, b;
        memcpy(&x, s + i, 8);
        q = x ^ (ones * '"');
        b = x ^ (ones * '\\');
        if (((x - ones * 0x20) & ~x) & highs) break;
        if ((((q - ones) & ~q) | ((b - ones) & ~b)) & highs) break;
    }
    while (i < n && plain_byte((unsigned char)s[i])) i++;
    return i;
}

static void put_str(jw *w, const char *s) {
    static const char hex[] = "0123456789abcdef";
    s = s ? s : "";
    size_t len = strlen(s);
    if (plain_prefix(s, len) == len) { /* the common case: nothing to escape */
        if (!room(w, len + 2)) return;
        w->p[w->n++] = '"';
        memcpy(w->p + w->n, s, len);
        w->n += len;
        w->p[w->n++] = '"';
        return;
    }
    put(w, "\"", 1);
    const char *run = s;
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (plain_byte(*c)) continue;
        char e[7] = {'\\', (char)*c, 0};
        size_t k = 2;
        switch (*c) {
        case '\b': e[1] = 'b'; break;
        case '\f': e[1] = 'f'; break;
        case '\n': e[1] = 'n'; break;
        case '\r': e[1] = 'r'; break;
        case '\t': e[1] = 't'; break;
        case '"': case '\\': break;
        default: memcpy(e, "\\u00", 4); e[4] = hex[*c >> 4]; e[5] = hex[*c & 15]; k = 6;
        }
        put(w, run, (size_t)((const char *)c - run));
        put(w, e, k);
        run = (const char *)c + 1;
    }
    put(w, run, strlen(run));
    put(w, "\"", 1);
}

/* A newline and the indentation of the current depth (after a comma unless first). */
static void newline(jw *w, int comma) {
    size_t d = (size_t)w->depth;
    if (!room(w, d + 2)) return;
    if (comma) w->p[w->n++] = ',';
    w->p[w->n++] = '\n';
    memset(w->p + w->n, '\t', d);
    w->n += d;
}

/* Starts a member (key != NULL, in an object) or an element (in an array). */
static void item(jw *w, const char *key) {
    if (w->depth > 0) newline(w, !w->first);
    w->first = 0;
    if (key) {
        put_str(w, key);
        put(w, ": ", 2);
    }
}

static void begin(jw *w, const char *key, char open) {
    item(w, key);
    put(w, &open, 1);
    w->depth++;
    w->first = 1;
}

static void end(jw *w, char close) {
    w->depth--;
    if (!w->first) newline(w, 0);
    put(w, &close, 1);
    w->first = 0;
}

static void str(jw *w, const char *key, const char *v) { item(w, key); put_str(w, v); }

static void num(jw *w, const char *key, double v) {
    char b[64];
    item(w, key);
    uf_json_number(v, b, sizeof b); /* "null" for NaN and infinities */
    put(w, b, strlen(b));
}

static void null(jw *w, const char *key) { item(w, key); put(w, "null", 4); }

static void hash(jw *w, const char *key, const uf_hash *h) {
    char hex[65];
    uf_hash_hex(h, hex);
    str(w, key, hex);
}

/* Any cJSON value (params, metrics, vars), members in their order. */
static void value(jw *w, const char *key, const cJSON *v) {
    if (!v) { null(w, key); return; }
    switch (v->type & 0xFF) {
    case cJSON_False: item(w, key); put(w, "false", 5); return;
    case cJSON_True: item(w, key); put(w, "true", 4); return;
    case cJSON_Number: num(w, key, v->valuedouble); return;
    case cJSON_String: str(w, key, v->valuestring); return;
    case cJSON_Array:
    case cJSON_Object: {
        int obj = cJSON_IsObject(v);
        begin(w, key, obj ? '{' : '[');
        for (const cJSON *c = v->child; c; c = c->next) value(w, obj ? (c->string ? c->string : "") : NULL, c);
        end(w, obj ? '}' : ']');
        return;
    }
    default: null(w, key); return;
    }
}

/* ---- the compact JSON text a hit kept, re-laid out without a tree ----
 * The plan state keeps a stage's metrics and warnings as cJSON's compact text; a hit
 * writes them from that text: the same calls as value() on the parsed tree, so the same
 * bytes (numbers through strtod, as cJSON reads them, then uf_json_number; strings, which
 * need no escaping here, copied with their quotes).  Anything else (an escape, a space,
 * nesting deeper than 32, trailing bytes) is left to cJSON: a first pass only checks. */
typedef struct tj {
    const char *p, *end;
    jw *w; /* NULL: check only */
} tj;

/* A string without escapes at t->p: its bytes between the quotes, or NULL. */
static const char *tj_string(tj *t, size_t *len) {
    if (t->p >= t->end || *t->p != '"') return NULL;
    const char *s = ++t->p;
    while (t->p < t->end && *t->p != '"') {
        if (*t->p == '\\' || (unsigned char)*t->p < 0x20) return NULL;
        t->p++;
    }
    if (t->p >= t->end) return NULL;
    *len = (size_t)(t->p++ - s);
    return s;
}

static int tj_value(tj *t, int depth) {
    jw *w = t->w;
    if (t->p >= t->end || depth > 32) return 0;
    char c = *t->p;
    if (c == '{' || c == '[') {
        char close = c == '{' ? '}' : ']';
        if (w) { put(w, &c, 1); w->depth++; w->first = 1; }
        t->p++;
        for (int k = 0; t->p < t->end && *t->p != close; k++) {
            if (k && *t->p++ != ',') return 0;
            const char *key = NULL;
            size_t kn = 0;
            if (close == '}' && (!(key = tj_string(t, &kn)) || t->p >= t->end || *t->p++ != ':')) return 0;
            if (w) { /* item() with the key's bytes, which need no escaping */
                newline(w, !w->first);
                w->first = 0;
                if (key) { put(w, key - 1, kn + 2); put(w, ": ", 2); }
            }
            if (!tj_value(t, depth + 1)) return 0;
        }
        if (t->p >= t->end) return 0;
        t->p++;
        if (w) end(w, close);
        return 1;
    }
    if (c == '"') {
        size_t n = 0;
        const char *s = tj_string(t, &n);
        if (s && w) put(w, s - 1, n + 2);
        return s != NULL;
    }
    static const struct { const char *word; size_t n; } kWords[] = {{"true", 4}, {"false", 5}, {"null", 4}};
    for (size_t i = 0; i < 3; i++) {
        if ((size_t)(t->end - t->p) >= kWords[i].n && memcmp(t->p, kWords[i].word, kWords[i].n) == 0) {
            if (w) put(w, kWords[i].word, kWords[i].n);
            t->p += kWords[i].n;
            return 1;
        }
    }
    char b[64];
    size_t n = 0;
    while (t->p + n < t->end && n < sizeof b - 1 && strchr("0123456789+-.eE", t->p[n]) && t->p[n]) n++;
    if (n == 0 || n == sizeof b - 1) return 0;
    memcpy(b, t->p, n);
    b[n] = '\0';
    char *after;
    double v = strtod(b, &after);
    if (after != b + n) return 0;
    t->p += n;
    if (w) {
        uf_json_number(v, b, sizeof b);
        put(w, b, strlen(b));
    }
    return 1;
}

/* Writes member `key` from compact text when tj_value can; 0 (nothing written) otherwise. */
static int text_field(jw *w, const char *key, const char *text, size_t n, int array) {
    if (n == 0 || text[0] != (array ? '[' : '{')) return 0;
    tj check = {text, text + n, NULL};
    if (!tj_value(&check, 0) || check.p != check.end) return 0;
    item(w, key);
    tj out = {text, text + n, w};
    return tj_value(&out, 0);
}

/* metrics or warnings: the tree, or the text a hit kept (laid out from the text, or parsed
 * here and dropped at once), or an empty container. */
static void json_field(jw *w, const char *key, const cJSON *v, const char *text, size_t n, int array) {
    if (!v && text && text_field(w, key, text, n, array)) return;
    cJSON *parsed = !v && text && n ? cJSON_ParseWithLength(text, n) : NULL;
    if (parsed && (array ? !cJSON_IsArray(parsed) : !cJSON_IsObject(parsed))) { cJSON_Delete(parsed); parsed = NULL; }
    if (v || parsed) value(w, key, v ? v : parsed);
    else { begin(w, key, array ? '[' : '{'); end(w, array ? ']' : '}'); }
    cJSON_Delete(parsed);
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

static void stage_json(jw *w, const uf_workflow *wf, const uf_wf_stage *st, const uf_stage_result *r) {
    begin(w, NULL, '{');
    str(w, "id", st->id);
    str(w, "stage", st->def->name);
    num(w, "version", st->def->version);
    if (r->key_known) hash(w, "key", &r->key);
    else null(w, "key");
    str(w, "cache", cache_word(r->outcome));
    str(w, "reason", r->outcome == UF_OUT_CACHED ? "" : r->reason);
    str(w, "failure", r->outcome == UF_OUT_CACHED ? "" : r->failure); /* a hit has none (and its page stays out) */
    value(w, "params", st->params);
    begin(w, "input_files", '{');
    for (size_t i = 0; i < st->n_file_params; i++) {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(st->params, st->file_params[i]);
        if (!cJSON_IsString(p)) continue;
        begin(w, st->file_params[i], '{');
        str(w, "path", p->valuestring);
        if (r->key_known) hash(w, "sha256", &r->file_hashes[i]);
        end(w, '}');
    }
    end(w, '}');
    begin(w, "inputs", '{');
    for (size_t i = 0; i < st->n_inputs; i++) {
        begin(w, st->inputs[i].port, '{');
        item(w, "from");
        put(w, "\"", 1);
        put(w, st->inputs[i].from_stage, strlen(st->inputs[i].from_stage)); /* ids and ports: names, nothing to escape */
        put(w, ".", 1);
        put(w, st->inputs[i].from_port, strlen(st->inputs[i].from_port));
        put(w, "\"", 1);
        if (r->key_known) hash(w, "sha256", &r->in_hashes[i]);
        end(w, '}');
    }
    end(w, '}');
    begin(w, "outputs", '{');
    for (size_t k = 0; k < r->n_outputs; k++) {
        if (!r->out_present[k]) continue;
        begin(w, st->def->outputs[k].name, '{');
        hash(w, "sha256", &r->out_hashes[k]);
        /* every published copy, as absolute paths (empty when not published), then each
         * with the sha256 of its bytes (a converted copy's differs from the artifact's) */
        for (int pass = 0; pass < 2; pass++) {
            begin(w, pass ? "published_files" : "published", '[');
            for (const char *p = r->published[k]; p && *p;) {
                const char *nl = strchr(p, '\n'), *tab = memchr(p, '\t', nl ? (size_t)(nl - p) : strlen(p));
                size_t len = tab ? (size_t)(tab - p) : nl ? (size_t)(nl - p) : strlen(p);
                char full[PATH_MAX + 512]; /* results_dir "/" the path, cut as snprintf would */
                size_t nd = strlen(wf->results_dir), cap = sizeof full - 1;
                if (nd > cap) nd = cap;
                memcpy(full, wf->results_dir, nd);
                if (nd < cap) full[nd++] = '/';
                size_t nr = len > cap - nd ? cap - nd : len;
                memcpy(full + nd, p, nr);
                full[nd + nr] = '\0';
                if (!pass) str(w, NULL, full);
                else {
                    char hex[65] = "";
                    if (tab && (size_t)(nl ? nl - tab - 1 : (long)strlen(tab + 1)) == 64) memcpy(hex, tab + 1, 64), hex[64] = '\0';
                    begin(w, NULL, '{');
                    str(w, "path", full);
                    str(w, "sha256", hex);
                    end(w, '}');
                }
                p = nl ? nl + 1 : p + strlen(p);
            }
            end(w, ']');
        }
        end(w, '}');
    }
    end(w, '}');
    int computed = r->outcome == UF_OUT_CACHED || r->outcome == UF_OUT_RAN || r->outcome == UF_OUT_FAILED;
    if (computed && r->start[0]) str(w, "start", r->start);
    else null(w, "start");
    num(w, "wall_s", computed ? r->wall_s : 0);
    num(w, "cpu_s", computed ? r->cpu_s : 0);
    num(w, "peak_rss_kb", computed ? (double)r->peak_rss_kb : 0);
    if (computed && r->agent) { /* who ran the computation (metadata.agent of that run) */
        cJSON *ag = cJSON_Parse(r->agent);
        if (ag) value(w, "agent", ag);
        cJSON_Delete(ag);
    }
    json_field(w, "metrics", r->metrics, r->metrics_json, r->metrics_len, 0);
    json_field(w, "warnings", r->warnings, r->warnings_json, r->warnings_len, 1);
    if (r->executor) value(w, "executor", r->executor); /* hook: a Slurm job's id and node (engine/slurm.h) */
    end(w, '}');
}

/* ---- the stages array, in two halves at once for a big workflow ----
 * The stages are four fifths of a big provenance (850 bytes each) and writing them was a
 * third of a 5000-stage no-op rerun.  From PAR_MIN_STAGES listed (needed) stages on, a
 * second thread lays out the second half of them into a buffer of its own while this one
 * streams the first; the buffer follows.  A stage's bytes depend only on the depth and on
 * whether a stage came before it (one always has: the first half is not empty), so the file
 * is the same byte for byte (and is written serially when no thread can be started). */
enum { PAR_MIN_STAGES = 1000 };

static void stages_json(jw *w, const uf_workflow *wf, const uf_stage_result *res, size_t from, size_t to) {
    for (size_t k = from; k < to; k++) {
        size_t i = wf->order[k];
        if (res[i].needed) stage_json(w, wf, &wf->stages[i], &res[i]);
    }
}

typedef struct half_job {
    jw w; /* in memory (fd -1) */
    const uf_workflow *wf;
    const uf_stage_result *res;
    size_t from, to;
} half_job;

static void *half_thread(void *arg) {
    half_job *j = arg;
    stages_json(&j->w, j->wf, j->res, j->from, j->to);
    return NULL;
}

/* Appends a block: straight to the file after what is buffered, when streaming. */
static void put_block(jw *w, const char *p, size_t n) {
    if (w->fd < 0 || w->oom || w->io) put(w, p, n);
    else if (flush(w) && uf_fs_write_all(w->fd, p, n, w->path, w->err) != 0) w->io = 1;
}

static void stages_array(jw *w, const uf_workflow *wf, const uf_stage_result *res, int one_thread) {
    size_t n = wf->n_stages, listed = 0, mid = n;
    for (size_t i = 0; i < n; i++) listed += res[i].needed != 0;
    half_job j = {.w = {.fd = -1}, .wf = wf, .res = res, .to = n};
    pthread_t t;
    int threaded = 0;
    begin(w, "stages", '[');
    if (listed >= PAR_MIN_STAGES && !one_thread) {
        /* the second half starts at the order index of the (listed/2 + 1)-th listed stage */
        mid = 0;
        for (size_t half = listed / 2; half || !res[wf->order[mid]].needed; mid++)
            half -= res[wf->order[mid]].needed != 0;
        j.from = mid, j.w.depth = w->depth; /* and first = 0: the first half is not empty */
        sigset_t all, old; /* the run reads its signals through a signalfd: none for this thread */
        sigfillset(&all);
        pthread_sigmask(SIG_SETMASK, &all, &old);
        threaded = pthread_create(&t, NULL, half_thread, &j) == 0;
        pthread_sigmask(SIG_SETMASK, &old, NULL);
    }
    stages_json(w, wf, res, 0, threaded ? mid : n);
    if (threaded) {
        pthread_join(t, NULL);
        if (j.w.oom) w->oom = 1;
        else put_block(w, j.w.p, j.w.n);
        free(j.w.p);
    }
    end(w, ']');
}

static void emit(jw *w, const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info) {
    begin(w, NULL, '{');
    str(w, "format", "unwrapflow-provenance/1");
    begin(w, "engine", '{');
    str(w, "name", "unwrapflow");
    str(w, "version", uf_engine_version());
    str(w, "commit", uf_engine_commit());
    if (uf_engine_home_page()) str(w, "url", uf_engine_home_page());
    const uf_reference_version *ref = uf_reference();
    begin(w, "follows", '{'); /* the u-Unwrap3D the stages follow */
    str(w, "name", ref->name);
    str(w, "version", ref->version);
    str(w, "commit", ref->commit);
    str(w, "url", ref->url);
    end(w, '}');
    end(w, '}');
    char state[4200] = "";
    if (info->cache_dir) snprintf(state, sizeof state, "%s/state", info->cache_dir);
    cJSON *libs = uf_versions_json(info->libs, state[0] ? state : NULL), *host = uf_provenance_host();
    value(w, "libraries", libs);
    value(w, "host", host);
    cJSON_Delete(libs);
    cJSON_Delete(host);
    begin(w, "command_line", '[');
    for (int i = 0; i < info->argc; i++) str(w, NULL, info->argv[i]);
    end(w, ']');
    char cwd[PATH_MAX];
    str(w, "cwd", getcwd(cwd, sizeof cwd) ? cwd : "");
    str(w, "started", info->started ? info->started : "");
    str(w, "finished", info->finished ? info->finished : "");
    str(w, "status", info->status ? info->status : "");
    begin(w, "workflow", '{');
    str(w, "name", wf->name ? wf->name : "");
    str(w, "description", wf->description ? wf->description : "");
    str(w, "path", wf->path);
    begin(w, "files", '[');
    for (size_t i = 0; i < wf->n_files; i++) {
        begin(w, NULL, '{');
        str(w, "path", wf->files[i].path);
        uf_hash h;
        memcpy(h.b, wf->files[i].sha256, sizeof h.b);
        hash(w, "sha256", &h);
        end(w, '}');
    }
    end(w, ']');
    if (wf->vars) value(w, "vars", wf->vars);
    else { begin(w, "vars", '{'); end(w, '}'); }
    begin(w, "overrides", '[');
    for (size_t i = 0; i < wf->n_overrides; i++) str(w, NULL, wf->overrides[i]);
    end(w, ']');
    str(w, "results", wf->results_dir);
    str(w, "cache", info->cache_dir ? info->cache_dir : "");
    if (wf->metadata) value(w, "metadata", wf->metadata);
    else { begin(w, "metadata", '{'); end(w, '}'); }
    end(w, '}');
    stages_array(w, wf, res, info->one_thread);
    end(w, '}');
    put(w, "\n", 1);
}

char *uf_provenance_text(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info) {
    jw w = {0};
    w.fd = -1;
    emit(&w, wf, res, info);
    if (w.oom || !room(&w, 0)) { free(w.p); return NULL; }
    w.p[w.n] = '\0';
    return w.p;
}

typedef struct prov_job { const uf_workflow *wf; const uf_stage_result *res; const uf_prov_info *info; } prov_job;

static int fill(void *ctx, int fd, const char *path, uf_error *err) {
    const prov_job *j = ctx;
    jw w = {0};
    w.fd = fd, w.path = path, w.err = err;
    emit(&w, j->wf, j->res, j->info);
    int rc = w.io ? (err->code ? err->code : UF_EIO) : 0;
    if (!rc && w.oom) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the provenance");
    if (!rc && w.n && uf_fs_write_all(fd, w.p, w.n, path, err) != 0) rc = err->code ? err->code : UF_EIO;
    free(w.p);
    return rc;
}

int uf_provenance_write(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info,
                        uf_error *err) {
    prov_job j = {wf, res, info};
    return uf_publish_stream(wf->results_dir, "provenance.json", fill, &j, err);
}
