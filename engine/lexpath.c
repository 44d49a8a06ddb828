/* engine/lexpath.c: lexical absolute/normalised paths. */
#include "engine/lexpath.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Normalises `s` (absolute when it starts with '/') into a fresh string.  Sets *climbed
 * when a ".." had nothing left to remove. */
static char *normalise(const char *s, int *climbed) {
    size_t n = strlen(s);
    char *out = malloc(n + 2);
    if (!out) return NULL;
    int abs = s[0] == '/';
    size_t len = 0; /* out holds the kept components joined by '/', after a leading '/' */
    if (abs) out[len++] = '/';
    size_t base = len;
    for (size_t i = 0; i < n;) {
        while (i < n && s[i] == '/') i++;
        size_t j = i;
        while (j < n && s[j] != '/') j++;
        size_t k = j - i;
        if (k == 0 || (k == 1 && s[i] == '.')) {
        } else if (k == 2 && s[i] == '.' && s[i + 1] == '.') {
            if (len == base) {
                *climbed = 1;
            } else {
                while (len > base && out[len - 1] != '/') len--;
                if (len > base) len--; /* the separator */
            }
        } else {
            if (len > base) out[len++] = '/';
            memcpy(out + len, s + i, k);
            len += k;
        }
        i = j;
    }
    out[len] = '\0';
    return out;
}

char *uf_path_absolute(const char *dir, const char *path) {
    int climbed = 0;
    if (path[0] == '/') return normalise(path, &climbed);
    size_t nd = strlen(dir), np = strlen(path);
    char *joined = malloc(nd + np + 2);
    if (!joined) return NULL;
    memcpy(joined, dir, nd);
    joined[nd] = '/';
    memcpy(joined + nd + 1, path, np + 1);
    char *out = normalise(joined, &climbed);
    free(joined);
    return out;
}

char *uf_path_dirname(const char *abs) {
    const char *slash = strrchr(abs, '/');
    size_t n = slash && slash != abs ? (size_t)(slash - abs) : 1;
    char *out = malloc(n + 1);
    if (!out) return NULL;
    memcpy(out, slash ? abs : "/", n);
    out[n] = '\0';
    return out;
}

char *uf_path_cwd(void) {
    char *cwd = getcwd(NULL, 0);
    return cwd ? cwd : strdup("/");
}

int uf_path_relative(const char *path, char **out) {
    *out = NULL;
    if (path[0] == '/' || path[0] == '\0') return 1;
    int climbed = 0;
    char *p = normalise(path, &climbed);
    if (!p) return -1;
    if (climbed || p[0] == '\0') {
        free(p);
        return 1;
    }
    *out = p;
    return 0;
}

const char *uf_text_short(const char *s, char *buf, size_t n) {
    size_t len = strlen(s), head = 56, tail = len - 56;
    if (len <= 120 || n < 120) return s;
    while (head > 0 && ((unsigned char)s[head] & 0xC0) == 0x80) head--; /* whole UTF-8 characters */
    while (tail < len && ((unsigned char)s[tail] & 0xC0) == 0x80) tail++;
    memcpy(buf, s, head);
    memcpy(buf + head, "...", 3);
    memcpy(buf + head + 3, s + tail, len - tail);
    buf[head + 3 + len - tail] = '\0';
    return buf;
}
