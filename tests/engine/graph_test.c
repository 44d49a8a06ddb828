/* tests/engine/graph_test.c: references, cycles, topological order and the dag drawings. */
#include "engine/graph.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

static const char kSurface[] = "stages:\n"
                               "  surface:\n"
                               "    run: read_mesh\n"
                               "    params: {meshfile: cell.obj}\n"
                               "  c:\n";

static void references_should_resolve_to_existing_stages_and_ports(void) {
    char yaml[1024];
    snprintf(yaml, sizeof yaml, "%s    run: conformalized_mean_curvature_flow\n    inputs: {mesh: surfac.mesh}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:7:20: unknown stage 'surfac'\n"
                                "      inputs: {mesh: surfac.mesh}\n"
                                "                     ^\n"
                                "  note: did you mean 'surface'?\n");
    snprintf(yaml, sizeof yaml, "%s    run: conformalized_mean_curvature_flow\n    inputs: {mesh: surface.mseh}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:7:28: 'read_mesh' has no output 'mseh'\n"
                                "      inputs: {mesh: surface.mseh}\n"
                                "                             ^\n"
                                "  note: did you mean 'mesh'?\n");
    snprintf(yaml, sizeof yaml, "%s    run: conformalized_mean_curvature_flow\n    inputs: {msh: surface.mesh}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:7:14: 'conformalized_mean_curvature_flow' has no input 'msh'\n"
                                "      inputs: {msh: surface.mesh}\n"
                                "               ^\n"
                                "  note: did you mean 'mesh'?\n");
    snprintf(yaml, sizeof yaml, "%s    run: smooth_volume\n    inputs: {volume: surface.mesh}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:7:22: input 'volume' of 'smooth_volume' takes a volume, but 'surface.mesh' is a mesh\n"
                                "      inputs: {volume: surface.mesh}\n"
                                "                       ^\n");
    snprintf(yaml, sizeof yaml, "%s    run: conformalized_mean_curvature_flow\n    inputs: {mesh: surface}\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:7:20: expected 'stage.port' for input 'mesh', got 'surface'\n"
                                "      inputs: {mesh: surface}\n"
                                "                     ^\n");
    snprintf(yaml, sizeof yaml, "%s    run: conformalized_mean_curvature_flow\n", kSurface);
    WF_EXPECT_ERROR(yaml, NULL, "{F}:5:3: stage 'c' needs input 'mesh' (a mesh), which is not connected\n"
                                "    c:\n"
                                "    ^\n"
                                "  note: add it under 'inputs:' as 'mesh: STAGE.PORT'\n");
    snprintf(yaml, sizeof yaml, "%s    run: measure_props_trimesh\n    inputs: {mesh: surface.mesh}\n", kSurface);
    uf_error err;
    uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL); /* 'volume' is optional */
    CHECK_OK(wf ? 0 : -1, &err);
    uf_workflow_free(wf);
}

static void cycles_should_be_named_from_their_first_stage(void) {
    WF_EXPECT_ERROR("stages:\n"
                    "  a:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: c.mesh}\n"
                    "  b:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: a.mesh}\n"
                    "  c:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: b.mesh}\n", NULL,
                    "{F}:4:20: cycle: a -> b -> c -> a\n"
                    "      inputs: {mesh: c.mesh}\n"
                    "                     ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "  v:\n"
                    "    run: voxelize_image_mesh_pts\n"
                    "    inputs: {mesh: y.mesh}\n"
                    "  x:\n"
                    "    run: measure_props_trimesh\n"
                    "    inputs: {mesh: s.mesh, volume: v.binary}\n"
                    "  y:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: y.mesh}\n", NULL,
                    "{F}:13:20: cycle: y -> y\n"
                    "      inputs: {mesh: y.mesh}\n"
                    "                     ^\n");
    WF_EXPECT_ERROR("stages:\n"
                    "  s:\n"
                    "    run: read_mesh\n"
                    "    params: {meshfile: cell.obj}\n"
                    "  y:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: x.mesh}\n"
                    "  x:\n"
                    "    run: conformalized_mean_curvature_flow\n"
                    "    inputs: {mesh: y.mesh}\n", NULL,
                    "{F}:7:20: cycle: y -> x -> y\n"
                    "      inputs: {mesh: x.mesh}\n"
                    "                     ^\n");
}

static void order_should_follow_the_file_wherever_dependencies_allow(void) {
    uf_error err;
    uf_workflow *wf = wf_load_text("stages:\n"
                                   "  c:\n"
                                   "    run: conformalized_mean_curvature_flow\n"
                                   "    inputs: {mesh: b.mesh}\n"
                                   "  a:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n"
                                   "  b:\n"
                                   "    run: conformalized_mean_curvature_flow\n"
                                   "    inputs: {mesh: a.mesh}\n"
                                   "  d:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n",
                                   NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) return;
    size_t want[] = {1, 2, 0, 3};
    for (size_t i = 0; i < 4; i++) CHECK_INT(wf->order[i], want[i]);
    uf_workflow_free(wf);
}

/* xorshift; test-only */
static unsigned next_rand(unsigned *s) {
    *s ^= *s << 13, *s ^= *s >> 17, *s ^= *s << 5;
    return *s;
}

static void order_should_match_a_brute_force_smallest_ready_first(void) {
    enum { N = 80 };
    for (unsigned seed = 1; seed <= 20; seed++) {
        unsigned s = seed * 2654435761u;
        size_t rank[N]; /* a hidden order that makes the graph acyclic */
        for (size_t i = 0; i < N; i++) rank[i] = i;
        for (size_t i = N - 1; i > 0; i--) {
            size_t j = next_rand(&s) % (i + 1), t = rank[i];
            rank[i] = rank[j], rank[j] = t;
        }
        size_t at_rank[N];
        for (size_t i = 0; i < N; i++) at_rank[rank[i]] = i;
        char *yaml = malloc(N * 200), *p = yaml;
        p += sprintf(p, "stages:\n");
        long prod[N][1];
        for (size_t i = 0; i < N; i++) {
            prod[i][0] = -1;
            p += sprintf(p, "  n%zu:\n", i);
            if (rank[i] == 0 || next_rand(&s) % 5 == 0) {
                p += sprintf(p, "    run: read_mesh\n    params: {meshfile: cell.obj}\n");
                continue;
            }
            /* a cMCF reading the mesh of a stage of lower hidden rank (all stages output
               'mesh'), which may come before or after it in the file */
            prod[i][0] = (long)at_rank[next_rand(&s) % rank[i]];
            p += sprintf(p, "    run: conformalized_mean_curvature_flow\n    inputs: {mesh: n%ld.mesh}\n", prod[i][0]);
        }
        uf_error err;
        uf_workflow *wf = wf_load_text(yaml, NULL, &err, NULL);
        CHECK_OK(wf ? 0 : -1, &err);
        free(yaml);
        if (!wf) return;
        int done[N] = {0};
        for (size_t k = 0; k < N; k++) {
            size_t pick = N;
            for (size_t i = 0; i < N && pick == N; i++)
                if (!done[i] && (prod[i][0] < 0 || done[prod[i][0]])) pick = i;
            CHECK_INT(wf->order[k], pick);
            if (pick < N) done[pick] = 1;
        }
        uf_workflow_free(wf);
    }
}

static char *dag_text(const uf_workflow *wf, const char *format, int *rc) {
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    uf_error err;
    uf_error_clear(&err);
    *rc = uf_dag_write(wf, format, f, &err);
    fclose(f);
    return buf;
}

static void dag_should_draw_nodes_and_port_labelled_edges_in_file_order(void) {
    uf_error err;
    uf_workflow *wf = wf_load_text("name: g\n"
                                   "stages:\n"
                                   "  surface:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n"
                                   "  vox:\n"
                                   "    run: voxelize_image_mesh_pts\n"
                                   "    inputs: {mesh: surface.mesh}\n"
                                   "  props:\n"
                                   "    run: measure_props_trimesh\n"
                                   "    inputs: {mesh: surface.mesh, volume: vox.binary}\n",
                                   NULL, &err, NULL);
    CHECK_OK(wf ? 0 : -1, &err);
    if (!wf) return;
    int rc;
    char *dot = dag_text(wf, "dot", &rc);
    CHECK_INT(rc, 0);
    CHECK_STR(dot, "digraph \"g\" {\n"
                   "  rankdir=LR;\n"
                   "  node [shape=box];\n"
                   "  \"surface\" [label=\"surface\\n(read_mesh)\"];\n"
                   "  \"vox\" [label=\"vox\\n(voxelize_image_mesh_pts)\"];\n"
                   "  \"props\" [label=\"props\\n(measure_props_trimesh)\"];\n"
                   "  \"surface\" -> \"vox\" [label=\"mesh\"];\n"
                   "  \"surface\" -> \"props\" [label=\"mesh\"];\n"
                   "  \"vox\" -> \"props\" [label=\"binary → volume\"];\n"
                   "}\n");
    char *mm = dag_text(wf, "mermaid", &rc);
    CHECK_INT(rc, 0);
    CHECK_STR(mm, "flowchart LR\n"
                  "  s0[\"surface<br/>(read_mesh)\"]\n"
                  "  s1[\"vox<br/>(voxelize_image_mesh_pts)\"]\n"
                  "  s2[\"props<br/>(measure_props_trimesh)\"]\n"
                  "  s0 -->|\"mesh\"| s1\n"
                  "  s0 -->|\"mesh\"| s2\n"
                  "  s1 -->|\"binary → volume\"| s2\n");
    char *bad = dag_text(wf, "svg", &rc);
    CHECK_INT(rc, UF_EINVAL);
    CHECK_STR(bad, "");
    free(dot), free(mm), free(bad);
    uf_workflow_free(wf);
}

int main(void) {
    UF_RUN(references_should_resolve_to_existing_stages_and_ports);
    UF_RUN(cycles_should_be_named_from_their_first_stage);
    UF_RUN(order_should_follow_the_file_wherever_dependencies_allow);
    UF_RUN(order_should_match_a_brute_force_smallest_ready_first);
    UF_RUN(dag_should_draw_nodes_and_port_labelled_edges_in_file_order);
    wf_cleanup();
    return uf_test_done();
}
