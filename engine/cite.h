/* engine/cite.h: `unwrapflow cite RESULTS` — a methods paragraph for a paper, from a run's
 * provenance.json: what ran and in which order, the parameters that differ from each
 * stage's defaults (the schemas are in the registry), unwrapflow's version and commit, the
 * libraries' versions, the SHA-256 of the input files, of the workflow file and of the
 * provenance record, and the reference to cite for u-Unwrap3D's method.  Every number in
 * it is copied from the provenance (numbers in the provenance's own spelling). */
#ifndef UF_ENGINE_CITE_H
#define UF_ENGINE_CITE_H

#include "engine/registry.h"

struct cJSON;

/* The method u-Unwrap3D's authors ask users to cite (its preprint). */
extern const char uf_cite_reference[];
extern const char uf_cite_doi[];

/* The paragraph and the reference, as plain text (markdown = 0) or Markdown; prov_hex is
 * the SHA-256 of provenance.json (NULL: not named).  Caller frees; NULL: out of memory. */
char *uf_cite_text(const struct cJSON *prov, const char *prov_hex, const uf_registry *reg, int markdown);

#endif
