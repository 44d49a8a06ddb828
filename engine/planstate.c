/* engine/planstate.c: the per-workflow plan state, one line per stage (see planstate.h).
 *
 * Loading maps the file read-only and indexes the S and P lines by stage id and published
 * path with two hash maps; fields stay spans of the mapping (only ids and paths are copied,
 * NUL-terminated, for the maps), and no JSON field is parsed.  The previous version of this
 * state was one JSON document, whose parse and teardown cost about 60 000 instructions per
 * stage and a page of fresh memory per 4 KiB read; a line costs about 2 000.  Writing
 * walks the previous entries in file order, replacing those of stages that hit or ran, so
 * the file stays stable across runs of differently targeted subsets.
 */
#include "engine/planstate.h"

#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/plan.h"
#include "engine/strmap.h"
#include "engine/yaml_doc.h"

#define PSTATE_HEADER "unwrapflow plan v3"

/* The check field that ends every S and P line: 16 hex digits of a 64-bit hash of the line
 * before it.  Not a defence against someone who means harm (they could edit actions/ as
 * well), but a hand edit, a stray tool or a torn page makes the line read as damaged, and a
 * damaged line is dropped: the stage then rests on its action record, as the file's
 * promise says.  Eight bytes a step, about 0.3 ns a byte: 1 ms for a 5000-stage state. */
static uint64_t line_hash(const char *p, size_t n) {
    uint64_t h = 0x243F6A8885A308D3ull ^ (n * 0x9E3779B97F4A7C15ull);
    for (; n >= 8; p += 8, n -= 8) {
        uint64_t w;
        memcpy(&w, p, 8);
        h = (h ^ w) * 0xff51afd7ed558ccdull;
        h ^= h >> 32;
    }
    uint64_t w = 0;
    memcpy(&w, p, n);
    h = (h ^ w) * 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 29;
    h *= 0xff51afd7ed558ccdull;
    return h ^ (h >> 32);
}

void uf_pstate_line_check(const char *line, size_t n, char out[17]) {
    static const char kHex[] = "0123456789abcdef";
    uint64_t h = line_hash(line, n);
    for (int i = 15; i >= 0; i--, h >>= 4) out[i] = kHex[h & 15];
    out[16] = '\0';
}

/* 1 when the last field `check` is line_hash of the line [start, check.p - 1). */
static int check_ok(const char *start, uf_span check) {
    static const char kHex[] = "0123456789abcdef";
    if (check.n != 16) return 0;
    uint64_t h = line_hash(start, (size_t)(check.p - 1 - start));
    for (int i = 15; i >= 0; i--, h >>= 4)
        if (check.p[i] != kHex[h & 15]) return 0;
    return 1;
}

typedef struct pub { uf_span stamp; const char *rel; } pub;

struct uf_pstate {
    const char *map; /* the file, mapped read-only (NULL when there was none) */
    size_t size;
    uf_arena *names; /* NUL-terminated copies of ids and published paths */
    int loaded;
    long day, recorded;
    uf_pstate_entry *e;
    size_t n, cap;
    pub *p;
    size_t np, pcap;
    uf_strmap ids, rels;
};

void uf_pstate_name(const char *workflow_path, const char *results_abs, char *out, size_t n) {
    uf_hash h;
    char hex[65], base[64];
    uf_hash_bytes(workflow_path, strlen(workflow_path), &h);
    if (results_abs) { /* the path's hash and the folder's, hashed together */
        uf_hash two[2];
        two[0] = h;
        uf_hash_bytes(results_abs, strlen(results_abs), &two[1]);
        uf_hash_bytes(two, sizeof two, &h);
    }
    uf_hash_hex(&h, hex);
    const char *b = strrchr(workflow_path, '/');
    b = b ? b + 1 : workflow_path;
    size_t k = 0;
    for (; *b && *b != '.' && k + 1 < sizeof base; b++) /* the file name without its extension */
        base[k++] = (char)((*b >= 'a' && *b <= 'z') || (*b >= 'A' && *b <= 'Z') || (*b >= '0' && *b <= '9') ||
                                   *b == '-' || *b == '_' ? *b : '_');
    base[k] = '\0';
    snprintf(out, n, "plan/%s-%.12s.tsv", k ? base : "workflow", hex);
}

/* ------------------------------------------------------------- reading ---- */

/* Splits the line [p, end) at tabs into at most max fields; returns the count. */
static size_t split(const char *p, const char *end, uf_span *f, size_t max) {
    size_t k = 0;
    for (;;) {
        const char *tab = memchr(p, '\t', (size_t)(end - p));
        if (k == max) return max + 1; /* too many */
        f[k++] = (uf_span){p, (size_t)((tab ? tab : end) - p)};
        if (!tab) return k;
        p = tab + 1;
    }
}

static int is(uf_span f, const char *lit) { return f.n == strlen(lit) && memcmp(f.p, lit, f.n) == 0; }

/* A number field (followed by a tab or the newline, which end strtod's reading). */
static int number(uf_span f, double *v) {
    char *end;
    *v = strtod(f.p, &end);
    return f.n > 0 && end == f.p + f.n ? 0 : -1;
}

static int grow(void **a, size_t *cap, size_t need, size_t size) {
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap * 2 : 64;
    while (c < need) c *= 2;
    void *p = realloc(*a, c * size);
    if (!p) return -1;
    *a = p;
    *cap = c;
    return 0;
}

/* Parses one S line's fields into an entry; 0, or -1 when damaged, or UF_ENOMEM. */
static int parse_entry(uf_pstate *s, const uf_span *f, uf_pstate_entry *e) {
    char hex[65];
    double rss;
    if (f[2].n != 64 || !f[1].n || !f[8].n || !f[9].n || !f[10].n) return -1;
    memcpy(hex, f[2].p, 64);
    hex[64] = '\0';
    if (uf_hash_from_hex(hex, &e->key) != 0 || number(f[5], &e->wall_s) || number(f[6], &e->cpu_s) || number(f[7], &rss))
        return -1;
    e->peak_rss_kb = (long)rss;
    e->outputs = is(f[3], "-") ? (uf_span){"", 0} : f[3];
    e->start = is(f[4], "-") ? (uf_span){"", 0} : f[4];
    e->metrics = f[8], e->warnings = f[9], e->explain = f[10];
    if (!(e->id = uf_arena_strndup(s->names, f[1].p, f[1].n))) return UF_ENOMEM;
    return 0;
}

static int parse(uf_pstate *s) {
    const char *p = s->map, *end = s->map + s->size;
    size_t hl = sizeof PSTATE_HEADER - 1;
    if (s->size <= hl || memcmp(p, PSTATE_HEADER "\n", hl + 1) != 0) return 0; /* foreign: start over */
    s->loaded = 1;
    for (p += hl + 1; p < end;) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        if (!nl) break; /* an unterminated last line is incomplete */
        uf_span f[13];
        const char *start = p;
        size_t k = split(p, nl, f, 13);
        p = nl + 1;
        double d, r;
        if (k == 3 && is(f[0], "D") && !number(f[1], &d) && !number(f[2], &r)) {
            s->day = (long)d;
            s->recorded = (long)r;
        } else if ((k == 12 || k == 13) && is(f[0], "S") && check_ok(start, f[k - 1])) {
            /* 13 fields: the agent before the check (12: written before agents were kept) */
            if (grow((void **)&s->e, &s->cap, s->n + 1, sizeof *s->e)) return UF_ENOMEM;
            int rc = parse_entry(s, f, &s->e[s->n]);
            if (!rc) s->e[s->n].agent = k == 13 && !is(f[11], "-") ? f[11] : (uf_span){"", 0};
            if (rc == UF_ENOMEM) return rc;
            if (rc) continue;
            int put = uf_strmap_put(&s->ids, s->e[s->n].id, s->n, NULL);
            if (put < 0) return UF_ENOMEM;
            if (put == 1) s->n++; /* a repeated id keeps its first line */
        } else if (k == 4 && is(f[0], "P") && f[1].n && f[2].n && check_ok(start, f[3])) {
            if (grow((void **)&s->p, &s->pcap, s->np + 1, sizeof *s->p)) return UF_ENOMEM;
            const char *rel = uf_arena_strndup(s->names, f[2].p, f[2].n);
            if (!rel) return UF_ENOMEM;
            s->p[s->np] = (pub){f[1], rel};
            int put = uf_strmap_put(&s->rels, rel, s->np, NULL);
            if (put < 0) return UF_ENOMEM;
            if (put == 1) s->np++;
        }
    }
    return 0;
}

/* Maps state/<name> read-only; leaves s->map NULL when absent or unreadable. */
static void map_file(const char *cache_dir, const char *name, uf_pstate *s) {
    char path[4200];
    snprintf(path, sizeof path, "%s/state/%s", cache_dir, name);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat sb;
    if (fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > 0) {
        /* the file is replaced by rename, never rewritten in place, so the mapping stays whole */
        void *m = mmap(NULL, (size_t)sb.st_size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (m != MAP_FAILED) s->map = m, s->size = (size_t)sb.st_size;
    }
    close(fd);
}

uf_pstate *uf_pstate_load(const char *cache_dir, const char *name, uf_error *err) {
    uf_pstate *s = calloc(1, sizeof *s);
    if (!s || !(s->names = uf_arena_new()) || uf_strmap_init(&s->ids, 64) || uf_strmap_init(&s->rels, 64)) {
        uf_pstate_free(s);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        return NULL;
    }
    s->day = s->recorded = -1;
    map_file(cache_dir, name, s); /* absent or unreadable: start over */
    if (s->map && parse(s) != 0) {
        uf_pstate_free(s);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory");
        return NULL;
    }
    return s;
}

void uf_pstate_free(uf_pstate *s) {
    if (!s) return;
    uf_strmap_free(&s->ids);
    uf_strmap_free(&s->rels);
    free(s->e);
    free(s->p);
    uf_arena_free(s->names);
    if (s->map) munmap((void *)s->map, s->size);
    free(s);
}

int uf_pstate_loaded(const uf_pstate *s) { return s && s->loaded; }
long uf_pstate_touched_day(const uf_pstate *s) { return s ? s->day : -1; }
long uf_pstate_recorded(const uf_pstate *s) { return s ? s->recorded : -1; }

const uf_pstate_entry *uf_pstate_find(const uf_pstate *s, const char *id) {
    size_t i;
    return s && id && uf_strmap_get(&s->ids, id, &i) ? &s->e[i] : NULL;
}

int uf_pstate_output(const uf_pstate_entry *e, const char *port, uf_hash *out) {
    size_t n = strlen(port);
    const char *p = e ? e->outputs.p : NULL, *end = p ? p + e->outputs.n : NULL;
    while (p && p < end) {
        const char *comma = memchr(p, ',', (size_t)(end - p));
        size_t len = (size_t)((comma ? comma : end) - p);
        if (len == n + 65 && memcmp(p, port, n) == 0 && p[n] == '=') {
            char hex[65];
            memcpy(hex, p + n + 1, 64);
            hex[64] = '\0';
            return uf_hash_from_hex(hex, out) == 0 ? 0 : -1;
        }
        p = comma ? comma + 1 : end;
    }
    return -1;
}

cJSON *uf_pstate_explain(const uf_pstate_entry *e) {
    cJSON *v = e ? cJSON_ParseWithLength(e->explain.p, e->explain.n) : NULL;
    if (v && !cJSON_IsObject(v)) { cJSON_Delete(v); v = NULL; }
    return v;
}

size_t uf_pstate_count(const uf_pstate *s) { return s ? s->n : 0; }
const uf_pstate_entry *uf_pstate_at(const uf_pstate *s, size_t i) { return s && i < s->n ? &s->e[i] : NULL; }
size_t uf_pstate_n_published(const uf_pstate *s) { return s ? s->np : 0; }
const char *uf_pstate_published_rel(const uf_pstate *s, size_t i) { return s && i < s->np ? s->p[i].rel : NULL; }

long uf_pstate_published_index(const uf_pstate *s, const char *rel) {
    size_t i;
    return s && uf_strmap_get(&s->rels, rel, &i) ? (long)i : -1;
}

size_t uf_pstate_output_hashes(const uf_pstate_entry *e, uf_hash *out, size_t max) {
    size_t k = 0;
    const char *p = e ? e->outputs.p : NULL, *end = p ? p + e->outputs.n : NULL;
    while (p && p < end && k < max) {
        const char *comma = memchr(p, ',', (size_t)(end - p)), *stop = comma ? comma : end;
        const char *eq = memchr(p, '=', (size_t)(stop - p));
        if (eq && stop - eq == 65) {
            char hex[65];
            memcpy(hex, eq + 1, 64);
            hex[64] = '\0';
            if (uf_hash_from_hex(hex, &out[k]) == 0) k++;
        }
        p = comma ? comma + 1 : end;
    }
    return k;
}

uf_span uf_pstate_published(const uf_pstate *s, const char *rel) {
    size_t i;
    return s && uf_strmap_get(&s->rels, rel, &i) ? s->p[i].stamp : (uf_span){NULL, 0};
}

static int span_is(uf_span a, const char *s) { return a.p && a.n == strlen(s) && memcmp(a.p, s, a.n) == 0; }

/* ------------------------------------------------------------- writing ---- */

static int recorded_now(const uf_stage_result *r) {
    return r->needed && (r->outcome == UF_OUT_CACHED || r->outcome == UF_OUT_RAN);
}

/* The explain JSON of stage i as this run sees it (caller frees). */
static char *explain_of(const uf_wf_stage *st, const uf_stage_result *r) {
    cJSON *e = uf_plan_state_entry(st, &r->key, r->file_hashes, r->in_hashes);
    char *t = e ? cJSON_PrintUnformatted(e) : NULL;
    cJSON_Delete(e);
    return t;
}

int uf_pstate_changed(const uf_pstate *prev, const uf_workflow *wf, const uf_stage_result *res,
                      const cJSON *published) {
    for (size_t i = 0; i < wf->n_stages; i++) {
        const uf_stage_result *r = &res[i];
        if (!recorded_now(r)) continue;
        const uf_pstate_entry *e = uf_pstate_find(prev, wf->stages[i].id);
        if (!e || r->outcome == UF_OUT_RAN || !uf_hash_equal(&e->key, &r->key)) return 1;
        /* the same key: only an input-file param's path can differ (its content is keyed) */
        if (wf->stages[i].n_file_params) {
            char *t = explain_of(&wf->stages[i], r);
            int same = t && span_is(e->explain, t);
            free(t);
            if (!same) return 1;
        }
    }
    for (const cJSON *m = published ? published->child : NULL; m; m = m->next) {
        if (!cJSON_IsString(m) || !span_is(uf_pstate_published(prev, m->string), m->valuestring)) return 1;
    }
    return 0;
}

typedef struct obuf { char *p; size_t n, cap; int oom; } obuf;

static void out_n(obuf *b, const char *s, size_t n) {
    if (b->oom) return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 1 << 16;
        while (cap < b->n + n + 1) cap *= 2;
        char *p = realloc(b->p, cap);
        if (!p) { b->oom = 1; return; }
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

static void out(obuf *b, const char *s) { out_n(b, s, strlen(s)); }

/* Ends the line that started at b->p[start] with its check field and the newline. */
static void out_check(obuf *b, size_t start) {
    static const char kHex[] = "0123456789abcdef";
    if (b->oom) return;
    uint64_t h = line_hash(b->p + start, b->n - start);
    char t[19];
    t[0] = '\t', t[17] = '\n', t[18] = '\0';
    for (int i = 16; i >= 1; i--, h >>= 4) t[i] = kHex[h & 15];
    out_n(b, t, 18);
}
static void out_span(obuf *b, uf_span s, const char *empty) { if (s.n) out_n(b, s.p, s.n); else out(b, empty); }

/* Appends the fields of an entry after "S\t" (each string without tab or newline). */
static void out_entry(obuf *b, const uf_pstate_entry *e) {
    char hex[65], num[64];
    size_t start = b->n;
    uf_hash_hex(&e->key, hex);
    out(b, "S\t"), out(b, e->id), out(b, "\t"), out(b, hex), out(b, "\t");
    out_span(b, e->outputs, "-"), out(b, "\t"), out_span(b, e->start, "-"), out(b, "\t");
    uf_json_number(e->wall_s, num, sizeof num), out(b, num), out(b, "\t");
    uf_json_number(e->cpu_s, num, sizeof num), out(b, num), out(b, "\t");
    snprintf(num, sizeof num, "%ld", e->peak_rss_kb), out(b, num), out(b, "\t");
    out_span(b, e->metrics, "{}"), out(b, "\t"), out_span(b, e->warnings, "[]"), out(b, "\t");
    out_span(b, e->explain, "{}"), out(b, "\t"), out_span(b, e->agent, "-"), out_check(b, start);
}

/* Appends the entry of stage i from this run's result. */
static void out_result(obuf *b, const uf_wf_stage *st, const uf_stage_result *r) {
    char outs[2048] = "", hex[65];
    size_t k = 0;
    for (size_t o = 0; o < r->n_outputs && k < sizeof outs; o++) {
        if (!r->out_present[o]) continue;
        uf_hash_hex(&r->out_hashes[o], hex);
        k += (size_t)snprintf(outs + k, sizeof outs - k, "%s%s=%s", k ? "," : "", st->def->outputs[o].name, hex);
    }
    char *metrics = r->metrics ? cJSON_PrintUnformatted(r->metrics) : NULL;
    char *warnings = r->warnings ? cJSON_PrintUnformatted(r->warnings) : NULL;
    char *explain = explain_of(st, r);
    if (!explain || k >= sizeof outs) b->oom |= !explain; /* too many outputs: leave the stage out */
    else {
        uf_span m = metrics ? (uf_span){metrics, strlen(metrics)} : (uf_span){r->metrics_json, r->metrics_json ? r->metrics_len : 0};
        uf_span w = warnings ? (uf_span){warnings, strlen(warnings)} : (uf_span){r->warnings_json, r->warnings_json ? r->warnings_len : 0};
        uf_pstate_entry e = {.id = st->id, .outputs = {outs, k}, .start = {r->start, strlen(r->start)}, .metrics = m,
                             .warnings = w, .explain = {explain, strlen(explain)},
                             .agent = {r->agent ? r->agent : "", r->agent ? strlen(r->agent) : 0}, .key = r->key,
                             .wall_s = r->wall_s, .cpu_s = r->cpu_s, .peak_rss_kb = r->peak_rss_kb};
        out_entry(b, &e);
    }
    free(metrics);
    free(warnings);
    free(explain);
}

static int plain(const char *s) { return s[0] && !strpbrk(s, "\t\n"); }

int uf_pstate_write(uf_cache *c, const char *name, const uf_pstate *prev, const uf_workflow *wf,
                    const uf_stage_result *res, const cJSON *published, long today, long recorded,
                    uf_error *err) {
    obuf b = {0};
    char line[96];
    unsigned char *done = calloc(wf->n_stages + 1, 1);
    uf_strmap now;
    int rc = 0;
    size_t n_pub = 0;
    for (const cJSON *m = published ? published->child : NULL; m; m = m->next) n_pub++;
    if (!done || uf_strmap_init(&now, n_pub + 1)) { free(done); return UF_ERR(err, UF_ENOMEM, NULL, "out of memory"); }
    out(&b, PSTATE_HEADER "\n");
    snprintf(line, sizeof line, "D\t%ld\t%ld\n", today, recorded);
    out(&b, line);
    for (size_t k = 0; prev && k < prev->n; k++) {
        long i = uf_workflow_find(wf, prev->e[k].id);
        if (i >= 0 && recorded_now(&res[i]) && !done[i]) {
            out_result(&b, &wf->stages[i], &res[i]);
            done[i] = 1;
        } else if (i < 0 || !done[i]) {
            out_entry(&b, &prev->e[k]);
        }
    }
    for (size_t i = 0; i < wf->n_stages; i++)
        if (!done[i] && recorded_now(&res[i])) out_result(&b, &wf->stages[i], &res[i]);
    /* the published stamps: this run's value wins; paths only the previous run knew stay */
    const cJSON **pa = calloc(n_pub + 1, sizeof *pa);
    size_t idx = 0;
    if (!pa) b.oom = 1;
    for (const cJSON *m = published ? published->child : NULL; pa && m; m = m->next, idx++) {
        pa[idx] = m;
        if (uf_strmap_put(&now, m->string, idx, NULL) < 0) b.oom = 1;
    }
    for (size_t k = 0; pa && prev && k < prev->np; k++) {
        size_t j;
        const cJSON *cur = uf_strmap_get(&now, prev->p[k].rel, &j) ? pa[j] : NULL;
        size_t start = b.n;
        out(&b, "P\t");
        if (cJSON_IsString(cur)) out(&b, cur->valuestring);
        else out_span(&b, prev->p[k].stamp, "-");
        out(&b, "\t");
        out(&b, prev->p[k].rel), out_check(&b, start);
    }
    for (size_t j = 0; pa && j < n_pub; j++) {
        const cJSON *m = pa[j];
        if (!cJSON_IsString(m) || !plain(m->string) || !plain(m->valuestring) || uf_pstate_published(prev, m->string).p)
            continue;
        size_t start = b.n;
        out(&b, "P\t"), out(&b, m->valuestring), out(&b, "\t"), out(&b, m->string), out_check(&b, start);
    }
    free(pa);
    uf_strmap_free(&now);
    free(done);
    if (b.oom) rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing the plan state");
    else rc = uf_cache_write_state_text(c, name, b.p, b.n, err);
    free(b.p);
    if (!rc) { /* the JSON state of earlier versions, replaced by this file */
        char old[200];
        snprintf(old, sizeof old, "%.*s.json", (int)(strlen(name) - 4), name);
        uf_error ignored;
        uf_error_clear(&ignored);
        uf_cache_remove_state(c, old, &ignored);
    }
    return rc;
}
