/* tests/fuzz/fuzz_workflow.c: libFuzzer target for the workflow loader (YAML → validated
 * workflow: vars, extends, schemas, graph) on the fake-stage registry of the engine tests.
 *
 * The input is written as wf.yaml into a private folder (with a base.yaml beside it, so
 * `extends:` is reachable, and a cell.obj for input-file params) and loaded.  Any input must
 * give either a workflow or an error whose text formats; crashes, leaks, hangs and sanitizer
 * reports are the findings. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engine/workflow.h"
#include "tests/engine/workflow_fixture.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static char dir[64];
    if (!dir[0]) { /* one folder for the process: the fuzzer calls this millions of times */
        snprintf(dir, sizeof dir, "/tmp/uf_fuzz_wf.XXXXXX");
        if (!mkdtemp(dir)) abort();
        char p[128];
        snprintf(p, sizeof p, "%s/cell.obj", dir);
        FILE *f = fopen(p, "wb");
        if (f) { fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", f); fclose(f); }
        snprintf(p, sizeof p, "%s/base.yaml", dir);
        f = fopen(p, "wb");
        if (f) { fputs("vars: {meshfile: cell.obj}\nstages:\n  s: {run: read_mesh, params: {meshfile: \"${meshfile}\"}}\n", f); fclose(f); }
    }
    char path[128];
    snprintf(path, sizeof path, "%s/wf.yaml", dir);
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    uf_registry reg;
    wf_test_registry(&reg);
    uf_error err;
    uf_error_clear(&err);
    uf_workflow *wf = uf_workflow_load(path, NULL, &reg, &err);
    if (!wf) {
        char buf[2048];
        uf_error_format(&err, buf, sizeof buf);
        if (err.code == 0) abort(); /* a failed load must say why */
    }
    uf_workflow_free(wf);
    return 0;
}
