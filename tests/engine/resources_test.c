/* tests/engine/resources_test.c: `resources:` of stages and workflows (engine/resources.h):
 * sizes and times read as documented, the stage's keys win over the workflow's, which win over
 * the schema's memory, vars are substituted, and bad values are located errors with a hint. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/resources.h"
#include "tests/engine/workflow_fixture.h"
#include "tests/test.h"

static void sizes_should_read_in_megabytes(void) {
    CHECK_NEAR(uf_resources_parse_mem("512M"), 512, 0);
    CHECK_NEAR(uf_resources_parse_mem("4G"), 4096, 0);
    CHECK_NEAR(uf_resources_parse_mem("1.5g"), 1536, 0);
    CHECK_NEAR(uf_resources_parse_mem("2048"), 2048, 0);
    CHECK_NEAR(uf_resources_parse_mem("1T"), 1048576, 0);
    CHECK_NEAR(uf_resources_parse_mem("1024K"), 1, 0);
    CHECK_NEAR(uf_resources_parse_mem("2GB"), 2048, 0);
    CHECK(uf_resources_parse_mem("lots") < 0);
    CHECK(uf_resources_parse_mem("-1G") < 0);
    CHECK(uf_resources_parse_mem("0") < 0);
    CHECK(uf_resources_parse_mem("4X") < 0);
    CHECK(uf_resources_parse_mem("4Gi") < 0);
    CHECK_NEAR(uf_resources_schema_mem("{\"resources\": {\"mem\": \"2G\"}}"), 2048, 0);
    CHECK_NEAR(uf_resources_schema_mem("{\"title\": \"x\"}"), 0, 0);
    CHECK_NEAR(uf_resources_schema_mem(NULL), 0, 0);
}

static void stage_should_win_over_workflow_over_schema(void) {
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = wf_load_text("name: x\n"
                                   "vars: {m: 3G}\n"
                                   "resources: {mem: 1G, time: \"01:00:00\", partition: short, sbatch: [\"--qos=a\"]}\n"
                                   "stages:\n"
                                   "  s:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n"
                                   "    resources: {mem: \"${m}\", cpus_per_task: 4, sbatch: \"--qos=b\"}\n"
                                   "  t:\n"
                                   "    run: read_mesh\n"
                                   "    params: {meshfile: cell.obj}\n",
                                   NULL, &err, NULL);
    CHECK(wf != NULL);
    if (!wf) return;
    uf_resources r;
    uf_resources_merge(&wf->stages[0].resources, &wf->resources, 500, &r);
    CHECK_NEAR(r.mem_mb, 3072, 0); /* the stage's, through a var */
    CHECK_INT(r.cpus_per_task, 4);
    CHECK_STR(r.time, "01:00:00"); /* the workflow's */
    CHECK_STR(r.partition, "short");
    CHECK_INT(r.n_sbatch, 1);
    CHECK_STR(r.sbatch[0], "--qos=b"); /* a stage's list replaces the workflow's */
    uf_resources_merge(&wf->stages[1].resources, &wf->resources, 500, &r);
    CHECK_NEAR(r.mem_mb, 1024, 0);
    CHECK_INT(r.cpus_per_task, 0);
    CHECK_STR(r.sbatch[0], "--qos=a");
    uf_resources none = {0};
    uf_resources_merge(&wf->stages[1].resources, &none, 500, &r);
    CHECK_NEAR(r.mem_mb, 500, 0); /* the schema's */
    uf_workflow_free(wf);
}

static void bad_resources_should_be_located_errors(void) {
    WF_EXPECT_ERROR("name: x\nresources: {mem: lots}\nstages: {s: {run: read_mesh, params: {meshfile: cell.obj}}}\n", NULL,
                    "{F}:2:18: cannot read memory 'lots' in the resources of the workflow\n"
                    "  resources: {mem: lots}\n"
                    "                   ^\n"
                    "  note: write a size such as 512M, 4G or 1.5G (a plain number is megabytes)\n");
    WF_EXPECT_ERROR("name: x\nstages:\n  s:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
                    "    resources: {memory: 1G}\n", NULL,
                    "{F}:6:17: unknown key 'memory' in the resources of stage 's'\n"
                    "      resources: {memory: 1G}\n"
                    "                  ^\n"
                    "  note: expected one of 'mem', 'cpus_per_task', 'time', 'partition', 'sbatch'\n");
    WF_EXPECT_ERROR("name: x\nstages:\n  s:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
                    "    resources: {time: 1h}\n", NULL,
                    "{F}:6:23: cannot read time '1h' in the resources of stage 's'\n"
                    "      resources: {time: 1h}\n"
                    "                        ^\n"
                    "  note: Slurm's formats: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. \"01:30:00\"\n");
    WF_EXPECT_ERROR("name: x\nstages:\n  s:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
                    "    resources: {sbatch: [qos=long]}\n", NULL,
                    "{F}:6:26: sbatch argument 'qos=long' of stage 's' does not start with '-'\n"
                    "      resources: {sbatch: [qos=long]}\n"
                    "                           ^\n"
                    "  note: write options as sbatch takes them, e.g. sbatch: [\"--qos=long\", \"--constraint=avx2\"]\n");
    WF_EXPECT_ERROR("name: x\nstages:\n  s:\n    run: read_mesh\n    params: {meshfile: cell.obj}\n"
                    "    resources: {cpus_per_task: 0}\n", NULL,
                    "{F}:6:32: 'cpus_per_task' of stage 's' must be a whole number from 1 to 4096, got '0'\n"
                    "      resources: {cpus_per_task: 0}\n"
                    "                                 ^\n");
}

int main(void) {
    UF_RUN(sizes_should_read_in_megabytes);
    UF_RUN(stage_should_win_over_workflow_over_schema);
    UF_RUN(bad_resources_should_be_located_errors);
    wf_cleanup();
    return uf_test_done();
}
