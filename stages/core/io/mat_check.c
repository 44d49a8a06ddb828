/* stages/core/io/mat_check.c: the MAT v5 element tree checked before matio (see mat_check.h).
 *
 * The file is mapped read-only; compressed variables are inflated into a buffer bounded by
 * a quarter of physical memory.  Recursion (struct fields) is bounded by kMaxDepth.
 */
#include "stages/core/io/mat_check.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

enum { kMatrix = 14, kCompressed = 15, kMaxDepth = 32, kMaxRank = 32, kMaxName = 1024 };

typedef struct walk {
    const char *path;
    int swap;      /* the file's byte order is not ours */
    size_t base;   /* file offset of buf[0], for messages (of the compressed element when inflated) */
    int inflated;  /* inside a compressed element */
    uf_error *err;
} walk;

typedef struct elem {
    uint32_t type;
    size_t nbytes, data, next; /* data offset, offset after the (padded) element */
} elem;

static uint32_t get32(const walk *w, const uint8_t *p) {
    uint32_t v;
    memcpy(&v, p, 4);
    return w->swap ? __builtin_bswap32(v) : v;
}

static int bad(const walk *w, size_t at, const char *what, const char *name) {
    return UF_ERR(w->err, UF_EINVAL, NULL, "'%s' is not a MAT file this can read: %s%s%s%s at byte %zu%s", w->path,
                  what, name ? " (variable '" : "", name ? name : "", name ? "')" : "", w->base + at,
                  w->inflated ? " of its compressed data" : "");
}

/* The element whose tag is at buf[off], inside [off, end). */
static int tag_at(const walk *w, const uint8_t *buf, size_t off, size_t end, elem *e, const char *name) {
    *e = (elem){0, 0, 0, 0};
    if (end < off || end - off < 8) return bad(w, off, "a tag runs past its container", name);
    uint32_t t = get32(w, buf + off);
    if (t >> 16) { /* small element: nbytes in the upper half, data in the tag's last 4 bytes */
        e->type = t & 0xFFFF, e->nbytes = t >> 16, e->data = off + 4, e->next = off + 8;
        if (e->nbytes > 4) return bad(w, off, "a small element holds more than 4 bytes", name);
        return 0;
    }
    e->type = t, e->nbytes = get32(w, buf + off + 4), e->data = off + 8;
    if (e->nbytes > end - e->data) return bad(w, off, "an element's size runs past its container", name);
    size_t padded = e->type == kCompressed ? e->nbytes : (e->nbytes + 7) / 8 * 8;
    e->next = padded > end - e->data ? end : e->data + padded;
    return 0;
}

/* Bytes per value of a numeric data type (miINT8 … miUINT64, miUTF8/16/32); 0 otherwise. */
static size_t type_size(uint32_t t) {
    static const unsigned char k[] = {0, 1, 1, 2, 2, 4, 4, 4, 0, 8, 0, 0, 8, 8, 0, 0, 1, 2, 4};
    return t < sizeof k ? k[t] : 0;
}

static int check_matrix(const walk *w, const uint8_t *buf, size_t off, size_t end, int depth, const char *outer);

/* The fields of a 1×1 struct: name length, names, one miMATRIX per field, within [off, end). */
static int check_struct(const walk *w, const uint8_t *buf, size_t off, size_t end, int depth, const char *name) {
    elem len = {0}, names = {0};
    int rc = tag_at(w, buf, off, end, &len, name);
    if (rc) return rc;
    if (len.type != 5 || len.nbytes != 4) return bad(w, off, "a struct's field-name length is not one int32", name);
    uint32_t L = get32(w, buf + len.data);
    if ((rc = tag_at(w, buf, len.next, end, &names, name))) return rc;
    if (names.type != 1) return bad(w, len.next, "a struct's field names are not int8", name);
    if (names.nbytes && (L == 0 || L > kMaxName || names.nbytes % L))
        return bad(w, len.next, "a struct's field names do not fit their length", name);
    size_t nfields = names.nbytes ? names.nbytes / L : 0, at = names.next;
    for (size_t i = 0; i < nfields; i++) {
        char field[kMaxName + 1];
        memcpy(field, buf + names.data + i * L, L);
        field[L] = 0;
        elem f;
        if ((rc = tag_at(w, buf, at, end, &f, field))) return rc;
        if (f.type != kMatrix) return bad(w, at, "a struct field is not a matrix element", field);
        if ((rc = check_matrix(w, buf, f.data, f.data + f.nbytes, depth + 1, field))) return rc;
        at = f.next;
    }
    return 0;
}

/* The contents [off, end) of one miMATRIX element; outer names it for messages until its own
 * name is read. */
static int check_matrix(const walk *w, const uint8_t *buf, size_t off, size_t end, int depth, const char *outer) {
    if (off == end) return 0; /* an empty element (MATLAB's empty cell content) */
    if (depth > kMaxDepth) return bad(w, off, "structs nest too deeply", outer);
    elem fl = {0}, dm = {0}, nm = {0}, data = {0};
    int rc = tag_at(w, buf, off, end, &fl, outer);
    if (rc) return rc;
    if (fl.type != 6 || fl.nbytes != 8) return bad(w, off, "a matrix's flags are not two uint32", outer);
    uint32_t flags = get32(w, buf + fl.data), cls = flags & 0xFF;
    if ((rc = tag_at(w, buf, fl.next, end, &dm, outer))) return rc;
    if (dm.type != 5 || dm.nbytes % 4 || dm.nbytes < 8 || dm.nbytes / 4 > kMaxRank)
        return bad(w, fl.next, "a matrix's dimensions are not 2 to 32 int32", outer);
    size_t count = 1, big = 0;
    for (size_t d = 0; d < dm.nbytes / 4; d++) {
        int32_t n = (int32_t)get32(w, buf + dm.data + 4 * d);
        if (n < 0) return bad(w, fl.next, "a matrix has a negative dimension", outer);
        if (n && count > SIZE_MAX / 16 / (size_t)n) big = 1;
        else count *= (size_t)n;
        if (!n) count = 0, big = 0;
    }
    if ((rc = tag_at(w, buf, dm.next, end, &nm, outer))) return rc;
    if (nm.type != 1 || nm.nbytes > kMaxName) return bad(w, dm.next, "a matrix's name is not int8 text", outer);
    char name[kMaxName + 1];
    memcpy(name, buf + nm.data, nm.nbytes);
    name[nm.nbytes] = 0;
    const char *who = nm.nbytes ? name : outer;
    if (big) return bad(w, fl.next, "a matrix's dimensions multiply past any file", who);
    if (cls == 2) {
        if (count != 1) return bad(w, fl.next, "a struct array (not a 1x1 struct)", who);
        return check_struct(w, buf, nm.next, end, depth, who);
    }
    static const char *const kRefused[] = {[1] = "a cell array", [3] = "an object", [5] = "a sparse matrix"};
    if (cls < 4 || cls == 5 || cls > 15)
        return bad(w, off, cls < sizeof kRefused / sizeof kRefused[0] && kRefused[cls] ? kRefused[cls]
                                                                                       : "a variable of an unsupported class",
                   who);
    if (flags & 0x800) return bad(w, off, "a complex variable", who);
    if (nm.next >= end && count == 0) return 0; /* an empty array without a data element */
    if ((rc = tag_at(w, buf, nm.next, end, &data, who))) return rc;
    size_t size = type_size(data.type);
    if (!size || (data.type >= 16 && cls != 4)) return bad(w, nm.next, "a data element of an unknown type", who);
    if (cls == 4 && data.type == 16) return 0; /* UTF-8 text: any number of bytes */
    if (data.nbytes / size < count) return bad(w, nm.next, "the data is shorter than the dimensions say", who);
    return 0;
}

/* Inflates a compressed element's zlib data into *out (malloc'ed, *n bytes), at most cap bytes. */
static int inflate_all(const walk *w, const uint8_t *in, size_t n_in, size_t at, size_t cap, uint8_t **out, size_t *n) {
    z_stream z;
    memset(&z, 0, sizeof z);
    if (inflateInit(&z) != Z_OK) return UF_ERR(w->err, UF_ENOMEM, NULL, "'%s': zlib could not start", w->path);
    size_t room = 65536, have = 0, used = 0;
    uint8_t *buf = malloc(room);
    int rc = buf ? 0 : UF_ERR(w->err, UF_ENOMEM, NULL, "out of memory inflating '%s'", w->path);
    while (!rc) {
        if (have == room) {
            if (room >= cap) { rc = bad(w, at, "a compressed variable inflates past a quarter of memory", NULL); break; }
            room = room > cap / 2 ? cap : 2 * room;
            uint8_t *nb = realloc(buf, room);
            if (!nb) { rc = UF_ERR(w->err, UF_ENOMEM, NULL, "out of memory inflating '%s'", w->path); break; }
            buf = nb;
        }
        size_t ain = n_in - used, aout = room - have;
        z.next_in = (Bytef *)in + used, z.avail_in = ain > (1u << 30) ? (1u << 30) : (uInt)ain;
        z.next_out = buf + have, z.avail_out = aout > (1u << 30) ? (1u << 30) : (uInt)aout;
        int zr = inflate(&z, Z_NO_FLUSH);
        have = (size_t)z.total_out, used = (size_t)z.total_in;
        if (zr == Z_STREAM_END) break;
        if (zr == Z_BUF_ERROR && used == n_in && have < room) rc = bad(w, at, "compressed data that ends early", NULL);
        else if (zr != Z_OK && zr != Z_BUF_ERROR) rc = bad(w, at, "compressed data zlib cannot read", NULL);
    }
    inflateEnd(&z);
    if (rc) { free(buf); return rc; }
    *out = buf, *n = have;
    return 0;
}

static int check_elements(walk *w, const uint8_t *buf, size_t size, size_t cap) {
    for (size_t off = 128; off < size;) {
        elem e;
        int rc = tag_at(w, buf, off, size, &e, NULL);
        if (rc) return rc;
        if (e.type == kMatrix) {
            if ((rc = check_matrix(w, buf, e.data, e.data + e.nbytes, 0, NULL))) return rc;
        } else if (e.type == kCompressed) {
            uint8_t *z = NULL;
            size_t nz = 0;
            if ((rc = inflate_all(w, buf + e.data, e.nbytes, off, cap, &z, &nz))) return rc;
            walk in = *w;
            in.base = off, in.inflated = 1;
            elem m;
            rc = tag_at(&in, z, 0, nz, &m, NULL);
            if (!rc && m.type != kMatrix) rc = bad(&in, 0, "compressed data that is not a matrix element", NULL);
            if (!rc) rc = check_matrix(&in, z, m.data, m.data + m.nbytes, 0, NULL);
            free(z);
            if (rc) return rc;
        } else {
            return bad(w, off, "an element that is not a variable", NULL);
        }
        off = e.next;
    }
    return 0;
}

int geo_mat_check(const char *path, uf_error *err) {
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return UF_ERR(err, UF_EIO, NULL, "cannot open '%s': %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return UF_ERR(err, UF_EIO, NULL, "'%s' is not a regular file", path);
    }
    size_t size = (size_t)st.st_size;
    walk w = {path, 0, 0, 0, err};
    if (size < 128) {
        close(fd);
        return bad(&w, size, "shorter than the 128-byte header", NULL);
    }
    const uint8_t *buf = mmap(NULL, size, PROT_READ, MAP_PRIVATE, fd, 0);
    close(fd);
    if (buf == MAP_FAILED) return UF_ERR(err, UF_EIO, NULL, "cannot read '%s': %s", path, strerror(errno));
    int rc = 0;
    if (buf[126] == 'I' && buf[127] == 'M') w.swap = 0;
    else if (buf[126] == 'M' && buf[127] == 'I') w.swap = 1;
    else rc = bad(&w, 126, "no MAT v5 header (endian mark 'IM' or 'MI'; v4 files are not read)", NULL);
    uint16_t ver = 0;
    if (!rc) {
        memcpy(&ver, buf + 124, 2);
        if (w.swap) ver = __builtin_bswap16(ver);
        if (ver != 0x0100 && ver != 0x0200) rc = bad(&w, 124, "a header version other than 0x0100 (v5) or 0x0200 (v7.3)", NULL);
    }
    if (!rc && ver == 0x0100) {
        long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGE_SIZE);
        size_t cap = pages > 0 && psize > 0 ? (size_t)pages / 4 * (size_t)psize : (size_t)1 << 30;
        rc = check_elements(&w, buf, size, cap);
    }
    munmap((void *)buf, size);
    return rc;
}
