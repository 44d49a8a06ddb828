/* stages/core/io/mesh_scan.c: file loading, line and token scanning, triangulation buffer.
 *
 * Everything here is bounded by the bytes of the file: a line is never longer than the
 * file, a token never crosses a line, and the triangle buffer only grows as faces are
 * actually read, so a lying header cannot make these allocate more than the input.
 */
#include "stages/core/io/mesh_scan.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "stages/core/mesh/mesh.h"

int geo_scan_file(const char *path, char **buf, size_t *len, uf_error *err) {
    uf_loc loc = {path, 0, 0};
    *buf = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return UF_ERR(err, UF_EIO, &loc, "cannot open mesh file '%s': %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return UF_ERR(err, UF_EIO, &loc, "'%s' is not a regular file", path);
    }
    size_t n = (size_t)st.st_size;
    char *b = malloc(n + 1);
    if (!b) {
        fclose(f);
        return UF_ERR(err, UF_ENOMEM, &loc, "out of memory reading '%s' (%zu bytes)", path, n);
    }
    size_t got = n ? fread(b, 1, n, f) : 0;
    int bad = ferror(f);
    fclose(f);
    if (bad || got != n) {
        free(b);
        return UF_ERR(err, UF_EIO, &loc, "cannot read mesh file '%s'", path);
    }
    if (n == 0) {
        free(b);
        return UF_ERR(err, UF_EINVAL, &loc, "mesh file '%s' is empty", path);
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return 0;
}

void geo_scan_init(geo_scan *s, const char *buf, size_t len, const char *name, unsigned flags) {
    memset(s, 0, sizeof *s);
    /* a UTF-8 byte-order mark (Windows editors write one) is not part of the first line */
    if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB && (unsigned char)buf[2] == 0xBF)
        buf += 3, len -= 3;
    s->p = buf;
    s->end = buf + len;
    s->name = name;
    s->next_line = 1;
    s->flags = flags;
}

void geo_scan_free(geo_scan *s) {
    free(s->join);
    s->join = NULL;
    s->join_cap = 0;
}

/* One physical line [b, e) without its '\n' and a trailing '\r'. */
static void physical_line(geo_scan *s, const char **b, const char **e) {
    const char *nl = memchr(s->p, '\n', (size_t)(s->end - s->p));
    *b = s->p;
    *e = nl ? nl : s->end;
    s->p = nl ? nl + 1 : s->end;
    s->next_line++;
    if (*e > *b && (*e)[-1] == '\r') (*e)--;
}

static int continued(const geo_scan *s, const char *b, const char *e) {
    return (s->flags & GEO_SCAN_CONTINUATIONS) && e > b && e[-1] == '\\';
}

static int join_append(geo_scan *s, size_t *n, const char *b, const char *e, uf_error *err) {
    size_t k = (size_t)(e - b);
    if (*n + k + 1 > s->join_cap) {
        size_t cap = s->join_cap ? s->join_cap : 256;
        while (cap < *n + k + 1) cap *= 2;
        char *j = realloc(s->join, cap);
        if (!j) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory joining continued lines");
        s->join = j;
        s->join_cap = cap;
    }
    memcpy(s->join + *n, b, k);
    *n += k;
    s->join[*n] = '\0';
    return 0;
}

int geo_scan_line(geo_scan *s, const char **b, const char **e, int *line, uf_error *err) {
    if (s->p >= s->end) return 0;
    *line = s->next_line;
    physical_line(s, b, e);
    if (continued(s, *b, *e)) {
        /* a line ending in '\' continues on the next one; both are joined without the
         * backslash and the newline, as trimesh does (text.replace('\\\n', '')) */
        size_t n = 0;
        const char *pb = *b, *pe = *e;
        while (continued(s, pb, pe) && s->p < s->end) {
            if (join_append(s, &n, pb, pe - 1, err)) return UF_ENOMEM;
            physical_line(s, &pb, &pe);
        }
        if (continued(s, pb, pe)) pe--;
        if (join_append(s, &n, pb, pe, err)) return UF_ENOMEM;
        *b = s->join;
        *e = s->join + n;
    }
    if (s->flags & GEO_SCAN_HASH_COMMENTS) {
        const char *h = memchr(*b, '#', (size_t)(*e - *b));
        if (h) *e = h;
    }
    return 1;
}

static int is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

const char *geo_scan_token(const char **p, const char *e, size_t *len) {
    const char *q = *p;
    while (q < e && is_space(*q)) q++;
    const char *t = q;
    while (q < e && !is_space(*q)) q++;
    *len = (size_t)(q - t);
    *p = q;
    return t;
}

int geo_scan_double(const char *tok, size_t len, double *out) {
    if (len == 0 || len > 64) return -1;
    char tmp[72];
    memcpy(tmp, tok, len); /* a bounded copy: strtod must not look past the token */
    tmp[len] = '\0';
    char *end = NULL;
    errno = 0;
    double v = strtod(tmp, &end);
    if (end != tmp + len) return -1;
    *out = v; /* ERANGE: overflow gives ±HUGE_VAL (rejected later as non-finite), underflow 0 */
    return 0;
}

int geo_scan_int(const char *tok, size_t len, long long *out) {
    size_t i = 0;
    int neg = 0;
    if (len && (tok[0] == '-' || tok[0] == '+')) { neg = tok[0] == '-'; i = 1; }
    if (i == len) return -1;
    long long v = 0;
    for (; i < len; i++) {
        if (tok[i] < '0' || tok[i] > '9' || v > (1LL << 62) / 10) return -1;
        v = v * 10 + (tok[i] - '0');
        if (v > (1LL << 62)) return -1;
    }
    *out = neg ? -v : v;
    return 0;
}

static int tri_add(geo_tri_buf *t, long long a, long long b, long long c, const uf_loc *loc, uf_error *err) {
    if (t->nf >= (size_t)GEO_MESH_MAX_ELEMS)
        return UF_ERR(err, UF_EINVAL, loc, "more than %d faces", GEO_MESH_MAX_ELEMS);
    if (t->nf == t->cap) {
        size_t cap = t->cap ? t->cap * 2 : 1024;
        int32_t *F = realloc(t->F, cap * 3 * sizeof *F);
        if (!F) return UF_ERR(err, UF_ENOMEM, loc, "out of memory for %zu faces", cap);
        t->F = F;
        t->cap = cap;
    }
    int32_t *f = t->F + 3 * t->nf++;
    f[0] = (int32_t)a;
    f[1] = (int32_t)b;
    f[2] = (int32_t)c;
    return 0;
}

int geo_tri_push(geo_tri_buf *t, const long long *idx, int k, const uf_loc *loc, uf_error *err) {
    if (k == 4) {
        int rc = tri_add(t, idx[0], idx[1], idx[2], loc, err);
        return rc ? rc : tri_add(t, idx[2], idx[3], idx[0], loc, err);
    }
    for (int i = 1; i + 1 < k; i++) {
        int rc = tri_add(t, idx[0], idx[i], idx[i + 1], loc, err);
        if (rc) return rc;
    }
    return 0;
}

void geo_tri_free(geo_tri_buf *t) {
    free(t->F);
    memset(t, 0, sizeof *t);
}

int geo_scan_colours(const double *c, size_t n, uint8_t *out) {
    double mx = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(c[i]) || c[i] < 0 || c[i] > 255) return -1;
        if (c[i] > mx) mx = c[i];
    }
    int fractions = mx < 1.0 + 1e-8;
    for (size_t i = 0; i < n; i++) {
        double v = fractions ? nearbyint(c[i] * 255.0) : floor(c[i]);
        out[i] = (uint8_t)(v > 255 ? 255 : v);
    }
    return 0;
}
