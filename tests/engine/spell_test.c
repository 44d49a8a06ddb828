/* tests/engine/spell_test.c: edit distance against a brute-force recursion, and which
 * names are offered as "did you mean". */
#include "engine/spell.h"

#include <stdlib.h>
#include <string.h>

#include "tests/test.h"

/* Optimal string alignment distance by plain recursion (exponential; short strings only). */
static size_t osa(const char *a, size_t na, const char *b, size_t nb) {
    if (!na) return nb;
    if (!nb) return na;
    size_t best = osa(a, na - 1, b, nb) + 1;
    size_t v = osa(a, na, b, nb - 1) + 1;
    if (v < best) best = v;
    v = osa(a, na - 1, b, nb - 1) + (a[na - 1] != b[nb - 1]);
    if (v < best) best = v;
    if (na > 1 && nb > 1 && a[na - 1] == b[nb - 2] && a[na - 2] == b[nb - 1]) {
        v = osa(a, na - 2, b, nb - 2) + 1;
        if (v < best) best = v;
    }
    return best;
}

static void distance_should_match_known_values(void) {
    CHECK_INT(uf_spell_distance("kitten", "sitting", 10), 3);
    CHECK_INT(uf_spell_distance("dleta", "delta", 10), 1); /* a swap costs one */
    CHECK_INT(uf_spell_distance("", "abc", 10), 3);
    CHECK_INT(uf_spell_distance("same", "same", 0), 0);
    CHECK_INT(uf_spell_distance("kitten", "sitting", 2), 3); /* capped at limit + 1 */
    CHECK_INT(uf_spell_distance("a", "abcdefgh", 3), 4);
}

static void distance_should_match_brute_force_on_random_words(void) {
    unsigned s = 12345;
    for (int t = 0; t < 2000; t++) {
        char a[8], b[8];
        size_t na, nb;
        s = s * 1103515245u + 12345u, na = (s >> 16) % 7;
        s = s * 1103515245u + 12345u, nb = (s >> 16) % 7;
        for (size_t i = 0; i < na; i++) s = s * 1103515245u + 12345u, a[i] = (char)('a' + (s >> 16) % 3);
        for (size_t i = 0; i < nb; i++) s = s * 1103515245u + 12345u, b[i] = (char)('a' + (s >> 16) % 3);
        a[na] = b[nb] = '\0';
        size_t want = osa(a, na, b, nb), limit = (size_t)t % 5;
        size_t got = uf_spell_distance(a, b, limit);
        if (want <= limit) CHECK_INT(got, want);
        else CHECK_INT(got, limit + 1);
    }
}

static void closest_should_offer_only_plausible_typos(void) {
    const char *params[] = {"max_iter", "delta", "conformalize", "robust_L", "solver"};
    CHECK_STR(uf_spell_closest("dleta", params, 5), "delta");
    CHECK_STR(uf_spell_closest("maxiter", params, 5), "max_iter");
    CHECK_STR(uf_spell_closest("conformalise", params, 5), "conformalize");
    CHECK(uf_spell_closest("pad", params, 5) == NULL);
    CHECK(uf_spell_closest("delta", params, 5) == NULL); /* the word itself is not a typo */
    const char *ties[] = {"bat", "cat"};
    CHECK_STR(uf_spell_closest("hat", ties, 2), "bat");
    const char *stages[] = {"read_mesh", NULL, "measure_props_trimesh"};
    CHECK_STR(uf_spell_closest("read_mseh", stages, 3), "read_mesh");
}

static void list_should_quote_and_truncate(void) {
    const char *names[] = {"a", "bb", "ccc"};
    char buf[64];
    CHECK_STR(uf_spell_list(names, 3, buf, sizeof buf), "'a', 'bb', 'ccc'");
    char small[16];
    CHECK_STR(uf_spell_list(names, 3, small, sizeof small), "'a', 'bb', ...");
    char tiny[12];
    CHECK_STR(uf_spell_list(names, 3, tiny, sizeof tiny), "'a', ...");
}

int main(void) {
    UF_RUN(distance_should_match_known_values);
    UF_RUN(distance_should_match_brute_force_on_random_words);
    UF_RUN(closest_should_offer_only_plausible_typos);
    UF_RUN(list_should_quote_and_truncate);
    return uf_test_done();
}
