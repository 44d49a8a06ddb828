/* tests/engine/wf_metadata_test.c: the workflow file's optional `metadata:` block
 * (engine/wf_metadata.c): what it keeps, in which order, through vars and extends, and the
 * exact text and place of each of its errors. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/workflow.h"
#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

#define STAGES "stages:\n  surface:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"

static void metadata_should_be_kept_in_a_fixed_order_with_vars_substituted(void) {
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = wf_load_text("vars: {lab: Danuser Lab}\n"
                                   "metadata:\n"
                                   "  agent: {name: Grace Hopper}\n"
                                   "  authors:\n"
                                   "    - {name: Ada Lovelace, orcid: 'https://orcid.org/0000-0002-1825-0097', affiliation: \"${lab}\"}\n"
                                   "    - {name: Alan Turing, email: alan@example.org}\n"
                                   "  keywords: [cell surface, blebs]\n"
                                   "  url: https://example.org/wf\n"
                                   "  version: 1.2\n"
                                   "  license: CC-BY-4.0\n" STAGES,
                                   NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) return;
    char *text = cJSON_PrintUnformatted(wf->metadata);
    CHECK_STR(text, "{\"license\":\"CC-BY-4.0\",\"version\":\"1.2\",\"url\":\"https://example.org/wf\","
                    "\"keywords\":[\"cell surface\",\"blebs\"],"
                    "\"authors\":[{\"name\":\"Ada Lovelace\",\"orcid\":\"0000-0002-1825-0097\",\"affiliation\":\"Danuser Lab\"},"
                    "{\"name\":\"Alan Turing\",\"email\":\"alan@example.org\"}],"
                    "\"agent\":{\"name\":\"Grace Hopper\"}}");
    free(text);
    uf_workflow_free(wf);
}

static void no_metadata_should_give_an_empty_object(void) {
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = wf_load_text(STAGES, NULL, &err, NULL);
    CHECK(wf && cJSON_IsObject(wf->metadata) && !wf->metadata->child);
    uf_workflow_free(wf);
    wf = wf_load_text("metadata:\n" STAGES, NULL, &err, NULL);
    CHECK(wf && cJSON_IsObject(wf->metadata) && !wf->metadata->child);
    uf_workflow_free(wf);
}

static void a_base_file_should_give_metadata_the_extending_file_overrides(void) {
    char *dir = wf_tmpdir();
    char *base = wf_write(dir, "base.yaml", "metadata: {license: MIT, keywords: [a, b], version: '1'}\n" STAGES);
    char *top = wf_write(dir, "top.yaml", "extends: base.yaml\nmetadata: {keywords: [c], version: '2'}\n");
    char *mesh = wf_write(dir, "cell.obj", "v 0 0 0\n");
    uf_registry reg;
    wf_test_registry(&reg);
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = uf_workflow_load(top, NULL, &reg, &err);
    CHECK_OK(wf ? 0 : -1, &err);
    char *text = wf ? cJSON_PrintUnformatted(wf->metadata) : NULL;
    CHECK_STR(text, "{\"license\":\"MIT\",\"version\":\"2\",\"keywords\":[\"c\"]}");
    free(text);
    uf_workflow_free(wf);
    free(base), free(top), free(mesh), free(dir);
}

static void metadata_errors_should_be_located_with_a_hint(void) {
    WF_EXPECT_ERROR("metadata: CC0\n" STAGES, NULL,
                    "{F}:1:11: expected a mapping for 'metadata', got a string\n"
                    "  metadata: CC0\n"
                    "            ^\n");
    WF_EXPECT_ERROR("metadata:\n  licence: CC0-1.0\n" STAGES, NULL,
                    "{F}:2:3: unknown key 'licence' in 'metadata'\n"
                    "    licence: CC0-1.0\n"
                    "    ^\n"
                    "  note: did you mean 'license'?\n");
    WF_EXPECT_ERROR("metadata:\n  license: my own licence\n" STAGES, NULL,
                    "{F}:2:12: expected an SPDX licence identifier (e.g. 'CC-BY-4.0') or a URL for 'license', got "
                    "'my own licence'\n"
                    "    license: my own licence\n"
                    "             ^\n");
    WF_EXPECT_ERROR("metadata:\n  authors: {name: Ada}\n" STAGES, NULL,
                    "{F}:2:12: expected a list of people for 'authors', got a mapping\n"
                    "    authors: {name: Ada}\n"
                    "             ^\n");
    WF_EXPECT_ERROR("metadata:\n  authors: [{orcid: 0000-0002-1825-0097}]\n" STAGES, NULL,
                    "{F}:2:13: missing 'name' in 'authors'\n"
                    "    authors: [{orcid: 0000-0002-1825-0097}]\n"
                    "              ^\n");
    WF_EXPECT_ERROR("metadata:\n  authors: [{name: Ada, orcid: 0000-0002-1825-0098}]\n" STAGES, NULL,
                    "{F}:2:32: expected an ORCID iD like '0000-0002-1825-0097' for 'orcid', got '0000-0002-1825-0098'\n"
                    "    authors: [{name: Ada, orcid: 0000-0002-1825-0098}]\n"
                    "                                 ^\n");
    WF_EXPECT_ERROR("metadata:\n  agent: {name: Ada, mail: a@b}\n" STAGES, NULL,
                    "{F}:2:22: unknown key 'mail' in 'agent'\n"
                    "    agent: {name: Ada, mail: a@b}\n"
                    "                       ^\n"
                    "  note: did you mean 'email'?\n");
    WF_EXPECT_ERROR("metadata:\n  url: example.org\n" STAGES, NULL,
                    "{F}:2:8: expected an http(s) URL for 'url', got 'example.org'\n"
                    "    url: example.org\n"
                    "         ^\n");
    WF_EXPECT_ERROR("metadata:\n  keywords: [a, [b]]\n" STAGES, NULL,
                    "{F}:2:17: expected a string for 'keywords', got a sequence\n"
                    "    keywords: [a, [b]]\n"
                    "                  ^\n");
    WF_EXPECT_ERROR("metadata:\n  version: true\n" STAGES, NULL,
                    "{F}:2:12: expected a string or a number for 'version', got a boolean\n"
                    "    version: true\n"
                    "             ^\n");
    WF_EXPECT_ERROR("metadata:\n  date_created: 2026-02-29\n" STAGES, NULL,
                    "{F}:2:17: expected a date like '2026-12-22' for 'date_created', got '2026-02-29'\n"
                    "    date_created: 2026-02-29\n"
                    "                  ^\n");
    WF_EXPECT_ERROR("metadata:\n  publisher: WorkflowHub\n" STAGES, NULL,
                    "{F}:2:14: expected a mapping for 'publisher', got a string\n"
                    "    publisher: WorkflowHub\n"
                    "               ^\n");
}

int main(void) {
    UF_RUN(metadata_should_be_kept_in_a_fixed_order_with_vars_substituted);
    UF_RUN(no_metadata_should_give_an_empty_object);
    UF_RUN(a_base_file_should_give_metadata_the_extending_file_overrides);
    UF_RUN(metadata_errors_should_be_located_with_a_hint);
    wf_cleanup();
    return uf_test_done();
}
