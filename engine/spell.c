/* engine/spell.c: edit distance and closest-name suggestions.
 *
 * Three rows of the dynamic-programming table (the transposition term needs row i-2);
 * names are short (< 64 bytes), longer ones are compared on their first 63. */
#include "engine/spell.h"

#include <stdio.h>
#include <string.h>

enum { kMaxLen = 64 };

/* d[i][j] = min(d[i-1][j] + 1, d[i][j-1] + 1, d[i-1][j-1] + (a_i != b_j),
 *               d[i-2][j-2] + 1 if a_i = b_{j-1} and a_{i-1} = b_j)            */
size_t uf_spell_distance(const char *a, const char *b, size_t limit) {
    size_t na = strlen(a), nb = strlen(b);
    if (na >= kMaxLen) na = kMaxLen - 1;
    if (nb >= kMaxLen) nb = kMaxLen - 1;
    if ((na > nb ? na - nb : nb - na) > limit) return limit + 1;
    size_t r0[kMaxLen], r1[kMaxLen], r2[kMaxLen];
    size_t *pp = r0, *prev = r1, *cur = r2;
    for (size_t j = 0; j <= nb; j++) prev[j] = j;
    for (size_t i = 1; i <= na; i++) {
        cur[0] = i;
        size_t row_min = cur[0];
        for (size_t j = 1; j <= nb; j++) {
            size_t v = prev[j - 1] + (a[i - 1] != b[j - 1]);
            if (prev[j] + 1 < v) v = prev[j] + 1;
            if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && pp[j - 2] + 1 < v)
                v = pp[j - 2] + 1;
            cur[j] = v;
            if (v < row_min) row_min = v;
        }
        if (row_min > limit) return limit + 1;
        size_t *t = pp;
        pp = prev, prev = cur, cur = t;
    }
    return prev[nb] > limit ? limit + 1 : prev[nb];
}

const char *uf_spell_closest(const char *word, const char *const *cands, size_t n) {
    size_t len = strlen(word), limit = 1 + len / 4;
    if (limit > 3) limit = 3;
    const char *best = NULL;
    size_t best_d = limit + 1;
    for (size_t i = 0; i < n; i++) {
        if (!cands[i] || strcmp(cands[i], word) == 0) continue;
        size_t d = uf_spell_distance(word, cands[i], best_d - 1 < limit ? best_d - 1 : limit);
        if (d < best_d) best_d = d, best = cands[i];
        if (best_d == 1) break;
    }
    return best;
}

char *uf_spell_list(const char *const *cands, size_t n, char *buf, size_t size) {
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < n; i++) {
        if (!cands[i]) continue;
        size_t need = strlen(cands[i]) + 4 + 5; /* quotes, ", " and room for ", ..." */
        if (used + need >= size) {
            snprintf(buf + used, size - used, "%s...", used ? ", " : "");
            break;
        }
        used += (size_t)snprintf(buf + used, size - used, "%s'%s'", used ? ", " : "", cands[i]);
    }
    return buf;
}
