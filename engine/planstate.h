/* engine/planstate.h: what the previous run of a workflow decided, read once per run.
 *
 * One text file per workflow and results folder, state/plan/<workflow id>.tsv in the cache
 * (the id hashes both: uf_plan_workflow_id), modelled on
 * ninja's .ninja_log: a signature line, then one line per record, tab-separated, read in
 * one pass into an index by stage id, and rewritten whole (atomically, through tmp/) only
 * when something in it changed, so a no-op rerun writes nothing here.
 *     unwrapflow plan v3
 *     D  <day of the last touch (days since 1970)>  <keys in the last run record>
 *     S  <id> <key> <port=hex,...|-> <start|-> <wall_s> <cpu_s> <peak_rss_kb>
 *        <metrics JSON> <warnings JSON> <explain JSON: {"files","inputs","key","params","run","version"}>
 *        <agent JSON|->  <check>
 *        (a line of 12 fields, without the agent, as written before agents were kept, still reads)
 *     P  <stamp "hex dev:ino:size:mtime_ns"> <published path, relative to the results> <check>
 * (<check>: 16 hex digits of a hash of the line before it, so a line edited by hand reads
 * as damaged and is dropped: the file is never trusted over the action records)
 * (each record on one line; fields separated by one tab).  An S line mirrors the stage's
 * action (outputs, metrics, warnings, timings), so a hit on the previous key needs neither
 * the action file nor a JSON parse (its metrics are parsed when the provenance is written);
 * the explain JSON is parsed only for a stage that runs.  JSON fields are compact cJSON text (no raw tab or newline).  The file
 * only saves work and words: an unknown signature, a damaged or truncated line is dropped
 * (that stage then looks its key up in actions/ and is explained as "no cached result"), and
 * every decision still rests on the key.  Stage ids and port names contain no tab or
 * newline (the loader checks them); a published path that does is simply not remembered.
 * The JSON state of earlier versions (plan/<id>.json) is ignored and removed on rewrite, and
 * a v2 file (without checks) reads as empty.
 */
#ifndef UF_ENGINE_PLANSTATE_H
#define UF_ENGINE_PLANSTATE_H

#include <stddef.h>

#include "engine/cache.h"
#include "base/error.h"
#include "engine/exec.h"
#include "engine/hash.h"
#include "engine/workflow.h"

struct cJSON;

/* A run of bytes in the state file (not NUL-terminated); p NULL when absent. */
typedef struct uf_span {
    const char *p;
    size_t n;
} uf_span;

/* One S line.  The id is a NUL-terminated copy; the other text stays in the file, which
 * is mapped, not read: only the pages a run looks at are paged in (16 at a time), where a
 * copy of a 5000-stage state (3 MB) would cost 750 page faults. */
typedef struct uf_pstate_entry {
    const char *id;
    uf_span outputs, start, metrics, warnings, explain;
    uf_span agent;             /* compact JSON of who ran the computation; empty when not known */
    uf_hash key;
    double wall_s, cpu_s;
    long peak_rss_kb;
} uf_pstate_entry;

typedef struct uf_pstate uf_pstate;

/* The file's name under state/ for the workflow file at workflow_path (absolute, as the
 * loader makes it) run into the results folder results_abs given on the command line
 * (absolute; NULL: the workflow's own `results:`): "plan/<file name>-<12 hex of a hash of
 * both>.tsv".  So each results folder of one workflow (batch datasets, --results elsewhere)
 * has its own record of what was published there; and the name needs no parse, so the
 * state can be read while the workflow is still being parsed (prefetch.h). */
void uf_pstate_name(const char *workflow_path, const char *results_abs, char *out, size_t n);
/* The <check> field of a line whose text before its last tab is line[0, n) (16 hex digits
 * and a NUL into out): for tests that write a state by hand. */
void uf_pstate_line_check(const char *line, size_t n, char out[17]);
/* Reads cache_dir/state/<name> (caller frees with uf_pstate_free).  An absent, unreadable
 * or foreign file is an empty state (loaded() then says 0), so this fails only when out of
 * memory.  Reading needs no lock: the file is only ever replaced by rename. */
uf_pstate *uf_pstate_load(const char *cache_dir, const char *name, uf_error *err);
void uf_pstate_free(uf_pstate *s);
int uf_pstate_loaded(const uf_pstate *s); /* 1 when a v2 file was read */
/* The D line's fields; -1 when absent. */
long uf_pstate_touched_day(const uf_pstate *s);
long uf_pstate_recorded(const uf_pstate *s);

/* The entry of stage `id`, or NULL (s may be NULL). */
const uf_pstate_entry *uf_pstate_find(const uf_pstate *s, const char *id);
/* Output hash of `port` in e's outputs: 0, or -1 when it has none. */
int uf_pstate_output(const uf_pstate_entry *e, const char *port, uf_hash *out);
/* e's explain JSON as a cJSON object (the shape of uf_plan_state_entry, for uf_plan_reason);
 * NULL when e is NULL or the text is damaged.  Caller frees with cJSON_Delete. */
struct cJSON *uf_pstate_explain(const uf_pstate_entry *e);
/* The S entries in file order, and the P lines (published paths) by index. */
size_t uf_pstate_count(const uf_pstate *s);
const uf_pstate_entry *uf_pstate_at(const uf_pstate *s, size_t i); /* NULL past the end */
size_t uf_pstate_n_published(const uf_pstate *s);
const char *uf_pstate_published_rel(const uf_pstate *s, size_t i);
long uf_pstate_published_index(const uf_pstate *s, const char *rel); /* -1 when not recorded */
/* The output hashes of e (at most max, in port order) into out; returns how many. */
size_t uf_pstate_output_hashes(const uf_pstate_entry *e, uf_hash *out, size_t max);
/* The stamp last recorded for a published path ({NULL, 0} when none). */
uf_span uf_pstate_published(const uf_pstate *s, const char *rel);

/* After a run, the new state is the previous one with the entry of every stage that hit or
 * ran replaced (new ones appended, the others kept in their order) and the published stamps
 * merged with `published` (an object rel → stamp of the copies this run wrote anew).  changed: 1 when
 * that differs from `prev` in anything but the D line. */
int uf_pstate_changed(const uf_pstate *prev, const uf_workflow *wf, const uf_stage_result *res,
                      const struct cJSON *published);
/* Writes that new state with the D line (today, recorded), atomically, and removes the
 * JSON state of earlier versions.  0 or an error (the old file is then unchanged). */
int uf_pstate_write(uf_cache *c, const char *name, const uf_pstate *prev, const uf_workflow *wf,
                    const uf_stage_result *res, const struct cJSON *published, long today,
                    long recorded, uf_error *err);

#endif
