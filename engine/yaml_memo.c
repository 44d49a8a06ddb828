/* engine/yaml_memo.c: the binary form of a parsed YAML tree (see yaml_memo.h).
 *
 * Node record, little-endian fixed widths, then its text and children:
 *     u8 kind, plain, exact_cols, tagged, tag_type;  u32 line, col, len, n;
 *     scalar: len bytes of text (the NUL is not stored); map: n (key, value) node pairs;
 *     sequence: n nodes.
 * Reading checks every count against the bytes left, so a damaged memo fails cleanly. */
#include "engine/yaml_memo.h"

#include <errno.h>
#include <stdint.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "engine/fs.h"
#include "engine/hash.h"

#define YMEMO_MAGIC "unwrapflow ydoc v1\n"
enum { MAGIC_LEN = sizeof YMEMO_MAGIC - 1, HEAD = 5 + 4 * 4, MAX_DEPTH = 512 };
static const size_t kMaxBytes = (size_t)256 << 20; /* aliases can multiply a tree */

static void memo_path(const char *folder, const char *abs, char *out, size_t n) {
    uf_hash h;
    char hex[65];
    uf_hash_bytes(abs, strlen(abs), &h);
    uf_hash_hex(&h, hex);
    snprintf(out, n, "%s/%.32s.ydoc", folder, hex);
}

/* ---- reading ---- */

typedef struct rd { const unsigned char *p, *end; uf_arena *a; const char *file; } rd;

static uint32_t u32(const unsigned char *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uf_ynode *read_node(rd *r, int depth) {
    if (depth > MAX_DEPTH || (size_t)(r->end - r->p) < HEAD) return NULL;
    const unsigned char *h = r->p;
    r->p += HEAD;
    uf_ynode *n = uf_arena_alloc(r->a, sizeof *n);
    if (!n || h[0] > UF_YSEQ) return NULL;
    n->kind = h[0], n->plain = h[1], n->exact_cols = h[2], n->tagged = h[3], n->tag_type = h[4];
    n->loc.file = r->file;
    n->loc.line = (int)u32(h + 5), n->loc.col = (int)u32(h + 9);
    uint32_t len = u32(h + 13), count = u32(h + 17);
    if (n->kind == UF_YSCALAR) {
        if (count || len > (size_t)(r->end - r->p) || !(n->text = uf_arena_strndup(r->a, (const char *)r->p, len)))
            return NULL;
        n->len = len;
        r->p += len;
        return n;
    }
    if (len || count > (size_t)(r->end - r->p) / HEAD) return NULL; /* each child needs a header */
    n->n = count;
    if (n->kind == UF_YMAP) {
        if (!(n->pairs = uf_arena_alloc(r->a, (count ? count : 1) * sizeof *n->pairs))) return NULL;
        for (uint32_t i = 0; i < count; i++) {
            if (!(n->pairs[i].key = read_node(r, depth + 1)) || n->pairs[i].key->kind != UF_YSCALAR) return NULL;
            if (!(n->pairs[i].value = read_node(r, depth + 1))) return NULL;
        }
    } else {
        if (!(n->items = uf_arena_alloc(r->a, (count ? count : 1) * sizeof *n->items))) return NULL;
        for (uint32_t i = 0; i < count; i++)
            if (!(n->items[i] = read_node(r, depth + 1))) return NULL;
    }
    return n;
}

uf_ynode *uf_ymemo_get(const char *folder, const char *abs, const unsigned char sha256[32],
                       const char *file, uf_arena *arena) {
    char path[4200];
    memo_path(folder, abs, path, sizeof path);
    /* mapped, not read: the page cache's pages come in 16 at a time (fault-around), where a
     * malloc'd copy would cost a fault per 4 KiB */
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return NULL;
    struct stat sb;
    void *map = fstat(fd, &sb) == 0 && sb.st_size > MAGIC_LEN + 32 && (uintmax_t)sb.st_size < kMaxBytes
                    ? mmap(NULL, (size_t)sb.st_size, PROT_READ, MAP_PRIVATE, fd, 0)
                    : MAP_FAILED;
    if (map == MAP_FAILED) { close(fd); return NULL; }
    const char *text = map;
    size_t n = (size_t)sb.st_size;
    uf_ynode *root = NULL;
    if (memcmp(text, YMEMO_MAGIC, MAGIC_LEN) == 0 && memcmp(text + MAGIC_LEN, sha256, 32) == 0) {
        rd r = {(const unsigned char *)text + MAGIC_LEN + 32, (const unsigned char *)text + n, arena, file};
        root = read_node(&r, 0);
        if (r.p != r.end) root = NULL; /* trailing bytes: not ours */
    }
    munmap(map, n);
    /* a hit marks the memo as used for gc, once a day (the first hit of a day), as actions are */
    if (root && (long)(sb.st_mtim.tv_sec / 86400) != (long)(time(NULL) / 86400)) (void)futimens(fd, NULL);
    close(fd);
    return root; /* a failed read leaves some nodes in the arena; they are freed with it */
}

/* ---- writing ---- */

typedef struct wr { unsigned char *p; size_t n, cap; int bad; } wr;

static void put(wr *w, const void *s, size_t n) {
    if (w->bad) return;
    if (w->n + n > kMaxBytes) { w->bad = 1; return; }
    if (w->n + n > w->cap) {
        size_t cap = w->cap ? w->cap * 2 : 1 << 16;
        while (cap < w->n + n) cap *= 2;
        unsigned char *p = realloc(w->p, cap);
        if (!p) { w->bad = 1; return; }
        w->p = p, w->cap = cap;
    }
    memcpy(w->p + w->n, s, n);
    w->n += n;
}

static void put_u32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16), p[3] = (unsigned char)(v >> 24);
}

static void write_node(wr *w, const uf_ynode *n, int depth) {
    if (depth > MAX_DEPTH || n->origin || n->loc.line < 0 || n->loc.col < 0) { w->bad = 1; return; }
    unsigned char h[HEAD] = {n->kind, n->plain, n->exact_cols, n->tagged, n->tag_type};
    int scalar = n->kind == UF_YSCALAR;
    put_u32(h + 5, (uint32_t)n->loc.line);
    put_u32(h + 9, (uint32_t)n->loc.col);
    put_u32(h + 13, scalar ? n->len : 0);
    put_u32(h + 17, scalar ? 0 : n->n);
    put(w, h, HEAD);
    if (scalar) { put(w, n->text ? n->text : "", n->text ? n->len : 0); return; }
    for (unsigned i = 0; i < n->n && !w->bad; i++) {
        if (n->kind == UF_YMAP) {
            write_node(w, n->pairs[i].key, depth + 1);
            write_node(w, n->pairs[i].value, depth + 1);
        } else {
            write_node(w, n->items[i], depth + 1);
        }
    }
}

int uf_ymemo_put(const char *folder, const char *abs, const unsigned char sha256[32], const uf_ynode *root) {
    char path[4200];
    if (mkdir(folder, 0777) != 0 && errno != EEXIST) return -1;
    memo_path(folder, abs, path, sizeof path);
    wr w = {0};
    put(&w, YMEMO_MAGIC, MAGIC_LEN);
    put(&w, sha256, 32);
    write_node(&w, root, 0);
    int rc = -1;
    uf_error ignored = {0};
    /* no fsync: a memo lost to a power cut costs one parse */
    if (!w.bad && uf_fs_write_atomic(path, NULL, w.p, w.n, 0644, 0, &ignored) == 0) rc = 0;
    free(w.p);
    return rc;
}
