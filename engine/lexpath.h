/* engine/lexpath.h: lexical path arithmetic for workflow files (no realpath, no I/O).
 *
 * A workflow's paths are made absolute against its folder and normalised by text alone:
 * "." components and repeated slashes go, ".." removes the component before it.  This is
 * what the user wrote, independent of symlinks and of whether the file exists yet (results
 * folders usually do not). */
#ifndef UF_ENGINE_LEXPATH_H
#define UF_ENGINE_LEXPATH_H

#include <stddef.h>

/* `path` made absolute against the absolute folder `dir` (ignored when `path` is
 * absolute) and normalised; "/.." stays "/".  Caller frees with free(); NULL: no memory. */
char *uf_path_absolute(const char *dir, const char *path);
/* The folder of an absolute normalised path ("/a/b.yaml" → "/a", "/a" → "/").  Caller
 * frees with free(). */
char *uf_path_dirname(const char *abs);
/* The current directory, or "/" when it cannot be read.  Caller frees with free(). */
char *uf_path_cwd(void);
/* Normalises a relative path; sets *out (caller frees) and returns 0, or returns 1 when it
 * is absolute, empty, or a ".." climbs above its start (then *out is NULL); -1: no memory. */
int uf_path_relative(const char *path, char **out);
/* s itself when it has at most 120 bytes, else its first 56 and last 56 bytes joined by
 * "..." in buf (n >= 120): a quoted user value that leaves room in a message for its reason
 * (an error's message holds 512 bytes). */
const char *uf_text_short(const char *s, char *buf, size_t n);

#endif
