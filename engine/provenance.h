/* engine/provenance.h: <results>/provenance.json, the record of one run.
 *
 * Keys in a fixed order, so two runs differ only where they really differ:
 *   {"format": "unwrapflow-provenance/1",
 *    "engine": {"name", "version", "commit", "follows": {"name", "version", "commit", "url"}},
 *    "libraries": {"compiler", "libyaml", "cJSON", "OpenSSL", ...stage libraries},
 *    "host": {"hostname", "os", "cpu", "cores", "memory_bytes"},
 *    "command_line": [...], "cwd",
 *    "started", "finished" (UTC ISO 8601), "status" ("ok" | "failed" | "cancelled"),
 *    "workflow": {"name", "description", "path", "files": [{"path", "sha256"}],
 *                 "vars", "overrides", "results", "cache", "metadata"},
 *    "stages": [{"id", "stage", "version", "key", "cache" ("hit"|"miss"|"failed"|"skipped"),
 *                "reason", "failure", "params", "input_files": {param: {"path", "sha256"}},
 *                "inputs": {port: {"from", "sha256"}},
 *                "outputs": {port: {"sha256" (the artifact's), "published" (absolute paths),
 *                                   "published_files": [{"path", "sha256" (the file's bytes)}]}},
 *                "start", "wall_s", "cpu_s", "peak_rss_kb", ["agent"], "metrics", "warnings"}]}
 * Stages appear in the workflow's topological order; stages outside --target are left out.
 * On a hit, start, wall, cpu and memory are those of the run that computed the outputs.
 * From 1000 listed stages on, a second thread (all signals blocked, joined before the call returns)
 * lays out the second half of the stages while the caller writes the first.
 */
#ifndef UF_ENGINE_PROVENANCE_H
#define UF_ENGINE_PROVENANCE_H

#include "base/error.h"
#include "engine/exec.h"
#include "engine/versions.h"
#include "engine/workflow.h"

struct cJSON;

typedef struct uf_prov_info {
    int argc;
    char **argv;                     /* borrowed */
    const char *cache_dir;
    const char *started, *finished;  /* UTC ISO 8601 */
    const char *status;
    const uf_lib_versions *libs;     /* may be NULL */
    int one_thread;                  /* 1: every stage laid out on the calling thread (the
                                        bytes are the same either way; tests compare) */
} uf_prov_info;

/* The provenance document as indented JSON text ending in a newline (caller frees with
 * free()); NULL when out of memory.  Written as a stream, without a cJSON tree. */
char *uf_provenance_text(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info);
/* Builds it and writes <results>/provenance.json (through publish's checks, atomically). */
int uf_provenance_write(const uf_workflow *wf, const uf_stage_result *res, const uf_prov_info *info,
                        uf_error *err);

/* Host description for provenance and --version: {"hostname", "os", "cpu", "cores", "memory_bytes"}. */
struct cJSON *uf_provenance_host(void);

#endif
