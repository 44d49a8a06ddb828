/* engine/owners.h: every path in the results folder has one owner, checked while loading.
 *
 * The owners are the publish entries and the engine itself, which reserves the names it
 * writes or will write at the top of the results folder: provenance.json,
 * ro-crate-metadata.json, report.html, batch.csv, batch.json, the folder replaced/ (the files
 * a run replaced, published.h) and the folder debug/, where
 * `run --publish-all` puts the outputs no entry names (debug/<stage id>/<port>.<ext>: one
 * path per output, so they cannot collide).  Two owners of one path, or a
 * path that needs another owner's file to be a folder ('a' and 'a/b.obj'), fail the load with
 * both owners named, before anything runs: otherwise one file silently replaces the other.
 */
#ifndef UF_ENGINE_OWNERS_H
#define UF_ENGINE_OWNERS_H

#include <stddef.h>

#include "base/error.h"
#include "engine/registry.h"
#include "engine/workflow.h"

/* The names the engine keeps for itself (a trailing '/' marks a folder); NULL-terminated. */
extern const char *const uf_reserved_results_names[];

/* "debug/<id>/<port>.<canonical ext>" (--publish-all's path of an unlisted output; "bin" when the type has no format) into out (n bytes,
 * always NUL-terminated; cut when too small). */
void uf_default_publish_path(const uf_wf_stage *st, size_t port, const uf_registry *reg, char *out, size_t n);

/* UF_EINVAL at the later owner's entry (a publish entry rather than a default path) when a
 * results path has two owners; linear in the total length of the paths. */
int uf_owners_check(const uf_workflow *wf, const uf_registry *reg, uf_error *err);

#endif
