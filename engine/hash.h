/* engine/hash.h: SHA-256 (through libcrypto's EVP) and canonical JSON.
 *
 * Canonical JSON is the byte form a cache key is hashed from: object keys sorted by
 * byte order, no whitespace, strings with minimal JSON escapes, integers as integers and
 * other numbers in their shortest round-trip form ("%.17g" trimmed), independent of the
 * C locale.  Two values that compare equal give the same bytes. */
#ifndef UF_ENGINE_HASH_H
#define UF_ENGINE_HASH_H

#include <stddef.h>

#include "engine/error.h"

struct cJSON;

typedef struct uf_hash {
    unsigned char b[32];
} uf_hash;

/* Lowercase hex, 64 characters plus NUL. */
void uf_hash_hex(const uf_hash *h, char out[65]);
/* Parses 64 hex characters; returns 0, or UF_EINVAL for anything else. */
int uf_hash_from_hex(const char *hex, uf_hash *out);
int uf_hash_equal(const uf_hash *a, const uf_hash *b);

void uf_hash_bytes(const void *data, size_t n, uf_hash *out);
/* Streams the file through SHA-256 (large reads; ≥ 1 GB/s on this machine). */
int uf_hash_file(const char *path, uf_hash *out, uf_error *err);

/* Canonical JSON text of `v` (caller frees with free()); NULL only when out of memory. */
char *uf_json_canonical(const struct cJSON *v);
/* SHA-256 of uf_json_canonical(v). */
int uf_hash_json(const struct cJSON *v, uf_hash *out, uf_error *err);

#endif
