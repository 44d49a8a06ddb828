/* engine/hash.h: SHA-256 (libcrypto's) and canonical JSON.
 *
 * Canonical JSON is the byte form a cache key is hashed from: object keys sorted by
 * byte order (strcmp), no whitespace, strings with minimal JSON escapes (only '"', '\\'
 * and control characters; other bytes, UTF-8 included, are copied as they are), integers
 * as integers and other numbers in their shortest round-trip form, independent of the C
 * locale.  Two values that compare equal give the same bytes.
 *
 * Numbers: a finite value that is integral with |v| < 2^53 prints as an integer ("-0" is
 * "0"); any other finite value prints with the fewest of 15, 16 or 17 significant digits
 * that strtod reads back to the same double, the exponent written without '+' or leading
 * zeros ("1e-05" becomes "1e-5").  NaN and infinities have no JSON form: uf_json_canonical
 * writes them as null (so it never fails on content), while the strict form and hashing
 * refuse them with UF_EINVAL, so a cache key can never conflate NaN with null.  The same
 * holds for cJSON "raw" items and, in objects, duplicate keys (uf_json_canonical writes
 * both, in their original order; the strict form refuses). */
#ifndef UF_ENGINE_HASH_H
#define UF_ENGINE_HASH_H

#include <stddef.h>

#include "base/error.h"
#include "base/numfmt.h"

struct cJSON;

typedef struct uf_hash {
    unsigned char b[32];
} uf_hash;

/* Lowercase hex, 64 characters plus NUL. */
void uf_hash_hex(const uf_hash *h, char out[65]);
/* Parses 64 hex characters; returns 0, or UF_EINVAL for anything else. */
int uf_hash_from_hex(const char *hex, uf_hash *out);
int uf_hash_equal(const uf_hash *a, const uf_hash *b);

/* SHA-256 of n bytes.  libcrypto cannot fail here short of a broken installation; if it
 * does, *out is all zeros (a hash no real content has). */
void uf_hash_bytes(const void *data, size_t n, uf_hash *out);
/* Streams the file through SHA-256 (1 MiB reads, sequential read-ahead advised; runs at
 * libcrypto's own speed, 1.3-1.4 GB/s on this machine); UF_EIO / UF_ENOMEM naming the path
 * on failure. */
int uf_hash_file(const char *path, uf_hash *out, uf_error *err);
/* The same for an open file, read from its current offset to the end; `path` is only for
 * messages.  Does not close fd. */
int uf_hash_fd(int fd, const char *path, uf_hash *out, uf_error *err);

/* Numbers are written by uf_json_number (base/numfmt.h), as every canonical writer does. */

/* Canonical JSON text of `v` (caller frees with free()); NULL only when out of memory. */
char *uf_json_canonical(const struct cJSON *v);
/* The strict form: NULL with UF_EINVAL naming the offending key path ("'params.w[1]' has no
 * canonical JSON form", the hint saying why) for NaN/inf, raw items and duplicate keys;
 * UF_ENOMEM when out of memory.  Caller frees with free(). */
char *uf_json_canonical_strict(const struct cJSON *v, uf_error *err);
/* SHA-256 of uf_json_canonical_strict(v); fails as it does. */
int uf_hash_json(const struct cJSON *v, uf_hash *out, uf_error *err);

#endif
