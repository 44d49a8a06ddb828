/* engine/strmap.c: string → index hash map (FNV-1a, linear probing, load ≤ 1/2). */
#include "engine/strmap.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t fnv1a(const char *s) {
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

static int alloc_slots(uf_strmap *m, size_t cap) {
    m->keys = calloc(cap, sizeof *m->keys);
    m->vals = calloc(cap, sizeof *m->vals);
    if (!m->keys || !m->vals) {
        free(m->keys), free(m->vals);
        m->keys = NULL, m->vals = NULL;
        return -1;
    }
    m->cap = cap;
    return 0;
}

int uf_strmap_init(uf_strmap *m, size_t expect) {
    size_t cap = 16;
    while (cap < 2 * expect + 2) cap *= 2;
    m->n = 0;
    return alloc_slots(m, cap);
}

void uf_strmap_free(uf_strmap *m) {
    if (!m) return;
    free(m->keys), free(m->vals);
    memset(m, 0, sizeof *m);
}

/* Slot holding `key`, or the empty slot where it would go. */
static size_t find_slot(const uf_strmap *m, const char *key) {
    size_t mask = m->cap - 1, i = (size_t)fnv1a(key) & mask;
    while (m->keys[i] && strcmp(m->keys[i], key) != 0) i = (i + 1) & mask;
    return i;
}

static int grow(uf_strmap *m) {
    uf_strmap old = *m;
    if (alloc_slots(m, old.cap * 2) != 0) {
        *m = old;
        return -1;
    }
    for (size_t i = 0; i < old.cap; i++)
        if (old.keys[i]) {
            size_t j = find_slot(m, old.keys[i]);
            m->keys[j] = old.keys[i];
            m->vals[j] = old.vals[i];
        }
    free(old.keys), free(old.vals);
    return 0;
}

int uf_strmap_put(uf_strmap *m, const char *key, size_t val, size_t *old) {
    size_t i = find_slot(m, key);
    if (m->keys[i]) {
        if (old) *old = m->vals[i];
        return 0;
    }
    if (2 * (m->n + 1) > m->cap) {
        if (grow(m) != 0) return -1;
        i = find_slot(m, key);
    }
    m->keys[i] = key;
    m->vals[i] = val;
    m->n++;
    return 1;
}

int uf_strmap_set(uf_strmap *m, const char *key, size_t val) {
    size_t old;
    int put = uf_strmap_put(m, key, val, &old);
    if (put == 0) m->vals[find_slot(m, key)] = val;
    return put < 0 ? -1 : 0;
}

int uf_strmap_get(const uf_strmap *m, const char *key, size_t *val) {
    if (!m->cap) return 0;
    size_t i = find_slot(m, key);
    if (!m->keys[i]) return 0;
    if (val) *val = m->vals[i];
    return 1;
}
