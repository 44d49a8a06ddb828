/* engine/published.h: what the engine knows of the files it published, and what it finds.
 *
 * Every published file has a record in the workflow's plan state (planstate.h, a P line),
 * its stamp:
 *     "<artifact sha256> <file sha256> <dev>:<ino>:<size>:<mtime ns>"
 * the artifact is the cache's canonical object (what provenance.json calls the output's
 * sha256), the file hash is that of the bytes as published (the .obj or .png a converter
 * wrote; the same as the artifact's for a plain copy), and the stat says whether anyone
 * touched the file since.  Stamps of earlier versions ("<artifact> <stat>") read as legacy:
 * the file hash is then unknown, and found again the next time the file is published or
 * checked.
 *
 * From the record and the file as it is now, a published path is:
 *   same      untouched since it was published (by the stat, or by its bytes' hash);
 *   missing   recorded, and no longer there (a run publishes it again: "restored");
 *   modified  recorded, and its bytes differ from those published (a hand edit: a run leaves
 *             it, and says so, unless --overwrite, which moves it to the backup folder);
 *   foreign   not recorded, but a file is there (a run moves it to the backup folder first,
 *             unless it holds the very bytes the run writes);
 *   new       neither recorded nor there.
 * A path recorded by an earlier run that the workflow no longer publishes is "left over"
 * while its file is there: reported by `run` and `status`, never deleted.
 *
 * Backups go to <results>/replaced/<UTC time of the run>/<path>: one folder per run, the
 * published paths below it, nothing else written there. */
#ifndef UF_ENGINE_PUBLISHED_H
#define UF_ENGINE_PUBLISHED_H

#include <stddef.h>
#include <sys/stat.h>

#include "base/error.h"
#include "engine/planstate.h"
#include "engine/registry.h"
#include "engine/workflow.h"

#define UF_BACKUP_FOLDER "replaced"

typedef struct uf_pub_stamp {
    char obj[65], file[65]; /* hex; file "" when legacy */
    const char *stat;       /* "dev:ino:size:mtime" (borrowed from the span) */
    size_t stat_n;
} uf_pub_stamp;

/* Parses a stamp; 0, or -1 when it is not one (then the path counts as not recorded). */
int uf_pub_stamp_parse(uf_span s, uf_pub_stamp *out);
/* Writes the stamp of a file (its stat sb) into out (n bytes, at least UF_PUB_STAMP_MAX). */
enum { UF_PUB_STAMP_MAX = 256 };
void uf_pub_stamp_make(const struct stat *sb, const char *obj_hex, const char *file_hex, char *out, size_t n);
/* 1 when sb's stat part equals the stamp's. */
int uf_pub_stamp_stat_is(const uf_pub_stamp *p, const struct stat *sb);

typedef enum { UF_PUB_NEW, UF_PUB_SAME, UF_PUB_MISSING, UF_PUB_MODIFIED, UF_PUB_FOREIGN } uf_pub_state;

/* The state of the file at `full` (lstat'ed already into *sb when have_sb is 1 or -1 for "no
 * such file"; 0: stat it here) against the record `old` (p NULL when none).  file_hex gets
 * the file's current sha256 when it was read (else ""). */
uf_pub_state uf_pub_check(const char *full, uf_span old, struct stat *sb, int have_sb, char file_hex[65]);

/* Moves results_dir/rel to results_dir/replaced/<stamp>/rel (creating the folders); the new
 * path, relative to results_dir, into out.  run_stamp: "YYYY-MM-DDTHH-MM-SSZ". */
int uf_pub_backup(const char *results_dir, const char *rel, const char *run_stamp, char *out, size_t n,
                  uf_error *err);
/* Removes a backup made by uf_pub_backup and the folders it emptied (up to replaced/). */
void uf_pub_backup_undo(const char *results_dir, const char *backup_rel);

/* The paths the workflow publishes now (every publish entry; with publish_all also the
 * debug/ paths of the outputs none names), as a sorted array of malloc'd strings (free with
 * uf_pub_paths_free); NULL when out of memory. */
char **uf_pub_paths(const uf_workflow *wf, const uf_registry *reg, int publish_all, size_t *n);
void uf_pub_paths_free(char **paths, size_t n);
int uf_pub_paths_has(char *const *paths, size_t n, const char *rel);

/* What `status` says of the published files, and `run` of the left-over ones: calls
 * f(ctx, state, rel) for every recorded path that is missing or modified (among the paths
 * the workflow publishes now), then for every recorded path it no longer publishes whose
 * file is there (state UF_PUB_FOREIGN: "left over"); in the plan state's order. */
typedef void (*uf_pub_visit)(void *ctx, uf_pub_state state, const char *rel);
int uf_pub_review(const uf_workflow *wf, const uf_registry *reg, const uf_pstate *prev, int publish_all,
                  int leftovers_only, uf_pub_visit f, void *ctx, uf_error *err);

#endif
