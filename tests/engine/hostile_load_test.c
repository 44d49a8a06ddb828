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
    /* an unlisted output has no path in the results (only debug/ with --publish-all), so a
     * publish path like the old default path of another output is no conflict */
    snprintf(yaml, sizeof yaml, "%s"
             "  binary:\n"
             "    run: voxelize_image_mesh_pts\n"
             "    inputs: {mesh: surface.mesh}\n"
             "  binary_image:\n"
             "    run: voxelize_image_mesh_pts\n"
             "    inputs: {mesh: surface.mesh}\n"
             "    publish: {binary: binary/binary.tif}\n", kSurface);
    uf_error lerr;
    uf_workflow *ok = wf_load_text(yaml, NULL, &lerr, NULL);
    CHECK_OK(ok ? 0 : -1, &lerr);
    uf_workflow_free(ok);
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
                 "batch.json, debug/ and replaced/ at the top of the results folder\n",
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
                    "batch.json, debug/ and replaced/ at the top of the results folder\n");
    snprintf(yaml, sizeof yaml, "%s    publish: {mesh: replaced/x.obj}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL,
                    "{F}:5:21: results path 'replaced/x.obj' of output 'mesh' of stage 'surface' (its publish entry) is "
                    "the engine's own: it writes 'replaced/' there\n"
                    "      publish: {mesh: replaced/x.obj}\n"
                    "                      ^\n"
                    "  note: the engine keeps provenance.json, ro-crate-metadata.json, report.html, batch.csv, "
                    "batch.json, debug/ and replaced/ at the top of the results folder\n");
    /* a stage called debug: its outputs are not published, nor under --publish-all, where
     * they go to debug/debug/ (one folder per stage id) */
    ok = wf_load_text("stages:\n  debug:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n", NULL, &lerr, NULL);
    CHECK_OK(ok ? 0 : -1, &lerr);
    uf_workflow_free(ok);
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

/* A 561-byte file whose aliases nest nine deep, nine wide, twelve levels: 9^11 values. */
static char *alias_bomb(void) {
    static char s[2048];
    size_t k = (size_t)snprintf(s, sizeof s, "vars: {}\nbomb:\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n");
    for (int i = 1; i <= 11; i++)
        k += (size_t)snprintf(s + k, sizeof s - k, "  a%d: &a%d [*a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d, *a%d]\n", i,
                              i, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1);
    return s;
}

static double seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void an_alias_bomb_should_fail_at_once(void) {
    /* inside a parameter, as the reviewer wrote it */
    char yaml[4096];
    size_t k = (size_t)snprintf(yaml, sizeof yaml,
                                "stages:\n"
                                "  cmcf:\n"
                                "    run: conformalized_mean_curvature_flow\n"
                                "    params:\n"
                                "      shape:\n"
                                "        - &x0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n");
    for (int i = 1; i <= 10; i++)
        k += (size_t)snprintf(yaml + k, sizeof yaml - k, "        - &x%d [*x%d, *x%d, *x%d, *x%d, *x%d, *x%d, *x%d, *x%d, *x%d]\n",
                              i, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1);
    double t0 = seconds();
    uf_error err;
    uf_error_clear(&err);
    uf_arena *a = uf_arena_new();
    uf_ynode *root = uf_ydoc_parse(yaml, strlen(yaml), "bomb.yaml", NULL, a, &err);
    CHECK(root == NULL);
    CHECK(strstr(err.msg, "yaml aliases expand to more than 1000000 values here") != NULL);
    CHECK(strstr(err.msg, "an alias bomb?") != NULL);
    CHECK_INT(err.where.line, 12); /* where the aliases pass a million values */
    uf_arena_free(a);
    char *b = alias_bomb();
    uf_error_clear(&err);
    a = uf_arena_new();
    CHECK(uf_ydoc_parse(b, strlen(b), "bomb.yaml", NULL, a, &err) == NULL);
    CHECK(strstr(err.msg, "an alias bomb?") != NULL);
    uf_arena_free(a);
    /* and through the loader, in a stage's params (validate included) */
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK(!wf);
    uf_workflow_free(wf);
    double dt = seconds() - t0;
    fprintf(stderr, "  alias bombs refused in %.3f s\n", dt);
    CHECK(dt < 2.0);
    /* a few aliases of a big value are fine */
    char ok[256];
    snprintf(ok, sizeof ok, "a: &a [1, 2, 3]\nb: [*a, *a, *a]\n");
    uf_error_clear(&err);
    a = uf_arena_new();
    CHECK(uf_ydoc_parse(ok, strlen(ok), "ok.yaml", NULL, a, &err) != NULL);
    uf_arena_free(a);
}

static void many_anchors_and_aliases_should_stay_linear(void) {
    size_t n = 100000, cap = n * 24 + 64, k = 0;
    char *s = malloc(cap);
    k += (size_t)snprintf(s + k, cap - k, "a: [");
    for (size_t i = 0; i < n; i++) k += (size_t)snprintf(s + k, cap - k, "&a%zu %zu, ", i, i);
    k += (size_t)snprintf(s + k, cap - k, "]\nb: [");
    for (size_t i = 0; i < n; i++) k += (size_t)snprintf(s + k, cap - k, "*a0, ");
    k += (size_t)snprintf(s + k, cap - k, "]\n");
    double t0 = seconds();
    uf_error err;
    uf_error_clear(&err);
    uf_arena *a = uf_arena_new();
    CHECK(uf_ydoc_parse(s, k, "many.yaml", NULL, a, &err) != NULL);
    double dt = seconds() - t0;
    fprintf(stderr, "  10^5 anchors and 10^5 aliases parsed in %.3f s\n", dt);
    CHECK(dt < 3.0);
    uf_arena_free(a);
    free(s);
}

static void long_keys_and_paths_should_say_what_is_wrong(void) {
    size_t n = 5000;
    char *yaml = malloc(n + 512), *id = malloc(n + 1);
    memset(id, 's', n);
    id[n] = '\0';
    snprintf(yaml, n + 512, "stages:\n  %s:\n    run: read_mesh\n", id);
    uf_error err;
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK(!wf);
    CHECK_STR(err.msg, "key of 5000 characters is too long: yaml allows at most 1024 in a key");
    CHECK_INT(err.where.line, 2);
    CHECK_INT(err.where.col, 3);
    uf_workflow_free(wf);
    /* a publish path too long: the reason comes before the message is cut */
    snprintf(yaml, n + 512, "%s    publish: {mesh: %.*s.obj}\n", kSurface, (int)(n - 4), id);
    wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK(!wf);
    CHECK(strstr(err.msg, "is too long") != NULL);
    uf_workflow_free(wf);
    char path[600];
    memset(path, 'd', 300);
    memcpy(path + 300, "/x.obj", 7);
    snprintf(yaml, n + 512, "%s    publish: {mesh: %s}\n", kSurface, path);
    wf = wf_load_text(yaml, NULL, &err, NULL);
    CHECK(!wf);
    CHECK(strstr(err.msg, "is too long") != NULL);
    CHECK(strstr(err.msg, "...") != NULL);
    uf_workflow_free(wf);
    free(yaml);
    free(id);
}

int main(void) {
    UF_RUN(name_should_be_a_plain_name);
    UF_RUN(results_paths_should_have_one_owner);
    UF_RUN(an_alias_bomb_should_fail_at_once);
    UF_RUN(many_anchors_and_aliases_should_stay_linear);
    UF_RUN(long_keys_and_paths_should_say_what_is_wrong);
    wf_cleanup();
    return uf_test_done();
}
