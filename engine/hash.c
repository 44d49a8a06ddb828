/* engine/hash.c: SHA-256 through libcrypto's EVP, and canonical JSON for cache keys.
 *
 * Files are hashed with 1 MiB reads into one EVP context; with posix_fadvise(SEQUENTIAL)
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
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/fs.h"

/* ------------------------------------------------------------------- hex ---- */

void uf_hash_hex(const uf_hash *h, char out[65]) {
    static const char digits[] = "0123456789abcdef";
    for (int i = 0; i < 32; i++) {
        out[2 * i] = digits[h->b[i] >> 4];
        out[2 * i + 1] = digits[h->b[i] & 15];
    }
    out[64] = '\0';
}

static int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

int uf_hash_from_hex(const char *hex, uf_hash *out) {
    if (!hex) return UF_EINVAL;
    for (int i = 0; i < 64; i++)
        if (hex_value(hex[i]) < 0) return UF_EINVAL; /* also stops at a short string's NUL */
    if (hex[64] != '\0') return UF_EINVAL;
    for (int i = 0; i < 32; i++)
        out->b[i] = (unsigned char)(hex_value(hex[2 * i]) << 4 | hex_value(hex[2 * i + 1]));
    return 0;
}

int uf_hash_equal(const uf_hash *a, const uf_hash *b) { return memcmp(a->b, b->b, 32) == 0; }

/* ---------------------------------------------------------------- SHA-256 ---- */

void uf_hash_bytes(const void *data, size_t n, uf_hash *out) {
    unsigned int len = 0;
    if (!EVP_Digest(data, n, out->b, &len, EVP_sha256(), NULL) || len != 32)
        memset(out->b, 0, sizeof out->b);
}

int uf_hash_fd(int fd, const char *path, uf_hash *out, uf_error *err) {
    enum { BUF = 1 << 20 };
    unsigned char *buf = malloc(BUF);
    EVP_MD_CTX *ctx = EVP_MD_CTX_new();
    int rc = 0;
    if (!buf || !ctx) { rc = UF_ERR(err, UF_ENOMEM, NULL, "out of memory hashing '%s'", path); goto done; }
    if (!EVP_DigestInit_ex(ctx, EVP_sha256(), NULL)) {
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
        if (!EVP_DigestUpdate(ctx, buf, (size_t)k)) {
            rc = UF_ERR(err, UF_EINTERNAL, NULL, "libcrypto failed hashing '%s'", path);
            goto done;
        }
    }
    unsigned int len = 0;
    if (!EVP_DigestFinal_ex(ctx, out->b, &len) || len != 32)
        rc = UF_ERR(err, UF_EINTERNAL, NULL, "libcrypto failed finishing the hash of '%s'", path);
done:
    EVP_MD_CTX_free(ctx);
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

/* ---------------------------------------------------------------- numbers ---- */

/* Rewrites snprintf's "%.Ng" output in place to the canonical spelling: the locale's
 * decimal-point bytes (whatever is not a digit, sign or 'e') become '.', and the exponent
 * loses its '+' and leading zeros.  Returns the new length. */
static size_t canonical_spelling(char *s) {
    char tmp[64];
    size_t n = 0;
    const char *p = s;
    while (*p && *p != 'e' && n + 1 < sizeof tmp) {
        if ((*p >= '0' && *p <= '9') || *p == '-') tmp[n++] = *p++;
        else {
            tmp[n++] = '.';
            while (*p && !(*p >= '0' && *p <= '9') && *p != 'e') p++;
        }
    }
    if (*p == 'e' && n + 8 < sizeof tmp) {
        tmp[n++] = 'e';
        p++;
        if (*p == '+') p++;
        else if (*p == '-') tmp[n++] = *p++;
        while (*p == '0' && p[1]) p++;
        while (*p && n + 1 < sizeof tmp) tmp[n++] = *p++;
    }
    tmp[n] = '\0';
    memcpy(s, tmp, n + 1);
    return n;
}

size_t uf_json_number(double v, char *out, size_t n) {
    char buf[64];
    if (!isfinite(v)) {
        snprintf(out, n, "null");
        return 0;
    }
    if (v == floor(v) && fabs(v) < 9007199254740992.0) { /* 2^53: every such integer is exact */
        long long i = (long long)v;
        snprintf(buf, sizeof buf, "%lld", i);
    } else {
        /* 17 significant digits always round-trip an IEEE double; fewer often do, and the
         * shortest that does is the canonical one. */
        for (int digits = 15; digits <= 17; digits++) {
            snprintf(buf, sizeof buf, "%.*g", digits, v);
            if (strtod(buf, NULL) == v) break;
        }
        canonical_spelling(buf);
    }
    snprintf(out, n, "%s", buf);
    return strlen(buf) < n ? strlen(buf) : (n ? n - 1 : 0);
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

/* `path` names the value for strict-mode messages ("" at the top). */
static void put_value(sbuf *b, const cJSON *v, const char *path);

static void refuse(sbuf *b, const char *path, const char *what) {
    if (!b->bad)
        UF_ERR(b->err, UF_EINVAL, NULL, "%s%s%s has no canonical JSON form", path[0] ? "'" : "",
               path[0] ? path : "the value", path[0] ? "'" : "");
    if (!b->bad && b->err) uf_error_hint(b->err, "%s", what);
    b->bad = 1;
}

static void child_path(char *out, size_t n, const char *path, const char *key, long index) {
    if (key) snprintf(out, n, "%s%s%s", path, path[0] ? "." : "", key);
    else snprintf(out, n, "%s[%ld]", path, index);
}

static void put_object(sbuf *b, const cJSON *v, const char *path) {
    size_t count = 0;
    for (const cJSON *c = v->child; c; c = c->next) count++;
    member *m = count ? malloc(count * sizeof *m) : NULL;
    if (count && !m) { b->oom = 1; return; }
    size_t i = 0;
    for (const cJSON *c = v->child; c; c = c->next, i++) m[i] = (member){c, i};
    if (count) qsort(m, count, sizeof *m, member_cmp);
    put(b, "{", 1);
    for (i = 0; i < count; i++) {
        const char *key = m[i].item->string ? m[i].item->string : "";
        char sub[512];
        child_path(sub, sizeof sub, path, key, 0);
        if (b->strict && i > 0 && strcmp(key, m[i - 1].item->string ? m[i - 1].item->string : "") == 0)
            refuse(b, sub, "the key appears twice in its object");
        if (i) put(b, ",", 1);
        put_string(b, key);
        put(b, ":", 1);
        put_value(b, m[i].item, sub);
    }
    put(b, "}", 1);
    free(m);
}

static void put_value(sbuf *b, const cJSON *v, const char *path) {
    char num[64], sub[512];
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
            child_path(sub, sizeof sub, path, NULL, i);
            put_value(b, c, sub);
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
    if (v) put_value(&b, v, "");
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
