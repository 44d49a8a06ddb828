/* engine/hash.c: SHA-256 through libcrypto, and canonical JSON for cache keys.
 *
 * SHA-256 is libcrypto's EVP interface (the low-level SHA256_Init/Update/Final are deprecated
 * in OpenSSL 3), with the digest fetched once per process (pthread_once; an immutable pointer
 * afterwards) and a context per hash: the same assembly (SHA-NI, AVX2) as the low-level calls,
 * 1.53 GB/s of CPU time against their 1.52 (bench/hash_bench.c, "EVP" lines).  What EVP costs
 * more: its first use loads openssl.cnf, the default provider and its name tables, about 2 ms
 * of CPU once per process (0.2 ms for the low-level calls), and an init per hash (0.15 us for a
 * 100-byte message against 0.08; EVP_sha256()'s implicit fetch at every init would be 0.34).
  * Files are hashed with 1 MiB reads into one context; with posix_fadvise(SEQUENTIAL)
 * the kernel reads ahead, so throughput is libcrypto's (SHA-NI: about 1.6 GB/s here).
 * Canonical JSON is written by a small recursive writer into a growing buffer: objects are
 * written with their members sorted by key (a pointer array, qsort, ties kept in original
 * order), numbers by uf_json_number.  Locale independence: printf's %g writes the locale's
 * decimal point, so the digits are produced by snprintf and strtod (which agree with each
 * other in any locale) and the decimal-point bytes are then replaced by '.', without asking
 * the locale anything and without touching it (no setlocale/uselocale).
 */
#include "engine/hash.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <openssl/evp.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/fs.h"

/* ------------------------------------------------------------------- hex ---- */

/* Two hex digits per byte from one table: a hit prints six hashes (provenance, lookups). */
#define UF_HEX_ROW(h) h "0" h "1" h "2" h "3" h "4" h "5" h "6" h "7" h "8" h "9" h "a" h "b" h "c" h "d" h "e" h "f"
static const char kHexPairs[513] = UF_HEX_ROW("0") UF_HEX_ROW("1") UF_HEX_ROW("2") UF_HEX_ROW("3")
    UF_HEX_ROW("4") UF_HEX_ROW("5") UF_HEX_ROW("6") UF_HEX_ROW("7") UF_HEX_ROW("8") UF_HEX_ROW("9")
    UF_HEX_ROW("a") UF_HEX_ROW("b") UF_HEX_ROW("c") UF_HEX_ROW("d") UF_HEX_ROW("e") UF_HEX_ROW("f");
#undef UF_HEX_ROW

void uf_hash_hex(const uf_hash *h, char out[65]) {
    for (int i = 0; i < 32; i++) memcpy(out + 2 * i, kHexPairs + 2 * h->b[i], 2);
    out[64] = '\0';
}

/* Value of a hex digit, or -1; a table, as parsing hashes is on every hit's path. */
static int hex_value(char c) {
    static const signed char kHex[256] = {
        ['0'] = 1,  ['1'] = 2,  ['2'] = 3,  ['3'] = 4,  ['4'] = 5,  ['5'] = 6,  ['6'] = 7,  ['7'] = 8,
        ['8'] = 9,  ['9'] = 10, ['a'] = 11, ['b'] = 12, ['c'] = 13, ['d'] = 14, ['e'] = 15, ['f'] = 16,
        ['A'] = 11, ['B'] = 12, ['C'] = 13, ['D'] = 14, ['E'] = 15, ['F'] = 16,
    }; /* value + 1, so that 0 means "not a digit" */
    return kHex[(unsigned char)c] - 1;
}

int uf_hash_from_hex(const char *hex, uf_hash *out) {
    if (!hex) return UF_EINVAL;
    unsigned char b[32];
    for (int i = 0; i < 32; i++) { /* stops at a short string's NUL, which is no digit */
        int hi = hex_value(hex[2 * i]);
        if (hi < 0) return UF_EINVAL;
        int lo = hex_value(hex[2 * i + 1]);
        if (lo < 0) return UF_EINVAL;
        b[i] = (unsigned char)(hi << 4 | lo);
    }
    if (hex[64] != '\0') return UF_EINVAL;
    memcpy(out->b, b, sizeof b);
    return 0;
}

int uf_hash_equal(const uf_hash *a, const uf_hash *b) { return memcmp(a->b, b->b, 32) == 0; }

/* ---------------------------------------------------------------- SHA-256 ---- */

/* One SHA-256 computation through EVP, with the digest fetched once (see the top). */
static EVP_MD *g_sha256; /* written once under g_sha256_once, then only read */
static pthread_once_t g_sha256_once = PTHREAD_ONCE_INIT;
static void fetch_sha256(void) { g_sha256 = EVP_MD_fetch(NULL, "SHA256", NULL); }

typedef struct sha_ctx { EVP_MD_CTX *md; } sha_ctx;
static int sha_init(sha_ctx *c) {
    c->md = NULL;
    if (pthread_once(&g_sha256_once, fetch_sha256) != 0 || !g_sha256) return 0;
    return (c->md = EVP_MD_CTX_new()) && EVP_DigestInit_ex2(c->md, g_sha256, NULL);
}
static int sha_update(sha_ctx *c, const void *p, size_t n) { return EVP_DigestUpdate(c->md, p, n); }
static int sha_final(sha_ctx *c, unsigned char out[32]) {
    unsigned int len = 0;
    return EVP_DigestFinal_ex(c->md, out, &len) && len == 32;
}
static void sha_free(sha_ctx *c) { EVP_MD_CTX_free(c->md); }

void uf_hash_bytes(const void *data, size_t n, uf_hash *out) {
    sha_ctx c;
    if (!sha_init(&c) || !sha_update(&c, data, n) || !sha_final(&c, out->b)) memset(out->b, 0, sizeof out->b);
    sha_free(&c);
}

int uf_hash_fd(int fd, const char *path, uf_hash *out, uf_error *err) {
    enum { BUF = 1 << 20 };
    unsigned char *buf = malloc(BUF);
    sha_ctx ctx;
    int rc = 0, started = 0;
    if (!buf) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory hashing '%s'", path); goto done; }
    started = 1;
    if (!sha_init(&ctx)) {
        rc = UF_ERR(err, UF_EINTERNAL, NULL, "libcrypto could not start SHA-256 for '%s'", path);
        goto done;
    }
#ifdef POSIX_FADV_SEQUENTIAL
    (void)posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL); /* advice only; failure is harmless */
#endif
    for (;;) {
        ssize_t k = read(fd, buf, BUF);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) {
            rc = UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot read '%s': %s", path, strerror(errno));
            goto done;
        }
        if (k == 0) break;
        if (!sha_update(&ctx, buf, (size_t)k)) {
            rc = UF_ERR(err, UF_EINTERNAL, NULL, "libcrypto failed hashing '%s'", path);
            goto done;
        }
    }
    if (!sha_final(&ctx, out->b))
        rc = UF_ERR(err, UF_EINTERNAL, NULL, "libcrypto failed finishing the hash of '%s'", path);
done:
    if (started) sha_free(&ctx);
    free(buf);
    return rc;
}

int uf_hash_file(const char *path, uf_hash *out, uf_error *err) {
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return UF_ERR(err, uf_fs_status_of_errno(errno), NULL, "cannot open '%s': %s", path, strerror(errno));
    int rc = uf_hash_fd(fd, path, out, err);
    close(fd);
    return rc;
}

/* ------------------------------------------------------------ the writer ---- */

typedef struct sbuf {
    char *p;
    size_t n, cap;
    int oom;
    int strict;       /* refuse NaN/inf, raw and duplicate keys */
    uf_error *err;    /* set in strict mode */
    int bad;          /* a strict-mode refusal happened */
} sbuf;

static void put(sbuf *b, const char *s, size_t n) {
    if (b->oom) return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->n + n + 1) cap *= 2;
        char *np = realloc(b->p, cap);
        if (!np) { b->oom = 1; return; }
        b->p = np;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

static void put_string(sbuf *b, const char *s) {
    static const char hex[] = "0123456789abcdef";
    size_t len = 0;
    while (s[len] && (unsigned char)s[len] >= 0x20 && s[len] != '"' && s[len] != '\\') len++;
    if (!s[len]) { /* nothing to escape: the usual case */
        put(b, "\"", 1);
        put(b, s, len);
        put(b, "\"", 1);
        return;
    }
    put(b, "\"", 1);
    const char *run = s;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        const char *esc = NULL;
        char u[7];
        switch (*p) {
        case '"': esc = "\\\""; break;
        case '\\': esc = "\\\\"; break;
        case '\b': esc = "\\b"; break;
        case '\f': esc = "\\f"; break;
        case '\n': esc = "\\n"; break;
        case '\r': esc = "\\r"; break;
        case '\t': esc = "\\t"; break;
        default:
            if (*p < 0x20) {
                memcpy(u, "\\u00", 4);
                u[4] = hex[*p >> 4];
                u[5] = hex[*p & 15];
                u[6] = '\0';
                esc = u;
            }
        }
        if (!esc) continue;
        put(b, run, (size_t)((const char *)p - run));
        put(b, esc, strlen(esc));
        run = (const char *)p + 1;
    }
    put(b, run, strlen(run));
    put(b, "\"", 1);
}

typedef struct member {
    const cJSON *item;
    size_t index;
} member;

static int member_cmp(const void *a, const void *b) {
    const member *x = a, *y = b;
    int c = strcmp(x->item->string ? x->item->string : "", y->item->string ? y->item->string : "");
    if (c) return c;
    return x->index < y->index ? -1 : x->index > y->index;
}

/* Where a value sits, for strict-mode messages: a chain of steps up to the top (NULL),
 * spelt out ("params.w[1]") only when a refusal needs it. */
typedef struct jpath {
    const struct jpath *up;
    const char *key; /* member name, or NULL for an array element */
    long index;
} jpath;

static void put_value(sbuf *b, const cJSON *v, const jpath *path);

static size_t spell_path(const jpath *p, char *out, size_t n) {
    if (!p) { if (n) out[0] = '\0'; return 0; }
    size_t k = spell_path(p->up, out, n);
    int w = p->key ? snprintf(out + k, n - k, "%s%s", k ? "." : "", p->key)
                   : snprintf(out + k, n - k, "[%ld]", p->index);
    k += w > 0 ? (size_t)w : 0;
    return k < n ? k : n - 1;
}

static void refuse(sbuf *b, const jpath *at, const char *what) {
    char path[512];
    spell_path(at, path, sizeof path);
    if (!b->bad)
        UF_ERR(b->err, UF_EINVAL, NULL, "%s%s%s has no canonical JSON form", path[0] ? "'" : "",
               path[0] ? path : "the value", path[0] ? "'" : "");
    if (!b->bad && b->err) uf_error_hint(b->err, "%s", what);
    b->bad = 1;
}

static void put_object(sbuf *b, const cJSON *v, const jpath *path) {
    size_t count = 0;
    for (const cJSON *c = v->child; c; c = c->next) count++;
    member small[16];
    member *m = count <= 16 ? small : malloc(count * sizeof *m);
    if (!m) { b->oom = 1; return; }
    size_t i = 0;
    for (const cJSON *c = v->child; c; c = c->next, i++) m[i] = (member){c, i};
    if (count > 16) qsort(m, count, sizeof *m, member_cmp);
    else /* insertion sort: most objects are small, and qsort's set-up costs more */
        for (size_t j = 1; j < count; j++)
            for (size_t k = j; k > 0 && member_cmp(&m[k - 1], &m[k]) > 0; k--) {
                member t = m[k];
                m[k] = m[k - 1];
                m[k - 1] = t;
            }
    put(b, "{", 1);
    for (i = 0; i < count; i++) {
        const char *key = m[i].item->string ? m[i].item->string : "";
        jpath sub = {path, key, 0};
        if (b->strict && i > 0 && strcmp(key, m[i - 1].item->string ? m[i - 1].item->string : "") == 0)
            refuse(b, &sub, "the key appears twice in its object");
        if (i) put(b, ",", 1);
        put_string(b, key);
        put(b, ":", 1);
        put_value(b, m[i].item, &sub);
    }
    put(b, "}", 1);
    if (m != small) free(m);
}

static void put_value(sbuf *b, const cJSON *v, const jpath *path) {
    char num[64];
    switch (v->type & 0xFF) {
    case cJSON_NULL: put(b, "null", 4); return;
    case cJSON_False: put(b, "false", 5); return;
    case cJSON_True: put(b, "true", 4); return;
    case cJSON_Number:
        if (!isfinite(v->valuedouble) && b->strict) refuse(b, path, "NaN and infinity are not numbers in JSON");
        uf_json_number(v->valuedouble, num, sizeof num);
        put(b, num, strlen(num));
        return;
    case cJSON_String: put_string(b, v->valuestring ? v->valuestring : ""); return;
    case cJSON_Array: {
        long i = 0;
        put(b, "[", 1);
        for (const cJSON *c = v->child; c; c = c->next, i++) {
            if (i) put(b, ",", 1);
            jpath sub = {path, NULL, i};
            put_value(b, c, &sub);
        }
        put(b, "]", 1);
        return;
    }
    case cJSON_Object: put_object(b, v, path); return;
    default: /* cJSON_Raw, cJSON_Invalid */
        if (b->strict) refuse(b, path, "raw or invalid cJSON items cannot be canonicalised");
        put(b, "null", 4);
        return;
    }
}

static char *canonical(const cJSON *v, int strict, uf_error *err) {
    sbuf b = {0};
    b.strict = strict;
    b.err = err;
    if (v) put_value(&b, v, NULL);
    else put(&b, "null", 4);
    if (b.oom) {
        free(b.p);
        UF_ERR(err, UF_ENOMEM, NULL, "out of memory writing canonical JSON");
        return NULL;
    }
    if (b.bad) { free(b.p); return NULL; }
    return b.p;
}

char *uf_json_canonical(const cJSON *v) { return canonical(v, 0, NULL); }

char *uf_json_canonical_strict(const cJSON *v, uf_error *err) { return canonical(v, 1, err); }

int uf_hash_json(const cJSON *v, uf_hash *out, uf_error *err) {
    char *s = uf_json_canonical_strict(v, err);
    if (!s) return err && err->code ? err->code : UF_ENOMEM;
    uf_hash_bytes(s, strlen(s), out);
    free(s);
    return 0;
}
