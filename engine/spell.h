/* engine/spell.h: "did you mean ...?" — the closest valid name to a misspelt one.
 *
 * Distance is the optimal-string-alignment edit distance (insert, delete, substitute, swap
 * two neighbours, each 1), as ninja's SpellcheckString does with Levenshtein; a candidate
 * is offered only when it is close enough to be a plausible typo: distance ≤ 1 + len/4,
 * capped at 3 (len = length of the misspelt word). */
#ifndef UF_ENGINE_SPELL_H
#define UF_ENGINE_SPELL_H

#include <stddef.h>

/* Edit distance between a and b, or `limit` + 1 as soon as it must exceed `limit`. */
size_t uf_spell_distance(const char *a, const char *b, size_t limit);

/* The candidate closest to `word` (first in the given order on ties), or NULL when none is
 * plausible.  Returns one of the `cands` pointers (borrowed); NULL entries are skipped. */
const char *uf_spell_closest(const char *word, const char *const *cands, size_t n);

/* Fills `buf` with the candidates joined as "'a', 'b', 'c'" (truncated with ", ..." when
 * out of room); returns buf. */
char *uf_spell_list(const char *const *cands, size_t n, char *buf, size_t size);

#endif
