/* engine/strmap.h: string → index hash map (open addressing), for linear-time look-ups of
 * stage ids, keys and paths while loading a workflow.
 *
 * Keys are borrowed (the caller keeps them alive and unchanged while the map is used);
 * values are size_t.  The map never iterates, so its layout never leaks into output order.
 */
#ifndef UF_ENGINE_STRMAP_H
#define UF_ENGINE_STRMAP_H

#include <stddef.h>

typedef struct uf_strmap {
    const char **keys;  /* capacity slots, NULL = empty */
    size_t *vals;
    size_t cap, n;      /* cap is a power of two, kept ≥ 2n */
} uf_strmap;

/* Initialises an empty map sized for about `expect` keys; returns 0 or -1 (no memory). */
int uf_strmap_init(uf_strmap *m, size_t expect);
void uf_strmap_free(uf_strmap *m); /* frees the slots, not the keys; accepts NULL */

/* Inserts key → val unless the key is present; returns 1 if inserted, 0 if it was
 * present (then *old, when non-NULL, gets its value), -1 when out of memory. */
int uf_strmap_put(uf_strmap *m, const char *key, size_t val, size_t *old);
/* Inserts key → val, or gives a present key the value val; 0, or -1 when out of memory. */
int uf_strmap_set(uf_strmap *m, const char *key, size_t val);
/* Looks key up; returns 1 and sets *val when found, else 0. */
int uf_strmap_get(const uf_strmap *m, const char *key, size_t *val);

#endif
