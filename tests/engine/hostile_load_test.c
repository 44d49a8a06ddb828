/* tests/engine/hostile_load_test.c: workflows written to do harm, caught while loading —
 * a name that leaves the workflow's folder, two owners for one results path, an alias bomb,
 * keys and paths too long for their messages (issue 16). */
#include "engine/workflow.h"
#include "engine/yaml_doc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

static void name_should_be_a_plain_name(void) {
    WF_EXPECT_ERROR("name: ../../../elsewhere\nstages: {}\n", NULL,
                    "{F}:1:7: workflow name '../../../elsewhere' is not a plain name: it would put the results "
                    "outside 'results/'\n"
                    "  name: ../../../elsewhere\n"
                    "        ^\n"
                    "  note: a name is one folder name (no '/', not starting with '.'), e.g. 'bleb_cell'\n");
    WF_EXPECT_ERROR("name: a/b\nresults: out\nstages: {}\n", NULL,
                    "{F}:1:7: workflow name 'a/b' is not a plain name: it would put the results outside 'results/'\n"
                    "  name: a/b\n"
                    "        ^\n"
                    "  note: a name is one folder name (no '/', not starting with '.'), e.g. 'bleb_cell'\n");
    WF_EXPECT_ERROR("name: ..\nstages: {}\n", NULL,
                    "{F}:1:7: workflow name '..' is not a plain name: it would put the results outside 'results/'\n"
                    "  name: ..\n"
                    "        ^\n"
                    "  note: a name is one folder name (no '/', not starting with '.'), e.g. 'bleb_cell'\n");
    /* through a var too */
    WF_EXPECT_ERROR("vars: {n: ../up}\nname: ${n}\nstages: {}\n", NULL,
                    "{F}:2:7: workflow name '../up' is not a plain name: it would put the results outside 'results/'\n"
                    "  name: ${n}\n"
                    "        ^\n"
                    "  note: a name is one folder name (no '/', not starting with '.'), e.g. 'bleb_cell'\n");
    uf_error err;
    uf_workflow *wf = wf_load_text("name: Bleb cell 1.v2\nstages: {}\n", NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (wf) CHECK(strstr(wf->results_dir, "/results/Bleb cell 1.v2") != NULL);
    uf_workflow_free(wf);
}

int main(void) {
    UF_RUN(name_should_be_a_plain_name);
    wf_cleanup();
    return uf_test_done();
}
