/* base/error.c: uf_error set/format.
 *
 * Formatting reads the user's file again to quote the offending line; this happens only on
 * the error path, so the normal path pays nothing for locations beyond two ints.
 */
#include "base/error.h"

#include <stdio.h>
#include <string.h>

void uf_error_clear(uf_error *err) {
    if (!err) return;
    memset(err, 0, sizeof *err);
}

int uf_error_set_(uf_error *err, const char *src_file, int src_line, uf_status code,
                  const uf_loc *loc, const char *fmt, ...) {
    if (!err || err->code != UF_OK) return code;
    err->code = code;
    err->src_file = src_file;
    err->src_line = src_line;
    if (loc && loc->file) {
        snprintf(err->file, sizeof err->file, "%s", loc->file);
        err->where.file = err->file;
        err->where.line = loc->line;
        err->where.col = loc->col;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    return code;
}

void uf_error_context(uf_error *err, const char *fmt, ...) {
    if (!err || err->context[0]) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->context, sizeof err->context, fmt, ap);
    va_end(ap);
}

void uf_error_hint(uf_error *err, const char *fmt, ...) {
    if (!err || err->hint[0]) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->hint, sizeof err->hint, fmt, ap);
    va_end(ap);
}

/* Reads line `line` (1-based) of `path` into out; returns 0 if found. */
static int read_line(const char *path, int line, char *out, size_t size) {
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    int cur = 1, c;
    size_t n = 0;
    while (cur < line && (c = fgetc(f)) != EOF)
        if (c == '\n') cur++;
    if (cur != line) { fclose(f); return -1; }
    while ((c = fgetc(f)) != EOF && c != '\n' && c != '\r')
        if (n + 1 < size) out[n++] = (char)c;
    out[n] = '\0';
    fclose(f);
    return 0;
}

char *uf_error_format(const uf_error *err, char *buf, size_t size) {
    if (!buf || size == 0) return buf;
    buf[0] = '\0';
    if (!err || err->code == UF_OK) return buf;
    size_t n = 0;
#define PUT(...)                                                                 \
    do {                                                                         \
        int k_ = snprintf(buf + n, n < size ? size - n : 0, __VA_ARGS__);        \
        if (k_ > 0) n += (size_t)k_;                                             \
        if (n >= size) n = size - 1;                                             \
    } while (0)
    if (err->where.file && err->where.line > 0) {
        if (err->where.col > 0) PUT("%s:%d:%d: ", err->where.file, err->where.line, err->where.col);
        else PUT("%s:%d: ", err->where.file, err->where.line);
    } else if (err->where.file) {
        PUT("%s: ", err->where.file);
    }
    if (err->context[0]) PUT("%s: ", err->context);
    PUT("%s\n", err->msg);
    char line[512];
    if (err->where.file && err->where.line > 0 &&
        read_line(err->where.file, err->where.line, line, sizeof line) == 0) {
        PUT("  %s\n", line);
        if (err->where.col > 0) {
            PUT("  ");
            for (int i = 1; i < err->where.col && i < (int)sizeof line; i++)
                PUT("%c", line[i - 1] == '\t' ? '\t' : ' ');
            PUT("^\n");
        }
    }
    if (err->hint[0]) PUT("  note: %s\n", err->hint);
#undef PUT
    return buf;
}

const char *uf_status_name(uf_status code) {
    switch (code) {
    case UF_OK: return "ok";
    case UF_EINVAL: return "invalid input";
    case UF_EIO: return "i/o error";
    case UF_ENOMEM: return "out of memory";
    case UF_ENUMERIC: return "numerical failure";
    case UF_ENOTBUILT: return "not built";
    case UF_ESTAGE: return "stage failed";
    case UF_ECANCEL: return "cancelled";
    case UF_ENOSPC: return "no space left on device";
    case UF_EINTERNAL: return "internal error";
    case UF_EBADINPUT: return "unusable input file";
    }
    return "unknown error";
}
