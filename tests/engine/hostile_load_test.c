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

static const char kSurface[] = "stages:\n"
                               "  surface:\n"
                               "    run: read_mesh\n"
                               "    params: {meshfile: cell.obj}\n";

static void results_paths_should_have_one_owner(void) {
    char yaml[2048];
    /* a publish path equal to another output's default path */
    snprintf(yaml, sizeof yaml, "%s"
             "  binary:\n"
             "    run: voxelize_image_mesh_pts\n"
             "    inputs: {mesh: surface.mesh}\n"
             "  binary_image:\n"
             "    run: voxelize_image_mesh_pts\n"
             "    inputs: {mesh: surface.mesh}\n"
             "    publish: {binary: binary/binary.tif}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL,
                    "{F}:11:23: results path 'binary/binary.tif' has two owners: output 'binary' of stage 'binary' "
                    "(its default path) and output 'binary' of stage 'binary_image' (its publish entry)\n"
                    "      publish: {binary: binary/binary.tif}\n"
                    "                        ^\n"
                    "  note: publish one of them to another path\n");
    /* the engine's own names, and its folder */
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: provenance.json}\n", kSurface);
    uf_error err;
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK(!wf); /* not a mesh extension: caught already */
    uf_workflow_free(wf);
    static const char *const kReserved[] = {"report.html", "batch.csv", "batch.json", "ro-crate-metadata.json",
                                            "provenance.json"};
    for (size_t i = 0; i < sizeof kReserved / sizeof kReserved[0]; i++) {
        char want[1024];
        snprintf(yaml, sizeof yaml, "%s    publish: {mesh: %s/x.obj}\n", kSurface, kReserved[i]);
        snprintf(want, sizeof want,
                 "{F}:5:21: results path '%s/x.obj' of output 'mesh' of stage 'surface' (its publish entry) is the "
                 "engine's own: it writes '%s' there\n"
                 "      publish: {mesh: %s/x.obj}\n"
                 "                      ^\n"
                 "  note: the engine keeps provenance.json, ro-crate-metadata.json, report.html, batch.csv, "
                 "batch.json and debug/ at the top of the results folder\n",
                 kReserved[i], kReserved[i], kReserved[i]);
        WF_EXPECT_ERROR(yaml, NULL, want);
    }
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: debug/x.obj}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL,
                    "{F}:5:21: results path 'debug/x.obj' of output 'mesh' of stage 'surface' (its publish entry) is "
                    "the engine's own: it writes 'debug/' there\n"
                    "      publish: {mesh: debug/x.obj}\n"
                    "                      ^\n"
                    "  note: the engine keeps provenance.json, ro-crate-metadata.json, report.html, batch.csv, "
                    "batch.json and debug/ at the top of the results folder\n");
    /* a stage called debug: its default paths are in the engine's folder */
    WF_EXPECT_ERROR("stages:\n  debug:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n", NULL,
                    "{F}:2:3: results path 'debug/mesh.ply' of output 'mesh' of stage 'debug' (its default path) is "
                    "the engine's own: it writes 'debug/' there\n"
                    "    debug:\n"
                    "    ^\n"
                    "  note: the engine keeps provenance.json, ro-crate-metadata.json, report.html, batch.csv, "
                    "batch.json and debug/ at the top of the results folder\n");
    /* a file where another path needs a folder */
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: [a.obj, a.obj/b.ply]}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL,
                    "{F}:5:29: results path 'a.obj/b.ply' of output 'mesh' of stage 'surface' (its publish entry) "
                    "needs 'a.obj' to be a folder, but it is the file of output 'mesh' of stage 'surface' (its "
                    "publish entry)\n"
                    "      publish: {mesh: [a.obj, a.obj/b.ply]}\n"
                    "                              ^\n"
                    "  note: publish one of them to another path\n");
    /* the same paths in other places are fine */
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: [sub/provenance.obj, binary/mesh.ply]}\n", kSurface);
    wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    uf_workflow_free(wf);
}

int main(void) {
    UF_RUN(name_should_be_a_plain_name);
    UF_RUN(results_paths_should_have_one_owner);
    wf_cleanup();
    return uf_test_done();
}
