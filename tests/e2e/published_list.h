/* tests/e2e/published_list.h: the seed workflow's published bytes and cache keys, held to a
 * kept list (tests/data/published/<stem>.sha256 and <stem>.keys).
 *
 * A refactor (a moved kernel, a new build flag, a generated table) must not change what a user
 * gets: every published file has the SHA-256 in the list, no file is published that the list
 * does not name, and every stage's cache key is the listed one (so old caches still hit).  A
 * file listed with '-' for its hash is only checked to be there (none is now: the records no
 * longer hold wall times).
 *
 * When a change is meant to change outputs (a stage's version bump, a fix), regenerate the
 * lists and say so in the commit:
 *     UF_UPDATE_PUBLISHED=1 ctest -R bleb_cell_workflow_test */
#ifndef UF_TESTS_E2E_PUBLISHED_LIST_H
#define UF_TESTS_E2E_PUBLISHED_LIST_H

/* Checks the results folder `results` (with its provenance.json) against the lists named
 * `stem`; failures are reported through tests/test.h. */
void uf_check_published(const char *results, const char *stem);

#endif
