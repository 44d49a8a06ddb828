/* engine/wf_metadata.h: a workflow's optional `metadata:` block (internal to the loader).
 *
 * What the project cannot know about a run and a repository wants (who wrote the workflow,
 * under which licence its results are published, who runs it), said once in the workflow
 * file and carried into the provenance and the RO-Crate (docs/workflow-format.md, Metadata):
 *     metadata:
 *       license: CC-BY-4.0                  # SPDX identifier or http(s) URL
 *       version: "1.2"                      # of the workflow (string or number)
 *       url: https://example.org/wf         # where the workflow is published
 *       keywords: [cell surface, blebs]
 *       authors: [{name: ..., orcid: 0000-0002-1825-0097, affiliation: ..., email: ...}]
 *       agent: {name: ..., orcid: ...}      # the person who runs it
 *       date_created: 2026-12-22            # when the workflow was written (ISO 8601 date)
 *       publisher: {name: ..., orcid: ...}  # who publishes its description (Bioschemas' sdPublisher)
 * The result is a cJSON object with the keys that were given, in the order above (not the
 * file's), so the provenance is the same whatever order the file uses; an ORCID iD is
 * stored as its 16 characters (a https://orcid.org/ prefix is removed) after its check
 * digit is verified.  Every problem is an error at the offending node, with the closest
 * valid key suggested for an unknown one.
 */
#ifndef UF_ENGINE_WF_METADATA_H
#define UF_ENGINE_WF_METADATA_H

#include "base/error.h"
#include "engine/yaml_doc.h"

struct cJSON;

/* The block `node` (a mapping; a null scalar gives an empty object) as JSON into *out
 * (caller frees with cJSON_Delete); 0, or UF_EINVAL / UF_ENOMEM with err set. */
int uf_wf_metadata_build(const uf_ynode *node, struct cJSON **out, uf_error *err);

#endif
