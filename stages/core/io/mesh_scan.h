/* stages/core/io/mesh_scan.h: the shared scanner under the mesh readers (internal to uf_io).
 *
 * The readers work on a whole file in memory, NUL-terminated (geo_scan_file).  Text formats
 * are read one logical line at a time with geo_scan_line, which tracks the 1-based physical
 * line number for error locations, strips the '\r' of CRLF, cuts a '#' comment when asked,
 * and joins backslash-continued lines (OBJ) into a scratch buffer.  Numbers are parsed from
 * whitespace-delimited tokens with strtod under the "C" numeric locale (the library never
 * calls setlocale).  Polygons are fan-triangulated into a growable face buffer with the
 * one triangulation every reader shares (trimesh's):
 *     3 corners  (p0,p1,p2)
 *     4 corners  (p0,p1,p2), (p2,p3,p0)
 *     k ≥ 5      (p0,p1,p2), (p0,p2,p3), …, (p0,p(k−2),p(k−1))
 */
#ifndef UF_STAGES_CORE_IO_MESH_SCAN_H
#define UF_STAGES_CORE_IO_MESH_SCAN_H

#include <stddef.h>
#include <stdint.h>

#include "base/error.h"

/* Reads the file at `path` into *buf (len bytes + a NUL; caller frees with free()).
 * UF_EIO when it cannot be read, UF_EINVAL when it is empty. */
int geo_scan_file(const char *path, char **buf, size_t *len, uf_error *err);

enum { GEO_SCAN_HASH_COMMENTS = 1, GEO_SCAN_CONTINUATIONS = 2 };

typedef struct geo_scan {
    const char *p, *end;  /* unread part of the buffer (end points at its NUL) */
    const char *name;     /* file name for errors (borrowed) */
    int next_line;        /* physical line number of *p */
    unsigned flags;       /* GEO_SCAN_* */
    char *join;           /* scratch for continued lines (owned; free with geo_scan_free) */
    size_t join_cap;
} geo_scan;

/* Starts a scan of buf[0..len) (a UTF-8 byte-order mark at its start is skipped). */
void geo_scan_init(geo_scan *s, const char *buf, size_t len, const char *name, unsigned flags);
void geo_scan_free(geo_scan *s);
/* Next logical line as [*b, *e) with its first physical line in *line; returns 1, or 0 at
 * the end of the buffer, or UF_ENOMEM.  The bytes stay valid until the next call. */
int geo_scan_line(geo_scan *s, const char **b, const char **e, int *line, uf_error *err);

/* Next whitespace-delimited token of [*p, e): returns its start and sets *len (0 at the end
 * of the line) and advances *p past it. */
const char *geo_scan_token(const char **p, const char *e, size_t *len);
/* Parses a whole token as a finite or non-finite double; returns 0, or -1 if the token is
 * not a number.  The token must be followed by a byte that cannot continue a number. */
int geo_scan_double(const char *tok, size_t len, double *out);
/* Parses a whole token as a decimal integer (optional sign) with |value| ≤ 2^62; 0 or -1. */
int geo_scan_int(const char *tok, size_t len, long long *out);

/* A growable array of triangles (0-based int32 corners). */
typedef struct geo_tri_buf {
    int32_t *F;
    size_t nf, cap;  /* triangles used / allocated */
} geo_tri_buf;

/* Appends the triangulation of the polygon idx[0..k-1] (k ≥ 3, indices already checked to be
 * in [0, INT32_MAX]); UF_EINVAL past GEO_MESH_MAX_ELEMS faces (with loc), UF_ENOMEM. */
int geo_tri_push(geo_tri_buf *t, const long long *idx, int k, const uf_loc *loc, uf_error *err);
void geo_tri_free(geo_tri_buf *t);

/* Converts colour channels read as numbers to uint8 the way trimesh's to_rgba does: when
 * every value is ≤ 1 + 1e-8 they are fractions and become round(255·c) (half to even);
 * otherwise they must be in [0, 255] and are truncated.  `c` holds n values; out n bytes.
 * Returns 0, or -1 when a value is negative, non-finite or above 255. */
int geo_scan_colours(const double *c, size_t n, uint8_t *out);

#endif
