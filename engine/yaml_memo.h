/* engine/yaml_memo.h: parsed workflow files, remembered by content, so a rerun skips YAML.
 *
 * libyaml reads about 3 MB/s here (300 instructions a byte): for a 5000-stage workflow
 * (370 KB) that is 40 ms, more than the rest of a no-op rerun.  The tree uf_ydoc_parse
 * builds is therefore saved once in a compact binary form, next to the cache's state:
 *     <folder>/<first 32 hex digits of SHA-256(absolute path)>.ydoc
 *     "unwrapflow ydoc v1\n", the SHA-256 of the file's bytes, then the nodes in preorder
 * and read back instead of parsing when the file's bytes hash to the same SHA-256 (which
 * the loader computes anyway, for the provenance).  One memo per workflow file: an edit
 * replaces it.  A memo is only ever a copy of what the parser made from those very bytes:
 * a missing, foreign or damaged one (every length is checked against the file) is
 * ignored and the file is parsed; a file that does not parse is never remembered.  Shared
 * (aliased) nodes are written once per use, up to a size bound beyond which the tree is
 * simply not remembered; error messages are unaffected (they re-read the user's file).
 * The first hit of a day refreshes the memo's mtime, so its mtime's day is the last day it
 * was used: gc (cache_gc.c) removes memos whose last day of use ended before --keep-days.
 */
#ifndef UF_ENGINE_YAML_MEMO_H
#define UF_ENGINE_YAML_MEMO_H

#include <stddef.h>

#include "engine/yaml_doc.h"

/* The tree remembered in `folder` for file `abs` with content hash sha256, rebuilt in
 * `arena` with loc.file = `file` (borrowed); NULL when there is none that matches. */
uf_ynode *uf_ymemo_get(const char *folder, const char *abs, const unsigned char sha256[32],
                       const char *file, uf_arena *arena);
/* Remembers `root` for (abs, sha256) in `folder` (created if its parent exists), atomically;
 * best effort: returns 0, or -1 when nothing was written. */
int uf_ymemo_put(const char *folder, const char *abs, const unsigned char sha256[32],
                 const uf_ynode *root);

#endif
