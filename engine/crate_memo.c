/* engine/crate_memo.c: ro-crate-metadata.json after a run, and the memo that keeps a no-op
 * rerun cheap.
 *
 * A crate is a function of provenance.json and of the files it describes (engine/crate.h).
 * A no-op rerun writes a provenance that differs from the previous one only in the run's own
 * start and end; in the crate that changes five values: the start and end (startTime,
 * endTime, datePublished), the run's id "#run-<hex>" (a hash of the start), and
 * provenance.json's sha256 and contentSize.  Building the crate again costs ~1 s for 5000
 * stages (a 23 MB graph), against ~40 ms for the rest of the rerun, so:
 *
 * - A full build is made with run_sentinels: those five values come out as markers, which
 *   render() replaces, noting where each value stands in the text.  The memo, state file
 *   crate/<id of the results folder>.json in the cache, keeps the key (SHA-256 of the
 *   provenance text with the run's "started" and "finished" values left out), the digest of
 *   every other file the crate describes (path and SHA-256, in build order; the paths
 *   themselves in crate/<id>-files.json), where the values stand, and the crate file's size,
 *   mtime and inode as written.
 * - The next run with the same key, the same file digest (hashed through the cache's file
 *   memo: no file is read again unless it changed), the crate file as written, and no
 *   report.html of this run (its trace would be new) splices its own values in at those
 *   places instead (the old values are checked there first).  Anything else builds in full.
 * The result is the same bytes as a full build (crate_test checks it).  The memo is only a
 * shortcut: a missing, stale or corrupt memo means a full build.
 */
#define _GNU_SOURCE /* copy_file_range */
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "engine/cache.h"
#include "engine/crate_internal.h"
#include "engine/fs.h"
#include "engine/publish.h"

enum { MK_STARTED, MK_FINISHED, MK_RUNHEX, MK_PROV_SHA, MK_PROV_SIZE, MK_N };

typedef struct run_vals {
    char v[MK_N][72]; /* the values by kind, as they stand in the text */
} run_vals;

typedef struct spot {
    size_t off;
    int kind;
} spot;

/* ---- the provenance's key ---- */

/* The value of the first `"name": "` in text (the top-level one: the provenance writes
 * started and finished before the workflow and the stages), as [*b, *e). */
static int find_value(const char *text, const char *name, const char **b, const char **e) {
    char pat[40];
    snprintf(pat, sizeof pat, "\"%s\": \"", name);
    const char *p = strstr(text, pat);
    if (!p) return -1;
    *b = p + strlen(pat);
    *e = strchr(*b, '"');
    return *e && *e - *b > 0 && *e - *b < 40 ? 0 : -1;
}

/* The key of a provenance text, and its start and end; -1 when they are not there. */
static int prov_key(const char *text, size_t n, uf_hash *key, run_vals *v) {
    const char *sb, *se, *fb, *fe;
    if (find_value(text, "started", &sb, &se) || find_value(text, "finished", &fb, &fe) || fb < se) return -1;
    char *buf = malloc(n + 1);
    if (!buf) return -1;
    size_t k = 0, a = (size_t)(sb - text), b = (size_t)(se - text), c = (size_t)(fb - text), d = (size_t)(fe - text);
    memcpy(buf, text, a), k = a;
    memcpy(buf + k, text + b, c - b), k += c - b;
    memcpy(buf + k, text + d, n - d), k += n - d;
    uf_hash_bytes(buf, k, key);
    free(buf);
    snprintf(v->v[MK_STARTED], sizeof v->v[0], "%.*s", (int)(se - sb), sb);
    snprintf(v->v[MK_FINISHED], sizeof v->v[0], "%.*s", (int)(fe - fb), fb);
    return 0;
}

/* ---- render: markers → values ---- */

static int cmp_spot(const void *a, const void *b) {
    const spot *x = a, *y = b;
    return x->off < y->off ? -1 : x->off > y->off;
}

/* Where the printed markers (and the template's run hex) stand in tmpl, sorted. */
static spot *find_marks(const char *tmpl, const char *const pats[MK_N], size_t *n_out) {
    size_t n = 0, cap = 16;
    spot *s = malloc(cap * sizeof *s);
    for (int k = 0; s && k < MK_N; k++)
        for (const char *p = strstr(tmpl, pats[k]); p; p = strstr(p + strlen(pats[k]), pats[k])) {
            if (n == cap) {
                spot *ns = realloc(s, 2 * cap * sizeof *ns);
                if (!ns) {
                    free(s);
                    return NULL;
                }
                s = ns, cap *= 2;
            }
            s[n++] = (spot){(size_t)(p - tmpl), k};
        }
    if (s) qsort(s, n, sizeof *s, cmp_spot);
    *n_out = n;
    return s;
}

/* text with the spans at s[i].off of length len_old[kind] replaced by new values; the spots
 * are moved to where the values stand in the result.  NULL when out of memory. */
static char *splice_text(const char *text, size_t n, spot *s, size_t ns, const size_t len_old[MK_N], const run_vals *v,
                         size_t *n_out) {
    size_t len_new[MK_N], grow = 0;
    for (int k = 0; k < MK_N; k++) len_new[k] = strlen(v->v[k]);
    for (size_t i = 0; i < ns; i++) grow += len_new[s[i].kind];
    char *o = malloc(n + grow + 1);
    if (!o) return NULL;
    size_t at = 0, q = 0;
    for (size_t i = 0; i < ns; i++) {
        memcpy(o + q, text + at, s[i].off - at), q += s[i].off - at;
        at = s[i].off + len_old[s[i].kind];
        s[i].off = q;
        memcpy(o + q, v->v[s[i].kind], len_new[s[i].kind]), q += len_new[s[i].kind];
    }
    memcpy(o + q, text + at, n - at), q += n - at;
    o[q] = '\0';
    *n_out = q;
    return o;
}

/* ---- the memo ---- */

static void memo_names(const char *results_dir, char name[64], char files[64]) {
    char abs[PATH_MAX], hex[65];
    uf_hash h;
    const char *r = realpath(results_dir, abs) ? abs : results_dir;
    uf_hash_bytes(r, strlen(r), &h);
    uf_hash_hex(&h, hex);
    snprintf(name, 64, "crate/%.32s.json", hex);
    snprintf(files, 64, "crate/%.32s-files.json", hex);
}

static void files_digest(char *const *paths, const uf_hash *hs, size_t n, uf_hash *out) {
    size_t len = 1;
    for (size_t i = 0; i < n; i++) len += strlen(paths[i]) + 66;
    char *buf = malloc(len), *q = buf;
    if (!buf) {
        memset(out, 0, sizeof *out);
        return;
    }
    for (size_t i = 0; i < n; i++) {
        size_t l = strlen(paths[i]);
        memcpy(q, paths[i], l), q += l, *q++ = '\0';
        uf_hash_hex(&hs[i], q), q += 64, *q++ = '\n';
    }
    uf_hash_bytes(buf, (size_t)(q - buf), out);
    free(buf);
}

static void file_sig(const char *path, char out[80]) {
    struct stat st;
    if (stat(path, &st) != 0) snprintf(out, 80, "-");
    else
        snprintf(out, 80, "%lld %lld.%09ld %llu", (long long)st.st_size, (long long)st.st_mtim.tv_sec,
                 st.st_mtim.tv_nsec, (unsigned long long)st.st_ino);
}

/* Does the report.html of results_dir name this provenance (then the crate lists it)? */
static int report_of(const char *results_dir, const char *prov_sha) {
    char path[PATH_MAX], want[160], head[8192];
    snprintf(want, sizeof want, "<meta name=\"unwrapflow-provenance-sha256\" content=\"%s\">", prov_sha);
    if (uf_fs_join_buf(path, sizeof path, results_dir, "report.html") != 0) return 1;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t n = fread(head, 1, sizeof head - 1, f);
    fclose(f);
    head[n] = '\0';
    return strstr(head, want) != NULL;
}

typedef struct memo_in {
    const char *results_dir, *prov_text;
    size_t prov_n;
    uf_hash key;
    run_vals v; /* this run's values */
    char wf_sha[65], host[256];
} memo_in;

/* What a splice writes: the old crate's bytes between the spots, the new values at them. */
typedef struct splice_job {
    int fd;   /* the old crate */
    size_t n; /* its size */
    spot *s;  /* ns spots, moved to where the values land in the new text */
    size_t ns;
    size_t len_old[MK_N];
    const run_vals *v;
} splice_job;

/* n bytes of `in` from off to out's position: in the kernel (no copy through user pages,
 * whose faults were most of the cost), else through a buffer. */
static int copy_range(int in, off_t off, int out, size_t n, const char *path, uf_error *err) {
    while (n > 0) {
        ssize_t k = copy_file_range(in, &off, out, NULL, n, 0);
        if (k > 0) {
            n -= (size_t)k;
            continue;
        }
        if (k == 0) break;
        char buf[1 << 16];
        while (n > 0) { /* EXDEV, ENOSYS, EINVAL: the plain way */
            ssize_t r = pread(in, buf, n < sizeof buf ? n : sizeof buf, off);
            if (r <= 0) return UF_ERR(err, UF_EIO, NULL, "cannot read the crate written last for '%s'", path);
            int rc = uf_fs_write_all(out, buf, (size_t)r, path, err);
            if (rc) return rc;
            off += r, n -= (size_t)r;
        }
    }
    return n ? UF_ERR(err, UF_EIO, NULL, "the crate written last for '%s' ended early", path) : 0;
}

static int splice_fill(void *ctx, int fd, const char *path, uf_error *err) {
    splice_job *j = ctx;
    size_t at = 0, q = 0;
    for (size_t i = 0; i < j->ns; i++) {
        int rc = copy_range(j->fd, (off_t)at, fd, j->s[i].off - at, path, err);
        const char *val = j->v->v[j->s[i].kind];
        size_t l = strlen(val);
        if (!rc) rc = uf_fs_write_all(fd, val, l, path, err);
        if (rc) return rc;
        q += j->s[i].off - at;
        at = j->s[i].off + j->len_old[j->s[i].kind];
        j->s[i].off = q;
        q += l;
    }
    return copy_range(j->fd, (off_t)at, fd, j->n - at, path, err);
}

/* The splice, when the memo allows it: 1 when it wrote the crate (the spots in *spots), 0
 * when the memo does not fit (then nothing was written), -1 with err set when writing failed. */
static int try_splice(uf_cache *cache, memo_in *m, uf_crate_hash_fn hash, void *hash_ctx, spot **spots, size_t *n_spots,
                      uf_error *err) {
    char name[64], fname[64], path[PATH_MAX], sig[80], hex[65];
    memo_names(m->results_dir, name, fname);
    uf_error e;
    uf_error_clear(&e);
    cJSON *memo = uf_cache_read_state(cache, name, &e), *files = NULL;
    int ok = 0, fd = -1;
    spot *s = NULL;
    size_t ns = 0;
    uf_hash_hex(&m->key, hex);
    const char *mk = cg_s(memo, "key"), *msig = cg_s(memo, "crate"), *mwf = cg_s(memo, "wf_sha"),
               *mh = cg_s(memo, "host");
    if (!mk || strcmp(mk, hex) || !msig || !mwf || !mh ||
        cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(memo, "report")))
        goto done;
    if (uf_fs_join_buf(path, sizeof path, m->results_dir, "ro-crate-metadata.json") != 0) goto done;
    file_sig(path, sig);
    if (strcmp(sig, msig) || report_of(m->results_dir, m->v.v[MK_PROV_SHA])) goto done;
    /* the files the crate describes: as they were */
    if (!(files = uf_cache_read_state(cache, fname, &e)) ||
        !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(files, "files")))
        goto done;
    const cJSON *list = cJSON_GetObjectItemCaseSensitive(files, "files");
    size_t nf = (size_t)cJSON_GetArraySize(list), i = 0;
    char **paths = calloc(nf + 1, sizeof *paths);
    uf_hash *hs = calloc(nf + 1, sizeof *hs);
    const cJSON *f;
    int bad = !paths || !hs;
    cJSON_ArrayForEach(f, list) {
        if (bad || !cJSON_IsString(f)) {
            bad = 1;
            break;
        }
        paths[i] = f->valuestring;
        uf_error fe;
        uf_error_clear(&fe);
        if ((hash ? hash(hash_ctx, paths[i], &hs[i], &fe) : uf_hash_file(paths[i], &hs[i], &fe)) != 0) {
            bad = 1;
            break;
        }
        i++;
    }
    uf_hash d;
    char dhex[65];
    if (!bad) files_digest(paths, hs, nf, &d), uf_hash_hex(&d, dhex);
    free(paths), free(hs);
    if (bad || !cg_s(memo, "files_digest") || strcmp(dhex, cg_s(memo, "files_digest"))) goto done;
    /* the old crate, with the old values where the memo says */
    struct stat st;
    if ((fd = open(path, O_RDONLY | O_CLOEXEC)) < 0 || fstat(fd, &st) != 0) goto done;
    run_vals ov;
    splice_job j = {.fd = fd, .n = (size_t)st.st_size};
    const cJSON *vals = cJSON_GetObjectItemCaseSensitive(memo, "values"),
                *sp = cJSON_GetObjectItemCaseSensitive(memo, "spots"), *x;
    if (cJSON_GetArraySize(vals) != MK_N || !cJSON_IsArray(sp)) goto done;
    for (int k = 0; k < MK_N; k++) {
        const char *val = cJSON_GetStringValue(cJSON_GetArrayItem(vals, k));
        if (!val || strlen(val) >= sizeof ov.v[k]) goto done;
        snprintf(ov.v[k], sizeof ov.v[k], "%s", val);
        j.len_old[k] = strlen(val);
    }
    ns = (size_t)cJSON_GetArraySize(sp);
    if (!(s = calloc(ns + 1, sizeof *s))) goto done;
    i = 0;
    cJSON_ArrayForEach(x, sp) {
        const cJSON *o = cJSON_GetArrayItem(x, 0), *k = cJSON_GetArrayItem(x, 1);
        char got[72];
        if (!cJSON_IsNumber(o) || !cJSON_IsNumber(k) || k->valueint < 0 || k->valueint >= MK_N) goto done;
        s[i] = (spot){(size_t)o->valuedouble, k->valueint};
        size_t l = j.len_old[s[i].kind];
        if (s[i].off + l > j.n || (i && s[i].off < s[i - 1].off + j.len_old[s[i - 1].kind]) ||
            pread(fd, got, l, (off_t)s[i].off) != (ssize_t)l || memcmp(got, ov.v[s[i].kind], l))
            goto done;
        i++;
    }
    snprintf(m->wf_sha, sizeof m->wf_sha, "%s", mwf); /* the same key: the same workflow file and host */
    snprintf(m->host, sizeof m->host, "%s", mh);
    run_vals nv = m->v;
    char run_hex[17];
    cg_run_hex(nv.v[MK_STARTED], mwf, mh, run_hex);
    snprintf(nv.v[MK_RUNHEX], sizeof nv.v[0], "%s", run_hex);
    j.s = s, j.ns = ns, j.v = &nv;
    if (uf_publish_stream(m->results_dir, "ro-crate-metadata.json", splice_fill, &j, err)) ok = -1;
    else {
        ok = 1;
        *spots = s, *n_spots = ns;
        s = NULL;
    }
done:
    if (fd >= 0) close(fd);
    free(s);
    cJSON_Delete(files);
    cJSON_Delete(memo);
    return ok;
}

/* The full build with markers, rendered with this run's values; 0 or an error. */
static int full_build(const cJSON *prov_in, const uf_crate_opts *base, const memo_in *m, uf_crate *cr, char **text,
                      size_t *n_text, spot **spots, size_t *n_spots, uf_error *err) {
    cJSON *prov = cJSON_Duplicate(prov_in, 1);
    if (!prov) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory building the crate");
    cJSON_ReplaceItemInObjectCaseSensitive(prov, "started", cJSON_CreateString(UF_CRATE_MARK_STARTED));
    cJSON_ReplaceItemInObjectCaseSensitive(prov, "finished", cJSON_CreateString(UF_CRATE_MARK_FINISHED));
    uf_crate_opts o = *base;
    o.run_sentinels = 1;
    int rc = uf_crate_build(prov, &o, cr, err);
    cJSON_Delete(prov);
    if (rc) return rc;
    char tmpl_hex[17];
    cg_run_hex(UF_CRATE_MARK_STARTED, m->wf_sha, m->host, tmpl_hex);
    const char *pats[MK_N] = {"\\u0001uf:started\\u0001", "\\u0001uf:finished\\u0001", tmpl_hex,
                              "\\u0001uf:prov-sha256\\u0001", "\\u0001uf:prov-size\\u0001"};
    size_t len_old[MK_N];
    for (int k = 0; k < MK_N; k++) len_old[k] = strlen(pats[k]);
    run_vals v = m->v;
    char run_hex[17];
    cg_run_hex(v.v[MK_STARTED], m->wf_sha, m->host, run_hex);
    snprintf(v.v[MK_RUNHEX], sizeof v.v[0], "%s", run_hex);
    size_t ns = 0;
    spot *s = find_marks(cr->json, pats, &ns);
    *text = s ? splice_text(cr->json, strlen(cr->json), s, ns, len_old, &v, n_text) : NULL;
    if (!*text) {
        free(s);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory building the crate");
    }
    *spots = s, *n_spots = ns;
    return 0;
}

/* Writes the memo of the crate just written; errors are ignored (it is only a shortcut). */
static void save_memo(uf_cache *cache, const memo_in *m, const uf_crate *cr, const spot *s, size_t ns, int report) {
    char name[64], fname[64], path[PATH_MAX], sig[80], hex[65];
    memo_names(m->results_dir, name, fname);
    uf_error e;
    uf_error_clear(&e);
    if (cr) { /* a full build: the files' list too */
        cJSON *files = cJSON_CreateObject(), *list = files ? cJSON_AddArrayToObject(files, "files") : NULL;
        for (size_t i = 0; list && i < cr->n_hashed; i++) cJSON_AddItemToArray(list, cJSON_CreateString(cr->hashed[i]));
        if (!list || uf_cache_write_state(cache, fname, files, &e)) {
            cJSON_Delete(files);
            uf_cache_remove_state(cache, name, &e);
            return;
        }
        cJSON_Delete(files);
    }
    cJSON *memo = cJSON_CreateObject(), *vals = cJSON_CreateArray(), *sp = cJSON_CreateArray();
    if (!memo || !vals || !sp) {
        cJSON_Delete(memo), cJSON_Delete(vals), cJSON_Delete(sp);
        return;
    }
    cJSON_AddItemToObject(memo, "values", vals);
    cJSON_AddItemToObject(memo, "spots", sp);
    uf_hash_hex(&m->key, hex);
    cJSON_AddStringToObject(memo, "format", "unwrapflow-crate-memo/1");
    cJSON_AddStringToObject(memo, "key", hex);
    if (uf_fs_join_buf(path, sizeof path, m->results_dir, "ro-crate-metadata.json") == 0) file_sig(path, sig);
    else snprintf(sig, sizeof sig, "-");
    cJSON_AddStringToObject(memo, "crate", sig);
    cJSON_AddStringToObject(memo, "wf_sha", m->wf_sha);
    cJSON_AddStringToObject(memo, "host", m->host);
    cJSON_AddBoolToObject(memo, "report", report);
    run_vals v = m->v;
    char run_hex[17];
    cg_run_hex(v.v[MK_STARTED], m->wf_sha, m->host, run_hex);
    snprintf(v.v[MK_RUNHEX], sizeof v.v[0], "%s", run_hex);
    for (int k = 0; k < MK_N; k++) cJSON_AddItemToArray(vals, cJSON_CreateString(v.v[k]));
    for (size_t i = 0; i < ns; i++) {
        cJSON *pair = cJSON_CreateArray();
        cJSON_AddItemToArray(pair, cJSON_CreateNumber((double)s[i].off));
        cJSON_AddItemToArray(pair, cJSON_CreateNumber(s[i].kind));
        cJSON_AddItemToArray(sp, pair);
    }
    if (cr) {
        uf_hash d;
        files_digest(cr->hashed, cr->hashed_h, cr->n_hashed, &d);
        uf_hash_hex(&d, hex);
        cJSON_AddStringToObject(memo, "files_digest", hex);
    } else {
        cJSON *old = uf_cache_read_state(cache, name, &e);
        const char *fd = cg_s(old, "files_digest");
        cJSON_AddStringToObject(memo, "files_digest", fd ? fd : "");
        cJSON_Delete(old);
    }
    if (uf_cache_write_state(cache, name, memo, &e)) uf_cache_remove_state(cache, name, &e);
    cJSON_Delete(memo);
}

int uf_crate_write(const char *results_dir, const uf_registry *reg, uf_crate_hash_fn hash, void *hash_ctx,
                   uf_cache *cache, uf_error *err) {
    char path[PATH_MAX];
    if (uf_fs_join_buf(path, sizeof path, results_dir, "provenance.json") != 0)
        return UF_ERR(err, UF_EINVAL, NULL, "results folder path too long: '%s'", results_dir);
    memo_in m = {.results_dir = results_dir};
    char *ptext = uf_fs_read_all(path, &m.prov_n, NULL, err);
    if (!ptext) { /* its own message */
        uf_error_clear(err);
        cJSON_Delete(uf_crate_read_provenance(results_dir, err));
        return err->code ? err->code : UF_EIO;
    }
    m.prov_text = ptext;
    uf_hash ph;
    uf_hash_bytes(ptext, m.prov_n, &ph);
    uf_hash_hex(&ph, m.v.v[MK_PROV_SHA]);
    snprintf(m.v.v[MK_PROV_SIZE], sizeof m.v.v[0], "%zu", m.prov_n);
    int memo_ok =
        cache && prov_key(ptext, m.prov_n, &m.key, &m.v) == 0 && m.v.v[MK_STARTED][0] && m.v.v[MK_FINISHED][0];
    uf_crate_opts o = {.results_dir = results_dir, .reg = reg, .hash = hash, .hash_ctx = hash_ctx};
    char *text = NULL;
    size_t n = 0, ns = 0;
    spot *s = NULL;
    int rc = 0, spliced = 0, report = 0;
    uf_crate cr = {0};
    cJSON *prov = NULL;
    if (memo_ok) spliced = try_splice(cache, &m, hash, hash_ctx, &s, &ns, err);
    if (spliced < 0) rc = err->code;
    else if (!spliced) {
        if (!(prov = uf_crate_read_provenance(results_dir, err))) {
            free(ptext);
            return err->code;
        }
        /* the workflow file's sha256 and the host name, which the run id hashes */
        const cJSON *wf = cJSON_GetObjectItemCaseSensitive(prov, "workflow"),
                    *host = cJSON_GetObjectItemCaseSensitive(prov, "host");
        const cJSON *f0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(wf, "files"), 0);
        snprintf(m.wf_sha, sizeof m.wf_sha, "%s", cg_s(f0, "sha256") ? cg_s(f0, "sha256") : "");
        snprintf(m.host, sizeof m.host, "%s", cg_s(host, "hostname") ? cg_s(host, "hostname") : "");
        if (memo_ok) rc = full_build(prov, &o, &m, &cr, &text, &n, &s, &ns, err);
        else if (!(rc = uf_crate_build(prov, &o, &cr, err))) n = strlen(cr.json);
        for (size_t i = 0; !rc && i < cr.n_members; i++) report |= !strcmp(cr.members[i].rel, "report.html");
    }
    const char *out = text ? text : cr.json;
    if (!rc && !spliced) rc = uf_publish_bytes(results_dir, "ro-crate-metadata.json", out, n, err);
    if (!rc && memo_ok) save_memo(cache, &m, spliced ? NULL : &cr, s, ns, report);
    else if (cache) {
        char name[64], fname[64];
        uf_error e;
        uf_error_clear(&e);
        memo_names(results_dir, name, fname);
        uf_cache_remove_state(cache, name, &e);
    }
    free(s);
    free(text);
    uf_crate_free(&cr);
    cJSON_Delete(prov);
    free(ptext);
    return rc;
}
